"""The result of every stability map: :class:`StabilityMap` (and :class:`MapConvergence`).

A map is the critical thrust on the grid of every combination of its axes' values. An axis is a
vehicle field named by its path (``"joints[0].kr"``, ``"segments[1].ei"``,
``"point_masses[0].mass"``, SI units) or, on the paper's preset (:func:`flexlv.stability_map`),
one of the jointed beam's non-dimensional ``"l1"``, ``"kr"``, ``"ks"``. The outcome of a point
is a string ``kind``: ``"flutter"``, ``"divergence"``, ``"none"`` (stable up to the searched
limit: ``thrust = inf``) or ``"failed"`` (the solve failed: ``thrust = NaN``, the reason in
``error``).

A map goes to and from an :class:`xarray.Dataset` (:meth:`StabilityMap.to_xarray`,
:meth:`StabilityMap.from_xarray`, which reads every variable by its dimension names and validates
everything) and to and from a NetCDF file (:meth:`StabilityMap.save`, :meth:`StabilityMap.load`,
through the same dataset; only a regular file of bounded size is read).
"""

from __future__ import annotations

import json
import math
import numbers
import os
import re
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

import flexlv
from flexlv import _core
from flexlv._validate import as_finite_float, as_int, regular_file
from flexlv.dynamics.direction_control import DirectionControl
from flexlv.maps._plot import TYPE_ORDER as _TYPE_ORDER  # matplotlib is imported lazily there
from flexlv.maps.paths import (
    CONTROL_AXES,
    PAPER_AXES,
    axis_description,
    axis_unit,
    parse_path,
    vehicle_from_json,
    vehicle_json,
    vehicle_of,
)

if TYPE_CHECKING:
    from flexlv.dynamics.vehicle import Vehicle

__all__ = ["KINDS", "StabilityMap", "MapConvergence", "MAX_MAP_FILE_BYTES", "MAX_POINTS", "check_map_file"]

#: The outcomes of a point, as the core names them.
KINDS: tuple[str, ...] = tuple(
    name for _, name in sorted(_core.OUTCOMES, key=lambda c: (c[0] < 0, abs(c[0])))
)
#: Most points of one map.
MAX_POINTS: int = _core.MAX_BATCH
#: Largest map file :meth:`StabilityMap.load` reads (bytes).
MAX_MAP_FILE_BYTES = 2**30
#: Most bytes the variables of a map file may declare (checked before any is read).
MAX_DECLARED_BYTES = 2**31
#: Longest failure reason a map file may hold per point (characters).
MAX_REASON = 400
_FORMAT = "flexlv.StabilityMap/2"
_VARIABLES = ("thrust", "kind", "modes", "frequency", "thrust_max", "error")


def _dim(name: str) -> str:
    """The xarray dimension of an axis: ``joints_0_kr`` for ``joints[0].kr``, ``l1`` for ``l1``."""
    return re.sub(r"[\[\]\.]+", "_", name).strip("_")


def _is_int(v) -> bool:
    return not isinstance(v, (bool, np.bool_)) and isinstance(v, (numbers.Integral, np.integer))


@dataclass(frozen=True, repr=False)
class StabilityMap:
    """Critical thrust on a grid of vehicle parameters (or of the paper's ``l1``, ``kr``, ``ks``).

    Attributes
    ----------
    names : tuple of str
        The axes in order: vehicle field paths, or ``("l1", "kr", "ks")`` on the paper's preset.
    values : tuple of ndarray
        The values of each axis (1-D float; SI units of the field, non-dimensional on the preset).
    thrust : ndarray
        Critical thrust in ``thrust_unit`` (inf for "none", NaN for "failed"), shape
        ``tuple(v.size for v in values)``.
    kind : ndarray of str
        ``"flutter"``, ``"divergence"``, ``"none"`` or ``"failed"``.
    modes : ndarray of int, shape (..., 2)
        The modes involved (1-based; both the diverging mode for divergence; 0 for none/failed).
    frequency : ndarray
        Frequency where the modes meet, in ``frequency_unit`` (0 for divergence, NaN for none
        and failed).
    thrust_max : ndarray
        The searched limit of each point in ``thrust_unit`` (NaN for failed).
    error : ndarray of str
        The reason of each failed point (``""`` elsewhere).
    n_modes, n_monitor : int
        Ritz modes and monitored modes, ``1 <= n_monitor <= n_modes``.
    damping : tuple of float or None
        The modal damping ratios, or None (undamped; joint dashpots damp the vehicle anyway).
    vehicle : flexlv.Vehicle or None
        The vehicle whose fields were varied (None on the paper's preset).
    control : flexlv.DirectionControl or None
        The direction control of every point (None: the follower thrust), its ``gain`` and
        ``sensor_x`` replaced on the axes ``control.gain`` and ``control.sensor_x``.
    thrust_unit, frequency_unit : str
        ``"N"`` and ``"rad/s"``; on the paper's preset ``"EI/L^2"`` and ``"omega_1(0)"``
        (``omega / omega_1(0)`` of the configuration).
    resumed, computed, checkpoint_dropped : int
        Points read back from a checkpoint, computed by the call that made the map, and damaged
        checkpoint records dropped (recomputed).
    """

    names: tuple
    values: tuple
    thrust: np.ndarray
    kind: np.ndarray
    modes: np.ndarray
    frequency: np.ndarray
    thrust_max: np.ndarray
    error: np.ndarray
    n_modes: int
    n_monitor: int
    damping: tuple | None = None
    vehicle: Vehicle | None = field(default=None, compare=False)
    thrust_unit: str = "N"
    frequency_unit: str = "rad/s"
    resumed: int = 0
    computed: int = 0
    checkpoint_dropped: int = 0
    control: DirectionControl | None = None

    def __post_init__(self):
        problem = self._problem()
        if problem is not None:
            raise ValueError(f"StabilityMap: {problem}")

    # -- consistency ---------------------------------------------------------------------------
    def _problem(self) -> str | None:  # noqa: C901 - one check per rule, in order
        names, values = self.names, self.values
        if not isinstance(names, tuple) or not isinstance(values, tuple):
            return "names and values must be tuples"
        if not names or len(names) != len(values):
            return "names and values must have one entry per axis (at least one)"
        if not all(isinstance(n, str) for n in names) or len(set(names)) != len(names):
            return f"names must be distinct strings, got {names!r}"
        paper = self.paper
        if not paper:
            if self.vehicle is None:
                return "a map over vehicle fields carries its vehicle"
            for n in names:
                if n in CONTROL_AXES:
                    if self.control is None:
                        return f"the axis {n} needs the map's control (a flexlv.DirectionControl)"
                    continue
                try:
                    parse_path(self.vehicle, n)
                except (TypeError, ValueError) as exc:
                    return str(exc)
            if self.control is not None and not isinstance(self.control, DirectionControl):
                return f"control must be a flexlv.DirectionControl or None, got {type(self.control).__name__}"
        elif self.vehicle is not None or self.control is not None:
            return "the paper's map (l1, kr, ks) carries no vehicle and no control"
        for n, v in zip(names, values):
            if not isinstance(v, np.ndarray) or v.ndim != 1 or v.size == 0 or v.dtype.kind != "f":
                return f"the values of {n} must be a non-empty 1-D float array"
            if np.isnan(v).any() or np.isneginf(v).any():
                return f"the values of {n} must be real numbers (inf only for a rigid joint spring)"
        shape = tuple(v.size for v in values)
        if math.prod(shape) > MAX_POINTS:
            return f"the grid has {math.prod(shape)} points; allowed: at most {MAX_POINTS}"
        for name, kinds, want in (
            ("thrust", "f", shape),
            ("kind", "U", shape),
            ("modes", "iu", shape + (2,)),
            ("frequency", "f", shape),
            ("thrust_max", "f", shape),
            ("error", "U", shape),
        ):
            a = getattr(self, name)
            if not isinstance(a, np.ndarray) or a.shape != want or a.dtype.kind not in kinds:
                got = f"{a.dtype} {a.shape}" if isinstance(a, np.ndarray) else type(a).__name__
                return f"{name} must be an array of shape {want} (dtype kind {kinds!r}), got {got}"
        for name in ("n_modes", "n_monitor", "resumed", "computed", "checkpoint_dropped"):
            v = getattr(self, name)
            if not _is_int(v) or v < 0:
                return f"{name} must be a non-negative integer, got {v!r}"
        if not 1 <= self.n_modes <= _core.MAX_MODES:
            return f"n_modes = {self.n_modes} is out of range; allowed: 1 <= n_modes <= {_core.MAX_MODES}"
        if not 1 <= self.n_monitor <= self.n_modes:
            return f"n_monitor = {self.n_monitor} is out of range; allowed: 1 <= n_monitor <= n_modes = {self.n_modes}"
        if self.damping is not None and (
            not isinstance(self.damping, tuple)
            or len(self.damping) != self.n_modes
            or not all(isinstance(z, float) and 0.0 <= z <= _core.MAX_DAMPING for z in self.damping)
        ):
            return f"damping must be None or one ratio 0 <= zeta <= {_core.MAX_DAMPING:g} per mode"
        known = np.isin(self.kind, KINDS)
        if not known.all():
            bad = sorted(set(self.kind[~known].tolist()))[:5]
            return f"kind has the values {bad}; allowed: {', '.join(KINDS)}"
        found = np.isin(self.kind, ("flutter", "divergence"))
        t, f = self.thrust, self.frequency
        if not np.all(np.isfinite(t[found]) & (t[found] > 0.0)):
            return "thrust must be finite and > 0 where an instability was found"
        if not np.all(np.isfinite(f[found]) & (f[found] >= 0.0)):
            return "frequency must be finite and >= 0 where an instability was found"
        if not np.all(np.isposinf(t[self.kind == "none"])):
            return "thrust must be inf where the outcome is none"
        if not np.all(np.isnan(t[self.kind == "failed"])):
            return "thrust must be NaN where the outcome is failed"
        ok = self.kind != "failed"
        tm = self.thrust_max[ok]
        if not np.all(np.isfinite(tm) & (tm > 0.0)):
            return "thrust_max must be finite and > 0 where the outcome is not failed"
        m = self.modes
        if m.size and (m.min() < 0 or m.max() > self.n_modes):
            return f"modes has values outside 0..n_modes = {self.n_modes}"
        if not np.all(m[found] >= 1):
            return "modes must be >= 1 where an instability was found"
        if np.any(self.error[self.kind == "failed"] == ""):
            return "error must give the reason of every failed point"
        return None

    # -- named views ---------------------------------------------------------------------------
    @property
    def paper(self) -> bool:
        """Whether this is the paper's preset over ``(l1, kr, ks)`` (non-dimensional)."""
        return self.names == PAPER_AXES

    @property
    def shape(self) -> tuple:
        return self.thrust.shape

    def axis(self, name: str) -> np.ndarray:
        """The values of the axis ``name``."""
        if name not in self.names:
            raise ValueError(f"name: {name!r} is not an axis of this map; allowed: {', '.join(self.names)}")
        return self.values[self.names.index(name)]

    @property
    def l1(self) -> np.ndarray:
        """Joint positions ``l1`` of the paper's map."""
        return self._paper_axis("l1")

    @property
    def kr(self) -> np.ndarray:
        """Rotational joint stiffnesses ``kr L/EI`` of the paper's map."""
        return self._paper_axis("kr")

    @property
    def ks(self) -> np.ndarray:
        """Shear joint stiffnesses ``ks L^3/EI`` of the paper's map."""
        return self._paper_axis("ks")

    def _paper_axis(self, name: str) -> np.ndarray:
        if not self.paper:
            raise ValueError(f"{name}: only the paper's map has the axis {name!r}; use axis(name)")
        return self.axis(name)

    @property
    def p0cr(self) -> np.ndarray:
        """The paper's ``P0cr L^2 / EI`` (inf for "none", NaN for "failed")."""
        if self.thrust_unit != "EI/L^2":
            raise ValueError(f"p0cr: this map's thrust is in {self.thrust_unit}; use thrust")
        return self.thrust

    @property
    def p0_max(self) -> float:
        """The searched limit of every (non-failed) point, when it is one value (else NaN)."""
        tm = np.unique(self.thrust_max[self.kind != "failed"])
        return float(tm[0]) if tm.size == 1 else math.nan

    @property
    def instability(self) -> np.ndarray:
        """Outcome type per point: ``"divergence"``, ``"flutter 1-2"``, ``"flutter 2-3"``,
        ``"flutter 3-4"``, ``"flutter (other)"``, ``"none"`` or ``"failed"``."""
        out = np.full(self.shape, "none", dtype=object)
        fl = self.kind == "flutter"
        a, b = self.modes[..., 0], self.modes[..., 1]
        out[self.kind == "divergence"] = "divergence"
        for lo in (1, 2, 3):
            out[fl & (a == lo) & (b == lo + 1)] = f"flutter {lo}-{lo + 1}"
        out[fl & ~((b == a + 1) & (a >= 1) & (a <= 3))] = "flutter (other)"
        out[self.kind == "failed"] = "failed"
        return out.astype(str)

    @property
    def n_failed(self) -> int:
        """Number of points whose solve failed (see ``error``)."""
        return int(np.count_nonzero(self.kind == "failed"))

    def counts(self, l1_index: int | None = None) -> dict:
        """Number of points of each outcome type (see :attr:`instability`), failed included,
        over the whole map or at one index of the first axis (``l1`` on the paper's map)."""
        t = self.instability if l1_index is None else self.instability[self._first(l1_index)]
        c = Counter(np.ravel(t).tolist())
        return {k: c[k] for k in _TYPE_ORDER if c[k]}

    def summary(self) -> dict:
        """The counts of every outcome, the failures with their reasons."""
        return {
            "points": int(self.thrust.size),
            "kinds": {k: int(np.count_nonzero(self.kind == k)) for k in KINDS},
            "counts": self.counts(),
            "failed": self.n_failed,
            "failure_reasons": dict(Counter(self.error[self.kind == "failed"].tolist())),
            "thrust_unit": self.thrust_unit,
        }

    def _first(self, i) -> int:
        n = self.values[0].size
        if not _is_int(i):
            raise TypeError(f"l1_index must be an integer (-{n} <= l1_index < {n}), got {i!r}")
        return as_int("l1_index", i, -n, n - 1) % n

    def _index(self, index: tuple, named: dict | None = None) -> tuple:
        """Grid indices: one integer per axis, positional, or ``i, j, k`` by name on the paper's
        map (messages name them so)."""
        labels = ("i", "j", "k") if self.paper else tuple(f"index of {n}" for n in self.names)
        if named:
            unknown = set(named) - set(labels[len(index) :])
            if unknown or not self.paper:
                raise TypeError(f"index: unknown keyword(s) {sorted(named)}; allowed: one integer per axis")
            index = tuple(index) + tuple(named[k] for k in labels[len(index) :] if k in named)
        if len(index) != len(self.names):
            raise ValueError(f"index: needs {len(self.names)} integers (one per axis), got {len(index)}")
        out = []
        for label, v, i in zip(labels, self.values, index):
            n = v.size
            if not _is_int(i):
                raise TypeError(f"{label} must be an integer (-{n} <= {label} < {n}), got {i!r}")
            out.append(as_int(label, i, -n, n - 1) % n)
        return tuple(out)

    def vehicle_at(self, *index: int):
        """The vehicle at grid index ``index`` (one integer per axis). On the paper's map the
        non-dimensional vehicle ``L = EI = m = 1``; else the map's vehicle with the fields
        changed, its IMU and force point kept (a force point at the tail stays at the tail; an
        IMU beyond the tail of a shortened vehicle goes to the default position). The control
        of the point is :meth:`control_at`."""
        idx = self._index(index)
        point = {n: float(v[i]) for n, v, i in zip(self.names, self.values, idx)}
        if self.paper:
            from flexlv.dynamics.vehicle import Vehicle

            l1 = point["l1"]
            return Vehicle.two_segment(l1, 1.0 - l1, 1.0, 1.0, point["kr"], point["ks"])
        base = self.vehicle
        assert base is not None  # checked on construction
        w = vehicle_of(base, [(*parse_path(base, n), v) for n, v in point.items() if n not in CONTROL_AXES])
        x_force = w.length if base.x_force == base.length else base.x_force
        return w.replace(
            x_imu=base.x_imu if base.x_imu <= w.length else None,
            x_force=x_force if x_force <= w.length else None,
        )

    def control_at(self, *index: int) -> DirectionControl | None:
        """The direction control at grid index ``index``: the map's ``control`` with the
        ``control.gain`` and ``control.sensor_x`` of the point (None: the follower thrust)."""
        idx = self._index(index)
        if self.control is None:
            return None
        point = {n: float(v[i]) for n, v, i in zip(self.names, self.values, idx)}
        return DirectionControl(
            point.get("control.gain", self.control.gain), point.get("control.sensor_x", self.control.sensor_x)
        )

    def beam(self, i: int, j: int, k: int):
        """The :class:`flexlv.JointedBeam` at grid index ``(i, j, k)`` of the paper's map."""
        from flexlv.structure.beam import JointedBeam

        if not self.paper:
            raise ValueError("beam: only the paper's map (l1, kr, ks) is over jointed beams; use vehicle_at")
        i, j, k = self._index((), {"i": i, "j": j, "k": k})
        return JointedBeam(self.l1[i], self.kr[j], self.ks[k])

    def critical(self, *index: int, **named: int):
        """The result at grid index ``index`` as a :class:`flexlv.CriticalForce` (the paper's
        map) or the point's ``(thrust, kind, modes, frequency)`` as a dict.

        Raises
        ------
        flexlv.ConvergenceError
            Where the solve of that point failed (its recorded reason).
        """
        idx = self._index(index, named)
        kind = str(self.kind[idx])
        if kind == "failed":
            raise flexlv.ConvergenceError(f"point {idx} failed: {self.error[idx]}")
        modes = (int(self.modes[idx][0]), int(self.modes[idx][1]))
        if self.paper:
            from flexlv.structure.critical import CriticalForce

            freq = float(self.frequency[idx]) if kind == "flutter" else 0.0
            return CriticalForce(
                float(self.thrust[idx]), kind, modes, freq, self.n_modes, float(self.thrust_max[idx]), False
            )
        return {
            "thrust": float(self.thrust[idx]),
            "kind": kind,
            "modes": modes,
            "frequency": float(self.frequency[idx]),
        }

    # -- convergence ---------------------------------------------------------------------------
    def convergence(self, n_modes: int = 16, **kwargs: Any) -> MapConvergence:
        """The same grid at a higher N and the relative difference (see :class:`MapConvergence`).

        ``kwargs`` go to the map function (executor, progress, checkpoint, chunk_size).
        """
        n_hi = as_int("n_modes", n_modes, self.n_modes + 1, _core.MAX_MODES)
        if self.paper:
            from flexlv.maps.grid import stability_map

            l1, kr, ks = self.values
            high = stability_map(l1, kr, ks, n_modes=n_hi, n_monitor=self.n_monitor, **kwargs)
        else:
            from flexlv.maps.vehicle_grid import vehicle_stability_map

            assert self.vehicle is not None  # checked on construction
            if self.damping is not None and len(set(self.damping)) > 1:
                raise ValueError(
                    "convergence: this map's damping differs per mode; compute the higher N with "
                    "vehicle_stability_map and its own damping ratios, then MapConvergence(low, high)"
                )
            high = vehicle_stability_map(
                self.vehicle,
                dict(zip(self.names, self.values)),
                n_modes=n_hi,
                n_monitor=self.n_monitor,
                damping=None if self.damping is None else self.damping[0],
                control=self.control,
                **kwargs,
            )
        return MapConvergence(low=self, high=high)

    # -- labelled data -------------------------------------------------------------------------
    def to_xarray(self):
        """The map as an :class:`xarray.Dataset`, one dimension per axis.

        Dimensions are named ``joints_0_kr`` for ``joints[0].kr`` (the path in the coordinate's
        ``parameter`` attribute and in the dataset's ``parameters`` attribute, with units and a
        description); ``l1``, ``kr``, ``ks`` on the paper's map. Variables ``thrust``, ``kind``
        (strings), ``modes`` (extra dimension ``mode``), ``frequency``, ``thrust_max`` and
        ``error``. ``ds.to_netcdf(path, engine="h5netcdf")`` writes it; :meth:`from_xarray`
        reads it back, transposed or not.
        """
        import xarray as xr

        dims = tuple(_dim(n) for n in self.names)
        coords: dict = {}
        for dim, name, v in zip(dims, self.names, self.values):
            coords[dim] = (
                dim,
                v,
                {"long_name": axis_description(name), "parameter": name, "units": axis_unit(name)},
            )
        coords["mode"] = ("mode", np.array([1, 2], dtype=np.int16), {"long_name": "first / second mode"})
        tu, fu = self.thrust_unit, self.frequency_unit
        data = {
            "thrust": (
                dims,
                self.thrust,
                {"long_name": "critical thrust", "units": tu, "description": "inf: none; NaN: failed"},
            ),
            "kind": (dims, self.kind.astype(str), {"long_name": "outcome", "allowed": " ".join(KINDS)}),
            "modes": (
                dims + ("mode",),
                self.modes.astype(np.int16),
                {"long_name": "modes involved (1-based)", "description": "0 for none and failed"},
            ),
            "frequency": (dims, self.frequency, {"long_name": "frequency where the modes meet", "units": fu}),
            "thrust_max": (dims, self.thrust_max, {"long_name": "searched thrust limit", "units": tu}),
            "error": (dims, self.error.astype(str), {"long_name": "reason of a failed solve"}),
        }
        attrs = {
            "title": "flexlv stability map",
            "format": _FORMAT,
            "parameters": json.dumps(list(self.names)),
            "n_modes": int(self.n_modes),
            "n_monitor": int(self.n_monitor),
            "damping": json.dumps(None if self.damping is None else list(self.damping)),
            "vehicle": json.dumps(None if self.vehicle is None else vehicle_json(self.vehicle)),
            "control": json.dumps(
                None
                if self.control is None
                else {"gain": self.control.gain, "sensor_x": self.control.sensor_x}
            ),
            "thrust_unit": tu,
            "frequency_unit": fu,
            "flexlv_version": flexlv.__version__,
        }
        return xr.Dataset(data, coords=coords, attrs=attrs)

    @classmethod
    def from_xarray(cls, ds) -> StabilityMap:
        """The map of a dataset made by :meth:`to_xarray` (e.g. read back from NetCDF).

        Every variable is read by its dimension names (a transposed dataset gives the same map)
        and everything is validated: the names, dimensions, shapes and dtypes, ``n_monitor <=
        n_modes``, modes in ``0..n_modes``, the outcomes in the allowed set (a missing or NaN
        kind is an error), finite frequencies where an instability is reported.

        Raises
        ------
        ValueError
            Saying what is wrong with ``ds``.
        TypeError
            If ``ds`` is not an ``xarray.Dataset``.
        """
        import xarray as xr

        if not isinstance(ds, xr.Dataset):
            raise TypeError(f"ds must be an xarray.Dataset, got {type(ds).__name__}")
        try:
            return cls(**_arguments_of(ds))
        except ValueError as exc:
            raise ValueError(f"ds: not a valid flexlv stability map: {exc}") from None

    # -- files ---------------------------------------------------------------------------------
    def save(self, path) -> Path:
        """Write the map to ``path`` as NetCDF (h5netcdf engine, :meth:`to_xarray`); returns the
        path written."""
        if not isinstance(path, (str, os.PathLike)) or path == "":
            raise TypeError(f"path must be a file path (str or os.PathLike), got {path!r}")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.to_xarray().to_netcdf(path, engine="h5netcdf")
        return path

    @classmethod
    def load(cls, path) -> StabilityMap:
        """Read a map written by :meth:`save`.

        Only a regular file of at most :data:`MAX_MAP_FILE_BYTES` is opened (a FIFO or a device
        is refused without reading it); every variable's dimensions, shape and dtype are checked
        before its data is read, then the map is validated as :meth:`from_xarray` does.

        Raises
        ------
        ValueError
            Naming the file and what is wrong with it.
        TypeError
            If ``path`` is not a path.
        """
        import xarray as xr

        if not isinstance(path, (str, os.PathLike)) or path == "":
            raise TypeError(f"path must be a file path (str or os.PathLike), got {path!r}")
        p = check_map_file(path)
        try:
            with xr.open_dataset(p, engine="h5netcdf", cache=False) as ds:
                _check_declared(ds)
                return cls.from_xarray(ds.load())
        except ValueError as exc:
            raise ValueError(f"path: {path} is not a flexlv stability map (or is damaged): {exc}") from None
        except (OSError, KeyError, RuntimeError, TypeError) as exc:
            raise ValueError(
                f"path: {path} is not a flexlv stability map (or is damaged): {type(exc).__name__}: {exc}"
            ) from None

    # -- plots ---------------------------------------------------------------------------------
    def plot(self, l1_index: int | None = None, style: str = "heatmap", ax=None, cmap: str = "viridis"):
        """The critical thrust over the map.

        On the paper's map: ``P0cr`` over ``(kr, ks)`` with the instability type marked (paper
        Figs. 7-10), one panel per ``l1`` or the one at ``l1_index``; ``style`` ``"heatmap"`` or
        ``"surface"``; returns the figure. On a vehicle map over one or two parameters: a curve
        marked by kind, or a colour map (MN) with the flutter/divergence boundary and the failed
        points; an axis spanning more than a factor 20 is drawn logarithmic; returns the axes.
        ``style="lines"`` on a map over two parameters: the critical thrust against the first,
        one line per value of the second, flutter solid and divergence dashed (the direction
        control's gain and sensor, say).
        """
        if self.paper:
            from flexlv.maps import _plot as _maps_plot

            if style not in ("heatmap", "surface"):
                raise ValueError(f"style must be 'heatmap' or 'surface', got {style!r}")
            idx = list(range(self.l1.size)) if l1_index is None else [self._first(l1_index)]
            if ax is not None and len(idx) != 1:
                raise ValueError("ax: pass l1_index as well to draw into a given axes")
            return _maps_plot.map_figure(self, idx, style, ax)
        if l1_index is not None:
            raise ValueError("l1_index: only for the paper's map (l1, kr, ks)")
        if style == "lines":
            return _plot_lines(self, ax)
        if style != "heatmap":
            raise ValueError(f"style must be 'heatmap' or 'lines' on a vehicle map, got {style!r}")
        return _plot_vehicle_map(self, ax, cmap)

    def __repr__(self) -> str:
        axes = " x ".join(f"{n} ({v.size})" for n, v in zip(self.names, self.values))
        fin = self.thrust[np.isfinite(self.thrust)]
        rng = f"[{fin.min():.5g}, {fin.max():.5g}] {self.thrust_unit}" if fin.size else "[]"
        c = ", ".join(f"{k}: {v}" for k, v in self.counts().items())
        return f"StabilityMap({axes}, N = {self.n_modes}, n_monitor = {self.n_monitor}, thrust in {rng}; {c})"


# ----------------------------------------------------------------------------------------------
# reading a dataset by dimension name, and a file without trusting it
# ----------------------------------------------------------------------------------------------
def _attr(ds, name: str):
    if name not in ds.attrs:
        raise ValueError(f"the attribute {name!r} is missing")
    return ds.attrs[name]


def _json_attr(ds, name: str):
    raw = _attr(ds, name)
    if not isinstance(raw, str) or len(raw) > 1_000_000:
        raise ValueError(f"the attribute {name!r} must be a JSON string")
    try:
        return json.loads(raw)
    except (json.JSONDecodeError, RecursionError):
        raise ValueError(f"the attribute {name!r} is not valid JSON") from None


def _int_attr(ds, name: str) -> int:
    v = _attr(ds, name)
    if isinstance(v, np.ndarray) and v.shape == ():
        v = v[()]
    if not _is_int(v):
        raise ValueError(f"the attribute {name!r} must be an integer, got {v!r}")
    return int(v)


def _names_and_dims(ds) -> tuple[tuple, tuple]:
    names = _json_attr(ds, "parameters")
    if not isinstance(names, list) or not names or not all(isinstance(n, str) for n in names):
        raise ValueError("the attribute 'parameters' must list the axis names")
    dims = tuple(_dim(n) for n in names)
    if len(set(dims)) != len(dims):
        raise ValueError(f"the axis names {names} are not distinct")
    return tuple(names), dims


def _arguments_of(ds) -> dict:
    """The constructor arguments of the map in ``ds``, every variable read by dimension name."""
    fmt = ds.attrs.get("format")
    if fmt != _FORMAT:
        raise ValueError(f"format is {fmt!r}, expected {_FORMAT!r}")
    names, dims = _names_and_dims(ds)
    values = []
    for name, dim in zip(names, dims):
        if dim not in ds.coords or ds[dim].dims != (dim,):
            raise ValueError(f"the axis {name} needs the 1-D coordinate {dim!r}")
        c = ds[dim].values
        if c.dtype.kind not in "fiu":
            raise ValueError(f"the coordinate {dim!r} must be numbers, got dtype {c.dtype}")
        values.append(np.ascontiguousarray(c, dtype=float))
    out: dict = {"names": names, "values": tuple(values)}
    want = {v: dims for v in _VARIABLES}
    want["modes"] = dims + ("mode",)
    for var, vdims in want.items():
        if var not in ds.data_vars:
            raise ValueError(f"the variable {var!r} is missing")
        da = ds[var]
        if set(da.dims) != set(vdims) or len(da.dims) != len(vdims):
            raise ValueError(
                f"the variable {var!r} has the dimensions {da.dims}; expected {vdims} in any order"
            )
        a = da.transpose(*vdims).values
        if var == "kind" or var == "error":
            if a.dtype.kind not in "UO" or not all(isinstance(s, str) for s in a.ravel()[: a.size]):
                raise ValueError(f"the variable {var!r} must hold strings, got dtype {a.dtype}")
            a = a.astype(str)
            if var == "error" and a.dtype.itemsize > 4 * MAX_REASON:
                raise ValueError(f"the variable 'error' holds reasons longer than {MAX_REASON} characters")
        elif var == "modes":
            if a.dtype.kind not in "iu":
                raise ValueError(f"the variable 'modes' must be integers, got dtype {a.dtype}")
            if "mode" not in ds.coords or ds["mode"].values.tolist() != [1, 2]:
                raise ValueError("the coordinate 'mode' must be [1, 2]")
            a = a.astype(np.int64)
        else:
            if a.dtype.kind != "f":
                raise ValueError(f"the variable {var!r} must be floating point, got dtype {a.dtype}")
            a = a.astype(float)
        out[var] = np.ascontiguousarray(a)
    out["n_modes"] = _int_attr(ds, "n_modes")
    out["n_monitor"] = _int_attr(ds, "n_monitor")
    damping = _json_attr(ds, "damping")
    if damping is not None:
        if not isinstance(damping, list) or not all(isinstance(z, (int, float)) for z in damping):
            raise ValueError("the attribute 'damping' must be null or a list of ratios")
        damping = tuple(float(z) for z in damping)
    out["damping"] = damping
    vehicle = _json_attr(ds, "vehicle")
    try:
        out["vehicle"] = None if vehicle is None else vehicle_from_json(vehicle)
    except (TypeError, ValueError, KeyError, AttributeError) as exc:
        raise ValueError(f"the attribute 'vehicle' is not a vehicle ({type(exc).__name__}: {exc})") from None
    control = _json_attr(ds, "control") if "control" in ds.attrs else None
    if control is not None:
        if not isinstance(control, dict) or set(control) != {"gain", "sensor_x"}:
            raise ValueError("the attribute 'control' must be null or {gain, sensor_x}")
        try:
            out["control"] = DirectionControl(control["gain"], control["sensor_x"])
        except (TypeError, ValueError) as exc:
            raise ValueError(f"the attribute 'control' is not a direction control ({exc})") from None
    for unit in ("thrust_unit", "frequency_unit"):
        u = _attr(ds, unit)
        if not isinstance(u, str):
            raise ValueError(f"the attribute {unit!r} must be a string")
        out[unit] = u
    if names == PAPER_AXES and (out["thrust_unit"], out["frequency_unit"]) != ("EI/L^2", "omega_1(0)"):
        raise ValueError("the paper's map has thrust_unit 'EI/L^2' and frequency_unit 'omega_1(0)'")
    if names != PAPER_AXES and (out["thrust_unit"], out["frequency_unit"]) != ("N", "rad/s"):
        raise ValueError("a vehicle map has thrust_unit 'N' and frequency_unit 'rad/s'")
    return out


def check_map_file(path) -> Path:
    """``Path(path)`` if it is a regular file of at most :data:`MAX_MAP_FILE_BYTES` (checked
    without opening it); else a ValueError naming it."""
    p = Path(path)
    regular_file("path", p, MAX_MAP_FILE_BYTES)
    return p


def _check_declared(ds) -> None:
    """The declared sizes of a lazily opened dataset, before any data is read."""
    names, dims = _names_and_dims(ds)
    for d, n in ds.sizes.items():
        if n > MAX_POINTS:
            raise ValueError(f"the dimension {d!r} declares {n} entries; allowed: at most {MAX_POINTS}")
    total = math.prod(int(ds.sizes.get(d, 0)) for d in dims)
    if total > MAX_POINTS:
        raise ValueError(f"the axes declare {total} points; allowed: at most {MAX_POINTS}")
    budget = 0
    for var in ds.variables.values():
        size = math.prod(var.shape) if var.shape else 1
        itemsize = var.dtype.itemsize if var.dtype.kind != "O" else 64  # a short string each
        budget += size * itemsize
    if budget > MAX_DECLARED_BYTES:
        raise ValueError(f"the variables declare {budget} bytes; allowed: at most {MAX_DECLARED_BYTES}")


# ----------------------------------------------------------------------------------------------
# the vehicle map's plot
# ----------------------------------------------------------------------------------------------
def _log_scale(setter, v: np.ndarray) -> None:
    if v.size > 1 and np.all(v > 0) and v.max() / v.min() > 20:
        setter("log")


def _plot_lines(m: StabilityMap, ax):
    import matplotlib.pyplot as plt

    if len(m.names) != 2:
        raise ValueError(f"plot: style 'lines' needs a map over two parameters, this one has {len(m.names)}")
    if ax is None:
        _, ax = plt.subplots(figsize=(6.4, 4.2))
    (x, y), units = m.values, [axis_unit(n) for n in m.names]
    mn = np.where(np.isfinite(m.thrust), m.thrust / 1e6, np.nan)
    for j, v in enumerate(y):
        (line,) = ax.plot(x, np.where(m.kind[:, j] == "flutter", mn[:, j], np.nan), "-")
        ax.plot(
            x,
            np.where(m.kind[:, j] == "divergence", mn[:, j], np.nan),
            "--",
            color=line.get_color(),
            label=f"{axis_description(m.names[1])} {v:g} {units[1]}",
        )
    ax.set_xlabel(f"{axis_description(m.names[0])} [{units[0]}]")
    ax.set_ylabel("critical thrust [MN]")
    ax.set_title("critical thrust: flutter solid, divergence dashed")
    ax.legend(fontsize="small")
    return ax


def _plot_vehicle_map(m: StabilityMap, ax, cmap: str):
    import matplotlib.pyplot as plt

    if len(m.names) not in (1, 2):
        raise ValueError(f"plot: needs a map over one or two parameters, this one has {len(m.names)}")
    if not all(np.all(np.isfinite(v)) for v in m.values):
        raise ValueError("plot: an axis holds inf (a rigid joint); plot a sub-map without it")
    if ax is None:
        _, ax = plt.subplots(figsize=(6.5, 5))
    c = m.summary()["kinds"]
    title = f"flutter {c['flutter']}, divergence {c['divergence']}, none {c['none']}, failed {c['failed']}"
    mn = np.where(np.isfinite(m.thrust), m.thrust / 1e6, np.nan)
    units = [axis_unit(n) for n in m.names]
    if len(m.names) == 1:
        (x,) = m.values
        ax.plot(x, mn, "-", color="0.6", lw=1)
        for k, marker in (("flutter", "o"), ("divergence", "s"), ("failed", "x")):
            sel = m.kind == k
            if sel.any():
                y = mn[sel] if k != "failed" else np.zeros(int(sel.sum()))
                ax.plot(x[sel], y, marker, ms=5, ls="none", label=k)
        ax.set_ylabel("critical thrust [MN]")
        ax.legend(fontsize="small")
        _log_scale(ax.set_xscale, x)
        ax.set_xlabel(f"{m.names[0]} [{units[0]}]")
        ax.set_title(title)
        return ax
    x, y = m.values
    mesh = ax.pcolormesh(x, y, mn.T, shading="nearest", cmap=cmap)
    ax.figure.colorbar(mesh, ax=ax, label="critical thrust [MN]")
    div = (m.kind == "divergence").T.astype(float)
    if 0 < div.sum() < div.size and min(div.shape) > 1:
        ax.contour(x, y, div, levels=[0.5], colors="w", linewidths=1.2)
    bad = np.argwhere(m.kind == "failed")
    if bad.size:
        ax.plot(x[bad[:, 0]], y[bad[:, 1]], "rx", ms=5, label="failed")
        ax.legend(fontsize="small")
    _log_scale(ax.set_xscale, x)
    _log_scale(ax.set_yscale, y)
    ax.set_xlabel(f"{m.names[0]} [{units[0]}]")
    ax.set_ylabel(f"{m.names[1]} [{units[1]}]")
    ax.set_title(title)
    return ax


# ----------------------------------------------------------------------------------------------
# convergence in N
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class MapConvergence:
    """A map beside the same map at a higher N.

    Attributes
    ----------
    low, high : StabilityMap
        Same axes, ``low.n_modes < high.n_modes``.
    """

    low: StabilityMap
    high: StabilityMap

    def __post_init__(self):
        lo, hi = self.low, self.high
        if lo.names != hi.names or not all(np.array_equal(a, b) for a, b in zip(lo.values, hi.values)):
            raise ValueError("low, high: the two maps must have the same axes")

    @property
    def relative_difference(self) -> np.ndarray:
        """``(thrust(N_low) - thrust(N_high)) / thrust(N_high)`` (NaN where either has no result)."""
        lo, hi = self.low.thrust, self.high.thrust
        with np.errstate(invalid="ignore", divide="ignore"):
            d = (lo - hi) / hi
        return np.where(np.isfinite(lo) & np.isfinite(hi), d, np.nan)

    @property
    def type_changed(self) -> np.ndarray:
        """True where the instability type (kind or meeting modes) differs between the two N."""
        return self.low.instability != self.high.instability

    def not_converged(self, rtol: float = 0.01) -> np.ndarray:
        """True where ``|relative difference| > rtol`` or the type changed."""
        d = self.relative_difference
        return ~(np.abs(d) <= rtol) | self.type_changed

    def summary(self, rtol: float = 0.01) -> dict:
        """Per value of the first axis: the fraction not converged at ``rtol``, max |rel.
        diff.| and type changes."""
        d = self.relative_difference
        nc = self.not_converged(rtol)
        out = {}
        for i, v in enumerate(self.low.values[0]):
            out[f"{v:g}"] = {
                "not_converged_fraction": float(nc[i].mean()),
                "max_abs_relative_difference": float(np.nanmax(np.abs(d[i])))
                if np.isfinite(d[i]).any()
                else None,
                "type_changes": int(self.type_changed[i].sum()),
            }
        return out

    def plot(self, rtol: float = 0.01, l1_index: int | None = None):
        """Relative difference map per l1 (percent), with the ``rtol`` contour and type changes
        (the paper's maps).

        Returns
        -------
        matplotlib.figure.Figure
        """
        from flexlv.maps import _plot as _maps_plot

        if not self.low.paper:
            raise ValueError("plot: only for the paper's maps (l1, kr, ks)")
        rtol = as_finite_float("rtol", rtol, 0.0, 1.0, "0 < rtol < 1", open_lo=True, open_hi=True)
        idx = None if l1_index is None else self.low._first(l1_index)
        return _maps_plot.convergence_figure(self, rtol, idx)

    def __repr__(self) -> str:
        d = np.abs(self.relative_difference)
        mx = np.nanmax(d) if np.isfinite(d).any() else float("nan")
        return (
            f"MapConvergence(N = {self.low.n_modes} vs {self.high.n_modes}, {d.size} points, "
            f"max |rel. diff.| = {mx:.3g}, not converged at 1%: {int(self.not_converged(0.01).sum())}, "
            f"type changes: {int(self.type_changed.sum())})"
        )
