"""Independent oracles: a finite-element model of the same beam, written apart from the Rust
core, used to validate it (and available to users who want a second opinion)."""

from flexlv.oracle.fem import FiniteElementBeam, FiniteElementCritical
from flexlv.oracle.fem_vehicle import FiniteElementVehicle, ReducedFiniteElementVehicle

__all__ = [
    "FiniteElementBeam",
    "FiniteElementCritical",
    "FiniteElementVehicle",
    "ReducedFiniteElementVehicle",
]
