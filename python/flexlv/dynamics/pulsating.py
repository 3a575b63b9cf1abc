"""Pulsating thrust: Floquet stability, stability charts and the time response.

The thrust pulsates, ``T(t) = T0 + T1 cos(2 pi f t)``, and the axial load follows it (the
vehicle is axially rigid). The Ritz equations

    q'' + C q' + [K0 - T(t) (G - F)] q = 0                      (docs/theory.md, Eq. P1)

have periodic coefficients; their **Floquet multipliers** (eigenvalues of the monodromy matrix,
the state transition over one period ``1/f``) decide stability: stable when the spectral radius
``rho <= 1``, growth rate ``sigma = f ln(rho)`` otherwise (Eq. P3). ``C = diag(2 zeta_i omega_i)``
on the thrust-free modes (plus joint dashpots), ``F`` the follower matrix, or ``F - gain F_s``
under a :class:`flexlv.DirectionControl`.

The monodromy matrix is computed in the core by a fourth-order Magnus integrator with
Richardson extrapolation (Eq. P6–P7; error estimate and steps are reported).

Examples
--------
>>> import flexlv
>>> v = flexlv.Vehicle.paper_example()
>>> r = flexlv.floquet(v, thrust=1e8, amplitude=0.0, frequency=50.0)
>>> bool(r.stable), round(r.spectral_radius, 9)
(True, 1.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexlv import _core
from flexlv._progress import check_progress
from flexlv._validate import as_finite_array, as_finite_float, as_int, real_array
from flexlv._work import GridWork, check_checkpoint, check_executor, run_grid
from flexlv.dynamics.direction_control import (
    DirectionControl,
    _vehicle,
    core_model,
    model_arrays,
    real_in,
    thrust_model,
)

__all__ = [
    "FloquetResult",
    "PulsatingChart",
    "PulsatingResponse",
    "floquet",
    "principal_region_boundaries",
    "pulsating_response",
    "pulsating_stability_chart",
]

#: Most points of one chart.
MAX_CHART_POINTS = 1_000_000
#: Highest order ``j`` of the principal resonances ``2 f_k / j`` used to label a chart.
PRINCIPAL_ORDERS = 2
#: A dominant multiplier with ``|Im| <= REAL_MULTIPLIER * |mu|`` is real (a principal resonance).
REAL_MULTIPLIER = 1e-6


def _tol(tol) -> float:
    lo, hi = _core.FLOQUET_MIN_TOL, _core.FLOQUET_MAX_TOL
    return real_in("tol", tol, lo, hi, f"{lo:g} <= tol <= {hi:g}")


def _pulsation(vehicle, thrust, amplitude, frequency) -> tuple[float, float, float]:
    """(T0, T1, f) non-dimensional, after the checks in SI."""
    lim = _core.P0_LIMIT * vehicle.force_scale
    t0 = real_in("thrust", thrust, -lim, lim, f"|thrust| <= {lim:.4g} N (1e7 EI_ref/L^2)")
    t1 = real_in("amplitude", amplitude, -lim, lim, f"|amplitude| <= {lim:.4g} N (1e7 EI_ref/L^2)")
    fmax = _core.FLOQUET_MAX_FREQUENCY / vehicle.time_scale
    f = real_in("frequency", frequency, 0.0, fmax, f"0 < frequency <= {fmax:g} Hz", open_lo=True)
    return (
        vehicle.p0_nondimensional(t0, "thrust"),
        vehicle.p0_nondimensional(t1, "amplitude"),
        f * vehicle.time_scale,
    )


@dataclass(frozen=True)
class FloquetResult:
    """The Floquet multipliers of one pulsating thrust.

    Attributes
    ----------
    thrust, amplitude : float
        T0 and T1, N.
    frequency : float
        f, Hz (the period is ``1 / f``).
    multipliers : ndarray of complex
        The ``2 n_modes`` multipliers, by decreasing modulus.
    ln_rho : float
        ``ln`` of the spectral radius (exact even where ``rho`` would overflow).
    steps : int
        Magnus steps per period of the finer run.
    error_estimate : float
        The relative error estimate of the monodromy matrix (Eq. P7).
    """

    thrust: float
    amplitude: float
    frequency: float
    multipliers: np.ndarray
    ln_rho: float
    steps: int
    error_estimate: float

    @property
    def spectral_radius(self) -> float:
        """``rho = max |multiplier|``."""
        return math.exp(self.ln_rho)

    @property
    def stable(self) -> bool:
        """``ln rho <= flexlv._core.STABLE_LN_RHO`` (docs/theory.md §11.3)."""
        return self.ln_rho <= _core.STABLE_LN_RHO

    @property
    def period(self) -> float:
        """``1 / f``, s."""
        return 1.0 / self.frequency

    @property
    def growth_rate(self) -> float:
        """``sigma = f ln rho``, 1/s (Eq. P3)."""
        return self.frequency * self.ln_rho


def floquet(
    vehicle,
    thrust: float,
    amplitude: float,
    frequency: float,
    n_modes: int = 8,
    damping=None,
    control: DirectionControl | None = None,
    tol: float = _core.FLOQUET_DEFAULT_TOL,
) -> FloquetResult:
    """The Floquet multipliers of ``vehicle`` under ``T(t) = thrust + amplitude cos(2 pi frequency t)``.

    Parameters
    ----------
    vehicle : flexlv.Vehicle
    thrust, amplitude : float
        T0 and T1, N.
    frequency : float
        f, Hz (> 0).
    n_modes : int
        Ritz modes (1..100).
    damping : float or array_like, optional
        Modal damping ratio(s) on the thrust-free modes, ``C = diag(2 zeta_i omega_i)`` (plus the
        joint dashpots, which damp the vehicle either way).
    control : flexlv.DirectionControl, optional
        Direction control of the thrust (``F - gain F_s``).
    tol : float
        Relative tolerance of the monodromy matrix.

    Returns
    -------
    FloquetResult
    """
    vehicle = _vehicle(vehicle)
    t0, t1, f = _pulsation(vehicle, thrust, amplitude, frequency)
    model = thrust_model(vehicle, n_modes, damping, control)
    mult, ln_rho, steps, err = model.floquet(t0, t1, f, _tol(tol))
    return FloquetResult(
        thrust=float(thrust),
        amplitude=float(amplitude),
        frequency=float(frequency),
        multipliers=mult,
        ln_rho=ln_rho,
        steps=steps,
        error_estimate=err,
    )


# ---------------------------------------------------------------------------------------------
# resonances and Bolotin's boundaries
# ---------------------------------------------------------------------------------------------
def _static_frequencies(model: _core.ThrustModel, t0_bar: float) -> np.ndarray:
    """The undamped frequencies omega_k(T0), non-dimensional rad per unit t_bar (NaN where the
    static system is unstable)."""
    mu = model.static_mu(t0_bar)
    ok = (np.abs(mu.imag) <= 1e-9 * np.abs(mu)) & (mu.real > 0)
    return np.where(ok, np.sqrt(np.abs(mu.real)), np.nan)


def _resonances(omega: np.ndarray) -> list[tuple[str, float, str, int, int, int]]:
    """(label, frequency in cycles per t_bar, class, mode a, mode b, order) of Eq. P5."""
    out = []
    f = omega / (2 * math.pi)
    n = f.size
    for k in range(n):
        if not np.isfinite(f[k]):
            continue
        for j in range(1, PRINCIPAL_ORDERS + 1):
            cls = "principal-odd" if j % 2 else "principal-even"
            out.append((f"2f{k + 1}" + ("" if j == 1 else f"/{j}"), 2 * f[k] / j, cls, k + 1, k + 1, j))
        for l in range(k + 1, n):
            if np.isfinite(f[l]):
                out.append((f"f{k + 1}+f{l + 1}", f[k] + f[l], "sum", k + 1, l + 1, 1))
                if f[l] > f[k]:
                    out.append((f"f{l + 1}-f{k + 1}", f[l] - f[k], "difference", k + 1, l + 1, 1))
    return out


def _label(freq: np.ndarray, mult: np.ndarray, unstable: np.ndarray, static: bool, res) -> np.ndarray:
    """The resonance of each unstable point: of the class of its dominant multiplier (real
    negative: principal of odd order; real positive: even order; complex: combination) the one
    nearest in ln f (Eq. P5); "static" when T0 alone is unstable."""
    labels = np.full(freq.shape, "", dtype=object)
    if static:
        labels[unstable] = "static"
        return labels.astype(str)
    real = np.abs(mult.imag) <= REAL_MULTIPLIER * np.abs(mult)
    cls = np.where(real, np.where(mult.real < 0, "principal-odd", "principal-even"), "combination")
    for idx in zip(*np.nonzero(unstable)):
        cands = [
            r
            for r in res
            if (r[2] == cls[idx] or (cls[idx] == "combination" and r[2] in ("sum", "difference")))
        ]
        if not cands:
            labels[idx] = "unknown"
            continue
        best = min(cands, key=lambda r: abs(math.log(freq[idx] / r[1])))
        labels[idx] = best[0]
    return labels.astype(str)


def _bolotin(model: _core.ThrustModel, t0_bar: float, t1_bar: np.ndarray) -> np.ndarray:
    """Eq. P9 for every mode: the boundaries (lower, upper) of the principal regions in cycles
    per t_bar, shape ``(n_modes, len(t1_bar), 2)`` (NaN below the damping threshold)."""
    k, d, c = model.system_matrices(t0_bar)
    w2, x = np.linalg.eig(k)
    order = np.argsort(w2.real)
    w2, x = w2[order], x[:, order]
    if np.any(np.abs(w2.imag) > 1e-9 * np.abs(w2)) or np.any(w2.real <= 0):
        return np.full((k.shape[0], t1_bar.size, 2), np.nan)
    w2, x = w2.real, x.real
    xi = np.linalg.inv(x)
    dkk = np.diag(xi @ d @ x)
    w = np.sqrt(w2)
    zeta = np.diag(xi @ c @ x) / (2 * w)
    mu = np.abs(t1_bar[None, :] * dkk[:, None] / (2 * w2[:, None]))
    z = zeta[:, None]
    root = np.sqrt(np.where(mu**2 >= 4 * z**2 * (1 - z**2), mu**2 - 4 * z**2 * (1 - z**2), np.nan))
    lo = 2 * w[:, None] * np.sqrt(np.maximum(1 - 2 * z**2 - root, 0.0))
    hi = 2 * w[:, None] * np.sqrt(1 - 2 * z**2 + root)
    return np.stack([lo, hi], axis=-1) / (2 * math.pi)


def principal_region_boundaries(
    vehicle,
    thrust: float,
    amplitudes,
    n_modes: int = 8,
    damping=None,
    control: DirectionControl | None = None,
) -> np.ndarray:
    """Bolotin's first approximation of the principal regions of parametric resonance
    (docs/theory.md Eq. P8–P9): for each mode ``k`` and amplitude ``T1`` (N) the frequencies
    (lower, upper) in Hz between which the vehicle is unstable, shape
    ``(n_modes, len(amplitudes), 2)``; NaN where damping closes the region (or the static system
    at ``thrust`` is unstable)."""
    vehicle = _vehicle(vehicle)
    t0 = vehicle.p0_nondimensional(real_in("thrust", thrust), "thrust")
    a = real_array("amplitudes", amplitudes, ndim=1, scalar=True)
    model = thrust_model(vehicle, n_modes, damping, control)
    return _bolotin(model, t0, a / vehicle.force_scale) / vehicle.time_scale


# ---------------------------------------------------------------------------------------------
# the chart
# ---------------------------------------------------------------------------------------------
_FIELDS = {
    "ln_rho": "f8",
    "mult_re": "f8",
    "mult_im": "f8",
    "steps": "i8",
    "error_estimate": "f8",
    "failure": "U",
}
_FILL = {
    "ln_rho": np.nan,
    "mult_re": np.nan,
    "mult_im": np.nan,
    "steps": 0,
    "error_estimate": np.nan,
    "failure": "",
}


def compute_chart_chunk(arrays: tuple, t0: float, amps: np.ndarray, freqs: np.ndarray, tol: float) -> dict:
    """The Floquet analysis of one chunk of chart points (non-dimensional), in the core in
    parallel with the GIL released. Module level: it travels to process pools and Dask workers."""
    model = core_model(arrays)
    mult, ln_rho, steps, err, reasons = model.floquet_many(t0, amps, freqs, tol)
    return {
        "ln_rho": ln_rho,
        "mult_re": mult[:, 0].real.copy(),
        "mult_im": mult[:, 0].imag.copy(),
        "steps": steps,
        "error_estimate": err,
        "failure": np.array(reasons, dtype=str),
    }


@dataclass(frozen=True)
class PulsatingChart:
    """The Floquet stability of a vehicle over pulsation amplitude and frequency.

    Attributes
    ----------
    thrust : float
        The mean thrust T0, N.
    amplitudes, frequencies : ndarray
        The axes: T1 in N, f in Hz.
    ln_rho : ndarray
        ``ln`` of the spectral radius, shape ``(len(amplitudes), len(frequencies))`` (NaN where the
        point failed; reason in ``failure``).
    stable : ndarray of bool
    resonance : ndarray of str
        For each unstable point the resonance it belongs to (``"2f1"``, ``"2f2/2"``, ``"f1+f2"``,
        ``"f2-f1"``, ``"static"``), "" for stable points.
    dominant : ndarray of complex
        The multiplier of largest modulus.
    static_frequencies : ndarray
        The undamped frequencies at T0, Hz (NaN where the static system is unstable).
    boundaries : ndarray
        Bolotin's principal boundaries (Hz) at each amplitude, ``(n_modes, len(amplitudes), 2)``.
    """

    thrust: float
    amplitudes: np.ndarray
    frequencies: np.ndarray
    ln_rho: np.ndarray
    stable: np.ndarray
    resonance: np.ndarray
    dominant: np.ndarray
    steps: np.ndarray
    error_estimate: np.ndarray
    failure: np.ndarray
    static_frequencies: np.ndarray
    boundaries: np.ndarray
    n_modes: int
    damping: tuple | None
    control: DirectionControl | None
    resumed: int = 0
    computed: int = 0

    @property
    def spectral_radius(self) -> np.ndarray:
        """``rho = exp(ln_rho)``."""
        return np.exp(self.ln_rho)

    def to_xarray(self):
        """A labelled ``xarray.Dataset`` with the dimensions ``amplitude`` and ``frequency``."""
        import xarray as xr

        dims = ("amplitude", "frequency")
        attrs = {
            "thrust": self.thrust,
            "n_modes": self.n_modes,
            "damping": "none" if self.damping is None else list(self.damping),
            "control": "none"
            if self.control is None
            else f"gain={self.control.gain:g}, sensor_x={self.control.sensor_x:g}",
        }
        return xr.Dataset(
            {
                "spectral_radius": (dims, self.spectral_radius),
                "ln_rho": (dims, self.ln_rho),
                "growth_rate": (dims, self.ln_rho * self.frequencies[None, :], {"units": "1/s"}),
                "stable": (dims, self.stable),
                "resonance": (dims, self.resonance),
                "steps": (dims, self.steps),
                "error_estimate": (dims, self.error_estimate),
                "failure": (dims, self.failure),
                "static_frequency": ("mode", self.static_frequencies, {"units": "Hz"}),
                "bolotin_lower": (("mode", "amplitude"), self.boundaries[..., 0], {"units": "Hz"}),
                "bolotin_upper": (("mode", "amplitude"), self.boundaries[..., 1], {"units": "Hz"}),
            },
            coords={
                "amplitude": (
                    "amplitude",
                    self.amplitudes,
                    {"units": "N", "long_name": "thrust amplitude T1"},
                ),
                "frequency": (
                    "frequency",
                    self.frequencies,
                    {"units": "Hz", "long_name": "pulsation frequency f"},
                ),
                "mode": ("mode", np.arange(1, self.n_modes + 1)),
            },
            attrs=attrs,
        )

    def plot(self, ax=None, boundaries: bool = True, modes=None):
        """The spectral radius over (f, T1), stable points blank, with Bolotin's principal
        boundaries (Eq. P9) of ``modes`` (1-based; default: those whose tip is on the chart)
        drawn over it; returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(7.0, 4.4))
        growth = np.where(self.stable, np.nan, self.ln_rho)
        mesh = ax.pcolormesh(self.frequencies, self.amplitudes, growth, shading="nearest", cmap="magma_r")
        plt.colorbar(mesh, ax=ax, label="ln ρ per period (unstable points)")
        if boundaries:
            lo, hi = self.frequencies.min(), self.frequencies.max()
            ks = (
                [k for k in range(self.n_modes) if lo <= 2 * self.static_frequencies[k] <= hi]
                if modes is None
                else [int(m) - 1 for m in modes]
            )
            for k in ks:
                b = self.boundaries[k]
                kw = {"color": "tab:cyan", "lw": 1.2}
                ax.plot(
                    b[:, 0],
                    self.amplitudes,
                    **kw,
                    label="Bolotin, first approximation" if k == ks[0] else None,
                )
                ax.plot(b[:, 1], self.amplitudes, **kw)
            if ks:
                ax.legend(loc="upper right", fontsize="small")
            ax.set_xlim(lo, hi)
        ax.set_xlabel("pulsation frequency f (Hz)")
        ax.set_ylabel("thrust amplitude T1 (N)")
        ax.set_title(f"Floquet stability, T0 = {self.thrust:.4g} N")
        return ax


def pulsating_stability_chart(
    vehicle,
    thrust: float,
    amplitudes,
    frequencies,
    n_modes: int = 8,
    damping=None,
    control: DirectionControl | None = None,
    tol: float = _core.FLOQUET_DEFAULT_TOL,
    executor=None,
    progress="auto",
    checkpoint=None,
    chunk_size: int | None = None,
) -> PulsatingChart:
    """The Floquet stability of ``vehicle`` on the grid ``amplitudes`` (T1, N) × ``frequencies``
    (f, Hz) at the mean thrust ``thrust`` (N).

    Each point is :func:`floquet` (same arguments ``n_modes``, ``damping``, ``control``, ``tol``).
    The points run in chunks in the core, in parallel with the GIL released; ``executor``,
    ``progress``, ``checkpoint`` and ``chunk_size`` as for :func:`flexlv.vehicle_stability_map`
    (Ctrl-C stops within a fraction of a second and keeps the finished chunks in the checkpoint).

    Returns
    -------
    PulsatingChart
        With the resonance of each unstable point and Bolotin's boundaries.
    """
    vehicle = _vehicle(vehicle)
    t0 = vehicle.p0_nondimensional(real_in("thrust", thrust), "thrust")
    amps = real_array("amplitudes", amplitudes, ndim=1, scalar=True)
    fmax = _core.FLOQUET_MAX_FREQUENCY / vehicle.time_scale
    freqs = real_array(
        "frequencies", frequencies, ndim=1, lo=0.0, hi=fmax, allowed=f"0 < f <= {fmax:g} Hz", scalar=True
    )
    if amps.size == 0 or freqs.size == 0 or np.any(freqs == 0):
        raise ValueError("amplitudes and frequencies must not be empty, and every frequency > 0")
    total = amps.size * freqs.size
    if total > MAX_CHART_POINTS:
        raise ValueError(f"the chart has {total} points; allowed: <= {MAX_CHART_POINTS}")
    tl = _tol(tol)
    cs = None if chunk_size is None else as_int("chunk_size", chunk_size, 1, MAX_CHART_POINTS)
    check_executor(executor)
    check_progress(progress)
    ckpt = check_checkpoint(checkpoint)
    arrays = model_arrays(vehicle, n_modes, damping, control)
    model = core_model(arrays)
    n = model.n
    a_bar = np.repeat(amps, freqs.size) / vehicle.force_scale
    f_bar = np.tile(freqs, amps.size) * vehicle.time_scale

    def arguments(s: int, e: int) -> tuple:
        return arrays, t0, a_bar[s:e].copy(), f_bar[s:e].copy(), tl

    import hashlib
    import json

    key = hashlib.sha256(
        json.dumps(
            [
                repr(vehicle),
                float(thrust),
                amps.tolist(),
                freqs.tolist(),
                n,
                repr(damping),
                repr(control),
                tl,
                [np.asarray(a).tolist() for a in arrays[:4]],
            ]
        ).encode()
    ).hexdigest()
    run = run_grid(
        GridWork(
            compute=compute_chart_chunk,
            arguments=arguments,
            total=total,
            fields=_FIELDS,
            fill=_FILL,
        ),
        executor=executor,
        progress=progress,
        checkpoint=ckpt,
        header={"key": key, "kind": "pulsating chart"},
        chunk_size=cs,
        max_chunk=256,
        unit="point",
        desc="pulsating stability chart",
    )
    shape = (amps.size, freqs.size)
    a = run.arrays
    ln_rho = a["ln_rho"].reshape(shape)
    dominant = (a["mult_re"] + 1j * a["mult_im"]).reshape(shape)
    stable = np.asarray(ln_rho <= _core.STABLE_LN_RHO)
    unstable = np.isfinite(ln_rho) & ~stable
    omega = _static_frequencies(model, t0)
    static = bool(np.max(model.static_eigenvalues(t0).real) > _core.STABLE_LN_RHO * 1e-3)
    fgrid = np.broadcast_to(f_bar.reshape(shape), shape)
    resonance = _label(fgrid, dominant, unstable, static, _resonances(omega))
    zeta = None
    if damping is not None:
        from flexlv.dynamics.vehicle import _damping_list

        zeta = tuple(_damping_list(damping, n) or ())
    return PulsatingChart(
        thrust=float(thrust),
        amplitudes=amps,
        frequencies=freqs,
        ln_rho=ln_rho,
        stable=stable,
        resonance=resonance,
        dominant=dominant,
        steps=a["steps"].reshape(shape),
        error_estimate=a["error_estimate"].reshape(shape),
        failure=a["failure"].reshape(shape),
        static_frequencies=omega / (2 * math.pi) / vehicle.time_scale,
        boundaries=_bolotin(model, t0, amps / vehicle.force_scale) / vehicle.time_scale,
        n_modes=n,
        damping=zeta,
        control=control,
        resumed=run.resumed,
        computed=run.computed,
    )


# ---------------------------------------------------------------------------------------------
# the time response
# ---------------------------------------------------------------------------------------------
#: Steps per call of the core in :func:`pulsating_response` (Ctrl-C is seen between calls).
RESPONSE_CHUNK_STEPS = 20_000


@dataclass(frozen=True)
class PulsatingResponse:
    """The response under the pulsating thrust, sampled once every ``stride`` steps.

    Attributes
    ----------
    t : ndarray
        Times, s.
    q, qdot : ndarray
        Modal coordinates and their rates (1/s), shape ``(len(t), n_modes)``.
    frequency : float
        The pulsation frequency, Hz.
    diverged_at : float or None
        The time the state left the divergence bound, s.
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    frequency: float
    omega1: float
    method: str
    diverged_at: float | None

    def amplitude(self) -> np.ndarray:
        """``sqrt(|q|^2 + |qdot / omega_1|^2)`` at each sample (a norm of the state)."""
        return np.sqrt(np.sum(self.q**2, axis=1) + np.sum((self.qdot / self.omega1) ** 2, axis=1))

    def growth_rate(self, skip: float = 0.5) -> float:
        """The growth rate, 1/s: the least-squares slope of ``ln amplitude`` at the whole periods
        after the first ``skip`` fraction of the run (the transient)."""
        period = 1.0 / self.frequency
        n = np.round(self.t / period)
        at = np.isclose(self.t, n * period, rtol=0, atol=1e-9 * period)
        t, a = self.t[at], self.amplitude()[at]
        keep = t >= t[0] + skip * (t[-1] - t[0])
        if keep.sum() < 2:
            raise ValueError("growth_rate: fewer than two whole periods after the transient")
        return float(np.polyfit(t[keep], np.log(a[keep]), 1)[0])

    def plot(self, ax=None):
        """The state amplitude against time (log scale); returns the axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(figsize=(6.4, 3.6))
        ax.semilogy(self.t, self.amplitude())
        ax.set_xlabel("t (s)")
        ax.set_ylabel("state amplitude")
        ax.set_title(f"response under the pulsating thrust ({self.method})")
        return ax


def pulsating_response(
    vehicle,
    thrust: float,
    amplitude: float,
    frequency: float,
    periods: int = 20,
    steps_per_period: int = 200,
    method: str = "rk4",
    n_modes: int = 8,
    damping=None,
    control: DirectionControl | None = None,
    initial=None,
    stride: int | None = None,
    divergence_bound: float = 1e100,
) -> PulsatingResponse:
    """The response of Eq. P1 under ``T(t) = thrust + amplitude cos(2 pi frequency t)`` over
    ``periods`` periods, ``steps_per_period`` fixed steps each, by ``"rk4"`` or ``"newmark"``
    (average acceleration, its effective matrix factored at every step: Eq. P10).

    ``initial = (q0, qdot0)`` in modal coordinates (qdot in 1/s); default ``q0 = 1e-6`` in every
    mode at rest. ``stride`` (default ``steps_per_period``: once per period) thins the samples.
    The run goes to the core in pieces, so Ctrl-C stops it within a fraction of a second.
    """
    vehicle = _vehicle(vehicle)
    t0, t1, f = _pulsation(vehicle, thrust, amplitude, frequency)
    if method not in ("rk4", "newmark"):
        raise ValueError(f"method must be 'rk4' or 'newmark', got {method!r}")
    per = as_int("periods", periods, 1, 1_000_000)
    spp = as_int("steps_per_period", steps_per_period, 4, 1_000_000)
    st = spp if stride is None else as_int("stride", stride, 1, per * spp)
    bound = as_finite_float(
        "divergence_bound", divergence_bound, 0.0, allowed="0 < divergence_bound", open_lo=True
    )
    model = thrust_model(vehicle, n_modes, damping, control)
    n = model.n
    tau = vehicle.time_scale
    if initial is None:
        q0, v0 = np.full(n, 1e-6), np.zeros(n)
    else:
        q0 = as_finite_array("initial[0]", initial[0], ndim=1)
        v0 = as_finite_array("initial[1]", initial[1], ndim=1) * tau
        if q0.shape != (n,) or v0.shape != (n,):
            raise ValueError(f"initial: needs (q0, qdot0) with {n} values each")
    dt = 1.0 / f / spp
    total = per * spp
    chunk = max(st, (RESPONSE_CHUNK_STEPS // st) * st)
    ts, qs, vs = [np.array([0.0])], [q0[None, :]], [v0[None, :]]
    diverged = None
    done = 0
    q, v = q0, v0
    while done < total and diverged is None:
        steps = min(chunk, total - done)
        t, qq, vv, dv = model.response(t0, t1, f, list(q), list(v), done * dt, dt, steps, 1, method, bound)
        q, v = qq[-1], vv[-1]
        k = np.arange(1, len(t))
        sel = (done + k) % st == 0
        ts.append(t[1:][sel])
        qs.append(qq[1:][sel])
        vs.append(vv[1:][sel])
        diverged = dv
        done += steps
    return PulsatingResponse(
        t=np.concatenate(ts) * tau,
        q=np.concatenate(qs),
        qdot=np.concatenate(vs) / tau,
        frequency=float(frequency),
        omega1=float(vehicle.model(n).modes.lam[0] ** 2) / tau,
        method=method,
        diverged_at=None if diverged is None else diverged * tau,
    )
