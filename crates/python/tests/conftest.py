"""Shared fixtures: the repository root, the `auvdive` CLI binary and its runs."""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[3]
SCENARIOS = ROOT / "scenarios"


def _find_cli() -> Path | None:
    env = os.environ.get("AUVDIVE_BIN")
    if env:
        p = Path(env)
        if not p.is_file():
            pytest.fail(f"AUVDIVE_BIN={env} is not a file")
        return p
    for profile in ("release", "debug"):
        for target in (os.environ.get("CARGO_TARGET_DIR"), ROOT / "target"):
            if target and (Path(target) / profile / "auvdive").is_file():
                return Path(target) / profile / "auvdive"
    return None


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `auvdive` binary (AUVDIVE_BIN, else target/{release,debug}/auvdive)."""
    p = _find_cli()
    if p is None:
        pytest.skip("no auvdive binary: set AUVDIVE_BIN or build it with cargo build")
    return p


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """timeseries.csv with every cell parsed by float() (exact for shortest round-trip text)."""
    lines = path.read_text().splitlines()
    columns = lines[0].split(",")
    data = np.array([[float(c) for c in line.split(",")] for line in lines[1:]])
    return columns, data.reshape(len(lines) - 1, len(columns))


def run_cli(cli: Path, args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(cli), *args], cwd=cwd, capture_output=True, text=True, timeout=600
    )


def cli_result(cli: Path, scenario: str, tmp: Path):
    """Run the CLI on `scenario` into tmp/out; (exit code, columns, data, summary)."""
    out = tmp / "out"
    p = run_cli(cli, ["run", scenario, "--out", str(out)], cwd=tmp)
    assert p.returncode in (0, 3), p.stderr
    columns, data = read_csv(out / "timeseries.csv")
    summary = json.loads((out / "summary.json").read_text())
    return p.returncode, columns, data, summary


def bits(a: np.ndarray) -> np.ndarray:
    """The IEEE bits of `a` with -0.0 as +0.0 (the CSV spells both zeros "0")."""
    a = np.where(a == 0.0, 0.0, a).astype(np.float64)
    return a.view(np.uint64)
