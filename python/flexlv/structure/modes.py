"""The mass-normalised elastic modes of a vehicle (the paper's beam among them)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from flexlv import _core
from flexlv._validate import count, real_array

__all__ = ["Modes"]


@dataclass(frozen=True)
class Modes:
    """The mass-normalised elastic modes of a :class:`flexlv.Vehicle` (rigid-body modes excluded),
    non-dimensional: positions ``x / L`` from the nose, frequencies in units of
    ``sqrt(EI_ref / (m_ref L^4))``.

    Attributes
    ----------
    lam : ndarray, shape (n,)
        Roots ``lambda_i`` of the exact dynamic stiffness; ``omega_i = lambda_i**2``.
    """

    lam: np.ndarray
    _core: _core.ModeSet = field(repr=False)

    @property
    def n(self) -> int:
        """Number of modes."""
        return int(self.lam.size)

    @property
    def omega(self) -> np.ndarray:
        """Natural frequencies ``lambda_i**2`` (units of ``sqrt(EI_ref / (m_ref L^4))``)."""
        return self.lam**2

    @property
    def coefficients(self) -> np.ndarray:
        """Per mode, the coefficients of every piece nose to tail, shape ``(n, 4 * pieces)``: on a
        piece of ordinary length those of the scaled basis (``sin``, ``cos``, ``e^-bs``,
        ``e^-b(len-s)``); on a piece short at the mode's root its fore-end state (docs/theory.md).
        For the paper's beam (two pieces of ordinary length) the paper's eight coefficients."""
        return self._core.coefficients

    def shape(self, x, derivative: int = 0) -> np.ndarray:
        """Mode shapes (or their derivatives) at positions ``x`` from the nose.

        Parameters
        ----------
        x : float or array_like
            Positions ``x / L`` in ``[0, 1]``; at a joint the nose-side segment is used.
        derivative : int, optional
            0 (deflection) to 3 (shear force).

        Returns
        -------
        ndarray, shape (len(x), n)
        """
        xa = real_array("x", x, ndim=1, lo=0.0, hi=1.0, scalar=True)
        d = count("derivative", derivative, 0, 3)
        return self._core.shape(xa, d)

    def rotation(self, x) -> np.ndarray:
        """The section rotations ``psi_i`` at positions ``x`` from the nose: what an attitude
        sensor or a gimbal on the section reads.

        On a Bernoulli-Euler segment ``psi = phi'`` exactly (``shape(x, 1)``); on a Timoshenko
        segment (``shear_stiffness``) the rotation field of the mode, which differs from the
        centreline slope ``phi'`` by the shear strain (docs/theory.md §13).

        Parameters
        ----------
        x : float or array_like
            Positions ``x / L`` in ``[0, 1]``; at a joint the nose-side segment is used.

        Returns
        -------
        ndarray, shape (len(x), n)
        """
        xa = real_array("x", x, ndim=1, lo=0.0, hi=1.0, scalar=True)
        return self._core.rotation(xa)

    def plot(self, ax=None, n_points: int = 401):
        """Plot the mode shapes along the vehicle (joints dotted)."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7, 4))
        x = np.linspace(0.0, 1.0, count("n_points", n_points, 2, 100_000))
        phi = self.shape(x)
        for i in range(self.n):
            ax.plot(x, phi[:, i], label=rf"$\lambda_{{{i + 1}}}$ = {self.lam[i]:.4f}")
        for xj in self._core.joints:
            ax.axvline(xj, color="0.5", ls=":", lw=1)
        ax.set_xlabel("x / L (from the nose)")
        ax.set_ylabel(r"$\varphi_i$")
        ax.legend(fontsize="small", ncol=2)
        return ax

    def __repr__(self) -> str:
        return f"Modes(n={self.n}, lam={np.array2string(self.lam, precision=6)})"
