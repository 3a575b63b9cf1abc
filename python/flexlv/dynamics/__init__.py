"""Dynamics: the dimensional vehicle, its modal model in SI units, its forced time response, the
destabilisation paradox, the direction-controlled thrust and the pulsating thrust."""

from flexlv.dynamics.direction_control import (
    DirectionControl,
    critical_thrust_controlled,
    direction_control_map,
)
from flexlv.dynamics.modal import ElasticModel
from flexlv.dynamics.modal_file import ModalVehicle
from flexlv.dynamics.paradox import DampingParadox, destabilisation_paradox
from flexlv.dynamics.pulsating import (
    FloquetResult,
    PulsatingChart,
    PulsatingResponse,
    floquet,
    principal_region_boundaries,
    pulsating_response,
    pulsating_stability_chart,
)
from flexlv.dynamics.response import TimeResponse
from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle

__all__ = [
    "DampingParadox",
    "DirectionControl",
    "FloquetResult",
    "PulsatingChart",
    "PulsatingResponse",
    "ElasticModel",
    "Joint",
    "ModalVehicle",
    "PointMass",
    "Segment",
    "TimeResponse",
    "Vehicle",
    "critical_thrust_controlled",
    "destabilisation_paradox",
    "direction_control_map",
    "floquet",
    "principal_region_boundaries",
    "pulsating_response",
    "pulsating_stability_chart",
]
