"""The parts of the pitch loop, python-control style: typed frozen dataclasses handed to
:class:`flexlv.PitchLoop` by name.

``PitchLoop(vehicle, controller=..., actuator=..., sensor=..., effector=..., filters=..., fs=...)``

* controller: :class:`PDController` (explicit gains) or :class:`BandwidthDesign` (gains designed
  in the core from the rigid closed-loop bandwidth);
* actuator: :class:`Actuator` (first order) or :class:`SecondOrderActuator`, both with rate and
  deflection limits;
* sensor: :class:`Imu` (attitude and rate at one station);
* effector: :class:`TailForce` (the paper's transverse force ``F0 = k·δ``);
* filters: :class:`FilterChain` of a :class:`Rolloff`, the loop's :class:`Notch` (with the
  settings of its :class:`Estimator`), any number of :class:`FixedNotch` and an optional
  :class:`AdaptiveCascade`; or :class:`ChannelFilters`, one chain per channel (attitude, rate).

Every default is the core's (``flexlv._core.loop_defaults()``, written once). A default that
follows the vehicle is the marker :data:`FROM_VEHICLE`, resolved by the loop from the vehicle's
own modes (rules in the core, docs/theory.md §6.7).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from flexlv import _core, _validate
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
    "FixedNotch",
    "AdaptiveCascade",
    "FilterChain",
    "ChannelFilters",
    "MAX_FIXED_NOTCHES",
    "MAX_ADAPTIVE_SECTIONS",
    "LOOP_DEFAULTS",
]

#: The core's defaults of the loop (one source).
LOOP_DEFAULTS = _core.loop_defaults()
_D = LOOP_DEFAULTS
#: Most fixed notches of one channel's chain, and most sections of the adaptive cascade (the
#: core's fixed-size bounds).
MAX_FIXED_NOTCHES = 8
MAX_ADAPTIVE_SECTIONS = 4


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


def _set(obj, name: str, value) -> None:
    object.__setattr__(obj, name, value)


def _check(
    obj, field_name: str, label: str, allowed: str, *, vehicle: bool = False, optional: bool = False, **rule
) -> None:
    """Set the field ``field_name`` of the frozen part ``obj`` to its value checked by
    :func:`flexlv.control._params.real` under the name ``label`` with the range ``rule``
    (``lo``, ``hi``, ``open_lo``, ``open_hi``, ``allow_inf``) and its text ``allowed``. With
    ``vehicle`` the marker :data:`FROM_VEHICLE` passes unchanged, with ``optional`` None."""
    value = getattr(obj, field_name)
    if (vehicle and value is FROM_VEHICLE) or (optional and value is None):
        return
    _set(obj, field_name, real(label, value, allowed=allowed, **rule))


def _ki_and_delay(obj) -> None:
    """The integral gain and the computational delay of a controller."""
    _check(obj, "ki", "ki", "0 <= ki <= 1e6", lo=0.0, hi=1e6)
    _set(obj, "delay_samples", integer("delay_samples", obj.delay_samples, 0, 1))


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
        _check(self, "kp", "kp", "0 <= kp <= 1e6", lo=0.0, hi=1e6)
        _check(self, "kd", "kd", "0 <= kd <= 1e6", lo=0.0, hi=1e6)
        _ki_and_delay(self)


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
        _check(
            self,
            "bandwidth",
            "bandwidth",
            "0 < bandwidth < 1e3 rad/s",
            vehicle=True,
            lo=0.0,
            hi=1e3,
            open_lo=True,
            open_hi=True,
        )
        _check(
            self,
            "damping",
            "bandwidth_damping",
            "0 < bandwidth_damping < 100",
            lo=0.0,
            hi=100.0,
            open_lo=True,
            open_hi=True,
        )
        _ki_and_delay(self)


# --------------------------------------------------------------------------------- actuator
def _limits(obj) -> None:
    """The rate and deflection limits of an actuator (either may be inf)."""
    for name, unit in (("rate_limit", "rad/s"), ("deflection_limit", "rad")):
        _check(obj, name, name, f"0 < {name} <= inf {unit}", lo=0.0, open_lo=True, allow_inf=True)


@dataclass(frozen=True)
class Actuator:
    """First-order actuator ``τ·δ̇ = u − δ`` with a rate limit [rad/s] and a deflection limit
    [rad] (either may be inf)."""

    tau: float = _D.tau
    rate_limit: float = _D.rate_limit
    deflection_limit: float = _D.deflection_limit

    def __post_init__(self):
        _check(self, "tau", "tau", "1e-6 <= tau <= 1e3 s", lo=1e-6, hi=1e3)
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
        _check(self, "frequency", "frequency", "1e-3 <= frequency <= 1e5 Hz", lo=1e-3, hi=1e5)
        _check(self, "damping", "damping", "1e-3 <= damping <= 10", lo=1e-3, hi=10.0)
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
        _check(self, "x", "x_imu", "0 <= x_imu <= L m", vehicle=True)


@dataclass(frozen=True)
class TailForce:
    """The paper's effector: the transverse force ``F0 = k·δ`` [N] at ``x`` [m from the nose]
    (default the vehicle's ``x_force``); ``force_per_rad`` = k [N/rad] also sets b1 of the
    default rigid model."""

    force_per_rad: float = _D.force_per_rad
    x: float | FromVehicle = FROM_VEHICLE

    def __post_init__(self):
        _check(self, "force_per_rad", "force_per_rad", "0 <= force_per_rad <= 1e12 N/rad", lo=0.0, hi=1e12)
        _check(self, "x", "x_force", "0 <= x_force <= L m", vehicle=True)


# ---------------------------------------------------------------------------------- filters
def _forgetting(obj, label: str) -> None:
    """The FRLS forgetting factor of an adaptive notch (default: the vehicle's)."""
    _check(
        obj,
        "forgetting",
        label,
        "0 < forgetting < 1",
        vehicle=True,
        lo=0.0,
        hi=1.0,
        open_lo=True,
        open_hi=True,
    )


def _notch_width(obj, label: str) -> None:
    """The −3 dB width of a notch (default: the vehicle's)."""
    _check(obj, "bandwidth", label, "0 < bandwidth < fs/2 Hz", vehicle=True, lo=0.0, open_lo=True)


@dataclass(frozen=True)
class Rolloff:
    """Second-order low-pass structural filter on both channels: corner ``frequency`` [Hz]
    (default :data:`FROM_VEHICLE`: ``min(50 Hz, f₁)``, docs/theory.md Eq. 6.24), damping ratio
    ``damping`` (Butterworth by default)."""

    frequency: float | FromVehicle = FROM_VEHICLE
    damping: float = _D.rolloff_damping

    def __post_init__(self):
        _check(
            self,
            "frequency",
            "rolloff_hz (Rolloff.frequency)",
            "0 < rolloff_hz < fs/2 Hz",
            vehicle=True,
            lo=0.0,
            open_lo=True,
        )
        _check(
            self,
            "damping",
            "rolloff_damping",
            "0 < rolloff_damping < 10",
            lo=0.0,
            hi=10.0,
            open_lo=True,
            open_hi=True,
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
            label = f"estimator_{name}"
            _check(self, name, label, f"0 < {label} < fs/2 Hz", vehicle=True, lo=0.0, open_lo=True)
        _check(
            self,
            "highpass",
            "estimator_highpass",
            "0 < estimator_highpass < fs/2 Hz, or None",
            vehicle=True,
            optional=True,
            lo=0.0,
            open_lo=True,
        )
        _check(
            self, "observer", "estimator_observer", "0 < estimator_observer < fs/20 Hz", lo=0.0, open_lo=True
        )
        _check(self, "hold_level", "estimator_hold_level", "0 <= hold_level", lo=0.0)
        lo, hi = self.band_low, self.band_high
        if isinstance(lo, float) and isinstance(hi, float) and not lo < hi:
            raise ValueError(
                f"estimator_band_low = {lo:g} Hz must be below estimator_band_high = {hi:g} Hz; "
                "allowed: 0 < band_low < band_high < fs/2 Hz"
            )


@dataclass(frozen=True)
class Notch:
    """The loop's notch, on both channels (on the channels whose chain takes it, with
    :class:`ChannelFilters`): −3 dB width ``bandwidth`` [Hz] (default :data:`FROM_VEHICLE`:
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
        for name in ("bandwidth", "f0"):
            label = f"notch_{name}"
            _check(self, name, label, f"0 < {label} < fs/2 Hz", vehicle=True, lo=0.0, open_lo=True)
        _forgetting(self, "forgetting")
        _check(self, "start_factor", "notch_start_factor", "0.1 <= start_factor <= 10", lo=0.1, hi=10.0)
        if not isinstance(self.estimator, Estimator):
            raise TypeError(f"estimator must be an Estimator, got {type(self.estimator).__name__}")


@dataclass(frozen=True)
class FixedNotch:
    """A fixed notch of a channel's chain (docs/theory.md Eq. 6.26), in series with the roll-off
    and the loop's notch: centre ``f0`` [Hz], −3 dB width ``bandwidth`` [Hz] (default
    :data:`FROM_VEHICLE`: ``min(8 Hz, 0.3·f₁)``, Eq. 6.24). Equal to
    ``scipy.signal.iirnotch(f0, f0/bandwidth, fs)``."""

    f0: float
    bandwidth: float | FromVehicle = FROM_VEHICLE

    def __post_init__(self):
        _check(self, "f0", "FixedNotch.f0", "0 < f0 < fs/2 Hz", lo=0.0, open_lo=True)
        _notch_width(self, "FixedNotch.bandwidth")


@dataclass(frozen=True)
class AdaptiveCascade:
    """The loop's adaptive notch as a cascade of ``len(f0)`` sections (1 to
    :data:`MAX_ADAPTIVE_SECTIONS`), each tracking its own bending mode (docs/theory.md §6.4.2,
    Eq. 6.27): initial centres ``f0`` [Hz], −3 dB width ``bandwidth`` of every section (default
    :data:`FROM_VEHICLE`, Eq. 6.24), minimum separation of the centres ``min_separation`` [Hz]
    (None: the width, Eq. 6.4.7), FRLS ``forgetting`` (default :data:`FROM_VEHICLE`, Eq. 6.25)
    and the :class:`Estimator` (band, input high-pass, observer; its band defaults follow the
    vehicle). One estimator drives every section; it replaces the single adaptive notch of
    :class:`Notch` when the loop runs with ``notch="adaptive"``, and the linear analysis freezes
    every section at its initial centre."""

    f0: tuple[float, ...]
    bandwidth: float | FromVehicle = FROM_VEHICLE
    min_separation: float | None = None
    forgetting: float | FromVehicle = FROM_VEHICLE
    estimator: Estimator = field(default_factory=Estimator)

    def __post_init__(self):
        if isinstance(self.f0, (str, bytes)) or not hasattr(self.f0, "__iter__"):
            raise TypeError(
                f"AdaptiveCascade.f0 must be a sequence of 1 to {MAX_ADAPTIVE_SECTIONS} centres (Hz), "
                f"got {type(self.f0).__name__} {self.f0!r}"
            )
        f0 = tuple(
            _validate.real(f"AdaptiveCascade.f0[{i}]", v, lo=0.0, open_lo=True, allowed="0 < f0 < fs/2 Hz")
            for i, v in enumerate(self.f0)
        )
        if not 1 <= len(f0) <= MAX_ADAPTIVE_SECTIONS:
            raise ValueError(
                f"AdaptiveCascade.f0 has {len(f0)} centres, out of range; allowed: 1 to "
                f"{MAX_ADAPTIVE_SECTIONS} sections"
            )
        _set(self, "f0", f0)
        _notch_width(self, "AdaptiveCascade.bandwidth")
        _check(
            self,
            "min_separation",
            "AdaptiveCascade.min_separation",
            "0 <= min_separation < fs/2 Hz, or None",
            optional=True,
            lo=0.0,
        )
        _forgetting(self, "AdaptiveCascade.forgetting")
        check_part("AdaptiveCascade.estimator", self.estimator, (Estimator,))


@dataclass(frozen=True)
class FilterChain:
    """The structural filters of a feedback channel, in order (docs/theory.md Eq. 6.26): the
    :class:`Rolloff` (None: none), the fixed notches ``notches`` (:class:`FixedNotch`, at most
    :data:`MAX_FIXED_NOTCHES`), then the loop's notch — the :class:`Notch` chosen per call
    (``notch="adaptive"``, ``"fixed"`` or None), or with ``adaptive`` an :class:`AdaptiveCascade`
    in place of the single adaptive notch. ``notch=None``: this channel never takes the loop's
    notch (only in a :class:`ChannelFilters`). Handed to :class:`flexlv.PitchLoop` as
    ``filters=`` it is the chain of both channels."""

    rolloff: Rolloff | None = field(default_factory=Rolloff)
    notch: Notch | None = field(default_factory=Notch)
    notches: tuple[FixedNotch, ...] = ()
    adaptive: AdaptiveCascade | None = None

    def __post_init__(self):
        check_part("FilterChain.rolloff", self.rolloff, (Rolloff,), allow_none=True)
        check_part("FilterChain.notch", self.notch, (Notch,), allow_none=True)
        if isinstance(self.notches, (str, bytes, FixedNotch)) or not hasattr(self.notches, "__iter__"):
            raise TypeError(
                f"FilterChain.notches must be a sequence of FixedNotch, got {type(self.notches).__name__}"
            )
        notches = tuple(self.notches)
        for i, n in enumerate(notches):
            check_part(f"FilterChain.notches[{i}]", n, (FixedNotch,))
        if len(notches) > MAX_FIXED_NOTCHES:
            raise ValueError(
                f"FilterChain.notches has {len(notches)} notches, out of range; allowed: at most "
                f"{MAX_FIXED_NOTCHES} per channel"
            )
        _set(self, "notches", notches)
        check_part("FilterChain.adaptive", self.adaptive, (AdaptiveCascade,), allow_none=True)
        if self.adaptive is not None and self.notch is None:
            raise ValueError(
                "FilterChain.adaptive needs the channel to take the loop's notch (notch = a Notch, not None)"
            )


@dataclass(frozen=True)
class ChannelFilters:
    """One :class:`FilterChain` per feedback channel: ``attitude`` (θT) and ``rate`` (θ̇T)
    (docs/theory.md Eq. 6.26–6.28). The loop's notch (one estimator) is shared: the chains that
    take it (``notch`` not None) must give the same :class:`Notch` and the same ``adaptive``
    cascade (or None)."""

    attitude: FilterChain = field(default_factory=FilterChain)
    rate: FilterChain = field(default_factory=FilterChain)

    def __post_init__(self):
        check_part("ChannelFilters.attitude", self.attitude, (FilterChain,))
        check_part("ChannelFilters.rate", self.rate, (FilterChain,))
        a, r = self.attitude, self.rate
        if a.notch is not None and r.notch is not None and (a.notch != r.notch or a.adaptive != r.adaptive):
            raise ValueError(
                "ChannelFilters: the attitude and rate chains share the loop's notch (one estimator); "
                "give both the same Notch and adaptive cascade, or notch=None on one of them"
            )

    @property
    def shared(self) -> FilterChain:
        """The chain whose :class:`Notch` and cascade the loop's notch uses (the attitude chain's,
        else the rate chain's)."""
        return self.attitude if self.attitude.notch is not None or self.rate.notch is None else self.rate


def check_part(name: str, value, types: tuple, allow_none: bool = False):
    """``value`` if it is one of ``types`` (or None when allowed), else a TypeError naming
    ``name``."""
    if value is None and allow_none:
        return value
    if not isinstance(value, types):
        allowed = " or ".join(t.__name__ for t in types) + (" or None" if allow_none else "")
        raise TypeError(f"{name} must be a {allowed}, got {type(value).__name__} {value!r}")
    return value
