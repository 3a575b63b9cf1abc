"""Figures of the time-response stage (paper Figs. 11-12) and of the destabilisation paradox.

:func:`figures_time_response` is what ``flexlv paper`` calls; it writes PNGs and returns the
paths with the numbers it measured.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from flexlv.dynamics.paradox import destabilisation_paradox
from flexlv.dynamics.vehicle import Vehicle
from flexlv.study import figure_data

__all__ = ["figures_time_response", "paper_force"]


_FORCE = "F(t) = 100 sin(2t) N at the tail"


def paper_force(t):
    """The paper's controller force F(t) = 100 sin(2t) N (§4.2)."""
    return 100.0 * np.sin(2.0 * np.asarray(t, dtype=float))


def figures_time_response(out_dir, vehicle: Vehicle | None = None, dt: float = 5e-5) -> dict:
    """Figs. 11a/b, 12 and the damping-paradox figure for the paper's vehicle.

    Parameters
    ----------
    out_dir : path
        Directory for the PNG files (created if needed).
    vehicle : Vehicle, optional
        Default :meth:`Vehicle.paper_example`.
    dt : float
        Time step, s (both integrators, Figs. 11-12).

    Returns
    -------
    dict
        ``fig11a``, ``fig11b``, ``fig12``, ``damping_paradox``: file paths; ``summary``: the
        numbers shown (max |y| at the IMU, Newmark-RK4 difference, growth rates, P0cr values);
        ``data``: the NetCDF files of the figures' data (``fig11_imu_response.nc``,
        ``fig12_overcritical.nc``, ``damping_paradox.nc``; :mod:`flexlv.study.figure_data`).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    v = Vehicle.paper_example() if vehicle is None else vehicle
    fs = v.force_scale
    summary: dict = {
        "mass_per_length_kg_m": v.mass_per_length,
        "time_scale_s": v.time_scale,
        "p0cr_bar": v.critical_force().p0,
    }

    # Fig. 11: P0 = 50 EI/L^2, F = 100 sin 2t at the tail, IMU at 0.2 L1.
    t = np.arange(0.0, 2.0 * np.pi + dt / 2, dt)
    nm = v.forced_response(p0=50 * fs, force=paper_force, t=t, method="newmark")
    rk = v.forced_response(p0=50 * fs, force=paper_force, t=t, method="rk4")
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    nm.plot(ax=axes, label="Newmark")
    rk.plot(ax=axes, label="RK4 (ode4)", ls="--")
    axes[0].set_title(r"Fig. 11a: IMU response, $P_0$ = 50 EI/L$^2$, F = 100 sin 2t N")
    fig.tight_layout()
    p11a = out / "fig11a_imu_response.png"
    fig.savefig(p11a, dpi=130)
    plt.close(fig)
    params = {**figure_data.vehicle_attrs(v), "force": _FORCE, "dt_s": dt}
    data = [
        figure_data.write(
            figure_data.time_response_dataset(
                {"newmark": nm, "rk4": rk},
                title="Figs. 11a-b: IMU response below the critical force",
                **params,
            ),
            out / "fig11_imu_response.nc",
        )
    ]

    diff = nm.displacement - rk.displacement
    scale = np.abs(rk.displacement).max()
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5))
    zoom = t <= 0.1
    axes[0].plot(t[zoom], nm.displacement[zoom], label="Newmark")
    axes[0].plot(t[zoom], rk.displacement[zoom], "--", label="RK4 (ode4)")
    axes[0].set_ylabel("y(IMU) [m]")
    axes[0].set_title("Fig. 11b: Newmark vs RK4 (first 0.1 s)")
    axes[0].legend(fontsize="small")
    axes[1].plot(t, diff / scale)
    axes[1].set_ylabel("(Newmark - RK4) / max|y|")
    axes[1].set_xlabel("t [s]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    p11b = out / "fig11b_newmark_vs_rk4.png"
    fig.savefig(p11b, dpi=130)
    plt.close(fig)
    summary.update(
        fig11_max_displacement_m=float(scale),
        fig11_max_slope_rad=float(np.abs(rk.slope).max()),
        fig11_newmark_rk4_rel_diff=float(np.abs(diff).max() / scale),
    )

    # Fig. 12: over-critical P0 = 110.3 EI/L^2.
    t12 = np.arange(0.0, 0.4 + dt / 2, dt)
    r12 = v.forced_response(p0=110.3 * fs, force=paper_force, t=t12, method="newmark")
    r12k = v.forced_response(p0=110.3 * fs, force=paper_force, t=t12, method="rk4")
    fig, axes = plt.subplots(2, 1, figsize=(7.5, 5.5), sharex=True)
    axes[0].plot(t12, r12.displacement, label="Newmark")
    axes[0].set_ylabel("y(IMU) [m]")
    axes[0].set_title(r"Fig. 12: over-critical $P_0$ = 110.3 EI/L$^2$ (flutter)")
    axes[1].semilogy(t12, np.abs(r12.displacement), lw=0.6, label="|y| Newmark")
    axes[1].semilogy(t12, np.abs(r12k.displacement), lw=0.6, ls="--", label="|y| RK4")
    a = np.abs(r12.displacement[-len(t12) // 10 :]).max()
    axes[1].semilogy(
        t12,
        a * np.exp(r12.growth_rate * (t12 - t12[-1])),
        "k:",
        label=rf"eigenvalue $e^{{\sigma t}}$, $\sigma$ = {r12.growth_rate:.4g}/s",
    )
    axes[1].set_xlabel("t [s]")
    axes[1].set_ylabel("|y| [m]")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    fig.tight_layout()
    p12 = out / "fig12_overcritical.png"
    fig.savefig(p12, dpi=130)
    plt.close(fig)
    data.append(
        figure_data.write(
            figure_data.time_response_dataset(
                {"newmark": r12, "rk4": r12k},
                title="Fig. 12: IMU response above the critical force",
                **params,
            ),
            out / "fig12_overcritical.nc",
        )
    )
    summary.update(
        fig12_growth_rate_predicted=r12.growth_rate,
        fig12_growth_rate_newmark=r12.measured_growth_rate,
        fig12_growth_rate_rk4=r12k.measured_growth_rate,
        fig12_flutter_frequency_rad_s=r12.growth_frequency,
    )

    # Destabilisation paradox for the paper's beam.
    par = destabilisation_paradox(v.beam)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    par.plot(ax=ax)
    fig.tight_layout()
    pp = out / "damping_paradox.png"
    fig.savefig(pp, dpi=130)
    plt.close(fig)
    data.append(figure_data.write(figure_data.paradox_dataset(par, **params), out / "damping_paradox.nc"))
    summary.update(
        p0cr_undamped=par.p0_undamped,
        **{f"p0cr_damped_limit_{k}": par.limit(k) for k in par.p0},
    )
    return {
        "fig11a": str(p11a),
        "fig11b": str(p11b),
        "fig12": str(p12),
        "damping_paradox": str(pp),
        "summary": summary,
        "data": data,
    }
