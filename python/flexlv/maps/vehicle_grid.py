"""Stability maps over any parameter of a :class:`flexlv.Vehicle`.

``vehicle_stability_map(vehicle, {"joints[0].kr": values, "joints[1].kr": values})`` computes the
critical thrust on the grid of every combination of the given values (SI units of the field, any
spacing: log or linear), with the vehicle's other properties unchanged. A parameter is named as
in the error messages: ``segments[i].length | ei | mass_per_length``, ``joints[i].kr | ks | cr |
cs``, ``point_masses[i].x | mass | inertia``. Every entry is what
:meth:`flexlv.Vehicle.critical_thrust` returns for that vehicle (undamped, or damped with modal
``damping`` ratios and the joint dashpots).

The chunking, the executors (thread and process pools, Dask), the checkpoint and resume and the
Ctrl-C handling are those of :func:`flexlv.stability_map` (:mod:`flexlv._work`): chunks of
consecutive grid points (C order over the parameters) of about 0.2 s each in this process, every
finished chunk appended to the checkpoint, so an interrupted map rerun with the same arguments
computes only what is missing.

Examples
--------
>>> import numpy as np, flexlv
>>> v = flexlv.Vehicle([flexlv.Segment(8.0, 2e10, 900.0), flexlv.Segment(12.0, 4e10, 1400.0)],
...                    [flexlv.Joint(kr=3e9, ks=2e10)])
>>> m = flexlv.vehicle_stability_map(v, {"joints[0].kr": np.logspace(8, 11, 4)}, progress=False)
>>> m.shape
(4,)
"""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import hashlib
import itertools
import json
import logging
import math
import re
from collections import Counter
from dataclasses import dataclass, field

import numpy as np

import flexlv
from flexlv import _core
from flexlv._progress import check_progress
from flexlv._validate import as_finite_float, as_int
from flexlv._work import (
    DEFAULT_CHUNK_SIZE,
    GridWork,
    check_checkpoint,
    check_executor,
    run_grid,
)
from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle, _damping_list

__all__ = [
    "MAX_VEHICLE_MAP_POINTS",
    "VehicleStabilityMap",
    "compute_vehicle_chunk",
    "vehicle_stability_map",
]

log = logging.getLogger(__name__)

#: Largest number of grid points of one map.
MAX_VEHICLE_MAP_POINTS = 100_000
#: Longest failure reason kept per point (characters).
MAX_REASON = 400

# the outcome codes and their names, as the core defines them
_NAMES: dict[int, str] = dict(_core.OUTCOMES)
_CODES: dict[str, int] = {name: code for code, name in _NAMES.items()}
_KINDS = ("flutter", "divergence", "none", "failed")

_FIELDS = {
    "segments": ("length", "ei", "mass_per_length"),
    "joints": ("kr", "ks", "cr", "cs"),
    "point_masses": ("x", "mass", "inertia"),
}
#: SI unit of each vehicle field.
UNITS = {
    ("segments", "length"): "m",
    ("segments", "ei"): "N m^2",
    ("segments", "mass_per_length"): "kg/m",
    ("joints", "kr"): "N m/rad",
    ("joints", "ks"): "N/m",
    ("joints", "cr"): "N m s/rad",
    ("joints", "cs"): "N s/m",
    ("point_masses", "x"): "m",
    ("point_masses", "mass"): "kg",
    ("point_masses", "inertia"): "kg m^2",
}
_DESCRIPTION = {
    ("segments", "length"): "segment length",
    ("segments", "ei"): "segment bending stiffness",
    ("segments", "mass_per_length"): "segment mass per length",
    ("joints", "kr"): "joint rotational spring",
    ("joints", "ks"): "joint shear spring",
    ("joints", "cr"): "joint rotational dashpot",
    ("joints", "cs"): "joint shear dashpot",
    ("point_masses", "x"): "point mass position from the nose",
    ("point_masses", "mass"): "point mass",
    ("point_masses", "inertia"): "point mass rotary inertia",
}
_PATH = re.compile(r"^(segments|joints|point_masses)\[(\d+)\]\.([a-z_]+)$")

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

Change = tuple[str, int, str, float]
Path_ = tuple[str, int, str]


# ----------------------------------------------------------------------------------------------
# parameters: parsing and checking before any work
# ----------------------------------------------------------------------------------------------
def _parse(vehicle: Vehicle, path) -> Path_:
    if not isinstance(path, str):
        raise TypeError(f"parameters: keys must be strings like 'joints[0].kr', got {path!r}")
    m = _PATH.match(path)
    if not m:
        raise ValueError(
            f"parameters: {path!r} is not a vehicle field; allowed: segments[i].(length|ei|mass_per_length), "
            "joints[i].(kr|ks|cr|cs), point_masses[i].(x|mass|inertia)"
        )
    lst, i, f = m.group(1), int(m.group(2)), m.group(3)
    items = getattr(vehicle, lst)
    if i >= len(items):
        raise ValueError(
            f"parameters: {path!r}: the vehicle has {len(items)} {lst} (index 0..{len(items) - 1})"
        )
    if f not in _FIELDS[lst]:
        raise ValueError(f"parameters: {path!r}: {lst} have the fields {', '.join(_FIELDS[lst])}")
    return lst, i, f


def _name(p: Path_) -> str:
    return f"{p[0]}[{p[1]}].{p[2]}"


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


def _structure(vehicle: Vehicle) -> tuple:
    return (tuple(vehicle.segments), tuple(vehicle.joints), tuple(vehicle.point_masses))


def _vehicle_of(structure: tuple, changes: list[Change]) -> Vehicle:
    """The vehicle with the ``changes`` applied (the default IMU and force point: the critical
    thrust depends on neither)."""
    lists = {"segments": list(structure[0]), "joints": list(structure[1]), "point_masses": list(structure[2])}
    for lst, i, f, v in changes:
        lists[lst][i] = dataclasses.replace(lists[lst][i], **{f: float(v)})
    return Vehicle(lists["segments"], lists["joints"], lists["point_masses"])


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
    axes = range(len(paths))
    if any(p[0] == "segments" for p in paths):
        coupled = list(axes)
    else:
        xs = [a for a in axes if paths[a][0] == "point_masses" and paths[a][2] == "x"]
        coupled = xs if len(xs) >= 2 else []
    groups = [[a] for a in axes if a not in coupled] + ([coupled] if coupled else [])
    segment_axes = any(p[0] == "segments" for p in paths)
    if not segment_axes:  # the thrust scale EI_ref/L^2 is the vehicle's at every point
        _check_p0_max(_vehicle_of(structure, []), p0_max, "")
    for group in groups:
        for combo in itertools.product(*(np.unique(values[a]) for a in group)):
            changes = [(*paths[a], float(v)) for a, v in zip(group, combo)]
            at = ", ".join(f"{_name(paths[a])} = {v:g}" for a, v in zip(group, combo))
            try:
                w = _vehicle_of(structure, changes)
            except ValueError as exc:
                raise ValueError(f"{at}: not a vehicle: {exc}") from None
            if segment_axes:
                _check_p0_max(w, p0_max, f" at {at}")


def _map_key(structure, names, values, n_modes, n_monitor, damping, p0_max) -> str:
    h = hashlib.sha256()
    h.update(json.dumps(_structure_json(structure), sort_keys=True).encode())
    for name, a in zip(names, values):
        h.update(name.encode() + b"|")
        h.update(np.asarray(a, dtype="<f8").tobytes())
        h.update(b"|")
    h.update(
        f"{n_modes}|{n_monitor}|{damping!r}|{p0_max!r}|{_core.DEFAULT_P0_MAX!r}|{flexlv.__version__}".encode()
    )
    return h.hexdigest()


def _structure_json(structure: tuple) -> dict:
    return {
        "segments": [dataclasses.asdict(s) for s in structure[0]],
        "joints": [dataclasses.asdict(j) for j in structure[1]],
        "point_masses": [dataclasses.asdict(p) for p in structure[2]],
    }


def _vehicle_json(vehicle: Vehicle) -> dict:
    return {**_structure_json(_structure(vehicle)), "x_imu": vehicle.x_imu, "x_force": vehicle.x_force}


def _vehicle_from_json(d: dict) -> Vehicle:
    return Vehicle(
        [Segment(**s) for s in d["segments"]],
        [Joint(**j) for j in d["joints"]],
        [PointMass(**p) for p in d["point_masses"]],
        x_imu=d["x_imu"],
        x_force=d["x_force"],
    )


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
) -> dict:
    """The critical thrust of the vehicles ``structure`` with ``paths[a]`` set to
    ``columns[a][k]``, for every k (one grid point each).

    Returns a dict of plain arrays (it travels to and from executors): ``thrust`` (N, inf for
    "none", NaN for "failed"), ``kind`` (the core's outcome codes), ``mode_a``, ``mode_b``,
    ``frequency`` (rad/s), ``thrust_max`` (the searched limit, N) and ``error`` (``""``, or the
    reason of a failed point: the core's message of a failed solve).
    """
    n = int(columns[0].size) if columns else 0
    out = {k: np.full(n, _FILL[k], dtype=d) for k, d in _FIELD_DTYPES.items() if d != "U"}
    errors = [""] * n
    for k in range(n):
        changes = [(*p, float(col[k])) for p, col in zip(paths, columns)]
        try:
            c = _vehicle_of(structure, changes).critical_thrust(
                n_modes=n_modes, n_monitor=n_monitor, damping=damping, p0_max=p0_max
            )
        except (_core.ConvergenceError, ValueError) as exc:
            errors[k] = f"{type(exc).__name__}: {exc}"[:MAX_REASON]
            continue
        out["thrust"][k] = c.thrust
        out["kind"][k] = _CODES[c.kind]
        out["mode_a"][k], out["mode_b"][k] = c.modes
        out["frequency"][k] = c.frequency
        out["thrust_max"][k] = c.thrust_max
    out["error"] = np.array(errors, dtype=str)
    return out


def _record_values_problem(arrays: dict, n_modes: int) -> str | None:
    if not np.isin(arrays["kind"], list(_NAMES)).all():
        return "unknown outcome codes"
    for m in ("mode_a", "mode_b"):
        if arrays[m].min() < 0 or arrays[m].max() > n_modes:
            return f"{m!r} outside 0..{n_modes}"
    return None


# ----------------------------------------------------------------------------------------------
# the result
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class VehicleStabilityMap:
    """Critical thrust on a grid of vehicle parameters.

    Attributes
    ----------
    names : tuple of str
        The parameters (``"joints[0].kr"``, ...), in the axis order.
    values : tuple of ndarray
        The grid values of each parameter (SI, see :data:`UNITS`).
    thrust : ndarray
        Critical thrust, N (inf for "none", NaN for "failed"), shape ``tuple(len(v) for v in values)``.
    kind : ndarray of str
        "flutter" | "divergence" | "none" | "failed" (the core's outcomes).
    modes : ndarray, shape (..., 2)
        The modes involved (1-based; 0 for none / failed).
    error : ndarray of str
        The reason of each failed point ("" elsewhere).
    n_modes, n_monitor : int
        Ritz modes and monitored modes.
    frequency : ndarray
        Frequency where the pair meets, rad/s (0 for divergence and none, NaN for failed).
    thrust_max : ndarray
        The searched limit of each point, N (NaN for failed).
    damping : tuple of float or None
        The modal damping ratios (one per mode), or None; a vehicle with joint dashpots is
        damped (first-order eigenproblem) either way.
    vehicle : flexlv.Vehicle or None
        The vehicle whose parameters were varied.
    resumed, computed, checkpoint_dropped : int
        Points read back from a checkpoint, computed by this call, and damaged checkpoint
        records dropped (recomputed).
    """

    names: tuple
    values: tuple
    thrust: np.ndarray
    kind: np.ndarray
    modes: np.ndarray
    error: np.ndarray
    n_modes: int
    n_monitor: int
    frequency: np.ndarray | None = None
    thrust_max: np.ndarray | None = None
    damping: tuple | None = None
    vehicle: Vehicle | None = field(default=None, compare=False)
    resumed: int = 0
    computed: int = 0
    checkpoint_dropped: int = 0

    def __post_init__(self):
        shape = tuple(np.size(v) for v in self.values)
        for name in ("frequency", "thrust_max"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.full(shape, np.nan))
        problem = self._problem(shape)
        if problem is not None:
            raise ValueError(f"VehicleStabilityMap: {problem}")

    def _problem(self, shape: tuple) -> str | None:
        if len(self.names) != len(self.values) or not self.names:
            return "names and values must have one entry per parameter"
        for name, v in zip(self.names, self.values):
            if not isinstance(v, np.ndarray) or v.ndim != 1 or v.size == 0 or v.dtype.kind != "f":
                return f"values of {name} must be a non-empty 1-D float array"
        for name, want in (
            ("thrust", shape),
            ("kind", shape),
            ("modes", shape + (2,)),
            ("error", shape),
            ("frequency", shape),
            ("thrust_max", shape),
        ):
            a = getattr(self, name)
            if not isinstance(a, np.ndarray) or a.shape != want:
                got = a.shape if isinstance(a, np.ndarray) else type(a).__name__
                return f"{name} must be an array of shape {want}, got {got}"
        if not np.isin(self.kind, _KINDS).all():
            return f"kind has values outside {_KINDS}"
        found = np.isin(self.kind, ("flutter", "divergence"))
        if not np.all(np.isfinite(self.thrust[found]) & (self.thrust[found] > 0)):
            return "thrust must be finite and > 0 where an instability was found"
        if not np.all(np.isposinf(self.thrust[self.kind == "none"])):
            return "thrust must be inf where the outcome is none"
        if not np.all(np.isnan(self.thrust[self.kind == "failed"])):
            return "thrust must be NaN where the outcome is failed"
        return None

    # -- named views ---------------------------------------------------------------------------
    @property
    def shape(self) -> tuple:
        return self.thrust.shape

    @property
    def kind_code(self) -> np.ndarray:
        """The core's outcome codes (``flexlv._core.OUTCOMES``) per point, int8."""
        out = np.full(self.shape, _core.CODE_FAILED, dtype=np.int8)
        for code, name in _NAMES.items():
            out[self.kind == name] = code
        return out

    @property
    def n_failed(self) -> int:
        """Number of points whose solve failed (see ``error``)."""
        return int(np.count_nonzero(self.kind == "failed"))

    def counts(self) -> dict:
        """Number of points of each kind."""
        return {k: int(np.sum(self.kind == k)) for k in _KINDS}

    def summary(self) -> dict:
        """Counts of every outcome, the failures with their reasons."""
        return {
            "points": int(self.thrust.size),
            "counts": self.counts(),
            "failed": self.n_failed,
            "failure_reasons": dict(Counter(self.error[self.kind == "failed"].tolist())),
        }

    def vehicle_at(self, *index: int) -> Vehicle:
        """The vehicle at grid index ``index`` (one integer per parameter), with the map
        vehicle's IMU and force point (a force point at the tail stays at the tail; an IMU beyond
        the tail of a shortened vehicle goes to the default position)."""
        if self.vehicle is None:
            raise ValueError("vehicle_at: this map does not carry its vehicle")
        if len(index) != len(self.names):
            raise ValueError(f"index: needs {len(self.names)} integers (one per parameter), got {len(index)}")
        changes = []
        for name, v, i in zip(self.names, self.values, index):
            j = as_int(f"index of {name}", i, -v.size, v.size - 1) % v.size
            changes.append((*_parse(self.vehicle, name), float(v[j])))
        base = self.vehicle
        w = _vehicle_of(_structure(base), changes)
        x_force = w.length if base.x_force == base.length else base.x_force
        return w.replace(
            x_imu=base.x_imu if base.x_imu <= w.length else None,
            x_force=x_force if x_force <= w.length else None,
        )

    # -- labelled data -------------------------------------------------------------------------
    def to_xarray(self):
        """The map as an :class:`xarray.Dataset`, one dimension per parameter.

        Dimensions are named ``joints_0_kr`` for ``joints[0].kr`` (the path in the coordinate's
        ``parameter`` attribute, SI ``units``); variables ``thrust`` (N), ``kind`` (the core's
        outcome codes with CF ``flag_values``/``flag_meanings``), ``modes`` (extra dim ``mode``),
        ``frequency`` (rad/s), ``thrust_max`` (N) and ``error``. ``ds.to_netcdf(path,
        engine="h5netcdf")`` writes it; :meth:`from_xarray` reads it back.
        """
        import xarray as xr

        paths = [_PATH.match(n) for n in self.names]
        dims = tuple(f"{m.group(1)}_{m.group(2)}_{m.group(3)}" for m in paths)
        coords = {}
        for dim, name, m, v in zip(dims, self.names, paths, self.values):
            key = (m.group(1), m.group(3))
            coords[dim] = (dim, v, {"long_name": _DESCRIPTION[key], "parameter": name, "units": UNITS[key]})
        coords["mode"] = ("mode", np.array([1, 2], dtype=np.int16), {"long_name": "first / second mode"})
        codes = sorted(_NAMES)
        data = {
            "thrust": (
                dims,
                self.thrust,
                {"long_name": "critical thrust", "units": "N", "description": "inf: none; NaN: failed"},
            ),
            "kind": (
                dims,
                self.kind_code,
                {
                    "long_name": "outcome",
                    "flag_values": np.array(codes, dtype=np.int8),
                    "flag_meanings": " ".join(_NAMES[c] for c in codes),
                },
            ),
            "modes": (
                dims + ("mode",),
                self.modes.astype(np.int16),
                {"long_name": "modes involved (1-based)", "description": "0 for none and failed"},
            ),
            "frequency": (
                dims,
                self.frequency,
                {"long_name": "frequency where the modes meet", "units": "rad/s"},
            ),
            "thrust_max": (dims, self.thrust_max, {"long_name": "searched thrust limit", "units": "N"}),
            "error": (dims, self.error.astype(str), {"long_name": "reason of a failed solve"}),
        }
        attrs = {
            "title": "flexlv vehicle stability map",
            "parameters": json.dumps(list(self.names)),
            "n_modes": int(self.n_modes),
            "n_monitor": int(self.n_monitor),
            "damping": json.dumps(None if self.damping is None else list(self.damping)),
            "vehicle": json.dumps(None if self.vehicle is None else _vehicle_json(self.vehicle)),
            "flexlv_version": flexlv.__version__,
        }
        return xr.Dataset(data, coords=coords, attrs=attrs)

    @classmethod
    def from_xarray(cls, ds) -> VehicleStabilityMap:
        """The map of a dataset made by :meth:`to_xarray` (e.g. read back from NetCDF)."""
        try:
            names = tuple(json.loads(ds.attrs["parameters"]))
            dims = ds["thrust"].dims
            damping = json.loads(ds.attrs["damping"])
            vehicle = json.loads(ds.attrs["vehicle"])
            codes = np.asarray(ds["kind"].values, dtype=np.int8)
            kind = np.full(codes.shape, "failed", dtype=object)
            for code, name in _NAMES.items():
                kind[codes == code] = name
            return cls(
                names=names,
                values=tuple(np.asarray(ds[d].values, dtype=float) for d in dims),
                thrust=np.asarray(ds["thrust"].values, dtype=float),
                kind=kind.astype(str),
                modes=np.asarray(ds["modes"].values, dtype=np.int16).astype(int),
                error=np.asarray(ds["error"].values).astype(str),
                n_modes=int(ds.attrs["n_modes"]),
                n_monitor=int(ds.attrs["n_monitor"]),
                frequency=np.asarray(ds["frequency"].values, dtype=float),
                thrust_max=np.asarray(ds["thrust_max"].values, dtype=float),
                damping=None if damping is None else tuple(float(z) for z in damping),
                vehicle=None if vehicle is None else _vehicle_from_json(vehicle),
            )
        except (KeyError, json.JSONDecodeError, TypeError) as exc:
            raise ValueError(f"ds: not a flexlv vehicle stability map dataset ({exc!r})") from None

    # -- plots ---------------------------------------------------------------------------------
    def plot(self, ax=None, cmap: str = "viridis"):
        """The critical thrust (MN): over a two-parameter map a colour map with the
        flutter/divergence boundary and the failed points, over one parameter a curve marked by
        kind. A positive axis spanning more than a factor 20 is drawn logarithmic. Returns the
        axes."""
        import matplotlib.pyplot as plt

        if len(self.names) not in (1, 2):
            raise ValueError(f"plot: needs a map over one or two parameters, this one has {len(self.names)}")
        if not all(np.all(np.isfinite(v)) for v in self.values):
            raise ValueError("plot: an axis holds inf (a rigid joint); plot a sub-map without it")
        if ax is None:
            _, ax = plt.subplots(figsize=(6.5, 5))
        c = self.counts()
        title = (
            f"flutter {c['flutter']}, divergence {c['divergence']}, none {c['none']}, failed {c['failed']}"
        )
        mn = np.where(np.isfinite(self.thrust), self.thrust / 1e6, np.nan)
        if len(self.names) == 1:
            (x,) = self.values
            ax.plot(x, mn, "-", color="0.6", lw=1)
            for k, marker in (("flutter", "o"), ("divergence", "s"), ("failed", "x")):
                sel = self.kind == k
                if sel.any():
                    y = mn[sel] if k != "failed" else np.zeros(int(sel.sum()))
                    ax.plot(x[sel], y, marker, ms=5, ls="none", label=k)
            ax.set_ylabel("critical thrust [MN]")
            ax.legend(fontsize="small")
            _log_scale(ax.set_xscale, x)
            ax.set_xlabel(f"{self.names[0]} [{self._unit(0)}]")
            ax.set_title(title)
            return ax
        x, y = self.values
        mesh = ax.pcolormesh(x, y, mn.T, shading="nearest", cmap=cmap)
        ax.figure.colorbar(mesh, ax=ax, label="critical thrust [MN]")
        div = (self.kind == "divergence").T.astype(float)
        if 0 < div.sum() < div.size and min(div.shape) > 1:
            ax.contour(x, y, div, levels=[0.5], colors="w", linewidths=1.2)
        bad = np.argwhere(self.kind == "failed")
        if bad.size:
            ax.plot(x[bad[:, 0]], y[bad[:, 1]], "rx", ms=5, label="failed")
            ax.legend(fontsize="small")
        _log_scale(ax.set_xscale, x)
        _log_scale(ax.set_yscale, y)
        ax.set_xlabel(f"{self.names[0]} [{self._unit(0)}]")
        ax.set_ylabel(f"{self.names[1]} [{self._unit(1)}]")
        ax.set_title(title)
        return ax

    def _unit(self, axis: int) -> str:
        m = _PATH.match(self.names[axis])
        return UNITS[(m.group(1), m.group(3))] if m else ""

    def __repr__(self) -> str:
        c = ", ".join(f"{k}: {v}" for k, v in self.counts().items())
        axes = " x ".join(f"{n} ({v.size})" for n, v in zip(self.names, self.values))
        return f"VehicleStabilityMap({axes}, N = {self.n_modes}, n_monitor = {self.n_monitor}; {c})"


def _log_scale(setter, v: np.ndarray) -> None:
    if v.size > 1 and np.all(v > 0) and v.max() / v.min() > 20:
        setter("log")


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
) -> VehicleStabilityMap:
    """The critical thrust of ``vehicle`` on the grid of ``parameters`` (field path -> values).

    Parameters
    ----------
    vehicle : flexlv.Vehicle
        The vehicle whose fields are varied (its other fields unchanged).
    parameters : dict
        ``{"joints[0].kr": values, "point_masses[1].x": values, ...}``: field paths (see the
        module documentation) and their 1-D values in SI units (see :data:`UNITS`; ``inf`` is a
        rigid joint spring). At most ``MAX_VEHICLE_MAP_POINTS`` points in all.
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

    Returns
    -------
    VehicleStabilityMap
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
    names = tuple(_name(p) for p in paths)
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
    structure = _structure(vehicle)
    _check_values(structure, paths, values, pm)  # every argument is checked before the file is touched

    shape = tuple(v.size for v in values)
    columns = tuple(g.ravel() for g in np.meshgrid(*values, indexing="ij"))

    def arguments(s: int, e: int) -> tuple:
        return structure, paths, tuple(c[s:e].copy() for c in columns), n, nm, zeta, pm

    work = GridWork(
        compute=compute_vehicle_chunk,  # looked up now, so that a replaced one is used
        arguments=arguments,
        total=total,
        fields=_FIELD_DTYPES,
        fill=_FILL,
        check=lambda arrays: _record_values_problem(arrays, n),
    )
    header = {
        "key": _map_key(structure, names, values, n, nm, zeta, pm),
        "shape": list(shape),
        "n_modes": n,
        "n_monitor": nm,
        "flexlv_version": flexlv.__version__,
    }
    run = run_grid(
        work,
        executor=executor,
        progress=progress,
        checkpoint=ckpt_path,
        header=header,
        chunk_size=cs,
        max_chunk=DEFAULT_CHUNK_SIZE,
        unit="point",
        desc="vehicle stability map",
    )
    a = run.arrays
    kind = np.full(total, "failed", dtype=object)
    for code, name in _NAMES.items():
        kind[a["kind"] == code] = name
    return VehicleStabilityMap(
        names=names,
        values=values,
        thrust=a["thrust"].reshape(shape),
        kind=kind.astype(str).reshape(shape),
        modes=np.stack([a["mode_a"], a["mode_b"]], axis=-1).astype(int).reshape(shape + (2,)),
        error=a["error"].reshape(shape),
        n_modes=n,
        n_monitor=nm,
        frequency=a["frequency"].reshape(shape),
        thrust_max=a["thrust_max"].reshape(shape),
        damping=None if zeta is None else tuple(zeta),
        vehicle=vehicle,
        resumed=run.resumed,
        computed=run.computed,
        checkpoint_dropped=run.dropped,
    )
