"""The FMUs of `auvdive fmu`, imported by FMPy (PyPI `fmpy`, installed by .ci/run): FMPy's
validation, the closed loop against `auvdive run`, the controller and the vehicle replaying a
recorded run bit for bit, saved states, refused parameters, and model exchange against RK4.

Run: AUVDIVE_BIN=target/debug/auvdive python -m pytest crates/fmi/tests
(AUVDIVE_REQUIRE_FMPY=1 makes a missing FMPy fail instead of skip, as in CI.)"""

import csv
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

try:
    import fmpy
    import fmpy.validation
    from fmpy.fmi1 import FMICallException
    from fmpy.fmi3 import FMU3Slave
except ImportError:  # pragma: no cover - CI requires it
    if os.environ.get("AUVDIVE_REQUIRE_FMPY") == "1":
        raise
    pytest.skip("fmpy is not installed", allow_module_level=True)

ROOT = pathlib.Path(__file__).resolve().parents[3]
BIN = os.environ.get("AUVDIVE_BIN", str(ROOT / "target" / "debug" / "auvdive"))
SCENARIOS = ROOT / "scenarios"
REMUS = SCENARIOS / "robust" / "remus-paper-20deg.toml"


def auvdive(*args):
    return subprocess.run([BIN, *map(str, args)], capture_output=True, text=True)


def export(tmp_path, scenario, what, *sets):
    out = tmp_path / f"{pathlib.Path(str(scenario)).stem}-{what}.fmu"
    extra = [a for s in sets for a in ("--set", s)]
    r = auvdive("fmu", scenario, "--what", what, "--out", out, *extra)
    assert r.returncode == 0, r.stderr
    return out


def recorded(tmp_path, scenario, *sets):
    """timeseries.csv of `auvdive run` as {column: np.array}, every plant step."""
    out = tmp_path / "run"
    extra = [a for s in sets for a in ("--set", s)]
    r = auvdive("run", scenario, "--out", out, "--force", "--set", "output.every=1", *extra)
    assert r.returncode == 0, r.stderr
    with open(out / "timeseries.csv") as f:
        rows = list(csv.reader(f))
    # float() reads the shortest round-trip text auvdive writes back to the same bits.
    data = np.array([[float(v) for v in row] for row in rows[1:]])
    return {name: data[:, i] for i, name in enumerate(rows[0])}


class Slave:
    """An FMU3Slave with value references by name and the log kept."""

    def __init__(self, path, name="test"):
        self.md = fmpy.read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.log = []
        self.fmu = FMU3Slave(
            guid=self.md.guid,
            unzipDirectory=fmpy.extract(str(path)),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=name,
        )

        def log(env, status, category, message):
            self.log.append(message.decode())

        self.fmu.instantiate(logMessage=log)

    def set(self, **values):
        names = list(values)
        self.fmu.setFloat64([self.vr[n] for n in names], [values[n] for n in names])

    def get(self, *names):
        return self.fmu.getFloat64([self.vr[n] for n in names])

    def start(self, **parameters):
        self.fmu.enterInitializationMode(startTime=0.0)
        if parameters:
            self.set(**parameters)
        self.fmu.exitInitializationMode()

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


@pytest.mark.parametrize(
    "scenario",
    ["paper", REMUS, SCENARIOS / "pvs-remus100-demo.toml", SCENARIOS / "depth-pid-step.toml"],
)
@pytest.mark.parametrize("what", ["controller", "vehicle", "closed-loop"])
def test_fmpy_validation_passes(tmp_path, scenario, what):
    fmu = export(tmp_path, scenario, what)
    assert fmpy.validation.validate_fmu(str(fmu)) == []
    md = fmpy.read_model_description(str(fmu))
    assert md.fmiVersion == "3.0"
    assert (md.modelExchange is not None) == (what == "vehicle")


def test_closed_loop_fmu_reproduces_auvdive_run(tmp_path):
    ts = recorded(tmp_path, REMUS)
    fmu = export(tmp_path, REMUS, "closed-loop")
    h = ts["t"][1] - ts["t"][0]
    result = fmpy.simulate_fmu(str(fmu), output_interval=h, stop_time=ts["t"][-1])
    assert len(result) == len(ts["t"])
    checked = 0
    for name in result.dtype.names:
        if name not in ts or name == "t":
            continue
        a, b = result[name], ts[name]
        scale = np.maximum(np.abs(b), 1e-12)
        worst = np.max(np.abs(a - b) / scale)
        assert worst <= 1e-9, f"{name}: relative difference {worst}"
        checked += 1
    # η, ν, commands, fin positions, thrust, z_d, ż_d, ψ_d, health and the diagnostics.
    assert checked >= 30
    assert np.array_equal(result["z"], ts["z"])


def test_controller_fmu_replays_the_commands_of_a_run_bit_for_bit(tmp_path):
    ts = recorded(tmp_path, REMUS)
    # The higher reference derivatives are not in timeseries.csv: the closed-loop FMU has them.
    h = ts["t"][1] - ts["t"][0]
    steps = 3000  # 30 s: the dive, the saturated fins and the adaptation under way
    cl = fmpy.simulate_fmu(
        str(export(tmp_path, REMUS, "closed-loop")), output_interval=h, stop_time=steps * h
    )
    assert np.array_equal(cl["z_d"], ts["z_d"][: steps + 1])
    c = Slave(export(tmp_path, REMUS, "controller"))
    c.start()
    inputs = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    outputs = ["delta_s_cmd", "delta_r_cmd", "n_cmd"]
    saved = None
    after_save = []
    for k in range(steps):
        t = k * h
        values = {n: ts[n][k] for n in inputs}
        values["u_r"] = ts["u"][k]  # still water: the speed through water is u
        for n in ["z_d", "z_d_dot", "z_d_ddot", "z_d_dddot", "psi_d", "r_d", "r_d_dot", "n_d"]:
            values[n] = cl[n][k]
        c.set(**values)
        if k == 1000:
            saved = c.fmu.getFMUState()
        c.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        got = c.get(*outputs)
        if k >= 1000 and k < 1100:
            after_save.append((values, got))
        for n, v in zip(outputs, got):
            assert v == ts[n][k], f"{n} at t = {t}: {v!r} vs {ts[n][k]!r}"
    assert c.fmu.getInt32([c.vr["health"]]) == [0]
    assert np.ptp(ts["delta_s_cmd"][:steps]) > 0.05 and np.any(ts["delta_r_cmd"][:steps] != 0)
    # Back to t = 10 s: the same inputs give the same commands (weights, estimates restored).
    c.fmu.setFMUState(saved)
    for k, (values, got) in enumerate(after_save):
        c.set(**values)
        c.fmu.doStep(currentCommunicationPoint=(1000 + k) * h, communicationStepSize=h)
        assert c.get(*outputs) == got
    c.fmu.freeFMUState(saved)
    c.close()


def test_vehicle_fmu_replays_the_plant_of_a_run_bit_for_bit(tmp_path):
    scenario = SCENARIOS / "open-loop-stern-step.toml"
    ts = recorded(tmp_path, scenario)
    v = Slave(export(tmp_path, scenario, "vehicle"))
    v.start()
    h = ts["t"][1] - ts["t"][0]
    states = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]
    for k in range(len(ts["t"]) - 1):
        v.set(delta_s_cmd=ts["delta_s_cmd"][k], delta_r_cmd=ts["delta_r_cmd"][k], n_cmd=ts["n_cmd"][k])
        v.fmu.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        got = v.get(*states, "delta_s")
        want = [ts[n][k + 1] for n in states + ["delta_s"]]
        assert got == want, f"t = {(k + 1) * h}"
    v.close()


def test_vehicle_model_exchange_agrees_with_the_rk4_run(tmp_path):
    scenario = SCENARIOS / "open-loop-stern-step.toml"
    ts = recorded(tmp_path, scenario, "timing.t_final=10.0")
    fmu = export(tmp_path, scenario, "vehicle", "timing.t_final=10.0")
    # Model exchange has no actuator dynamics: give the fins where the run had them. RK4 holds
    # over step k the position recorded at k + 1 (the actuators move first).
    t = ts["t"]
    signal = np.array(
        list(zip(t[:-1], ts["delta_s"][1:], ts["delta_r"][1:], ts["n"][1:])),
        dtype=[("time", float), ("delta_s_cmd", float), ("delta_r_cmd", float), ("n_cmd", float)],
    )
    me = fmpy.simulate_fmu(
        str(fmu), fmi_type="ModelExchange", input=signal, output_interval=t[1] - t[0],
        stop_time=t[-2], relative_tolerance=1e-10,
    )
    # CVode and FMPy's linear interpolation of the inputs against RK4 with the fins held.
    for name, tol in [("z", 5e-3), ("theta", 1e-3), ("w", 5e-4), ("q", 1e-3)]:
        want = np.interp(me["time"], t, ts[name])
        worst = np.max(np.abs(me[name] - want))
        assert worst <= tol, f"{name}: {worst}"
    assert np.max(np.abs(me["delta_s"] - np.interp(me["time"], t[:-1], ts["delta_s"][1:]))) < 1e-12
    assert np.ptp(me["z"]) > 0.5, "the stern-plane pulse did not make the vehicle dive"


def test_a_bad_parameter_is_refused_with_its_key_and_value(tmp_path):
    c = Slave(export(tmp_path, REMUS, "controller"))
    names = [v.name for v in c.md.modelVariables if v.causality == "parameter"]
    assert "controller.gains.k1" in names, names[:10]
    c.fmu.enterInitializationMode(startTime=0.0)
    with pytest.raises(FMICallException):
        c.set(**{"controller.gains.k1": -1.0})
    assert any("controller.gains.k1" in m and "-1" in m for m in c.log), c.log
    with pytest.raises(FMICallException):
        c.set(**{"controller.gains.k1": math.nan})
    # An integer gain (sat_order, in the robust gains' `design` table) takes a whole value and
    # refuses a fraction, not rounding it away.
    c.set(**{"controller.gains.sat_order": 4.0})
    assert c.get("controller.gains.sat_order") == [4.0]
    with pytest.raises(FMICallException):
        c.set(**{"controller.gains.sat_order": 4.5})
    assert c.get("controller.gains.sat_order") == [4.0]
    # A good value is taken and read back; the refused ones left no trace.
    c.set(**{"controller.gains.k1": 0.5})
    assert c.get("controller.gains.k1") == [0.5]
    c.fmu.exitInitializationMode()
    with pytest.raises(FMICallException):
        c.set(**{"controller.gains.k1": 0.6})  # fixed after initialisation
    with pytest.raises(FMICallException):
        c.set(z=math.inf)  # a measurement must be finite
    c.close()


def test_a_communication_step_that_is_not_whole_periods_is_refused(tmp_path):
    c = Slave(export(tmp_path, REMUS, "controller"))
    c.start()
    with pytest.raises(FMICallException):
        c.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.015)
    assert any("whole multiple" in m for m in c.log), c.log
    c.close()


def test_a_run_that_leaves_its_envelope_says_so_and_stops(tmp_path):
    # The paper's printed law on the 15 deg REMUS pitches past the envelope within 20 s.
    scenario = SCENARIOS / "robust" / "remus-paper-15deg.toml"
    # The whole controller table: the file's robust gains are in tables the paper's law does
    # not have; its fin limit is the one the file gives the robust design.
    paper = 'controller={ kind = "nn-backstepping", gains = { fin_limit = 0.2617993877991494 } }'
    run = auvdive("run", scenario, "--set", paper, "--out", tmp_path / "r", "--force")
    assert run.returncode == 3, run.stderr
    log = []
    result = fmpy.simulate_fmu(
        str(export(tmp_path, scenario, "closed-loop", paper)),
        output_interval=0.1,
        logger=lambda *a: log.append(a[-1].decode()),
    )
    assert result["time"][-1] < 30.0
    assert any("the run ended" in m and "pitch" in m for m in log), log
    for name in result.dtype.names:
        assert np.all(np.isfinite(result[name])), name
