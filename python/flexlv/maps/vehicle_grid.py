"""Stability maps over any parameter of a :class:`flexlv.Vehicle`.

``vehicle_stability_map(vehicle, {"joints[0].kr": values, "joints[1].kr": values})`` computes the
critical thrust on the grid of every combination of the given values (SI units of the field, any
spacing: log or linear), with the vehicle's other properties unchanged. A parameter is named by
its path (:mod:`flexlv.maps.paths`): ``segments[i].length | ei | mass_per_length``,
``joints[i].kr | ks | cr | cs``, ``point_masses[i].x | mass | inertia``, and the direction
control's ``control.gain`` and ``control.sensor_x`` (:class:`flexlv.DirectionControl`, docs/theory.md
§10). Every entry is what :meth:`flexlv.Vehicle.critical_thrust` returns for that vehicle
(undamped, or damped with modal ``damping`` ratios and the joint dashpots; under the point's
direction control if the map has one). The result is a :class:`flexlv.StabilityMap`.

The chunking, the executors (thread and process pools, Dask), the checkpoint and resume and the
Ctrl-C handling are :mod:`flexlv._work`'s, as for :func:`flexlv.stability_map`: in this process
chunks of consecutive grid points (C order over the parameters) sized by their measured duration
(about ``flexlv._work.CHUNK_SECONDS`` each), every finished chunk appended to the checkpoint, so
an interrupted map rerun with the same arguments computes only what is missing.

Examples
--------
>>> import numpy as np, flexlv
>>> v = flexlv.Vehicle([flexlv.Segment(8.0, 2e10, 900.0), flexlv.Segment(12.0, 4e10, 1400.0)],
...                    [flexlv.Joint(kr=3e9, ks=2e10)])
>>> m = flexlv.vehicle_stability_map(v, {"joints[0].kr": np.logspace(8, 11, 4)}, progress=False)
>>> m.shape
(4,)

The maximum controlled follower force over gain and sensor position is one map:

>>> c = flexlv.vehicle_stability_map(v, {"control.gain": [0.0, 0.5, 1.0],
...                                      "control.sensor_x": [10.0, 20.0]}, progress=False)
>>> c.control_at(2, 1)
DirectionControl(gain=1.0, sensor_x=20.0)
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import itertools
import json
import logging
import math
from typing import NamedTuple

import numpy as np

import flexlv
from flexlv import _core
from flexlv._progress import check_progress
from flexlv._validate import as_finite_float, as_int
from flexlv._work import DEFAULT_CHUNK_SIZE, GridRun, GridWork, check_checkpoint, check_executor, run_grid
from flexlv.dynamics.direction_control import DirectionControl
from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle, _damping_list
from flexlv.maps.paths import CONTROL_AXES, UNITS, Path_, parse_path, path_name, structure_json, vehicle_of
from flexlv.maps.result import StabilityMap

__all__ = ["MAX_VEHICLE_MAP_POINTS", "UNITS", "compute_vehicle_chunk", "vehicle_stability_map", "Structure"]

log = logging.getLogger(__name__)

#: Largest number of grid points of one map.
MAX_VEHICLE_MAP_POINTS = 100_000
#: Longest failure reason kept per point (characters).
MAX_REASON = 400

# the outcome codes of the chunk arrays (the core's), and their names
NAMES: dict[int, str] = dict(_core.OUTCOMES)
CODES: dict[str, int] = {name: code for code, name in NAMES.items()}

# the per-point arrays of a chunk (checkpoint records hold exactly these)
_FIELD_DTYPES = {
    "thrust": "f8",
    "kind": "i1",
    "mode_a": "i2",
    "mode_b": "i2",
    "frequency": "f8",
    "thrust_max": "f8",
    "error": "U",
}
_FILL = {
    "thrust": np.nan,
    "kind": _core.CODE_FAILED,
    "mode_a": 0,
    "mode_b": 0,
    "frequency": np.nan,
    "thrust_max": np.nan,
    "error": "",
}


class Structure(NamedTuple):
    """A vehicle's segments, joints and point masses (what a worker needs; picklable)."""

    segments: tuple[Segment, ...]
    joints: tuple[Joint, ...]
    point_masses: tuple[PointMass, ...]


def _structure(vehicle: Vehicle) -> Structure:
    return Structure(tuple(vehicle.segments), tuple(vehicle.joints), tuple(vehicle.point_masses))


# ----------------------------------------------------------------------------------------------
# parameters: parsing and checking before any work
# ----------------------------------------------------------------------------------------------
def _axis_values(name: str, p: Path_, v) -> np.ndarray:
    """A 1-D array of real values (finite; ``inf`` also for a joint spring: rigid)."""
    try:
        if isinstance(v, (str, bytes, bool, np.bool_)) or v is None or np.iscomplexobj(v):
            raise TypeError
        a = np.atleast_1d(np.asarray(v))
        if a.dtype.kind not in "fiu":
            raise TypeError
        a = a.astype(float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: the values must be a 1-D array of real numbers, got {v!r}") from None
    if a.ndim != 1:
        raise ValueError(f"{name}: the values must be a 1-D array, got shape {a.shape}")
    if a.size == 0:
        raise ValueError(f"{name}: needs at least one value")
    rigid_ok = p[0] == "joints" and p[2] in ("kr", "ks")
    bad = ~np.isfinite(a) & ~(rigid_ok & np.isposinf(a))
    if bad.any():
        allowed = "finite, or inf (rigid)" if rigid_ok else "finite"
        raise ValueError(f"{name} = {a[bad][0]} is not allowed; allowed: {allowed}")
    return np.ascontiguousarray(a)


def _check_p0_max(vehicle: Vehicle, p0_max: float | None, at: str) -> None:
    if p0_max is None:
        return
    hi = _core.P0_LIMIT * vehicle.force_scale
    if not p0_max <= hi:
        raise ValueError(
            f"p0_max = {p0_max:g} N is out of range{at}; allowed: 0 < p0_max <= {hi:g} N "
            f"({_core.P0_LIMIT:g} EI_ref/L^2)"
        )


def _check_values(structure: tuple, paths: list[Path_], values: tuple, p0_max: float | None = None) -> None:
    """Every grid value on the vehicle, before any work: a ValueError naming the axes (and
    ``p0_max`` if it is beyond the core's limit on a vehicle of the grid).

    Joints and point masses are validated against the segments only, and a point mass's ``x``
    against the segments and the other point masses. So each value of an axis is tried alone,
    except on a map over a segment field (every combination is tried) or over the positions of
    two or more point masses (every combination of those positions).
    """
    axes = [a for a in range(len(paths)) if paths[a][0] != "control"]
    if any(p[0] == "segments" for p in paths):
        coupled = list(axes)
    else:
        xs = [a for a in axes if paths[a][0] == "point_masses" and paths[a][2] == "x"]
        coupled = xs if len(xs) >= 2 else []
    groups = [[a] for a in axes if a not in coupled] + ([coupled] if coupled else [])
    segment_axes = any(p[0] == "segments" for p in paths)
    if not segment_axes:  # the thrust scale EI_ref/L^2 is the vehicle's at every point
        _check_p0_max(vehicle_of(structure, []), p0_max, "")
    for group in groups:
        for combo in itertools.product(*(np.unique(values[a]) for a in group)):
            changes = [(*paths[a], float(v)) for a, v in zip(group, combo)]
            at = ", ".join(f"{path_name(paths[a])} = {v:g}" for a, v in zip(group, combo))
            try:
                w = vehicle_of(structure, changes)
            except ValueError as exc:
                raise ValueError(f"{at}: not a vehicle: {exc}") from None
            if segment_axes:
                _check_p0_max(w, p0_max, f" at {at}")


def _parse(vehicle: Vehicle, name) -> Path_:
    """The path of an axis: a vehicle field, or ``("control", 0, field)`` for a control axis."""
    if isinstance(name, str) and name in CONTROL_AXES:
        return ("control", 0, name.split(".", 1)[1])
    try:
        return parse_path(vehicle, name)
    except ValueError as exc:
        raise ValueError(f"{exc}; or a direction-control axis: {', '.join(CONTROL_AXES)}") from None


def _check_control(structure, paths: list[Path_], values: tuple, control: DirectionControl | None) -> None:
    """The control axes' values, before any work: gains in the core's range, sensors on every
    vehicle of the grid (``0 <= sensor_x <= L``), naming the axis and the value."""
    base = (0.0, 0.0) if control is None else (control.gain, control.sensor_x)
    gains = [values[a] for a, p in enumerate(paths) if p == ("control", 0, "gain")]
    xs = [values[a] for a, p in enumerate(paths) if p == ("control", 0, "sensor_x")]
    for g in np.unique(gains[0]) if gains else [base[0]]:
        try:
            DirectionControl(float(g), 0.0)
        except ValueError as exc:
            raise ValueError(f"control.gain: {exc}") from None
    seg = [a for a, p in enumerate(paths) if p[0] == "segments" and p[2] == "length"]
    lengths = [
        vehicle_of(structure, [(*paths[a], float(v)) for a, v in zip(seg, combo)]).length
        for combo in itertools.product(*(np.unique(values[a]) for a in seg))
    ]
    L = min(lengths)
    for x in np.unique(xs[0]) if xs else [base[1]]:
        if not 0.0 <= float(x) <= L:
            raise ValueError(
                f"control.sensor_x = {float(x):g} m is out of range; allowed: 0 <= sensor_x <= L = {L:g} m"
                + (" (the shortest vehicle of the grid)" if seg else "")
            )


def _map_key(structure, names, values, n_modes, n_monitor, damping, p0_max, control=None) -> str:
    h = hashlib.sha256()
    h.update(json.dumps(structure_json(structure), sort_keys=True).encode())
    for name, a in zip(names, values):
        h.update(name.encode() + b"|")
        h.update(np.asarray(a, dtype="<f8").tobytes())
        h.update(b"|")
    h.update(
        f"{n_modes}|{n_monitor}|{damping!r}|{p0_max!r}|{_core.DEFAULT_P0_MAX!r}|{flexlv.__version__}".encode()
    )
    if control is not None:
        h.update(f"|control {control[0]!r} {control[1]!r}".encode())
    return h.hexdigest()


# ----------------------------------------------------------------------------------------------
# the unit of work (module level so that it pickles for process pools and Dask)
# ----------------------------------------------------------------------------------------------
def compute_vehicle_chunk(
    structure: tuple,
    paths: list[Path_],
    columns: tuple,
    n_modes: int,
    n_monitor: int,
    damping: list[float] | None,
    p0_max: float | None,
    control: tuple[float, float] | None = None,
) -> dict:
    """The critical thrust of the vehicles ``structure`` with ``paths[a]`` set to
    ``columns[a][k]``, for every k (one grid point each); under the direction control
    ``(gain, sensor_x)`` of ``control`` with the point's ``control.*`` values, if given.

    Returns a dict of plain arrays (it travels to and from executors): ``thrust`` (N, inf for
    "none", NaN for "failed"), ``kind`` (the core's outcome codes), ``mode_a``, ``mode_b``,
    ``frequency`` (rad/s), ``thrust_max`` (the searched limit, N) and ``error`` (``""``, or the
    reason of a failed point: the core's message of a failed solve).
    """
    n = int(columns[0].size) if columns else 0
    out = {k: np.full(n, _FILL[k], dtype=d) for k, d in _FIELD_DTYPES.items() if d != "U"}
    errors = [""] * n
    vehicles: dict[tuple, Vehicle] = {}  # one structure (and its cached Ritz model) per change set
    for k in range(n):
        changes = tuple((*p, float(col[k])) for p, col in zip(paths, columns) if p[0] != "control")
        law = None
        if control is not None:
            own = {p[2]: float(col[k]) for p, col in zip(paths, columns) if p[0] == "control"}
            law = DirectionControl(own.get("gain", control[0]), own.get("sensor_x", control[1]))
        try:
            w = vehicles.get(changes)
            if w is None:
                w = vehicles[changes] = vehicle_of(structure, list(changes))
            c = w.critical_thrust(
                n_modes=n_modes, n_monitor=n_monitor, damping=damping, p0_max=p0_max, control=law
            )
        except (_core.ConvergenceError, ValueError) as exc:
            errors[k] = f"{type(exc).__name__}: {exc}"[:MAX_REASON]
            continue
        out["thrust"][k] = c.thrust
        out["kind"][k] = CODES[c.kind]
        out["mode_a"][k], out["mode_b"][k] = c.modes
        out["frequency"][k] = c.frequency_rad_s if c.kind != "none" else np.nan
        out["thrust_max"][k] = c.thrust_max
    out["error"] = np.array(errors, dtype=str)
    return out


def record_values_problem(arrays: dict, n_modes: int) -> str | None:
    """Why a checkpoint record's values cannot be used (shapes and dtypes are checked by
    :func:`flexlv._work.run_grid`)."""
    if not np.isin(arrays["kind"], list(NAMES)).all():
        return "unknown outcome codes"
    for m in ("mode_a", "mode_b"):
        if arrays[m].size and (arrays[m].min() < 0 or arrays[m].max() > n_modes):
            return f"{m!r} outside 0..{n_modes}"
    return None


def map_work(compute, arguments, total: int, fields: dict, fill: dict, n: int) -> GridWork:
    """The work of a stability map of ``total`` points (either kind): ``compute(*arguments(start,
    stop))`` per chunk, its checkpoint records checked by :func:`record_values_problem`."""
    return GridWork(
        compute=compute,
        arguments=arguments,
        total=total,
        fields=fields,
        fill=fill,
        check=lambda arrays: record_values_problem(arrays, n),
    )


def map_header(key: str, shape: tuple, n: int, nm: int) -> dict:
    """The checkpoint header of a stability map: the key of its arguments, its shape and sizes."""
    return {"key": key, "shape": list(shape), "n_modes": n, "n_monitor": nm}


def map_of(
    run: GridRun, shape: tuple, kind: np.ndarray, *, thrust, frequency, thrust_max, **meta
) -> StabilityMap:
    """The :class:`StabilityMap` of a finished map ``run``: its per-point arrays (``kind`` and the
    three given ones already decoded) on the grid's ``shape``; ``meta``, the map's other fields."""
    a = run.arrays
    return StabilityMap(
        thrust=thrust.reshape(shape),
        kind=kind.reshape(shape),
        modes=np.stack([a["mode_a"], a["mode_b"]], axis=-1).astype(np.int64).reshape(shape + (2,)),
        frequency=frequency.reshape(shape),
        thrust_max=thrust_max.reshape(shape),
        error=a["error"].reshape(shape),
        resumed=run.resumed,
        computed=run.computed,
        checkpoint_dropped=run.dropped,
        **meta,
    )


def kinds_of(codes: np.ndarray) -> np.ndarray:
    """The outcome names of the core's codes (unknown codes: "failed")."""
    kind = np.full(codes.shape, "failed", dtype=object)
    for code, name in NAMES.items():
        kind[codes == code] = name
    return kind.astype(str)


# ----------------------------------------------------------------------------------------------
# the public entry point
# ----------------------------------------------------------------------------------------------
def vehicle_stability_map(
    vehicle: Vehicle,
    parameters: dict,
    n_modes: int = 8,
    n_monitor: int = _core.DEFAULT_N_MONITOR,
    damping=None,
    p0_max: float | None = None,
    executor: cf.Executor | str | None = None,
    progress="auto",
    checkpoint=None,
    chunk_size: int | None = None,
    control: DirectionControl | None = None,
) -> StabilityMap:
    """The critical thrust of ``vehicle`` on the grid of ``parameters`` (field path -> values).

    Parameters
    ----------
    vehicle : flexlv.Vehicle
        The vehicle whose fields are varied (its other fields unchanged).
    parameters : dict
        ``{"joints[0].kr": values, "point_masses[1].x": values, ...}``: field paths (see the
        module documentation) and their 1-D values in SI units (see :data:`UNITS`; ``inf`` is a
        rigid joint spring), or the direction control's ``"control.gain"`` (rad/rad) and
        ``"control.sensor_x"`` (m from the nose). At most ``MAX_VEHICLE_MAP_POINTS`` points in all.
    n_modes, n_monitor : int, optional
        Ritz modes (``1 <= n_modes <= 100``) and monitored modes (``1 <= n_monitor <= n_modes``).
    damping : float or array_like, optional
        Modal damping ratios (one, or one per mode) for the damped critical thrust; a vehicle
        with joint dashpots is damped either way (see :meth:`flexlv.Vehicle.critical_thrust`).
    p0_max : float, optional
        Searched thrust limit in N (default: the core's, in units of EI_ref/L² of each point).
    executor, progress, checkpoint, chunk_size
        As for :func:`flexlv.stability_map`: where the chunks run (``None``: in this process;
        the core releases the GIL, so a ``ThreadPoolExecutor`` runs them in parallel; a Dask
        ``distributed.Client``, its ``get_executor()`` or a scheduler address), a tqdm bar
        or a callback ``progress(n_done, n_total)``, a checkpoint file (resumed when written for
        the same arguments, refused when for others), points per chunk.
    control : flexlv.DirectionControl, optional
        The direction control of every point (:meth:`flexlv.Vehicle.critical_thrust`'s
        ``control``), its gain and sensor replaced on the ``control.*`` axes. Default: None, the
        follower thrust; with a ``control.*`` axis and no ``control``, ``DirectionControl(0.0, L)``
        (the sensor at the tail, gain 0).

    Returns
    -------
    StabilityMap
        A point whose solve failed is "failed" with its reason in ``error`` (never "none").

    Raises
    ------
    ValueError, TypeError
        Before any work and before the checkpoint file is created: a bad path, values (not 1-D
        real and finite, empty) or option, or a grid value the vehicle rejects (a point mass
        moved off the vehicle, a joint spring out of range, ...), naming the parameter.
    TimeoutError
        A Dask scheduler that does not answer, or a cluster with no worker, within ``flexlv._work.CLUSTER_TIMEOUT`` s.
    KeyboardInterrupt
        On Ctrl-C, within a fraction of a second, after every chunk finished by then was
        checkpointed (the running ones are abandoned). Any other exception (a failed executor
        task, a raising ``progress``) is re-raised after the running chunks finished and every
        finished chunk was checkpointed.
    """
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
    if not isinstance(parameters, dict) or not parameters:
        raise ValueError("parameters: a non-empty dict {'joints[0].kr': values, ...}")
    n = as_int("n_modes", n_modes, 1, _core.MAX_MODES)
    nm = as_int("n_monitor", n_monitor, 1, n)
    paths = [_parse(vehicle, p) for p in parameters]
    names = tuple(path_name(p) for p in paths)
    if len(set(names)) != len(names):
        dup = next(x for x in names if names.count(x) > 1)
        raise ValueError(f"parameters: {dup} is given twice")
    values = tuple(_axis_values(p, path, v) for p, path, v in zip(parameters, paths, parameters.values()))
    total = math.prod(v.size for v in values)
    if total > MAX_VEHICLE_MAP_POINTS:
        raise ValueError(f"parameters: the grid has {total} points; allowed: <= {MAX_VEHICLE_MAP_POINTS}")
    zeta = _damping_list(damping, n)
    pm = None if p0_max is None else as_finite_float("p0_max", p0_max, 0.0, math.inf, "0 < p0_max (N)", True)
    cs = None if chunk_size is None else as_int("chunk_size", chunk_size, 1, MAX_VEHICLE_MAP_POINTS)
    check_executor(executor)
    check_progress(progress)
    ckpt_path = check_checkpoint(checkpoint)
    if control is not None and not isinstance(control, DirectionControl):
        raise TypeError(f"control must be a flexlv.DirectionControl or None, got {type(control).__name__}")
    if control is None and any(p[0] == "control" for p in paths):
        control = DirectionControl(0.0, vehicle.length)
    structure = _structure(vehicle)
    _check_values(structure, paths, values, pm)  # every argument is checked before the file is touched
    if control is not None:
        _check_control(structure, paths, values, control)
    law = None if control is None else (control.gain, control.sensor_x)

    shape = tuple(v.size for v in values)
    columns = tuple(g.ravel() for g in np.meshgrid(*values, indexing="ij"))

    def arguments(s: int, e: int) -> tuple:
        return structure, paths, tuple(c[s:e].copy() for c in columns), n, nm, zeta, pm, law

    run = run_grid(
        # compute_vehicle_chunk looked up now, so that a replaced one is used
        map_work(compute_vehicle_chunk, arguments, total, _FIELD_DTYPES, _FILL, n),
        executor=executor,
        progress=progress,
        checkpoint=ckpt_path,
        header=map_header(_map_key(structure, names, values, n, nm, zeta, pm, law), shape, n, nm),
        chunk_size=cs,
        max_chunk=DEFAULT_CHUNK_SIZE,
        unit="point",
        desc="vehicle stability map",
    )
    a = run.arrays
    kind = kinds_of(a["kind"])
    return map_of(
        run,
        shape,
        kind,
        thrust=np.where(kind == "failed", np.nan, a["thrust"]),
        frequency=a["frequency"],
        thrust_max=a["thrust_max"],
        names=names,
        values=values,
        n_modes=n,
        n_monitor=nm,
        damping=None if zeta is None else tuple(zeta),
        vehicle=vehicle,
        control=control,
    )
