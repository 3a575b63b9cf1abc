"""The paper's jointed free-free beam: a preset of the vehicle.

:class:`JointedBeam` is the non-dimensional :class:`flexlv.Vehicle` with length ``L = 1``,
``EI = 1`` and ``m = 1`` (paper Eq. 6): two uniform segments, the joint at ``l1`` from the nose
with a rotational spring ``kr = kr_dim L / EI`` and a shear spring ``ks = ks_dim L^3 / EI``; the
follower force is ``p0 = P0 L^2 / EI``. Its modes, Ritz model and critical force are the
vehicle's (one structural model); in its units a thrust "in N" is ``p0`` and a frequency "in
rad/s" is ``omega`` in units of ``sqrt(EI / (m L^4))``.

Examples
--------
>>> import flexlv
>>> beam = flexlv.JointedBeam(l1=0.2, kr=3000.0, ks=3000.0)
>>> beam.modes(n=8).lam[:2]                                   # doctest: +SKIP
array([4.69..., 7.79...])
>>> model = beam.ritz(n_modes=8)
>>> crit = model.critical_force(n_monitor=4)
>>> crit.kind, crit.modes                                     # doctest: +SKIP
('flutter', (1, 2))
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from flexlv import _core
from flexlv._validate import count, quote, real, real_array
from flexlv.dynamics.vehicle import Joint, Segment, Vehicle
from flexlv.structure.critical import CriticalThrust
from flexlv.structure.ritz import (
    DEFAULT_P0_MAX,
    MAX_MODES,
    RitzModel,
    monitored,
)

__all__ = ["JointedBeam", "FrequencySweep", "critical_force_points"]


@dataclass(frozen=True)
class FrequencySweep:
    """Frequencies versus follower force (paper Figs. 4-6).

    Attributes
    ----------
    p0 : ndarray, shape (m,)
        Follower forces (units of ``EI_ref / L^2``).
    frequencies : ndarray of complex, shape (m, n)
        ``omega / omega_1(0)`` sorted by real part at each ``p0``; a complex pair marks flutter.
    critical : CriticalThrust or None
    """

    p0: np.ndarray
    frequencies: np.ndarray
    critical: CriticalThrust | None = None

    def plot(self, n_show: int = 4, ax=None, show_imag: bool = True):
        """Plot the real (and imaginary) parts of the lowest ``n_show`` frequencies."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 4.5))
        n_show = min(count("n_show", n_show, 1, MAX_MODES), self.frequencies.shape[1])
        for i in range(n_show):
            line = ax.plot(self.p0, self.frequencies[:, i].real, label=rf"Re $\bar\omega_{i + 1}$")
            if show_imag:
                im = np.abs(self.frequencies[:, i].imag)
                if np.any(im > 0):
                    ax.plot(self.p0, im, ls="--", color=line[0].get_color(), lw=1)
        if self.critical is not None and self.critical.found:
            p = self.critical.p0_bar
            ax.axvline(p, color="k", ls=":", lw=1)
            ax.annotate(
                f"{self.critical.kind} {p:.2f}",
                (p, 0),
                textcoords="offset points",
                xytext=(4, 6),
                fontsize="small",
            )
        ax.set_xlabel(r"$\bar P_0$")
        ax.set_ylabel(r"$\bar\omega = \omega/\omega_1(0)$ (dashed: |Im|)")
        ax.legend(fontsize="small")
        return ax

    def __repr__(self) -> str:
        return (
            f"FrequencySweep({self.p0.size} values of p0 in [{quote(self.p0.min())}, "
            f"{quote(self.p0.max())}], {self.frequencies.shape[1]} frequencies)"
        )


class JointedBeam(Vehicle):
    """The paper's free-free jointed bipartite Bernoulli beam: the non-dimensional vehicle
    ``L = EI = m = 1`` (paper Eq. 6), with every method of :class:`flexlv.Vehicle`.

    Parameters
    ----------
    l1 : float
        Joint position from the nose, ``0.01 <= l1 <= 0.99`` (``_core.MIN_L1``).
    kr : float
        Rotational joint stiffness ``kr L / EI``, ``MIN_STIFFNESS <= kr <= MAX_STIFFNESS``
        (``_core.MIN_STIFFNESS``, ``_core.MAX_STIFFNESS``: 1e-6 and 1e12).
    ks : float
        Shear joint stiffness ``ks L^3 / EI``, same range.

    Notes
    -----
    The IMU sits at ``0.2 l1`` and the control force at the tail, as in the paper's vehicle.
    """

    def __init__(self, l1: float, kr: float, ks: float):  # noqa: D107 - documented on the class
        self._structure = _core.VehicleStructure.jointed_beam(real("l1", l1), real("kr", kr), real("ks", ks))
        self._l1, self._kr, self._ks = float(l1), float(kr), float(ks)
        self.x_imu = 0.2 * self._l1
        self.x_force = 1.0
        self._models: dict[int, RitzModel] = {}

    def __reduce__(self):
        return (JointedBeam, (self._l1, self._kr, self._ks))

    # the description, built when asked for (the beam's hot path needs none of it)
    @property
    def segments(self) -> tuple[Segment, ...]:  # type: ignore[override]
        """The two segments (EI = m = 1)."""
        return (Segment(self._l1, 1.0, 1.0), Segment(1.0 - self._l1, 1.0, 1.0))

    @property
    def joints(self) -> tuple[Joint, ...]:  # type: ignore[override]
        """The joint."""
        return (Joint(kr=self._kr, ks=self._ks),)

    @property
    def point_masses(self) -> tuple:  # type: ignore[override]
        """None."""
        return ()

    @property
    def l1(self) -> float:
        """Joint position from the nose (length 1)."""
        return self._l1

    @property
    def l2(self) -> float:
        """Length of the tail-side segment, ``1 - l1``."""
        return 1.0 - self._l1

    @property
    def kr(self) -> float:
        """Rotational joint stiffness ``kr L / EI``."""
        return self._kr

    @property
    def ks(self) -> float:
        """Shear joint stiffness ``ks L^3 / EI``."""
        return self._ks

    @property
    def beam(self) -> JointedBeam:
        """The beam itself."""
        return self

    def ritz(self, n_modes: int = 8) -> RitzModel:
        """The Ritz model with ``n_modes`` modes (a new one each call)."""
        return RitzModel(self, n_modes)

    def has_dashpots(self) -> bool:
        """False: the beam's joint has no dashpot."""
        return False

    def __repr__(self) -> str:
        return f"JointedBeam(l1={quote(self.l1)}, kr={quote(self.kr)}, ks={quote(self.ks)})"


def critical_force_points(
    l1, kr, ks, n_modes: int = 8, n_monitor: int | None = None, p0_max: float = DEFAULT_P0_MAX
) -> _core.CriticalForceBatch:
    """P0cr of many jointed beams at once (parallel in the Rust core, GIL released).

    Safe in forked child processes (the core's thread pool belongs to the process that built it;
    a forked child builds its own).

    Parameters
    ----------
    l1, kr, ks : array_like
        Equal-length 1-D arrays of real numbers, one configuration per index (ranges as
        :class:`JointedBeam`; at most ``_core.MAX_BATCH`` configurations).
    n_modes, n_monitor : int, optional
        Ritz modes (``1 <= n_modes <= MAX_MODES``) and monitored frequencies (default 4, or
        ``n_modes`` if fewer).
    p0_max : float, optional
        Search limit of every configuration.

    Returns
    -------
    flexlv._core.CriticalForceBatch
        Arrays ``p0`` (inf for none and failed), ``kind`` (outcome codes ``_core.OUTCOMES``:
        0 flutter, 1 divergence, -1 none, -2 failed), ``mode_a``, ``mode_b`` (1-based),
        ``frequency`` (``omega / omega_1(0)``), and ``error`` (the reason of each failed
        configuration, "" elsewhere).

    Raises
    ------
    KeyboardInterrupt
        On Ctrl-C, within one configuration's time; its ``partial`` is the batch of the
        configurations finished by then (the others failed, with the error
        ``"not computed: interrupted (Ctrl-C)"``).
    """
    arrays = [real_array(name, v, ndim=1, finite=False) for name, v in (("l1", l1), ("kr", kr), ("ks", ks))]
    n = count("n_modes", n_modes, 1, MAX_MODES)
    nm = monitored(n_monitor, n)
    a1, ar, as_ = arrays
    return _core.critical_force_many(a1, ar, as_, n, nm, real("p0_max", p0_max, finite=False))
