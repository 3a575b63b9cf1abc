"""Chunked, resumable, interruptible evaluation of a grid of independent points.

One implementation behind every map of :mod:`flexlv.maps` (:func:`flexlv.stability_map` over
the jointed beam, :func:`flexlv.vehicle_stability_map` over any vehicle field). A map describes
its work as a :class:`GridWork`: ``compute(*arguments(start, stop))`` returns the per-point
arrays of the points ``start .. stop - 1`` (C order over the grid). This module

- cuts the missing points into chunks and runs them in this process (chunks adapting to last
  about ``CHUNK_SECONDS``, so that Ctrl-C stops the map within a fraction of a second) or on any
  :class:`concurrent.futures.Executor` (thread or process pools, a Dask ``distributed.Client``'s
  ``get_executor()``);
- appends every finished chunk to a :class:`flexlv._checkpoint.Checkpoint` and, on a rerun with
  the same arguments, reuses its records (each checked before use) and computes only the rest;
- reports progress (:class:`flexlv._progress.Progress`) after each finished chunk.

An interruption (Ctrl-C, a raising progress callback, a failed executor task) is re-raised after
every finished chunk has been stored and checkpointed.
"""

from __future__ import annotations

import concurrent.futures as cf
import logging
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flexlv._checkpoint import Checkpoint
from flexlv._progress import Progress, check_progress

__all__ = [
    "CHUNK_SECONDS",
    "DEFAULT_CHUNK_SIZE",
    "ERROR_FIELD",
    "GridRun",
    "GridWork",
    "check_checkpoint",
    "check_executor",
    "run_grid",
    "tasks",
]

log = logging.getLogger(__name__)

#: Points per chunk with an executor (in this process the chunks adapt to ``CHUNK_SECONDS``).
DEFAULT_CHUNK_SIZE = 256
#: Target duration of one chunk in this process, s.
CHUNK_SECONDS = 0.2
#: The per-point text field holding the reason of a failed point (``""`` elsewhere).
ERROR_FIELD = "error"


@dataclass(frozen=True)
class GridWork:
    """The work of one map.

    Attributes
    ----------
    compute : callable
        ``compute(*arguments(start, stop)) -> dict`` of 1-D arrays, one entry per point, for the
        keys of ``fields``. Module level (it travels to process pools and Dask workers).
    arguments : callable
        ``arguments(start, stop) -> tuple``: the arguments of ``compute`` for those points.
    total : int
        Number of points of the grid.
    fields : dict
        Per-point array name -> dtype string (``"U"`` for text: the ``error`` field).
    fill : dict
        The initial value of each field.
    check : callable, optional
        ``check(arrays) -> str | None``: why a checkpoint record's arrays cannot be used beyond
        their shapes and dtypes (unknown outcome codes, out-of-range mode numbers).
    """

    compute: Callable[..., dict]
    arguments: Callable[[int, int], tuple]
    total: int
    fields: dict
    fill: dict
    check: Callable[[dict], str | None] | None = None


@dataclass(frozen=True)
class GridRun:
    """The per-point arrays of a finished map and where they came from.

    Attributes
    ----------
    arrays : dict of ndarray
        One entry per field, shape ``(total,)``.
    resumed, computed : int
        Points read back from the checkpoint, and computed by this call.
    dropped : int
        Damaged or unusable checkpoint records dropped (their points recomputed).
    """

    arrays: dict
    resumed: int
    computed: int
    dropped: int


def check_checkpoint(checkpoint) -> Path | None:
    """The checkpoint path (``None`` for none); a TypeError/ValueError naming ``checkpoint``."""
    if checkpoint is None:
        return None
    if not isinstance(checkpoint, (str, os.PathLike)) or (isinstance(checkpoint, str) and not checkpoint):
        raise TypeError(f"checkpoint must be a file path (str or os.PathLike) or None, got {checkpoint!r}")
    path = Path(checkpoint)
    if path.is_dir():
        raise ValueError(f"checkpoint: {path} is a directory; needs a file path")
    return path


def check_executor(executor) -> None:
    """A TypeError naming ``executor`` unless it is ``None`` or has ``submit``."""
    if executor is not None and not callable(getattr(executor, "submit", None)):
        raise TypeError(f"executor must be a concurrent.futures.Executor (has .submit), got {executor!r}")


def tasks(done: np.ndarray, chunk_size: int) -> list[tuple[int, int]]:
    """Contiguous ``(start, stop)`` runs of not-done points, cut at multiples of ``chunk_size``."""
    out = []
    n = done.size
    for c0 in range(0, n, chunk_size):
        c1 = min(n, c0 + chunk_size)
        seg = ~done[c0:c1]
        if not seg.any():
            continue
        if seg.all():
            out.append((c0, c1))
            continue
        edges = np.flatnonzero(np.diff(np.concatenate(([0], seg.view(np.int8), [0]))))
        out.extend((c0 + int(a), c0 + int(b)) for a, b in zip(edges[::2], edges[1::2]))
    return out


def _record_problem(work: GridWork, start: int, count: int, arrays: dict) -> str | None:
    """Why a checkpoint record cannot be used (``None`` if it can)."""
    if not (0 <= start and 1 <= count and start + count <= work.total):
        return f"points {start}..{start + count - 1} are outside the grid of {work.total}"
    for k, dtype in work.fields.items():
        v = arrays.get(k)
        if v is None:
            return f"no {k!r} array"
        if v.shape != (count,):
            return f"{k!r} has shape {v.shape}, expected ({count},)"
        if dtype == "U":
            if v.dtype.kind != "U":
                return f"{k!r} has dtype {v.dtype}, expected a unicode string"
        elif v.dtype != np.dtype(dtype):
            return f"{k!r} has dtype {v.dtype}, expected {np.dtype(dtype)}"
    return None if work.check is None else work.check(arrays)


def run_grid(
    work: GridWork,
    *,
    executor=None,
    progress="auto",
    checkpoint: Path | None = None,
    header: dict | None = None,
    chunk_size: int | None = None,
    max_chunk: int,
    unit: str,
    desc: str,
) -> GridRun:
    """Every point of ``work``: resumed from ``checkpoint`` (written for ``header``, whose
    ``"key"`` identifies the arguments), the rest computed chunk by chunk here or on
    ``executor`` and appended to the checkpoint as each chunk finishes.

    ``chunk_size=None``: on an executor ``DEFAULT_CHUNK_SIZE``; here, adaptive (about
    ``CHUNK_SECONDS`` per chunk, at most ``max_chunk`` points). Arguments are expected checked
    (:func:`check_executor`, :func:`check_checkpoint`, :func:`flexlv._progress.check_progress`).
    """
    check_progress(progress)
    total = work.total
    out = {
        k: (
            np.full(total, work.fill[k], dtype=object)
            if dtype == "U"
            else np.full(total, work.fill[k], dtype=dtype)
        )
        for k, dtype in work.fields.items()
    }
    done = np.zeros(total, dtype=bool)

    ckpt = None
    dropped = 0
    if checkpoint is not None:
        ckpt = Checkpoint(checkpoint, header or {})
        dropped = len(ckpt.damaged)
        for start, count, arrays in ckpt.records:
            reason = _record_problem(work, start, count, arrays)
            if reason is not None:
                dropped += 1
                log.warning("checkpoint %s: record at %d dropped: %s", checkpoint, start, reason)
                continue
            _store(out, done, start, count, arrays)
    resumed = int(done.sum())

    bar = Progress(progress, total, resumed, unit=unit, desc=desc)

    def finish(start: int, stop: int, arrays: dict) -> None:
        _store(out, done, start, stop - start, arrays)
        if ckpt is not None:
            ckpt.append(start, stop - start, arrays)
        bar.update(stop - start)

    try:
        if executor is None:
            _run_here(work, done, chunk_size, max_chunk, finish)
        else:
            _run_on_executor(executor, work, tasks(done, chunk_size or DEFAULT_CHUNK_SIZE), finish)
    finally:
        bar.close()
    arrays = {k: (v.astype(str) if work.fields[k] == "U" else v) for k, v in out.items()}
    return GridRun(arrays=arrays, resumed=resumed, computed=total - resumed, dropped=dropped)


def _store(out: dict, done: np.ndarray, start: int, count: int, arrays: dict) -> None:
    sl = slice(start, start + count)
    for k in out:
        out[k][sl] = arrays[k]
    done[sl] = True


def _run_here(work: GridWork, done: np.ndarray, chunk_size: int | None, max_chunk: int, finish) -> None:
    """The missing points in this process, chunk by chunk.

    Without an explicit ``chunk_size`` the chunk adapts so that one lasts about
    ``CHUNK_SECONDS``: Ctrl-C (or a raising progress callback) then stops the map within a
    fraction of a second, and every chunk finished before it is kept (and checkpointed).
    """
    size = chunk_size or 8
    for run_start, run_stop in tasks(done, max(done.size, 1)):
        s = run_start
        while s < run_stop:
            e = min(run_stop, s + size)
            t0 = time.perf_counter()
            arrays = work.compute(*work.arguments(s, e))
            dt = time.perf_counter() - t0
            finish(s, e, arrays)
            if chunk_size is None:
                per_point = max(dt, 1e-6) / (e - s)
                size = int(min(4 * size, max(1, CHUNK_SECONDS / per_point), max_chunk))
            s = e


def _run_on_executor(executor, work: GridWork, chunks: list[tuple[int, int]], finish) -> None:
    """Submit every chunk, store each as it completes; on failure keep all finished work."""
    futures: dict = {}
    try:
        for s, e in chunks:
            futures[executor.submit(work.compute, *work.arguments(s, e))] = (s, e)
        for f in cf.as_completed(futures):
            s, e = futures.pop(f)
            finish(s, e, f.result())
    except BaseException as exc:
        for f in futures:
            f.cancel()
        # store what finished anyway; after an ordinary error also wait for the running chunks
        pending = [f for f in futures if not f.cancelled()]
        if not isinstance(exc, KeyboardInterrupt) and pending:
            cf.wait(pending)
        for f in pending:
            if f.done() and not f.cancelled() and f.exception() is None:
                s, e = futures[f]
                try:
                    finish(s, e, f.result())
                except BaseException:  # a raising progress callback must not hide `exc`
                    pass
        raise
