"""Monte Carlo dispersions of the pitch loop: the stability of each dispersed vehicle and loop at
frozen flight points (thrust ``p0``), with no notch, a fixed notch and the adaptive notch.

For each sample the nominal :class:`~flexlv.PitchLoop` is rebuilt with its vehicle (any
:class:`~flexlv.Vehicle`) dispersed field by field (paths such as ``"segments[1].ei"``,
``"joints[0].kr"``, ``"point_masses[0].mass"``) and its own parameters dispersed (``damping``,
``x_imu``, ``tau``, ``force_per_rad``, ``kp``, ``kd``, ``ki``, the rigid coefficients; see
:mod:`flexlv.dispersions.parameters`); the parameters not dispersed stay nominal. A sample whose
draw is unphysical is not clipped: it is *failed*, with the reason. At each ``p0`` (N):

* ``"none"``: the closed-loop eigenvalues without notch;
* ``"fixed"``: with a fixed notch at the *nominal* vehicle's bending frequency at that ``p0``
  (the notch a designer tunes on the nominal model);
* ``"adaptive"``: the loop is simulated for ``t_end`` s with the FRLS notch started at that same
  nominal frequency; the linear analysis with the notch fixed at its converged (final) frequency
  confirms it. Stable = the simulation did not diverge and the analysis is stable.

Stable means every closed-loop eigenvalue of the sampled loop inside the unit circle,
``max |z| < 1``; the worst growth rate is ``Re(fs ln z)`` of the largest ``|z|`` and its frequency
``|Im(fs ln z)| / 2 pi``.

Work is cut into chunks of consecutive samples, run, checkpointed and interrupted by
:mod:`flexlv._work` (as the stability maps are). A chunk is one core call
(``flexlv._core.dispersions_batch``): the core builds each sample's vehicle, Ritz model,
elastic models and loop from its factors and runs the analyses and the adaptive run, with no
Python per sample; the failure reasons come back once each, the samples pointing at them by
code. Each sample depends only on its own factors, so the dataset is the same, bit for bit,
whatever the executor, the chunking or a resume.
"""

from __future__ import annotations

import functools
import hashlib
import json
import logging
import os
import time
from typing import Any

import numpy as np

from flexlv._progress import check_progress
from flexlv._validate import as_finite_float, as_int, as_real_array
from flexlv._work import GridWork, check_checkpoint, check_executor, run_grid
from flexlv.control.operating_point import ThrustOverflowError
from flexlv.dispersions.parameters import SAMPLING, Target, check_parameters, describe, draw_factors, units_of
from flexlv.maps.paths import structure_json, vehicle_from_json

__all__ = ["dispersions", "compute_samples", "NOTCHES", "loop_spec", "critical_thrust"]

log = logging.getLogger(__name__)

#: The notch options and their meaning.
NOTCHES = ("none", "fixed", "adaptive")
#: Samples per chunk on an executor by default: ``None``, sized by measured time (about
#: ``flexlv._work.EXECUTOR_CHUNK_SECONDS`` per chunk on a worker; in this process about
#: ``flexlv._work.CHUNK_SECONDS``).
DEFAULT_CHUNK_SIZE = None
#: Most samples per chunk in this process.
MAX_CHUNK_SIZE = 256
#: Most samples per chunk on an executor.
MAX_EXECUTOR_CHUNK = 8192
#: Largest n_samples * len(p0s) * len(notches) accepted (a bound on the result's memory).
MAX_CASES = 10**8
_RIGID = ("a1", "a2", "a3", "a4", "a5", "a6", "b1", "b2")

_VARIABLES = {
    "stable": ("1", "closed loop stable: every eigenvalue of the sampled loop inside the unit circle"),
    "growth_rate": ("1/s", "largest growth rate Re(fs ln z) of the closed-loop eigenvalues"),
    "growth_frequency": ("Hz", "frequency |Im(fs ln z)|/2pi of the eigenvalue with the largest growth rate"),
    "notch_frequency": (
        "Hz",
        "notch centre analysed: nominal bending frequency (fixed), converged FRLS estimate (adaptive), NaN (none)",
    ),
    "bending_frequency": ("Hz", "first bending frequency of the open-loop elastic model at p0"),
    "structural_growth": ("1/s", "largest real part of the open-loop elastic poles at p0"),
    "diverged": ("1", "the adaptive-notch time simulation left the divergence bound (False for the others)"),
    "gain_margin_db": ("dB", "upper rigid gain margin of the loop (PitchLoop.margins; +inf: none)"),
    "phase_margin_deg": ("deg", "rigid phase margin of the loop (PitchLoop.margins; NaN: no crossover)"),
    "delay_margin_s": ("s", "delay margin PM/(2 pi f_c) of the loop (PitchLoop.margins)"),
    "failed": ("1", "a numerical failure for this sample (see `error`); its other values are NaN/False"),
    "error": ("", "the failure's message, empty if none"),
}


# ----------------------------------------------------------------------------------------------
# the loop as plain data (sent to workers)
# ----------------------------------------------------------------------------------------------
def loop_spec(loop) -> dict:
    """The nominal loop as a JSON-serialisable dict: its vehicle (any, in SI), loop settings and
    rigid coefficients."""
    from flexlv.control.loop import PitchLoop
    from flexlv.dynamics.vehicle import Vehicle

    if not isinstance(loop, PitchLoop):
        raise TypeError(f"loop must be a flexlv.PitchLoop, got {type(loop).__name__}")
    v = loop.vehicle
    if not isinstance(v, Vehicle) or getattr(loop, "_elastic", None) is not None:
        raise ValueError("loop must be built on a flexlv.Vehicle (not a user elastic model) to be dispersed")
    if loop.per_channel or loop.filters.adaptive is not None:
        raise ValueError(
            "loop: the dispersions carry one roll-off and one notch on both channels; allowed: "
            "filters=FilterChain(rolloff, notch) without fixed notches, per-channel chains or an "
            "adaptive cascade"
        )
    rigid = loop.rigid
    x_imu = v.x_imu if loop.x_imu is None else loop.x_imu
    x_force = v.x_force if loop.x_force is None else loop.x_force
    return {
        "vehicle": {**structure_json(v), "x_imu": float(x_imu), "x_force": float(x_force)},
        "loop": {
            "n_modes": loop.n_modes,
            "damping": np.broadcast_to(loop.damping, (loop.n_modes,)).tolist(),
            "fs": loop.fs,
            "kp": loop.kp,
            "kd": loop.kd,
            "ki": loop.ki,
            "tau": loop.tau,
            "rate_limit": loop.rate_limit,
            "deflection_limit": loop.deflection_limit,
            "rolloff_hz": None if loop.rolloff_hz is None else float(loop.rolloff_hz),
            "rolloff_damping": loop.rolloff_damping,
            "delay_samples": loop.delay_samples,
            "notch_bandwidth": loop.notch_bandwidth,
            "forgetting": loop.forgetting,
            "force_per_rad": loop.force_per_rad,
            "divergence_bound": loop.divergence_bound,
            **(
                {}
                if loop.tau is not None
                else {
                    "actuator_frequency": loop.actuator.frequency,
                    "actuator_damping": loop.actuator.damping,
                }
            ),
        },
        "rigid": {k: float(getattr(rigid, k)) for k in _RIGID},
    }


def critical_thrust(loop) -> float:
    """The (damped) critical thrust of the loop's elastic model, N."""
    return float(loop.critical_thrust())


def _nominal(spec: dict, target: Target) -> float:
    """The nominal value of a dispersed quantity."""
    where, name = target
    if where == "loop":
        return (
            float(spec["loop"]["damping"][0])
            if name == "damping"
            else float(spec["vehicle" if name == "x_imu" else "loop"][name])
        )
    if where == "rigid":
        return float(spec["rigid"][name])
    lst, i, f = name.split("[")[0], int(name.split("[")[1].split("]")[0]), name.split(".")[-1]
    return float(spec["vehicle"][lst][i][f])


def _build_loop(spec: dict, targets: dict, factors: dict):
    """The dispersed loop of one sample: each name's ``targets`` scaled by its factor.

    Raises ValueError/TypeError (naming the field) for an unphysical sample."""
    from flexlv.control.loop import PitchLoop
    from flexlv.control.pitch import RigidPitch

    vs: dict[str, Any] = {
        k: (v if not isinstance(v, list) else [dict(x) for x in v]) for k, v in spec["vehicle"].items()
    }
    ls = dict(spec["loop"])
    rs = dict(spec["rigid"])
    ls["damping"] = list(ls["damping"])
    for name, f in factors.items():
        for where, key in targets[name]:
            if where == "vehicle":
                lst, i, fld = key.split("[")[0], int(key.split("[")[1].split("]")[0]), key.split(".")[-1]
                vs[lst][i][fld] *= f
            elif where == "rigid":
                rs[key] *= f
            elif key == "damping":
                ls["damping"] = [z * f for z in ls["damping"]]
            elif key == "x_imu":
                vs["x_imu"] *= f
            else:
                ls[key] *= f
    vehicle = vehicle_from_json(vs)
    return PitchLoop.from_settings(
        vehicle, rigid=RigidPitch(**rs), x_imu=vs["x_imu"], x_force=vs["x_force"], **ls
    )


@functools.lru_cache(maxsize=4)
def _nominal_loop(spec_json: str):
    """The nominal loop of a spec (kept per process: a worker builds it once per run)."""
    return _build_loop(json.loads(spec_json), {}, {})


def _columns(names: tuple, targets: dict) -> list:
    """What each factor column scales, as the core takes it: ``(list, index, field)``."""
    out = []
    for name in names:
        col = []
        for where, key in targets[name]:
            if where == "vehicle":
                lst, i, fld = key.split("[")[0], int(key.split("[")[1].split("]")[0]), key.split(".")[-1]
                col.append((lst, i, fld))
            else:
                col.append((where, 0, key))
        out.append(col)
    return out


# ----------------------------------------------------------------------------------------------
# one chunk of samples (runs on any worker)
# ----------------------------------------------------------------------------------------------
def compute_samples(
    spec: dict,
    targets: dict,
    names: tuple,
    factors: np.ndarray,
    p0s: np.ndarray,
    notches: tuple,
    nominal_frequency: np.ndarray,
    t_end: float,
    stop=None,
) -> dict:
    """All cases of a chunk of samples in one core call: arrays with leading dimension
    ``len(factors)``.

    ``factors`` (k, len(names)); ``targets``: what each name changes; ``nominal_frequency``
    (len(p0s),): the nominal loop's bending frequency at each p0, where the fixed notch sits and
    the adaptive one starts. A sample whose factors make the vehicle or loop unphysical, or
    whose computation fails, is marked ``failed``; ``error`` holds a code per sample (0: none,
    ``c``: ``error_messages[c - 1]``, the chunk's distinct reasons). ``stop``: a
    ``flexlv._core.StopFlag``; set, the call stops between samples (``KeyboardInterrupt``).
    """
    from flexlv import _core
    from flexlv.control.margins import criteria_or_default

    loop = _nominal_loop(json.dumps(spec, sort_keys=True))
    probe = loop.notch_f0 if loop.notch_f0 is not None else loop.fs / 4
    b = _core.dispersions_batch(
        loop.config("adaptive", probe),
        loop.vehicle._structure,
        loop.n_modes,
        [float(z) for z in spec["loop"]["damping"]],
        float(spec["vehicle"]["x_imu"]),
        float(spec["vehicle"]["x_force"]),
        _columns(names, targets),
        np.ascontiguousarray(factors, dtype=float).reshape(len(factors), len(names)),
        [float(p) for p in p0s],
        list(notches),
        [float(f) for f in nominal_frequency],
        float(t_end),
        criteria_or_default(None),
        stop,
    )
    return {
        "stable": b.stable,
        "growth_rate": b.growth_rate,
        "growth_frequency": b.growth_frequency,
        "notch_frequency": b.notch_frequency,
        "diverged": b.diverged,
        "bending_frequency": b.bending_frequency,
        "structural_growth": b.structural_growth,
        "gain_margin_db": b.gain_margin_db,
        "phase_margin_deg": b.phase_margin_deg,
        "delay_margin_s": b.delay_margin_s,
        "failed": b.failed,
        "error": b.reason_code,
        "error_messages": np.array(b.reasons, dtype=str) if b.reasons else np.zeros(0, dtype="<U1"),
    }


# ----------------------------------------------------------------------------------------------
# validation
# ----------------------------------------------------------------------------------------------
def _check_p0s(p0s, p0_limit: float) -> np.ndarray:
    a = as_real_array("p0s", p0s)  # bool, str, complex, object: TypeError naming p0s
    if a.ndim == 0:
        a = a.reshape(1)
    if a.ndim != 1 or a.size == 0:
        raise ValueError(f"p0s must be a non-empty 1-D array of thrusts in N, got shape {a.shape}")
    if not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > p0_limit):
        raise ValueError(
            f"p0s = {a!r} is out of range; allowed: 0 <= p0 <= {p0_limit:.6g} N "
            "(the core's thrust limit P0_LIMIT times EI/L^2 of the nominal vehicle)"
        )
    if len(np.unique(a)) != a.size:
        raise ValueError("p0s has repeated values; allowed: distinct thrusts")
    return a


def _check_notches(notches) -> tuple:
    if isinstance(notches, str) or not hasattr(notches, "__iter__"):
        raise TypeError(f"notches must be a sequence of {NOTCHES}, got {notches!r}")
    out = tuple(notches)
    if not out:
        raise ValueError(f"notches is empty; allowed: a non-empty subset of {NOTCHES}")
    for n in out:
        if not isinstance(n, str) or n not in NOTCHES:
            raise ValueError(f"notches: {n!r} is not a notch option; allowed: {', '.join(NOTCHES)}")
    if len(set(out)) != len(out):
        raise ValueError(f"notches has repeated options: {out!r}")
    return out


# ----------------------------------------------------------------------------------------------
# the public entry point
# ----------------------------------------------------------------------------------------------
def dispersions(
    loop,
    parameters,
    n_samples: int,
    p0s,
    notches=NOTCHES,
    seed: int = 0,
    executor=None,
    checkpoint=None,
    progress="auto",
    *,
    sampling: str = "lhs",
    t_end: float = 2.0,
    chunk_size: int | None = None,
):
    """Monte Carlo stability of the pitch loop over dispersed structure and control.

    Parameters
    ----------
    loop : flexlv.PitchLoop
        The nominal loop (built on a :class:`flexlv.Vehicle`); its controller gains are kept.
    parameters : mapping
        Parameter name -> any frozen continuous ``scipy.stats`` distribution of the **factor** on
        its nominal value, e.g. ``{"segments[1].ei": norm(1.0, 0.05), "joints[0].kr":
        uniform(0.5, 1.0), "tau": lognorm(0.1)}``. Names: vehicle field paths (as the axes of
        :func:`flexlv.vehicle_stability_map`), the loop's ``damping``, ``x_imu``, ``tau``,
        ``force_per_rad``, ``kp``, ``kd``, ``ki``, ``a1`` ... ``b2``, and the short names ``ei``,
        ``mass_per_length`` (every segment) and ``kr``, ``ks`` (a vehicle of one joint); see
        :mod:`flexlv.dispersions.parameters`. A draw that makes the vehicle or the loop
        unphysical (EI <= 0, the IMU off the vehicle, ...) is never clipped: that sample is
        ``failed`` with its reason in ``error``, and counted apart.
    n_samples : int
        Number of samples, ``1 <= n_samples <= 10**7``.
    p0s : array_like
        Thrusts (flight points) in N, distinct, ``0 <= p0 <= P0_LIMIT EI/L^2`` of the nominal
        vehicle (the core's thrust limit, 1e7 in units of EI/L^2).
    notches : sequence of str
        A non-empty subset of ``("none", "fixed", "adaptive")``, in the order wanted.
    seed : int
        Seed of the sampling plan, ``0 <= seed < 2**63``.
    executor : None, concurrent.futures.Executor, distributed.Client or str
        ``None``: in this process on all cores (threads; the core releases the GIL). An Executor
        (thread or process pool, ``distributed.Client.get_executor()``), a
        ``distributed.Client`` or a scheduler address ``"tcp://host:port"`` (a client opened and
        closed by this call): the chunks run there (flexlv must be importable on its workers).
        A scheduler that does not answer, or a cluster with no worker answering, within ``flexlv._work.CLUSTER_TIMEOUT`` s
        fails with ``TimeoutError``.
    checkpoint : path-like, optional
        File to which each finished chunk is appended; a rerun with the same arguments computes
        only the missing samples (a file written for other arguments raises ``ValueError``).
    progress : bool, "auto" or callable
        A tqdm bar (``True``; ``"auto"``: when stderr is a terminal), nothing, or
        ``progress(n_done, n_total)`` in samples.
    sampling : {"lhs", "random"}
        Latin hypercube (default) or plain random sampling.
    t_end : float
        Length of the adaptive-notch simulation, s, ``0 < t_end <= 60``.
    chunk_size : int, optional
        Samples per chunk, ``1 <= chunk_size <= 10**6``. Default: sized by measured time, about
        2 s of a worker per chunk on an executor (``flexlv._work.EXECUTOR_CHUNK_SECONDS``, at
        most ``MAX_EXECUTOR_CHUNK`` samples), about 0.2 s in this process (at most
        ``MAX_CHUNK_SIZE``, and at most ``chunk_size`` if given). With an executor a given
        ``chunk_size`` fixes the size. Ctrl-C stops the run within a second whatever the size
        (in this process the core call stops between samples).

    Returns
    -------
    xarray.Dataset
        Dims ``sample``, ``p0``, ``notch``; variables ``stable``, ``growth_rate``,
        ``growth_frequency``, ``notch_frequency``, ``diverged`` (sample, p0, notch),
        ``bending_frequency``, ``structural_growth`` (sample, p0), ``failed``, ``error``
        (sample); the drawn factors as coordinates on ``sample``; units and descriptions as
        attributes. ``ds.dispersions.stable_probability()`` and ``ds.dispersions.plot()``
        summarise it.

    Raises
    ------
    ValueError, TypeError
        Any bad argument, before any work (and before a checkpoint file is created).
    TimeoutError
        A Dask scheduler or cluster that does not answer (see ``executor``), before the
        checkpoint file is opened.
    KeyboardInterrupt
        On Ctrl-C, within a fraction of a second, after every chunk finished by then was
        checkpointed (the running ones are abandoned). Any other exception (a failed executor
        task, a raising ``progress``) is re-raised after the running chunks finished and every
        finished chunk was checkpointed.
    """
    from flexlv import _core

    spec = loop_spec(loop)
    params = check_parameters(parameters, loop.vehicle)
    n = as_int("n_samples", n_samples, 1, 10**7)
    p0 = _check_p0s(p0s, _core.P0_LIMIT * loop.vehicle.force_scale)
    nt = _check_notches(notches)
    seed = as_int("seed", seed, 0, 2**63 - 1)
    if not isinstance(sampling, str) or sampling not in SAMPLING:
        raise ValueError(f"sampling = {sampling!r} is not a sampling plan; allowed: {', '.join(SAMPLING)}")
    t_end = as_finite_float("t_end", t_end, 0.0, 60.0, "0 < t_end <= 60 s", open_lo=True)
    cs = None if chunk_size is None else as_int("chunk_size", chunk_size, 1, 10**6)
    check_executor(executor)
    check_progress(progress)
    if n * p0.size * len(nt) > MAX_CASES:
        raise ValueError(
            f"n_samples * len(p0s) * len(notches) = {n * p0.size * len(nt)} is out of range; "
            f"allowed: <= {MAX_CASES}"
        )
    ckpt_path = check_checkpoint(checkpoint)
    factors = draw_factors(params, n, seed, sampling)
    names = tuple(params)
    targets = {k: [list(t) for t in v[1]] for k, v in params.items()}
    nominal = _nominal_loop(json.dumps(spec, sort_keys=True))
    try:
        f_nom = np.array([nominal.bending_frequency(float(p)) for p in p0])
    except ThrustOverflowError as e:
        raise e.renamed("p0s") from None
    args = (p0, nt, f_nom, t_end)

    def arguments(s: int, e: int) -> tuple:
        return (spec, targets, names, factors[s:e].copy(), *args)

    template = _empty(1, p0.size, len(nt))
    work = GridWork(
        compute=compute_samples,
        arguments=arguments,
        total=n,
        fields={k: "T" if k == "error" else v.dtype.str for k, v in template.items()},
        fill={k: "" if k == "error" else v.flat[0] for k, v in template.items()},
        shapes={k: v.shape[1:] for k, v in template.items()},
        stoppable=True,
    )
    header = {
        "key": _key(spec, targets, names, factors, p0, nt, t_end),
        "shape": [n, int(p0.size), len(nt)],
        "n_modes": spec["loop"]["n_modes"],
        "kind": "dispersions",
    }
    started = time.perf_counter()
    run = run_grid(
        work,
        executor=executor,
        progress=progress,
        checkpoint=ckpt_path,
        header=header,
        chunk_size=cs,
        max_chunk=MAX_CHUNK_SIZE,
        executor_chunk=DEFAULT_CHUNK_SIZE,
        executor_max_chunk=MAX_EXECUTOR_CHUNK,
        threads=os.cpu_count() or 1,
        unit="sample",
        desc="dispersions",
    )
    out, resumed = run.arrays, run.resumed
    log.info("dispersions: %d samples (%d resumed) in %.2f s", n, resumed, time.perf_counter() - started)
    return _dataset(out, params, names, factors, p0, nt, spec, seed, sampling, t_end, f_nom, resumed, targets)


def _key(spec, targets, names, factors, p0, notches, t_end) -> str:
    h = hashlib.sha256()
    h.update(
        json.dumps(
            {"spec": spec, "targets": targets, "names": names, "notches": notches, "t_end": t_end},
            sort_keys=True,
        ).encode()
    )
    h.update(np.ascontiguousarray(factors).tobytes())
    h.update(np.ascontiguousarray(p0).tobytes())
    return h.hexdigest()


def _empty(n: int, n_p: int, n_n: int) -> dict:
    margins = {
        k: np.full((n, n_p, n_n), np.nan) for k in ("gain_margin_db", "phase_margin_deg", "delay_margin_s")
    }
    return (
        {
            "stable": np.zeros((n, n_p, n_n), dtype=bool),
            "growth_rate": np.full((n, n_p, n_n), np.nan),
            "growth_frequency": np.full((n, n_p, n_n), np.nan),
            "notch_frequency": np.full((n, n_p, n_n), np.nan),
            "diverged": np.zeros((n, n_p, n_n), dtype=bool),
            "bending_frequency": np.full((n, n_p), np.nan),
            "structural_growth": np.full((n, n_p), np.nan),
        }
        | margins
        | {"failed": np.zeros(n, dtype=bool), "error": np.zeros(n, dtype=np.uint32)}
    )


def _dataset(out, params, names, factors, p0, notches, spec, seed, sampling, t_end, f_nom, resumed, targets):
    import xarray as xr

    import flexlv
    from flexlv.dispersions.probability import register_accessor

    register_accessor()
    dims3, dims2 = ("sample", "p0", "notch"), ("sample", "p0")
    data = {}
    for k, v in out.items():
        dims = dims3 if v.ndim == 3 else dims2 if v.ndim == 2 else ("sample",)
        units, desc = _VARIABLES[k]
        data[k] = xr.Variable(
            dims,
            np.array(v.tolist(), dtype=str) if k == "error" else v,
            {"units": units, "description": desc},
        )
    coords = {
        "sample": ("sample", np.arange(len(factors)), {"description": "sample index of the sampling plan"}),
        "p0": ("p0", p0, {"units": "N", "description": "thrust (follower force) of the frozen flight point"}),
        "notch": ("notch", np.array(notches), {"description": "notch option: none, fixed or adaptive"}),
        "nominal_bending_frequency": (
            "p0",
            f_nom,
            {
                "units": "Hz",
                "description": "bending frequency of the nominal loop: the fixed notch, the adaptive start",
            },
        ),
    }
    for j, name in enumerate(names):
        units, desc = units_of(name)
        coords[name] = (
            "sample",
            factors[:, j],
            {
                "units": "1",
                "description": f"factor on the nominal {desc} ({units})",
                "nominal": float(_nominal(spec, tuple(targets[name][0]))),
                "nominal_units": units,
                "changes": ", ".join(t[1] for t in targets[name]),
                "distribution": describe(params[name][0]),
            },
        )
    attrs = {
        "title": "flexlv dispersions: Monte Carlo stability of the pitch loop",
        "flexlv_version": flexlv.__version__,
        "seed": int(seed),
        "sampling": sampling,
        "t_end": float(t_end),
        "t_end_units": "s",
        "parameters": ", ".join(names),
        "resumed_samples": int(resumed),
        "failed_samples": int(np.count_nonzero(out["failed"])),
        "loop": json.dumps(spec, sort_keys=True),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)
