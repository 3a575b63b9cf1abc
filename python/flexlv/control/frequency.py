"""Frequency-domain charts of the loop broken at the actuator command: the Nichols chart and the
Bode diagram of one operating point (:meth:`flexlv.PitchLoop.at`), bending peaks labelled with
their margins."""

from __future__ import annotations

import numpy as np

from flexlv.control._params import axes

__all__ = ["response_grid", "bending_peaks", "nichols_chart", "bode_diagram"]


def response_grid(point, margins) -> np.ndarray:
    """The frequencies [Hz] a chart of ``point`` (an operating point or a loop, sampled at
    ``point.fs``) draws: 4000 log-spaced up to Nyquist and every bending peak of ``margins``."""
    nyq = point.fs / 2
    f = np.geomspace(1e-3, nyq * (1 - 1e-9), 4000)
    extra = [
        margins.peak_frequency_hz[0, k]
        for k in range(margins.n_modes)
        if np.isfinite(margins.peak_frequency_hz[0, k])
    ]
    return np.unique(np.concatenate([f, extra]))


def bending_peaks(margins, f: np.ndarray):
    """The open-loop peak of each bending mode of the one-thrust ``margins`` that has one, on the
    chart's frequencies ``f`` [Hz]: ``(k, fp, i, kind, unit)``, the mode's index, its peak
    frequency [Hz], the index of the nearest frequency of ``f``, how it is stabilised
    (``"phase"`` or ``"gain"``) and the unit of its margin ``margins.mode_margin[0, k]``."""
    for k in range(margins.n_modes):
        fp = margins.peak_frequency_hz[0, k]
        if not np.isfinite(fp):
            continue
        i = int(np.argmin(np.abs(f - fp)))
        kind = "phase" if margins.phase_stabilised[0, k] else "gain"
        yield k, fp, i, kind, "deg" if kind == "phase" else "dB"


def _response(point):
    m = point.margins()
    f = response_grid(point, m)
    L = point.frequency_response(f)
    ok = np.isfinite(L) & (L != 0)
    return m, f[ok], L[ok]


def nichols_chart(point, ax=None):
    """Nichols chart (gain in dB against the phase in deg, unwrapped) of the open loop of the
    operating point ``point``, the −180° + k·360° critical points marked and each bending peak
    labelled; returns the axes."""
    import matplotlib.pyplot as plt

    ax = axes(ax, 1, lambda: plt.subplots(figsize=(7, 6))[1])
    m, f, L = _response(point)
    phase = np.degrees(np.unwrap(np.angle(L)))
    gain = 20 * np.log10(np.abs(L))
    ax.plot(phase, gain, lw=0.9)
    for k in range(-3, 2):
        ax.plot(-180 + 360 * k, 0, "r+", ms=10)
    for k, fp, i, kind, unit in bending_peaks(m, f):
        ax.annotate(
            f"mode {k + 1} {fp:.1f} Hz\n{kind}-stab. {m.mode_margin[0, k]:.1f} {unit}",
            (phase[i], gain[i]),
            fontsize=7,
            xytext=(5, 5),
            textcoords="offset points",
        )
    ax.set_xlabel("open-loop phase [deg]")
    ax.set_ylabel("open-loop gain [dB]")
    ax.set_title(
        f"Nichols, P0 = {point.thrust:.4g} N, notch={m.notch}: GM {m.gain_margin_db[0]:.1f} dB, "
        f"lower GM {m.lower_gain_margin_db[0]:.1f} dB, PM {m.phase_margin_deg[0]:.1f}°",
        fontsize=9,
    )
    ax.grid(True, alpha=0.3)
    return ax


def bode_diagram(point, ax=None):
    """Bode diagram of the open loop of the operating point ``point`` with each bending peak
    labelled; returns the (gain, phase) axes."""
    import matplotlib.pyplot as plt

    ax = axes(ax, 2, lambda: plt.subplots(2, 1, sharex=True, figsize=(7, 6))[1])
    m, f, L = _response(point)
    gain = 20 * np.log10(np.abs(L))
    ax[0].semilogx(f, gain, lw=0.9)
    ax[0].axhline(0.0, color="k", lw=0.6)
    ax[1].semilogx(f, np.degrees(np.angle(L)), lw=0.9)
    for deg in (-180, 180):
        ax[1].axhline(deg, color="r", lw=0.6, ls=":")
    for k, fp, _, _, _ in bending_peaks(m, f):
        ax[0].annotate(
            f"mode {k + 1}", (fp, m.peak_gain_db[0, k]), fontsize=7, xytext=(3, 3), textcoords="offset points"
        )
    ax[0].set_ylabel("gain [dB]")
    ax[1].set_ylabel("phase [deg]")
    ax[1].set_xlabel("frequency [Hz]")
    ax[0].set_title(
        f"Open loop at the actuator command, P0 = {point.thrust:.4g} N, notch={m.notch}", fontsize=9
    )
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    return ax
