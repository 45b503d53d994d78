"""Every ```python block of docs/python.md runs as written (issue 15 item 6): the docs cannot
drift from the API. Each block runs in a fresh namespace, in a temporary directory that sees
the repository's `scenarios/` (the examples use relative paths), with matplotlib drawing
off-screen. A block that fails fails this test with the block's first line."""

from __future__ import annotations

import os
import re
import sys

import pytest

from conftest import ROOT

DOCS = [ROOT / "docs" / "python.md"]


def blocks() -> list[tuple[str, int, str]]:
    """(file, line, code) of every ```python block."""
    out = []
    for path in DOCS:
        text = path.read_text()
        for m in re.finditer(r"^```python\n(.*?)^```", text, re.S | re.M):
            line = text[: m.start()].count("\n") + 2
            out.append((path.name, line, m.group(1)))
    return out


def test_the_docs_have_examples():
    assert len(blocks()) >= 3, blocks()


@pytest.mark.parametrize("where,line,code", blocks(), ids=lambda v: str(v)[:30])
def test_docs_example_runs(where, line, code, tmp_path, monkeypatch):
    os.environ.setdefault("MPLBACKEND", "Agg")
    (tmp_path / "scenarios").symlink_to(ROOT / "scenarios")
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__docs_example__"}
    try:
        exec(compile(code, f"{where}:{line}", "exec"), namespace)
    except Exception as e:  # noqa: BLE001 - the failure names the block
        raise AssertionError(f"{where}:{line}: the example fails: {e!r}") from e
    finally:
        if "matplotlib.pyplot" in sys.modules:
            sys.modules["matplotlib.pyplot"].close("all")
