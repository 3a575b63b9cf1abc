"""The launch vehicle in SI units: uniform segments nose to tail, joints between them, point masses.

The vehicle is flexlv's one structural model: every structural tool takes one, and the paper's
jointed beam is its preset :class:`flexlv.JointedBeam` (the non-dimensional vehicle
``L = EI = m = 1``). The structural core works non-dimensionally with the vehicle's own
references (length ``L``, ``EI_ref`` and ``m_ref`` the length-weighted means over the segments;
paper Eq. 6). A :class:`Vehicle` carries the real units and converts both ways:

===================  ==============================  =========================
quantity             non-dimensional                 SI
===================  ==============================  =========================
position             ``x_bar = x / L``               m (from the nose)
deflection           ``y_bar = y / L``               m
slope                ``y_bar' = y'``                 rad (unchanged)
time                 ``t_bar = t / tau``             s, ``tau = sqrt(m_ref L^4 / EI_ref)``
forces               ``F_bar = F L^2 / EI_ref``      N (``P0`` likewise)
===================  ==============================  =========================

The thrust at the tail accelerates the whole vehicle, so the compression at ``x`` is
``P0 * (mass ahead of x) / (total mass)``, stepping at each point mass (for a uniform vehicle,
the paper's ``P0 x / L``).

Examples
--------
>>> import flexlv
>>> v = flexlv.Vehicle(
...     segments=[flexlv.Segment(length=6.0, ei=2e10, mass_per_length=800.0),
...               flexlv.Segment(length=10.0, ei=4e10, mass_per_length=1500.0)],
...     joints=[flexlv.Joint(kr=2e9, ks=5e9)],
...     point_masses=[flexlv.PointMass(x=16.0, mass=2000.0, inertia=500.0)],
... )
>>> v.natural_frequencies(3).shape
(3,)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from flexlv import _core
from flexlv._forward import forward
from flexlv._validate import count, quote, real, real_array
from flexlv.dynamics.modal import ElasticModel
from flexlv.structure.critical import CriticalThrust
from flexlv.structure.ritz import (
    DEFAULT_P0_MAX,
    DEFAULT_REL_TOL,
    MAX_MODES,
    RitzModel,
    damping_ratios,
    monitored,
)

if TYPE_CHECKING:
    from flexlv.structure.beam import JointedBeam
    from flexlv.structure.convergence import Convergence
    from flexlv.structure.modes import Modes

__all__ = ["Joint", "PAPER_MASS_PER_LENGTH", "PointMass", "Segment", "Vehicle", "VehicleModel"]

#: Default mass per unit length of :meth:`Vehicle.paper_example`, kg/m. The paper gives none.
#: A 20 m two-stage vehicle of about 30 t at lift-off (the class of Safir, 22 m / 26 t, or
#: Electron, 18 m / 13 t, scaled to the paper's much stiffer EI) gives 30 000 kg / 20 m =
#: 1500 kg/m. Only the time scale depends on it: tau = sqrt(m L^4 / EI) = 0.0541 s, and the first
#: bending frequency is lam_1^2 / tau = 412 rad/s (65.6 Hz) -- high for a launcher because the
#: paper's EI = 8.2e10 N m^2 is that of a 1.7 m solid steel rod.
PAPER_MASS_PER_LENGTH = 1500.0

#: The Ritz model of a vehicle under its former name.
VehicleModel = RitzModel

#: The one damping normaliser under the former name the maps import.
_damping_list = damping_ratios


def _field(owner: str, name: str, value, *, rigid: bool = False) -> float:
    """A field of a description: a number (TypeError otherwise); the range is the core's."""
    if rigid:
        return real(f"{owner}.{name}", value, finite=False, allowed="a number, or inf (rigid)")
    return real(f"{owner}.{name}", value, allowed="finite")


@dataclass(frozen=True)
class Segment:
    """A uniform segment: ``length`` (m), bending stiffness ``ei`` (N m^2), ``mass_per_length`` (kg/m).

    ``shear_stiffness`` κGA (N) and ``rotary_inertia`` ρI (kg m, per metre of length) make it a
    Timoshenko member (shear deformation and rotary inertia of the cross-section, docs/theory.md
    §13); ``None`` and ``0.0``, the defaults, are the Bernoulli-Euler segment (rigid in shear).
    The ranges are the core's (a ValueError names ``segments[i].shear_stiffness``).
    """

    length: float
    ei: float
    mass_per_length: float
    shear_stiffness: float | None = None
    rotary_inertia: float = 0.0

    def __post_init__(self):
        for f in ("length", "ei", "mass_per_length", "rotary_inertia"):
            object.__setattr__(self, f, _field("Segment", f, getattr(self, f)))
        if self.shear_stiffness is not None:
            object.__setattr__(
                self, "shear_stiffness", _field("Segment", "shear_stiffness", self.shear_stiffness)
            )

    @property
    def is_timoshenko(self) -> bool:
        """True when the segment deforms in shear or has rotary inertia."""
        return self.shear_stiffness is not None or self.rotary_inertia != 0.0


@dataclass(frozen=True)
class Joint:
    """A joint between two consecutive segments: rotational spring ``kr`` (N m/rad) and shear
    spring ``ks`` (N/m), ``math.inf`` for a rigid sense; optional dashpots ``cr`` (N m s/rad) and
    ``cs`` (N s/m) -- a viscoelastic joint."""

    kr: float
    ks: float
    cr: float = 0.0
    cs: float = 0.0

    def __post_init__(self):
        for f in ("kr", "ks"):
            object.__setattr__(self, f, _field("Joint", f, getattr(self, f), rigid=True))
        for f in ("cr", "cs"):
            object.__setattr__(self, f, _field("Joint", f, getattr(self, f)))

    @classmethod
    def rigid(cls) -> Joint:
        """A joint rigid in rotation and shear (the two segments are one beam there)."""
        return cls(kr=math.inf, ks=math.inf)


@dataclass(frozen=True)
class PointMass:
    """A concentrated mass at ``x`` (m from the nose): ``mass`` (kg) and rotary ``inertia``
    (kg m^2) about the transverse axis. At a joint it is attached to the nose-side segment."""

    x: float
    mass: float
    inertia: float = 0.0

    def __post_init__(self):
        for f in ("x", "mass", "inertia"):
            object.__setattr__(self, f, _field("PointMass", f, getattr(self, f)))


class Vehicle:
    """A launch vehicle as a free-free beam of uniform segments, in SI units.

    Parameters
    ----------
    segments : sequence of Segment
        Nose to tail.
    joints : sequence of Joint
        One between each pair of consecutive segments (``len(segments) - 1``).
    point_masses : sequence of PointMass, optional
        Concentrated masses with rotary inertia.
    x_imu : float, optional
        IMU position from the nose, m (default ``0.2 * segments[0].length``, as the paper).
    x_force : float, optional
        Position of the transverse (controller) force from the nose, m (default: the tail).
    l1, l2, ei, mass_per_length, kr, ks : float, optional
        Keywords only, instead of ``segments`` and ``joints``: the two-segment vehicle of
        :meth:`two_segment`.

    Raises
    ------
    ValueError
        Naming the field (``segments[2].ei``): zero, negative or non-finite properties, ratios
        beyond 1e4, the wrong number of joints, point masses off the vehicle or at the same place.
    TypeError
        A field that is not a real number, or a number where ``segments`` is expected (the
        former positional two-segment form: use :meth:`two_segment`).
    """

    x_imu: float
    x_force: float

    def __init__(
        self,
        segments: Sequence[Segment] | None = None,
        joints: Sequence[Joint] = (),
        point_masses: Sequence[PointMass] = (),
        *legacy: Any,
        x_imu: float | None = None,
        x_force: float | None = None,
        l1: float | None = None,
        l2: float | None = None,
        ei: float | None = None,
        mass_per_length: float | None = None,
        kr: float | None = None,
        ks: float | None = None,
    ):
        numeric = isinstance(segments, (int, float, np.integer, np.floating)) and not isinstance(
            segments, bool
        )
        if legacy and not numeric and len(legacy) <= 2:
            # x_imu and x_force given by position (segments, joints, point_masses, x_imu, x_force)
            if (x_imu is not None and len(legacy) >= 1) or (x_force is not None and len(legacy) == 2):
                raise TypeError("Vehicle: x_imu / x_force given both by position and by keyword")
            x_imu = legacy[0]
            x_force = legacy[1] if len(legacy) == 2 else x_force
            legacy = ()
        if legacy or numeric:
            raise TypeError(
                "Vehicle: segments must be a list of flexlv.Segment (at most 5 positional arguments: "
                "segments, joints, point_masses, x_imu, x_force); for two segments "
                "use Vehicle.two_segment(l1, l2, ei, mass_per_length, kr, ks) or the keywords l1=..., ks=..."
            )
        #: whether the IMU station was given (the flight loop's sensor rule reads it)
        self.x_imu_given: bool = x_imu is not None
        two = {"l1": l1, "l2": l2, "ei": ei, "mass_per_length": mass_per_length, "kr": kr, "ks": ks}
        if segments is None:
            missing = [k for k, v in two.items() if v is None]
            if missing:
                raise TypeError(
                    f"Vehicle: give segments (and joints), or all of l1, l2, ei, mass_per_length, kr, ks (missing {missing})"
                )
            w = Vehicle.two_segment(l1, l2, ei, mass_per_length, kr, ks, x_imu=x_imu, x_force=x_force)  # type: ignore[arg-type]
            segments, joints, point_masses = w.segments, w.joints, ()
            x_imu, x_force = float(w.x_imu), float(w.x_force)
        elif any(v is not None for v in two.values()):
            raise TypeError(
                "Vehicle: give either segments (and joints) or the two-segment l1, l2, ei, mass_per_length, kr, ks"
            )
        for name, items, cls in (
            ("segments", segments, Segment),
            ("joints", joints, Joint),
            ("point_masses", point_masses, PointMass),
        ):
            if not isinstance(items, (list, tuple)) and (
                isinstance(items, (str, bytes)) or not isinstance(items, Sequence)
            ):
                raise TypeError(f"{name} must be a list of flexlv.{cls.__name__}, got {type(items).__name__}")
            for i, it in enumerate(items):
                if not isinstance(it, cls):
                    raise TypeError(f"{name}[{i}] must be a flexlv.{cls.__name__}, got {type(it).__name__}")
        self.segments: tuple[Segment, ...] = tuple(segments)
        self.joints: tuple[Joint, ...] = tuple(joints)
        self.point_masses: tuple[PointMass, ...] = tuple(point_masses)
        self._structure = _core.VehicleStructure(
            list(self.segments), list(self.joints), list(self.point_masses)
        )
        self.x_imu = self._position("x_imu", 0.2 * self.segments[0].length if x_imu is None else x_imu)
        self.x_force = self._position("x_force", self.length if x_force is None else x_force)
        self._models: dict[int, RitzModel] = {}

    def _key(self) -> tuple:
        return (self.segments, self.joints, self.point_masses, self.x_imu, self.x_force)

    def __eq__(self, other) -> bool:
        """Two vehicles are equal when their segments, joints, point masses and stations are."""
        if type(other) is not type(self):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __reduce__(self):
        # the core structure is rebuilt from the description (it holds no state of its own)
        return (
            Vehicle,
            (
                list(self.segments),
                list(self.joints),
                list(self.point_masses),
                self.x_imu if self.x_imu_given else None,
                self.x_force,
            ),
        )

    # -- constructors ---------------------------------------------------------------------------
    @classmethod
    def two_segment(
        cls,
        l1: float,
        l2: float,
        ei: float,
        mass_per_length: float,
        kr: float,
        ks: float,
        x_imu: float | None = None,
        x_force: float | None = None,
    ) -> Vehicle:
        """The paper's kind of vehicle: two segments of the same ``ei`` and ``mass_per_length``
        (lengths ``l1``, ``l2`` in m) joined by springs ``kr`` (N m/rad) and ``ks`` (N/m)."""
        for name, v in (("l1", l1), ("l2", l2), ("ei", ei), ("mass_per_length", mass_per_length)):
            real(name, v, 0.0, math.inf, open_lo=True)
        for name, v in (("kr", kr), ("ks", ks)):
            real(
                name, v, 0.0, math.inf, open_lo=True, finite=False, allowed=f"0 < {name} <= inf (inf: rigid)"
            )
        return cls(
            segments=[Segment(l1, ei, mass_per_length), Segment(l2, ei, mass_per_length)],
            joints=[Joint(kr=kr, ks=ks)],
            x_imu=x_imu,
            x_force=x_force,
        )

    @classmethod
    def from_nastran(cls, path, **options) -> Vehicle:
        """The vehicle of a Nastran bulk-data beam-stick model (see :func:`flexlv.io.read_vehicle`
        for the cards read and the ``options``)."""
        from flexlv.io import read_vehicle

        return read_vehicle(path, **options)

    def floquet(self, thrust: float, amplitude: float, frequency: float, **options):
        """Floquet multipliers under the pulsating thrust ``thrust + amplitude cos(2 pi frequency t)``
        (see :func:`flexlv.floquet` for the ``options``)."""
        from flexlv.dynamics.pulsating import floquet

        return floquet(self, thrust, amplitude, frequency, **options)

    @classmethod
    def paper_example(cls, mass_per_length: float = PAPER_MASS_PER_LENGTH) -> Vehicle:
        """The paper's §4.2 vehicle: L1 = 4 m, L2 = 16 m, EI = 8.1997e10 N m^2,
        kr = 3000 EI/L, ks = 3000 EI/L^3, IMU at 0.2 L1 from the nose, force at the tail.

        The mass per unit length is not in the paper; see :data:`PAPER_MASS_PER_LENGTH`.
        """
        l1, l2, ei = 4.0, 16.0, 8.1997e10
        length = l1 + l2
        return cls.two_segment(
            l1, l2, ei, mass_per_length, kr=3000.0 * ei / length, ks=3000.0 * ei / length**3, x_imu=0.2 * l1
        )

    # -- the two-segment shorthand's fields -------------------------------------------------------
    def _two(self) -> tuple[Segment, Segment, Joint]:
        self.beam  # noqa: B018 - raises for any other vehicle
        return self.segments[0], self.segments[1], self.joints[0]

    @property
    def l1(self) -> float:
        """Nose-side segment length of a two-segment uniform vehicle, m."""
        return self._two()[0].length

    @property
    def l2(self) -> float:
        """Tail-side segment length of a two-segment uniform vehicle, m."""
        return self._two()[1].length

    @property
    def ei(self) -> float:
        """EI of a two-segment uniform vehicle, N m^2."""
        return self._two()[0].ei

    @property
    def kr(self) -> float:
        """Joint rotational spring of a two-segment uniform vehicle, N m/rad."""
        return self._two()[2].kr

    @property
    def ks(self) -> float:
        """Joint shear spring of a two-segment uniform vehicle, N/m."""
        return self._two()[2].ks

    @property
    def beam(self) -> JointedBeam:
        """The non-dimensional :class:`flexlv.JointedBeam` of a two-segment uniform vehicle (its
        non-dimensional twin: the same P0cr in units of EI/L^2).

        Raises
        ------
        ValueError
            For any other vehicle.
        """
        from flexlv.structure.beam import JointedBeam

        s, j = self.segments, self.joints
        uniform = (
            len(s) == 2
            and not self.point_masses
            and s[0].ei == s[1].ei
            and s[0].mass_per_length == s[1].mass_per_length
            and j[0].cr == 0
            and j[0].cs == 0
            and math.isfinite(j[0].kr)
            and math.isfinite(j[0].ks)
        )
        if not uniform:
            raise ValueError(
                "beam: only a vehicle of two uniform segments (same ei and mass_per_length), one "
                "elastic joint without dashpots and no point masses is the paper's jointed beam"
            )
        L, ei = self.length, s[0].ei
        return JointedBeam(l1=s[0].length / L, kr=j[0].kr * L / ei, ks=j[0].ks * L**3 / ei)

    def replace(self, **changes) -> Vehicle:
        """A copy with ``segments``, ``joints``, ``point_masses``, ``x_imu`` or ``x_force`` replaced."""
        args: dict[str, Any] = {
            "segments": self.segments,
            "joints": self.joints,
            "point_masses": self.point_masses,
            "x_imu": self.x_imu,
            "x_force": self.x_force,
        }
        unknown = set(changes) - set(args)
        if unknown:
            raise TypeError(f"replace: unknown field(s) {sorted(unknown)}; allowed: {sorted(args)}")
        args.update(changes)
        return Vehicle(**args)

    # -- scales ---------------------------------------------------------------------------------
    length: float = forward("_structure.length", "Total length L, m.")
    mass: float = forward("_structure.mass", "Total mass (segments and point masses), kg.")
    ei_ref: float = forward(
        "_structure.ei_ref", "Reference bending stiffness (length-weighted mean over the segments), N m^2."
    )
    mass_per_length: float = forward(
        "_structure.m_ref", "Reference mass per length (length-weighted mean over the segments), kg/m."
    )
    time_scale: float = forward(
        "_structure.time_scale", "tau = sqrt(m_ref L^4 / EI_ref), s: ``t = tau * t_bar``."
    )
    force_scale: float = forward("_structure.force_scale", "EI_ref / L^2, N: ``P0 = force_scale * P0_bar``.")

    @property
    def thrust_limit(self) -> float:
        """Largest thrust accepted, N: ``P0_LIMIT * force_scale`` (the core's 1e7 EI_ref/L^2)."""
        return _core.P0_LIMIT * self.force_scale

    def p0_newtons(self, p0_bar: float) -> float:
        """The thrust in N for a non-dimensional ``P0_bar = P0 L^2 / EI_ref``
        (``|p0_bar| <= P0_LIMIT``)."""
        lim = _core.P0_LIMIT
        return real("p0_bar", p0_bar, -lim, lim) * self.force_scale

    def p0_nondimensional(self, p0: float, name: str = "p0") -> float:
        """``P0 L^2 / EI_ref`` for a thrust ``p0`` in N (``|p0| <= thrust_limit``); an error
        names the caller's parameter ``name``."""
        lim = self.thrust_limit
        allowed = f"|{name}| <= {quote(lim)} N ({quote(_core.P0_LIMIT)} EI_ref/L^2)"
        return real(name, p0, -lim, lim, allowed=allowed) / self.force_scale

    def _position(self, name: str, x) -> float:
        return real(name, x, 0.0, self.length, allowed=f"0 <= {name} <= L = {quote(self.length)} m")

    def axial_load(self, x) -> np.ndarray:
        """Compression per newton of thrust, N(x)/P0, at ``x`` (m from the nose)."""
        xs = real_array("x", x, ndim=1, lo=0.0, hi=self.length, scalar=True)
        return self._structure.axial_load((xs / self.length).tolist())

    # -- the structure: roots, modes, Ritz model (non-dimensional) ------------------------------
    def roots(self, n: int = 8) -> np.ndarray:
        """The first ``n`` elastic roots ``lambda_i`` (``omega_bar_i = lambda_i**2``), certified by
        the Wittrick-Williams count (``1 <= n <= MAX_MODES``)."""
        return self._structure.roots(count("n", n, 1, MAX_MODES))

    def count_below(self, lam: float) -> int:
        """Wittrick-Williams count of the elastic roots below ``lam``
        (``1e-3 <= lam <= 1e6``, the core's range)."""
        return self._structure.count_below(real("lam", lam))

    def determinant(self, lam: float) -> float:
        """The pole-free root function of the exact dynamic stiffness at ``lam`` (its zeros are
        the roots; range as :meth:`count_below`)."""
        return self._structure.root_function(real("lam", lam))

    def modes(self, n: int = 8) -> Modes:
        """The first ``n`` mass-normalised elastic modes (``1 <= n <= MAX_MODES``)."""
        from flexlv.structure.modes import Modes

        core = self._structure.modes(count("n", n, 1, MAX_MODES))
        return Modes(lam=core.lam, _core=core)

    def model(self, n_modes: int = 8) -> RitzModel:
        """The (cached) non-dimensional Ritz model with ``n_modes`` exact modes."""
        n = count("n_modes", n_modes, 1, MAX_MODES)
        m = self._models.get(n)
        if m is None:
            m = self._models[n] = RitzModel(self, n)
        return m

    def ritz(self, n_modes: int = 8) -> RitzModel:
        """The non-dimensional Ritz model with ``n_modes`` exact modes (as :meth:`model`)."""
        return self.model(n_modes)

    # -- structural results in SI ---------------------------------------------------------------
    def natural_frequencies(self, n: int = 6, p0: float = 0.0) -> np.ndarray:
        """The first ``n`` elastic natural frequencies, rad/s, ascending.

        Under a thrust ``p0`` (N) the frequencies of the Ritz model with ``max(n, 8)`` modes,
        sorted by real part: real (float) while every one is real, complex only where modes have
        coalesced (flutter) or one has gone through zero (divergence)."""
        n = count("n", n, 1, MAX_MODES)
        p0_bar = self.p0_nondimensional(p0)
        if p0_bar == 0.0:
            return np.asarray(self._structure.roots(n)) ** 2 / self.time_scale
        mu = self.model(max(n, 8)).mu(p0_bar)[:n]
        if np.all(mu.imag == 0.0) and np.all(mu.real >= 0.0):
            return np.sqrt(mu.real) / self.time_scale
        return np.sqrt(mu.astype(complex)) / self.time_scale

    def frequency_sweep(self, p0, n_modes: int = 8) -> np.ndarray:
        """Frequencies (rad/s, complex) for each thrust in ``p0`` (N): array ``(len(p0), n_modes)``."""
        lim = self.thrust_limit
        ps = real_array("p0", p0, ndim=1, lo=-lim, hi=lim, scalar=True)
        m = self.model(n_modes)
        return np.array([np.sqrt(m.mu(p / self.force_scale).astype(complex)) for p in ps]) / self.time_scale

    def critical_thrust(
        self,
        n_modes: int = 8,
        n_monitor: int | None = None,
        damping=None,
        p0_max: float | None = None,
        rel_tol: float = DEFAULT_REL_TOL,
        control=None,
    ) -> CriticalThrust:
        """The critical thrust: ``.thrust`` (N, inf for none), ``.p0_bar`` (units of
        ``EI_ref / L^2``), ``.kind`` ("flutter" | "divergence" | "none"), ``.modes`` (1-based),
        ``.frequency_rad_s``.

        Damped (first-order eigenproblem) with modal ``damping`` ratios or when a joint has a
        dashpot. ``n_monitor`` defaults to 4 (or ``n_modes`` if fewer); ``p0_max`` is the
        searched limit in N (default: the core's, ``DEFAULT_P0_MAX`` EI_ref/L^2). With
        ``control`` (a :class:`flexlv.DirectionControl`) the gimbal steers the thrust from the
        tail normal by the elastic rotation at the sensor (docs/theory.md §10), searched to the
        core's default tolerance.
        """
        if control is not None:
            from flexlv.dynamics.direction_control import critical_thrust_controlled

            if real("rel_tol", rel_tol, finite=False) != DEFAULT_REL_TOL:
                raise ValueError(
                    f"rel_tol = {quote(rel_tol)} is out of range; allowed: the core's default "
                    f"{quote(DEFAULT_REL_TOL)} (the direction-controlled search uses it)"
                )
            kw = {} if n_monitor is None else {"n_monitor": n_monitor}
            return critical_thrust_controlled(
                self, control, n_modes=n_modes, damping=damping, p0_max=p0_max, **kw
            )
        m = self.model(n_modes)
        if p0_max is None:
            pm = DEFAULT_P0_MAX
        else:
            lim = self.thrust_limit
            pm = (
                real("p0_max", p0_max, 0.0, lim, open_lo=True, allowed=f"0 < p0_max <= {quote(lim)} N")
                / self.force_scale
            )
        return m.critical_force(n_monitor=n_monitor, damping=damping, p0_max=pm, rel_tol=rel_tol)

    def critical_force(
        self,
        n_modes: int = 8,
        n_monitor: int | None = None,
        damping=None,
        p0_max: float = DEFAULT_P0_MAX,
        rel_tol: float = DEFAULT_REL_TOL,
    ) -> CriticalThrust:
        """The critical thrust with the limit ``p0_max`` in units of ``EI_ref / L^2``: the same
        as ``self.ritz(n_modes).critical_force(n_monitor, damping, p0_max, rel_tol)``."""
        return self.model(n_modes).critical_force(
            n_monitor=n_monitor, damping=damping, p0_max=p0_max, rel_tol=rel_tol
        )

    def convergence(
        self,
        n_modes: Sequence[int] = (8, 12, 16, 24, 32, 40),
        n_monitor: int | None = None,
        damping=None,
        p0_max: float = DEFAULT_P0_MAX,
    ) -> Convergence:
        """The critical thrust for each number of modes in ``n_modes`` (1 to MAX_MODES counts;
        damping: one ratio for all modes; ``p0_max`` in units of ``EI_ref / L^2``)."""
        from flexlv.structure.convergence import Convergence

        if isinstance(n_modes, (str, bytes)) or not isinstance(n_modes, (Sequence, np.ndarray)):
            raise TypeError(f"n_modes must be a sequence of mode counts, got {n_modes!r}")
        if not 1 <= len(n_modes) <= MAX_MODES:
            raise ValueError(f"n_modes: needs 1 to {MAX_MODES} mode counts, got {len(n_modes)}")
        ns = [count("n_modes", n, 1, MAX_MODES) for n in n_modes]
        nm = monitored(n_monitor, min(ns))
        res = _core.convergence(
            self._structure, ns, nm, _one_ratio(damping), real("p0_max", p0_max, finite=False)
        )
        out = [CriticalThrust._of(r) for r in res]
        return Convergence(np.array(ns), np.array([r.p0_bar for r in out]), out)

    def converged_critical_force(
        self,
        n_monitor: int | None = None,
        rtol: float = _core.DEFAULT_CONVERGENCE_RTOL,
        n_max: int = _core.DEFAULT_N_MAX,
        damping=None,
        p0_max: float = DEFAULT_P0_MAX,
    ) -> Convergence:
        """The critical thrust with N = 8, 12, 16, ... until two successive values agree to
        ``rtol`` (``1e-10 <= rtol <= 0.1``), at most ``n_max`` modes
        (``n_monitor < n_max <= MAX_MODES``)."""
        from flexlv.structure.convergence import Convergence

        nm = monitored(n_monitor, MAX_MODES - 1)
        n_max = count("n_max", n_max, 2, MAX_MODES)
        if n_max <= nm:
            raise ValueError(f"n_max = {n_max} must exceed n_monitor = {nm}; allowed: n_monitor < n_max")
        r = real("rtol", rtol, finite=False)
        res = _core.converged_critical_force(
            self._structure, nm, _one_ratio(damping), r, n_max, real("p0_max", p0_max, finite=False)
        )
        out = [CriticalThrust._of(c) for c in res]
        return Convergence(np.array([c.n_modes for c in out]), np.array([c.p0_bar for c in out]), out, rtol=r)

    def elastic_model(
        self,
        p0: float,
        n_modes: int = 8,
        damping=0.005,
        x_imu: float | None = None,
        x_force: float | None = None,
    ) -> ElasticModel:
        """The modal elastic model in SI units under the thrust ``p0`` (N, ``|p0| <=
        thrust_limit``), for the pitch loop.

        ``K = Omega^2 K_bar(P0_bar)``, ``C = Omega (diag(2 zeta_i lam_i^2) + C_joint)``,
        ``b = phi(x_F) / (m_ref L^2)``, ``slope = psi(x_IMU)`` (the section rotation, ``phi'`` on a
        Bernoulli-Euler segment), ``deflection = L phi(x_IMU)``,
        with ``Omega = 1 / tau`` (formula in the core); positions ``x_imu``, ``x_force`` in m
        from the nose (default: the vehicle's).
        """
        model = self.model(n_modes)
        xi = self.x_imu if x_imu is None else self._position("x_imu", x_imu)
        xf = self.x_force if x_force is None else self._position("x_force", x_force)
        zeta = damping_ratios(damping, model.n) or [0.0] * model.n
        p = self.p0_nondimensional(p0) * self.force_scale
        m = model._core.elastic_model(p, zeta, xi, xf)
        return ElasticModel(k=m.k, c=m.c, b=m.b, slope=m.slope, deflection=m.deflection)

    def static_deflection(self, force: float, x=None, p0: float = 0.0, x_force=None, n_modes: int = 8):
        """Quasi-static elastic deflection (m) at ``x`` (m, default the IMU) under a constant
        transverse ``force`` (N) at ``x_force``: ``y = L phi(x)^T K(P0)^-1 phi(x_F) F_bar``.

        Rigid-body modes are not in the Ritz basis, so this is the deflection relative to the
        rigidly accelerating body (inertia relief).
        """
        f = real("force", force)
        x_in = self.x_imu if x is None else x
        xs = real_array(
            "x",
            x_in,
            scalar=True,
            ndim=1,
            lo=0.0,
            hi=self.length,
            allowed=f"0 <= x <= L = {quote(self.length)} m",
        )
        xf = self._position("x_force", self.x_force if x_force is None else x_force)
        m = self.model(n_modes)
        k = m.stiffness(self.p0_nondimensional(p0))
        q = np.linalg.solve(k, m.generalized_force(xf / self.length) * f / self.force_scale)
        y = self.length * (m.modes.shape(xs / self.length) @ q)
        return float(y[0]) if np.asarray(x_in).ndim == 0 else y

    def forced_response(
        self,
        p0: float = 0.0,
        force=None,
        t=None,
        method: str = "newmark",
        x_force: float | None = None,
        x_sensor: float | None = None,
        n_modes: int = 8,
        damping=None,
        initial=None,
        divergence_bound: float = 1e100,
    ):
        """Time response of the elastic vehicle under thrust ``p0`` (N) and a transverse force.

        Integrates ``q'' + C q' + K(P0) q = phi(x_F) F_bar(t)`` (mass-normalised modes,
        non-dimensional time; ``C`` the modal damping and the joint dashpots, from the core) and
        returns the deflection and slope at the sensor in SI units.

        Parameters
        ----------
        p0 : float
            Follower thrust in N (use ``k * vehicle.force_scale`` for ``k EI/L^2``).
        force : callable, array_like or float, optional
            Transverse force in N: a function of time ``f(t)`` (called on the whole array of
            times, or per time if it is not vectorised), samples on ``t``, or a constant.
        t : array_like
            Times in s: 1-D, at least 2, strictly increasing and uniformly spaced.
        method : {"newmark", "rk4"}
            Newmark-beta (average acceleration) or classical RK4.
        x_force, x_sensor : float, optional
            Positions from the nose in m (default: the vehicle's force point and IMU).
        n_modes : int
            Number of Ritz modes (1..100).
        damping : float or array_like, optional
            Modal damping ratio(s) zeta_i.
        initial : (q0, qdot0), optional
            Initial modal coordinates and their rates in 1/s. Default: at rest.
        divergence_bound : float
            Bound on |q_i| beyond which the run stops as diverged.

        Returns
        -------
        TimeResponse
        """
        from flexlv.dynamics.response import simulate

        return simulate(
            self,
            p0=p0,
            force=force,
            t=t,
            method=method,
            x_force=x_force,
            x_sensor=x_sensor,
            n_modes=n_modes,
            damping=damping,
            initial=initial,
            divergence_bound=divergence_bound,
        )

    def modal_data(self, n_modes: int = 8, damping=0.005):
        """flexlv's own modes as modal data from elsewhere: a :class:`flexlv.ModalVehicle` (SI,
        unit modal masses) with the vehicle's IMU, force point and the thrust at the tail."""
        from flexlv.dynamics.modal_file import ModalVehicle

        model = self.model(n_modes)
        n = model.n
        zeta = np.asarray(_damping_list(damping, n) or [0.0] * n)
        L, m = self.length, self.mass_per_length
        amp = 1.0 / math.sqrt(m * L)  # Phi = phi_bar / sqrt(m_ref L), 1/sqrt(kg)
        omega_scale = 1.0 / self.time_scale

        def at(x: float, d: int) -> np.ndarray:
            return model.modes.shape([x / L], d)[0] * amp / L**d

        def rotation(x: float) -> np.ndarray:
            # the section rotation psi (phi' on a Bernoulli-Euler segment): what the IMU reads and
            # the follower thrust's direction
            return model.modes.rotation([x / L])[0] * amp / L

        return ModalVehicle(
            length=L,
            mass=self.mass,
            x_imu=self.x_imu,
            x_force=self.x_force,
            x_thrust=L,
            frequencies=model.modes.lam**2 * omega_scale,
            damping=zeta,
            extra_damping=np.asarray(model.c_joint) * omega_scale,
            imu_deflection=at(self.x_imu, 0),
            imu_slope=rotation(self.x_imu),
            force_deflection=at(self.x_force, 0),
            thrust_deflection=at(L, 0),
            thrust_slope=rotation(L),
            geometric_stiffness=np.asarray(model.g) / (m * L**2),
        )

    def export_modal(self, path, n_modes: int = 8, damping=0.005):
        """Writes :meth:`modal_data` as a ``flexlv.modal`` JSON file (see
        :mod:`flexlv.dynamics.modal_file`); returns its path."""
        return self.modal_data(n_modes, damping).save(path)

    def has_dashpots(self) -> bool:
        """Whether a joint carries a dashpot."""
        return any(j.cr > 0 or j.cs > 0 for j in self.joints)

    def __repr__(self) -> str:
        return (
            f"Vehicle({len(self.segments)} segments, {len(self.point_masses)} point masses, "
            f"L = {quote(self.length)} m, mass = {quote(self.mass)} kg, x_imu = {quote(self.x_imu)} m, "
            f"x_force = {quote(self.x_force)} m)"
        )


def _one_ratio(damping) -> float | None:
    """One modal damping ratio for all modes (the convergence studies), ``0 <= zeta <= MAX_DAMPING``."""
    if damping is None:
        return None
    return real("damping", damping, 0.0, _core.MAX_DAMPING)
