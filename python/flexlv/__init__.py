"""flexlv: a flexible launch vehicle under a follower thrust force.

A two-stage airframe is modelled as a free-free jointed bipartite Bernoulli beam (rotational
spring ``kr`` and shear spring ``ks`` at the joint) carrying the thrust as a follower force at its
tail.  flexlv finds the thrust it can bear before divergence or flutter, its response at the IMU,
and the pitch loop with an adaptive notch filter that keeps the bending out of the actuator.

The numeric work runs in a Rust core (``flexlv._core``); this package is the public API.
"""

from flexlv._core import ConvergenceError, DivergenceError, __version__
from flexlv.fem import FiniteElementBeam, FiniteElementCritical
from flexlv.structure import (
    Convergence,
    CriticalForce,
    FrequencySweep,
    JointedBeam,
    Modes,
    RitzModel,
    critical_force_points,
)
from flexlv.maps import MapConvergence, StabilityMap, frequency_sweep, stability_map

__all__ = ["ConvergenceError", "DivergenceError", "__version__"]
__all__ += ["JointedBeam", "Modes", "RitzModel", "CriticalForce", "FrequencySweep", "Convergence"]
__all__ += ["critical_force_points"]

from flexlv.notch import AdaptiveNotch, NotchFilter, NotchTrackingResult, notch_coefficients

__all__ += ["AdaptiveNotch", "NotchFilter", "NotchTrackingResult", "notch_coefficients"]
__all__ += ["FiniteElementBeam", "FiniteElementCritical"]

from flexlv.response import TimeResponse
from flexlv.vehicle import Vehicle

__all__ += ["Vehicle", "TimeResponse"]

from flexlv.paradox import DampingParadox, destabilisation_paradox
from flexlv.response_figures import figures_time_response

__all__ += ["DampingParadox", "destabilisation_paradox", "figures_time_response"]

__all__ += ["StabilityMap", "MapConvergence", "stability_map", "frequency_sweep"]

from flexlv.pitch import RigidPitch  # issue 6: pitch loop
from flexlv.loop import ElasticModel, LinearAnalysis, LoopResponse, PitchLoop
from flexlv.loop_figures import figures_closed_loop

__all__ += ["RigidPitch", "ElasticModel", "LinearAnalysis", "LoopResponse", "PitchLoop"]
__all__ += ["figures_closed_loop"]
