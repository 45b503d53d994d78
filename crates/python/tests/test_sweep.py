"""auvdive.sweep runs the CLI's sweep runner: the same runs.csv, byte for byte, and the same
aggregate as the CLI's summary.json, on any number of threads."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import auvdive
from conftest import SCENARIOS, run_cli


def sweep_file(tmp: Path) -> Path:
    f = tmp / "pid-grid.toml"
    f.write_text(
        f"""
name = "pid-grid"
description = "depth-pid over initial depth and step size"
base = "{SCENARIOS / 'depth-pid-step.toml'}"

[[grid]]
key = "initial.z"
values = [8.0, 10.0, 12.0]

[[grid]]
key = "reference.depth.z1"
values = [15.0, 20.0]
"""
    )
    return f


def test_sweep_equals_cli(cli, tmp_path: Path) -> None:
    f = sweep_file(tmp_path)
    out = tmp_path / "cli"
    p = run_cli(cli, ["sweep", str(f), "--out", str(out), "--threads", "2"], cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    cli_runs = (out / "runs.csv").read_text()
    cli_summary = json.loads((out / "summary.json").read_text())
    r = auvdive.sweep(f, threads=2)
    assert r.runs_csv == cli_runs
    assert r.ran == 6 and r.dir is None
    for k in ("sweep", "seed", "runs_in_sweep", "runs_per_point"):
        assert r.summary[k] == cli_summary[k], k
    shared = set(r.summary) & set(cli_summary) - {"timing", "dispersions", "grid"}
    assert len(shared) > 6
    for k in shared:
        assert r.summary[k] == cli_summary[k], k
    # The per-run table.
    assert len(r.runs["run"]) == 6
    np.testing.assert_array_equal(r.runs["run"], np.arange(6.0))
    assert sorted(set(r.runs["initial.z"])) == [8.0, 10.0, 12.0]
    assert r.runs["rms_depth_error"].dtype == np.float64


def test_threads_do_not_change_results(tmp_path: Path) -> None:
    f = sweep_file(tmp_path)
    one = auvdive.sweep(f, threads=1)
    two = auvdive.sweep(str(f), threads=2, out=tmp_path / "kept", keep="all")
    assert one.runs_csv == two.runs_csv
    assert two.dir is not None and (Path(two.dir) / "runs.csv").read_text() == two.runs_csv
    assert (Path(two.dir) / "runs" / "run-000000" / "timeseries.csv").is_file()
    # The kept directory is not overwritten without force.
    with pytest.raises(auvdive.InputError, match="already holds results"):
        auvdive.sweep(f, out=tmp_path / "kept")
    auvdive.sweep(f, out=tmp_path / "kept", force=True)


def test_sweep_errors(cli, tmp_path: Path) -> None:
    f = tmp_path / "bad.toml"
    f.write_text(f'name = "bad"\nbase = "{SCENARIOS / "paper.toml"}"\n[[grid]]\nkey = "timing.nope"\nvalues = [1.0]\n')
    p = run_cli(cli, ["sweep", str(f), "--out", str(tmp_path / "o")], cwd=tmp_path)
    assert p.returncode == 2
    with pytest.raises(auvdive.InputError) as e:
        auvdive.sweep(f)
    assert str(e.value) == p.stderr.strip().splitlines()[-1].removeprefix("error: ")
    with pytest.raises(ValueError, match="threads"):
        auvdive.sweep(sweep_file(tmp_path), threads=0)
    with pytest.raises(ValueError, match="needs out"):
        auvdive.sweep(sweep_file(tmp_path), keep="all")
