"""auvdive.run equals the CLI's run of the same scenario, bit for bit."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

import auvdive
from conftest import SCENARIOS, bits, cli_result

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = None

# Every built-in scenario that runs in a few seconds (the 6-DOF paper runs are the slow ones).
FAST = ["paper", "depth-pid-step", "open-loop-stern-step", "pvs-remus100-step"]


def assert_same(r: auvdive.RunResult, columns, data, summary) -> None:
    assert r.columns == columns
    assert r.table.array.shape == data.shape
    diff = np.nonzero(bits(r.table.array) != bits(data))
    assert diff[0].size == 0, (
        f"{diff[0].size} cells differ, first at row {diff[0][0]}, "
        f"column {columns[diff[1][0]]}: {r.table.array[diff[0][0], diff[1][0]]!r} "
        f"vs {data[diff[0][0], diff[1][0]]!r}"
    )
    assert r.outcome == summary["outcome"]
    assert r.metrics == summary["metrics"]
    for k in ("scenario", "vehicle", "controller", "steps", "rows", "simulated_time_s", "feasible"):
        assert r.summary[k] == summary[k], k


@pytest.mark.parametrize("name", FAST)
def test_builtin_equals_cli(cli, tmp_path: Path, name: str) -> None:
    code, columns, data, summary = cli_result(cli, name, tmp_path)
    r = auvdive.run(name)
    assert_same(r, columns, data, summary)
    assert r.completed == (code == 0)
    assert r.summary["source"] == summary["source"]
    assert r.summary["scenario_hash"] == summary["scenario_hash"]


def test_summary_has_every_field_of_summary_json(cli, tmp_path: Path) -> None:
    # A faulted scenario: its summary has events and a fault_outcome, in Python as on disk.
    path = SCENARIOS / "faults" / "fin-stuck.toml"
    code, columns, data, summary = cli_result(cli, str(path), tmp_path)
    r = auvdive.run(str(path))
    assert_same(r, columns, data, summary)
    assert set(r.summary) == set(summary)
    assert r.summary["fault_outcome"] == summary["fault_outcome"]
    assert r.summary["events"] == summary["events"] and summary["events"]


def test_path_text_and_dict_equal_cli(cli, tmp_path: Path) -> None:
    path = SCENARIOS / "depth-pid-step.toml"
    code, columns, data, summary = cli_result(cli, str(path), tmp_path)
    assert code == 0
    text = path.read_text()
    for arg in (path, str(path), text, auvdive.Scenario(path)):
        assert_same(auvdive.run(arg), columns, data, summary)
    if tomllib is not None:
        assert_same(auvdive.run(tomllib.loads(text)), columns, data, summary)


def test_non_completed_run_equals_cli(cli, tmp_path: Path) -> None:
    # A stern plane held hard over pitches REMUS past a 20 degree envelope: an outcome,
    # not an error, with the data up to that point.
    text = """
name = "pitch-out"
[vehicle]
builtin = "remus100"
[initial]
z = 20.0
u = 1.5
[controller]
kind = "open-loop"
schedule = [{ t = 0.0, delta_s_deg = -15.0, rpm = 1500.0 }]
[reference]
depth = { kind = "constant", z = 20.0 }
[timing]
t_final = 60.0
h = 0.01
[envelope]
max_pitch_deg = 20.0
"""
    f = tmp_path / "pitch-out.toml"
    f.write_text(text)
    code, columns, data, summary = cli_result(cli, str(f), tmp_path)
    assert code == 3
    r = auvdive.run(f)
    assert_same(r, columns, data, summary)
    assert not r.completed
    assert r.outcome["kind"] == "envelope-violated"
    assert r.t[-1] < 60.0


def test_result_layout() -> None:
    r = auvdive.run("paper")
    assert r.states.columns == list(auvdive.STATE_COLUMNS)
    assert r.inputs.columns == list(auvdive.INPUT_COLUMNS)
    assert r.signals.columns == list(auvdive.SIGNAL_COLUMNS)
    assert r.diagnostics.columns[:3] == ["x1", "x2", "x3"]
    assert r.diagnostics.columns == r.columns[len(r.columns) - len(r.diagnostics) :]
    assert r.t.dtype == np.float64 and r.t.shape == (2001,)
    np.testing.assert_array_equal(r.states["z"], r["z"])
    np.testing.assert_array_equal(r.states.z, r.table.array[:, r.columns.index("z")])
    np.testing.assert_array_equal(r.diagnostics["x1"], r["z"] - r["z_d"])
    s = r.states.to_structured()
    np.testing.assert_array_equal(s["theta"], r["theta"])
    with pytest.raises(ValueError):
        r.table.array[0, 0] = 1.0  # results are read-only


def test_to_pandas() -> None:
    pd = pytest.importorskip("pandas")
    r = auvdive.run("depth-pid-step")
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == r.columns[1:]
    np.testing.assert_array_equal(df.index.to_numpy(), r.t)
    np.testing.assert_array_equal(df["z"].to_numpy(), r["z"])
    np.testing.assert_array_equal(r.diagnostics.to_pandas().to_numpy(), r.diagnostics.array)


def test_dict_to_toml_values() -> None:
    d = {
        "a": np.float64(1.5),
        "b": np.int64(3),
        "c": True,
        "skip": None,
        "arr": np.array([1.0, 2.0]),
        "t": {"x": [{"t": 0.0}, {"t": 1.0}]},
    }
    text = auvdive.dict_to_toml(d)
    if tomllib is not None:
        assert tomllib.loads(text) == {
            "a": 1.5, "b": 3, "c": True, "arr": [1.0, 2.0], "t": {"x": [{"t": 0.0}, {"t": 1.0}]}
        }
    with pytest.raises(TypeError, match="t.bad"):
        auvdive.dict_to_toml({"t": {"bad": object()}})


def test_scenario_object() -> None:
    s = auvdive.Scenario("paper")
    assert (s.name, s.h, s.ts, s.t_final, s.steps, s.control_every) == (
        "paper", 0.01, 0.01, 200.0, 20000, 1
    )
    assert s.controller_kind == "nn-backstepping"
    z_d, psi_d, n_d = s.reference(0.0)
    assert len(z_d) == 4 and z_d[0] == 7.0  # 5 + sin(0) + 2 cos(0)
    assert s.initial_state[2] == 7.0 and s.initial_state[6] == 1.5
    assert "paper" in auvdive.builtins()["scenarios"]


def test_speed_law_runs_from_python_as_from_the_cli(cli, tmp_path: Path) -> None:
    # The speed channel (docs/speed.md): its columns and metrics reach Python, bit for bit.
    path = SCENARIOS / "robust" / "remus-paper-buoyancy-plus10-speed.toml"
    code, columns, data, summary = cli_result(cli, str(path), tmp_path)
    r = auvdive.run(str(path))
    assert_same(r, columns, data, summary)
    assert r.columns[-3:] == ["u_d", "speed_error", "n_integral"]
    assert 0.0 < r.metrics["rms_speed_error"] < 0.15
    assert r.metrics["rms_depth_error"] < 0.03
