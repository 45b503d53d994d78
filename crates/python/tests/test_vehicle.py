"""Vehicle.derivative is the plant the executor integrates: one forward-Euler step from a
recorded state reproduces the next recorded state of a Rust run."""

from __future__ import annotations

import numpy as np
import pytest

import auvdive


def euler_run(plant: str) -> tuple[auvdive.RunResult, auvdive.Scenario]:
    d = {
        "name": "euler",
        "vehicle": {"builtin": "remus100", "plant": plant,
                    "stern_plane": {"rate_limit_deg_s": 10.0}},
        "initial": {"z": 10.0, "u": 1.5},
        "controller": {"kind": "depth-pid"},
        "reference": {"depth": {"kind": "step", "z0": 10.0, "z1": 14.0, "t_step": 1.0}},
        "environment": {"current_ned": [0.2, 0.1, 0.0]},
        "timing": {"t_final": 20.0, "h": 0.01, "integrator": "euler"},
        "output": {"every": 1},
    }
    return auvdive.run(d), auvdive.Scenario(d)


@pytest.mark.parametrize("plant", ["six-dof", "diving"])
def test_euler_step_from_derivative_matches_run(plant: str) -> None:
    r, s = euler_run(plant)
    v = s.vehicle()
    x = r.states.array
    worst = 0.0
    for k in range(0, len(r.t) - 1, 7):
        state = x[k, :12]
        # Actuators are moved before the ODE step, so the step's actuator positions are
        # the ones recorded at k+1.
        inputs = tuple(x[k + 1, 12:15])
        d = v.derivative(state, inputs, float(r.t[k]))
        pred = state + s.h * d
        np.testing.assert_allclose(pred, x[k + 1, :12], rtol=1e-13, atol=1e-13)
        worst = max(worst, float(np.max(np.abs(pred - x[k + 1, :12]))))
    assert worst < 1e-13


def test_vehicle_by_name_equals_scenario_vehicle() -> None:
    r, s = euler_run("six-dof")
    mine = auvdive.Vehicle("remus100", stern_plane={"rate_limit_deg_s": 10.0},
                           environment={"current_ned": [0.2, 0.1, 0.0]})
    state = r.states.array[100, :12]
    inputs = tuple(r.states.array[100, 12:15])
    np.testing.assert_array_equal(mine.derivative(state, inputs), s.vehicle().derivative(state, inputs))
    # Without the current the derivative differs (a negative control).
    plain = auvdive.Vehicle("remus100")
    assert not np.array_equal(plain.derivative(state, inputs), mine.derivative(state, inputs))
    assert mine.name == "remus100"


def test_derivative_arguments() -> None:
    v = auvdive.Vehicle("remus100")
    x = [0, 0, 5, 0, 0, 0, 1.5, 0, 0, 0, 0, 0]
    d = v.derivative(x, (0.0, 0.0, 1500.0))
    assert d.shape == (12,) and d[0] == 1.5  # x_dot = u at zero attitude
    assert np.array_equal(d, v.derivative(np.array(x, dtype=float), (0.0, 0.0, 1500.0)))
    assert v.thrust(x, (0.0, 0.0, 1500.0)) > 0.0
    with pytest.raises(ValueError, match="12 entries"):
        v.derivative(x[:11], (0.0, 0.0, 0.0))
    with pytest.raises(TypeError, match="inputs"):
        v.derivative(x, (0.0, 0.0))
