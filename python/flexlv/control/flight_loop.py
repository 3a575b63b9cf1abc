"""The flight parts of the pitch loop: the flight plant of :mod:`flexlv.flight` as the loop's
airframe (docs/theory.md §9.7).

:class:`flexlv.PitchLoop` takes ``engine=``, ``slosh=``, ``aero=`` and ``sensors=`` by name; with
any of them given the loop's plant at a thrust is the flight plant (built in the core by the
flight module's formula, ``_core.flight_airframe``) behind the loop's own actuator, and the rigid
pitch that designs the gains and drives the adaptive notch's onboard model is the flight point's
(``_core.flight_rigid_pitch``, Eq. 9.24), never typed in. :class:`FlightParts` holds the parts
once checked; the defaults that follow the vehicle (the sensor station, the boundary between the
rigid and slosh poles and the bending modes) are written here once, each with its rule.
"""

from __future__ import annotations

from dataclasses import dataclass

from flexlv import _core
from flexlv._validate import instance, instances
from flexlv.control.pitch import RigidPitch
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode, TransverseForce

__all__ = ["FlightParts", "sensor_station"]


def sensor_station(vehicle) -> float:
    """The default station [m from the nose] of the flight loop's sensors (Eq. 9.25, the core's
    rule): the vehicle's ``x_imu`` if it was given, else just aft of the nose segment (the first
    joint plus 1 % of the length: the equipment bay below a fairing), or 0.2·L for a one-segment
    vehicle."""
    if not hasattr(vehicle, "x_imu_given"):
        return float(vehicle.x_imu)
    return _core.flight_sensor_station(
        vehicle._structure, float(vehicle.x_imu) if vehicle.x_imu_given else None
    )


@dataclass(frozen=True, eq=False)
class FlightParts:
    """The flight parts of one loop, checked: the engine (or the paper's transverse force),
    slosh modes, aerodynamics (None: vacuum) and sensors (at least one attitude and one rate
    sensor), with the thrust of the flight point that designs the controller."""

    engine: Engine | None
    transverse_force: TransverseForce | None
    slosh: tuple[SloshMode, ...]
    aero: Aerodynamics | None
    sensors: tuple[Sensor, ...]
    design_thrust: float

    @classmethod
    def build(cls, engine, transverse_force, slosh, aero, sensors, design_thrust) -> FlightParts:
        if engine is not None:
            instance("engine", engine, Engine)
        if aero is not None:
            instance("aero", aero, Aerodynamics)
        sl = instances("slosh", slosh, SloshMode)
        se = instances("sensors", sensors, Sensor)
        kinds = {s.kind for s in se}
        if kinds != {"attitude", "rate"}:
            raise ValueError(
                "sensors: the loop feeds back the blended attitude and rate; allowed: at least one "
                f"Sensor('attitude', x) and one Sensor('rate', x), got kinds {sorted(kinds)}"
            )
        return cls(engine, None if engine is not None else transverse_force, sl, aero, se, design_thrust)

    def _parts(self) -> tuple:
        return (self.engine, self.transverse_force, list(self.slosh), self.aero, list(self.sensors))

    def airframe(self, vehicle, thrust: float, n_modes: int, damping, elastic: bool = True):
        """The loop's airframe at ``thrust`` [N] (Eq. 9.21): ``n_modes`` bending modes with the
        ``damping`` ratios (``elastic=False``: the rigid vehicle, slosh and aerodynamics kept)."""
        e, tf, sl, ae, se = self._parts()
        ritz = vehicle.model(n_modes)._core if elastic else None
        zeta = [float(z) for z in damping] if elastic else []
        return _core.flight_airframe(vehicle._structure, ritz, float(thrust), e, tf, sl, ae, se, zeta)

    def rigid(self, vehicle) -> RigidPitch:
        """The rigid pitch of the flight point at the design thrust (Eq. 9.24)."""
        e, tf, sl, ae, se = self._parts()
        a, b = _core.flight_rigid_pitch(vehicle._structure, self.design_thrust, e, tf, sl, ae, se)
        return RigidPitch(*a, *b)

    def slosh_frequencies(self, vehicle) -> list[float]:
        """The uncoupled slosh frequencies sqrt(a/ℓ)/2π [Hz] at the design thrust (Eq. 9.14)."""
        if not self.slosh:
            return []
        return _core.flight_slosh_frequencies(
            vehicle._structure, self.design_thrust, list(self.slosh), self.aero
        )

    def min_frequency(self, vehicle, first_mode_hz: float) -> float:
        """The boundary [Hz] between the rigid and slosh poles and the bending modes (Eq. 9.25):
        half the first bending frequency, raised to the geometric mean of the highest slosh
        frequency below it and the first bending frequency."""
        return _core.flight_mode_boundary(self.slosh_frequencies(vehicle), float(first_mode_hz))
