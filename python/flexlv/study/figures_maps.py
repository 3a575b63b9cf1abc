"""The paper's stability figures (Figs. 4-10) and their summary, for ``flexlv paper``.

The paper does not print the spring stiffnesses of Figs. 4 and 5; the configurations below are
chosen to show what the captions describe (documented in ``docs/validation.md``):

- Fig. 4, ``l1 = 0.4``, frequencies 1-3: ``kr = 1e4, ks = 100`` (stiff rotation, soft shear: the
  region where §4.1.2 reports flutter of modes 2-3).
- Fig. 5, ``l1 = 0.8``, frequencies 1-2 for two sets: a soft (``kr = 1``) and a stiff
  (``kr = 1e4``) rotational spring, ``ks = 1e4``.
- Fig. 6, ``l1 = 0.8, kr = 200, ks = 600`` (the paper: modes 3 and 4 meet first).
- Figs. 7-10: P0cr over ``kr = logspace(0, 4, 41)`` x ``ks = logspace(2, 4, 21)`` for
  ``l1 = 0.2, 0.4, 0.6, 0.8`` at the paper's N = 8, with the instability type marked.
- A convergence figure: the same map on a coarser grid at N = 8 and N = 16.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from flexlv._validate import as_int
from flexlv.maps.grid import MapConvergence, frequency_sweep, stability_map
from flexlv.structure.beam import JointedBeam

__all__ = ["figures_stability", "PAPER_L1", "PAPER_KR", "PAPER_KS", "PAPER_CASES"]

PAPER_L1 = np.array([0.2, 0.4, 0.6, 0.8])
PAPER_KR = np.logspace(0, 4, 41)
PAPER_KS = np.logspace(2, 4, 21)

#: (label, l1, kr, ks, what the paper says)
PAPER_CASES = [
    ("uniform limit", 0.5, 1e8, 1e8, "uniform beam: P0cr = 109.9 (Beal), flutter 1-2"),
    ("§4.2 example", 0.2, 3000.0, 3000.0, "flutter at P0cr = 109.3"),
    ("Fig. 4", 0.4, 1e4, 100.0, "(stiffnesses not printed) §4.1.2: flutter 2-3 for low ks, high kr"),
    ("Fig. 5a", 0.8, 1.0, 1e4, "(stiffnesses not printed) frequencies 1-2"),
    ("Fig. 5b", 0.8, 1e4, 1e4, "(stiffnesses not printed) frequencies 1-2"),
    ("Fig. 6", 0.8, 200.0, 600.0, "modes 3 and 4 meet first"),
]


def _sweep_axes(ax, sweep, n_show: int, label: str = "", ls: str = "-"):
    for i in range(n_show):
        w = sweep.frequencies[:, i]
        line = ax.plot(sweep.p0, w.real, ls=ls, label=rf"{label}Re $\bar\omega_{i + 1}$")
        im = np.abs(w.imag)
        if np.any(im > 1e-9):
            ax.plot(sweep.p0, im, ls=":", color=line[0].get_color(), lw=1)
    c = sweep.critical
    if c is not None:
        ax.axvline(c.p0, color="k", ls="--", lw=0.8)
        m = f"{c.modes[0]}-{c.modes[1]}" if c.kind == "flutter" else f"{c.modes[0]}"
        ax.annotate(
            f"{label}{c.kind} {m}\n$P_{{0cr}}$ = {c.p0:.2f}",
            (c.p0, 0.05),
            xycoords=("data", "axes fraction"),
            xytext=(-4, 0),
            textcoords="offset points",
            ha="right",
            fontsize="small",
        )
    ax.set_xlabel(r"$\bar P_0$")
    ax.set_ylabel(r"$\bar\omega = \omega/\omega_1(0)$  (dotted: |Im|)")
    ax.grid(True, alpha=0.3)


def _sweep_data(
    out: Path, name: str, sweep, l1: float, kr: float, ks: float, title: str, n_modes: int
) -> str:
    from flexlv.study import figure_data

    ds = figure_data.sweep_dataset(sweep, title=title, l1=l1, kr=kr, ks=ks, n_modes=n_modes)
    return figure_data.write(ds, out / name)


#: Figs. 4 and 6, one configuration each: the figure, (l1, kr, ks), the curves drawn, the
#: configuration as the title gives it.
_FIG4 = ("Fig. 4", (0.4, 1e4, 100.0), 3, r"$\bar L_1$ = 0.4, $\bar k_r$ = 1e4, $\bar k_s$ = 100")
_FIG6 = ("Fig. 6", (0.8, 200.0, 600.0), 4, r"$\bar L_1$ = 0.8, $\bar k_r$ = 200, $\bar k_s$ = 600")


def _one_sweep(
    png: Path, n_modes: int, fig: str, config: tuple, n_curves: int, title: str
) -> tuple[str, str]:
    """The figure ``png`` of one configuration's frequency sweep (Figs. 4 and 6) and its data
    beside it: the PNG and NetCDF file names."""
    import matplotlib.pyplot as plt

    l1, kr, ks = config
    s = frequency_sweep(l1, kr, ks, n_modes=n_modes)
    figure, ax = plt.subplots(figsize=(7, 4.5))
    _sweep_axes(ax, s, n_curves)
    ax.set_title(f"{fig}: {title}")
    ax.legend(fontsize="small", loc="upper right")
    nc = f"fig{fig.split()[-1]}_frequencies.nc"
    return _save(figure, png), _sweep_data(png.parent, nc, s, l1, kr, ks, fig, n_modes)


def _frequency_figures(out: Path, n_modes: int) -> tuple[list, list]:
    """Figs. 4-6 (PNG) and the sweeps they show (NetCDF); returns (figure files, data files)."""
    import matplotlib.pyplot as plt

    files = []
    data: list[str] = []  # one NetCDF file per sweep
    png, nc = _one_sweep(out / "fig4_frequencies_l1_0.4.png", n_modes, *_FIG4)
    files.append(png)
    data.append(nc)
    # Fig. 5: two sets
    fig, ax = plt.subplots(figsize=(7, 4.5))
    sa = frequency_sweep(0.8, 1.0, 1e4, n_modes=n_modes)
    sb = frequency_sweep(0.8, 1e4, 1e4, n_modes=n_modes)
    top = max(sa.p0[-1], sb.p0[-1])
    sa = frequency_sweep(0.8, 1.0, 1e4, n_modes=n_modes, p0_max=top)
    sb = frequency_sweep(0.8, 1e4, 1e4, n_modes=n_modes, p0_max=top)
    _sweep_axes(ax, sa, 2, label="kr=1: ", ls="-")
    _sweep_axes(ax, sb, 2, label="kr=1e4: ", ls="--")
    ax.set_title(r"Fig. 5: $\bar L_1$ = 0.8, $\bar k_s$ = 1e4, $\bar k_r$ = 1 (solid) and 1e4 (dashed)")
    ax.legend(fontsize="x-small", loc="upper right")
    files.append(_save(fig, out / "fig5_frequencies_l1_0.8.png"))
    data.append(_sweep_data(out, "fig5_frequencies_kr1.nc", sa, 0.8, 1.0, 1e4, "Fig. 5, kr = 1", n_modes))
    data.append(_sweep_data(out, "fig5_frequencies_kr1e4.nc", sb, 0.8, 1e4, 1e4, "Fig. 5, kr = 1e4", n_modes))
    png, nc = _one_sweep(out / "fig6_frequencies_l1_0.8_kr200_ks600.png", n_modes, *_FIG6)
    files.append(png)
    data.append(nc)
    return files, data


_DPI = {"dpi": 110}


def _save(fig, path: Path) -> str:
    import matplotlib.pyplot as plt

    fig.savefig(path, dpi=_DPI["dpi"])
    plt.close(fig)
    return path.name


def _case_table(n_modes: int, n_high: int) -> list:
    rows = []
    for label, l1, kr, ks, paper in PAPER_CASES:
        beam = JointedBeam(l1, kr, ks)
        c = beam.critical_force(n_modes=n_modes)
        hi = beam.critical_force(n_modes=n_high)
        rows.append(
            {
                "case": label,
                "l1": l1,
                "kr": kr,
                "ks": ks,
                "paper": paper,
                "p0cr": c.p0,
                "kind": c.kind,
                "modes": list(c.modes),
                "frequency": c.frequency,
                f"p0cr_N{n_high}": hi.p0,
                f"kind_N{n_high}": hi.kind,
                f"modes_N{n_high}": list(hi.modes),
            }
        )
    return rows


def _finite_range(p) -> list | None:
    """[min, max] of the finite P0cr (none and failed are inf), or None."""
    f = p[np.isfinite(p)]
    return [float(f.min()), float(f.max())] if f.size else None


def figures_stability(
    out_dir, progress: bool = True, n_modes: int = 8, n_high: int = 16, dpi: int = 110
) -> dict:
    """Write Figs. 4-10 (PNG) and a convergence figure into ``out_dir``; return a summary dict.

    Parameters
    ----------
    out_dir : path-like
        Output folder (created).
    progress : bool, optional
        Progress bar for the map and a line per file written.
    n_modes, n_high : int, optional
        The paper's N, and the higher N of the convergence figure (coarser grid 4 x 11 x 6).
    dpi : int, optional
        Resolution of the PNG files.

    Returns
    -------
    dict
        ``cases`` (P0cr, kind, modes, ω̄ of the paper's configurations at N and at ``n_high``),
        ``counts_per_l1`` (configurations of each instability type on the paper grid),
        ``p0cr_range_per_l1``, ``convergence`` (per l1: fraction off by more than 1 %, max
        relative difference, type changes), ``figures`` (file names), ``data`` (the NetCDF files
        beside them: the sweeps of Figs. 4-6, the map of Figs. 7-10, the two convergence maps),
        ``seconds``.
    """
    import matplotlib

    matplotlib.use("Agg")
    t0 = time.perf_counter()
    _DPI["dpi"] = as_int("dpi", dpi, 10, 1000)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    files, sweeps = _frequency_figures(out, n_modes)
    m = stability_map(PAPER_L1, PAPER_KR, PAPER_KS, n_modes=n_modes, progress=progress)
    for i, (fig_no, l1) in enumerate(zip((7, 8, 9, 10), PAPER_L1)):
        files.append(_save(m.plot(l1_index=i), out / f"fig{fig_no}_p0cr_l1_{l1:g}.png"))
    files.append(_save(m.plot(l1_index=3, style="surface"), out / "fig10_surface_l1_0.8.png"))
    kr_c, ks_c = PAPER_KR[::4], PAPER_KS[::4]
    lo = stability_map(PAPER_L1, kr_c, ks_c, n_modes=n_modes, progress=False)
    hi = stability_map(PAPER_L1, kr_c, ks_c, n_modes=n_high, progress=False)
    conv = MapConvergence(low=lo, high=hi)
    files.append(_save(conv.plot(rtol=0.01), out / f"convergence_N{n_modes}_vs_N{n_high}.png"))
    # the data behind the figures, labelled (units, axes), beside the PNGs
    data = {
        "fig7-10_stability_map.nc": m,
        f"convergence_N{n_modes}.nc": lo,
        f"convergence_N{n_high}.nc": hi,
    }
    for name, grid in data.items():
        grid.to_xarray().to_netcdf(out / name, engine="h5netcdf")
    summary = {
        "grid": {
            "l1": PAPER_L1.tolist(),
            "kr": "logspace(0, 4, 41)",
            "ks": "logspace(2, 4, 21)",
            "n_modes": n_modes,
            "n_monitor": 4,
            "configurations": int(m.p0cr.size),
        },
        "cases": _case_table(n_modes, n_high),
        "counts_per_l1": {f"{l:g}": m.counts(i) for i, l in enumerate(m.l1)},
        "p0cr_range_per_l1": {f"{l:g}": _finite_range(m.p0cr[i]) for i, l in enumerate(m.l1)},
        "failed": m.summary()["failed"],
        "failure_reasons": m.summary()["failure_reasons"],
        "convergence": {
            "grid": "l1 x kr[::4] x ks[::4] (4 x 11 x 6)",
            "n_high": n_high,
            "rtol": 0.01,
            "per_l1": conv.summary(0.01),
        },
        "figures": files,
        "data": sweeps + sorted(data),
    }
    summary["seconds"] = round(time.perf_counter() - t0, 2)
    if progress:
        for f in files:
            print(f"wrote {out / f}")
    return summary
