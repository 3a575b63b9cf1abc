"""flexlv: a flexible launch vehicle under a follower thrust force.

A launch vehicle is modelled as a free-free Bernoulli beam of uniform segments, joints (rotational
and shear springs, dashpots) and point masses, carrying the thrust as a follower force at its
tail; the paper's two-stage jointed bipartite beam is its preset :class:`JointedBeam`.  flexlv
finds the thrust it can bear before divergence or flutter, its response at the IMU,
and the pitch loop with an adaptive notch filter that keeps the bending out of the actuator.

The package mirrors the stages of the computation:

==================  ================================================================
``flexlv.structure``  modes, Ritz model, critical thrust; the paper's beam (a vehicle preset)
``flexlv.maps``       stability maps over many configurations
``flexlv.dynamics``   the dimensional vehicle and its time response
``flexlv.control``    notch filters, rigid pitch channel, the coupled pitch loop
``flexlv.oracle``     an independent finite-element model of any vehicle, for validation
``flexlv.study``      ``flexlv paper`` and the command line (report code)
==================  ================================================================

The numeric work runs in a Rust core (``flexlv._core``); every public name is importable from
``flexlv`` directly. The stages are imported on first use (:pep:`562`), so ``import flexlv`` loads
neither scipy.stats, matplotlib, xarray nor python-control until a name that needs them is used.
"""

import importlib
import sys
import types

from flexlv._core import ConvergenceError, DivergenceError, __version__

#: Each public name and the module that defines it (imported on first access).
_LAZY: dict[str, str] = {
    # structure
    "JointedBeam": "flexlv.structure",
    "Modes": "flexlv.structure",
    "RitzModel": "flexlv.structure",
    "CriticalForce": "flexlv.structure",
    "CriticalThrust": "flexlv.structure",
    "FrequencySweep": "flexlv.structure",
    "Convergence": "flexlv.structure",
    "critical_force_points": "flexlv.structure",
    # maps
    "StabilityMap": "flexlv.maps",
    "MapConvergence": "flexlv.maps",
    "stability_map": "flexlv.maps",
    "vehicle_stability_map": "flexlv.maps",
    "frequency_sweep": "flexlv.maps",
    # dynamics
    "Vehicle": "flexlv.dynamics",
    "Segment": "flexlv.dynamics",
    "Joint": "flexlv.dynamics",
    "PointMass": "flexlv.dynamics",
    "ModalVehicle": "flexlv.dynamics",
    "TimeResponse": "flexlv.dynamics",
    "DampingParadox": "flexlv.dynamics",
    "destabilisation_paradox": "flexlv.dynamics",
    "ElasticModel": "flexlv.dynamics",
    # thrust beyond the constant follower
    "DirectionControl": "flexlv.dynamics",
    "critical_thrust_controlled": "flexlv.dynamics",
    "direction_control_map": "flexlv.dynamics",
    "FloquetResult": "flexlv.dynamics",
    "PulsatingChart": "flexlv.dynamics",
    "PulsatingResponse": "flexlv.dynamics",
    "floquet": "flexlv.dynamics",
    "principal_region_boundaries": "flexlv.dynamics",
    "pulsating_response": "flexlv.dynamics",
    "pulsating_stability_chart": "flexlv.dynamics",
    # control
    "FROM_VEHICLE": "flexlv.control",
    "AdaptiveNotch": "flexlv.control",
    "NotchFilter": "flexlv.control",
    "NotchTrackingResult": "flexlv.control",
    "notch_coefficients": "flexlv.control",
    "RigidPitch": "flexlv.control",
    "LinearAnalysis": "flexlv.control",
    "LoopEigenvalues": "flexlv.control",
    "LoopResponse": "flexlv.control",
    "LoopMargins": "flexlv.control",
    "MarginCriteria": "flexlv.control",
    "PitchLoop": "flexlv.control",
    "OperatingPoint": "flexlv.control",
    "PDController": "flexlv.control",
    "BandwidthDesign": "flexlv.control",
    "Actuator": "flexlv.control",
    "SecondOrderActuator": "flexlv.control",
    "Imu": "flexlv.control",
    "TailForce": "flexlv.control",
    "Rolloff": "flexlv.control",
    "Notch": "flexlv.control",
    "Estimator": "flexlv.control",
    "FilterChain": "flexlv.control",
    "FixedNotch": "flexlv.control",
    "AdaptiveCascade": "flexlv.control",
    "ChannelFilters": "flexlv.control",
    "AscentPoint": "flexlv.control",
    "AscentMargins": "flexlv.control",
    "ascent_margins": "flexlv.control",
    "example_ascent": "flexlv.control",
    "example_ascent_points": "flexlv.control",
    # flight
    "Engine": "flexlv.flight",
    "SloshMode": "flexlv.flight",
    "Aerodynamics": "flexlv.flight",
    "Sensor": "flexlv.flight",
    # ascent
    "Ascent": "flexlv.ascent",
    "AscentLoop": "flexlv.ascent_loop",
    "AscentMarginTable": "flexlv.ascent_loop",
    "SloshTank": "flexlv.ascent_loop",
    # dispersions
    "dispersions": "flexlv.dispersions",
    "stable_probability": "flexlv.dispersions",
    # oracle
    "FiniteElementBeam": "flexlv.oracle",
    "FiniteElementCritical": "flexlv.oracle",
    "FiniteElementVehicle": "flexlv.oracle",
    "ReducedFiniteElementVehicle": "flexlv.oracle",
}

#: The stages, importable as attributes (``flexlv.control``) without an import statement.
_SUBMODULES = (
    "structure",
    "maps",
    "dynamics",
    "control",
    "dispersions",
    "oracle",
    "study",
    "io",
    "ascent",
    "ascent_loop",
    "flight",
)

#: The public names: the core's errors and version, and every name of :data:`_LAZY`.
__all__ = ["__version__", "ConvergenceError", "DivergenceError", *_LAZY]


#: True only for static type checkers (``typing`` itself is not imported: it costs more than the rest).
TYPE_CHECKING = False


def __getattr__(name: str) -> object:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif name in _SUBMODULES:
        value = importlib.import_module(f"flexlv.{name}")
    else:
        raise AttributeError(f"module 'flexlv' has no attribute {name!r}")
    globals()[name] = value  # later accesses skip __getattr__
    return value


class _Package(types.ModuleType):
    """The ``flexlv`` module: a public name that is also a stage (``flexlv.dispersions``, the
    function, in the stage ``flexlv.dispersions``) stays the public name when the stage is first
    imported through one of its submodules (``import flexlv.dispersions.cli``), where the import
    system would set the attribute to the stage."""

    def __setattr__(self, name: str, value: object) -> None:
        if name in _LAZY and isinstance(value, types.ModuleType):
            self.__dict__.pop(name, None)  # resolved again (to the public name) by __getattr__
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))


if TYPE_CHECKING:  # the names as static type checkers and IDEs see them
    # (a stage imported with * is one whose __all__ is exactly its names in _LAZY)
    from flexlv.ascent import Ascent
    from flexlv.ascent_loop import AscentLoop, AscentMarginTable, SloshTank
    from flexlv.control import *  # noqa: F403
    from flexlv.dispersions import dispersions, stable_probability
    from flexlv.dynamics import *  # noqa: F403
    from flexlv.flight import Aerodynamics, Engine, Sensor, SloshMode
    from flexlv.maps import *  # noqa: F403
    from flexlv.oracle import *  # noqa: F403
    from flexlv.structure import *  # noqa: F403
