#!/usr/bin/env python3
"""Throughput of ``auvdive.dask.sweep`` on a local 2-worker cluster against ``auvdive sweep
--threads 2`` on the same machine, interleaved, as a ratio per round (docs/python.md).

    python scripts/bench_dask.py [--bin target/release/auvdive] [--runs 10000] [--rounds 3]
                                 [--chunk 200]

Needs the auvdive Python package (``maturin develop --release`` for a fair figure) and
``dask[distributed]``. The sweep is ``scenarios/sweeps/bench-paper-10k.toml`` with ``runs``
replaced. The cluster is started before the timed call (a user's cluster is running already);
its start-up time is printed apart. runs.csv of both paths is checked byte-identical.
"""

import argparse
import pathlib
import shutil
import statistics
import subprocess
import tempfile
import time

import distributed

import auvdive
import auvdive.dask

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--bin", default=str(ROOT / "target" / "release" / "auvdive"))
    ap.add_argument("--runs", type=int, default=10000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--chunk", type=int, default=200)
    a = ap.parse_args()
    work = pathlib.Path(tempfile.mkdtemp(prefix="bench-dask-"))
    sweeps = ROOT / "scenarios" / "sweeps"
    text = (sweeps / "bench-paper-10k.toml").read_text().replace("runs = 10000", f"runs = {a.runs}")
    shutil.copy(sweeps / "paper-sines-base.toml", work / "paper-sines-base.toml")
    (work / "s.toml").write_text(text)
    t0 = time.perf_counter()
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    )
    client = distributed.Client(cluster)
    print(f"cluster start-up: {time.perf_counter() - t0:.2f} s (not counted)")
    cli_s, dask_s, ratios = [], [], []
    try:
        for r in range(a.rounds):
            out_cli, out_dask = work / f"cli-{r}", work / f"dask-{r}"
            t = time.perf_counter()
            subprocess.run(
                [a.bin, "sweep", str(work / "s.toml"), "--out", str(out_cli), "--threads", "2",
                 "--keep-timeseries", "none"],
                check=True, capture_output=True,
            )
            c = time.perf_counter() - t
            t = time.perf_counter()
            auvdive.dask.sweep(str(work / "s.toml"), client, out_dask, chunk=a.chunk)
            d = time.perf_counter() - t
            same = (out_cli / "runs.csv").read_bytes() == (out_dask / "runs.csv").read_bytes()
            cli_s.append(c)
            dask_s.append(d)
            ratios.append(d / c)
            print(f"round {r + 1}: auvdive sweep --threads 2 {c:7.2f} s   dask 2 workers "
                  f"{d:7.2f} s   dask/cli {d / c:.3f}   runs.csv identical: {same}")
            if not same:
                raise SystemExit("runs.csv differs")
            shutil.rmtree(out_cli)
            shutil.rmtree(out_dask)
    finally:
        client.close()
        cluster.close()
        shutil.rmtree(work, ignore_errors=True)
    print(f"{a.runs} runs, chunk {a.chunk}: median cli {statistics.median(cli_s):.2f} s, "
          f"dask {statistics.median(dask_s):.2f} s, dask/cli {statistics.median(ratios):.3f} "
          f"(median of per-round ratios)")


if __name__ == "__main__":
    main()
