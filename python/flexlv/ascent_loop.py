"""Margins along an ascent on which the propellant burns, and a simulation with scheduled gains.

An :class:`AscentLoop` puts a launcher's flight parts — its gimballed engine, the slosh of its
tanks (:class:`SloshTank`), its reference area and sensors — on an :class:`flexlv.ascent.Ascent`
(the table of frozen times with the propellant left in each tank). At every frozen time
(docs/theory.md §12):

1. the vehicle is the structure with the propellant left (Eq. A1), so its modes are those of that
   time; its axial acceleration is ``a = (T − D)/m`` (Eq. 9.1, 12.1);
2. each tank's slosh pendulum has the mass and hinge of the liquid left and the frequency
   ``sqrt(a/ℓ)`` (Eq. 12.2); the aerodynamics are those of the row: q̄, V, CNα, x_cp and the
   drag as an axial coefficient (Eq. 12.3);
3. the loop of that time is the flight loop, :class:`flexlv.PitchLoop` with the parts of the
   time (``engine=``, ``slosh=``, ``aero=``, ``sensors=``, ``thrust=``;
   :meth:`AscentLoop.flight_loop`): its airframe is the flight plant of §9.7 (Eq. 9.21-9.22,
   the engine's inertial reaction, tail-wags-dog, included), its PD gains are designed on the
   rigid pitch of that flight point (Eq. 9.24, 12.4), so they are scheduled with the flight
   condition;
4. the margins of each time are that loop's :meth:`flexlv.PitchLoop.margins` (rigid gain and
   phase, each bending mode and each slosh mode gain- or phase-stabilised, Eq. 9.23;
   :class:`AscentMarginTable`).

:meth:`AscentLoop.simulate` runs the sampled loop over the ascent with the gains interpolated
between the frozen times (Eq. 12.5-12.7, :class:`AscentResponse`).

The engine's mass is part of the structure, as the flight loop defines it
(:class:`flexlv.flight.Engine`): the ascent's structure carries it (a point mass at the engine's
centre of mass), the :class:`~flexlv.flight.Engine` adds the reaction of the engine's rotation
about its gimbal (Eq. 9.10). An engine with mass or inertia needs a second-order actuator
(the reaction follows the engine's angular acceleration, Eq. 9.22).

Example
-------
>>> import flexlv
>>> al = flexlv.ascent_loop.example_ascent_loop(n_points=3)
>>> m = al.margins()
>>> bool(m.bending_frequency[-1, 0] > m.bending_frequency[0, 0])
True
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from flexlv import _core
from flexlv._validate import as_finite_float, as_int
from flexlv.ascent import Ascent, AscentState, Tank, vehicle_with_propellant
from flexlv.control.loop import PitchLoop
from flexlv.control.margins import LoopMargins, criteria_or_default
from flexlv.control.operating_point import OperatingPoint, PlantGuard
from flexlv.control.parts import (
    FROM_VEHICLE,
    Actuator,
    BandwidthDesign,
    FilterChain,
    FromVehicle,
    Notch,
    PDController,
    Rolloff,
    SecondOrderActuator,
)
from flexlv.control.response import readonly
from flexlv.dynamics.vehicle import Vehicle
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode

__all__ = [
    "LAUNCHER_CONTROLLER",
    "LAUNCHER_FILTERS",
    "LAUNCHER_TANKS",
    "AscentLoop",
    "AscentMarginTable",
    "AscentResponse",
    "FlightPoint",
    "SloshTank",
    "example_ascent_loop",
    "example_launcher_ascent",
]

# the default parts (frozen: shared by every loop)
_ACTUATOR, _DESIGN, _FILTERS = Actuator(), BandwidthDesign(), FilterChain()
_BENDING = re.compile(r"bending([0-9]+)")
#: A tank whose slosh mass falls below this fraction of its slosh mass when full has no slosh
#: mode (an empty tank; Eq. 12.2).
MIN_SLOSH_FRACTION = 1e-3
#: A row whose dynamic pressure falls below this (Pa) is vacuum or lift-off: no aerodynamic term
#: (Eq. 12.3; 1e-5 N on 10 m², and the speed of the row may then be so small that the rigid
#: pitch's ``T/(m V)`` of Eq. 9.24 has no meaning).
MIN_DYNAMIC_PRESSURE = 1e-6


@dataclass(frozen=True)
class SloshTank:
    """The first slosh mode of a tank of the ascent (Eq. 12.2).

    Parameters
    ----------
    tank : str
        The name of a :class:`flexlv.ascent.Tank` of the ascent.
    mass_fraction : float
        Slosh mass over the propellant left (0 < mass_fraction <= 1).
    length : float
        Pendulum length ℓ, m (the frequency is ``sqrt(a/ℓ)``).
    hinge_offset : float
        The hinge lies this far ahead of the liquid's surface, m (>= 0); the surface moves aft as
        the tank drains (settled liquid, Eq. A1).
    damping : float
        Damping ratio of the mode (baffles), 0 <= damping <= 10.
    """

    tank: str
    mass_fraction: float
    length: float
    hinge_offset: float = 0.0
    damping: float = 0.0

    def __post_init__(self):
        if not isinstance(self.tank, str):
            raise TypeError(f"SloshTank.tank must be a tank name (str), got {type(self.tank).__name__}")
        object.__setattr__(
            self,
            "mass_fraction",
            as_finite_float(
                "SloshTank.mass_fraction",
                self.mass_fraction,
                0.0,
                1.0,
                "0 < mass_fraction <= 1",
                open_lo=True,
            ),
        )
        object.__setattr__(
            self,
            "length",
            as_finite_float("SloshTank.length", self.length, 0.0, 1e3, "0 < length <= 1e3 m", open_lo=True),
        )
        object.__setattr__(
            self,
            "hinge_offset",
            as_finite_float(
                "SloshTank.hinge_offset", self.hinge_offset, 0.0, 1e3, "0 <= hinge_offset <= 1e3 m"
            ),
        )
        object.__setattr__(
            self,
            "damping",
            as_finite_float("SloshTank.damping", self.damping, 0.0, 10.0, "0 <= damping <= 10"),
        )

    def mode(self, tank: Tank, propellant: float) -> SloshMode | None:
        """Eq. 12.2: the pendulum of ``propellant`` kg left in ``tank`` (None when empty)."""
        mass = self.mass_fraction * propellant
        if not mass > MIN_SLOSH_FRACTION * self.mass_fraction * tank.capacity:
            return None
        surface = tank.x_end - tank.length * propellant / tank.capacity
        hinge = max(surface - self.hinge_offset, 0.0)
        return SloshMode(x_hinge=hinge, mass=mass, length=self.length, damping=self.damping)


@dataclass(frozen=True)
class FlightPoint:
    """The flight parts of one frozen time (Eq. 12.1-12.3).

    Attributes
    ----------
    state : AscentState
        The row of the ascent (time, propellant left, flight condition).
    vehicle : Vehicle
        The structure with the propellant that moves with the walls: in a sloshing tank the
        liquid left less its slosh mass (Eq. 12.2), which hangs on its pendulum.
    engine : Engine
    slosh : tuple of (SloshMode or None)
        One per :class:`SloshTank`, None for an empty tank.
    aero : Aerodynamics or None
        None at q̄ = 0 (lift-off, vacuum).
    sensors : tuple of Sensor
    axial_acceleration : float
        ``a = (T − D)/m``, m/s² (Eq. 12.1; the slosh masses are part of ``m``).
    slosh_tanks : tuple of str
        The tank of each entry of ``slosh``.
    """

    state: AscentState
    vehicle: Vehicle
    engine: Engine
    slosh: tuple
    aero: Aerodynamics | None
    sensors: tuple
    axial_acceleration: float
    slosh_tanks: tuple = ()

    @property
    def time(self) -> float:
        return self.state.time

    @property
    def slosh_frequency(self) -> np.ndarray:
        """Uncoupled slosh frequencies ``sqrt(a/ℓ)/(2π)``, Hz (NaN for an empty tank)."""
        a = self.axial_acceleration
        return np.array(
            [math.nan if s is None else math.sqrt(max(a, 0.0) / s.length) / (2 * math.pi) for s in self.slosh]
        )

    @property
    def present_slosh(self) -> list[SloshMode]:
        """The slosh modes of the tanks that are not empty, in the order of the tanks."""
        return [s for s in self.slosh if s is not None]

    def plant(self, n_modes: int = 4, damping=0.005, actuator: Actuator | SecondOrderActuator | None = None):
        """The continuous flight plant (:func:`flexlv.flight.plant`) from the engine angle command
        (``actuator`` default ideal; an engine with mass or inertia needs
        :class:`flexlv.SecondOrderActuator`)."""
        from flexlv.flight.plant import plant

        return plant(
            self.vehicle,
            self.state.thrust,
            engine=self.engine,
            actuator=actuator,
            slosh=self.present_slosh,
            aero=self.aero,
            sensors=list(self.sensors),
            n_modes=n_modes,
            damping=damping,
        )


def _mode_signs(vehicle: Vehicle, n_modes: int) -> np.ndarray:
    """+1 or −1 per mode so that every mode shape is positive at the nose (Eq. 12.7)."""
    phi0 = vehicle.model(n_modes).modes.shape([0.0], 0)[0]
    return np.where(phi0 < 0.0, -1.0, 1.0)


def _airframe_states(fp: FlightPoint, n_modes: int, n_states: int) -> list[str]:
    """Names of the flight airframe's states (Eq. 9.21): ``[q, q̇]`` with ``q = (z, θ, η1..,
    slosh_<tank>..)`` less the drift ``z`` and, when no aerodynamic term reads it (vacuum or
    V = 0), its rate ``z_rate`` (the core leaves out the states that drive nothing)."""
    q = ["z", "theta", *(f"eta{k + 1}" for k in range(n_modes))]
    q += [f"slosh_{tank}" for tank, s in zip(fp.slosh_tanks, fp.slosh) if s is not None]
    names = [nm for nm in q + [f"{nm}_rate" for nm in q] if nm != "z"]
    if n_states == len(names) - 1:
        names.remove("z_rate")
    if n_states != len(names):
        raise RuntimeError(
            f"the flight airframe has {n_states} states; expected {len(names)} or {len(names) - 1}"
        )
    return names


def _state_signs(names: list[str], signs: np.ndarray) -> np.ndarray:
    """Eq. 12.7: +1, or the sign of mode k for ``eta<k>`` and ``eta<k>_rate``."""
    out = np.ones(len(names))
    for i, nm in enumerate(names):
        hit = re.fullmatch(r"eta([0-9]+)(_rate)?", nm)
        if hit is not None:
            out[i] = signs[int(hit.group(1)) - 1]
    return out


@dataclass(frozen=True)
class AscentMarginTable:
    """Margins at every frozen time of an ascent, labelled by time and mode.

    Arrays of length ``n`` (times) or ``(n, n_bending)`` / ``(n, n_slosh)``.

    Attributes
    ----------
    time, thrust, mass, dynamic_pressure, speed, axial_acceleration : ndarray
        s, N, kg, Pa, m/s, m/s².
    kp, kd : ndarray
        The scheduled PD gains (rad/rad, rad/(rad/s)).
    stable : ndarray of bool
        The sampled closed loop is stable.
    gain_margin_db, lower_gain_margin_db, phase_margin_deg, delay_margin_s, crossover_hz : ndarray
        Rigid margins (see :class:`flexlv.control.margins.LoopMargins`).
    rigid_meets_criteria : ndarray of bool
    bending_frequency : ndarray (n, n_bending)
        Natural frequencies (no thrust) of the vehicle of each time, Hz: the structure with the
        propellant that moves with the walls (:attr:`FlightPoint.vehicle`); without slosh those
        of :meth:`flexlv.ascent.Ascent.table`.
    bending_stabilisation : ndarray of str (n, n_bending)
        ``"gain"`` or ``"phase"`` (``""``: not assessed, the mode aliases into the rigid band).
    bending_margin : ndarray (n, n_bending)
        dB below 0 dB (gain-stabilised) or the signed phase margin, deg (phase-stabilised).
    bending_meets_criterion : ndarray of bool (n, n_bending)
    slosh_tanks : tuple of str
    slosh_frequency : ndarray (n, n_slosh)
        ``sqrt(a/ℓ)/(2π)``, Hz (NaN: the tank is empty).
    slosh_stabilisation, slosh_margin, slosh_meets_criterion : ndarray (n, n_slosh)
        As for the bending modes.
    notch_frequency : ndarray
        Centre of the fixed notch per time, Hz (NaN: no notch).
    margins : tuple of LoopMargins
        The core's margins of each time (their modes: bending, then the slosh modes present).
    """

    time: np.ndarray
    thrust: np.ndarray
    mass: np.ndarray
    dynamic_pressure: np.ndarray
    speed: np.ndarray
    axial_acceleration: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    stable: np.ndarray
    gain_margin_db: np.ndarray
    lower_gain_margin_db: np.ndarray
    phase_margin_deg: np.ndarray
    delay_margin_s: np.ndarray
    crossover_hz: np.ndarray
    rigid_meets_criteria: np.ndarray
    bending_frequency: np.ndarray
    bending_stabilisation: np.ndarray
    bending_margin: np.ndarray
    bending_meets_criterion: np.ndarray
    slosh_tanks: tuple
    slosh_frequency: np.ndarray
    slosh_stabilisation: np.ndarray
    slosh_margin: np.ndarray
    slosh_meets_criterion: np.ndarray
    notch_frequency: np.ndarray
    margins: tuple = field(repr=False)

    @property
    def n(self) -> int:
        return int(self.time.size)

    @property
    def meets_criteria(self) -> np.ndarray:
        """Per time: stable, the rigid criteria met and every assessed mode's criterion met."""
        bend = np.where(self.bending_stabilisation == "", True, self.bending_meets_criterion)
        slosh = np.where(self.slosh_stabilisation == "", True, self.slosh_meets_criterion)
        return self.stable & self.rigid_meets_criteria & bend.all(axis=1) & slosh.all(axis=1)

    def table(self) -> list[dict]:
        """One plain dict per frozen time: the flight condition, the gains, the rigid margins,
        ``bending_frequency`` (Hz, the first mode; ``bending_frequency_2``... for the others) with
        each mode's stabilisation and margin, and each slosh mode's frequency, stabilisation and
        margin (``slosh_<tank>_...``)."""
        rows = []
        for i in range(self.n):
            row: dict = dict(
                time=float(self.time[i]),
                thrust=float(self.thrust[i]),
                mass=float(self.mass[i]),
                dynamic_pressure=float(self.dynamic_pressure[i]),
                speed=float(self.speed[i]),
                axial_acceleration=float(self.axial_acceleration[i]),
                kp=float(self.kp[i]),
                kd=float(self.kd[i]),
                stable=bool(self.stable[i]),
                gain_margin_db=float(self.gain_margin_db[i]),
                lower_gain_margin_db=float(self.lower_gain_margin_db[i]),
                phase_margin_deg=float(self.phase_margin_deg[i]),
                delay_margin_s=float(self.delay_margin_s[i]),
                notch_frequency=float(self.notch_frequency[i]),
            )
            for k in range(self.bending_frequency.shape[1]):
                sfx = "" if k == 0 else f"_{k + 1}"
                row[f"bending_frequency{sfx}"] = float(self.bending_frequency[i, k])
                row[f"bending_stabilisation{sfx}"] = str(self.bending_stabilisation[i, k])
                row[f"bending_margin{sfx}"] = float(self.bending_margin[i, k])
            for k, name in enumerate(self.slosh_tanks):
                row[f"slosh_{name}_frequency"] = float(self.slosh_frequency[i, k])
                row[f"slosh_{name}_stabilisation"] = str(self.slosh_stabilisation[i, k])
                row[f"slosh_{name}_margin"] = float(self.slosh_margin[i, k])
            row["meets_criteria"] = bool(self.meets_criteria[i])
            rows.append(row)
        return rows

    def to_xarray(self):
        """The margins as an ``xarray.Dataset`` on the dimensions ``time``, ``bending_mode``
        (1, 2, ...) and ``slosh_tank`` (the tank names)."""
        import xarray as xr

        per_time = (
            "thrust",
            "mass",
            "dynamic_pressure",
            "speed",
            "axial_acceleration",
            "kp",
            "kd",
            "stable",
            "gain_margin_db",
            "lower_gain_margin_db",
            "phase_margin_deg",
            "delay_margin_s",
            "crossover_hz",
            "rigid_meets_criteria",
            "notch_frequency",
        )
        data = {k: (("time",), np.asarray(getattr(self, k))) for k in per_time}
        for k in ("frequency", "stabilisation", "margin", "meets_criterion"):
            data[f"bending_{k}"] = (("time", "bending_mode"), np.asarray(getattr(self, f"bending_{k}")))
            data[f"slosh_{k}"] = (("time", "slosh_tank"), np.asarray(getattr(self, f"slosh_{k}")))
        return xr.Dataset(
            data,
            coords=dict(
                time=np.asarray(self.time),
                bending_mode=np.arange(1, self.bending_frequency.shape[1] + 1),
                slosh_tank=list(self.slosh_tanks),
            ),
        )

    def plot(self, ax=None, modes: int = 3):
        """Rigid margins, the bending and the slosh modes' margins and the first bending and
        slosh frequencies along the ascent; returns the four axes."""
        import matplotlib.pyplot as plt

        from flexlv.control._params import axes, finish_axes

        modes = as_int("modes", modes, 0, 100)
        ax = axes(ax, 4, lambda: plt.subplots(4, 1, sharex=True, figsize=(7, 10))[1])
        t = self.time
        ax[0].plot(t, self.gain_margin_db, "o-", label="upper GM [dB]")
        ax[0].plot(t, self.lower_gain_margin_db, "s--", label="lower GM [dB]")
        ax[0].plot(t, self.phase_margin_deg, "^-", label="PM [deg]")
        ax[0].set_ylabel("rigid margins")
        for k in range(min(modes, self.bending_frequency.shape[1])):
            _plot_mode_margin(
                ax[1],
                t,
                self.bending_stabilisation[:, k],
                self.bending_margin[:, k],
                f"C{k}",
                f"mode {k + 1}",
            )
        ax[1].set_ylabel("bending margins")
        for k, name in enumerate(self.slosh_tanks):
            _plot_mode_margin(
                ax[2], t, self.slosh_stabilisation[:, k], self.slosh_margin[:, k], f"C{k + 5}", name
            )
        ax[2].set_ylabel("slosh margins")
        for k in range(min(modes, self.bending_frequency.shape[1])):
            ax[3].plot(t, self.bending_frequency[:, k], "o-", color=f"C{k}", label=f"bending {k + 1}")
        for k, name in enumerate(self.slosh_tanks):
            ax[3].plot(t, self.slosh_frequency[:, k], "x:", color=f"C{k + 5}", label=f"slosh {name}")
        ax[3].set_ylabel("frequency [Hz]")
        for a in ax[:3]:
            a.axhline(0.0, color="k", lw=0.6)
        return finish_axes(ax, "flight time [s]", fontsize=7, ncol=2)


def _plot_mode_margin(a, t, stabilisation, margin, color: str, name: str) -> None:
    """One mode's margin along the ascent on the axes ``a``: in deg where it is phase-stabilised
    (circles), in dB where gain-stabilised (squares)."""
    for kind, style, unit in (("phase", "o-", "deg"), ("gain", "s--", "dB")):
        a.plot(
            t,
            np.where(stabilisation == kind, margin, np.nan),
            style,
            color=color,
            label=f"{name} {kind} [{unit}]",
        )


@dataclass(frozen=True)
class AscentResponse:
    """A simulation over the ascent with scheduled gains (:meth:`AscentLoop.simulate`).

    Attributes
    ----------
    time : ndarray
        Flight time of each sample, s.
    theta : ndarray
        Rigid attitude, rad.
    theta_t : ndarray
        Blended sensed attitude (rigid plus elastic rotation), rad.
    delta : ndarray
        Engine angle, rad.
    segment_start : ndarray
        Start time of each segment of constant matrices, s.
    kp, kd : ndarray
        The gains of each segment.
    spectral_radius : ndarray
        The frozen closed loop's spectral radius of each segment.
    fs : float
        Control rate, Hz.
    """

    time: np.ndarray
    theta: np.ndarray
    theta_t: np.ndarray
    delta: np.ndarray
    segment_start: np.ndarray
    kp: np.ndarray
    kd: np.ndarray
    spectral_radius: np.ndarray
    fs: float

    def plot(self, ax=None):
        """Attitude, sensed attitude and engine angle against the flight time; returns the axes."""
        import matplotlib.pyplot as plt

        from flexlv.control._params import axes, finish_axes

        ax = axes(ax, 2, lambda: plt.subplots(2, 1, sharex=True, figsize=(7, 5))[1])
        ax[0].plot(self.time, np.degrees(self.theta), label="θ rigid")
        ax[0].plot(self.time, np.degrees(self.theta_t), lw=0.7, label="θ sensed")
        ax[0].set_ylabel("attitude [deg]")
        ax[1].plot(self.time, np.degrees(self.delta), "C2")
        ax[1].set_ylabel("engine angle [deg]")
        return finish_axes(ax, "flight time [s]", legend=ax[:1], fontsize=7)


class AscentLoop:
    """The pitch loop of a launcher along an ascent: the flight parts per frozen time, the
    margins of each time and a simulation with the gains scheduled on them (theory §12).

    Parameters
    ----------
    ascent : flexlv.ascent.Ascent
        The table of frozen times (the vehicle of each with its propellant).
    engine : flexlv.flight.Engine
        The gimballed engine with its mass, centre-of-mass offset and inertia: the reaction of
        its rotation (tail-wags-dog, Eq. 9.10) is in the airframe of every time. Its mass is part
        of the structure (put it in the ascent's dry structure, as for :class:`flexlv.PitchLoop`);
        with mass or inertia the ``actuator`` must be a :class:`SecondOrderActuator`.
    reference_area : float
        S, m² (the normal force ``q̄ S CNα α``; the drag column gives ``C_A = D/(q̄ S)``).
    slosh : sequence of SloshTank
        One per sloshing tank (default none).
    sensors : sequence of flexlv.flight.Sensor, optional
        An attitude and a rate sensor at least (default: both at the structure's ``x_imu``).
    actuator : Actuator or SecondOrderActuator
        The loop's actuator from the command to the engine angle (default the loop's first order).
    controller : BandwidthDesign
        The PD design repeated at every frozen time (default: the bandwidth following the lift-off
        vehicle's first bending mode, theory Eq. 6.24).
    filters : FilterChain
        Roll-off and notch (a fixed notch's centre: ``notch_frequency`` of :meth:`margins`).
    fs : float
        Control rate, Hz (default: from the lift-off vehicle's first bending mode, Eq. 6.24).
    n_modes : int
        Bending modes of the plant (1 to 20).
    damping : float
        Modal damping ratio of the bending modes.
    """

    def __init__(
        self,
        ascent: Ascent,
        *,
        engine: Engine,
        reference_area: float,
        slosh: Sequence[SloshTank] = (),
        sensors: Sequence[Sensor] | None = None,
        actuator: Actuator | SecondOrderActuator = _ACTUATOR,
        controller: BandwidthDesign = _DESIGN,
        filters: FilterChain = _FILTERS,
        fs: float | FromVehicle = FROM_VEHICLE,
        n_modes: int = 4,
        damping: float = 0.005,
    ):
        if not isinstance(ascent, Ascent):
            raise TypeError(f"ascent must be a flexlv.ascent.Ascent, got {type(ascent).__name__}")
        if not isinstance(engine, Engine):
            raise TypeError(f"engine must be a flexlv.flight.Engine, got {type(engine).__name__}")
        if engine.x_gimbal > ascent.structure.length:
            raise ValueError(
                f"engine.x_gimbal = {engine.x_gimbal:g} m; allowed: <= L = {ascent.structure.length:g} m"
            )
        if not isinstance(actuator, (Actuator, SecondOrderActuator)):
            raise TypeError(
                f"actuator must be an Actuator or SecondOrderActuator, got {type(actuator).__name__}"
            )
        if (engine.mass != 0.0 or engine.inertia != 0.0) and not isinstance(actuator, SecondOrderActuator):
            raise ValueError(
                f"actuator: a first-order actuator with an engine of mass {engine.mass:g} kg and inertia "
                f"{engine.inertia:g} kg m^2; allowed: a SecondOrderActuator (the engine's reaction "
                "follows its angular acceleration, Eq. 9.22), or an engine with mass = inertia = 0"
            )
        if not isinstance(controller, BandwidthDesign):
            raise TypeError(f"controller must be a BandwidthDesign, got {type(controller).__name__}")
        if not isinstance(filters, FilterChain):
            raise TypeError(f"filters must be a FilterChain, got {type(filters).__name__}")
        self.ascent = ascent
        self.engine = engine
        self.reference_area = as_finite_float(
            "reference_area", reference_area, 0.0, 1e4, "0 < reference_area <= 1e4 m^2", open_lo=True
        )
        if isinstance(slosh, SloshTank) or not isinstance(slosh, Sequence):
            raise TypeError("slosh must be a list of flexlv.ascent_loop.SloshTank")
        names = [t.name for t in ascent.tanks]
        for i, s in enumerate(slosh):
            if not isinstance(s, SloshTank):
                raise TypeError(f"slosh[{i}] must be a SloshTank, got {type(s).__name__}")
            if s.tank not in names:
                raise ValueError(f"slosh[{i}].tank = {s.tank!r}; allowed: a tank of the ascent, {names}")
        self.slosh = tuple(slosh)
        x_imu = ascent.structure.x_imu
        if sensors is not None and (isinstance(sensors, (str, bytes)) or not isinstance(sensors, Sequence)):
            raise TypeError(
                f"sensors must be a list of flexlv.flight.Sensor or None, got {type(sensors).__name__}"
            )
        se = (Sensor("attitude", x_imu), Sensor("rate", x_imu)) if sensors is None else tuple(sensors)
        for i, sensor in enumerate(se):
            if not isinstance(sensor, Sensor):
                raise TypeError(f"sensors[{i}] must be a flexlv.flight.Sensor, got {type(sensor).__name__}")
        if {s.kind for s in se} != {"attitude", "rate"}:
            raise ValueError("sensors: the ascent loop needs an attitude and a rate sensor")
        self.sensors = se
        self.actuator = actuator
        self.controller = controller
        self.filters = filters
        self.n_modes = as_int("n_modes", n_modes, 1, 20)
        self.damping = as_finite_float("damping", damping, 0.0, 10.0, "0 <= damping <= 10")
        f1 = float(ascent.vehicle(0).natural_frequencies(1)[0]) / (2 * math.pi)
        vd = _core.loop_vehicle_defaults(f1)
        self.fs = vd.fs if fs is FROM_VEHICLE else as_finite_float("fs", fs, 1.0, 1e6, "1 <= fs <= 1e6 Hz")
        bw = controller.bandwidth
        self.bandwidth = float(vd.bandwidth if isinstance(bw, FromVehicle) else bw)

    # -- the frozen times ------------------------------------------------------------------------
    def flight_point(self, t: float) -> FlightPoint:
        """The flight parts at flight time ``t`` (s, within the table; Eq. 12.1-12.3)."""
        state = self.ascent.at(t)
        return self._point(state)

    def _point(self, state: AscentState) -> FlightPoint:
        tanks = {tk.name: tk for tk in self.ascent.tanks}
        slosh = tuple(s.mode(tanks[s.tank], state.propellant[s.tank]) for s in self.slosh)
        vehicle = state.vehicle
        if any(s is not None for s in slosh):  # Eq. 12.2: the slosh mass leaves the walls
            fixed = dict(state.propellant)
            for spec, mode in zip(self.slosh, slosh):
                if mode is not None:
                    fixed[spec.tank] -= mode.mass
            vehicle = vehicle_with_propellant(
                self.ascent.structure,
                self.ascent.tanks,
                [fixed[tk.name] for tk in self.ascent.tanks],
                self.ascent.distribution,
            )
        mass = vehicle.mass + sum(s.mass for s in slosh if s is not None)
        q = state.dynamic_pressure
        aero = None
        if q >= MIN_DYNAMIC_PRESSURE:
            aero = Aerodynamics(
                dynamic_pressure=q,
                speed=state.speed,
                reference_area=self.reference_area,
                cn_alpha=state.cn_alpha,
                x_cp=state.x_cp,
                axial_coefficient=state.drag / (q * self.reference_area),
            )
        accel = (state.thrust - state.drag) / mass
        return FlightPoint(
            state,
            vehicle,
            self.engine,
            slosh,
            aero,
            self.sensors,
            float(accel),
            tuple(s.tank for s in self.slosh),
        )

    def points(self) -> tuple[FlightPoint, ...]:
        """The flight parts of every row of the table."""
        return tuple(self._point(s) for s in self.ascent.points())

    def _flight_loop(self, fp: FlightPoint, gains: tuple[float, float] | None = None) -> PitchLoop:
        """The flight loop of ``fp`` (gains designed on its rigid pitch unless given)."""
        if gains is None:
            c = self.controller
            controller: PDController | BandwidthDesign = BandwidthDesign(
                self.bandwidth, c.damping, c.ki, c.delay_samples
            )
        else:
            controller = PDController(gains[0], gains[1], self.controller.ki, self.controller.delay_samples)
        return PitchLoop(
            fp.vehicle,
            controller=controller,
            actuator=self.actuator,
            filters=self.filters,
            fs=self.fs,
            n_modes=self.n_modes,
            damping=self.damping,
            engine=self.engine,
            slosh=fp.present_slosh,
            aero=fp.aero,
            sensors=list(self.sensors),
            thrust=fp.state.thrust,
        )

    def flight_loop(self, t: float) -> PitchLoop:
        """The flight loop frozen at flight time ``t`` [s]: :class:`flexlv.PitchLoop` of the
        vehicle of that time with its engine, the slosh modes present, the aerodynamics of the
        row and the sensors, its gains designed at the thrust of that time (Eq. 12.1-12.4).
        ``flight_loop(t).margins([thrust], ...)`` are the margins of the table's row."""
        return self._flight_loop(self.flight_point(t))

    def _loop(self, fp: FlightPoint, gains: tuple[float, float] | None, notch_frequency):
        """The flight loop of ``fp``, its operating point at the thrust of ``fp`` with a fixed
        notch at ``notch_frequency`` (None: no notch) and the gains."""
        loop = self._flight_loop(fp, gains)
        notch = None if notch_frequency is None else "fixed"
        point = loop.at(fp.state.thrust, notch, notch_frequency=notch_frequency)
        return loop, point, (float(loop.kp), float(loop.kd))

    def operating_point(self, t: float, notch_frequency: float | None = None) -> OperatingPoint:
        """The loop frozen at flight time ``t`` [s] with its gains designed there and a fixed
        notch at ``notch_frequency`` [Hz] (None: no notch): ``flight_loop(t).at(thrust, ...)``;
        its ``open_loop()``, ``margins()``, ``bode()``... are those of the flight plant
        (Eq. 9.21)."""
        return self._loop(self.flight_point(t), None, self._notch(notch_frequency))[1]

    def _notch(self, notch_frequency):
        if notch_frequency is None:
            return None
        return as_finite_float(
            "notch_frequency",
            notch_frequency,
            0.0,
            self.fs / 2,
            f"0 < notch_frequency < {self.fs / 2:g} Hz",
            open_lo=True,
        )

    def margins(self, notch_frequency=None, *, criteria=None) -> AscentMarginTable:
        """The margins at every frozen time of the table (Eq. 12.4).

        ``notch_frequency``: None (no notch), a frequency [Hz] for a fixed notch at every time,
        or ``"bending1"``, ``"bending2"``...: a notch scheduled on that bending mode's frequency
        under each time's thrust (Eq. 9.23, as the filter of a scheduled design tracks it).

        Each row is :meth:`flexlv.PitchLoop.margins` of :meth:`flight_loop` at that time (the
        bending modes, then the slosh modes present, Eq. 9.23).
        """
        crit = criteria_or_default(criteria)
        pts = self.points()
        n, nb, ns = len(pts), self.n_modes, len(self.slosh)
        rows: list[LoopMargins] = []
        gains, nfs = [], []
        sl_f = np.full((n, ns), np.nan)
        b_st = np.full((n, nb), "", dtype=object)
        b_m = np.full((n, nb), np.nan)
        b_ok = np.zeros((n, nb), dtype=bool)
        s_st = np.full((n, ns), "", dtype=object)
        s_m = np.full((n, ns), np.nan)
        s_ok = np.zeros((n, ns), dtype=bool)
        for i, fp in enumerate(pts):
            if isinstance(notch_frequency, str):
                hit = _BENDING.fullmatch(notch_frequency)
                if hit is None or not 1 <= int(hit.group(1)) <= nb:
                    raise ValueError(
                        f"notch_frequency = {notch_frequency!r}; allowed: None, a frequency in Hz or "
                        f"'bending1' ... 'bending{nb}'"
                    )
                loop = self._flight_loop(fp)
                nf = self._notch(loop.airframe(fp.state.thrust).modes[int(hit.group(1)) - 1][0])
            else:
                loop = self._flight_loop(fp)
                nf = self._notch(notch_frequency)
            g = (float(loop.kp), float(loop.kd))
            m = loop.margins(
                [fp.state.thrust], None if nf is None else "fixed", notch_frequency=nf, criteria=crit
            )
            rows.append(m)
            gains.append(g)
            nfs.append(math.nan if nf is None else nf)
            sl_f[i] = fp.slosh_frequency
            for k in range(nb):
                b_st[i, k], b_m[i, k], b_ok[i, k] = _mode_row(m, k)
            j = nb
            for k, s in enumerate(fp.slosh):
                if s is not None:
                    s_st[i, k], s_m[i, k], s_ok[i, k] = _mode_row(m, j)
                    j += 1
        st = self.ascent
        return AscentMarginTable(
            time=readonly(st.time.copy()),
            thrust=readonly(st.thrust.copy()),
            mass=readonly(np.array([fp.vehicle.mass + sum(s.mass for s in fp.slosh if s) for fp in pts])),
            dynamic_pressure=readonly(st.dynamic_pressure.copy()),
            speed=readonly(st.speed.copy()),
            axial_acceleration=readonly(np.array([fp.axial_acceleration for fp in pts])),
            kp=readonly(np.array([g[0] for g in gains])),
            kd=readonly(np.array([g[1] for g in gains])),
            stable=readonly(np.array([bool(m.stable[0]) for m in rows])),
            gain_margin_db=readonly(np.array([m.gain_margin_db[0] for m in rows])),
            lower_gain_margin_db=readonly(np.array([m.lower_gain_margin_db[0] for m in rows])),
            phase_margin_deg=readonly(np.array([m.phase_margin_deg[0] for m in rows])),
            delay_margin_s=readonly(np.array([m.delay_margin_s[0] for m in rows])),
            crossover_hz=readonly(np.array([m.crossover_hz[0] for m in rows])),
            rigid_meets_criteria=readonly(np.array([bool(m.rigid_meets_criteria[0]) for m in rows])),
            bending_frequency=readonly(
                np.array([fp.vehicle.natural_frequencies(nb) for fp in pts]) / (2 * math.pi)
            ),
            bending_stabilisation=readonly(b_st.astype(str)),
            bending_margin=readonly(b_m),
            bending_meets_criterion=readonly(b_ok),
            slosh_tanks=tuple(s.tank for s in self.slosh),
            slosh_frequency=readonly(sl_f),
            slosh_stabilisation=readonly(s_st.astype(str)),
            slosh_margin=readonly(s_m),
            slosh_meets_criterion=readonly(s_ok),
            notch_frequency=readonly(np.array(nfs)),
            margins=tuple(rows),
        )

    # -- the time-varying simulation -------------------------------------------------------------
    def simulate(
        self,
        schedule: AscentMarginTable,
        t_start: float | None = None,
        t_end: float | None = None,
        *,
        segment: float = 1.0,
        initial_attitude: float = 0.01,
        frozen: float | None = None,
    ) -> AscentResponse:
        """The sampled loop over ``[t_start, t_end]`` of the ascent with the gains of
        ``schedule`` interpolated in time (Eq. 12.5-12.7).

        The ascent is cut into segments of ``segment`` s; on each the plant is that of the
        segment's middle time (the propellant interpolated), the gains ``kp(t), kd(t)`` linear in
        time between the frozen rows of ``schedule`` and the notch at its interpolated centre; the
        closed loop's state (plant, actuator, filters, controller) is carried from one segment to
        the next, the bending coordinates in the basis of Eq. 12.7. The loop is linear (no rate
        or deflection limit); it starts with the attitude ``initial_attitude`` [rad], at rest.
        ``frozen`` [s]: every segment takes the plant and gains of that one time (the frozen-time
        simulation, for checking).
        """
        if not isinstance(schedule, AscentMarginTable):
            raise TypeError(
                f"schedule must be the AscentMarginTable of this loop, got {type(schedule).__name__}"
            )
        t0, t1 = float(self.ascent.time[0]), float(self.ascent.time[-1])
        lo = (
            t0
            if t_start is None
            else as_finite_float("t_start", t_start, t0, t1, f"{t0:g} <= t_start <= {t1:g} s")
        )
        hi = t1 if t_end is None else as_finite_float("t_end", t_end, t0, t1, f"{t0:g} < t_end <= {t1:g} s")
        if not hi - lo >= 1.0 / self.fs:
            raise ValueError(
                f"t_end = {hi:g} s, t_start = {lo:g} s; allowed: t_end - t_start >= 1/fs = {1.0 / self.fs:g} s"
            )
        seg = as_finite_float(
            "segment", segment, 1.0 / self.fs, math.inf, f"segment >= 1/fs = {1.0 / self.fs:g} s"
        )
        seg = min(seg, hi - lo)  # one segment for the whole run
        th0 = as_finite_float("initial_attitude", initial_attitude, -1.0, 1.0, "|initial_attitude| <= 1 rad")
        if frozen is not None:
            frozen = as_finite_float("frozen", frozen, t0, t1, f"{t0:g} <= frozen <= {t1:g} s")
        n_total = int(round((hi - lo) * self.fs))
        per = max(int(round(seg * self.fs)), 1)
        times: list[np.ndarray] = []
        theta: list[np.ndarray] = []
        theta_t: list[np.ndarray] = []
        delta: list[np.ndarray] = []
        starts, kps, kds, rho = [], [], [], []
        x = None
        prev_names: list[str] | None = None
        prev_signs = np.ones(0)
        k = 0
        while k < n_total:
            m = min(per, n_total - k)
            t_a = lo + k / self.fs
            t_mid = frozen if frozen is not None else min(t_a + 0.5 * m / self.fs, t1)
            kp = float(np.interp(t_mid, schedule.time, schedule.kp))
            kd = float(np.interp(t_mid, schedule.time, schedule.kd))
            nf_row = schedule.notch_frequency
            nf = None if np.all(np.isnan(nf_row)) else float(np.interp(t_mid, schedule.time, nf_row))
            fp = self.flight_point(t_mid)
            _, point, _ = self._loop(fp, (kp, kd), nf)
            names = _airframe_states(fp, self.n_modes, point.airframe.n_states)
            with PlantGuard("thrust", fp.state.thrust):
                ol = _core.loop_open_loop(point.config, point.airframe, point.notch_frequency)
            a, b, c, d = (np.asarray(v, dtype=float) for v in (ol.a, ol.b, ol.c, ol.d))
            b = b.reshape(a.shape[0], -1)
            c = c.reshape(-1, a.shape[0])
            d = d.reshape(c.shape[0], b.shape[1])
            mcl = a - b @ np.linalg.solve(np.eye(d.shape[0]) + d, c)  # Eq. 12.6: u = −y
            n_act = ol.plant_states - point.airframe.n_states
            labels = _state_labels(names, n_act, a.shape[0], ol.plant_states)
            signs = _state_signs(labels, _mode_signs(fp.vehicle, self.n_modes))
            if x is None:
                x = np.zeros(a.shape[0])
                x[labels.index("theta")] = th0
            else:  # Eq. 12.7: carried in the basis of modes positive at the nose
                x = signs * _carry(prev_signs * x, prev_names, labels)  # type: ignore[arg-type]
            prev_names, prev_signs = labels, signs
            c_th = np.zeros(a.shape[0])
            c_th[labels.index("theta")] = 1.0
            c_att = np.zeros(a.shape[0])
            c_att[n_act : ol.plant_states] = point.airframe.c_attitude
            i_delta = labels.index("delta")
            xs = np.empty((m, x.size))
            for j in range(m):
                xs[j] = x
                x = mcl @ x
            times.append(lo + (k + np.arange(m)) / self.fs)
            theta.append(xs @ c_th)
            theta_t.append(xs @ c_att)
            delta.append(xs[:, i_delta])
            starts.append(t_a)
            kps.append(kp)
            kds.append(kd)
            rho.append(float(np.max(np.abs(np.linalg.eigvals(mcl)))))
            k += m
        return AscentResponse(
            time=readonly(np.concatenate(times)),
            theta=readonly(np.concatenate(theta)),
            theta_t=readonly(np.concatenate(theta_t)),
            delta=readonly(np.concatenate(delta)),
            segment_start=readonly(np.array(starts)),
            kp=readonly(np.array(kps)),
            kd=readonly(np.array(kds)),
            spectral_radius=readonly(np.array(rho)),
            fs=self.fs,
        )

    def __repr__(self) -> str:
        return (
            f"AscentLoop({self.ascent!r}, engine at {self.engine.x_gimbal:g} m, {len(self.slosh)} slosh "
            f"tank(s), fs={self.fs:g} Hz, bandwidth {self.bandwidth:.3g} rad/s, {self.n_modes} modes)"
        )


def _mode_row(m: LoopMargins, j: int) -> tuple[str, float, bool]:
    if j >= m.n_modes or not math.isfinite(m.peak_gain_db[0, j]):
        return "", math.nan, False
    return (
        "phase" if m.phase_stabilised[0, j] else "gain",
        float(m.mode_margin[0, j]),
        bool(m.mode_meets_criterion[0, j]),
    )


def _state_labels(plant_names: list[str], n_act: int, n: int, n_plant: int) -> list[str]:
    """Names of the closed loop's states: actuator, the flight plant's, then the loop's own
    (filters, controller, delay) by position."""
    act = ["delta", "delta_rate"][:n_act]
    own = [f"loop{i}" for i in range(n - n_plant)]
    names = [nm for nm in plant_names if nm not in ("delta", "delta_rate")]
    return act + names + own


def _carry(x: np.ndarray, old: list[str], new: list[str]) -> np.ndarray:
    """Eq. 12.7: the state carried to the next segment by name (a slosh mode that appears starts
    at rest; one that leaves is dropped)."""
    idx = {nm: i for i, nm in enumerate(old)}
    out = np.zeros(len(new))
    for i, nm in enumerate(new):
        if nm in idx:
            out[i] = x[idx[nm]]
    return out


def example_ascent_loop(vehicle=None, tanks=None, *, n_points: int = 7, **loop) -> AscentLoop:
    """An example ascent loop: :func:`flexlv.ascent.example_ascent_table` of ``vehicle`` (default
    the paper's 20 m vehicle with 12 t of propellant burnt in 150 s; another vehicle needs its
    ``tanks``), with a massless engine gimballed at the tail, no slosh and the table's reference
    area ``π (L/12)²/4``; extra keyword arguments go to :class:`AscentLoop`."""
    from flexlv.ascent import example_ascent_table

    asc = example_ascent_table(vehicle, tanks, n_points=n_points)
    L = asc.structure.length
    loop.setdefault("engine", Engine(x_gimbal=L))
    loop.setdefault("reference_area", math.pi * (L / 12.0) ** 2 / 4.0)
    return AscentLoop(asc, **loop)


#: The first-stage tanks of :func:`example_launcher_ascent` (m from the nose, kg): oxygen and
#: kerosene at a mixture ratio of 1.85 by mass, and the second stage's tank, full in this burn.
LAUNCHER_TANKS = (
    Tank("stage1_lox", 27.0, 52.0, 225_000.0),
    Tank("stage1_fuel", 53.5, 67.0, 121_500.0),
    Tank("stage2", 10.0, 24.0, 72_800.0),
)


#: The bending-filter design that passes the margin criteria along :func:`example_launcher_ascent`
#: (docs/launcher.md): the rigid bandwidth 0.46 rad/s at ζ = 0.72, a roll-off at 0.42 Hz (ζ = 0.5)
#: and a notch 0.3 Hz wide scheduled on the first bending mode (``margins("bending1")``).
LAUNCHER_CONTROLLER = BandwidthDesign(0.46, 0.72)
LAUNCHER_FILTERS = FilterChain(rolloff=Rolloff(0.42, 0.5), notch=Notch(bandwidth=0.3))


def example_launcher_ascent(n_points: int = 11, **loop) -> AscentLoop:
    """The 70 m two-stage launcher of :func:`flexlv.flight.example_launcher` along its first-stage
    burn (order-of-magnitude data, not those of one vehicle).

    ==========================  ================================================================
    structure at lift-off       that of :func:`flexlv.flight.example_launcher` (544.6 t with
                                the 9 t engine as a point mass at 69.3 m; the slosh masses are
                                part of the propellant)
    tanks                       :data:`LAUNCHER_TANKS`: stage 1 oxygen 225 t (27-52 m) and
                                kerosene 121.5 t (53.5-67 m), emptied in 150 s; stage 2 72.8 t
                                (10-24 m), full
    ascent                      :func:`flexlv.ascent.example_ascent_table`: thrust-to-weight 1.4
                                rising 10 % over the burn, gravity turn through the ISA
                                atmosphere, diameter 3.7 m; max-q of 32.5 kPa at 63 s, V = 414
                                m/s (near Mach 1.3)
    engine                      :data:`flexlv.flight.example_launcher`'s: gimbal at 68.3 m,
                                9 t with its centre of mass 1.0 m aft of the gimbal and
                                1.5e4 kg m² about it (the tail-wags-dog zero near 4.4 Hz)
    slosh                       stage 1 oxygen: 5.3 % of the liquid left, pendulum 0.9 m hinged
                                0.3 m ahead of the surface; stage 2: 4.1 %, 0.8 m; 1 % damping
    actuator                    second order, 8 Hz, ζ = 0.7, 0.35 rad/s, 0.12 rad
    sensors                     attitude and rate at 8.5 m (the stage-2 equipment bay)
    ==========================  ================================================================

    Extra keyword arguments go to :class:`AscentLoop` (``filters``, ``controller``, ``fs`` ...).
    """
    from flexlv.ascent import example_ascent_table
    from flexlv.flight.launcher import example_launcher

    lv = example_launcher()
    asc = example_ascent_table(
        lv.vehicle,
        list(LAUNCHER_TANKS),
        burn_time=150.0,
        thrust_to_weight=1.4,
        diameter=3.7,
        n_points=n_points,
        burning=["stage1_lox", "stage1_fuel"],
    )
    loop.setdefault("engine", lv.engine)
    loop.setdefault("reference_area", math.pi * 3.7**2 / 4.0)
    loop.setdefault(
        "slosh",
        (
            SloshTank("stage1_lox", 0.053, 0.9, hinge_offset=0.3, damping=0.01),
            SloshTank("stage2", 0.041, 0.8, hinge_offset=0.3, damping=0.01),
        ),
    )
    loop.setdefault("sensors", lv.sensors)
    loop.setdefault("actuator", SecondOrderActuator(8.0, 0.7, rate_limit=0.35, deflection_limit=0.12))
    return AscentLoop(asc, **loop)
