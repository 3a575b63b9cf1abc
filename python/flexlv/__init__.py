"""flexlv: a flexible launch vehicle under a follower thrust force.

A two-stage airframe is modelled as a free-free jointed bipartite Bernoulli beam (rotational
spring ``kr`` and shear spring ``ks`` at the joint) carrying the thrust as a follower force at its
tail.  flexlv finds the thrust it can bear before divergence or flutter, its response at the IMU,
and the pitch loop with an adaptive notch filter that keeps the bending out of the actuator.

The numeric work runs in a Rust core (``flexlv._core``); this package is the public API.
"""

from flexlv._core import ConvergenceError, DivergenceError, __version__
from flexlv.structure import (
    Convergence,
    CriticalForce,
    FrequencySweep,
    JointedBeam,
    Modes,
    RitzModel,
    critical_force_points,
)

from flexlv.pitch import RigidPitch  # issue 6: pitch loop
from flexlv.loop import ElasticModel, LinearAnalysis, LoopResponse, PitchLoop

__all__ = [
    "ConvergenceError",
    "DivergenceError",
    "__version__",
    "JointedBeam",
    "Modes",
    "RitzModel",
    "CriticalForce",
    "FrequencySweep",
    "Convergence",
    "critical_force_points",
    "RigidPitch",
    "ElasticModel",
    "LinearAnalysis",
    "LoopResponse",
    "PitchLoop",
]
