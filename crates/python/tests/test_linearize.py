"""Vehicle.trim / Vehicle.linearize from Python, checked with python-control itself (issue 16
item 2): its poles are our eigenvalues, and its forced response of the longitudinal model
follows auvdive's nonlinear diving-plane model for a small stern-plane step, closer the smaller
the step.

The trim is steady flight in the vertical plane. On the full 6-DOF model it is not an
equilibrium in roll (the propeller's torque rolls the vehicle, which the heading loop then
fights), so the forced-response check integrates the 6-DOF model's w, q, z, θ with the other
states held at the trim: the nonlinear system the longitudinal model linearises.

python-control is installed by `.ci/run` (AUVDIVE_REQUIRE_CONTROL=1: missing fails, not skips).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

import auvdive
from conftest import ROOT

if os.environ.get("AUVDIVE_REQUIRE_CONTROL") == "1":
    import control
else:
    control = pytest.importorskip("control")

# Prestero's REMUS with its propeller driven by rpm: the trim is an equilibrium of the model.
RPM_VEHICLE = str(ROOT / "vehicles" / "remus100-rpm.toml")
U = 1.5


def test_trim_is_steady_flight_and_no_trim_says_why() -> None:
    v = auvdive.Vehicle(RPM_VEHICLE)
    t = v.trim(speed=U)
    assert t["speed"] == U and t["residual"] <= 1e-9
    x = [0, 0, 20, 0, t["theta"], 0, U, 0, t["w"], 0, 0, 0]
    xdot = v.derivative(x, (t["delta_s"], 0.0, t["n"]))
    # Steady in the vertical plane: u, w and q do not change (p does: the propeller torque).
    assert np.max(np.abs(xdot[[6, 8, 10]])) < 1e-9, xdot
    with pytest.raises(auvdive.InputError, match="fin limit"):
        v.trim(speed=U, buoyancy_error=-150.0)


@pytest.mark.parametrize("longitudinal", [False, True])
def test_python_control_poles_are_our_eigenvalues(longitudinal: bool) -> None:
    v = auvdive.Vehicle(RPM_VEHICLE)
    m = v.linearize(v.trim(speed=U), longitudinal=longitudinal)
    ss = m.to_control()
    assert ss.nstates == len(m.states) and ss.ninputs == len(m.inputs)
    assert list(ss.state_labels) == m.states and list(ss.input_labels) == m.inputs
    ours = sorted(m.eigenvalues, key=lambda c: (c.real, c.imag))
    theirs = sorted(control.poles(ss), key=lambda c: (c.real, c.imag))
    assert len(ours) == len(theirs)
    for a, b in zip(ours, theirs):
        assert abs(a - b) <= 1e-9 * max(1.0, abs(a)), (a, b)
    if longitudinal:
        assert m.states == ["w", "q", "z", "theta"] and m.inputs == ["delta_s"]


#: Where w, q, z, θ sit in [x, y, z, φ, θ, ψ, u, v, w, p, q, r].
LONGITUDINAL = {"w": 8, "q": 10, "z": 2, "theta": 4}


def nonlinear_response(v: auvdive.Vehicle, t: dict, d_delta_s: float, T: np.ndarray) -> np.ndarray:
    """RK4 of auvdive's nonlinear 6-DOF model `v` in w, q, z, θ (the other states held at the
    trim) from the trim, with the stern plane stepped by `d_delta_s` [rad] at t = 0 (fin held
    there, rpm at trim); deviations from the trim."""
    x0 = np.array([0, 0, 20, 0, t["theta"], 0, t["speed"], 0, t["w"], 0, 0, 0], dtype=float)
    u = (t["delta_s"] + d_delta_s, 0.0, t["n"])
    keep = np.zeros(12)
    keep[list(LONGITUDINAL.values())] = 1.0

    def f(x: np.ndarray) -> np.ndarray:
        return keep * v.derivative(x, u)

    x = x0.copy()
    out = [x - x0]
    for k in range(1, len(T)):
        h = T[k] - T[k - 1]
        k1 = f(x)
        k2 = f(x + 0.5 * h * k1)
        k3 = f(x + 0.5 * h * k2)
        k4 = f(x + h * k3)
        x = x + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        out.append(x - x0)
    return np.array(out)


def test_the_linear_model_follows_the_nonlinear_one_for_small_steps() -> None:
    v = auvdive.Vehicle("remus100")
    t = v.trim(speed=1.544)
    m = v.linearize(t, longitudinal=True)
    ss = m.to_control()
    T = np.arange(0.0, 2.0 + 1e-9, 0.01)
    cols = [LONGITUDINAL[s] for s in m.states]
    # The trim's own residual drift (1e-6 rad/s², the constant thrust's speed mismatch) is
    # taken out: only the response to the step is compared.
    drift = nonlinear_response(v, t, 0.0, T)[:, cols]
    errors = []
    for d in (0.004, 0.002, 0.001):
        lin = control.forced_response(ss, T, np.full((1, len(T)), d)).states.T
        nl = nonlinear_response(v, t, d, T)[:, cols] - drift
        errors.append(np.linalg.norm(nl - lin) / np.linalg.norm(lin))
    # First-order accurate: halving the step about halves the relative difference.
    assert errors[0] > errors[1] > errors[2], errors
    assert errors[2] < 0.05, errors
    assert 1.5 < errors[0] / errors[1] < 2.6 and 1.5 < errors[1] / errors[2] < 2.6, errors
