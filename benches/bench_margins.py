"""Stability margins of the pitch loop at 100 thrusts (8 modes, 1 kHz, no notch) in flexlv,
beside the same with python-control alone (per thrust: the exported open loop, its frequency
response on a 3000-point log grid and ``control.stability_margins``, plus the closed-loop poles).

    .venv/bin/python benches/bench_margins.py [--repeat 3]

Prints the medians over repeats (each repeat builds a fresh PitchLoop, so the elastic models are
computed inside the timing), the ratio, and the largest difference of the rigid phase and lower
gain margins between the two.
"""

from __future__ import annotations

import argparse
import os

import control
import numpy as np

import flexlv
from _common import median_time


def flexlv_margins(p0s):
    return flexlv.PitchLoop().margins(p0s)


def python_control_margins(loop, p0s):
    """python-control alone on each exported open loop: margins from its own frequency response
    and the closed-loop stability from the poles of feedback(L)."""
    w = np.geomspace(2 * np.pi * 1e-3, np.pi * loop.fs * (1 - 1e-9), 3000)
    out = []
    for p in p0s:
        L = loop.open_loop(p)
        gm, pm, _, wpc, wgc, _ = control.stability_margins(control.frd(L, w), returnall=True)
        stable = bool(np.max(np.abs(control.feedback(L).poles())) < 1.0)
        out.append((stable, np.asarray(gm), np.asarray(pm), np.asarray(wpc), np.asarray(wgc)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    loop = flexlv.PitchLoop()
    p0s = np.linspace(0.0, 100.0, 100) * loop.vehicle.force_scale
    m = flexlv_margins(p0s)  # warm up
    t_fl = median_time(lambda: flexlv_margins(p0s), args.repeat)
    t_pc = median_time(lambda: python_control_margins(loop, p0s), args.repeat)
    pc = python_control_margins(loop, p0s)
    d_pm, d_gm = 0.0, 0.0
    for i, (stable, gm, pm, wpc, wgc) in enumerate(pc):
        assert stable == bool(m.stable[i])
        j = np.argmin(np.abs(wgc / (2 * np.pi) - m.crossover_hz[i]))
        d_pm = max(d_pm, abs(pm[j] - m.phase_margin_deg[i]))
        k = np.argmin(np.abs(wpc / (2 * np.pi) - m.lower_gain_margin_hz[i]))
        d_gm = max(d_gm, abs(20 * np.log10(gm[k]) - m.lower_gain_margin_db[i]))
    print(f"load average: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(
        f"flexlv          : {t_fl:8.3f} s for 100 thrusts, 8 modes (median of {args.repeat}; target <= 1 s)"
    )
    print(f"python-control  : {t_pc:8.3f} s for the same (median of {args.repeat})")
    print(f"ratio           : {t_pc / t_fl:8.0f}x")
    print(
        f"agreement       : max |ΔPM| = {d_pm:.2e} deg, max |Δ lower GM| = {d_gm:.2e} dB over the 100 thrusts"
    )


if __name__ == "__main__":
    main()
