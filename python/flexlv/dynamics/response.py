"""Time response of the vehicle at the IMU (paper §4.2, Figs. 11-12) and its result object.

:func:`simulate` is the engine behind :meth:`flexlv.Vehicle.forced_response`: it validates the
inputs, builds ``q'' + C q' + K(P0) q = phi(x_F) F_bar(t)`` in non-dimensional time, runs the
Rust integrator (GIL released) and converts back to SI. Over-critical runs are reported, not
hidden: the result carries the growth rate predicted by the first-order eigenvalues and the one
measured on the response, and stops (with a warning) if the state leaves the divergence bound.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from flexlv import _core
from flexlv._validate import as_finite_array, as_finite_float, as_int, real, real_array
from flexlv.structure.ritz import damping_ratios as _damping_vector

__all__ = ["TimeResponse", "simulate", "measured_growth_rate", "rk4_stable"]


@dataclass(frozen=True, repr=False)
class TimeResponse:
    """Response of the elastic vehicle at a sensor (python-control ``TimeResponseData`` style).

    Attributes
    ----------
    time : ndarray, shape (m,)
        Times, s (truncated at ``diverged_at`` if the run left the divergence bound).
    displacement : ndarray, shape (m,)
        Elastic deflection at the sensor ``y(x_s, t) = L sum phi_i(x_s) q_i``, m.
    slope : ndarray, shape (m,)
        Elastic rotation at the sensor ``theta_b = sum psi_i(x_s) q_i`` (Eq. 16; ``psi = phi'`` on a Bernoulli-Euler segment), rad.
    q : ndarray, shape (m, n)
        Modal coordinates (non-dimensional).
    qdot : ndarray, shape (m, n)
        Their time derivatives, 1/s.
    force : ndarray, shape (m,)
        The transverse force applied, N.
    p0 : float
        Thrust, N.
    p0_bar : float
        Thrust ``P0 L^2 / EI``.
    method : str
        ``"newmark"`` or ``"rk4"``.
    x_sensor, x_force : float
        Positions from the nose, m.
    damping : ndarray or None
        Modal damping ratios.
    growth_rate : float
        Largest real part of the first-order eigenvalues, 1/s (> 0: the response grows).
    growth_frequency : float
        Imaginary part of that eigenvalue, rad/s (0 for divergence).
    measured_growth_rate : float or None
        Slope of ``log`` of the modal state norm over the second half of the run, 1/s (None if
        the run is too short).
    unstable : bool
        The eigen-analysis predicts growth (``growth_rate > 0`` beyond round-off).
    diverged_at : float or None
        Time at which the state left the divergence bound (the run stopped there), s.
    """

    time: np.ndarray
    displacement: np.ndarray
    slope: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    force: np.ndarray
    p0: float
    p0_bar: float
    method: str
    x_sensor: float
    x_force: float
    damping: np.ndarray | None
    growth_rate: float
    growth_frequency: float
    measured_growth_rate: float | None
    unstable: bool
    diverged_at: float | None
    p0_critical: float | None = None
    _phi: Callable[[np.ndarray], np.ndarray] | None = field(default=None, repr=False)
    _length: float = field(default=1.0, repr=False)

    @property
    def diverged(self) -> bool:
        """True if the response grows without bound: unstable, or stopped on the bound."""
        return self.unstable or self.diverged_at is not None

    @property
    def stopped_at(self) -> float | None:
        """Former name of :attr:`diverged_at`."""
        return self.diverged_at

    @property
    def outputs(self) -> np.ndarray:
        """``[displacement, slope]``, shape (2, m) (python-control convention)."""
        return np.vstack([self.displacement, self.slope])

    output_labels = ("displacement [m]", "slope [rad]")

    @property
    def states(self) -> np.ndarray:
        """Modal coordinates, shape (n, m) (python-control convention)."""
        return self.q.T

    @property
    def inputs(self) -> np.ndarray:
        """The transverse force, N, shape (m,)."""
        return self.force

    @property
    def n_modes(self) -> int:
        return int(self.q.shape[1])

    def deflection_at(self, x) -> np.ndarray:
        """Deflection (m) at positions ``x`` (m from the nose), shape (len(time), len(x))."""
        xs = as_finite_array(
            "x",
            np.atleast_1d(x),
            ndim=1,
            lo=0.0,
            hi=self._length,
            allowed=f"0 <= x <= L = {self._length:g} m",
        )
        if self._phi is None:
            raise ValueError("x: this response carries no mode shapes")
        return self._length * self.q @ self._phi(xs / self._length).T

    def plot(self, ax=None, envelope: bool = True, **kwargs):
        """Deflection and slope at the sensor versus time, on ``ax`` (a pair of axes; default a
        new figure). Returns the pair of axes drawn on.

        With ``envelope`` and an unstable response, the predicted growth ``exp(growth_rate t)``
        is drawn through the last sample.
        """
        import matplotlib.pyplot as plt

        axes = ax
        if axes is None:
            _, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
        lab = kwargs.pop("label", self.method)
        axes[0].plot(self.time, self.displacement, label=lab, **kwargs)
        axes[1].plot(self.time, self.slope, label=lab, **kwargs)
        if envelope and self.unstable and self.time.size > 1:
            a = np.abs(self.displacement[-max(1, self.time.size // 20) :]).max()
            env = a * np.exp(self.growth_rate * (self.time - self.time[-1]))
            for s in (1, -1):
                axes[0].plot(
                    self.time,
                    s * env,
                    "k:",
                    lw=0.8,
                    label=rf"$e^{{\sigma t}}$, $\sigma$ = {self.growth_rate:.4g}/s" if s > 0 else None,
                )
        axes[0].set_ylabel(f"y(x = {self.x_sensor:g} m) [m]")
        axes[1].set_ylabel(r"$\theta_b$ [rad]")
        axes[1].set_xlabel("t [s]")
        axes[0].set_title(self._title())
        for ax in axes:
            ax.grid(True, alpha=0.3)
        axes[0].legend(fontsize="small")
        return axes

    def _title(self) -> str:
        crit = f" ({self.p0 / self.p0_critical:.3g} P0cr)" if self.p0_critical else ""
        return rf"$P_0$ = {self.p0_bar:.4g} EI/L$^2${crit}"

    def __repr__(self) -> str:
        m = self.time.size
        status = "stable"
        if self.unstable:
            meas = "n/a" if self.measured_growth_rate is None else f"{self.measured_growth_rate:.4g}"
            status = f"DIVERGING: growth rate {self.growth_rate:.4g}/s predicted, {meas}/s measured"
        if self.stopped_at is not None:
            status += f", stopped at t = {self.stopped_at:.6g} s (divergence bound)"
        span = f"[{self.time[0]:.6g}, {self.time[-1]:.6g}] s" if m else "[]"
        return (
            f"TimeResponse(method={self.method!r}, n_modes={self.n_modes}, {m} samples in {span}, "
            f"p0={self.p0_bar:.6g} EI/L^2, x_sensor={self.x_sensor:g} m, "
            f"max|y|={np.abs(self.displacement).max() if m else 0:.4g} m; {status})"
        )


def rk4_stable(s: np.ndarray, h: float) -> bool:
    """True if every *decaying or neutral* eigenvalue ``s`` keeps ``|R(h s)| <= 1`` for RK4's
    amplification ``R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24`` (growing ones grow anyway)."""
    z = h * np.asarray(s, dtype=complex)
    z = z[z.real <= 1e-7 * np.abs(z).max()]  # neutral within round-off counts as neutral
    r = np.abs(1 + z + z**2 / 2 + z**3 / 6 + z**4 / 24)
    return bool(np.all(r <= 1.0 + 1e-9))


def measured_growth_rate(
    time: np.ndarray, q: np.ndarray, qdot_bar: np.ndarray, omega: np.ndarray
) -> float | None:
    """Least-squares slope of ``log ||(omega q, qdot)||`` over the second half of the record.

    For one dominant (growing) mode this norm is nearly constant over a cycle, so the slope is
    the growth rate in the units of ``time``; None with fewer than 8 samples in the window or a
    zero state.
    """
    if time.size < 16:
        return None
    half = time.size // 2
    step = max(1, (time.size - half) // 20_000)  # a long record: fit on <= ~20k samples
    sl = slice(half, None, step)
    r = np.sqrt(np.sum((q[sl] * omega) ** 2 + qdot_bar[sl] ** 2, axis=1))
    if not np.all(r > 0) or not np.all(np.isfinite(r)):
        return None
    slope = np.polyfit(time[sl] - time[half], np.log(r), 1)[0]
    return float(slope)


def _time_grid(t) -> tuple[np.ndarray, float]:
    if t is None:
        raise ValueError("t: the time grid is required (1-D, uniformly spaced, in s)")
    ta = as_finite_array("t", t, ndim=1)
    if ta.size < 2:
        raise ValueError(f"t: needs at least 2 times, got {ta.size}")
    d = np.diff(ta)
    if not np.all(d > 0):
        raise ValueError("t must be strictly increasing (dt > 0 between all samples)")
    dt = (ta[-1] - ta[0]) / (ta.size - 1)
    if np.max(np.abs(d - dt)) > 1e-6 * dt:
        raise ValueError(
            "t must be uniformly spaced (fixed-step integrators): max |diff(t) - dt| = "
            f"{np.max(np.abs(d - dt)):.3g} s exceeds 1e-6 dt (dt = {dt:.6g} s)"
        )
    return ta, float(dt)


def _force_samples(force, t: np.ndarray) -> np.ndarray:
    """The force (N) on the times ``t``: real numbers only (a function returning complex, bool or
    strings is a TypeError, never converted)."""
    if force is None:
        return np.zeros_like(t)
    if callable(force):
        try:
            out = force(t)
        except Exception:  # not vectorised: call per time
            out = None
        if out is not None and np.shape(out) == t.shape:
            f = real_array("force(t)", out, finite=False)
        else:
            f = np.array([real("force(t)", force(float(ti)), finite=False) for ti in t])
    else:
        f = real_array("force", force, finite=False)
        if f.ndim == 0:
            f = np.full_like(t, float(f))
        elif f.shape != t.shape:
            raise ValueError(f"force: an array must have the shape of t {t.shape}, got {f.shape}")
    bad = ~np.isfinite(f)
    if bad.any():
        raise ValueError(
            f"force: non-finite value {f[bad][0]} at t = {t[bad][0]:.6g} s; force values must be finite"
        )
    return np.ascontiguousarray(f)


def _midpoints(force, t: np.ndarray, f: np.ndarray, dt: float) -> np.ndarray:
    """F at the middle of each step: exact for a callable, else 4-point (cubic) interpolation."""
    tm = t[:-1] + 0.5 * dt
    if callable(force):
        return _force_samples(force, tm)
    if f.size < 4:
        return 0.5 * (f[:-1] + f[1:])
    m = np.empty(f.size - 1)
    m[1:-1] = (-f[:-3] + 9 * f[1:-2] + 9 * f[2:-1] - f[3:]) / 16
    m[0] = (5 * f[0] + 15 * f[1] - 5 * f[2] + f[3]) / 16
    m[-1] = (f[-4] - 5 * f[-3] + 15 * f[-2] + 5 * f[-1]) / 16
    return m


def _initial(initial, n: int, tau: float) -> tuple[np.ndarray, np.ndarray]:
    if initial is None:
        return np.zeros(n), np.zeros(n)
    try:
        q0, v0 = initial
    except (TypeError, ValueError):
        raise ValueError("initial: must be a pair (q0, qdot0) of modal coordinates and rates") from None
    q0 = as_finite_array("initial q0", q0, ndim=1)
    v0 = as_finite_array("initial qdot0", v0, ndim=1)
    if q0.size != n or v0.size != n:
        raise ValueError(f"initial: q0 and qdot0 need one value per mode ({n}), got {q0.size} and {v0.size}")
    return q0, v0 * tau  # dq/dt -> dq/dt_bar


def simulate(
    vehicle,
    p0: float = 0.0,
    force=None,
    t=None,
    method: str = "newmark",
    x_force=None,
    x_sensor=None,
    n_modes: int = 8,
    damping=None,
    initial=None,
    divergence_bound: float = 1e100,
) -> TimeResponse:
    """See :meth:`flexlv.Vehicle.forced_response`."""
    if method not in ("newmark", "rk4"):
        raise ValueError(f"method must be 'newmark' or 'rk4', got {method!r}")
    n = as_int("n_modes", n_modes, 1, 100)
    p0 = as_finite_float("p0", p0)
    L, tau, fs = vehicle.length, vehicle.time_scale, vehicle.force_scale
    p0_bar = p0 / fs
    if abs(p0_bar) > 1e6:
        raise ValueError(f"p0 = {p0:g} N is {p0_bar:.3g} EI/L^2; allowed: |p0| <= 1e6 EI/L^2")
    xf = vehicle._position("x_force", vehicle.x_force if x_force is None else x_force)
    xs = vehicle._position("x_sensor", vehicle.x_imu if x_sensor is None else x_sensor)
    bound = as_finite_float(
        "divergence_bound", divergence_bound, 0.0, math.inf, "0 < divergence_bound < inf", open_lo=True
    )
    ta, dt = _time_grid(t)
    f = _force_samples(force, ta)
    model = vehicle.model(n)
    zeta = _damping_vector(damping, n)
    q0, v0 = _initial(initial, n, tau)

    k = np.ascontiguousarray(model.stiffness(p0_bar))
    b = np.ascontiguousarray(model.generalized_force(xf / L))
    # modal damping and the joint dashpots: the damping matrix from the core
    damped = zeta is not None or vehicle.has_dashpots()
    c_mat = np.ascontiguousarray(model.damping_matrix(zeta if zeta is not None else 0.0)) if damped else None
    s = model.state_eigenvalues(p0_bar, zeta)
    h = dt / tau
    if method == "rk4" and not rk4_stable(s, h):
        h_max = 2.785 / np.abs(s).max()
        raise ValueError(
            f"dt = {dt:.4g} s is beyond RK4's stability limit for this model (fastest mode "
            f"|s| = {np.abs(s).max() / tau:.4g} rad/s); use dt < ~{h_max * tau:.3g} s or method='newmark'"
        )
    mid = _midpoints(force, ta, f, dt) / fs if method == "rk4" else None
    run = _core.integrate_modal(
        method,
        k,
        b,
        h,
        f / fs,
        midpoints=mid,
        c=c_mat,
        q0=q0,
        qdot0=v0,
        t0=ta[0] / tau,
        divergence_bound=bound,
    )
    q, qd, steps, diverged_at = run.q, run.qdot, run.steps, run.diverged_at
    rows = steps + 1
    stopped_at = None
    if diverged_at is not None:
        stopped_at = float(diverged_at * tau)
        warnings.warn(
            f"the response left the divergence bound at t = {stopped_at:.6g} s; arrays stop at the "
            f"last finite step (t = {ta[steps]:.6g} s)",
            RuntimeWarning,
            stacklevel=3,
        )
    if qd is None:
        raise RuntimeError("the integrator returned no velocities")
    q, qd, ta, f = q[:rows], qd[:rows], ta[:rows], f[:rows]
    phi = model.modes.shape([xs / L], 0)[0]
    dphi = model.modes.rotation([xs / L])[0]  # the section rotation (phi' on Bernoulli-Euler)

    i_max = int(np.argmax(s.real))
    sigma_bar = float(s.real[i_max])
    unstable = sigma_bar > 1e-7 * float(np.abs(s).max())
    meas = measured_growth_rate(ta / tau, q, qd, model.modes.lam**2)
    try:
        c_crit = model.critical_force(damping=zeta)
        crit = None if c_crit.kind == "none" else c_crit.p0 * fs
    except (_core.ConvergenceError, ValueError):
        crit = None
    return TimeResponse(
        time=ta,
        displacement=L * (q @ phi),
        slope=q @ dphi,
        q=q,
        qdot=qd / tau,
        force=f,
        p0=p0,
        p0_bar=p0_bar,
        method=method,
        x_sensor=xs,
        x_force=xf,
        damping=None if zeta is None else np.asarray(zeta),
        growth_rate=sigma_bar / tau,
        growth_frequency=abs(float(s.imag[i_max])) / tau,
        measured_growth_rate=None if meas is None else meas / tau,
        unstable=bool(unstable),
        diverged_at=stopped_at,
        p0_critical=crit,
        _phi=model.modes.shape,
        _length=L,
    )
