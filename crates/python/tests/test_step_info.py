"""The step metrics of summary.json equal python-control's `step_info` on the same signal, and
the integral criteria equal numpy's trapezoidal integrals (issue 15 item 4).

python-control is an optional dependency of auvdive; `.ci/run` installs it and sets
AUVDIVE_REQUIRE_CONTROL=1, so there a missing package fails this test instead of skipping it.
"""

from __future__ import annotations

import math
import os
import sys

import numpy as np
import pytest

import auvdive
from conftest import SCENARIOS

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    tomllib = None

if os.environ.get("AUVDIVE_REQUIRE_CONTROL") == "1":
    import control
else:
    control = pytest.importorskip("control")

KEYS = [
    "RiseTime",
    "SettlingTime",
    "SettlingMin",
    "SettlingMax",
    "Overshoot",
    "Undershoot",
    "Peak",
    "PeakTime",
    "SteadyStateValue",
]


def every_step(name: str, **changes) -> dict:
    """A committed scenario recording every plant step (so the arrays hold every sample the
    metrics saw), with `changes` applied to its [reference] depth."""
    if tomllib is None:
        pytest.skip("needs Python 3.11 (tomllib)")
    doc = tomllib.loads((SCENARIOS / name).read_text())
    doc.setdefault("output", {})["every"] = 1
    doc["reference"]["depth"].update(changes)
    if "vehicle" in doc and "file" in doc["vehicle"]:
        doc["vehicle"]["file"] = str((SCENARIOS / name).parent / doc["vehicle"]["file"])
    return doc


@pytest.mark.parametrize(
    "name,changes",
    [
        ("depth-pid-step.toml", {}),
        # A step up (z decreasing) on another controller and vehicle plant.
        ("robust/remus-step-1p5.toml", {"z0": 30.0, "z1": 12.0}),
    ],
)
def test_step_metrics_equal_python_control(name: str, changes: dict) -> None:
    doc = every_step(name, **changes)
    r = auvdive.run(doc)
    assert r.completed, r.outcome
    depth = doc["reference"]["depth"]
    assert depth["kind"] == "step"
    t, z = r["t"], r["z"]
    after = t >= depth["t_step"]
    y = z[after] - depth["z0"]
    T = t[after] - depth["t_step"]
    theirs = control.step_info(y, T, final_output=depth["z1"] - depth["z0"])
    ours = r.metrics["step_info"]
    assert set(ours) == set(KEYS)
    for k in KEYS:
        assert ours[k] is not None, k
        assert math.isclose(ours[k], theirs[k], rel_tol=1e-9, abs_tol=1e-12), (
            k,
            ours[k],
            theirs[k],
        )


@pytest.mark.parametrize("psi0,psi1", [(0.0, 30.0), (170.0, -150.0)])
def test_heading_step_metrics_equal_python_control(psi0: float, psi1: float) -> None:
    """A heading step on the 6-DOF vehicle: summary's `heading_step_info` equals
    python-control's on y = ssa(psi - psi0), also for a step across +-180 deg (170 -> -150 is a
    40 deg turn to starboard)."""
    doc = every_step("robust/remus-step-1p5.toml")
    doc["reference"]["heading"] = {
        "kind": "step", "psi0_deg": psi0, "psi1_deg": psi1, "t_step": 20.0,
    }
    doc.setdefault("initial", {})["psi_deg"] = psi0
    r = auvdive.run(doc)
    assert r.completed, r.outcome
    ssa = lambda a: (a + math.pi) % (2 * math.pi) - math.pi
    t, psi = r["t"], r["psi"]
    after = t >= 20.0
    y = ssa(psi[after] - math.radians(psi0))
    T = t[after] - 20.0
    step = ssa(math.radians(psi1 - psi0))
    theirs = control.step_info(y, T, final_output=step)
    ours = r.metrics["heading_step_info"]
    assert ours is not None and set(ours) == set(KEYS)
    assert math.isclose(ours["SteadyStateValue"], step, rel_tol=1e-12)
    for k in KEYS:
        assert ours[k] is not None, k
        assert math.isclose(ours[k], theirs[k], rel_tol=1e-9, abs_tol=1e-12), (
            k,
            ours[k],
            theirs[k],
        )
    # The depth step's own characteristics stay where they were.
    assert r.metrics["step_info"] is not None


def test_integral_criteria_equal_the_trapezoidal_rule() -> None:
    doc = every_step("depth-pid-step.toml")
    r = auvdive.run(doc)
    m = r.metrics
    t = r["t"]
    window = t >= m["transient"] - 1e-12
    tt = t[window] - m["transient"]
    e = (r["z"] - r["z_d"])[window]
    trapezoid = getattr(np, "trapezoid", None) or np.trapz
    for key, integrand in [
        ("iae_depth", np.abs(e)),
        ("ise_depth", e * e),
        ("itae_depth", tt * np.abs(e)),
    ]:
        expected = trapezoid(integrand, tt)
        assert math.isclose(m[key], expected, rel_tol=1e-9), (key, m[key], expected)


def test_no_step_info_without_a_step_reference() -> None:
    r = auvdive.run("paper")
    assert r.metrics["step_info"] is None
    assert r.metrics["iae_depth"] > 0
