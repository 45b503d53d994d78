#!/usr/bin/env python3
"""Time two auvdive binaries on the same work, interleaved, and print their speed as a ratio.

Hosts differ by a third in raw speed and a loaded machine by more, so a speed claim is a
ratio measured in one run: each round runs both binaries back to back (alternating which goes
first), and the figure to quote is the median of the per-round ratios, with their range.

    python3 scripts/bench_compare.py OLD_BIN NEW_BIN                    # a run of `paper`
    python3 scripts/bench_compare.py OLD NEW --scenario pvs-remus100-depth --rounds 9
    python3 scripts/bench_compare.py OLD NEW --sweep scenarios/sweeps/bench-paper-10k.toml \\
        --threads 2 --max-runs 2000

A previous main's binary: `git worktree add /tmp/prev <rev> && cargo build --release
--manifest-path /tmp/prev/Cargo.toml --target-dir /tmp/prev-target`, then
`/tmp/prev-target/release/auvdive`. Both binaries must be release builds for the figure to
mean anything. With `valgrind` on the PATH, `--instructions` also counts the instructions of
one run of each (callgrind, independent of the machine's load).

The script checks that both binaries wrote the same result (`timeseries.csv` of a run,
`runs.csv` of a sweep) and says so; a speed-up that changes the results is not one.
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def command(binary: str, args: argparse.Namespace, out: Path) -> list[str]:
    if args.sweep:
        cmd = [binary, "sweep", args.sweep, "--out", str(out), "--force", "--keep-timeseries", "none"]
        if args.threads:
            cmd += ["--threads", str(args.threads)]
        if args.max_runs:
            cmd += ["--max-runs", str(args.max_runs)]
        return cmd
    return [binary, "run", args.scenario, "--out", str(out), "--force"]


def timed(cmd: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one run of `cmd`; fails loudly if it fails."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in (0, 3):
        sys.exit(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def result_file(out: Path, args: argparse.Namespace) -> bytes:
    return (out / ("runs.csv" if args.sweep else "timeseries.csv")).read_bytes()


def instructions(cmd: list[str], work: Path) -> int | None:
    log = work / "callgrind.log"
    p = subprocess.run(
        ["valgrind", "--tool=callgrind", f"--callgrind-out-file={work / 'cg.out'}", *cmd],
        stdout=subprocess.DEVNULL,
        stderr=open(log, "w"),
    )
    if p.returncode not in (0, 3):
        return None
    m = re.search(r"Collected : (\d+)", log.read_text())
    return int(m.group(1)) if m else None


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old", help="the previous binary (the baseline)")
    ap.add_argument("new", help="the binary to compare against it")
    ap.add_argument("--scenario", default="paper", help="scenario file or built-in name for `run` (default: paper)")
    ap.add_argument("--sweep", help="time `sweep SWEEP.toml` instead of `run`")
    ap.add_argument("--threads", type=int, help="sweep threads")
    ap.add_argument("--max-runs", type=int, help="sweep: stop after this many runs")
    ap.add_argument("--rounds", type=int, default=5, help="interleaved rounds (default 5; at least 1)")
    ap.add_argument("--instructions", action="store_true", help="also count instructions with valgrind (callgrind)")
    args = ap.parse_args()
    if args.rounds < 1:
        sys.exit("--rounds must be at least 1")
    for b in (args.old, args.new):
        if not (os.path.isfile(b) and os.access(b, os.X_OK)):
            sys.exit(f"{b}: not an executable file")

    with tempfile.TemporaryDirectory(prefix="auvdive-bench-") as tmp:
        work = Path(tmp)
        outs = {"old": work / "old", "new": work / "new"}
        bins = {"old": args.old, "new": args.new}
        # One untimed run each: page cache, CPU frequency, and the results to compare.
        for k in bins:
            timed(command(bins[k], args, outs[k]))
        same = result_file(outs["old"], args) == result_file(outs["new"], args)
        times: dict[str, list[tuple[float, float]]] = {"old": [], "new": []}
        for r in range(args.rounds):
            order = ["old", "new"] if r % 2 == 0 else ["new", "old"]
            for k in order:
                times[k].append(timed(command(bins[k], args, outs[k])))
            print(
                f"round {r + 1}/{args.rounds}: old {times['old'][-1][0]:.3f} s, new {times['new'][-1][0]:.3f} s",
                file=sys.stderr,
            )
        what = f"sweep {args.sweep}" if args.sweep else f"run {args.scenario}"
        print(f"work: {what}; {args.rounds} interleaved rounds")
        print(f"results identical: {'yes' if same else 'NO (the binaries compute different results)'}")
        print(f"{'binary':<6} {'median wall [s]':>16} {'min wall [s]':>13} {'median CPU [s]':>15}")
        for k in ("old", "new"):
            walls = [w for w, _ in times[k]]
            cpus = [c for _, c in times[k]]
            print(f"{k:<6} {statistics.median(walls):>16.4f} {min(walls):>13.4f} {statistics.median(cpus):>15.4f}")
        ratios = [o[0] / n[0] for o, n in zip(times["old"], times["new"])]
        cpu_ratios = [o[1] / n[1] for o, n in zip(times["old"], times["new"]) if n[1] > 0]
        print(
            f"speed-up new vs old (old time / new time), per round: median {statistics.median(ratios):.3f} "
            f"(range {min(ratios):.3f}-{max(ratios):.3f}); CPU time: median "
            f"{statistics.median(cpu_ratios):.3f}" if cpu_ratios else ""
        )
        if args.instructions:
            if shutil.which("valgrind") is None:
                print("instructions: valgrind is not installed (apt-get install valgrind)")
            else:
                counts = {k: instructions(command(bins[k], args, outs[k]), work) for k in bins}
                if None in counts.values():
                    print(f"instructions: callgrind failed {counts}")
                else:
                    print(
                        f"instructions: old {counts['old']:,}, new {counts['new']:,}, "
                        f"ratio {counts['old'] / counts['new']:.3f}"
                    )


if __name__ == "__main__":
    main()
