"""Control: the notch filters (fixed and adaptive), the rigid pitch channel, the parts of the
coupled flexible pitch loop, the loop, its operating points and their margins."""

from flexlv.control.ascent import (
    AscentMargins,
    AscentPoint,
    ascent_margins,
    example_ascent,
    example_ascent_points,
)
from flexlv.control.loop import PitchLoop
from flexlv.control.margins import LoopMargins, MarginCriteria
from flexlv.control.notch import AdaptiveNotch, NotchFilter, NotchTrackingResult, notch_coefficients
from flexlv.control.operating_point import OperatingPoint
from flexlv.control.parts import (
    FROM_VEHICLE,
    Actuator,
    AdaptiveCascade,
    BandwidthDesign,
    ChannelFilters,
    Estimator,
    FilterChain,
    FixedNotch,
    Imu,
    Notch,
    PDController,
    Rolloff,
    SecondOrderActuator,
    TailForce,
)
from flexlv.control.pitch import RigidPitch
from flexlv.control.response import LinearAnalysis, LoopEigenvalues, LoopResponse

__all__ = [
    "FROM_VEHICLE",
    "Actuator",
    "AdaptiveCascade",
    "AdaptiveNotch",
    "AscentMargins",
    "AscentPoint",
    "BandwidthDesign",
    "ChannelFilters",
    "Estimator",
    "FilterChain",
    "FixedNotch",
    "Imu",
    "LinearAnalysis",
    "LoopEigenvalues",
    "LoopMargins",
    "LoopResponse",
    "MarginCriteria",
    "Notch",
    "NotchFilter",
    "NotchTrackingResult",
    "OperatingPoint",
    "PDController",
    "PitchLoop",
    "RigidPitch",
    "Rolloff",
    "SecondOrderActuator",
    "TailForce",
    "ascent_margins",
    "example_ascent",
    "example_ascent_points",
    "notch_coefficients",
]
