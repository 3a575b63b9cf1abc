"""The Ritz model of a vehicle under the follower thrust (paper Eq. 10-12), and the one
normaliser of modal damping input.

``M q'' + C q' + K(P0) q = Q`` with ``K(P0) = K0 - P0 G + P0 F``, non-dimensional: lengths in
``L``, stiffness in ``EI_ref``, mass per length in ``m_ref``, the thrust ``P0`` in
``EI_ref / L^2`` (the paper's ``P0 L^2 / EI`` for the jointed beam).
"""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from flexlv import _core
from flexlv._forward import forward
from flexlv._validate import count, real, real_array
from flexlv.structure.critical import CriticalThrust
from flexlv.structure.modes import Modes

if TYPE_CHECKING:
    from flexlv.dynamics.vehicle import Vehicle
    from flexlv.structure.beam import FrequencySweep

__all__ = ["RitzModel", "damping_ratios", "monitored"]

#: The rules of the structural core, read from it (never retyped here).
MAX_MODES: int = _core.MAX_MODES
DEFAULT_P0_MAX: float = _core.DEFAULT_P0_MAX
DEFAULT_N_MONITOR: int = _core.DEFAULT_N_MONITOR
DEFAULT_REL_TOL: float = _core.DEFAULT_REL_TOL
#: Most forces in one :meth:`RitzModel.sweep`.
MAX_SWEEP_POINTS = 1_000_000

_ZETA_RANGE = f"0 <= zeta <= {_core.MAX_DAMPING:g} for every mode"


def damping_ratios(damping, n: int) -> list[float] | None:
    """Modal damping ratios of ``n`` modes from one ratio for all or one per mode (``None``
    stays ``None``): numbers only (``TypeError`` otherwise), each ``0 <= zeta <= MAX_DAMPING``."""
    if damping is None:
        return None
    a = real_array("damping", damping, lo=0.0, hi=_core.MAX_DAMPING, allowed=_ZETA_RANGE)
    if a.ndim == 0:
        return [float(a)] * n
    if a.ndim != 1 or a.size != n:
        raise ValueError(f"damping: needs one ratio, or one per Ritz mode ({n}); got shape {a.shape}")
    return a.tolist()


def monitored(n_monitor, n_modes: int) -> int:
    """``n_monitor`` checked against the number of modes: ``1 <= n_monitor <= n_modes``;
    ``None`` is the default, ``min(DEFAULT_N_MONITOR, n_modes)``. The message names both, since
    either may be the one the caller set."""
    if n_monitor is None:
        return min(DEFAULT_N_MONITOR, n_modes)
    if type(n_monitor) is int and 1 <= n_monitor <= n_modes:
        return n_monitor
    nm = count("n_monitor", n_monitor, 1, MAX_MODES)
    if nm > n_modes:
        raise ValueError(f"n_monitor = {nm} exceeds n_modes = {n_modes}; allowed: 1 <= n_monitor <= n_modes")
    return nm


class RitzModel:
    """The Ritz model of a vehicle with ``n_modes`` exact modes (paper Eq. 12, non-dimensional).

    Built by :meth:`flexlv.Vehicle.ritz` (and :meth:`flexlv.JointedBeam.ritz`). ``M`` is the
    identity and ``K0`` is ``diag(lam**4)`` to round-off (the modes are the eigenfunctions of the
    energy); the matrices are read from the core when first asked for.

    Parameters
    ----------
    vehicle : flexlv.Vehicle
        The vehicle (a :class:`flexlv.JointedBeam` is one).
    n_modes : int, optional
        Number of modes, ``1 <= n_modes <= MAX_MODES``.
    """

    @property
    def core(self) -> _core.RitzModel:
        """The core's Ritz model (batch entry points of the other stages, e.g. the loop's margin
        sweep, build their elastic models from it in one call)."""
        return self._core

    def __init__(self, vehicle: Vehicle, n_modes: int = 8):
        structure = getattr(vehicle, "_structure", None)
        if not isinstance(structure, _core.VehicleStructure):
            raise TypeError(f"vehicle must be a flexlv.Vehicle (or flexlv.JointedBeam), got {vehicle!r}")
        n = (
            n_modes
            if type(n_modes) is int and 1 <= n_modes <= MAX_MODES
            else count("n_modes", n_modes, 1, MAX_MODES)
        )
        self.vehicle = vehicle
        self._core = _core.RitzModel(structure, n)

    def __reduce__(self):
        return (RitzModel, (self.vehicle, self.n))

    @property
    def beam(self) -> Vehicle:
        """The vehicle (its former name, from the jointed-beam model)."""
        return self.vehicle

    @functools.cached_property
    def modes(self) -> Modes:
        """The mass-normalised modes (the admissible functions)."""
        m = self._core.modes
        return Modes(lam=m.lam, _core=m)

    mass: np.ndarray = forward("_core.mass", "Mass matrix ``M``.", cached=True)
    k0: np.ndarray = forward("_core.k0", "Elastic stiffness ``K0`` (bending and joint springs).", cached=True)
    g: np.ndarray = forward(
        "_core.g", "Geometric stiffness ``G`` of the axial load per unit thrust.", cached=True
    )
    f: np.ndarray = forward("_core.f", "Follower-force matrix ``F_ij = phi_i(1) phi_j'(1)``.", cached=True)
    c_joint: np.ndarray = forward(
        "_core.c_joint", "Joint dashpot damping matrix (non-dimensional time).", cached=True
    )
    n: int = forward("_core.n", "Number of Ritz modes N.")
    omega1: float = forward("_core.omega1", "Reference frequency ``omega_1(0) = lam_1**2``.")

    def stiffness(self, p0: float) -> np.ndarray:
        """``K(P0) = K0 - P0 G + P0 F`` (non-symmetric), ``|p0| <= P0_LIMIT``."""
        return self._core.stiffness(real("p0", p0))

    def damping_matrix(self, damping) -> np.ndarray:
        """``diag(2 zeta_i lam_i^2)`` plus the joint dashpots; ``damping`` scalar or per mode."""
        z = damping_ratios(damping, self.n)
        if z is None:
            raise TypeError("damping must be a damping ratio or one ratio per Ritz mode, got None")
        return self._core.damping_matrix(z)

    def generalized_force(self, x: float) -> np.ndarray:
        """Generalized force of a unit transverse force at ``x / L``: ``Q_i = phi_i(x)``."""
        return self.modes.shape([real("x", x, 0.0, 1.0)])[0]

    def mu(self, p0: float) -> np.ndarray:
        """Eigenvalues ``mu = omega^2`` of ``M^-1 K(P0)``, sorted by real part."""
        return self._core.mu(real("p0", p0))

    def frequencies(self, p0: float) -> np.ndarray:
        """Non-dimensional frequencies ``omega / omega_1(0)`` at ``p0`` (complex, sorted)."""
        return self._core.frequencies(real("p0", p0))

    def state_eigenvalues(self, p0: float, damping=None) -> np.ndarray:
        """Eigenvalues ``s`` of ``[[0, I], [-M^-1 K, -M^-1 C]]`` (growth rate = Re s)."""
        return self._core.state_eigenvalues(real("p0", p0), damping_ratios(damping, self.n))

    def sweep(self, p0s, with_critical: bool = False, n_monitor: int | None = None) -> FrequencySweep:
        """Frequencies for each force of ``p0s`` (1-D, finite, at most ``MAX_SWEEP_POINTS``)."""
        from flexlv.structure.beam import FrequencySweep

        lim = _core.P0_LIMIT
        p = real_array("p0s", p0s, ndim=1, lo=-lim, hi=lim)
        if p.size == 0 or p.size > MAX_SWEEP_POINTS:
            raise ValueError(f"p0s: needs a 1-D array of 1 to {MAX_SWEEP_POINTS} forces, got shape {p.shape}")
        if not isinstance(with_critical, (bool, np.bool_)):
            raise TypeError(f"with_critical must be True or False, got {with_critical!r}")
        crit = None
        if with_critical:
            top = float(p.max())
            crit = self.critical_force(n_monitor=n_monitor, p0_max=top if top > 0.0 else 1.0)
        return FrequencySweep(p0=p, frequencies=self._core.sweep(p), critical=crit)

    def critical_force(
        self,
        n_monitor: int | None = None,
        damping=None,
        p0_max: float = DEFAULT_P0_MAX,
        rel_tol: float = DEFAULT_REL_TOL,
    ) -> CriticalThrust:
        """The critical follower thrust of the lowest ``n_monitor`` modes.

        Parameters
        ----------
        n_monitor : int, optional
            Number of monitored frequencies, ``1 <= n_monitor <= n_modes`` (default: the paper's
            4, or all modes if fewer).
        damping : float or array_like, optional
            Modal damping ratio(s) ``zeta``; with damping (or a joint dashpot) the first-order
            eigenproblem decides.
        p0_max : float, optional
            Search limit in units of ``EI_ref / L^2`` (``0 < p0_max <= 1e7``): stable up to it is
            the result kind ``"none"``, ``thrust = inf``.
        rel_tol : float, optional
            Relative tolerance on the critical thrust, ``1e-13 <= rel_tol <= 1e-2``.

        Returns
        -------
        CriticalThrust
            ``p0_bar`` (the non-dimensional value; ``p0`` its former name) and ``thrust`` in N.

        Raises
        ------
        flexlv.ConvergenceError
            Only for a numerical failure (an eigen-solve or the refinement).
        """
        n_mon = monitored(n_monitor, self.n)
        z = damping_ratios(damping, self.n)
        c = self._core.critical_force(
            n_mon, z, real("p0_max", p0_max, finite=False), real("rel_tol", rel_tol, finite=False)
        )
        return CriticalThrust._of(c)

    def __repr__(self) -> str:
        return f"RitzModel({self.vehicle!r}, n_modes={self.n})"
