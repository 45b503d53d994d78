"""SweepPlan and sweeps on a real Dask cluster (issue 16 item 3): runs.csv byte-identical to
`auvdive sweep` whatever the number of workers, and after a worker dies mid-sweep.

distributed is installed by `.ci/run`, which sets AUVDIVE_REQUIRE_DASK=1: missing fails there.
"""

from __future__ import annotations

import os
import json
import pickle
import signal
import subprocess
from pathlib import Path

import pytest

import auvdive
from conftest import ROOT

if os.environ.get("AUVDIVE_REQUIRE_DASK") == "1":
    import distributed
else:
    distributed = pytest.importorskip("distributed")

import auvdive.dask

# A 40-run dispersion over the paper scenario, shortened so the test takes seconds.
SWEEP = """
name = "dask-test"
base = "paper"
seed = 11
runs = 40

[[grid]]
key = "timing.t_final"
values = [4.0]

[[grid]]
key = "metrics.transient"
values = [1.0]

[[dispersion]]
key = "initial.z"
uniform = [6.0, 8.0]

[[dispersion]]
key = "controller.gains.k1"
uniform = [0.2, 0.4]
"""


def cli_sweep(cli: Path, work: Path) -> bytes:
    (work / "s.toml").write_text(SWEEP)
    p = subprocess.run(
        [str(cli), "sweep", "s.toml", "--out", "cli", "--threads", "1"],
        cwd=work,
        capture_output=True,
        text=True,
    )
    assert p.returncode == 0, p.stderr
    return (work / "cli" / "runs.csv").read_bytes()


def test_a_plan_is_data_and_pickles(tmp_path: Path, cli: Path) -> None:
    expected = cli_sweep(cli, tmp_path)
    plan = auvdive.SweepPlan(tmp_path / "s.toml")
    assert len(plan) == 40 and plan.name == "dask-test"
    runs_header, _ = plan.headers()
    lines = [plan.run(i)[0] for i in range(len(plan))]
    assert (runs_header + "".join(lines)).encode() == expected
    twin = pickle.loads(pickle.dumps(plan))
    assert twin.run(7) == plan.run(7) and len(twin) == 40
    assert plan.shard(1, 3) == list(range(1, 40, 3))
    assert plan.scenario(3).name == plan.scenario(4).name
    with pytest.raises(IndexError):
        plan.run(40)


def test_dask_sweep_is_byte_identical_to_the_cli(tmp_path: Path, cli: Path) -> None:
    expected = cli_sweep(cli, tmp_path)
    plan = auvdive.SweepPlan(tmp_path / "s.toml")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        auvdive.dask.sweep(plan, client, tmp_path / "dask", chunk=7)
    out = tmp_path / "dask"
    assert (out / "runs.csv").read_bytes() == expected
    assert (out / "depth_error.csv").read_bytes() == (tmp_path / "cli" / "depth_error.csv").read_bytes()
    assert (out / "manifest.json").exists() and not (out / ".auvdive-incomplete").exists()
    # summary.json as the CLI's, but for how the runs were timed.
    ours = json.loads((out / "summary.json").read_text())
    theirs = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert ours.pop("timing")["threads"] == 2 and ours["outcomes"]["completed"] > 0
    theirs.pop("timing")
    assert ours == theirs
    # The CLI reads it as a finished sweep.
    p = subprocess.run([str(cli), "report", str(out)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr


def test_a_worker_killed_mid_sweep_changes_nothing(tmp_path: Path, cli: Path) -> None:
    expected = cli_sweep(cli, tmp_path)
    plan = auvdive.SweepPlan(tmp_path / "s.toml")
    killed = []

    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:

        def kill_one(done: int, total: int) -> None:
            # After the first chunk is written, one worker process dies (its nanny starts a
            # new one); the chunks it held are rerun.
            if not killed:
                pids = client.run(os.getpid)
                worker = sorted(pids)[0]
                os.kill(pids[worker], signal.SIGKILL)
                killed.append(worker)

        auvdive.dask.sweep(plan, client, tmp_path / "dask", chunk=2, progress=kill_one)
    assert killed
    assert (tmp_path / "dask" / "runs.csv").read_bytes() == expected


def test_resume_continues_a_partial_directory(tmp_path: Path, cli: Path) -> None:
    expected = cli_sweep(cli, tmp_path)
    plan = auvdive.SweepPlan(tmp_path / "s.toml")
    w = auvdive.SweepWriter(plan, tmp_path / "part")
    for i in range(13):
        w.append(i, *plan.run(i))
    with pytest.raises(ValueError, match="13 of 40"):
        w.finish()
    w.close()
    with distributed.Client(processes=False, n_workers=1, dashboard_address=None) as client:
        auvdive.dask.sweep(plan, client, tmp_path / "part", chunk=5, resume=True)
    assert (tmp_path / "part" / "runs.csv").read_bytes() == expected
