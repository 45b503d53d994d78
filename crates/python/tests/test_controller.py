"""Stepping a controller from Python gives exactly the commands of the Rust run: the
measurements of a recorded run (every plant step) are replayed through auvdive.Controller."""

from __future__ import annotations

import numpy as np
import pytest

import auvdive
from conftest import SCENARIOS

tomllib = pytest.importorskip("tomllib")


def scenario_dict(name: str, **timing) -> dict:
    d = tomllib.loads((SCENARIOS / f"{name}.toml").read_text())
    d["output"] = {"every": 1}
    d["timing"].update(timing)
    d.setdefault("metrics", {})["transient"] = 0.0
    return d


def replay(r: auvdive.RunResult, s: auvdive.Scenario, c: auvdive.Controller) -> int:
    """Step `c` on the run's measurements; assert every command, health and diagnostic is
    the recorded one. Returns the number of control steps compared."""
    tab = r.table
    eta = r.states.array[:, :6]
    nu = r.states.array[:, 6:12]
    cmd = r.inputs.array
    health = r.signals["health"]
    diag = r.diagnostics.array
    n = 0
    for k in range(0, len(r.t), s.control_every):
        t = float(r.t[k])
        out = c.step((t, eta[k], nu[k]), s.reference(t), s.ts)
        assert out == tuple(cmd[k]), f"row {k} (t = {t}): {out} vs {tuple(cmd[k])}"
        assert c.health_code == health[k]
        np.testing.assert_array_equal(c.diagnostics_array, diag[k], err_msg=f"row {k}")
        n += 1
    assert n == len(tab.array[:: s.control_every])
    return n


def test_paper_controller_replays_exactly() -> None:
    d = scenario_dict("paper", t_final=30.0)
    r = auvdive.run(d)
    s = auvdive.Scenario(d)
    assert r.completed and len(r.t) == 3001
    assert replay(r, s, s.controller()) == 3001
    # The same controller built by name, with the scenario's options spelled out.
    c = auvdive.Controller("nn-backstepping", mode="paper", bounding="paper", basis="paper-69")
    replay(r, s, c)
    # Measurements as dicts and NumPy/list mixtures give the same.
    c.reset()
    replay(r, s, c)


def test_replay_with_ts_a_multiple_of_h() -> None:
    d = scenario_dict("depth-pid-step", t_final=40.0, ts=0.05)
    r = auvdive.run(d)
    s = auvdive.Scenario(d)
    assert s.control_every == 5
    assert replay(r, s, s.controller()) == 801


def test_other_gains_give_other_commands() -> None:
    # Negative control: the comparison above can fail.
    d = scenario_dict("paper", t_final=5.0)
    r = auvdive.run(d)
    s = auvdive.Scenario(d)
    c = auvdive.Controller("nn-backstepping", gains={"k1": 0.9})
    with pytest.raises(AssertionError):
        replay(r, s, c)


def test_step_argument_forms() -> None:
    c = auvdive.Controller("nn-backstepping")
    eta = [0.0, 0.0, 7.5, 0.0, 0.01, 0.0]
    nu = [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    ref = ([7.0, 0.1, 0.0, 0.0], 0.0, 0.0)
    a = c.step((0.0, eta, nu), ref, 0.01)
    c.reset()
    b = c.step({"t": 0.0, "eta": np.array(eta), "nu": tuple(nu)},
               {"z_d": np.array([7.0, 0.1, 0.0, 0.0]), "psi_d": 0.0, "n_d": 0.0}, 0.01)
    c.reset()
    e = c.step([0.0, eta, nu], {"z_d": [7.0, 0.1]}, 0.01)
    assert a == b == e
    assert a[0] != 0.0 and c.health == "ok"
    assert c.diagnostics["x1"] == 0.5
    # Non-finite input is not an exception: the last safe command is held.
    held = c.step((0.01, [np.nan] * 6, nu), ref, 0.01)
    assert held == a and c.health == "held-bad-input" and c.health_code == 1.0
    assert c.step((0.02, eta, nu), ref, 0.0) == a and c.health == "held-bad-dt"


def test_a_huge_dt_is_refused_and_does_not_poison_the_depth_pid() -> None:
    # Issue 14 item 9: one dt = 1e308 set z_int = -inf for good with health "ok".
    c = auvdive.Controller("depth-pid")
    eta, nu = [0.0, 0.0, 12.0, 0.0, 0.0, 0.0], [1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    ref = ([10.0, 0.0, 0.0, 0.0], 0.0, 1500.0)
    c.step((0.0, eta, nu), ref, 0.01)
    for dt in (1e308, 11.0, 1e-300):
        c.step((0.01, eta, nu), ref, dt)
        assert c.health == "held-bad-dt" and c.health_code == 2.0
    c.step((0.02, eta, nu), ref, 0.01)
    assert c.health == "ok"
    assert all(np.isfinite(v) for v in c.diagnostics.values())


def test_step_rejects_malformed_arguments() -> None:
    c = auvdive.Controller("depth-pid")
    ok = ((0.0, [0.0] * 6, [0.0] * 6), (5.0, 0.0, 0.0), 0.01)
    c.step(*ok)
    with pytest.raises(ValueError, match="6 entries"):
        c.step((0.0, np.zeros(5), [0.0] * 6), ok[1], 0.01)
    with pytest.raises(TypeError, match="measurement"):
        c.step(3.0, ok[1], 0.01)
    with pytest.raises(ValueError, match="z_d"):
        c.step(ok[0], {"psi_d": 0.0}, 0.01)
    with pytest.raises(ValueError, match="1 to 4 entries"):
        c.step(ok[0], ([1.0] * 5, 0.0, 0.0), 0.01)


def test_controller_kinds() -> None:
    for kind in auvdive.builtins()["controllers"]:
        opts = {"schedule": [{"t": 0.0, "delta_s_deg": 2.0}]} if kind == "open-loop" else {}
        c = auvdive.Controller(kind, **opts)
        assert c.kind == kind
        assert len(c.diagnostics_array) == len(c.diagnostic_names)


def test_a_copied_controller_keeps_its_state_and_steps_on_alone() -> None:
    import copy

    c = auvdive.Controller("nn-backstepping")
    m = {"t": 0.0, "eta": [0, 0, 12.0, 0, 0.05, 0], "nu": [1.5, 0, 0.1, 0, 0.01, 0]}
    for k in range(20):
        m["t"] = 0.01 * k
        c.step(m, (10.0, 0.0, 1500.0), 0.01)
    twin = copy.deepcopy(c)
    assert isinstance(c.health_code, int)
    for k in range(20, 40):
        m["t"] = 0.01 * k
        assert c.step(m, (10.0, 0.0, 1500.0), 0.01) == twin.step(m, (10.0, 0.0, 1500.0), 0.01)
    assert c.diagnostics == twin.diagnostics
    # A fresh controller is in another state: the copy carried the adaptation.
    fresh = auvdive.Controller("nn-backstepping")
    assert fresh.step(m, (10.0, 0.0, 1500.0), 0.01) != c.step(m, (10.0, 0.0, 1500.0), 0.01)
    s = auvdive.load("paper")
    assert copy.deepcopy(s).name == s.name and copy.copy(auvdive.Vehicle()).name == "remus100"


def test_flat_robust_gains_warn_and_step_as_their_tables():
    # The robust gains are in tables; the flat form of earlier releases still works, with a
    # DeprecationWarning naming the key and where it belongs now.
    with pytest.warns(DeprecationWarning) as caught:
        flat = auvdive.Controller("nn-backstepping-robust", gains={"k1": 0.5, "q_min": 0.04})
    messages = [str(w.message) for w in caught]
    assert len(messages) == 2, messages
    for flat_key, new_key in [("k1", "design.k1"), ("q_min", "limits.q_min")]:
        assert any(f"`controller.gains.{flat_key}` is deprecated" in m
                   and f"`controller.gains.{new_key}`" in m for m in messages), messages
    nested = auvdive.Controller(
        "nn-backstepping-robust", gains={"design": {"k1": 0.5}, "limits": {"q_min": 0.04}})
    default = auvdive.Controller("nn-backstepping-robust")
    m = (0.0, [0, 0, 10.5, 0, 0.02, 0], [1.5, 0, 0.01, 0, 0.001, 0])
    r = ([10.0, 0.1, 0, 0], 0.0, 1200.0)
    steps = [(flat.step(m, r, 0.01), nested.step(m, r, 0.01), default.step(m, r, 0.01))
             for _ in range(20)]
    assert all(a == b for a, b, _ in steps)
    assert any(a != c for a, _, c in steps), "k1 = 0.5 should differ from the default 0.4"


def test_a_sweep_plan_warns_of_flat_robust_gain_keys_as_sweep_does():
    # `auvdive.SweepPlan` (the path Dask takes) and `auvdive.sweep` warn alike.
    base = SCENARIOS / "robust" / "remus-paper-20deg.toml"
    text = (f'name = "flat-keys"\nbase = "{base}"\n\n'
            '[[grid]]\nkey = "controller.gains.k3"\nvalues = [30.0, 40.0]\n')
    with pytest.warns(DeprecationWarning) as caught:
        plan = auvdive.SweepPlan(text)
    assert len(plan) == 2
    assert any("`controller.gains.k3`" in str(w.message)
               and "`controller.gains.design.k3`" in str(w.message) for w in caught), \
        [str(w.message) for w in caught]
