"""Pickling: scenarios, vehicles and controllers (before they step) round-trip through
pickle, as Dask and multiprocessing need; results pickle as plain data."""

import os
import pathlib
import pickle
import shutil

import numpy as np
import pytest

import auvdive

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_a_pickled_scenario_runs_the_same_without_its_files(tmp_path):
    # A scenario file with its own vehicle file: after pickling, neither file is needed.
    shutil.copy(ROOT / "vehicles" / "remus100.toml", tmp_path / "v.toml")
    text = (ROOT / "scenarios" / "robust" / "remus-paper-20deg.toml").read_text()
    text = text.replace('builtin = "remus100"', 'file = "v.toml"')
    assert 'file = "v.toml"' in text
    path = tmp_path / "s.toml"
    path.write_text(text.replace("t_final = 200.0", "t_final = 80.0"))
    s = auvdive.Scenario(str(path))
    blob = pickle.dumps(s)
    os.remove(path)
    os.remove(tmp_path / "v.toml")
    back = pickle.loads(blob)
    assert (back.name, back.source, back.hash) == (s.name, s.source, s.hash)
    a, b = auvdive.run(s), auvdive.run(back)
    assert np.array_equal(a.table["z"], b.table["z"])
    assert a.metrics == b.metrics


def test_a_pickled_vehicle_has_the_same_derivative():
    v = auvdive.Vehicle("remus100", buoyancy_error_n=3.0)
    back = pickle.loads(pickle.dumps(v))
    x = [0, 0, 10, 0.01, 0.02, 0.3, 1.5, 0.01, 0.02, 0.001, 0.002, 0.003]
    assert np.array_equal(v.derivative(x, (0.05, -0.02, 1000.0)),
                          back.derivative(x, (0.05, -0.02, 1000.0)))


def test_a_controller_pickles_before_it_steps_and_refuses_after():
    c = auvdive.Controller("nn-backstepping-robust", gains={"design": {"k1": 0.4}})
    back = pickle.loads(pickle.dumps(c))
    m = (0.0, [0, 0, 10.5, 0, 0.02, 0], [1.5, 0, 0.01, 0, 0.001, 0])
    r = ([10.0, 0.1, 0, 0], 0.0, 1200.0)
    for k in range(50):
        assert c.step(m, r, 0.01) == back.step(m, r, 0.01)
    with pytest.raises(TypeError, match="stepped cannot be pickled"):
        pickle.dumps(c)
    c.reset()
    again = pickle.loads(pickle.dumps(c))
    assert again.step(m, r, 0.01) == auvdive.Controller(
        "nn-backstepping-robust", gains={"design": {"k1": 0.4}}).step(m, r, 0.01)


def test_run_results_pickle_as_data():
    r = auvdive.run({"name": "p", **_small()})
    back = pickle.loads(pickle.dumps(r))
    assert np.array_equal(back.table["z"], r.table["z"]) and back.metrics == r.metrics


def _small():
    return {
        "vehicle": {"builtin": "remus100"},
        "initial": {"z": 5.0, "u": 1.5},
        "controller": {"kind": "depth-pid"},
        "reference": {"depth": {"kind": "constant", "z": 6.0}},
        "timing": {"t_final": 5.0, "h": 0.01},
    }
