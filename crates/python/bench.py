"""Benchmarks of the Python bindings (docs/python.md reports the figures).

    python crates/python/bench.py [--cli PATH] [--repeat N]

1. Controller.step from Python: ns per call of the nn-backstepping controller (paper-69
   basis) on the measurements of a recorded run, against the same loop calling a no-op
   Python function (the interpreter's share).
2. A 200 s run (the built-in `paper` scenario) through auvdive.run, wall time of the whole
   call, against the CLI's own simulation time (summary.json wall_time_s) of the same run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import auvdive


def bench_step(n_rounds: int) -> None:
    s = auvdive.Scenario("paper")
    r = auvdive.run("paper")
    ms = [(float(t), r.states.array[k, :6].tolist(), r.states.array[k, 6:12].tolist())
          for k, t in enumerate(r.t)]
    refs = [s.reference(m[0]) for m in ms]
    pairs = list(zip(ms, refs))
    dt = s.ts

    def noop(m, ref, dt):
        return (0.0, 0.0, 0.0)

    # CPU time of this process (time.process_time) besides wall time: on a shared machine
    # the wall time includes waiting for a core.
    for label, fn_factory in (
        ("Controller('nn-backstepping').step", lambda: auvdive.Controller("nn-backstepping").step),
        ("Controller('nn-backstepping', basis='diving').step",
         lambda: auvdive.Controller("nn-backstepping", basis="diving").step),
        ("Controller('depth-pid').step", lambda: auvdive.Controller("depth-pid").step),
        ("Controller('open-loop').step",
         lambda: auvdive.Controller("open-loop", schedule=[{"t": 0.0}]).step),
        ("no-op Python function (loop overhead)", lambda: noop),
    ):
        wall, cpu = [], []
        for _ in range(n_rounds):
            step = fn_factory()
            t0, c0 = time.perf_counter(), time.process_time()
            for m, ref in pairs:
                step(m, ref, dt)
            cpu.append((time.process_time() - c0) / len(pairs) * 1e9)
            wall.append((time.perf_counter() - t0) / len(pairs) * 1e9)
        print(f"{label:52s} CPU median {statistics.median(cpu):7.0f} ns/call, "
              f"min {min(cpu):7.0f}; wall min {min(wall):7.0f} ({n_rounds} x {len(pairs)} calls)")


def bench_run(cli: str | None, repeat: int) -> None:
    """Interleaved: one auvdive.run, one CLI run, `repeat` times; min and median of each (the
    minimum is the least disturbed by other processes on a shared machine)."""
    py, py_cpu, inner, walls = [], [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeat):
            t0, c0 = time.perf_counter(), time.process_time()
            res = auvdive.run("paper")
            py.append(time.perf_counter() - t0)
            py_cpu.append(time.process_time() - c0)
            inner.append(res.summary["wall_time_s"])
            assert res.completed
            if cli is not None:
                out = Path(tmp) / f"r{i}"
                subprocess.run([cli, "run", "paper", "--out", str(out)], check=True,
                               capture_output=True)
                walls.append(json.loads((out / "summary.json").read_text())["wall_time_s"])
    med = statistics.median
    print(f"auvdive.run('paper') (200 s, 20000 steps), whole call: wall median {med(py):.4f} s, "
          f"min {min(py):.4f} s; CPU median {med(py_cpu):.4f} s; its simulation part: "
          f"median {med(inner):.4f} s ({repeat} runs)")
    if cli is None:
        return
    print(f"CLI `auvdive run paper`, simulation (summary.json wall_time_s): median "
          f"{med(walls):.4f} s, min {min(walls):.4f} s ({repeat} runs)")
    # Each auvdive.run and the CLI run after it share the machine's load of that moment, so
    # the ratio within pairs varies less than the ratio of independent minima.
    pairs = sorted(p / w for p, w in zip(py, walls))
    print(f"ratio auvdive.run / CLI simulation: min/min {min(py) / min(walls):.3f}, "
          f"median/median {med(py) / med(walls):.3f}, median of the {len(pairs)} interleaved "
          f"pairs {med(pairs):.3f} (quartiles {pairs[len(pairs) // 4]:.3f}, "
          f"{pairs[(3 * len(pairs)) // 4]:.3f})")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", help="the auvdive binary (release build) to compare against")
    ap.add_argument("--repeat", type=int, default=15)
    a = ap.parse_args()
    bench_step(min(a.repeat, 7))
    bench_run(a.cli, a.repeat)


if __name__ == "__main__":
    main()
