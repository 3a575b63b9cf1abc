"""The pitch loop of the flexible vehicle with the adaptive notch (paper §3, §4.3).

``flexlv.PitchLoop(vehicle, controller=..., actuator=..., sensor=..., effector=..., filters=...,
fs=...)`` couples the rigid pitch channel (Eq. 18), a sampled PD/PID controller, an actuator with
deflection and rate limits, a roll-off filter and a notch with the elastic model of the vehicle
under the thrust P0 (Eq. 11, the control force ``F0 = k·δp`` at the tail, the IMU sensing
``θT = θ − θb``, Eq. 16–17). The parts are typed frozen dataclasses (:mod:`flexlv.control.parts`).
:meth:`PitchLoop.at` freezes the loop at one thrust (:class:`OperatingPoint`): simulation, linear
analysis, open loop, margins, Bode and Nichols all run on it, in the Rust core.

Units are SI throughout: the thrust ``p0`` in N, positions in m from the nose, time in s,
frequencies in Hz. The defaults live in the core (``_core.loop_defaults()``); those that follow
the vehicle (:data:`flexlv.control.parts.FROM_VEHICLE`) are resolved from its first bending
frequency with the core's rules (``_core.loop_vehicle_defaults``).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from flexlv import _core
from flexlv._forward import forward
from flexlv.control._params import flag, integer, optional_real, real
from flexlv.control.flight_loop import FlightParts, sensor_station
from flexlv.control.margins import LoopMargins, criteria_or_default
from flexlv.control.operating_point import OperatingPoint, PlantGuard
from flexlv.control.parts import (
    FROM_VEHICLE,
    LOOP_DEFAULTS,
    Actuator,
    AdaptiveCascade,
    BandwidthDesign,
    ChannelFilters,
    Estimator,
    FilterChain,
    FixedNotch,
    FromVehicle,
    Imu,
    Notch,
    PDController,
    Rolloff,
    SecondOrderActuator,
    TailForce,
    check_part,
)
from flexlv.control.pitch import RigidPitch
from flexlv.control.response import LinearAnalysis, readonly, worst_bending
from flexlv.dynamics.modal import ElasticModel
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode, TransverseForce

__all__ = ["PitchLoop", "DEFAULT_LOOP", "SETTINGS"]

#: The default loop (chosen from the linear analysis of the paper's vehicle), read from the core.
DEFAULT_LOOP: Mapping[str, Any] = MappingProxyType(
    {
        name: getattr(LOOP_DEFAULTS, name)
        for name in (
            "fs",
            "bandwidth",
            "bandwidth_damping",
            "ki",
            "tau",
            "actuator_damping",
            "rate_limit",
            "deflection_limit",
            "rolloff_hz",
            "rolloff_damping",
            "delay_samples",
            "notch_bandwidth",
            "forgetting",
            "notch_start_factor",
            "estimator_highpass_hz",
            "estimator_band_low",
            "estimator_band_high",
            "observer_hz",
            "hold_level",
            "force_per_rad",
            "damping",
            "divergence_bound",
            "rate_substeps",
            "n_modes",
            "reference",
            "t_end",
            "max_samples",
            "max_batch",
        )
    }
)

#: The loop's settings by name (:meth:`PitchLoop.settings`, :meth:`PitchLoop.from_settings`): the
#: names the dispersions vary.
SETTINGS = (
    "n_modes",
    "damping",
    "fs",
    "kp",
    "kd",
    "ki",
    "delay_samples",
    "tau",
    "rate_limit",
    "deflection_limit",
    "rolloff_hz",
    "rolloff_damping",
    "notch_bandwidth",
    "notch_f0",
    "forgetting",
    "force_per_rad",
    "x_imu",
    "x_force",
    "divergence_bound",
)

_NOTCH_KINDS = (None, "fixed", "adaptive")
_CACHE_SIZE = 512
#: |p0| above this [N] is refused (the core's bound on the non-dimensional thrust, 1e7 EI/L², is
#: far beyond any physical vehicle; this one keeps the arithmetic finite for any EI and L).
_P0_LIMIT = 1e15
# the default parts (frozen: shared by every loop)
_ACTUATOR, _IMU, _TAIL_FORCE, _FILTERS = Actuator(), Imu(), TailForce(), FilterChain()
_VEHICLE_API = ("elastic_model", "length", "mass", "x_imu", "x_force", "critical_thrust")


def _first_bending(airframe) -> float:
    """The first bending frequency [Hz] of a flight airframe at its thrust (the notch's default
    centre with flight parts)."""
    for f, _ in airframe.modes:
        if f > 0:
            return float(f)
    raise ValueError(
        "the flight plant at this thrust has no oscillating bending mode (all diverged); allowed: "
        "a thrust below the critical thrust, or a notch centre given as notch_f0"
    )


def notch_kind(notch) -> str | None:
    """``notch`` checked: ``"adaptive"``, ``"fixed"`` or None."""
    if notch is not None and not isinstance(notch, str):
        raise TypeError(f"notch must be 'adaptive', 'fixed' or None, got {type(notch).__name__} {notch!r}")
    if notch not in _NOTCH_KINDS:
        raise ValueError(f"notch = {notch!r} is out of range; allowed: 'adaptive', 'fixed' or None")
    return notch


def notch_hz(name: str, value) -> float | None:
    """None, or a notch frequency ``name`` [Hz] checked: ``0 < value`` (below Nyquist, as the
    core checks)."""
    return optional_real(name, value, lo=0.0, open_lo=True, allowed=f"0 < {name} < fs/2 Hz")


def _damping(z, n: int) -> np.ndarray:
    a = np.asarray(z)
    if a.dtype.kind not in "iuf" or a.dtype == bool:
        raise TypeError(f"damping must be a real number or an array of them (ζ >= 0), got {z!r}")
    try:
        a = np.broadcast_to(a.astype(float), (n,))
    except ValueError:
        raise ValueError(
            f"damping needs one ratio per mode ({n}) or one for all, got shape {a.shape}"
        ) from None
    if not np.all(np.isfinite(a)) or np.any(a < 0) or np.any(a > 10):
        raise ValueError("damping ratios must satisfy 0 <= ζ <= 10")
    return readonly(a)


class PitchLoop:
    """The coupled rigid + elastic pitch loop of ``vehicle`` with an (adaptive) notch.

    Every part is checked where it is built (a wrong type is a ``TypeError``, a value out of
    range a ``ValueError``, both naming the parameter and its allowed range, the ranges being the
    core's); the loop checks their combination once, here.

    Parameters
    ----------
    vehicle : flexlv.Vehicle or None
        The vehicle; the loop reads its structure through ``vehicle.elastic_model(p0 [N], n_modes,
        damping, x_imu [m], x_force [m])`` and ``length``, ``mass``, ``x_imu``, ``x_force``,
        ``critical_thrust``. None is the paper's preset, ``flexlv.Vehicle.paper_example()``.
    controller : PDController, BandwidthDesign or None
        Explicit gains, or the PD design from the rigid closed-loop bandwidth (None:
        ``BandwidthDesign()``, the bandwidth following the vehicle's first bending mode).
    actuator : Actuator or SecondOrderActuator
        First- or second-order actuator with rate and deflection limits.
    sensor : Imu
        The attitude and rate sensor (station default: the vehicle's ``x_imu``).
    effector : TailForce
        The control force ``k·δ`` (station default: the vehicle's ``x_force``).
    filters : FilterChain or ChannelFilters
        Roll-off, the loop's notch (with the adaptive notch's estimator settings), fixed notches
        and an optional adaptive cascade (:class:`FilterChain`, the same chain on both channels),
        or one chain per channel (:class:`ChannelFilters`; docs/theory.md Eq. 6.26-6.28).
    fs : float
        Control rate [Hz] (default: from the vehicle's first bending mode, the core's rule).
    rigid : RigidPitch or None
        Eq. 18 coefficients (None: :meth:`RigidPitch.representative` of the vehicle).
    n_modes : int
        Elastic modes (8, as the paper); the vehicle's bound applies.
    damping : float or array
        Modal damping ratios ζᵢ. Damping lowers the critical thrust (destabilisation paradox):
        see :meth:`critical_thrust`.
    elastic : callable or None
        ``elastic(p0 [N]) -> ElasticModel`` replacing the vehicle's model.
    divergence_bound : float
        |θb| [rad] at which a run stops and reports divergence.
    engine : flexlv.Engine or None
        The gimballed engine (thrust along its axis, tail-wags-dog; theory §9.2-9.3). None: the
        paper's transverse force of ``effector``. An engine with mass or inertia needs a
        :class:`SecondOrderActuator` (its reaction follows the engine's angular acceleration).
    slosh : sequence of flexlv.SloshMode
        Slosh pendulums (``()``: none; theory §9.5).
    aero : flexlv.Aerodynamics or None
        The flight condition's aerodynamics (None: vacuum, or lift-off at speed 0; theory §9.4).
    sensors : sequence of flexlv.Sensor
        Attitude and rate sensors, blended per kind (at least one of each). Default: one
        attitude and one rate sensor at ``sensor.x`` if given, else at the vehicle's ``x_imu`` if
        the vehicle was given one, else just aft of its nose segment
        (:func:`flexlv.control.flight_loop.sensor_station`, theory Eq. 9.25).
    thrust : float or None
        The flight point's thrust [N], required with any flight part: its rigid pitch
        (theory Eq. 9.24) designs the gains and is the adaptive notch's onboard model.

    With any of ``engine``, ``slosh``, ``aero``, ``sensors`` given the loop's plant at a thrust is
    the flight plant (:func:`flexlv.flight.plant`'s formula, theory Eq. 9.21) behind the loop's
    actuator; ``rigid`` and ``elastic`` are then derived, not given. Without them the loop is the
    paper's.
    """

    def __init__(
        self,
        vehicle=None,
        *,
        controller: PDController | BandwidthDesign | None = None,
        actuator: Actuator | SecondOrderActuator = _ACTUATOR,
        sensor: Imu = _IMU,
        effector: TailForce = _TAIL_FORCE,
        filters: FilterChain | ChannelFilters = _FILTERS,
        fs: float | FromVehicle = FROM_VEHICLE,
        rigid: RigidPitch | None = None,
        n_modes: int = LOOP_DEFAULTS.n_modes,
        damping=LOOP_DEFAULTS.damping,
        elastic: Callable[[float], ElasticModel] | None = None,
        divergence_bound: float = LOOP_DEFAULTS.divergence_bound,
        engine: Engine | None = None,
        slosh: Sequence[SloshMode] = (),
        aero: Aerodynamics | None = None,
        sensors: Sequence[Sensor] | FromVehicle = FROM_VEHICLE,
        thrust: float | None = None,
    ):
        self._args = dict(
            engine=engine,
            slosh=slosh,
            aero=aero,
            sensors=sensors,
            thrust=thrust,
            vehicle=vehicle,
            controller=controller,
            actuator=actuator,
            sensor=sensor,
            effector=effector,
            filters=filters,
            fs=fs,
            rigid=rigid,
            n_modes=n_modes,
            damping=damping,
            elastic=elastic,
            divergence_bound=divergence_bound,
        )
        if elastic is not None and not callable(elastic):
            raise TypeError(
                f"elastic must be a callable p0 [N] -> ElasticModel, got {type(elastic).__name__}"
            )
        if vehicle is not None and not all(hasattr(vehicle, a) for a in _VEHICLE_API):
            raise TypeError(
                f"vehicle must be a flexlv.Vehicle (or an object with {', '.join(_VEHICLE_API)}), "
                f"or None for the paper's preset; got {type(vehicle).__name__} {vehicle!r}"
            )
        if vehicle is None and elastic is None:
            from flexlv.dynamics.vehicle import Vehicle

            vehicle = Vehicle.paper_example()
        self.vehicle = vehicle
        self._elastic = elastic
        check_part("controller", controller, (PDController, BandwidthDesign), allow_none=True)
        self.actuator = check_part("actuator", actuator, (Actuator, SecondOrderActuator))
        check_part("sensor", sensor, (Imu,))
        check_part("effector", effector, (TailForce,))
        check_part("filters", filters, (FilterChain, ChannelFilters))
        self.n_modes = integer("n_modes", n_modes, 1, _core.MAX_MODES)
        self.damping = _damping(damping, self.n_modes)
        self.divergence_bound = real(
            "divergence_bound",
            divergence_bound,
            lo=0.0,
            open_lo=True,
            allowed="0 < divergence_bound < inf rad",
        )
        # stations: the vehicle's unless given
        x_imu: float | FromVehicle | None = sensor.x
        x_force: float | FromVehicle | None = effector.x
        if vehicle is not None:
            x_imu = vehicle.x_imu if x_imu is FROM_VEHICLE else x_imu
            x_force = vehicle.x_force if x_force is FROM_VEHICLE else x_force
        else:
            x_imu = None if x_imu is FROM_VEHICLE else x_imu
            x_force = None if x_force is FROM_VEHICLE else x_force
        flying = engine is not None or aero is not None or sensors is not FROM_VEHICLE
        if not flying and not (isinstance(slosh, (tuple, list)) and len(slosh) == 0):
            flying = True
        self.flight: FlightParts | None = None
        if flying:
            from flexlv.dynamics.vehicle import Vehicle

            if not isinstance(vehicle, Vehicle):
                raise TypeError(
                    "the flight parts (engine, slosh, aero, sensors) need a flexlv.Vehicle, got "
                    f"{type(vehicle).__name__}"
                )
            if elastic is not None or rigid is not None:
                raise ValueError(
                    "with flight parts the elastic and rigid models are the flight plant's; "
                    "allowed: elastic=None and rigid=None"
                )
            if thrust is None:
                raise ValueError(
                    "thrust (N) is required with flight parts: the flight point whose rigid pitch "
                    "designs the gains; allowed: 0 < thrust <= 1e10 N"
                )
            design_thrust = real(
                "thrust", thrust, lo=0.0, hi=1e10, open_lo=True, allowed="0 < thrust <= 1e10 N"
            )
            if sensor.x is FROM_VEHICLE:
                x_imu = sensor_station(vehicle)
            if sensors is FROM_VEHICLE:
                sensors = [Sensor("attitude", x_imu), Sensor("rate", x_imu)]  # type: ignore[arg-type]
            tf = None if engine is not None else TransverseForce(x_force, effector.force_per_rad)  # type: ignore[arg-type]
            self.flight = FlightParts.build(engine, tf, slosh, aero, sensors, design_thrust)
        elif thrust is not None:
            raise ValueError(
                "thrust sets the flight point of the flight parts; allowed: thrust=None without "
                "engine, slosh, aero and sensors"
            )
        self.sensor = Imu(x=FROM_VEHICLE if x_imu is None else x_imu)
        self.effector = TailForce(effector.force_per_rad, FROM_VEHICLE if x_force is None else x_force)
        self._cache: OrderedDict = OrderedDict()
        # the structure validates n_modes, damping and the positions (in m); its first bending
        # frequency sets the defaults that follow the vehicle
        em0 = self.elastic_model(0.0)
        ev = em0.eigenvalues()
        self.first_mode_hz = float(abs(ev[0]) / (2 * np.pi))
        vd = _core.loop_vehicle_defaults(self.first_mode_hz)
        self.fs = vd.fs if fs is FROM_VEHICLE else real("fs", fs, lo=1.0, hi=1e6, allowed="1 <= fs <= 1e6 Hz")
        # the rigid model
        if self.flight is not None:
            rigid = self.flight.rigid(vehicle)
        elif rigid is None:
            if vehicle is not None:
                rigid = RigidPitch.representative(
                    vehicle.mass / vehicle.length,
                    vehicle.length,
                    control_force_per_rad=self.effector.force_per_rad,
                )
            else:
                rigid = RigidPitch.representative(control_force_per_rad=self.effector.force_per_rad)
        elif not isinstance(rigid, RigidPitch):
            raise TypeError(f"rigid must be a RigidPitch, got {type(rigid).__name__}")
        self.rigid = rigid
        # the controller
        design = BandwidthDesign() if controller is None else controller
        if isinstance(design, BandwidthDesign):
            bw = float(vd.bandwidth if isinstance(design.bandwidth, FromVehicle) else design.bandwidth)
            self.bandwidth: float | None = bw
            self.bandwidth_damping: float | None = design.damping
            try:
                kp, kd = _core.pd_gains(list(rigid.a), list(rigid.b), bw, design.damping)
                self.controller = PDController(kp, kd, design.ki, design.delay_samples)
                self._check_gains()
            except ValueError as exc:
                raise ValueError(
                    f"{exc} — derived from the bandwidth design (bandwidth = {bw:g} rad/s, damping = "
                    f"{design.damping:g}, force_per_rad = {self.effector.force_per_rad:g} N/rad setting "
                    f"b1 = {rigid.b1:g} /s² of the rigid model); pass a PDController or change them"
                ) from None
        else:
            self.bandwidth = self.bandwidth_damping = None
            self.controller = design
        # the filters, with the defaults that follow the vehicle
        self._per_channel = (
            isinstance(filters, ChannelFilters) or bool(filters.notches) or filters.notch is None
        )
        channels = filters if isinstance(filters, ChannelFilters) else ChannelFilters(filters, filters)
        resolved = (self._resolve_chain(channels.attitude, vd), self._resolve_chain(channels.rate, vd))
        #: the filters of each channel, every default resolved
        self.channel_filters = ChannelFilters(*resolved)
        shared = self.channel_filters.shared
        #: the chain whose notch and cascade the loop uses (the attitude chain unless it has no notch)
        self.filters = FilterChain(
            rolloff=shared.rolloff,
            notch=shared.notch if shared.notch is not None else self._resolve_chain(FilterChain(), vd).notch,
            notches=shared.notches,
            adaptive=shared.adaptive,
        )
        # ranges: the core validates the whole configuration once, naming the parameter
        self._config(None, None)
        probe = self.notch_f0 if self.notch_f0 is not None else self.fs / 4
        self._config("adaptive", probe)

    def _resolve_chain(self, chain: FilterChain, vd) -> FilterChain:
        """``chain`` with every :data:`FROM_VEHICLE` default resolved (docs/theory.md §6.7)."""

        def estimator(est: Estimator) -> Estimator:
            return Estimator(
                band_low=vd.estimator_band_low if est.band_low is FROM_VEHICLE else est.band_low,
                band_high=vd.estimator_band_high if est.band_high is FROM_VEHICLE else est.band_high,
                highpass=vd.estimator_highpass_hz if est.highpass is FROM_VEHICLE else est.highpass,
                observer=est.observer,
                hold_level=est.hold_level,
            )

        def forgetting(value, est: Estimator) -> float:
            if value is FROM_VEHICLE:
                return _core.loop_default_forgetting(float(est.band_low), self.fs)  # type: ignore[arg-type]
            return value

        width = vd.notch_bandwidth
        notch = None
        if chain.notch is not None:
            n = chain.notch
            est = estimator(n.estimator)
            notch = Notch(
                width if n.bandwidth is FROM_VEHICLE else n.bandwidth,
                n.f0,
                forgetting(n.forgetting, est),
                n.start_factor,
                est,
            )
        ro = chain.rolloff
        if ro is not None and ro.frequency is FROM_VEHICLE:
            ro = Rolloff(vd.rolloff_hz, ro.damping)
        notches = tuple(
            FixedNotch(f.f0, width if f.bandwidth is FROM_VEHICLE else f.bandwidth) for f in chain.notches
        )
        cascade = chain.adaptive
        if cascade is not None:
            est = estimator(cascade.estimator)
            cascade = AdaptiveCascade(
                cascade.f0,
                width if cascade.bandwidth is FROM_VEHICLE else cascade.bandwidth,
                cascade.min_separation,
                forgetting(cascade.forgetting, est),
                est,
            )
        return FilterChain(rolloff=ro, notch=notch, notches=notches, adaptive=cascade)

    # ------------------------------------------------------------ flat settings
    kp: float = forward("controller.kp", "The controller's proportional gain.")
    kd: float = forward("controller.kd", "The controller's rate gain.")
    ki: float = forward("controller.ki", "The controller's integral gain.")
    delay_samples: int = forward("controller.delay_samples", "The controller's delay in samples (0 or 1).")

    @property
    def tau(self) -> float | None:
        """The first-order actuator's time constant [s] (None for a second-order actuator)."""
        return self.actuator.tau if isinstance(self.actuator, Actuator) else None

    rate_limit: float = forward("actuator.rate_limit", "The actuator's rate limit [rad/s].")
    deflection_limit: float = forward("actuator.deflection_limit", "The actuator's deflection limit [rad].")

    @property
    def rolloff_hz(self) -> float | None:
        return None if self.filters.rolloff is None else float(self.filters.rolloff.frequency)  # type: ignore[arg-type]

    @property
    def rolloff_damping(self) -> float:
        r = self.filters.rolloff
        return LOOP_DEFAULTS.rolloff_damping if r is None else r.damping

    @property
    def per_channel(self) -> bool:
        """Whether the channels run chains of their own (fixed notches or a
        :class:`ChannelFilters`), beyond the roll-off and notch shared by both."""
        return self._per_channel

    @property
    def notch_settings(self) -> Notch:
        """The loop's :class:`Notch` (every default resolved), shared by the channels that take
        it."""
        n = self.filters.notch
        assert n is not None  # the loop's chain always holds its notch's settings
        return n

    @property
    def notch_bandwidth(self) -> float:
        return float(self.notch_settings.bandwidth)  # type: ignore[arg-type]

    @property
    def notch_f0(self) -> float | None:
        f0 = self.notch_settings.f0
        return None if f0 is FROM_VEHICLE else float(f0)  # type: ignore[arg-type]

    @property
    def forgetting(self) -> float:
        return float(self.notch_settings.forgetting)  # type: ignore[arg-type]

    force_per_rad: float = forward("effector.force_per_rad", "The effector's force per radian [N/rad].")

    @property
    def x_imu(self) -> float | None:
        x = self.sensor.x
        return None if x is FROM_VEHICLE else float(x)  # type: ignore[arg-type]

    @property
    def x_force(self) -> float | None:
        x = self.effector.x
        return None if x is FROM_VEHICLE else float(x)  # type: ignore[arg-type]

    def settings(self) -> dict[str, Any]:
        """The loop's settings by name (:data:`SETTINGS`, the names the dispersions vary), with
        the rigid model as ``rigid``: ``PitchLoop.from_settings(vehicle, **loop.settings())``
        rebuilds the loop."""
        out: dict[str, Any] = {name: getattr(self, name) for name in SETTINGS}
        out["damping"] = self.damping.tolist()
        out["rigid"] = self.rigid
        if isinstance(self.actuator, SecondOrderActuator):
            out["actuator_frequency"] = self.actuator.frequency
            out["actuator_damping"] = self.actuator.damping
        return out

    @classmethod
    def from_settings(cls, vehicle=None, **settings) -> PitchLoop:
        """The loop from its settings by name (:data:`SETTINGS`, plus ``rigid``, ``bandwidth``,
        ``bandwidth_damping``, ``actuator_frequency``, ``actuator_damping``, ``elastic``); a name
        left out takes its default."""
        allowed = set(SETTINGS) | {
            "rigid",
            "bandwidth",
            "bandwidth_damping",
            "actuator_frequency",
            "actuator_damping",
            "elastic",
        }
        for name in settings:
            if name not in allowed:
                raise TypeError(
                    f"from_settings got an unexpected setting {name!r}; allowed: {sorted(allowed)}"
                )
        s = dict(settings)
        d = DEFAULT_LOOP

        def get(name, default):
            v = s.get(name)
            return default if v is None else v

        ki, delay = get("ki", d["ki"]), get("delay_samples", d["delay_samples"])
        if s.get("kp") is not None or s.get("kd") is not None:
            if s.get("kp") is None or s.get("kd") is None:
                raise TypeError("from_settings: kp and kd go together (or neither, for the bandwidth design)")
            controller: PDController | BandwidthDesign = PDController(s["kp"], s["kd"], ki, delay)
        else:
            controller = BandwidthDesign(
                get("bandwidth", FROM_VEHICLE), get("bandwidth_damping", d["bandwidth_damping"]), ki, delay
            )
        limits = dict(
            rate_limit=get("rate_limit", d["rate_limit"]),
            deflection_limit=get("deflection_limit", d["deflection_limit"]),
        )
        actuator: Actuator | SecondOrderActuator
        if s.get("actuator_frequency") is not None:
            actuator = SecondOrderActuator(
                s["actuator_frequency"], get("actuator_damping", d["actuator_damping"]), **limits
            )
        else:
            actuator = Actuator(get("tau", d["tau"]), **limits)
        rolloff = (
            None
            if "rolloff_hz" in s and s["rolloff_hz"] is None
            else Rolloff(get("rolloff_hz", FROM_VEHICLE), get("rolloff_damping", d["rolloff_damping"]))
        )
        notch = Notch(
            bandwidth=get("notch_bandwidth", FROM_VEHICLE),
            f0=get("notch_f0", FROM_VEHICLE),
            forgetting=get("forgetting", FROM_VEHICLE),
        )
        return cls(
            vehicle,
            controller=controller,
            actuator=actuator,
            sensor=Imu(get("x_imu", FROM_VEHICLE)),
            effector=TailForce(get("force_per_rad", d["force_per_rad"]), get("x_force", FROM_VEHICLE)),
            filters=FilterChain(rolloff=rolloff, notch=notch),
            fs=get("fs", FROM_VEHICLE),
            rigid=s.get("rigid"),
            n_modes=get("n_modes", d["n_modes"]),
            damping=get("damping", d["damping"]),
            elastic=s.get("elastic"),
            divergence_bound=get("divergence_bound", d["divergence_bound"]),
        )

    def __getstate__(self):
        return self._args

    def __setstate__(self, state):
        self.__init__(**state)

    def _check_gains(self) -> None:
        """The core's range of the (derived) gains."""
        _core.LoopConfig(
            fs=1000.0,
            a=list(self.rigid.a),
            b=list(self.rigid.b),
            tau=0.01,
            rate_limit=1.0,
            deflection_limit=1.0,
            kp=self.kp,
            kd=self.kd,
            ki=0.0,
            force_per_rad=0.0,
            rolloff_hz=None,
        )

    # ----------------------------------------------------------------- models
    def _p0(self, p0, name: str = "p0") -> float:
        return real(name, p0, lo=-_P0_LIMIT, hi=_P0_LIMIT, allowed=f"finite thrust, |{name}| <= 1e15 N")

    def elastic_model(self, p0: float) -> ElasticModel:
        """The modal elastic model (SI) under the thrust ``p0`` [N] (cached)."""
        p0 = self._p0(p0)
        key = ("elastic", p0)
        if key not in self._cache:
            if self._elastic is not None:
                em = self._elastic(p0)
                if not isinstance(em, ElasticModel):
                    raise TypeError(f"elastic(p0) must return an ElasticModel, got {type(em).__name__}")
            else:
                em = self.vehicle.elastic_model(
                    p0, n_modes=self.n_modes, damping=self.damping, x_imu=self.x_imu, x_force=self.x_force
                )
            self._remember(key, em)
        return self._cache[key]

    def _remember(self, key, value) -> None:
        self._cache[key] = value
        while len(self._cache) > _CACHE_SIZE:
            self._cache.popitem(last=False)

    def p0_from_bar(self, p0_bar: float) -> float:
        """The thrust in N for a non-dimensional ``p0_bar = P0·L²/EI`` (the vehicle's scale)."""
        if self.vehicle is None:
            raise ValueError("p0_bar needs a vehicle (its EI/L² scale); this loop has a user elastic model")
        return float(self.vehicle.p0_newtons(p0_bar))

    def min_frequency(self) -> float:
        """Half the lowest bending frequency at P0 = 0, Hz: the default boundary between the rigid
        and the bending modes of the closed loop (with slosh modes: raised above them,
        :meth:`FlightParts.min_frequency`)."""
        if self.flight is not None:
            return self.flight.min_frequency(self.vehicle, self.first_mode_hz)
        return 0.5 * self.first_mode_hz

    def airframe(self, p0: float, elastic: bool = True) -> _core.Airframe:
        """The loop's airframe at the thrust ``p0`` [N]: the continuous plant from the effector
        angle to the sensed attitude and rate (``elastic=False``: the rigid airframe). With
        flight parts the flight plant (theory Eq. 9.21), else the paper's (Eq. 6.21)."""
        if self.flight is not None:
            with PlantGuard("p0", p0):
                return self.flight.airframe(self.vehicle, p0, self.n_modes, self.damping, elastic)
        em = self.elastic_model(p0) if elastic else None
        return _core.Airframe.paper(
            list(self.rigid.a), list(self.rigid.b), self.force_per_rad, em.args() if em is not None else None
        )

    def at(
        self,
        thrust: float,
        notch: str | None = None,
        *,
        notch_frequency: float | None = None,
        notch_start: float | None = None,
        elastic: bool = True,
    ) -> OperatingPoint:
        """The loop frozen at ``thrust`` [N] (cached): elastic model, airframe, notch centre and
        core configuration in one object that :meth:`OperatingPoint.simulate`,
        :meth:`~OperatingPoint.eigenvalues`, :meth:`~OperatingPoint.open_loop`,
        :meth:`~OperatingPoint.margins`, :meth:`~OperatingPoint.bode` and
        :meth:`~OperatingPoint.nichols` share.

        ``notch``: None, ``"fixed"`` or ``"adaptive"``. ``notch_frequency`` [Hz]: the centre of
        the linear analysis (default: the notch's ``f0`` if set, else the dominant bending
        frequency, where the adaptive notch converges). ``notch_start`` [Hz]: the adaptive
        notch's initial centre in a run (default: ``f0`` if set, else ``start_factor`` × the
        dominant bending frequency; the fixed notch sits at the centre). ``elastic=False``: the
        rigid loop.
        """
        return self._at(thrust, notch, notch_frequency, notch_start, elastic, "notch_start")

    def _at(self, thrust, notch, notch_frequency, notch_start, elastic, start_name: str) -> OperatingPoint:
        """:meth:`at`, an error in the notch's start naming ``start_name`` (the caller's own
        parameter: ``notch_start``, or ``notch_f0`` for :meth:`simulate`)."""
        p0 = self._p0(thrust, "thrust")
        notch = notch_kind(notch)
        elastic = flag("elastic", elastic)
        notch_frequency = notch_hz("notch_frequency", notch_frequency)
        notch_start = notch_hz(start_name, notch_start)
        key = ("point", p0, notch, notch_frequency, notch_start, elastic)
        if key in self._cache:
            return self._cache[key]
        em = self.elastic_model(p0) if elastic else None
        af = self.airframe(p0, elastic)
        centre = start = None
        plain = self._config(None, None)
        cascade = self.filters.adaptive if notch == "adaptive" else None
        if cascade is not None:
            # the cascade starts at its own centres; the analysis freezes them there (the first
            # at notch_frequency if given)
            if notch_start is not None:
                raise ValueError(
                    f"{start_name}: the adaptive cascade starts at its own centres "
                    f"(AdaptiveCascade.f0 = {list(cascade.f0)} Hz); allowed: {start_name}=None"
                )
            centre = notch_frequency if notch_frequency is not None else cascade.f0[0]
            start = cascade.f0[0]
        elif notch is not None:
            target = None
            if notch_frequency is None or notch_start is None:
                if self.notch_f0 is not None:
                    target = self.notch_f0
                elif self.flight is not None:
                    target = _first_bending(af)
                else:
                    with PlantGuard("p0", p0):
                        target = _core.loop_notch_target(plain, af, self.min_frequency())
            centre = notch_frequency if notch_frequency is not None else target
            if notch_start is not None:
                start = notch_start
            elif self.notch_f0 is not None:
                start = self.notch_f0
            else:
                factor = self.notch_settings.start_factor if notch == "adaptive" else 1.0
                start = min(target * factor, 0.45 * self.fs)  # type: ignore[operator]
        cfg = self._config(notch, start, "notch_f0" if notch_start is None else start_name)
        if centre is not None and cascade is None:
            self._config(notch, centre, "notch_frequency")  # the centre's range, under its name
        point = OperatingPoint(
            thrust=p0,
            notch=notch,
            notch_frequency=centre,
            notch_start=start,
            elastic=em,
            airframe=af,
            config=cfg,
            fs=self.fs,
            min_frequency=self.min_frequency(),
            deflection_limit=self.deflection_limit,
            rate_limit=self.rate_limit,
            plain_config=plain,
        )
        self._remember(key, point)
        return point

    def dominant_bending(self, p0: float) -> tuple[float, float]:
        """``(growth rate [1/s], frequency [Hz])`` of the least stable bending mode of the loop
        without notch at ``p0`` [N]: the mode the loop drives, which dominates the estimator's
        input and on which the adaptive notch settles."""
        return self.at(self._p0(p0)).dominant_bending()

    def bending_frequency(self, p0: float) -> float:
        """Frequency [Hz] of the dominant bending mode at ``p0`` [N] (see :meth:`dominant_bending`)."""
        return self.dominant_bending(p0)[1]

    def structural_growth(self, p0: float) -> float:
        """Largest growth rate [1/s] of the open-loop elastic poles at ``p0`` [N]."""
        return float(np.max(self.elastic_model(p0).eigenvalues().real))

    def critical_thrust(self, p0_max: float | None = None) -> float:
        """The (damped) critical thrust of the elastic model, N: the smallest P0 where an open-loop
        elastic pole crosses into the right half plane (inf: none up to the searched range).

        For a vehicle, ``vehicle.critical_thrust`` with every mode monitored and the loop's
        damping. For a user ``elastic`` model: a scan of 400 steps up to ``p0_max`` [N]
        (required) and bisection to 1e-9 relative.
        """
        if p0_max is not None:
            p0_max = real(
                "p0_max", p0_max, lo=0.0, hi=_P0_LIMIT, open_lo=True, allowed="0 < p0_max <= 1e15 N"
            )
        if self._elastic is None:
            zeta = None if not np.any(self.damping > 0) else self.damping
            crit = self.vehicle.critical_thrust(
                n_modes=self.n_modes, n_monitor=self.n_modes, damping=zeta, p0_max=p0_max
            )
            return float(crit.thrust)
        if p0_max is None:
            raise ValueError("p0_max (N, > 0) is required for the critical thrust of a user elastic model")
        user = self._elastic

        def growth(p):
            return float(np.max(user(p).eigenvalues().real))

        grid = np.linspace(0.0, p0_max, 401)
        for lo, hi in zip(grid[:-1], grid[1:]):
            if growth(hi) > 0:
                for _ in range(200):
                    if hi - lo <= 1e-9 * hi:
                        break
                    mid = 0.5 * (lo + hi)
                    lo, hi = (lo, mid) if growth(mid) > 0 else (mid, hi)
                return 0.5 * (lo + hi)
        return math.inf

    def _config(self, notch: str | None, notch_f0: float | None, f0_name: str = "notch_f0"):
        """The typed configuration handed to the core (validated there); a bad notch centre is
        reported under ``f0_name``, the caller's name for it."""
        kw: dict[str, Any] = dict(
            fs=self.fs,
            a=list(self.rigid.a),
            b=list(self.rigid.b),
            kp=self.kp,
            kd=self.kd,
            ki=self.ki,
            force_per_rad=self.force_per_rad,
            rolloff_hz=self.rolloff_hz,
            rolloff_damping=self.rolloff_damping,
            delay_samples=self.delay_samples,
            divergence_bound=self.divergence_bound,
            **self.actuator.core_fields(),
        )
        if self._per_channel:
            kw.update(rolloff_hz=None, **self._chains())
        cascade = self.filters.adaptive if notch == "adaptive" else None
        if cascade is not None:
            est = cascade.estimator
            kw.update(
                notch="adaptive",
                notch_sections=list(cascade.f0),
                min_separation=cascade.min_separation,
                notch_bandwidth=cascade.bandwidth,
                forgetting=cascade.forgetting,
                f_min=min(est.band_low, *cascade.f0),  # type: ignore[type-var]
                f_max=max(min(est.band_high, 0.45 * self.fs), *cascade.f0),  # type: ignore[type-var]
                estimator_highpass_hz=est.highpass,
                observer_hz=est.observer,
                hold_level=est.hold_level,
            )
        elif notch is not None:
            f0 = float(notch_f0)  # type: ignore[arg-type]
            est = self.notch_settings.estimator
            kw.update(
                notch=notch,
                notch_f0=f0,
                notch_bandwidth=self.notch_bandwidth,
                forgetting=self.forgetting,
                f_min=min(est.band_low, f0),  # type: ignore[type-var]
                f_max=max(min(est.band_high, 0.45 * self.fs), f0),  # type: ignore[type-var]
                estimator_highpass_hz=est.highpass,
                observer_hz=est.observer,
                hold_level=est.hold_level,
            )
        try:
            return _core.LoopConfig(**kw)
        except ValueError as exc:
            msg = str(exc)
            if notch is not None and msg.startswith(("f0 ", "invalid f0", "bandwidth ")):
                name = f0_name if msg.startswith(("f0", "invalid f0")) else "notch_bandwidth"
                raise ValueError(f"{name}: {msg}") from None
            if notch is not None and msg.startswith("forgetting ") and "f0" in msg:
                # the forgetting range follows the notch centre (one period of f0 of memory)
                raise ValueError(f"{f0_name} = {f0:.6g} Hz: {msg}") from None
            raise

    def _chains(self) -> dict[str, Any]:
        """The core's chains of the two channels (docs/theory.md Eq. 6.26)."""

        def one(chain: FilterChain):
            ro = chain.rolloff
            return _core.ChannelChain(
                rolloff_hz=None if ro is None else float(ro.frequency),  # type: ignore[arg-type]
                rolloff_damping=LOOP_DEFAULTS.rolloff_damping if ro is None else ro.damping,
                notches=[(n.f0, float(n.bandwidth)) for n in chain.notches],  # type: ignore[arg-type]
                notch=chain.notch is not None,
            )

        ch = self.channel_filters
        return dict(attitude_chain=one(ch.attitude), rate_chain=one(ch.rate))

    def config(self, notch: str | None = None, notch_f0: float | None = None):
        """The typed core configuration (``flexlv._core.LoopConfig``) with the given notch."""
        notch = notch_kind(notch)
        if notch is not None and notch_f0 is None:
            raise ValueError("a notch needs notch_f0 (Hz, 0 < notch_f0 < fs/2)")
        f0 = None if notch is None else real("notch_f0", notch_f0, allowed="0 < notch_f0 < fs/2 Hz")
        return self._config(notch, f0)

    # ------------------------------------------------------------- simulation
    def simulate(
        self,
        p0: float,
        t_end: float = LOOP_DEFAULTS.t_end,
        notch: str | None = "adaptive",
        *,
        reference=LOOP_DEFAULTS.reference,
        initial=None,
        notch_f0: float | None = None,
        elastic: bool = True,
    ):
        """Simulate the loop under the thrust ``p0`` [N] for ``t_end`` seconds.

        ``notch``: ``"adaptive"`` (FRLS-tuned, starting at ``notch_f0``), ``"fixed"`` (at
        ``notch_f0``, default the dominant bending frequency) or ``None``.
        ``reference``: pitch command θref [rad] — a number (a step at t = 0), a callable of t or
        an array with one value per sample (default: a 0.2° step, inside the actuator limits).
        ``initial``: ``(theta, rate, eta, eta_dot)`` at t = 0 (default: at rest); with flight parts
        the airframe state ``[q, q_dot]`` (theory Eq. 9.21).
        ``elastic=False`` runs the rigid loop only. At most ``DEFAULT_LOOP["max_samples"]``
        samples (``t_end·fs``).
        """
        p0 = self._p0(p0)
        t_end = real("t_end", t_end, allowed="0 < t_end s")
        n = _core.loop_sample_count(t_end, self.fs)
        notch = notch_kind(notch)
        elastic = flag("elastic", elastic)
        if notch_f0 is not None:
            notch_f0 = real("notch_f0", notch_f0, allowed="0 < notch_f0 < fs/2 Hz")
        point = self._at(p0, notch, notch_f0 if notch == "fixed" else None, notch_f0, elastic, "notch_f0")
        ref = self._reference(reference, n)
        init = None
        if initial is not None and self.flight is not None:
            init = self._initial_state(initial, point.airframe.n_states)
        elif initial is not None:
            init = self._initial(initial, (point.airframe.n_states - 3) // 2)
        return point.simulate(t_end, ref, init)

    @staticmethod
    def _initial_state(initial, n: int) -> np.ndarray:
        """The flight airframe's state at t = 0, ``[q, q̇]`` (theory Eq. 9.21)."""
        try:
            a = np.asarray(initial)
        except ValueError:
            raise ValueError(
                f"initial needs one value per airframe state ({n}), got a ragged sequence"
            ) from None
        if a.dtype.kind not in "iuf" or a.dtype == bool:
            raise TypeError(f"initial must be real numbers (the airframe state [q, q_dot]), got {initial!r}")
        if a.shape != (n,):
            raise ValueError(f"initial needs one value per airframe state ({n}), got shape {a.shape}")
        if not np.all(np.abs(a) <= 1e6):
            raise ValueError("initial must be finite, |value| <= 1e6")
        return np.ascontiguousarray(a.astype(float))

    @staticmethod
    def _initial(initial, nm: int) -> np.ndarray:
        if not (isinstance(initial, (tuple, list)) and len(initial) == 4):
            raise TypeError("initial must be a tuple (theta, rate, eta, eta_dot)")
        th, q, eta, eta_dot = initial
        vec = []
        for name, v in (("initial eta", eta), ("initial eta_dot", eta_dot)):
            try:
                a = np.asarray(v)
            except ValueError:
                raise ValueError(f"{name} needs one value per mode ({nm}), got a ragged sequence") from None
            if a.dtype.kind not in "iuf":
                raise TypeError(f"{name} must be real numbers, got {v!r}")
            try:
                a = np.broadcast_to(a.astype(float), (nm,))
            except ValueError:
                raise ValueError(f"{name} needs one value per mode ({nm}), got shape {a.shape}") from None
            if not np.all(np.abs(a) <= 1e6):
                raise ValueError(f"{name} must be finite, |value| <= 1e6")
            vec.append(a)
        theta = real("initial theta", th, lo=-1e6, hi=1e6, allowed="|theta| <= 1e6 rad")
        rate = real("initial rate", q, lo=-1e6, hi=1e6, allowed="|rate| <= 1e6 rad/s")
        # the paper's airframe state [θ, q, x3, η…, η̇…]
        return np.ascontiguousarray(np.concatenate([[theta, rate, 0.0], vec[0], vec[1]]))

    def _reference(self, reference, n: int) -> np.ndarray:
        t = np.arange(n) / self.fs
        try:
            scalar = np.ndim(reference) == 0
        except ValueError:
            raise ValueError(
                f"reference must be one real number per sample ({n}), got a ragged sequence"
            ) from None
        if callable(reference):
            ref = np.asarray([reference(ti) for ti in t])
            if ref.dtype.kind not in "iuf" or ref.shape != (n,):
                raise TypeError("reference(t) must return one real number per sample")
            ref = ref.astype(float)
        elif scalar:
            ref = np.full(n, real("reference", reference, allowed="finite, rad"))
        else:
            try:
                ref = np.asarray(reference)
            except ValueError:
                raise ValueError(
                    f"reference must be one real number per sample ({n}), got a ragged sequence"
                ) from None
            if ref.dtype.kind not in "iuf":
                raise TypeError(f"reference must be real numbers (rad), got dtype {ref.dtype}")
            ref = ref.astype(float)
            if ref.shape != (n,):
                raise ValueError(f"reference must have one value per sample ({n}), got shape {ref.shape}")
        if not np.all(np.isfinite(ref)):
            raise ValueError("reference must be finite (rad)")
        return np.ascontiguousarray(ref)

    # -------------------------------------------------------- linear analysis
    def analyse(self, p0: float, notch: str | None = None, notch_frequency: float | None = None):
        """Closed-loop eigen-analysis at the thrust ``p0`` [N]; the notch (adaptive: frozen) sits
        at ``notch_frequency`` [Hz] (default: the dominant bending frequency):
        ``self.at(p0, notch, notch_frequency=...).eigenvalues()``."""
        return self.at(self._p0(p0), notch, notch_frequency=notch_frequency).eigenvalues()

    def linear_analysis(
        self, p0s, notch: str | None = None, min_frequency: float | None = None
    ) -> LinearAnalysis:
        """Closed-loop eigenvalues versus the thrusts ``p0s`` [N] (sampling, actuator, filters and
        notch included).

        With ``notch="adaptive"`` or ``"fixed"`` the notch sits at the dominant bending frequency
        of each P0 (where the adaptive notch converges). ``stable`` counts every eigenvalue; the
        worst bending mode is the least stable eigenvalue of natural frequency ≥ ``min_frequency``
        Hz (default :meth:`min_frequency`).
        """
        p0s = self._p0_array(p0s)
        notch = notch_kind(notch)
        mf = (
            self.min_frequency()
            if min_frequency is None
            else real(
                "min_frequency",
                min_frequency,
                lo=0.0,
                hi=self.fs / 2,
                allowed="0 <= min_frequency <= fs/2 Hz",
            )
        )
        eig, st, rho, wg, wf, nf, sg = [], [], [], [], [], [], []
        for p in p0s:
            point = self.at(p, notch)
            e = point.eigenvalues()
            eig.append(e.z)
            st.append(e.stable)
            rho.append(float(np.max(np.abs(e.z))))
            g, fr = worst_bending(e, mf)
            if not math.isfinite(g):
                raise ValueError(
                    f"min_frequency = {mf:g} Hz: no closed-loop eigenvalue at p0 = {p:.6g} N has a natural "
                    f"frequency at or above it; allowed: 0 <= min_frequency below the bending modes"
                )
            wg.append(g)
            wf.append(fr)
            nf.append(math.nan if point.notch_frequency is None else point.notch_frequency)
            sg.append(self.structural_growth(p))
        return LinearAnalysis(
            p0=readonly(p0s),
            z=tuple(eig),
            fs=self.fs,
            stable=readonly(np.array(st, dtype=bool)),
            spectral_radius=readonly(np.array(rho)),
            growth_rate=readonly(np.array(wg)),
            frequency=readonly(np.array(wf)),
            notch=notch,
            notch_frequency=None if notch is None else readonly(np.array(nf)),
            structural_growth_rate=readonly(np.array(sg)),
            min_frequency=mf,
        )

    def _p0_array(self, p0s, name: str = "p0s") -> np.ndarray:
        try:
            a = np.atleast_1d(np.asarray(p0s))
        except ValueError:
            raise ValueError(f"{name} must be a 1-d array of thrusts in N, got a ragged sequence") from None
        if a.dtype.kind not in "iuf":
            raise TypeError(f"{name} must be real thrusts in N, got dtype {a.dtype}")
        a = a.astype(float)
        if a.ndim != 1 or a.size == 0:
            raise ValueError(f"{name} must be a non-empty 1-d array of thrusts in N, got shape {a.shape}")
        if a.size > DEFAULT_LOOP["max_batch"]:
            raise ValueError(
                f"{name} has {a.size} values; allowed: at most {DEFAULT_LOOP['max_batch']} per call"
            )
        if not np.all(np.isfinite(a)) or np.max(np.abs(a)) > _P0_LIMIT:
            raise ValueError(f"{name} must be finite thrusts with |p0| <= 1e15 N")
        return a

    # ------------------------------------------------------ frequency domain
    def open_loop(self, p0: float, notch: str | None = None, notch_frequency: float | None = None):
        """The discrete open loop at the thrust ``p0`` [N] as a ``control.StateSpace``
        (:meth:`OperatingPoint.open_loop` of ``self.at(p0, notch, notch_frequency=...)``)."""
        return self.at(self._p0(p0), notch, notch_frequency=notch_frequency).open_loop()

    def frequency_response(
        self, p0: float, frequencies, notch: str | None = None, notch_frequency: float | None = None
    ) -> np.ndarray:
        """The open-loop frequency response ``L(e^{j2πfT})`` (complex) at ``frequencies`` [Hz]."""
        return self.at(self._p0(p0), notch, notch_frequency=notch_frequency).frequency_response(frequencies)

    def margins(
        self, p0s, notch: str | None = None, *, notch_frequency: float | None = None, criteria=None
    ) -> LoopMargins:
        """Stability margins at the thrusts ``p0s`` [N] in one core call (the elastic models
        built in the core, the operating points in parallel).

        ``notch``: None, ``"fixed"`` or ``"adaptive"`` (frozen) at ``notch_frequency`` [Hz]
        (default: the notch's ``f0`` if set, else the dominant bending frequency at each P0,
        where the adaptive notch converges). ``criteria``: a
        :func:`~flexlv.control.margins.MarginCriteria` (default: rigid 6 dB / 30°, bending
        6 dB / 30°).
        """
        p0s = self._p0_array(p0s)
        notch = notch_kind(notch)
        crit = criteria_or_default(criteria)
        notch_frequency = notch_hz("notch_frequency", notch_frequency)
        if notch_frequency is None and notch is not None:
            if notch == "adaptive" and self.filters.adaptive is not None:
                # the cascade frozen at its initial centres, as in :meth:`at`
                notch_frequency = self.filters.adaptive.f0[0]
            elif self.notch_f0 is not None:
                notch_frequency = self.notch_f0
        probe = notch_frequency if notch_frequency is not None else self.fs / 4
        cfg = self._config(notch, probe if notch is not None else None, "notch_frequency")
        dominant = notch is not None and notch_frequency is None
        nf = notch_frequency if notch is not None else None
        mf = self.min_frequency()
        core_model = self._core_model()
        if self.flight is not None:
            # the flight plant's airframes, each at its own notch centre, in one core call
            points = [self.at(p, notch, notch_frequency=nf) for p in p0s]
            centres_in = [pt.notch_frequency for pt in points]
            with PlantGuard("p0s", p0s):
                table = _core.loop_margins(cfg, [pt.airframe for pt in points], centres_in, crit)
            flight_centres = [math.nan if c is None else c for c in centres_in]
            return LoopMargins.from_table(p0s, table, notch, flight_centres, crit)
        with PlantGuard("p0s", p0s):
            if core_model is not None:
                table, centres = _core.loop_margins_sweep(
                    cfg,
                    core_model,
                    self.damping.tolist(),
                    float(self.x_imu),  # type: ignore[arg-type]
                    float(self.x_force),  # type: ignore[arg-type]
                    p0s.tolist(),
                    nf,
                    dominant,
                    mf,
                    crit,
                )
            else:
                models = [self.elastic_model(p).args() for p in p0s]
                table, centres = _core.loop_margins_given(cfg, models, nf, dominant, mf, crit)
        return LoopMargins.from_table(p0s, table, notch, centres, crit)

    def _core_model(self):
        """The vehicle's Ritz model in the core (None for a user elastic model or a vehicle
        that has none: then the models cross from Python, in one call)."""
        if self._elastic is not None:
            return None
        model = getattr(self.vehicle, "model", None)
        if model is None:
            return None
        return getattr(model(self.n_modes), "core", None)

    def nichols(self, p0: float, notch: str | None = None, *, notch_frequency: float | None = None, ax=None):
        """Nichols chart of the open loop at ``p0`` [N], bending peaks labelled; returns the axes."""
        return self.at(self._p0(p0), notch, notch_frequency=notch_frequency).nichols(ax=ax)

    def bode(self, p0: float, notch: str | None = None, *, notch_frequency: float | None = None, ax=None):
        """Bode diagram of the open loop at ``p0`` [N], bending peaks labelled; returns the two axes."""
        return self.at(self._p0(p0), notch, notch_frequency=notch_frequency).bode(ax=ax)

    def __repr__(self) -> str:
        act = (
            f"tau={self.actuator.tau:g} s"
            if isinstance(self.actuator, Actuator)
            else f"actuator second order at {self.actuator.frequency:g} Hz, ζ={self.actuator.damping:g}"
        )
        return (
            f"PitchLoop(fs={self.fs:g} Hz, kp={self.kp:.3g}, kd={self.kd:.3g}, ki={self.ki:.3g}, "
            f"{act}, rate_limit={self.rate_limit:.3g} rad/s, "
            f"deflection_limit={self.deflection_limit:.3g} rad, rolloff={self.rolloff_hz} Hz, "
            f"delay={self.delay_samples}, notch bandwidth={self.notch_bandwidth:g} Hz, "
            f"IMU at x={self.x_imu} m, {self.n_modes} modes, ζ={self.damping})"
        )
