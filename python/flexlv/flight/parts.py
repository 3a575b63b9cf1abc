"""The parts of a launcher's flight plant: engine, actuator, slosh, aerodynamics, sensors.

Frozen dataclasses (picklable). Each checks the types of its fields here and their ranges in the
core (``flexlv._core``), so that a range lives in one place; an error names the field, its allowed
range and the value. The physics and the sign conventions are those of ``docs/theory.md`` §9.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from flexlv import _core
from flexlv._validate import as_real

__all__ = ["Aerodynamics", "Engine", "Sensor", "SloshMode", "TransverseForce"]


def _reals(obj, owner: str, names: tuple[str, ...]) -> None:
    """Every field a real number and finite (the ranges are the core's; a field the core does not
    read, such as ``tau`` of a second-order actuator, must still not hold a NaN)."""
    for f in names:
        v = as_real(f"{owner}.{f}", getattr(obj, f))
        if not math.isfinite(v):
            raise ValueError(f"{owner}.{f} = {v} is not finite; allowed: a finite real number")
        object.__setattr__(obj, f, v)


@dataclass(frozen=True)
class Engine:
    """A gimballed engine carrying the thrust (theory Eq. 9.5-9.11).

    Parameters
    ----------
    x_gimbal : float
        Gimbal position, m from the nose (0 <= x_gimbal <= L).
    mass : float
        Engine mass m_e, kg (0 <= mass <= 1e7). **Part of the vehicle's distribution**: put it in
        the :class:`~flexlv.Vehicle` (e.g. a :class:`~flexlv.PointMass` at its centre of mass);
        the plant adds only the reaction of the engine's rotation (tail-wags-dog).
    cg_offset : float
        l_e, gimbal to engine centre of mass along the engine axis, aft positive, m (|l_e| <= 100).
    inertia : float
        I_e about the engine's centre of mass, kg m^2 (0 <= inertia <= 1e11).

    A positive engine angle gives the vehicle the lateral force ``+T delta`` at the gimbal and
    pitches the nose down (the sign of the paper's control force).
    """

    x_gimbal: float
    mass: float = 0.0
    cg_offset: float = 0.0
    inertia: float = 0.0

    def __post_init__(self):
        _reals(self, "Engine", ("x_gimbal", "mass", "cg_offset", "inertia"))
        _core.check_engine(self)

    @property
    def inertia_about_gimbal(self) -> float:
        """I_G = I_e + m_e l_e^2, kg m^2."""
        return self.inertia + self.mass * self.cg_offset**2


@dataclass(frozen=True)
class TransverseForce:
    """The paper's idealisation of the control: a transverse force ``force_per_rad * delta`` (N)
    at ``x`` (m from the nose), without thrust terms on the rigid body (theory §9.2)."""

    x: float
    force_per_rad: float

    def __post_init__(self):
        _reals(self, "TransverseForce", ("x", "force_per_rad"))


@dataclass(frozen=True)
class SloshMode:
    """A propellant slosh mode as a pendulum in the axial acceleration (theory Eq. 9.14-9.15).

    Parameters
    ----------
    x_hinge : float
        Hinge position, m from the nose.
    mass : float
        Slosh mass, kg (0 < mass <= 1e7); added to the vehicle's mass.
    length : float
        Pendulum length, m (1e-6 < length <= 1e3); the mass hangs aft of the hinge, the
        uncoupled frequency is ``sqrt(a / length)``.
    damping : float
        Damping ratio (0 <= damping <= 10).
    """

    x_hinge: float
    mass: float
    length: float
    damping: float = 0.0

    def __post_init__(self):
        _reals(self, "SloshMode", ("x_hinge", "mass", "length", "damping"))
        _core.check_slosh(self)


@dataclass(frozen=True)
class Aerodynamics:
    """The aerodynamics of a flight condition (theory Eq. 9.12-9.13).

    Parameters
    ----------
    dynamic_pressure : float
        q, Pa (0 <= q <= 1e7; 0: vacuum or lift-off).
    speed : float
        V, m/s (0 <= V <= 1e5; V > 0 when q > 0).
    reference_area : float
        S, m^2 (0 < S <= 1e4).
    cn_alpha : float
        Normal-force slope CN_alpha, 1/rad (|CN_alpha| <= 100).
    x_cp : float
        Centre of pressure, m from the nose.
    axial_coefficient : float
        C_A: the drag ``q S C_A`` along the body axis (0 <= C_A <= 100); it lowers the axial
        acceleration ``a = (T - D)/m``.
    """

    dynamic_pressure: float
    speed: float
    reference_area: float
    cn_alpha: float
    x_cp: float
    axial_coefficient: float = 0.0

    def __post_init__(self):
        _reals(
            self,
            "Aerodynamics",
            ("dynamic_pressure", "speed", "reference_area", "cn_alpha", "x_cp", "axial_coefficient"),
        )
        _core.check_aero(self)

    @property
    def normal_force_slope(self) -> float:
        """N_alpha = q S CN_alpha, N/rad."""
        return self.dynamic_pressure * self.reference_area * self.cn_alpha

    @property
    def drag(self) -> float:
        """D = q S C_A, N."""
        return self.dynamic_pressure * self.reference_area * self.axial_coefficient


@dataclass(frozen=True)
class Sensor:
    """An attitude or rate sensor at ``x`` (m from the nose) seeing the rigid plus elastic
    rotation of its section (theory Eq. 9.19).

    ``kind``: ``"attitude"`` (rad) or ``"rate"`` (rad/s). Sensors of one kind are blended as
    ``sum(w psi(x)) / sum(w)``; ``weight`` may be negative (|weight| <= 1e6), the weights of one
    kind must not sum to zero.
    """

    kind: Literal["attitude", "rate"]
    x: float
    weight: float = 1.0

    def __post_init__(self):
        if not isinstance(self.kind, str):
            raise TypeError(f"Sensor.kind must be a str, got {self.kind!r}")
        _reals(self, "Sensor", ("x", "weight"))
        _core.check_sensor(self)
