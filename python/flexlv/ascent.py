"""An ascent on which the propellant burns: frozen-time points with the vehicle of each time.

An :class:`Ascent` is a table in time (``time``, ``thrust``, propellant per tank, ``dynamic_pressure``
q̄, ``speed``, ``cn_alpha`` CNα, ``x_cp``, ``drag``) on a dry structure (a :class:`flexlv.Vehicle`
without propellant) with its :class:`Tank` s. At every time the vehicle's mass distribution is
the structure's plus the propellant left in each tank, so its modes are those of that time:
:meth:`Ascent.points` gives, per row, an :class:`AscentState` with that :class:`flexlv.Vehicle`
and the flight condition, from which the margins of each frozen time are evaluated.

The tank model
--------------
A tank occupies ``x_start <= x <= x_end`` (m from the nose) and holds at most ``capacity`` kg
(the propellant loaded). With ``p`` kg left, the propellant adds to the structure's mass per
length (Eq. A1 of ``docs/nastran.md``)

- ``distribution="settled"`` (the default): the liquid lies at the aft end of the tank, where
  the axial acceleration holds it, with the density of the full tank:
  ``mu = capacity / (x_end - x_start)`` on ``x_end - (p / capacity) (x_end - x_start) <= x <= x_end``;
- ``distribution="uniform"``: spread over the whole tank, ``mu = p / (x_end - x_start)``.

The vehicle of a time is cut at the tank ends and at the liquid's surface (rigid joints there:
the structure is continuous), with the structure's own joints and point masses unchanged. A
surface closer than ``MIN_CUT L`` to another cut moves onto it (the density keeping the liquid's
mass), and a column shorter than that is a point mass at its centroid. The
liquid moves with the wall (no slosh; the slosh modes are another model's).

Example
-------
>>> import flexlv
>>> asc = flexlv.ascent.example_ascent_table()
>>> f = asc.bending_frequencies(1)[:, 0]
>>> bool(f[-1] > f[0])
True
"""

from __future__ import annotations

import csv
import math
import numbers
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from flexlv._validate import as_finite_float, as_int, as_real_array
from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle
from flexlv.io.files import as_path, read_regular

__all__ = [
    "COLUMNS",
    "MAX_CSV_BYTES",
    "MAX_CSV_LINE",
    "MIN_CUT",
    "Ascent",
    "AscentState",
    "Tank",
    "dry_structure",
    "example_ascent_table",
    "vehicle_with_propellant",
]

#: The flight-condition columns of an ascent table (the propellant columns are
#: ``propellant_<tank name>``), with their units.
COLUMNS = {
    "time": "s",
    "thrust": "N",
    "dynamic_pressure": "Pa",
    "speed": "m/s",
    "cn_alpha": "1/rad",
    "x_cp": "m from the nose",
    "drag": "N",
}
#: A settled liquid's surface within ``MIN_CUT * L`` of another cut moves onto it (see
#: :func:`vehicle_with_propellant`).
MIN_CUT = 1e-3
#: Largest ascent CSV read (bytes).
MAX_CSV_BYTES = 20_000_000
#: Longest line of an ascent CSV (characters): a row of numbers, not a dump.
MAX_CSV_LINE = 10_000
_DISTRIBUTIONS = ("settled", "uniform")


@dataclass(frozen=True)
class Tank:
    """A propellant tank: ``name``, its extent ``x_start`` to ``x_end`` (m from the nose) and its
    ``capacity`` (kg, the propellant loaded)."""

    name: str
    x_start: float
    x_end: float
    capacity: float

    def __post_init__(self):
        if not isinstance(self.name, str) or not self.name.isidentifier():
            raise ValueError(f"Tank.name = {self.name!r}; allowed: a name of letters, digits and _")
        for f in ("x_start", "x_end"):
            object.__setattr__(self, f, as_finite_float(f"Tank.{f}", getattr(self, f), 0.0))
        if not self.x_end > self.x_start:
            raise ValueError(f"Tank {self.name}: x_end = {self.x_end:g} must be > x_start = {self.x_start:g}")
        object.__setattr__(
            self,
            "capacity",
            as_finite_float("Tank.capacity", self.capacity, 0.0, open_lo=True, allowed="capacity > 0 kg"),
        )

    @property
    def length(self) -> float:
        return self.x_end - self.x_start

    @classmethod
    def of_segment(cls, vehicle: Vehicle, index: int, capacity: float, name: str | None = None) -> Tank:
        """A tank over the whole of segment ``index`` of ``vehicle``."""
        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
        if name is not None and not isinstance(name, str):
            raise TypeError(f"name must be a str or None, got {type(name).__name__}")
        i = as_int("index", index, 0, len(vehicle.segments) - 1)
        x0 = sum(s.length for s in vehicle.segments[:i])
        return cls(name or f"segment{i}", x0, x0 + vehicle.segments[i].length, capacity)

    def added(self, propellant: float, distribution: str) -> tuple[float, float, float]:
        """Eq. A1: ``(x_a, x_b, mu)``, the interval and mass per length the propellant adds."""
        if distribution == "uniform":
            return self.x_start, self.x_end, propellant / self.length
        filled = self.length * propellant / self.capacity
        return self.x_end - filled, self.x_end, self.capacity / self.length


def _check_distribution(distribution) -> str:
    if not isinstance(distribution, str) or distribution not in _DISTRIBUTIONS:
        raise ValueError(f"distribution = {distribution!r}; allowed: 'settled' or 'uniform'")
    return distribution


def _check_tanks(structure: Vehicle, tanks) -> tuple[Tank, ...]:
    if not isinstance(structure, Vehicle):
        raise TypeError(f"structure must be a flexlv.Vehicle, got {type(structure).__name__}")
    if isinstance(tanks, Tank) or not isinstance(tanks, Sequence) or not tanks:
        raise TypeError("tanks must be a non-empty list of flexlv.ascent.Tank")
    for i, t in enumerate(tanks):
        if not isinstance(t, Tank):
            raise TypeError(f"tanks[{i}] must be a flexlv.ascent.Tank, got {type(t).__name__}")
        if t.x_end > structure.length * (1 + 1e-12):
            raise ValueError(
                f"Tank {t.name}: x_end = {t.x_end:g} m is beyond the vehicle (L = {structure.length:g} m)"
            )
    names = [t.name for t in tanks]
    if len(set(names)) != len(names):
        raise ValueError(f"tanks: names must be unique, got {names}")
    order = sorted(tanks, key=lambda t: t.x_start)
    for a, b in zip(order[:-1], order[1:]):
        if b.x_start < a.x_end:
            raise ValueError(
                f"tanks {a.name} and {b.name} overlap ({a.x_start:g}-{a.x_end:g} m, {b.x_start:g}-{b.x_end:g} m)"
            )
    return tuple(tanks)


def _redistribute(
    structure: Vehicle, adds: list[tuple[float, float, float]], what: str, point_masses=None
) -> Vehicle:
    """``structure`` with ``mu`` kg/m added on each ``(x_a, x_b, mu)`` of ``adds``: cut at the
    interval ends (rigid joints there), its joints and point masses kept."""
    bounds = np.concatenate([[0.0], np.cumsum([s.length for s in structure.segments])])
    L = float(bounds[-1])
    snap = 1e-9 * L
    adds = [(max(xa, 0.0), min(xb, L), mu) for xa, xb, mu in adds if xb - xa > snap]
    xs = sorted(set(bounds.tolist()) | {x for xa, xb, _ in adds for x in (xa, xb)})
    cuts = [0.0]
    for x in xs[1:]:
        if x - cuts[-1] > snap:
            cuts.append(x)
        elif any(abs(bb - x) <= snap for bb in bounds):  # a surface within 1e-9 L of a bound
            cuts[-1] = float(min(bounds, key=lambda bb: abs(bb - x)))
    cuts[-1] = L
    segs: list[Segment] = []
    joints: list[Joint] = []
    prev = None
    for a, b in zip(cuts[:-1], cuts[1:]):
        mid = 0.5 * (a + b)
        k = int(min(np.searchsorted(bounds, mid, side="right") - 1, len(structure.segments) - 1))
        s = structure.segments[k]
        m = s.mass_per_length + sum(mu for xa, xb, mu in adds if xa <= mid <= xb)
        if not m > 0:
            raise ValueError(
                f"{what}: the mass per length at {mid:g} m would be {m:g} kg/m; allowed: > 0 "
                f"(the structure has {s.mass_per_length:g} kg/m there)"
            )
        if prev is not None:
            if k != prev:
                joints.append(structure.joints[prev])
            elif math.isclose(segs[-1].mass_per_length, m, rel_tol=1e-14):
                last = segs[-1]
                segs[-1] = replace(last, length=last.length + (b - a))
                continue
            else:
                joints.append(Joint.rigid())
        # the propellant adds mass per length; the section's shear stiffness and rotary inertia stay
        segs.append(replace(s, length=b - a, mass_per_length=m))
        prev = k
    pms = structure.point_masses if point_masses is None else point_masses
    return Vehicle(segs, joints, pms, x_imu=structure.x_imu, x_force=structure.x_force)


def vehicle_with_propellant(
    structure: Vehicle, tanks: Sequence[Tank], propellant, distribution: str = "settled"
) -> Vehicle:
    """The vehicle of the structure with ``propellant[k]`` kg in ``tanks[k]`` (Eq. A1).

    A settled liquid's surface closer than :data:`MIN_CUT` ``L`` to another cut (a segment end or
    a tank end) moves onto it, its density adjusted to keep its mass; a column shorter than
    that is a point mass at its centroid (a segment that short would be ill-conditioned).
    """
    tanks = _check_tanks(structure, tanks)
    distribution = _check_distribution(distribution)
    if isinstance(propellant, (str, bytes, Mapping)):
        raise TypeError(f"propellant must be an array of kg, one per tank, got {type(propellant).__name__}")
    prop = _column("propellant", propellant, len(tanks))
    for t, p in zip(tanks, prop):
        if not 0.0 <= p <= t.capacity:
            raise ValueError(
                f"propellant = {p:g} kg in tank {t.name}; allowed: 0 <= propellant <= {t.capacity:g}"
            )
    L = structure.length
    h_min = MIN_CUT * L
    bounds = np.concatenate([[0.0], np.cumsum([s.length for s in structure.segments])])
    cuts = sorted({*bounds.tolist(), *(x for t in tanks for x in (t.x_start, t.x_end))})
    adds = []
    extra: dict[float, float] = {}
    for t, p in zip(tanks, prop):
        if not p > 0.0:
            continue
        xa, xb, mu = t.added(float(p), distribution)
        if distribution == "settled":
            if xb - xa < h_min:
                x = 0.5 * (xa + xb)
                near = min(bounds, key=lambda c: abs(c - x))
                if abs(near - x) < 2e-6 * L:  # the core's closest approach of a mass to a segment end
                    x = float(near)
                extra[x] = extra.get(x, 0.0) + float(p)
                continue
            near = min(cuts, key=lambda c: abs(c - xa))
            if abs(near - xa) < h_min and near < xb:
                xa, mu = near, float(p) / (xb - near)
        adds.append((xa, xb, mu))
    pms = list(structure.point_masses)
    for x, m in sorted(extra.items()):
        same = [k for k, pm in enumerate(pms) if abs(pm.x - x) <= 1e-12 * L]
        if same:
            pm = pms[same[0]]
            pms[same[0]] = PointMass(pm.x, pm.mass + m, pm.inertia)
        else:
            pms.append(PointMass(x, m, 0.0))
    pms.sort(key=lambda pm: pm.x)
    return _redistribute(structure, adds, "propellant", pms)


def dry_structure(loaded: Vehicle, tanks: Sequence[Tank]) -> Vehicle:
    """The dry structure of a vehicle given loaded (full tanks): ``loaded`` with each tank's
    ``capacity / length`` taken off its mass per length over the tank."""
    if not isinstance(loaded, Vehicle):
        raise TypeError(f"loaded must be a flexlv.Vehicle, got {type(loaded).__name__}")
    tanks = _check_tanks(loaded, tanks)
    return _redistribute(loaded, [(t.x_start, t.x_end, -t.capacity / t.length) for t in tanks], "tanks")


@dataclass(frozen=True)
class AscentState:
    """One frozen time of an ascent: the vehicle of that time and its flight condition.

    Attributes
    ----------
    time : float
        s.
    vehicle : Vehicle
        The structure with the propellant left (its mass distribution of that time).
    propellant : dict[str, float]
        kg left in each tank.
    thrust, dynamic_pressure, speed, cn_alpha, x_cp, drag : float
        N, Pa, m/s, 1/rad, m from the nose, N.
    """

    time: float
    vehicle: Vehicle
    propellant: dict
    thrust: float
    dynamic_pressure: float
    speed: float
    cn_alpha: float
    x_cp: float
    drag: float

    @property
    def mass(self) -> float:
        """Vehicle mass, kg."""
        return self.vehicle.mass


def _column(name: str, values, n: int | None) -> np.ndarray:
    if isinstance(values, (str, bytes)) or isinstance(values, numbers.Number):
        raise TypeError(f"{name} must be an array of numbers, got {type(values).__name__}")
    a = as_real_array(name, values)  # no bool, complex, string or object silently converted
    if a.ndim != 1:
        raise ValueError(f"{name} must be 1-D, got shape {a.shape}")
    if n is not None and a.size != n:
        raise ValueError(f"{name} has {a.size} values; the table has {n} times")
    bad = ~np.isfinite(a)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise ValueError(f"{name}[{k}] = {a[k]} is not finite")
    return a


def _range(name: str, a: np.ndarray, lo: float, hi: float, allowed: str) -> None:
    bad = (a < lo) | (a > hi)
    if np.any(bad):
        k = int(np.argmax(bad))
        raise ValueError(f"{name}[{k}] = {a[k]:g} is out of range; allowed: {allowed}")


class Ascent:
    """A table of frozen times along an ascent on a dry structure with tanks.

    Parameters
    ----------
    structure : Vehicle
        The vehicle without propellant (:func:`dry_structure` from a loaded one).
    tanks : sequence of Tank
    time : array_like
        s, strictly increasing, at least 2 rows.
    thrust : array_like
        N, >= 0.
    propellant : mapping of str to array_like, or array_like of shape (n_times, n_tanks)
        kg left in each tank (by tank name, or columns in the order of ``tanks``);
        ``0 <= propellant <= capacity``.
    dynamic_pressure, speed, drag : array_like
        Pa, m/s, N; >= 0.
    cn_alpha : array_like
        Normal-force slope CNα, 1/rad; ``|CNα| <= 100``.
    x_cp : array_like
        Centre of pressure, m from the nose, within the vehicle.
    distribution : {"settled", "uniform"}
        Where the propellant left lies in its tank (see the module documentation).

    Raises
    ------
    ValueError
        Naming the column and the row: non-monotonic time, a value out of range, propellant
        negative or more than loaded, a table of fewer than 2 rows.
    TypeError
        A column that is not an array of real numbers.
    """

    def __init__(
        self,
        structure: Vehicle,
        tanks: Sequence[Tank],
        *,
        time,
        thrust,
        propellant,
        dynamic_pressure,
        speed,
        cn_alpha,
        x_cp,
        drag,
        distribution: str = "settled",
    ):
        self.tanks = _check_tanks(structure, tanks)
        self.structure = structure
        self.distribution = _check_distribution(distribution)
        t = _column("time", time, None)
        n = t.size
        if n < 2:
            raise ValueError(f"time: an ascent needs at least 2 times, got {n}")
        dt = np.diff(t)
        if np.any(dt <= 0):
            k = int(np.argmax(dt <= 0)) + 1
            raise ValueError(
                f"time[{k}] = {t[k]:g} s is not after time[{k - 1}] = {t[k - 1]:g} s: time must increase"
            )
        self.time = t
        self.thrust = _column("thrust", thrust, n)
        self.dynamic_pressure = _column("dynamic_pressure", dynamic_pressure, n)
        self.speed = _column("speed", speed, n)
        self.cn_alpha = _column("cn_alpha", cn_alpha, n)
        self.x_cp = _column("x_cp", x_cp, n)
        self.drag = _column("drag", drag, n)
        for name in ("thrust", "dynamic_pressure", "speed", "drag"):
            _range(name, getattr(self, name), 0.0, math.inf, f"{name} >= 0")
        _range("cn_alpha", self.cn_alpha, -100.0, 100.0, "-100 <= cn_alpha <= 100 per rad")
        L = structure.length
        _range("x_cp", self.x_cp, 0.0, L, f"0 <= x_cp <= L = {L:g} m")
        self.propellant = self._propellant(propellant, n)
        for k, tank in enumerate(self.tanks):
            col = f"propellant_{tank.name}"
            _range(
                col,
                self.propellant[:, k],
                0.0,
                tank.capacity,
                f"0 <= {col} <= capacity = {tank.capacity:g} kg",
            )
        self._vehicles: dict[int, Vehicle] = {}

    def _propellant(self, propellant, n: int) -> np.ndarray:
        names = [t.name for t in self.tanks]
        if isinstance(propellant, Mapping):
            unknown = sorted(str(k) for k in set(propellant) - set(names))
            missing = [k for k in names if k not in propellant]
            if unknown or missing:
                raise ValueError(
                    f"propellant: needs one column per tank {names}; unknown {unknown}, missing {missing}"
                )
            cols = [_column(f"propellant_{k}", propellant[k], n) for k in names]
            return np.stack(cols, axis=1)
        if isinstance(propellant, (str, bytes)) or propellant is None:
            raise TypeError(
                "propellant must be a mapping of tank name to array, or an (n_times, n_tanks) array"
            )
        a = as_real_array("propellant", propellant)
        if a.ndim == 1 and len(names) == 1:
            a = a[:, None]
        if a.shape != (n, len(names)):
            raise ValueError(f"propellant: shape {a.shape}; needs ({n}, {len(names)}) (times, tanks)")
        for k, name in enumerate(names):
            _column(f"propellant_{name}", a[:, k], n)
        return a

    # -- constructors -------------------------------------------------------------------------
    @classmethod
    def from_arrays(cls, structure: Vehicle, tanks: Sequence[Tank], **columns) -> Ascent:
        """The ascent of the given columns (the keyword arguments of :class:`Ascent`)."""
        return cls(structure, tanks, **columns)

    @classmethod
    def from_csv(
        cls, path, structure: Vehicle, tanks: Sequence[Tank], distribution: str = "settled"
    ) -> Ascent:
        """Reads a CSV table with a header row: the columns of :data:`COLUMNS` and
        ``propellant_<tank name>`` for every tank (kg), in any order; other columns are refused.

        Raises
        ------
        ValueError
            A file that is not a regular file, too large, binary or not UTF-8, a missing or
            unknown column, a cell that is not a finite number (naming the file, its line and the
            column), and the table's range errors.
        """
        p = as_path("path", path)
        tanks = _check_tanks(structure, tanks)
        raw = read_regular("path", p, MAX_CSV_BYTES)
        if b"\x00" in raw:
            raise ValueError(f"path: {p.name} is a binary file, not a CSV table")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as e:
            bad_line = raw[: e.start].count(b"\n") + 1
            raise ValueError(f"{p.name}, line {bad_line}: not UTF-8 text ({e.reason})") from None
        # (line number, cells) of every row that is not blank or a comment; a cell holds at most
        # a number, so the csv module's field limit is never the one that stops a long line
        rows: list[tuple[int, list[str]]] = []
        for k, line in enumerate(text.split("\n"), start=1):  # the lines an editor numbers
            line = line.rstrip("\r")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            if len(line) > MAX_CSV_LINE:
                raise ValueError(f"{p.name}, line {k}: {len(line)} characters; allowed: <= {MAX_CSV_LINE}")
            try:
                rows.append((k, next(csv.reader([line]))))
            except csv.Error as e:
                raise ValueError(f"{p.name}, line {k}: {e}") from None
        if not rows:
            raise ValueError(f"path: {p.name} is empty")
        header = [h.strip() for h in rows[0][1]]
        wanted = list(COLUMNS) + [f"propellant_{t.name}" for t in tanks]
        unknown = [h for h in header if h not in wanted]
        missing = [w for w in wanted if w not in header]
        if unknown or missing or len(set(header)) != len(header):
            shown = header if len(header) <= 3 * len(wanted) else [*header[: len(wanted)], "..."]
            raise ValueError(
                f"{p.name}, line {rows[0][0]}: header {shown}; needs the columns {wanted} "
                f"(unknown {unknown[:10]}, missing {missing})"
            )
        data: dict[str, list[float]] = {h: [] for h in header}
        for k, row in rows[1:]:
            if len(row) != len(header):
                raise ValueError(f"{p.name}, line {k}: {len(row)} cells; the header has {len(header)}")
            for h, cell in zip(header, row):
                try:
                    v = math.nan if "_" in cell else float(cell)  # float() reads "1_0" as 10
                except ValueError:
                    v = math.nan
                if not math.isfinite(v):
                    raise ValueError(f"{p.name}, line {k}: {h} = {cell.strip()!r} is not a finite number")
                data[h].append(v)
        cols = {k: np.array(data[k]) for k in COLUMNS}
        prop = {t.name: np.array(data[f"propellant_{t.name}"]) for t in tanks}
        try:
            return cls(structure, tanks, propellant=prop, distribution=distribution, **cols)
        except ValueError as e:  # the table's rule, said of the file and the line of the row
            msg = str(e)
            m = re.match(r"^(\w+)\[(\d+)\]", msg)
            if m and int(m.group(2)) < len(rows) - 1:
                raise ValueError(f"{p.name}, line {rows[int(m.group(2)) + 1][0]}: {msg}") from None
            raise ValueError(f"{p.name}: {msg}") from None

    def to_csv(self, path) -> Path:
        """Writes the table as :meth:`from_csv` reads it; returns the path."""
        p = Path(path)
        header = list(COLUMNS) + [f"propellant_{t.name}" for t in self.tanks]
        with open(p, "w", newline="", encoding="utf-8") as f:
            w = csv.writer(f)
            w.writerow(header)
            for i in range(self.n):
                w.writerow(
                    [repr(float(getattr(self, c)[i])) for c in COLUMNS]
                    + [repr(float(v)) for v in self.propellant[i]]
                )
        return p

    # -- the frozen times -----------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of rows (frozen times)."""
        return int(self.time.size)

    def vehicle(self, i: int) -> Vehicle:
        """The vehicle of row ``i`` (cached)."""
        i = as_int("i", i, 0, self.n - 1)
        if i not in self._vehicles:
            self._vehicles[i] = vehicle_with_propellant(
                self.structure, self.tanks, self.propellant[i], self.distribution
            )
        return self._vehicles[i]

    def _state(self, t: float, vehicle: Vehicle, row) -> AscentState:
        thrust, q, v, cn, xcp, drag, prop = row
        return AscentState(
            time=float(t),
            vehicle=vehicle,
            propellant={tk.name: float(p) for tk, p in zip(self.tanks, prop)},
            thrust=float(thrust),
            dynamic_pressure=float(q),
            speed=float(v),
            cn_alpha=float(cn),
            x_cp=float(xcp),
            drag=float(drag),
        )

    def points(self) -> tuple[AscentState, ...]:
        """Every row of the table as an :class:`AscentState` (the vehicle of that time)."""
        return tuple(
            self._state(
                self.time[i],
                self.vehicle(i),
                (
                    self.thrust[i],
                    self.dynamic_pressure[i],
                    self.speed[i],
                    self.cn_alpha[i],
                    self.x_cp[i],
                    self.drag[i],
                    self.propellant[i],
                ),
            )
            for i in range(self.n)
        )

    def at(self, t: float) -> AscentState:
        """The frozen time ``t`` (s, within the table): every column interpolated linearly
        between the rows around ``t``, and the vehicle of that propellant."""
        t = as_finite_float(
            "t", t, float(self.time[0]), float(self.time[-1]), f"{self.time[0]:g} <= t <= {self.time[-1]:g} s"
        )
        cols = [self.thrust, self.dynamic_pressure, self.speed, self.cn_alpha, self.x_cp, self.drag]
        vals = [float(np.interp(t, self.time, c)) for c in cols]
        prop = np.array([np.interp(t, self.time, self.propellant[:, k]) for k in range(len(self.tanks))])
        exact = np.flatnonzero(self.time == t)
        veh = (
            self.vehicle(int(exact[0]))
            if exact.size
            else vehicle_with_propellant(self.structure, self.tanks, prop, self.distribution)
        )
        return self._state(t, veh, (*vals, prop))

    def mass(self) -> np.ndarray:
        """Vehicle mass at every row, kg."""
        return self.structure.mass + self.propellant.sum(axis=1)

    def bending_frequencies(self, n_modes: int = 3) -> np.ndarray:
        """The first ``n_modes`` natural frequencies of the vehicle of every row (no thrust), Hz:
        array ``(n, n_modes)``."""
        n_modes = as_int("n_modes", n_modes, 1, 100)
        return np.array([self.vehicle(i).natural_frequencies(n_modes) for i in range(self.n)]) / (
            2.0 * math.pi
        )

    def table(self, n_modes: int = 1) -> list[dict]:
        """One row per frozen time: the columns, the mass and ``bending_frequency`` (Hz, the
        first; ``bending_frequency_2``... with ``n_modes`` > 1)."""
        n_modes = as_int("n_modes", n_modes, 1, 100)
        f = self.bending_frequencies(n_modes)
        m = self.mass()
        rows = []
        for i in range(self.n):
            row = {c: float(getattr(self, c)[i]) for c in COLUMNS}
            row.update(
                {f"propellant_{t.name}": float(self.propellant[i, k]) for k, t in enumerate(self.tanks)}
            )
            row["mass"] = float(m[i])
            row["bending_frequency"] = float(f[i, 0])
            row.update({f"bending_frequency_{k + 1}": float(f[i, k]) for k in range(1, n_modes)})
            rows.append(row)
        return rows

    def plot(self, ax=None, n_modes: int = 2):
        """Mass, thrust and q̄, and the first bending frequencies along the ascent; returns the axes."""
        import matplotlib.pyplot as plt
        from matplotlib.axes import Axes

        from flexlv.control._params import finish_axes

        n_modes = as_int("n_modes", n_modes, 1, 100)
        if ax is not None and not (
            isinstance(ax, (Sequence, np.ndarray)) and len(ax) == 2 and all(isinstance(a, Axes) for a in ax)
        ):
            raise TypeError(
                f"ax must be None or two matplotlib Axes (mass/thrust, frequencies), got {ax!r:.60}"
            )
        if ax is None:
            _, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
        t = self.time
        ax[0].plot(t, self.mass() / 1e3, "k-", label="mass [t]")
        ax[0].plot(t, self.thrust / 1e4, "C1--", label="thrust [10 kN]")
        ax[0].plot(t, self.dynamic_pressure / 1e3, "C2-.", label="q̄ [kPa]")
        f = self.bending_frequencies(n_modes)
        for k in range(n_modes):
            ax[1].plot(t, f[:, k], "o-", label=f"bending mode {k + 1}")
        ax[1].set_ylabel("frequency [Hz]")
        return finish_axes(ax, "flight time [s]", fontsize=7)

    def __repr__(self) -> str:
        return (
            f"Ascent({self.n} times {self.time[0]:g}..{self.time[-1]:g} s, {len(self.tanks)} tank(s), "
            f"mass {self.mass()[0]:.6g} -> {self.mass()[-1]:.6g} kg, {self.distribution})"
        )


# -- an example table ---------------------------------------------------------------------------
def _atmosphere(h: float) -> tuple[float, float]:
    """Density (kg/m^3) and speed of sound (m/s) of the ISA troposphere (to 11 km) and the
    isothermal layer above it."""
    t0, p0, lapse, r, g = 288.15, 101325.0, 0.0065, 287.053, 9.80665
    if h <= 11000.0:
        temp = t0 - lapse * h
        p = p0 * (temp / t0) ** (g / (lapse * r))
    else:
        temp = t0 - lapse * 11000.0
        p11 = p0 * (temp / t0) ** (g / (lapse * r))
        p = p11 * math.exp(-g * (h - 11000.0) / (r * temp))
    return p / (r * temp), math.sqrt(1.4 * r * temp)


def example_ascent_table(
    vehicle: Vehicle | None = None,
    tanks: Sequence[Tank] | None = None,
    *,
    burn_time: float = 150.0,
    thrust_to_weight: float = 1.4,
    diameter: float | None = None,
    n_points: int = 13,
    burning: Sequence[str] | None = None,
    distribution: str = "settled",
) -> Ascent:
    """An illustrative first-stage ascent table (a model, not flight data).

    Without arguments, the paper's 20 m vehicle (:meth:`flexlv.Vehicle.paper_example`, 30 t at
    lift-off) as a small launcher of its class: one first-stage tank of 12 t (40 % of the
    lift-off mass) from 6 m to 19 m. The hook for another launcher (a 70 m two-stage one):
    give its ``vehicle`` (loaded, at lift-off), its ``tanks`` and the names of the tanks that
    drain in this burn (``burning``, default all; the others stay full), with its ``burn_time``,
    ``thrust_to_weight`` and ``diameter``.

    The trajectory: thrust ``T0 = thrust_to_weight m0 g`` rising linearly by 10 % over the burn
    (altitude compensation), constant mass flow emptying the tanks at ``burn_time`` s, a point
    mass flying a gravity turn (flight-path angle from 90° to 30° linearly in time after a 10 s
    vertical rise) through the ISA atmosphere, drag ``q̄ S CD`` with ``CD = 0.3 + 0.3 exp(-((M -
    1.1)/0.3)^2)``, ``CNα = 2.5 + 1.0 exp(-((M - 1.2)/0.4)^2)`` per rad and the centre of
    pressure at ``0.35 L`` from the nose; ``S = pi d^2/4`` with ``d`` (default ``L / 12``).
    """
    if vehicle is not None and not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a flexlv.Vehicle or None, got {type(vehicle).__name__}")
    if vehicle is None:
        vehicle = Vehicle.paper_example()
        if tanks is None:
            tanks = [Tank("first_stage", 6.0, 19.0, 0.4 * vehicle.mass)]
    if tanks is None:
        raise TypeError("tanks: give the tanks of the vehicle")
    tanks = _check_tanks(vehicle, tanks)
    structure = dry_structure(vehicle, tanks)
    burn_time = as_finite_float("burn_time", burn_time, 1.0, 1000.0)
    tw = as_finite_float("thrust_to_weight", thrust_to_weight, 1.01, 10.0)
    n_points = as_int("n_points", n_points, 2, 10_000)
    L = vehicle.length
    d = L / 12.0 if diameter is None else as_finite_float("diameter", diameter, 0.0, L, open_lo=True)
    area = math.pi * d * d / 4.0
    g = 9.80665
    m0 = vehicle.mass
    names = [t.name for t in tanks]
    if burning is not None and (isinstance(burning, (str, bytes)) or not isinstance(burning, Sequence)):
        raise TypeError(f"burning must be a list of tank names, got {type(burning).__name__}")
    burning = names if burning is None else list(burning)
    unknown = [b for b in burning if not isinstance(b, str) or b not in names]
    if unknown or not burning:
        raise ValueError(f"burning: names of the tanks that drain, among {names}; got {burning}")
    cap = np.array([t.capacity for t in tanks])
    drains = np.array([t.name in burning for t in tanks])
    mdot = cap[drains].sum() / burn_time
    t0 = tw * m0 * g
    dt = 0.05
    steps = int(round(burn_time / dt))
    v, h, gamma = 0.0, 0.0, math.pi / 2
    out_t = np.linspace(0.0, burn_time, n_points)
    rec: dict[str, list[float]] = {k: [] for k in ("speed", "q", "cn", "drag", "thrust")}
    k_out = 0

    def sample(t, v, h):
        rho, a = _atmosphere(h)
        mach = v / a
        q = 0.5 * rho * v * v
        cd = 0.3 + 0.3 * math.exp(-(((mach - 1.1) / 0.3) ** 2))
        cn = 2.5 + 1.0 * math.exp(-(((mach - 1.2) / 0.4) ** 2))
        thrust = t0 * (1.0 + 0.1 * t / burn_time)
        return q, cn, q * area * cd, thrust

    for s in range(steps + 1):
        t = s * dt
        while k_out < n_points and out_t[k_out] <= t + 1e-9:
            q, cn, drag, thrust = sample(out_t[k_out], v, h)
            for key, val in zip(("speed", "q", "cn", "drag", "thrust"), (v, q, cn, drag, thrust)):
                rec[key].append(val)
            k_out += 1
        q, cn, drag, thrust = sample(t, v, h)
        m = m0 - mdot * t
        if t > 10.0:
            gamma = math.radians(90.0 - 60.0 * (t - 10.0) / (burn_time - 10.0)) if burn_time > 10.0 else gamma
        v += dt * ((thrust - drag) / m - g * math.sin(gamma))
        v = max(v, 0.0)
        h += dt * v * math.sin(gamma)
    frac = 1.0 - out_t / burn_time
    prop = np.where(drains, np.clip(np.outer(frac, cap), 0.0, cap), cap)
    return Ascent(
        structure,
        tanks,
        time=out_t,
        thrust=rec["thrust"],
        propellant=prop,
        dynamic_pressure=rec["q"],
        speed=rec["speed"],
        cn_alpha=rec["cn"],
        x_cp=np.full(n_points, 0.35 * L),
        drag=rec["drag"],
        distribution=distribution,
    )
