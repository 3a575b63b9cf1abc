"""What the pitch loop computes: a simulated run (:class:`LoopResponse`), the closed-loop
eigenvalues at one operating point (:class:`LoopEigenvalues`) and along a thrust sweep
(:class:`LinearAnalysis`), each a typed frozen result with ``.plot()``."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexlv.control._params import axes, finish_axes, real

__all__ = [
    "LoopResponse",
    "LoopEigenvalues",
    "LinearAnalysis",
    "bending_band",
    "worst_bending",
    "readonly",
]


def readonly(a) -> np.ndarray:
    """A read-only copy of ``a`` as an array."""
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


def bending_band(x: np.ndarray, fs: float, cutoff: float = 5.0) -> np.ndarray:
    """The bending-band part of a signal: 4th-order Butterworth high-pass at ``cutoff`` Hz,
    applied forward and backward (``scipy.signal.sosfiltfilt``, zero phase), which removes the
    rigid-body band (the rigid loop lives below ~1 Hz, the bending above 20 Hz)."""
    from scipy import signal

    fs = real("fs", fs, lo=0.0, open_lo=True, allowed="0 < fs < inf Hz")
    cutoff = real(
        "cutoff", cutoff, lo=0.0, hi=fs / 2, open_lo=True, open_hi=True, allowed="0 < cutoff < fs/2 Hz"
    )
    sos = signal.butter(4, cutoff, btype="highpass", fs=fs, output="sos")
    return signal.sosfiltfilt(sos, np.asarray(x, dtype=float))


@dataclass(frozen=True)
class LoopResponse:
    """One simulated run of the loop; arrays (read-only) hold one entry per control sample.

    Attributes
    ----------
    time : ndarray
        Sample times, s. A run that left the divergence bound stops at its last sample inside it.
    delta, delta_cmd : ndarray
        Actuator deflection and command, rad.
    theta, theta_b, theta_t : ndarray
        Rigid pitch, bending slope at the IMU, sensed total pitch ``θ − θb``, rad.
    rate_t : ndarray
        Sensed total pitch rate, rad/s.
    deflection : ndarray
        Bending deflection at the IMU, m.
    notch_frequency : ndarray or None
        Notch centre in use (the FRLS estimate for the adaptive notch), Hz; None without a notch.
        With an adaptive cascade: its first section's.
    notch_frequencies : ndarray or None
        The centre of every notch section, Hz, shape ``(time, section)`` (one column for one
        notch, K for a cascade of K sections); None without a notch.
    residual : ndarray or None
        The estimator's input (sensed pitch minus the onboard rigid prediction), rad; None unless
        the notch is adaptive.
    diverged_at : float or None
        Time, s, of the first state outside the divergence bound (the run stopped there).
    p0 : float
        Thrust, N.
    notch : {"adaptive", "fixed", None}
    fs : float
        Control rate, Hz.
    deflection_limit, rate_limit : float
        The actuator's limits, rad and rad/s.
    bending_frequency : float or None
        Dominant bending frequency of the loop without notch at ``p0``, Hz (None for the rigid loop).
    """

    time: np.ndarray
    delta: np.ndarray
    delta_cmd: np.ndarray
    theta: np.ndarray
    theta_b: np.ndarray
    theta_t: np.ndarray
    rate_t: np.ndarray
    deflection: np.ndarray
    notch_frequency: np.ndarray | None
    residual: np.ndarray | None
    diverged_at: float | None
    p0: float
    notch: str | None
    fs: float
    deflection_limit: float
    rate_limit: float
    bending_frequency: float | None
    notch_frequencies: np.ndarray | None = None

    @property
    def frequency(self) -> np.ndarray | None:
        """The notch centre in use, Hz: :attr:`notch_frequency` for one notch, the array
        :attr:`notch_frequencies` (time × section) for a cascade of several sections."""
        f = self.notch_frequencies
        if f is not None and f.ndim == 2 and f.shape[1] > 1:
            return f
        return self.notch_frequency

    @property
    def diverged(self) -> bool:
        """Whether the run left the divergence bound."""
        return self.diverged_at is not None

    @property
    def saturated(self) -> bool:
        """Whether the actuator reached its deflection or rate limit during the run."""
        rate = np.abs(np.diff(self.delta)) * self.fs
        return bool(
            np.any(np.abs(self.delta) >= 0.999 * self.deflection_limit)
            or np.any(rate >= 0.98 * self.rate_limit)
        )

    def bending_rms(self, signal: str = "delta", cutoff: float = 5.0, part: str = "second_half") -> float:
        """RMS of ``signal`` in the bending band (:func:`bending_band`) over the second half
        (``part="second_half"``) or the whole run (``part="all"``)."""
        if signal not in ("delta", "delta_cmd", "theta", "theta_b", "theta_t", "rate_t", "deflection"):
            raise ValueError(
                f"signal = {signal!r} is out of range; allowed: a signal of the run, e.g. 'delta'"
            )
        if part not in ("second_half", "all"):
            raise ValueError(f"part = {part!r} is out of range; allowed: 'second_half' or 'all'")
        x = bending_band(getattr(self, signal), self.fs, cutoff)
        if part == "second_half":
            x = x[len(x) // 2 :]
        return float(np.sqrt(np.mean(x**2)))

    def __repr__(self) -> str:
        status = f"diverged at t = {self.diverged_at:.3f} s" if self.diverged else "bounded"
        return (
            f"LoopResponse(p0={self.p0:.6g} N, notch={self.notch!r}, {len(self.time)} samples "
            f"at {self.fs:g} Hz, {status}, max|δ| = {np.max(np.abs(self.delta)):.3e} rad, "
            f"max|θb| = {np.max(np.abs(self.theta_b)):.3e} rad)"
        )

    def plot(self, ax=None, label: str | None = None):
        """Actuator deflection, bending slope at the IMU and notch frequency versus time; returns
        the three axes (``ax``: three axes to draw on, default new ones)."""
        import matplotlib.pyplot as plt

        ax = axes(ax, 3, lambda: plt.subplots(3, 1, sharex=True, figsize=(7, 7))[1])
        lab = label or f"notch={self.notch}"
        ax[0].plot(self.time, np.degrees(self.delta), lw=0.8, label=lab)
        ax[0].set_ylabel("actuator δp [deg]")
        ax[1].plot(self.time, self.theta_b, lw=0.8, label=lab)
        ax[1].set_ylabel("IMU slope θb [rad]")
        if self.notch_frequency is not None:
            ax[2].plot(self.time, self.notch_frequency, lw=0.8, label=lab)
        if self.bending_frequency is not None:
            ax[2].axhline(self.bending_frequency, color="k", ls="--", lw=0.6)
        ax[2].set_ylabel("notch / FRLS [Hz]")
        finish_axes(ax, "time [s]", legend=ax[:1], loc="upper right", fontsize=8)
        ax[0].set_title(f"P0 = {self.p0:.4g} N")
        return ax


@dataclass(frozen=True)
class LoopEigenvalues:
    """Closed-loop eigen-analysis at one P0: the discrete eigenvalues ``z``, their frequencies
    ``fs·|arg z|/(2π)`` (Hz), the closed-loop ``matrix`` and the control rate ``fs`` (Hz).
    :meth:`s` gives the continuous-time equivalents ``fs·ln z`` and :meth:`growth_rate`
    ``fs·ln|z|`` (1/s; a pure delay, z = 0, gives −inf)."""

    z: np.ndarray
    frequency: np.ndarray
    matrix: np.ndarray
    fs: float

    @property
    def stable(self) -> bool:
        """Every eigenvalue strictly inside the unit circle."""
        return bool(np.max(np.abs(self.z)) < 1.0)

    def s(self) -> np.ndarray:
        """``fs·ln z`` [1/s]."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.log(self.z.astype(complex)) * self.fs

    def growth_rate(self) -> np.ndarray:
        """``fs·ln|z|`` [1/s]."""
        with np.errstate(divide="ignore"):
            return np.log(np.abs(self.z)) * self.fs


@dataclass(frozen=True)
class LinearAnalysis:
    """Closed-loop eigenvalues of the sampled loop versus P0.

    Attributes
    ----------
    p0 : ndarray
        Thrusts, N.
    z : tuple of ndarray
        The discrete closed-loop eigenvalues at each P0 (:meth:`continuous_eigenvalues`: ``fs·ln z``).
    stable : ndarray of bool
        Every closed-loop eigenvalue inside the unit circle (all modes, rigid and bending).
    spectral_radius : ndarray
        max |z|.
    growth_rate, frequency : ndarray
        The least stable bending mode: the eigenvalue of largest growth rate (1/s) among those of
        natural frequency ``|s|/2π >= min_frequency`` (a real, divergent pair included), and its
        damped frequency (Hz).
    notch : {None, "fixed", "adaptive"}
        The adaptive notch is analysed frozen at ``notch_frequency``.
    notch_frequency : ndarray or None
        Notch centre per P0, Hz (None without notch).
    structural_growth_rate : ndarray
        Largest growth rate of the open-loop elastic model at each P0, 1/s.
    min_frequency : float
        Hz.
    """

    p0: np.ndarray
    z: tuple
    fs: float
    stable: np.ndarray
    spectral_radius: np.ndarray
    growth_rate: np.ndarray
    frequency: np.ndarray
    notch: str | None
    notch_frequency: np.ndarray | None
    structural_growth_rate: np.ndarray
    min_frequency: float

    def continuous_eigenvalues(self) -> tuple:
        """``fs·ln z`` at each P0 [1/s] (a pure delay gives −inf)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return tuple(np.log(z.astype(complex)) * self.fs for z in self.z)

    def unstable_from(self) -> float:
        """Smallest analysed P0 [N] at which the closed loop is unstable (NaN if none)."""
        idx = np.nonzero(~self.stable)[0]
        return float(self.p0[idx[0]]) if idx.size else math.nan

    def __repr__(self) -> str:
        return (
            f"LinearAnalysis(notch={self.notch!r}, {len(self.p0)} values of P0 in "
            f"[{self.p0.min():.4g}, {self.p0.max():.4g}] N, loop unstable from P0 = {self.unstable_from():.6g} N)"
        )

    def plot(self, ax=None, label: str | None = None):
        """Worst bending growth rate and its frequency versus P0; returns the two axes."""
        import matplotlib.pyplot as plt

        ax = axes(ax, 2, lambda: plt.subplots(2, 1, sharex=True, figsize=(7, 6))[1])
        lab = label or f"notch={self.notch}"
        ax[0].plot(self.p0, self.growth_rate, label=lab)
        ax[0].axhline(0.0, color="k", lw=0.6)
        ax[0].set_ylabel("worst bending growth rate [1/s]")
        ax[1].plot(self.p0, self.frequency, label=lab)
        ax[1].set_ylabel("its frequency [Hz]")
        return finish_axes(ax, "P0 [N]", legend=ax[:1], fontsize=8)


def worst_bending(e: LoopEigenvalues, min_frequency: float) -> tuple[float, float]:
    """Largest growth rate among the eigenvalues of natural frequency ≥ ``min_frequency`` Hz
    (``|s|/2π``: a real divergent pair counts) and its damped frequency."""
    s = e.s()
    sel = np.isfinite(s) & (np.abs(s) / (2 * np.pi) >= min_frequency)
    if not np.any(sel):
        return -math.inf, math.nan
    i = int(np.argmax(np.where(sel, s.real, -np.inf)))
    return float(s.real[i]), float(abs(s.imag[i]) / (2 * np.pi))
