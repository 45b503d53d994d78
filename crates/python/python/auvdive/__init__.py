"""auvdive: AUV simulation and depth control from Python.

The simulator, the controllers and the scenario validation are auvdive's Rust code (the same
as the ``auvdive`` command line tool's), so results equal the CLI's ``timeseries.csv`` bit for
bit and errors carry the CLI's messages.

>>> import auvdive
>>> r = auvdive.run("paper")              # a built-in name, a path, TOML text or a dict
>>> r.outcome["kind"], r.metrics["rms_depth_error"]
>>> r.states["z"], r.inputs["delta_s_cmd"], r.diagnostics["w_hat_norm"]
>>> df = r.to_pandas()                    # needs pandas

See docs/python.md for the whole API.
"""

from __future__ import annotations

import json
import os
from typing import Any, Dict, Iterator, List, Mapping, Optional, Sequence, Union

import numpy as np

from . import _auvdive
from ._auvdive import (
    AuvdiveError,
    Controller,
    InputError,
    OutputError,
    Scenario,
    SweepPlan,
    SweepWriter,
    Vehicle,
    builtins,
    dict_to_toml,
    load,
)

__version__: str = _auvdive.__version__

#: Deprecated alias of :class:`OutputError`, kept for one release (it shadowed the builtin
#: ``IOError``); not exported by ``from auvdive import *``.
IOError = OutputError

__all__ = [
    "AuvdiveError",
    "Controller",
    "OutputError",
    "InputError",
    "LinearModel",
    "RunResult",
    "Scenario",
    "SweepPlan",
    "SweepWriter",
    "Table",
    "Vehicle",
    "builtins",
    "dict_to_toml",
    "load",
    "run",
    "sweep",
    "SweepResult",
]

#: The plant state columns of a run: eta, nu and the actual actuator positions.
STATE_COLUMNS = (
    "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r",
    "delta_s", "delta_r", "n",
)
#: The actuator commands the controller sent (held between control periods).
INPUT_COLUMNS = ("delta_s_cmd", "delta_r_cmd", "n_cmd")
#: The reference and other recorded signals.
SIGNAL_COLUMNS = ("thrust", "z_d", "z_d_dot", "health")

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any], Scenario]


class LinearModel:
    """A vehicle linearised at a trim (``Vehicle.linearize``): x_dot = A x + B u, y = C x + D u.

    States and inputs are deviations from the trim, in SI units and radians, named as in
    ``auvdive linearize`` (``states``, ``inputs``); the outputs are the states (C = I, D = 0).

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
    states, inputs, outputs : list of str
    eigenvalues : numpy.ndarray (complex), sorted by real part, then imaginary part
    trim : dict, the trim it was taken at (as ``Vehicle.trim`` returns it)
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        model = raw["model"]  # as in linearization.json
        self.states: List[str] = list(model["states"])
        self.inputs: List[str] = list(model["inputs"])
        self.outputs: List[str] = list(self.states)
        self.A = np.array(model["a"], dtype=float).reshape(len(self.states), len(self.states))
        self.B = np.array(model["b"], dtype=float).reshape(len(self.states), len(self.inputs))
        self.C = np.eye(len(self.states))
        self.D = np.zeros((len(self.states), len(self.inputs)))
        self.eigenvalues = np.array([complex(e["re"], e["im"]) for e in model["eigenvalues"]])
        self.trim: Dict[str, Any] = raw["trim"]

    def to_control(self):
        """This model as a ``control.StateSpace`` with its state, input and output names.

        python-control is an optional dependency (``pip install control``), imported here.
        """
        import control

        return control.ss(
            self.A,
            self.B,
            self.C,
            self.D,
            states=self.states,
            inputs=self.inputs,
            outputs=[f"{s}_out" for s in self.outputs],
        )

    def __repr__(self) -> str:
        return (
            f"LinearModel({len(self.states)} states {self.states}, inputs {self.inputs}, "
            f"at u = {self.trim['speed']} m/s)"
        )


class Table(Mapping[str, np.ndarray]):
    """Named float64 columns of equal length: ``table["z"]`` is a 1-D array,
    ``table.columns`` the names, ``table.array`` the 2-D array (rows x columns)."""

    __slots__ = ("_array", "_columns", "_index")

    def __init__(self, array: np.ndarray, columns: Sequence[str]) -> None:
        self._array = array
        self._columns = list(columns)
        self._index = {c: i for i, c in enumerate(self._columns)}

    @property
    def columns(self) -> List[str]:
        """Column names."""
        return list(self._columns)

    @property
    def array(self) -> np.ndarray:
        """The values, shape (rows, len(columns))."""
        return self._array

    def __getitem__(self, name: str) -> np.ndarray:
        return self._array[:, self._index[name]]

    def __iter__(self) -> Iterator[str]:
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def __getattr__(self, name: str) -> np.ndarray:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        return f"Table({self._array.shape[0]} rows; {', '.join(self._columns)})"

    def to_structured(self) -> np.ndarray:
        """The table as a NumPy structured array (one float64 field per column)."""
        out = np.empty(self._array.shape[0], dtype=[(c, "f8") for c in self._columns])
        for i, c in enumerate(self._columns):
            out[c] = self._array[:, i]
        return out

    def to_pandas(self, index: Optional[np.ndarray] = None):
        """A pandas DataFrame of the columns (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self._array, columns=self._columns, index=index)


class RunResult:
    """The result of :func:`run`.

    Attributes
    ----------
    t : numpy.ndarray
        Time of each recorded row [s] (every ``output.every``-th plant step and the last).
    states : Table
        x, y, z [m]; phi, theta, psi [rad]; u, v, w [m/s]; p, q, r [rad/s]; the actual
        actuator positions delta_s, delta_r [rad] and n [rpm].
    inputs : Table
        The commands: delta_s_cmd, delta_r_cmd [rad], n_cmd [rpm].
    signals : Table
        thrust [N], z_d [m], z_d_dot [m/s], health (0 ok, 1 bad input held, ...).
    diagnostics : Table
        The controller's diagnostics (for nn-backstepping x1, x2, x3, ..., w_hat_norm, ...).
    table : Table
        Every column of ``timeseries.csv``, in its order.
    outcome : dict
        ``{"kind": "completed"}``, ``{"kind": "diverged", "t", "variable", "value"}`` or
        ``{"kind": "envelope-violated", "t", "what": {...}}``.
    metrics : dict
        The metrics of ``summary.json`` (rms_depth_error, max_depth_error, max_abs_theta, ...).
    summary : dict
        Every field of ``summary.json``.
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        columns: List[str] = list(raw["columns"])
        data: np.ndarray = raw["data"]
        data.flags.writeable = False
        k = int(raw["state_columns"])
        self.table = Table(data, columns)
        self.t: np.ndarray = self.table["t"]
        self.states = self._pick(STATE_COLUMNS)
        self.inputs = self._pick(INPUT_COLUMNS)
        self.signals = self._pick(SIGNAL_COLUMNS)
        self.diagnostics = Table(data[:, k:], columns[k:])
        self.summary: Dict[str, Any] = json.loads(raw["summary"])
        self.outcome: Dict[str, Any] = self.summary["outcome"]
        self.metrics: Dict[str, Any] = self.summary["metrics"]

    def _pick(self, names: Sequence[str]) -> Table:
        idx = [self.table.columns.index(n) for n in names]
        return Table(self.table.array[:, idx], names)

    @property
    def columns(self) -> List[str]:
        """All column names, as in ``timeseries.csv``."""
        return self.table.columns

    @property
    def completed(self) -> bool:
        """True when the run reached t_final inside its envelope."""
        return self.outcome["kind"] == "completed"

    def __getitem__(self, name: str) -> np.ndarray:
        return self.table[name]

    def to_pandas(self):
        """All columns as a pandas DataFrame indexed by t (needs pandas)."""
        df = self.table.to_pandas()
        return df.set_index("t")

    def __repr__(self) -> str:
        return (
            f"RunResult({self.summary['scenario']!r}: {self.summary['outcome_description']}, "
            f"{self.t.shape[0]} rows)"
        )


def run(scenario: ScenarioLike) -> RunResult:
    """Run a scenario and return its time series, outcome and metrics.

    ``scenario`` is a path to a scenario file (str or os.PathLike), the name of a built-in
    scenario (``auvdive.builtins()["scenarios"]``), TOML text, a dict of the same structure as
    the TOML file, or an :class:`auvdive.Scenario`. The simulation releases the GIL, so runs
    in threads proceed in parallel.

    Raises :class:`auvdive.InputError` for bad input and :class:`auvdive.OutputError` for files
    that cannot be read, with the messages of the ``auvdive`` CLI. A run that diverges or
    leaves its envelope is not an error: see ``outcome``.
    """
    return RunResult(_auvdive.run_raw(scenario))


def _parse_runs_csv(text: str) -> Dict[str, np.ndarray]:
    """runs.csv as {column: array}: float64 where every cell is a number (empty = NaN),
    else an array of str."""
    import csv
    import io

    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out: Dict[str, np.ndarray] = {}
    for j, name in enumerate(header):
        cells = [r[j] for r in body]
        try:
            out[name] = np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
        except ValueError:
            out[name] = np.array(cells, dtype=object)
    return out


class SweepResult:
    """The result of :func:`sweep`.

    Attributes
    ----------
    runs : dict of str -> numpy.ndarray
        One entry per column of the CLI's ``runs.csv`` (run index, the swept values, outcome,
        metrics); numeric columns are float64 (empty cells NaN), the others arrays of str.
    runs_csv : str
        The text of ``runs.csv`` (byte-identical to the CLI's for the same sweep).
    summary : dict
        The sweep's description and the CLI's aggregate (outcome counts, metric statistics,
        grid cells, depth-error envelope).
    wall_time_s : float
        Wall time of the runs.
    threads : int
    dir : str or None
        The output directory when ``out`` was given.
    """

    def __init__(self, raw: Dict[str, Any]) -> None:
        self.runs_csv: str = raw["runs_csv"]
        self.runs: Dict[str, np.ndarray] = _parse_runs_csv(self.runs_csv)
        self.summary: Dict[str, Any] = json.loads(raw["summary"])
        self.ran: int = raw["ran"]
        self.wall_time_s: float = raw["wall_time_s"]
        self.threads: int = raw["threads"]
        self.dir: Optional[str] = None if raw["dir"] is None else str(raw["dir"])

    @property
    def columns(self) -> List[str]:
        """Column names of runs.csv."""
        return list(self.runs)

    def to_pandas(self):
        """The per-run table as a pandas DataFrame (needs pandas)."""
        import pandas as pd

        return pd.DataFrame(self.runs)

    def __repr__(self) -> str:
        return f"SweepResult({self.summary['sweep']!r}: {self.ran} runs in {self.wall_time_s:.3f} s)"


def sweep(
    sweep: Union[str, "os.PathLike[str]", Mapping[str, Any]],
    threads: Optional[int] = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    force: bool = False,
    keep: str = "none",
) -> SweepResult:
    """Run a Monte Carlo or parameter sweep (a sweep file, see docs/sweeps.md) in parallel.

    ``sweep`` is a path to a sweep file, its TOML text or a dict (a relative ``base`` is then
    resolved against the current directory). ``threads`` defaults to the number of cores;
    the runs release the GIL. With ``out`` the CLI's files (runs.csv, depth_error.csv, and
    with ``keep="failed"``/``"all"`` the kept time series) are written there and kept;
    without it they go to a temporary directory that is removed. Raises
    :class:`auvdive.InputError` / :class:`auvdive.OutputError` with the CLI's messages.
    """
    return SweepResult(_auvdive.sweep_raw(sweep, threads, out, force, keep))
