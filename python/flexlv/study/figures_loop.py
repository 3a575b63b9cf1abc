"""Figures 13–16 of the paper and the loop's linear analysis, for ``flexlv paper``.

:func:`figures_closed_loop` runs the default :class:`flexlv.PitchLoop` on the paper's vehicle
(l1 = 0.2, kr = ks = 3000, IMU at 0.2·L1, ζ = 0.5 %) and writes

* ``fig13_overcritical.png`` — P0 = 109.3 EI/L² (the paper's P0cr, above the damped P0cr): the
  IMU slope and the actuator angle grow, the actuator saturates, the run diverges;
* ``fig14_frequency_estimate.png`` — the FRLS estimate at P0 = P0cr,damped − 1 EI/L²;
* ``fig15_actuator.png`` / ``fig16_imu.png`` — actuator angle and IMU bending slope with and
  without the adaptive notch at the same P0;
* ``fig_loop_linear_analysis.png`` — the worst closed-loop bending growth rate and its frequency
  versus P0, with and without the notch.

:func:`figures_margins` writes the frequency-domain margins (``fig_margins.png`` against P0 with
and without the notch, ``fig_nichols.png`` at the loop's operating point, phase wrapped to [−360°, 0°), and
``fig_ascent_margins.png`` along the example ascent with a physical thrust, :func:`physical_ascent`). The loop takes thrusts in N; the figures quote them in EI/L² as the
paper does.

Beside the PNGs, the data each figure is drawn from as labelled NetCDF
(:mod:`flexlv.study.figure_data`): ``fig13_overcritical.nc``, ``fig14-16_loop_response.nc``
(the runs without and with the adaptive notch, their bending band), ``fig_loop_linear_analysis.nc``,
``fig_margins.nc``, ``fig_nichols.nc`` (the open-loop response at the operating point) and
``fig_ascent_margins.nc``; each function lists its files under ``data``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from flexlv.control._params import finish_axes
from flexlv.control.frequency import bending_peaks, response_grid
from flexlv.control.loop import PitchLoop
from flexlv.control.response import bending_band
from flexlv.study import figure_data

__all__ = [
    "figures_closed_loop",
    "figures_margins",
    "physical_ascent",
    "plot_ascent",
    "plot_margins",
    "plot_nichols",
    "unwrap_runs",
    "wrap_phase",
]


def _labelled(ax, xlabel: str, ylabel: str, title: str) -> None:
    """Axis labels, title, legend and a light grid on ``ax``."""
    ax.set(xlabel=xlabel, ylabel=ylabel, title=title)
    ax.legend()
    ax.grid(True, alpha=0.3)


def figures_closed_loop(out_dir, loop: PitchLoop | None = None, t_end: float = 6.0) -> dict:
    """Write Figs. 13–16 and the linear-analysis figure into ``out_dir``; return the summary.

    Returns
    -------
    dict
        ``actuator_rms_reduction_db``: 20·log10 of the RMS of the actuator deflection in the
        bending band (:func:`flexlv.control.response.bending_band`: 4th-order Butterworth high-pass at 5 Hz,
        zero phase) over the second half of the run, without / with the adaptive notch, at
        P0 = P0cr − 1 (damped P0cr). ``frequency_estimate_error``: |f̂_final / f_b − 1| with f_b
        the dominant bending frequency of the eigen-analysis at that P0. Also the P0 values, the
        onset of control–structure instability, growth rates, and the figure file names.
    """
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    loop = loop or PitchLoop()
    S = loop.vehicle.force_scale  # EI/L² [N]
    pcr = loop.critical_thrust() / S
    pcr_undamped = PitchLoop(loop.vehicle, damping=0.0).critical_thrust() / S
    p0 = pcr - 1.0
    ref = math.radians(0.2)
    growth_off, fb = loop.dominant_bending(p0 * S)
    off = loop.simulate(p0 * S, t_end=t_end, notch=None, reference=ref)
    on = loop.simulate(p0 * S, t_end=t_end, notch="adaptive", reference=ref)
    p_over = 109.3
    over = loop.simulate(p_over * S, t_end=2.0, notch=None, reference=ref)
    assert on.notch_frequency is not None  # the adaptive run records its notch
    files = {}

    # Fig. 13: over-critical
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    ax[0].plot(over.time, over.theta_b, lw=0.8)
    ax[0].set_ylabel("IMU slope θb [rad]")
    ax[0].set_title(
        f"Fig. 13 — P0 = {p_over} EI/L² (damped P0cr = {pcr:.2f}): "
        + (f"diverged at t = {over.diverged_at:.2f} s" if over.diverged else "bounded")
    )
    ax[1].plot(over.time, np.degrees(over.delta), lw=0.8)
    ax[1].axhline(math.degrees(loop.deflection_limit), color="r", ls="--", lw=0.6)
    ax[1].axhline(-math.degrees(loop.deflection_limit), color="r", ls="--", lw=0.6)
    ax[1].set_ylabel("actuator δp [deg]")
    finish_axes(ax, "time [s]", legend=())
    files["fig13"] = _save(fig, out / "fig13_overcritical.png")

    # Fig. 14: frequency estimate
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(on.time, on.notch_frequency, lw=1.0, label="FRLS estimate")
    ax.axhline(fb, color="k", ls="--", lw=0.8, label=f"dominant bending {fb:.2f} Hz")
    ax.fill_between(on.time, 0.99 * fb, 1.01 * fb, color="g", alpha=0.15, label="±1 %")
    ax.set_ylim(0.5 * fb, 1.5 * fb)
    _labelled(ax, "time [s]", "frequency [Hz]", f"Fig. 14 — adaptive notch, P0 = {p0:.2f} EI/L²")
    files["fig14"] = _save(fig, out / "fig14_frequency_estimate.png")

    # Fig. 15: actuator with / without
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    for r, lab in ((off, "without notch"), (on, "adaptive notch")):
        ax[0].plot(r.time, np.degrees(r.delta), lw=0.7, label=lab)
        ax[1].plot(r.time, np.degrees(bending_band(r.delta, r.fs)), lw=0.7, label=lab)
    ax[0].set_ylabel("actuator δp [deg]")
    ax[1].set_ylabel("bending band of δp [deg]")
    ax[0].set_title(f"Fig. 15 — actuator, P0 = {p0:.2f} EI/L²")
    finish_axes(ax, "time [s]", fontsize=8)
    files["fig15"] = _save(fig, out / "fig15_actuator.png")

    # Fig. 16: IMU slope with / without
    fig, ax = plt.subplots(figsize=(7, 4))
    for r, lab in ((off, "without notch"), (on, "adaptive notch")):
        ax.plot(r.time, bending_band(r.theta_b, r.fs), lw=0.7, label=lab)
    _labelled(
        ax, "time [s]", "IMU bending slope θb [rad]", f"Fig. 16 — IMU bending vibration, P0 = {p0:.2f} EI/L²"
    )
    files["fig16"] = _save(fig, out / "fig16_imu.png")

    # linear analysis versus P0
    p0s = np.unique(np.concatenate([np.linspace(0.0, 100.0, 41), np.linspace(95.0, pcr + 1.0, 41)]))
    la_off = loop.linear_analysis(p0s * S, notch=None)
    la_on = loop.linear_analysis(p0s * S, notch="adaptive")
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    la_off.plot(ax, label="without notch")
    la_on.plot(ax, label="notch at the bending frequency")
    ax[0].plot(p0s * S, la_off.structural_growth_rate, "k:", lw=0.8, label="structure alone")
    for a in ax:
        a.axvline(pcr * S, color="r", ls="--", lw=0.6)
    ax[0].set_ylim(-5, 5)
    ax[0].legend(fontsize=8)
    ax[0].set_title(f"Closed-loop eigenvalues vs P0 (damped P0cr = {pcr:.2f}, red)")
    files["fig_loop_linear"] = _save(fig, out / "fig_loop_linear_analysis.png")

    params = {**figure_data.loop_attrs(loop), "thrust_unit_n": S, "reference_rad": ref}
    data = [
        figure_data.write(
            figure_data.loop_response_dataset(
                {"none": over}, title="Fig. 13: the loop above the damped critical thrust", **params
            ),
            out / "fig13_overcritical.nc",
        ),
        figure_data.write(
            figure_data.loop_response_dataset(
                {"none": off, "adaptive": on},
                title="Figs. 14-16: the loop without and with the adaptive notch",
                band=bending_band,
                **params,
            ),
            out / "fig14-16_loop_response.nc",
        ),
        figure_data.write(
            figure_data.linear_analysis_dataset(
                {"none": la_off, "adaptive": la_on}, p0cr_damped_n=pcr * S, **params
            ),
            out / "fig_loop_linear_analysis.nc",
        ),
    ]
    rms_off, rms_on = off.bending_rms(), on.bending_rms()
    f_on = on.notch_frequency
    err = np.abs(f_on / fb - 1.0)
    bad = np.nonzero(err > 0.01)[0]
    t_1pct = (
        0.0 if bad.size == 0 else (float(on.time[bad[-1] + 1]) if bad[-1] + 1 < len(on.time) else math.inf)
    )
    return {
        "actuator_rms_reduction_db": float(20.0 * np.log10(rms_off / rms_on)),
        "frequency_estimate_error": float(abs(f_on[-1] / fb - 1.0)),
        "loop_p0": float(p0),
        "loop_p0_critical_damped": float(pcr),
        "loop_p0_critical_undamped": float(pcr_undamped),
        "loop_unstable_from_p0": float(la_off.unstable_from() / S),
        "loop_unstable_with_notch_from_p0": float(la_on.unstable_from() / S),
        "loop_thrust_unit_n": float(S),
        "bending_frequency_hz": float(fb),
        "bending_growth_without_notch": float(growth_off),
        "bending_growth_with_notch": float(la_on.growth_rate[np.argmin(np.abs(p0s - p0))]),
        "frequency_estimate_final_hz": float(f_on[-1]),
        "frequency_within_1pct_after_s": t_1pct,
        "actuator_bending_rms_without_rad": float(rms_off),
        "actuator_bending_rms_with_rad": float(rms_on),
        "overcritical_p0": p_over,
        "overcritical_diverged_at_s": None if over.diverged_at is None else float(over.diverged_at),
        "overcritical_actuator_saturated": bool(over.saturated),
        "loop": repr(loop),
        "figures": files,
        "data": data,
    }


#: The ascent figure's thrust: lift-off thrust-to-weight ratio and vacuum-to-sea-level thrust ratio.
ASCENT_THRUST_TO_WEIGHT = 1.5
ASCENT_VACUUM_THRUST_RATIO = 1.1
_G0 = 9.80665  # standard gravity, m/s²
_SCALE_HEIGHT = 7200.0  # m, the exponential atmosphere of example_ascent_points


def physical_ascent(vehicle, n_points: int = 7) -> tuple:
    """The example ascent (:func:`flexlv.control.example_ascent_points`: mass, air speed, dynamic
    pressure and rigid coefficients) with a thrust a vehicle of that mass can have.

    ``example_ascent_points`` sweeps the thrust from 0.34 to 0.56 P0cr to show the approach to the
    critical load (about 10 GN for the paper's 30 t, 20 m vehicle — an acceleration of 10⁴ g). Here
    the thrust is ``T(t) = T_sl (1 + (r_vac − 1)(1 − e^{−h/H}))`` with ``T_sl`` = 1.5 × the lift-off
    weight (:data:`ASCENT_THRUST_TO_WEIGHT`), ``r_vac`` = 1.1 (:data:`ASCENT_VACUUM_THRUST_RATIO`),
    the altitude ``h = V t / 2`` and scale height ``H`` = 7.2 km of ``example_ascent_points``: about 0.44 to
    0.48 MN, some 2·10⁻⁵ of P0cr, so the margins along it follow the flight condition.
    """
    import dataclasses

    from flexlv.control import example_ascent_points

    points = example_ascent_points(vehicle, n_points=n_points)
    t_sl = ASCENT_THRUST_TO_WEIGHT * points[0].mass * _G0
    out = []
    for pt in points:
        h = 0.5 * pt.speed * pt.time
        thrust = t_sl * (1.0 + (ASCENT_VACUUM_THRUST_RATIO - 1.0) * (1.0 - math.exp(-h / _SCALE_HEIGHT)))
        out.append(dataclasses.replace(pt, thrust=float(thrust)))
    return tuple(out)


def wrap_phase(deg, centre: float = -180.0) -> np.ndarray:
    """Phases [deg] wrapped into the fixed window ``[centre − 180°, centre + 180°)``."""
    d = np.asarray(deg, dtype=float)
    return (d - centre + 180.0) % 360.0 + centre - 180.0


def unwrap_runs(deg, valid) -> np.ndarray:
    """Phase-like values [deg] unwrapped (360° period) along each run of consecutive ``valid``
    points, each run shifted by a whole turn so that its first point lies in (−180°, 180°];
    NaN elsewhere (so a plotted line breaks between runs)."""
    d = np.asarray(deg, dtype=float)
    ok = np.asarray(valid, dtype=bool) & np.isfinite(d)
    out = np.full(d.shape, np.nan)
    i = 0
    while i < d.size:
        if not ok[i]:
            i += 1
            continue
        j = i
        while j < d.size and ok[j]:
            j += 1
        run = np.unwrap(d[i:j], period=360.0)
        out[i:j] = run - 360.0 * np.ceil((run[0] - 180.0) / 360.0)
        i = j
    return out


def _breaks(x: np.ndarray, jump: float) -> np.ndarray:
    """``x`` with NaN where consecutive values jump by more than ``jump`` (a wrapped curve)."""
    x = np.asarray(x, dtype=float).copy()
    cut = np.nonzero(np.abs(np.diff(x)) > jump)[0]
    x[cut + 1] = np.nan  # drops one sample at each wrap: the line is not drawn across the window
    return x


def plot_margins(ax, m, thrust_unit: float, label: str, color: str, modes: int = 1) -> None:
    """The margins figure's four panels for one :class:`flexlv.LoopMargins`: rigid gain margins,
    rigid phase margin, bending phase margins (phase-stabilised points, unwrapped along P0) and
    bending gain margins (gain-stabilised points), against P0 in units of ``thrust_unit``."""
    p = np.asarray(m.p0) / thrust_unit
    ax[0].plot(p, m.gain_margin_db, "-", color=color, label=f"upper, {label}")
    ax[0].plot(p, m.lower_gain_margin_db, "--", color=color, label=f"lower, {label}")
    ax[1].plot(p, m.phase_margin_deg, "-", color=color, label=label)
    styles = ("-", "--", ":")
    for k in range(min(modes, m.n_modes)):
        ph = np.asarray(m.phase_stabilised[:, k])
        ax[2].plot(
            p,
            unwrap_runs(m.mode_margin[:, k], ph),
            styles[k % 3],
            color=color,
            label=f"mode {k + 1}, {label}",
        )
        ax[3].plot(
            p,
            np.where(~ph, m.mode_margin[:, k], np.nan),
            styles[k % 3],
            color=color,
            label=f"mode {k + 1}, {label}",
        )


def _finish_margins(ax, m, thrust_unit: float, pcr: float) -> None:
    c = m.criteria
    for y in (c.rigid_gain_db, -c.rigid_gain_db):
        ax[0].axhline(y, color="k", ls=":", lw=0.8)
    ax[1].axhline(c.rigid_phase_deg, color="k", ls=":", lw=0.8)
    ax[2].axhline(c.bending_phase_deg, color="k", ls=":", lw=0.8)
    ax[2].axhline(-c.bending_phase_deg, color="k", ls=":", lw=0.8)
    ax[3].axhline(c.bending_gain_db, color="k", ls=":", lw=0.8)
    ax[0].set_ylabel("rigid gain\nmargin [dB]")
    ax[1].set_ylabel("rigid phase\nmargin [deg]")
    ax[2].set_ylabel("bending phase\nmargin [deg]")
    ax[3].set_ylabel("bending gain\nmargin [dB]")
    ax[3].set_xlabel("thrust P0 [GN]" if thrust_unit == 1e9 else "thrust P0 [N]")
    for a in ax:
        a.axvline(pcr, color="r", ls="--", lw=0.6)
        a.grid(True, alpha=0.3)
        a.legend(fontsize=7, loc="best")


def plot_nichols(ax, loop, p0: float, notch: str | None, m) -> None:
    """Nichols chart of ``loop``'s open loop at ``p0`` [N] with its phase wrapped into
    [−360°, 0°) (one critical point, −180° at 0 dB), each bending peak marked and labelled in a
    column to the right of the axes (labels ordered by gain, so they never overprint);
    ``m``: ``loop.margins([p0], notch)``."""
    f = response_grid(loop, m)
    nf = None if m.notch is None else float(m.notch_frequency[0])
    L = loop.frequency_response(p0, f, notch=m.notch, notch_frequency=nf)
    ok = np.isfinite(L) & (L != 0)
    f, L = f[ok], L[ok]
    phase = wrap_phase(np.degrees(np.angle(L)))
    gain = 20 * np.log10(np.abs(L))
    ax.plot(_breaks(phase, 180.0), gain, lw=0.9, color="C0")
    ax.plot(-180.0, 0.0, "r+", ms=12, mew=1.5)
    ax.set_xlim(-360.0, 0.0)
    ax.set_xticks(np.arange(-360.0, 1.0, 45.0))
    marks = []
    for k, fp, i, kind, unit in bending_peaks(m, f):
        text = f"mode {k + 1}, {fp:.1f} Hz: {kind}-stabilised, {m.mode_margin[0, k]:.1f} {unit}"
        marks.append((gain[i], phase[i], text))
    marks.sort(key=lambda x: -x[0])
    for j, (g, ph, text) in enumerate(marks):
        ax.plot(ph, g, "ko", ms=3)
        y = 1.0 - (j + 0.5) / max(len(marks), 1)
        ax.annotate(
            text,
            (ph, g),
            xytext=(1.03, y),
            textcoords="axes fraction",
            fontsize=7,
            va="center",
            arrowprops=dict(arrowstyle="-", lw=0.4, color="0.5"),
            annotation_clip=False,
        )
    ax.set_xlabel("open-loop phase [deg], wrapped to [−360°, 0°)")
    ax.set_ylabel("open-loop gain [dB]")
    gm = m.gain_margin_db[0]
    ax.set_title(
        f"{'without notch' if notch is None else 'notch at the bending frequency'}: "
        f"GM {'none' if not np.isfinite(gm) else f'{gm:.1f} dB'}, lower GM {m.lower_gain_margin_db[0]:.1f} dB, "
        f"PM {m.phase_margin_deg[0]:.1f}°",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)


def plot_ascent(axs, asc) -> None:
    """Thrust [kN] and dynamic pressure [kPa], rigid margins and the first bending modes'
    margins along an :class:`flexlv.AscentMargins` (frozen-time points)."""
    t = np.array([p.time for p in asc.points])
    thrust_kn = np.array([p.thrust for p in asc.points]) / 1e3
    axs[0].plot(t, thrust_kn, "C1-o", ms=3, label="thrust [kN]")
    axs[0].set_ylabel("thrust [kN]")
    axs[0].set_ylim(0.0, 1.15 * thrust_kn.max())
    q = axs[0].twinx()
    q.plot(t, [p.dynamic_pressure / 1e3 for p in asc.points], "k--", label="dynamic pressure [kPa]")
    q.set_ylabel("dynamic pressure q̄ [kPa]")
    q.set_ylim(bottom=0.0)
    h0, l0 = axs[0].get_legend_handles_labels()
    h1, l1 = q.get_legend_handles_labels()
    axs[0].legend(h0 + h1, l0 + l1, fontsize=7, loc="lower right")
    axs[1].plot(t, [m.gain_margin_db[0] for m in asc.margins], "o-", label="upper GM [dB]")
    axs[1].plot(t, [m.lower_gain_margin_db[0] for m in asc.margins], "s--", label="lower GM [dB]")
    axs[1].plot(t, [m.phase_margin_deg[0] for m in asc.margins], "^-", label="PM [deg]")
    axs[1].set_ylabel("rigid margins")
    axs[1].legend(fontsize=7)
    n = asc.margins[0].n_modes
    for k in range(min(3, n)):
        ph = np.array([bool(m.phase_stabilised[0, k]) for m in asc.margins])
        v = np.array([float(m.mode_margin[0, k]) for m in asc.margins])
        axs[2].plot(t, unwrap_runs(v, ph), "o-", color=f"C{k}", label=f"mode {k + 1} phase [deg]")
        axs[2].plot(t, np.where(~ph, v, np.nan), "s--", color=f"C{k}", label=f"mode {k + 1} gain [dB]")
    axs[2].axhline(0.0, color="k", lw=0.6)
    axs[2].set_ylabel("bending margins\n[deg or dB]")
    axs[2].set_xlabel("flight time [s]")
    axs[2].legend(fontsize=7, ncol=2)
    for a in axs:
        a.grid(True, alpha=0.3)


def figures_margins(out_dir, loop: PitchLoop | None = None, n_p0: int = 100) -> dict:
    """Write the margin chart against P0 (with and without the notch), the Nichols chart at the
    loop's operating point (P0 = P0cr,damped − 1 EI/L², without and with the notch) and the
    margins along a physically scaled example ascent (:func:`physical_ascent`); return the margins
    as a plain summary dict.

    Returns
    -------
    dict
        ``margins_operating_point`` (rigid gain, lower gain, phase and delay margins and the
        first bending mode's stabilisation and margin, with and without the notch), the P0 in
        EI/L² where the closed loop goes unstable without and with the notch on the chart's grid,
        the ascent table, and the figure file names.
    """
    import matplotlib.pyplot as plt

    from flexlv.control import ascent_margins

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    loop = loop or PitchLoop()
    S = loop.vehicle.force_scale
    pcr = loop.critical_thrust() / S
    p0s = np.linspace(0.0, pcr - 0.05, n_p0)
    m_off = loop.margins(p0s * S, notch=None)
    m_on = loop.margins(p0s * S, notch="adaptive")
    files = {}
    fig, ax = plt.subplots(4, 1, sharex=True, figsize=(7, 9.5))
    plot_margins(ax, m_off, 1e9, "without notch", "C0")
    plot_margins(ax, m_on, 1e9, "notch at the bending frequency", "C1")
    _finish_margins(ax, m_off, 1e9, pcr * S / 1e9)
    ax[0].set_title(
        f"Stability margins vs thrust (damped P0cr = {pcr:.2f} EI/L² = {pcr * S / 1e9:.2f} GN, red)",
        fontsize=9,
    )
    files["fig_margins"] = _save(fig, out / "fig_margins.png")

    p_op = pcr - 1.0
    op = {
        "none": loop.margins([p_op * S], notch=None),
        "adaptive": loop.margins([p_op * S], notch="adaptive"),
    }
    fig, ax = plt.subplots(2, 1, figsize=(10, 11))
    plot_nichols(ax[0], loop, p_op * S, None, op["none"])
    plot_nichols(ax[1], loop, p_op * S, "adaptive", op["adaptive"])
    fig.suptitle(
        f"Nichols chart of the open loop at P0 = {p_op:.2f} EI/L² = {p_op * S / 1e9:.2f} GN", fontsize=10
    )
    fig.subplots_adjust(left=0.09, right=0.62, hspace=0.3, top=0.93, bottom=0.06)
    files["fig_nichols"] = _save(fig, out / "fig_nichols.png", tight=False)

    params = {**figure_data.loop_attrs(loop), "thrust_unit_n": S, "p0cr_damped_n": pcr * S}
    data = [
        figure_data.write(
            figure_data.margins_dataset({"none": m_off, "adaptive": m_on}, **params), out / "fig_margins.nc"
        )
    ]
    nyq = loop.fs / 2
    peaks = [
        float(m.peak_frequency_hz[0, k])
        for m in op.values()
        for k in range(m.n_modes)
        if np.isfinite(m.peak_frequency_hz[0, k])
    ]
    grid = np.unique(np.concatenate([np.geomspace(1e-3, nyq * (1 - 1e-9), 4000), peaks]))
    responses = {
        k: loop.frequency_response(
            p_op * S,
            grid,
            notch=m.notch,
            notch_frequency=None if m.notch is None else float(m.notch_frequency[0]),
        )
        for k, m in op.items()
    }
    data.append(
        figure_data.write(
            figure_data.frequency_response_dataset(grid, responses, op, **params), out / "fig_nichols.nc"
        )
    )

    asc = ascent_margins(physical_ascent(loop.vehicle), vehicle=loop.vehicle)
    fig = plt.figure(figsize=(7, 8))
    axs = fig.subplots(3, 1, sharex=True)
    plot_ascent(axs, asc)
    axs[0].set_title(
        f"Margins along the example ascent (lift-off T/W = {ASCENT_THRUST_TO_WEIGHT:g}, "
        f"{asc.points[0].mass / 1e3:.0f} t)",
        fontsize=9,
    )
    files["fig_ascent_margins"] = _save(fig, out / "fig_ascent_margins.png")
    data.append(figure_data.write(figure_data.ascent_dataset(asc, **params), out / "fig_ascent_margins.nc"))

    def point(m, i):
        return {
            "stable": bool(m.stable[i]),
            "gain_margin_db": _finite_or_none(m.gain_margin_db[i]),
            "lower_gain_margin_db": _finite_or_none(m.lower_gain_margin_db[i]),
            "phase_margin_deg": _finite_or_none(m.phase_margin_deg[i]),
            "delay_margin_s": _finite_or_none(m.delay_margin_s[i]),
            "mode1_frequency_hz": _finite_or_none(m.mode_frequency_hz[i, 0]),
            "mode1_stabilisation": "phase" if m.phase_stabilised[i, 0] else "gain",
            "mode1_margin": _finite_or_none(m.mode_margin[i, 0]),
            "mode1_meets_criterion": bool(m.mode_meets_criterion[i, 0]),
        }

    op_off, op_on = op["none"], op["adaptive"]
    unstable_off = p0s[~m_off.stable]
    unstable_on = p0s[~m_on.stable]
    return {
        "margins_p0": float(p_op),
        "margins_operating_point": {"without_notch": point(op_off, 0), "with_notch": point(op_on, 0)},
        "margins_unstable_from_p0": float(unstable_off[0]) if unstable_off.size else None,
        "margins_unstable_with_notch_from_p0": float(unstable_on[0]) if unstable_on.size else None,
        "margins_criteria": repr(m_off.criteria),
        "ascent": [
            {k: _finite_or_none(v) if isinstance(v, float) else v for k, v in r.items()} for r in asc.table()
        ],
        "figures": files,
        "data": data,
    }


def _finite_or_none(v) -> float | None:
    v = float(v)
    return v if math.isfinite(v) else None


def _save(fig, path: Path, tight: bool = True) -> str:
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path.name
