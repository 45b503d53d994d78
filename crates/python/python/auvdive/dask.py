"""Sweeps on a Dask cluster: ``auvdive.dask.sweep(plan, client, out)``.

The runs are mapped in chunks over a ``distributed.Client``; this process writes their lines in
run order into the same result directory ``auvdive sweep`` writes (inputs, ``shard.json``,
``runs.csv``, ``depth_error.csv``, ``summary.json``, the lock, the incomplete mark and the
manifest), so ``runs.csv`` is byte-identical to the single-machine sweep whatever the number of
workers, and ``summary.json`` differs only in its timing. The PNG/SVG plots are not drawn here
(the plotting crate is not part of the Python package): ``auvdive report DIR`` renders the
directory as an interactive page.

``distributed`` is an optional dependency (``pip install "dask[distributed]"``), imported by the
caller that makes the client; this module imports nothing of it.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

from ._auvdive import SweepPlan, SweepWriter

Lines = List[Tuple[str, str]]


def _run_chunk(plan: SweepPlan, start: int, stop: int) -> Lines:
    """Runs ``start`` to ``stop - 1`` of ``plan`` (on a worker)."""
    return plan.runs(start, stop)


def sweep(
    plan: Union[SweepPlan, str, "os.PathLike[str]", Dict[str, Any]],
    client: Any,
    out: Union[str, "os.PathLike[str]"],
    chunk: int = 100,
    force: bool = False,
    resume: bool = False,
    progress: Optional[Callable[[int, int], None]] = None,
) -> SweepPlan:
    """Run every run of ``plan`` on ``client``'s workers into ``out``; returns the plan.

    ``chunk`` runs go to a worker at a time. With ``resume=True`` a directory a killed sweep
    (this one or ``auvdive sweep``'s) left is continued after its last whole line. A worker
    that dies mid-chunk has its chunk rerun elsewhere by Dask; since a run is a pure function of
    (sweep, seed, index), the rerun gives the same lines. ``progress(done, total)`` is called
    after each written chunk.
    """
    if chunk < 1:
        raise ValueError(f"chunk = {chunk}: must be at least 1")
    if not isinstance(plan, SweepPlan):
        plan = SweepPlan(plan)
    writer = SweepWriter(plan, os.fspath(out), force=force, resume=resume)
    total = len(plan)
    try:
        starts = list(range(writer.done, total, chunk))
        # The plan is sent once and shared by the tasks.
        [remote_plan] = client.scatter([plan], broadcast=True)
        futures = [
            client.submit(_run_chunk, remote_plan, s, min(s + chunk, total), pure=False)
            for s in starts
        ]
        # Written in run order as the chunks arrive (a later chunk waits for the earlier).
        for s, future in zip(starts, futures):
            for k, (run, errors) in enumerate(future.result()):
                writer.append(s + k, run, errors)
            if progress is not None:
                progress(writer.done, total)
        writer.finish(threads=sum(client.nthreads().values()))
    finally:
        writer.close()
    return plan
