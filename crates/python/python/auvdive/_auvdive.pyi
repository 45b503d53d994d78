"""Type stubs of auvdive's native module (the Rust side of the `auvdive` package)."""

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class AuvdiveError(Exception):
    """Base class of auvdive's errors."""

class InputError(AuvdiveError):
    """Bad input (the CLI's exit code 2); the message names the file, line:column, key and value."""

class OutputError(AuvdiveError):
    """A file could not be read or written (the CLI's exit code 4)."""

ScenarioArg = Union[str, "os.PathLike[str]", Mapping[str, Any], "Scenario"]
Vec6 = Union[Sequence[float], npt.NDArray[np.float64]]
Measurement = Union[Tuple[float, Vec6, Vec6], Mapping[str, Any]]
"""(t [s], eta = [x, y, z, phi, theta, psi], nu = [u, v, w, p, q, r]) or a dict with t, eta, nu."""
ReferenceArg = Union[
    Tuple[Union[float, Sequence[float]], float, float], Mapping[str, Any]
]
"""(z_d = [z_d, z_d', z_d'', z_d'''] or a float, psi_d [rad], n_d [rpm]) or a dict."""

class Scenario:
    """A validated scenario: parse once, run or inspect many times."""

    def __init__(self, scenario: ScenarioArg) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def hash(self) -> str:
        """SHA-256 of the scenario and vehicle texts (summary.json's scenario_hash)."""
    def __reduce__(self) -> Any:
        """Pickles as the validated texts: the copy runs the same without the files."""
    @property
    def h(self) -> float:
        """Plant step [s]."""
    @property
    def ts(self) -> float:
        """Controller period [s]."""
    @property
    def t_final(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def control_every(self) -> int:
        """Ts / h."""
    @property
    def controller_kind(self) -> str: ...
    @property
    def initial_state(self) -> npt.NDArray[np.float64]:
        """[eta[6], nu[6]] at t = 0 (SI, rad)."""
    def reference(self, t: float) -> Tuple[List[float], float, float]:
        """(z_d[4], psi_d, n_d) at time t."""
    def controller(self) -> "Controller":
        """A fresh copy of the scenario's controller."""
    def vehicle(self) -> "Vehicle":
        """The scenario's plant (vehicle, plant form and environment)."""

def load(scenario: ScenarioArg) -> Scenario:
    """Parse and validate a scenario (raises InputError / OutputError)."""

def run_raw(scenario: ScenarioArg) -> Dict[str, Any]:
    """Run; {"columns", "state_columns", "data" (2-D float64), "summary" (JSON text)}."""

def dict_to_toml(d: Mapping[str, Any]) -> str:
    """The TOML text auvdive parses for a dict scenario."""

def builtins() -> Dict[str, List[str]]:
    """{"scenarios": [...], "vehicles": [...], "controllers": [...]}."""

class Controller:
    """One of auvdive's controllers for a Python simulation loop.

    ``Controller("nn-backstepping", gains={"k1": 0.5}, mode="complete", basis="unique-34")``
    takes the keys of a scenario's ``[controller]`` table; unknown keys and out-of-range
    values raise InputError with the CLI's message.
    """

    def __init__(
        self, kind: str, gains: Optional[Mapping[str, Any]] = None, **options: Any
    ) -> None: ...
    def step(
        self, measurement: Measurement, reference: ReferenceArg, dt: float
    ) -> Tuple[float, float, float]:
        """One control period; returns (delta_s [rad], delta_r [rad], n [rpm])."""
    def reset(self) -> None: ...
    def __reduce__(self) -> Any:
        """Pickles its configuration; raises TypeError once it has stepped (until reset())."""
    @property
    def kind(self) -> str: ...
    @property
    def health(self) -> str:
        """"ok", "held-bad-input", "held-bad-dt", "held-bad-output", ..."""
    @property
    def health_code(self) -> int: ...
    @property
    def diagnostic_names(self) -> List[str]: ...
    @property
    def diagnostics(self) -> Dict[str, float]: ...
    @property
    def diagnostics_array(self) -> npt.NDArray[np.float64]: ...

class Vehicle:
    """A vehicle's plant model: ``Vehicle("remus100").derivative(state, inputs)``.

    ``vehicle`` is a built-in vehicle name or a vehicle file; ``plant`` "six-dof" or
    "diving"; further keyword arguments are keys of a scenario's ``[vehicle]`` table
    (``diving={...}``, ``stern_plane={...}``, ``buoyancy_error_n=...``) and ``environment``
    a scenario's ``[environment]`` table.
    """

    def __init__(
        self,
        vehicle: str = "remus100",
        plant: str = "six-dof",
        environment: Optional[Mapping[str, Any]] = None,
        **options: Any,
    ) -> None: ...
    @property
    def name(self) -> str: ...
    def derivative(
        self,
        state: Union[Sequence[float], npt.NDArray[np.float64]],
        inputs: Tuple[float, float, float],
        t: float = 0.0,
    ) -> npt.NDArray[np.float64]:
        """[eta_dot, nu_dot] (12 floats) at state [eta, nu] with the actuators at inputs."""
    def thrust(
        self,
        state: Union[Sequence[float], npt.NDArray[np.float64]],
        inputs: Tuple[float, float, float],
    ) -> float: ...
    def trim(
        self,
        speed: Optional[float] = None,
        dive_rate: Optional[float] = None,
        buoyancy_error: Optional[float] = None,
        depth_rate: Optional[float] = None,
    ) -> Dict[str, Any]:
        """Steady flight (as ``auvdive trim``); raises InputError when none exists."""
    def linearize(
        self,
        trim: Optional[Mapping[str, Any]] = None,
        longitudinal: bool = False,
        speed: Optional[float] = None,
        dive_rate: Optional[float] = None,
        buoyancy_error: Optional[float] = None,
    ) -> Any:
        """An ``auvdive.LinearModel`` at ``trim`` (or at the trim of the given values)."""

def sweep_raw(
    sweep: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    threads: Optional[int] = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    force: bool = False,
    keep: str = "none",
) -> Dict[str, Any]:
    """Run a sweep; {"runs_csv", "summary" (JSON text), "ran", "wall_time_s", "threads", "dir"}."""

class SweepPlan:
    """A validated sweep: ``len(plan)``, ``plan.scenario(i)``, ``plan.run(i)`` → the runs.csv
    and depth_error.csv lines of run i; picklable (its text and directory)."""

    def __init__(self, sweep: Union[str, "os.PathLike[str]", Mapping[str, Any]]) -> None: ...
    def __len__(self) -> int: ...
    @property
    def name(self) -> str: ...
    def scenario(self, i: int) -> Scenario: ...
    def run(self, i: int) -> Tuple[str, str]: ...
    def runs(self, start: int, stop: int) -> List[Tuple[str, str]]: ...
    def shard(self, index: int, count: int) -> List[int]: ...
    def headers(self) -> Tuple[str, str]: ...

class SweepWriter:
    """The result directory of a sweep, written line by line in run order."""

    def __init__(
        self, plan: SweepPlan, out: Union[str, "os.PathLike[str]"], force: bool = False, resume: bool = False
    ) -> None: ...
    @property
    def done(self) -> int: ...
    def append(self, i: int, run: str, errors: str) -> None: ...
    def finish(self, threads: Optional[int] = None) -> None:
        """Write summary.json (as ``auvdive sweep``) and the manifest; release the lock."""
    def close(self) -> None: ...
