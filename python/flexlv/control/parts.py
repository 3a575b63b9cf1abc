"""The parts of the pitch loop, python-control style: typed frozen dataclasses handed to
:class:`flexlv.PitchLoop` by name.

``PitchLoop(vehicle, controller=..., actuator=..., sensor=..., effector=..., filters=..., fs=...)``

* controller: :class:`PDController` (explicit gains) or :class:`BandwidthDesign` (gains designed
  in the core from the rigid closed-loop bandwidth);
* actuator: :class:`Actuator` (first order) or :class:`SecondOrderActuator`, both with rate and
  deflection limits;
* sensor: :class:`Imu` (attitude and rate at one station);
* effector: :class:`TailForce` (the paper's transverse force ``F0 = k·δ``);
* filters: :class:`FilterChain` of a :class:`Rolloff` and a :class:`Notch` (with the settings of
  its :class:`Estimator`).

Every default is the core's (``flexlv._core.loop_defaults()``, written once). A default that
follows the vehicle is the marker :data:`FROM_VEHICLE`, resolved by the loop from the vehicle's
own modes (rules in the core, docs/theory.md §6.7).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from flexlv import _core
from flexlv.control._params import integer, real

__all__ = [
    "FROM_VEHICLE",
    "FromVehicle",
    "PDController",
    "BandwidthDesign",
    "Actuator",
    "SecondOrderActuator",
    "Imu",
    "TailForce",
    "Rolloff",
    "Estimator",
    "Notch",
    "FilterChain",
    "LOOP_DEFAULTS",
]

#: The core's defaults of the loop (one source).
LOOP_DEFAULTS = _core.loop_defaults()
_D = LOOP_DEFAULTS


class FromVehicle:
    """The marker of a default that follows the vehicle (its stations or its modes); the loop
    resolves it with the core's rules."""

    _instance: FromVehicle | None = None

    def __new__(cls):
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "FROM_VEHICLE"

    def __reduce__(self):
        return (FromVehicle, ())


#: A default that follows the vehicle (see :class:`FromVehicle`).
FROM_VEHICLE = FromVehicle()


def _real_or_vehicle(name: str, value, **kw):
    return value if value is FROM_VEHICLE else real(name, value, **kw)


def _set(obj, name: str, value) -> None:
    object.__setattr__(obj, name, value)


# ------------------------------------------------------------------------------- controller
@dataclass(frozen=True)
class PDController:
    """Explicit gains of the sampled PD/PID law (Eq. 6.8)
    ``δcmd = kp(θT − θref) + kd·θ̇T + ki∫(θT − θref)``, and the computational delay
    ``delay_samples`` (0: the command acts from the sample it is computed at; 1: from the next)."""

    kp: float
    kd: float
    ki: float = _D.ki
    delay_samples: int = _D.delay_samples

    def __post_init__(self):
        _set(self, "kp", real("kp", self.kp, lo=0.0, hi=1e6, allowed="0 <= kp <= 1e6"))
        _set(self, "kd", real("kd", self.kd, lo=0.0, hi=1e6, allowed="0 <= kd <= 1e6"))
        _set(self, "ki", real("ki", self.ki, lo=0.0, hi=1e6, allowed="0 <= ki <= 1e6"))
        _set(self, "delay_samples", integer("delay_samples", self.delay_samples, 0, 1))


@dataclass(frozen=True)
class BandwidthDesign:
    """PD gains designed in the core for the rigid closed-loop natural frequency ``bandwidth``
    [rad/s] and damping ratio ``damping`` (``kp = (ωn² + Mα)/b1``, ``kd = 2ζωn/b1``); the default
    bandwidth follows the vehicle's first bending frequency (:data:`FROM_VEHICLE`). ``ki`` and
    ``delay_samples`` as in :class:`PDController`."""

    bandwidth: float | FromVehicle = FROM_VEHICLE
    damping: float = _D.bandwidth_damping
    ki: float = _D.ki
    delay_samples: int = _D.delay_samples

    def __post_init__(self):
        _set(
            self,
            "bandwidth",
            _real_or_vehicle(
                "bandwidth",
                self.bandwidth,
                lo=0.0,
                hi=1e3,
                open_lo=True,
                open_hi=True,
                allowed="0 < bandwidth < 1e3 rad/s",
            ),
        )
        _set(
            self,
            "damping",
            real(
                "bandwidth_damping",
                self.damping,
                lo=0.0,
                hi=100.0,
                open_lo=True,
                open_hi=True,
                allowed="0 < bandwidth_damping < 100",
            ),
        )
        _set(self, "ki", real("ki", self.ki, lo=0.0, hi=1e6, allowed="0 <= ki <= 1e6"))
        _set(self, "delay_samples", integer("delay_samples", self.delay_samples, 0, 1))


# --------------------------------------------------------------------------------- actuator
def _limits(obj) -> None:
    _set(
        obj,
        "rate_limit",
        real(
            "rate_limit",
            obj.rate_limit,
            lo=0.0,
            open_lo=True,
            allow_inf=True,
            allowed="0 < rate_limit <= inf rad/s",
        ),
    )
    _set(
        obj,
        "deflection_limit",
        real(
            "deflection_limit",
            obj.deflection_limit,
            lo=0.0,
            open_lo=True,
            allow_inf=True,
            allowed="0 < deflection_limit <= inf rad",
        ),
    )


@dataclass(frozen=True)
class Actuator:
    """First-order actuator ``τ·δ̇ = u − δ`` with a rate limit [rad/s] and a deflection limit
    [rad] (either may be inf)."""

    tau: float = _D.tau
    rate_limit: float = _D.rate_limit
    deflection_limit: float = _D.deflection_limit

    def __post_init__(self):
        _set(self, "tau", real("tau", self.tau, lo=1e-6, hi=1e3, allowed="1e-6 <= tau <= 1e3 s"))
        _limits(self)

    def core_fields(self) -> dict[str, Any]:
        """The fields of ``_core.LoopConfig`` this part sets."""
        return dict(tau=self.tau, rate_limit=self.rate_limit, deflection_limit=self.deflection_limit)


@dataclass(frozen=True)
class SecondOrderActuator:
    """Second-order actuator ``δ̈ = ω²(u − δ) − 2ζω·δ̇`` (ω = 2π·``frequency``, Hz) with a rate
    limit [rad/s] and a deflection limit [rad] (either may be inf; docs/theory.md Eq. 6.20)."""

    frequency: float
    damping: float = _D.actuator_damping
    rate_limit: float = _D.rate_limit
    deflection_limit: float = _D.deflection_limit

    def __post_init__(self):
        _set(
            self,
            "frequency",
            real("frequency", self.frequency, lo=1e-3, hi=1e5, allowed="1e-3 <= frequency <= 1e5 Hz"),
        )
        _set(
            self,
            "damping",
            real("damping", self.damping, lo=1e-3, hi=10.0, allowed="1e-3 <= damping <= 10"),
        )
        _limits(self)

    def core_fields(self) -> dict[str, Any]:
        """The fields of ``_core.LoopConfig`` this part sets."""
        return dict(
            tau=None,
            actuator_frequency=self.frequency,
            actuator_damping=self.damping,
            rate_limit=self.rate_limit,
            deflection_limit=self.deflection_limit,
        )


# ---------------------------------------------------------------------- sensor and effector
@dataclass(frozen=True)
class Imu:
    """The attitude and rate sensor at the station ``x`` [m from the nose] (default the
    vehicle's ``x_imu``): it senses ``θT = θ − θb`` and its rate (Eq. 16–17)."""

    x: float | FromVehicle = FROM_VEHICLE

    def __post_init__(self):
        _set(self, "x", _real_or_vehicle("x_imu", self.x, allowed="0 <= x_imu <= L m"))


@dataclass(frozen=True)
class TailForce:
    """The paper's effector: the transverse force ``F0 = k·δ`` [N] at ``x`` [m from the nose]
    (default the vehicle's ``x_force``); ``force_per_rad`` = k [N/rad] also sets b1 of the
    default rigid model."""

    force_per_rad: float = _D.force_per_rad
    x: float | FromVehicle = FROM_VEHICLE

    def __post_init__(self):
        _set(
            self,
            "force_per_rad",
            real(
                "force_per_rad",
                self.force_per_rad,
                lo=0.0,
                hi=1e12,
                allowed="0 <= force_per_rad <= 1e12 N/rad",
            ),
        )
        _set(self, "x", _real_or_vehicle("x_force", self.x, allowed="0 <= x_force <= L m"))


# ---------------------------------------------------------------------------------- filters
@dataclass(frozen=True)
class Rolloff:
    """Second-order low-pass structural filter on both channels: corner ``frequency`` [Hz]
    (default :data:`FROM_VEHICLE`: ``min(50 Hz, f₁)``, docs/theory.md Eq. 6.24), damping ratio
    ``damping`` (Butterworth by default)."""

    frequency: float | FromVehicle = FROM_VEHICLE
    damping: float = _D.rolloff_damping

    def __post_init__(self):
        _set(
            self,
            "frequency",
            _real_or_vehicle(
                "rolloff_hz (Rolloff.frequency)",
                self.frequency,
                lo=0.0,
                open_lo=True,
                allowed="0 < rolloff_hz < fs/2 Hz",
            ),
        )
        _set(
            self,
            "damping",
            real(
                "rolloff_damping",
                self.damping,
                lo=0.0,
                hi=10.0,
                open_lo=True,
                open_hi=True,
                allowed="0 < rolloff_damping < 10",
            ),
        )


@dataclass(frozen=True)
class Estimator:
    """The adaptive notch's estimator: its FRLS frequency band ``[band_low, band_high]`` [Hz],
    the high-pass corner ``highpass`` [Hz] of its input (removes the quasi-static deflection), the
    bandwidth ``observer`` [Hz] of the onboard rigid model's correction and the signal level
    ``hold_level`` below which the estimate is held. The band and the corner follow the vehicle's
    bending modes (:data:`FROM_VEHICLE`, rules in the core)."""

    band_low: float | FromVehicle = FROM_VEHICLE
    band_high: float | FromVehicle = FROM_VEHICLE
    highpass: float | FromVehicle | None = FROM_VEHICLE
    observer: float = _D.observer_hz
    hold_level: float = _D.hold_level

    def __post_init__(self):
        for name in ("band_low", "band_high"):
            _set(
                self,
                name,
                _real_or_vehicle(
                    f"estimator_{name}",
                    getattr(self, name),
                    lo=0.0,
                    open_lo=True,
                    allowed=f"0 < estimator_{name} < fs/2 Hz",
                ),
            )
        if self.highpass is not None:
            _set(
                self,
                "highpass",
                _real_or_vehicle(
                    "estimator_highpass",
                    self.highpass,
                    lo=0.0,
                    open_lo=True,
                    allowed="0 < estimator_highpass < fs/2 Hz, or None",
                ),
            )
        _set(
            self,
            "observer",
            real(
                "estimator_observer",
                self.observer,
                lo=0.0,
                open_lo=True,
                allowed="0 < estimator_observer < fs/20 Hz",
            ),
        )
        _set(
            self,
            "hold_level",
            real("estimator_hold_level", self.hold_level, lo=0.0, allowed="0 <= hold_level"),
        )
        lo, hi = self.band_low, self.band_high
        if isinstance(lo, float) and isinstance(hi, float) and not lo < hi:
            raise ValueError(
                f"estimator_band_low = {lo:g} Hz must be below estimator_band_high = {hi:g} Hz; "
                "allowed: 0 < band_low < band_high < fs/2 Hz"
            )


@dataclass(frozen=True)
class Notch:
    """The notch on both channels: −3 dB width ``bandwidth`` [Hz] (default :data:`FROM_VEHICLE`:
    ``min(8 Hz, 0.3·f₁)``, docs/theory.md Eq. 6.24); centre ``f0`` [Hz] (default
    :data:`FROM_VEHICLE`: the dominant bending frequency at the operating point — with flight
    parts the first bending mode of the operating point — the adaptive notch
    starting ``start_factor`` above it); FRLS ``forgetting`` factor and the :class:`Estimator`
    settings of the adaptive notch. Whether a run or an analysis uses it, fixed or adaptive, is
    chosen per call (``notch="adaptive"``, ``"fixed"`` or ``None``)."""

    bandwidth: float | FromVehicle = FROM_VEHICLE
    f0: float | FromVehicle = FROM_VEHICLE
    forgetting: float | FromVehicle = FROM_VEHICLE
    start_factor: float = _D.notch_start_factor
    estimator: Estimator = field(default_factory=Estimator)

    def __post_init__(self):
        _set(
            self,
            "bandwidth",
            _real_or_vehicle(
                "notch_bandwidth",
                self.bandwidth,
                lo=0.0,
                open_lo=True,
                allowed="0 < notch_bandwidth < fs/2 Hz",
            ),
        )
        _set(
            self,
            "f0",
            _real_or_vehicle("notch_f0", self.f0, lo=0.0, open_lo=True, allowed="0 < notch_f0 < fs/2 Hz"),
        )
        _set(
            self,
            "forgetting",
            _real_or_vehicle(
                "forgetting",
                self.forgetting,
                lo=0.0,
                hi=1.0,
                open_lo=True,
                open_hi=True,
                allowed="0 < forgetting < 1",
            ),
        )
        _set(
            self,
            "start_factor",
            real(
                "notch_start_factor", self.start_factor, lo=0.1, hi=10.0, allowed="0.1 <= start_factor <= 10"
            ),
        )
        if not isinstance(self.estimator, Estimator):
            raise TypeError(f"estimator must be an Estimator, got {type(self.estimator).__name__}")


@dataclass(frozen=True)
class FilterChain:
    """The structural filters of the feedback path, in order: the :class:`Rolloff` (None: none)
    then the :class:`Notch`."""

    rolloff: Rolloff | None = field(default_factory=Rolloff)
    notch: Notch = field(default_factory=Notch)

    def __post_init__(self):
        if self.rolloff is not None and not isinstance(self.rolloff, Rolloff):
            raise TypeError(f"rolloff must be a Rolloff or None, got {type(self.rolloff).__name__}")
        if not isinstance(self.notch, Notch):
            raise TypeError(f"notch must be a Notch, got {type(self.notch).__name__}")


def check_part(name: str, value, types: tuple, allow_none: bool = False):
    """``value`` if it is one of ``types`` (or None when allowed), else a TypeError naming
    ``name``."""
    if value is None and allow_none:
        return value
    if not isinstance(value, types):
        allowed = " or ".join(t.__name__ for t in types) + (" or None" if allow_none else "")
        raise TypeError(f"{name} must be a {allowed}, got {type(value).__name__} {value!r}")
    return value


_ = math  # noqa: F841 - kept for numeric helpers of the parts
