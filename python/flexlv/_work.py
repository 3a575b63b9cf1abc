"""Chunked, resumable, interruptible evaluation of many independent points.

One implementation behind every long computation of flexlv: the stability maps
(:func:`flexlv.stability_map` over the jointed beam, :func:`flexlv.vehicle_stability_map` over any
vehicle field) and the Monte Carlo dispersions (:func:`flexlv.dispersions`). A computation
describes its work as a :class:`GridWork`: ``compute(*arguments(start, stop))`` returns the
per-point arrays of the points ``start .. stop - 1`` (leading dimension ``stop - start``). This
module

- resolves where the work runs (:func:`check_executor`, then :func:`run_grid`): in this process
  on ``threads`` threads, on any :class:`concurrent.futures.Executor` (thread or process pools, a
  Dask ``distributed.Client``'s ``get_executor()``), on a ``distributed.Client`` or on the Dask
  scheduler at an address ``"tcp://host:port"``. A cluster that does not answer, or has no worker
  within ``CLUSTER_TIMEOUT`` s, fails with a ``TimeoutError`` saying so;
- cuts the missing points into chunks sized by their measured duration: in this process to last
  about ``CHUNK_SECONDS`` (a given ``chunk_size`` is only an upper bound), so that Ctrl-C stops
  the work within a fraction of a second on any machine; on an executor to last about
  ``EXECUTOR_CHUNK_SECONDS`` on a worker (the scheduler's cost per task is then a small part of
  it), unless the work or the caller fixes their size;
- keeps a bounded number of chunks in flight on an executor (``IN_FLIGHT_PER_WORKER`` per worker
  thread), so that the client's memory and the work lost to Ctrl-C stay bounded whatever the
  number of points;
- appends every finished chunk to a :class:`flexlv._checkpoint.Checkpoint` and, on a rerun with
  the same arguments, reuses its records (each checked before use: range, fields, shapes, dtypes
  and the work's own value check; an unusable record is dropped, logged and recomputed);
- reports progress (:class:`flexlv._progress.Progress`) after each finished chunk.

Interruption. Ctrl-C (``KeyboardInterrupt``) cancels the chunks not started and raises within
about ``WAIT_SECONDS`` after every chunk finished by then has been stored and checkpointed; the
chunks still running are abandoned (in this process, work that takes a ``stop`` flag,
``GridWork.stoppable``, is told to stop: its core call returns between two points). Any other exception (a raising progress callback, a failed
executor task) also cancels the chunks not started, waits for the running ones (Ctrl-C stops that
wait), checkpoints every finished chunk and is re-raised. The progress callback is not called
again once the work is interrupted.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import logging
import os
import sys
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexlv._checkpoint import MAX_CHECKPOINT_BYTES, Checkpoint
from flexlv._progress import Progress, check_progress
from flexlv._validate import regular_file

__all__ = [
    "CHUNK_SECONDS",
    "CLUSTER_TIMEOUT",
    "DEFAULT_CHUNK_SIZE",
    "EXECUTOR_CHUNK_SECONDS",
    "IN_FLIGHT_PER_WORKER",
    "FIRST_CHUNK_SIZE",
    "WAIT_SECONDS",
    "GridRun",
    "GridWork",
    "check_checkpoint",
    "check_executor",
    "run_grid",
    "tasks",
]

log = logging.getLogger(__name__)

#: Points per chunk on an executor unless the work or the caller says otherwise.
DEFAULT_CHUNK_SIZE = 256
#: Target duration of one chunk in this process, s (the chunks adapt to it).
CHUNK_SECONDS = 0.2
#: Target duration of one chunk on an executor's worker, s (when the chunks are sized by time).
EXECUTOR_CHUNK_SECONDS = 2.0
#: Chunks kept submitted per worker thread of an executor.
IN_FLIGHT_PER_WORKER = 2
#: Size of the first chunks in this process, before any has been timed.
FIRST_CHUNK_SIZE = 1
#: Longest wait for a chunk before the waiting thread looks at signals again, s.
WAIT_SECONDS = 0.2
#: Seconds a Dask scheduler has to answer, and a Dask cluster to show one worker.
CLUSTER_TIMEOUT = 3.0
#: Address schemes of a Dask scheduler.
SCHEDULER_SCHEMES = ("tcp://", "tls://", "inproc://", "ucx://", "ws://", "wss://")


@dataclass(frozen=True)
class GridWork:
    """The work of one computation.

    Attributes
    ----------
    compute : callable
        ``compute(*arguments(start, stop)) -> dict`` of arrays with leading dimension
        ``stop - start``, for the keys of ``fields``. Module level (it travels to process pools
        and Dask workers).
    arguments : callable
        ``arguments(start, stop) -> tuple``: the arguments of ``compute`` for those points.
    total : int
        Number of points.
    fields : dict
        Per-point array name -> dtype string (``"U"`` for text, e.g. a failure's reason;
        ``"T"`` for text sent compactly: the chunk's ``name`` is a ``uint32`` code per point, 0
        for ``""`` and ``c`` for ``name_messages[c - 1]``, its distinct messages).
    fill : dict
        The initial value of each field.
    shapes : dict, optional
        Field name -> the shape of one point's value (``()`` where not given).
    check : callable, optional
        ``check(arrays) -> str | None``: why a checkpoint record's arrays cannot be used beyond
        their shapes and dtypes (unknown outcome codes, out-of-range mode numbers).
    stoppable : bool
        ``compute`` takes a keyword ``stop`` (a ``flexlv._core.StopFlag``), set on Ctrl-C in
        this process.
    """

    compute: Callable[..., dict]
    arguments: Callable[[int, int], tuple]
    total: int
    fields: dict
    fill: dict
    shapes: dict = field(default_factory=dict)
    check: Callable[[dict], str | None] | None = None
    stoppable: bool = False


@dataclass(frozen=True)
class GridRun:
    """The per-point arrays of a finished computation and where they came from.

    Attributes
    ----------
    arrays : dict of ndarray
        One entry per field, shape ``(total,) + shapes[field]``.
    resumed, computed : int
        Points read back from the checkpoint, and computed by this call.
    dropped : int
        Damaged or unusable checkpoint records dropped (their points recomputed).
    """

    arrays: dict
    resumed: int
    computed: int
    dropped: int


# ----------------------------------------------------------------------------------------------
# argument checks (no work, no file, no connection)
# ----------------------------------------------------------------------------------------------
def check_checkpoint(checkpoint) -> Path | None:
    """The checkpoint path (``None`` for none); a TypeError/ValueError naming ``checkpoint``."""
    if checkpoint is None:
        return None
    if not isinstance(checkpoint, (str, os.PathLike)) or (isinstance(checkpoint, str) and not checkpoint):
        raise TypeError(f"checkpoint must be a file path (str or os.PathLike) or None, got {checkpoint!r}")
    path = Path(checkpoint)
    if path.is_dir():
        raise ValueError(f"checkpoint: {path} is a directory; needs a file path")
    regular_file("checkpoint", path, MAX_CHECKPOINT_BYTES, missing_ok=True)
    return path


def _is_client(executor) -> bool:
    """A ``distributed.Client`` (or anything with its ``get_executor`` and ``wait_for_workers``)."""
    return callable(getattr(executor, "get_executor", None)) and callable(
        getattr(executor, "wait_for_workers", None)
    )


def check_executor(executor) -> None:
    """A TypeError/ValueError naming ``executor`` unless it is ``None``, a
    :class:`concurrent.futures.Executor` (has ``submit``), a ``distributed.Client`` or a Dask
    scheduler address (``"tcp://host:port"``, ...)."""
    if executor is None or _is_client(executor):
        return
    if isinstance(executor, str):
        if not executor.startswith(SCHEDULER_SCHEMES) or executor in SCHEDULER_SCHEMES:
            raise ValueError(
                f"executor = {executor!r} is not a Dask scheduler address (tcp://host:port) nor an Executor"
            )
        return
    if not callable(getattr(executor, "submit", None)):
        raise TypeError(
            "executor must be a concurrent.futures.Executor (has .submit), a distributed.Client or a "
            f"Dask scheduler address 'tcp://host:port', got {executor!r}"
        )


def _wait_for_a_worker(client) -> None:
    try:
        client.wait_for_workers(1, timeout=CLUSTER_TIMEOUT)
    except (OSError, TimeoutError) as exc:
        raise TimeoutError(
            f"executor: the Dask cluster {getattr(client, 'scheduler', client)} has no worker answering "
            f"within {CLUSTER_TIMEOUT:g} s ({type(exc).__name__}: {exc})"
        ) from None


def _dask_client_of(executor):
    """The ``distributed.Client`` behind a ``Client.get_executor()`` (``None`` for another pool)."""
    cfexecutor = sys.modules.get("distributed.cfexecutor")
    if cfexecutor is not None and isinstance(executor, cfexecutor.ClientExecutor):
        return getattr(executor, "_client", None)
    return None


def _probe_scheduler(address: str) -> None:
    """Ask the service at a ``tcp://`` address who it is (Dask's ``identity`` call, in a thread
    of its own so that a running event loop does not matter), before a ``Client`` is built: a
    service that is not a Dask scheduler is a ValueError saying so (a ``Client`` would read a
    frame length from its garbage and try to allocate it), one that does not answer a
    ``TimeoutError``."""
    import asyncio

    from distributed.core import rpc

    async def ask():
        async with rpc(address, timeout=CLUSTER_TIMEOUT) as r:
            return await asyncio.wait_for(r.identity(), CLUSTER_TIMEOUT)

    with cf.ThreadPoolExecutor(1, thread_name_prefix="flexlv-probe") as pool:
        future = pool.submit(asyncio.run, ask())
        try:
            info = future.result(timeout=4 * CLUSTER_TIMEOUT)
        except (OSError, TimeoutError, cf.TimeoutError) as exc:
            raise TimeoutError(
                f"executor: the Dask scheduler at {address} did not answer within "
                f"{CLUSTER_TIMEOUT:g} s ({type(exc).__name__})"
            ) from None
        except Exception as exc:  # noqa: BLE001 - whatever a foreign service's bytes decode to
            raise ValueError(
                f"executor: the service at {address} did not answer as a Dask scheduler "
                f"({type(exc).__name__}); allowed: the address of a running Dask scheduler"
            ) from None
    if not isinstance(info, dict) or info.get("type") != "Scheduler":
        what = info.get("type") if isinstance(info, dict) else type(info).__name__
        raise ValueError(
            f"executor: the service at {address} is not a Dask scheduler (it says {what!r}); "
            "allowed: the address of a running Dask scheduler"
        )


@contextlib.contextmanager
def _connected(executor) -> Iterator[cf.Executor | None]:
    """The executor the chunks are submitted to (``None``: this process), for a checked
    ``executor``; a client this opens (for a scheduler address) is closed on exit."""
    if executor is None:
        yield None
        return
    if isinstance(executor, str):
        from distributed import Client

        if executor.startswith("tcp://"):
            _probe_scheduler(executor)
        try:
            client = Client(executor, timeout=CLUSTER_TIMEOUT, set_as_default=False)
        except (OSError, TimeoutError) as exc:
            raise TimeoutError(
                f"executor: the Dask scheduler at {executor} did not answer within "
                f"{CLUSTER_TIMEOUT:g} s ({type(exc).__name__})"
            ) from None
        except (ValueError, TypeError) as exc:
            raise ValueError(
                f"executor = {executor!r} is not a usable Dask scheduler address: {exc}"
            ) from None
        except Exception as exc:  # noqa: BLE001 - a service that is not Dask answers anything
            # (distributed reads a frame length from the garbage and tries to allocate it)
            raise ValueError(
                f"executor: the service at {executor} did not answer as a Dask scheduler "
                f"({type(exc).__name__}); allowed: the address of a running Dask scheduler"
            ) from None
        try:
            _wait_for_a_worker(client)
            yield client.get_executor()
        finally:
            client.close()
        return
    if _is_client(executor):
        _wait_for_a_worker(executor)
        yield executor.get_executor()
        return
    client = _dask_client_of(executor)
    if client is not None:
        _wait_for_a_worker(client)
    yield executor


# ----------------------------------------------------------------------------------------------
# chunks
# ----------------------------------------------------------------------------------------------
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


class _Chunks:
    """The chunks still to submit.

    On an executor (``timed=False``) of a fixed size, cut at its multiples (so that a resume
    with the same size has the same chunks). In this process (``timed=True``) sized by their
    measured duration: the first has ``FIRST_CHUNK_SIZE`` points, each next one at most 4 times
    the last and about ``CHUNK_SECONDS`` long at the last measured time per point, never more
    than ``max_chunk`` points nor than a given ``chunk_size``. So a chunk lasts about
    ``CHUNK_SECONDS`` on any machine, loaded or not, whatever ``chunk_size`` says.
    """

    def __init__(
        self,
        done: np.ndarray,
        chunk_size: int | None,
        max_chunk: int,
        timed: bool,
        seconds: float = CHUNK_SECONDS,
    ):
        self.adaptive = timed
        self.seconds = seconds
        self.cap = max(1, min(max_chunk, chunk_size or max_chunk))
        self.size = min(FIRST_CHUNK_SIZE, self.cap) if timed else (chunk_size or max_chunk)
        self.runs = deque(tasks(done, max(done.size, 1) if timed else self.size))

    def next(self) -> tuple[int, int] | None:
        if not self.runs:
            return None
        if not self.adaptive:
            return self.runs.popleft()
        s, stop = self.runs[0]
        e = min(stop, s + self.size)
        if e == stop:
            self.runs.popleft()
        else:
            self.runs[0] = (e, stop)
        return s, e

    def timed(self, count: int, seconds: float) -> None:
        """A chunk of ``count`` points took ``seconds``: the size of the next ones."""
        if self.adaptive:
            per_point = max(seconds, 1e-6) / count
            self.size = int(min(4 * max(self.size, count), max(1, self.seconds / per_point), self.cap))


def _timed(compute: Callable[..., dict], *args, **kwargs) -> tuple[dict, float]:
    t0 = time.perf_counter()
    arrays = compute(*args, **kwargs)
    return arrays, time.perf_counter() - t0


# ----------------------------------------------------------------------------------------------
# checkpoint records
# ----------------------------------------------------------------------------------------------
def _record_problem(work: GridWork, start: int, count: int, arrays: dict) -> str | None:
    """Why a checkpoint record cannot be used (``None`` if it can)."""
    if not (0 <= start and 1 <= count and start + count <= work.total):
        return f"points {start}..{start + count - 1} are outside the {work.total} points"
    for k, dtype in work.fields.items():
        v = arrays.get(k)
        if v is None:
            return f"no {k!r} array"
        shape = (count, *work.shapes.get(k, ()))
        if v.shape != shape:
            return f"{k!r} has shape {v.shape}, expected {shape}"
        if dtype == "U":
            if v.dtype.kind != "U":
                return f"{k!r} has dtype {v.dtype}, expected a unicode string"
        elif dtype == "T":
            table = arrays.get(f"{k}_messages")
            if v.dtype != np.uint32:
                return f"{k!r} has dtype {v.dtype}, expected uint32 codes"
            if table is None or table.ndim != 1 or (table.size and table.dtype.kind != "U"):
                return f"no 1-d unicode {k + '_messages'!r} array"
            if v.size and int(v.max()) > table.size:
                return f"{k!r} has a code above its {table.size} messages"
        elif v.dtype != np.dtype(dtype):
            return f"{k!r} has dtype {v.dtype}, expected {np.dtype(dtype)}"
    return None if work.check is None else work.check(arrays)


def _store(out: dict, done: np.ndarray, start: int, count: int, arrays: dict, fields: dict) -> None:
    sl = slice(start, start + count)
    for k in out:
        if fields[k] == "T":
            codes = np.asarray(arrays[k])
            table = np.concatenate([[""], np.asarray(arrays[f"{k}_messages"], dtype=object)])
            out[k][sl] = table[codes]
        else:
            out[k][sl] = arrays[k]
    done[sl] = True


# ----------------------------------------------------------------------------------------------
# the runner
# ----------------------------------------------------------------------------------------------
def run_grid(
    work: GridWork,
    *,
    executor=None,
    progress="auto",
    checkpoint: Path | None = None,
    header: dict | None = None,
    chunk_size: int | None = None,
    max_chunk: int,
    executor_chunk: int | None = DEFAULT_CHUNK_SIZE,
    executor_max_chunk: int | None = None,
    threads: int = 1,
    unit: str,
    desc: str,
) -> GridRun:
    """Every point of ``work``: resumed from ``checkpoint`` (written for ``header``, whose
    ``"key"`` identifies the arguments), the rest computed chunk by chunk and appended to the
    checkpoint as each chunk finishes.

    ``executor=None``: in this process, ``threads`` chunks at a time (1 for work that is parallel
    inside a chunk); else on the executor (see :func:`check_executor`), ``IN_FLIGHT_PER_WORKER``
    chunks per worker thread at a time. On an executor ``chunk_size`` (default
    ``executor_chunk``; ``None``: sized by measured time to about ``EXECUTOR_CHUNK_SECONDS``, at
    most ``executor_max_chunk`` points) points per chunk; here sized by measured time (about
    ``CHUNK_SECONDS`` per chunk, at most ``max_chunk`` points and at most ``chunk_size`` if
    given). The executor is connected before
    the checkpoint file is opened. Arguments are expected checked (:func:`check_executor`,
    :func:`check_checkpoint`, :func:`flexlv._progress.check_progress`). Interruption: see the
    module documentation.
    """
    check_progress(progress)
    total = work.total
    out = {
        k: np.full((total, *work.shapes.get(k, ())), work.fill[k], dtype=object if dtype in "UT" else dtype)
        for k, dtype in work.fields.items()
    }
    done = np.zeros(total, dtype=bool)

    with _connected(executor) as pool:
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
                _store(out, done, start, count, arrays, work.fields)
        resumed = int(done.sum())

        bar = Progress(progress, total, resumed, unit=unit, desc=desc)

        def finish(start: int, stop: int, arrays: dict, report: bool = True) -> None:
            _store(out, done, start, stop - start, arrays, work.fields)
            if ckpt is not None:
                ckpt.append(start, stop - start, arrays)
            if report:
                bar.update(stop - start)

        try:
            if pool is None:
                chunks = _Chunks(done, chunk_size, max_chunk, timed=True)
                n = max(1, min(threads, total - resumed))
                here = cf.ThreadPoolExecutor(max_workers=n, thread_name_prefix="flexlv-work")
                stop = None
                if work.stoppable:
                    from flexlv import _core

                    stop = _core.StopFlag()
                try:
                    _run(here, work, chunks, n, True, finish, stop)
                finally:
                    here.shutdown(wait=False, cancel_futures=True)
            else:
                fixed = chunk_size or executor_chunk
                if fixed:
                    chunks = _Chunks(done, fixed, max_chunk, timed=False)
                else:
                    chunks = _Chunks(
                        done,
                        None,
                        executor_max_chunk or max_chunk,
                        timed=True,
                        seconds=EXECUTOR_CHUNK_SECONDS,
                    )
                _run(
                    pool, work, chunks, IN_FLIGHT_PER_WORKER * _worker_threads(pool), chunks.adaptive, finish
                )
        finally:
            bar.close()
    arrays = {k: (v.astype(str) if work.fields[k] in "UT" else v) for k, v in out.items()}
    return GridRun(arrays=arrays, resumed=resumed, computed=total - resumed, dropped=dropped)


def _worker_threads(pool) -> int:
    """The worker threads behind an executor: a Dask cluster's (all its workers' threads, at
    least 1), a pool's ``_max_workers``, else this machine's cores."""
    client = _dask_client_of(pool)
    if client is not None:
        try:
            workers = client.scheduler_info().get("workers", {})
            return max(1, sum(int(w.get("nthreads", 1)) for w in workers.values()))
        except Exception:  # noqa: BLE001 - an answer we cannot read: a safe guess
            return os.cpu_count() or 1
    n = getattr(pool, "_max_workers", None)
    return n if isinstance(n, int) and n > 0 else os.cpu_count() or 1


def _run(pool, work: GridWork, chunks: _Chunks, in_flight: int, timed: bool, finish, stop=None) -> None:
    """Keep ``in_flight`` chunks submitted to ``pool`` and store each as it completes, waiting
    in slices of ``WAIT_SECONDS`` so that Ctrl-C is seen promptly.

    ``timed``: the chunks run through :func:`_timed` and their durations size the next ones.
    ``stop``: a ``flexlv._core.StopFlag`` handed to every chunk (``work.stoppable``) and set on
    any interruption. On an interruption every finished chunk is kept (see the module
    documentation).
    """
    futures: dict = {}
    extra = {} if stop is None else {"stop": stop}
    try:
        while True:
            while len(futures) < in_flight:
                chunk = chunks.next()
                if chunk is None:
                    break
                args = work.arguments(*chunk)
                if timed:
                    f = pool.submit(_timed, work.compute, *args, **extra)
                else:
                    f = pool.submit(work.compute, *args, **extra)
                futures[f] = chunk
            if not futures:
                return
            finished, _ = cf.wait(futures, timeout=WAIT_SECONDS, return_when=cf.FIRST_COMPLETED)
            for f in sorted(finished, key=futures.__getitem__):
                s, e = futures.pop(f)
                result = f.result()
                if timed:
                    result, seconds = result
                    chunks.timed(e - s, seconds)
                finish(s, e, result)
    except BaseException as exc:
        if stop is not None and isinstance(exc, KeyboardInterrupt):
            stop.set()
        for f in futures:
            f.cancel()
        running = [f for f in futures if not f.cancelled()]
        stop = None
        if running and not isinstance(exc, KeyboardInterrupt):
            try:  # after an ordinary error, the running chunks are worth waiting for
                while cf.wait(running, timeout=WAIT_SECONDS).not_done:
                    pass
            except KeyboardInterrupt as ctrl_c:
                stop = ctrl_c
        for f in running:
            if f.done() and not f.cancelled() and f.exception() is None:
                s, e = futures[f]
                try:
                    finish(s, e, f.result()[0] if timed else f.result(), report=False)
                except BaseException:  # noqa: BLE001 - a failing checkpoint write must not hide `exc`
                    pass
        if stop is not None:
            raise stop from exc
        raise
