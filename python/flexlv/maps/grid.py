"""Stability maps over the joint design space (paper §4.1, Figs. 4-10).

:func:`stability_map` is the paper's preset of the vehicle stability map: the critical follower
force ``P0cr L^2/EI`` (its kind, the meeting modes and the frequency at ``P0cr``) on the full
grid ``l1 x kr x ks`` of the jointed beam ``L = EI = m = 1``, as a :class:`flexlv.StabilityMap`
with the axes ``("l1", "kr", "ks")``. Every entry is exactly what
:meth:`flexlv.RitzModel.critical_force` returns for that configuration (the core's batch routine,
parallel inside each chunk).

The grid is cut into chunks of consecutive configurations (C order over ``(l1, kr, ks)``). Each
chunk runs in parallel inside the Rust core (rayon, GIL released); with ``executor=`` the chunks go
to any :class:`concurrent.futures.Executor` instead — Dask distributed (a ``Client``, its
``get_executor()`` or a scheduler address) is the supported cluster engine. Finished chunks are
appended to a checkpoint file, so an interrupted sweep rerun with the same arguments computes only
what is missing. The chunking, executors, checkpoint and Ctrl-C handling are :mod:`flexlv._work`,
shared with :func:`flexlv.vehicle_stability_map` and :func:`flexlv.dispersions`.

Examples
--------
>>> import numpy as np, flexlv
>>> m = flexlv.stability_map(l1=[0.2, 0.8], kr=np.logspace(0, 4, 9), ks=np.logspace(2, 4, 5))
>>> m.p0cr.shape
(2, 9, 5)
>>> m.counts(0)                                              # doctest: +SKIP
{'flutter 1-2': 42, 'divergence': 3}
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import logging

import numpy as np

import flexlv
from flexlv import _core
from flexlv._progress import check_progress
from flexlv._validate import as_finite_float, as_int, as_real_array
from flexlv._work import (
    CHUNK_SECONDS,
    DEFAULT_CHUNK_SIZE,
    check_checkpoint,
    check_executor,
    run_grid,
)
from flexlv.maps.paths import PAPER_AXES
from flexlv.maps.result import MapConvergence, StabilityMap
from flexlv.maps.vehicle_grid import kinds_of, map_header, map_of, map_work
from flexlv.structure.beam import FrequencySweep, JointedBeam, critical_force_points
from flexlv.structure.ritz import monitored

__all__ = [
    "StabilityMap",
    "MapConvergence",
    "stability_map",
    "frequency_sweep",
    "check_map_arguments",
    "compute_chunk",
    "MAX_CONFIGURATIONS",
    "CHUNK_SECONDS",
    "DEFAULT_CHUNK_SIZE",
]

log = logging.getLogger(__name__)

#: Most configurations of one map (the core's batch bound).
MAX_CONFIGURATIONS: int = _core.MAX_BATCH
#: Longest failure reason kept per configuration (characters).
MAX_REASON = 400

# the per-point arrays of a chunk (checkpoint records hold exactly these)
_DTYPES = {"p0": "f8", "kind": "i1", "mode_a": "i2", "mode_b": "i2", "frequency": "f8"}
_FIELD_DTYPES = {**_DTYPES, "error": "U"}
_FILL = {"p0": np.nan, "kind": _core.CODE_FAILED, "mode_a": 0, "mode_b": 0, "frequency": np.nan, "error": ""}


# ----------------------------------------------------------------------------------------------
# validation
# ----------------------------------------------------------------------------------------------
def _axis(name: str, values) -> np.ndarray:
    a = as_real_array(name, values)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name} is empty; needs at least one value")
    if a.size > MAX_CONFIGURATIONS:
        raise ValueError(f"{name} has {a.size} values; allowed: at most {MAX_CONFIGURATIONS}")
    return np.ascontiguousarray(a)


def _axes(l1, kr, ks) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The three axes, every value checked by the core's own rule (the same message as
    :class:`flexlv.JointedBeam`)."""
    a1, ar, as_ = _axis("l1", l1), _axis("kr", kr), _axis("ks", ks)
    ok_l1, ok_k = 0.5, 1.0
    for v in np.unique(a1):
        _core.JointedBeam(float(v), ok_k, ok_k)
    for v in np.unique(ar):
        _core.JointedBeam(ok_l1, float(v), ok_k)
    for v in np.unique(as_):
        _core.JointedBeam(ok_l1, ok_k, float(v))
    return a1, ar, as_


def check_map_arguments(l1, kr, ks, n_modes=8, n_monitor=_core.DEFAULT_N_MONITOR, chunk_size=None):
    """Validated ``(l1, kr, ks, n_modes, n_monitor, chunk_size)`` of :func:`stability_map`.

    Raises
    ------
    ValueError, TypeError
        Naming the parameter and its allowed range.
    """
    a1, ar, as_ = _axes(l1, kr, ks)
    n = as_int("n_modes", n_modes, 1, _core.MAX_MODES)
    nm = monitored(n_monitor, n)
    cs = None if chunk_size is None else as_int("chunk_size", chunk_size, 1, MAX_CONFIGURATIONS)
    total = a1.size * ar.size * as_.size
    if total > MAX_CONFIGURATIONS:
        raise ValueError(
            f"l1, kr, ks: the grid has {total} configurations; allowed: at most {MAX_CONFIGURATIONS} per map"
        )
    return a1, ar, as_, n, nm, cs


def _map_key(l1, kr, ks, n_modes: int, n_monitor: int) -> str:
    h = hashlib.sha256()
    for a in (l1, kr, ks):
        h.update(np.asarray(a, dtype="<f8").tobytes())
        h.update(b"|")
    p0_max, rel_tol = _core.DEFAULT_P0_MAX, _core.DEFAULT_REL_TOL
    h.update(f"{n_modes}|{n_monitor}|{p0_max!r}|{rel_tol!r}|{flexlv.__version__}".encode())
    return h.hexdigest()


# ----------------------------------------------------------------------------------------------
# the unit of work (module level so that it pickles for process pools and Dask)
# ----------------------------------------------------------------------------------------------
def compute_chunk(l1: np.ndarray, kr: np.ndarray, ks: np.ndarray, n_modes: int, n_monitor: int) -> dict:
    """P0cr of the configurations ``(l1[i], kr[i], ks[i])``: one call of the parallel core.

    Returns the arrays of :func:`flexlv.critical_force_points` as a dict of plain arrays (it
    travels to and from executors), with ``error`` as a unicode array (``""`` where the
    configuration has a result; a failed configuration has code ``KIND_FAILED`` and its reason).
    Safe in forked child processes.
    """
    r = critical_force_points(l1, kr, ks, n_modes=n_modes, n_monitor=n_monitor)
    out = {k: np.array(getattr(r, k), dtype=_DTYPES[k]) for k in _DTYPES}
    out["error"] = np.array([e[:MAX_REASON] for e in r.error], dtype=str)
    return out


# ----------------------------------------------------------------------------------------------
# the public entry point
# ----------------------------------------------------------------------------------------------
def stability_map(
    l1,
    kr,
    ks,
    n_modes: int = 8,
    n_monitor: int = _core.DEFAULT_N_MONITOR,
    executor: cf.Executor | str | None = None,
    progress="auto",
    checkpoint=None,
    chunk_size: int | None = None,
) -> StabilityMap:
    """Critical follower force on the full grid ``l1 x kr x ks`` (paper §4.1, Figs. 7-10).

    Parameters
    ----------
    l1 : array_like, 1-D
        Joint positions from the nose, ``0.01 <= l1 <= 0.99`` (``_core.MIN_L1``).
    kr, ks : array_like, 1-D
        Rotational and shear joint stiffnesses, ``1e-6 <= k <= 1e12`` (the core's
        ``MIN_STIFFNESS``, ``MAX_STIFFNESS``; usually log-spaced). At most
        ``MAX_CONFIGURATIONS`` configurations in all.
    n_modes : int, optional
        Ritz modes N (paper: 8), ``1 <= n_modes <= MAX_MODES`` (100).
    n_monitor : int, optional
        Monitored frequencies (paper: 4), ``1 <= n_monitor <= n_modes``.
    executor : concurrent.futures.Executor, distributed.Client or str, optional
        Where the chunks run. ``None`` (default): in this process, each chunk parallel in the
        Rust core. Any executor with ``submit`` works (thread/process pools,
        ``distributed.Client(...).get_executor()``), as do a ``distributed.Client`` and a Dask
        scheduler address ``"tcp://host:port"`` (a client opened and closed by this call); flexlv
        must be importable on the workers. A scheduler that does not answer, or a cluster with no
        worker, within ``flexlv._work.CLUSTER_TIMEOUT`` s raises ``TimeoutError``.
    progress : bool, "auto" or callable, optional
        A tqdm bar (``True``; ``"auto"``: only when stderr is a terminal), nothing (``False``),
        or a callable ``progress(n_done, n_total)`` called after each finished chunk (counts in
        configurations; an exception it raises interrupts the sweep like Ctrl-C would).
    checkpoint : path-like, optional
        File to which every finished chunk is appended. If it exists and was written for the
        same arguments, its chunks are reused and only the missing ones are computed; a file
        written for other arguments raises ``ValueError``. The file is kept afterwards.
    chunk_size : int, optional
        Configurations per chunk, ``1 <= chunk_size``. Default: with an executor 256; in this
        process the chunks adapt to last about ``CHUNK_SECONDS`` so that Ctrl-C stops the sweep
        within a fraction of a second, keeping (and checkpointing) every finished chunk.

    Returns
    -------
    StabilityMap
        Stable up to ``p0_max`` is the outcome "none" (``p0cr = inf``); a configuration whose
        solve failed is "failed" with its reason in ``error``, counted in :meth:`StabilityMap.summary`
        and drawn apart on the plots.

    Raises
    ------
    ValueError, TypeError
        Bad axes (not 1-D, empty, non-finite, out of the core's range) or options, before any
        work starts and before the checkpoint file is created.
    TimeoutError
        A Dask scheduler that does not answer, or a cluster with no worker (see ``executor``),
        before the checkpoint file is opened.
    KeyboardInterrupt
        On Ctrl-C, within a fraction of a second, after every chunk finished by then was
        checkpointed (the running ones are abandoned). Any other exception (a failed executor
        task, a raising ``progress``) is re-raised after the running chunks finished and every
        finished chunk was checkpointed.
    """
    a1, ar, as_, n, nm, cs = check_map_arguments(l1, kr, ks, n_modes, n_monitor, chunk_size)
    check_executor(executor)
    check_progress(progress)
    ckpt_path = check_checkpoint(checkpoint)  # every argument is checked before the file is touched
    total = a1.size * ar.size * as_.size
    shape = (a1.size, ar.size, as_.size)
    L, R, S = (g.ravel() for g in np.meshgrid(a1, ar, as_, indexing="ij"))

    def arguments(s: int, e: int) -> tuple:
        return L[s:e].copy(), R[s:e].copy(), S[s:e].copy(), n, nm

    run = run_grid(
        # compute_chunk looked up now, so that a replaced compute_chunk is used
        map_work(compute_chunk, arguments, total, _FIELD_DTYPES, _FILL, n),
        executor=executor,
        progress=progress,
        checkpoint=ckpt_path,
        header=map_header(_map_key(a1, ar, as_, n, nm), shape, n, nm),
        chunk_size=cs,
        max_chunk=DEFAULT_CHUNK_SIZE * 16,
        unit="config",
        desc="stability map",
    )
    out = run.arrays
    kind = kinds_of(out["kind"])
    found = (kind == "flutter") | (kind == "divergence")
    failed = kind == "failed"
    return map_of(
        run,
        shape,
        kind,
        thrust=np.where(failed, np.nan, out["p0"]),
        frequency=np.where(found, out["frequency"], np.nan),
        thrust_max=np.where(failed, np.nan, _core.DEFAULT_P0_MAX),
        names=PAPER_AXES,
        values=(a1, ar, as_),
        n_modes=n,
        n_monitor=nm,
        thrust_unit="EI/L^2",
        frequency_unit="omega_1(0)",
    )


# ----------------------------------------------------------------------------------------------
# one configuration: frequencies versus P0 (Figs. 4-6)
# ----------------------------------------------------------------------------------------------
def frequency_sweep(
    l1: float,
    kr: float,
    ks: float,
    n_modes: int = 8,
    n_monitor: int = _core.DEFAULT_N_MONITOR,
    p0_max: float | None = None,
    n_points: int = 400,
) -> FrequencySweep:
    """Frequencies ``omega / omega_1(0)`` versus P0 for one configuration (paper Figs. 4-6).

    Parameters
    ----------
    l1, kr, ks : float
        The configuration (see :class:`flexlv.JointedBeam`).
    n_modes, n_monitor : int, optional
        Ritz modes and monitored frequencies.
    p0_max : float, optional
        End of the sweep; default ``1.15 * P0cr`` (or 200 if the outcome is "none").
    n_points : int, optional
        Number of forces, ``2 <= n_points <= 100000``.

    Returns
    -------
    FrequencySweep
        With ``critical`` set to the critical force of the configuration; ``.plot()`` draws it.
    """
    model = JointedBeam(l1, kr, ks).ritz(n_modes)
    npts = as_int("n_points", n_points, 2, 100_000)
    nm = as_int("n_monitor", n_monitor, 1, model.n)
    top = None
    if p0_max is not None:
        top = as_finite_float(
            "p0_max", p0_max, 0.0, _core.P0_LIMIT, f"0 < p0_max <= {_core.P0_LIMIT:g}", open_lo=True
        )
    crit = model.critical_force(n_monitor=nm)
    if top is None:
        top = 1.15 * crit.p0 if crit.found else 200.0
    s = model.sweep(np.linspace(0.0, top, npts))
    return FrequencySweep(p0=s.p0, frequencies=s.frequencies, critical=crit)
