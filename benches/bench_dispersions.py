"""Cost of a dispersion run of the paper's loop, and how it scales with the number of samples.

    .venv/bin/python benches/bench_dispersions.py            # everything (a few minutes)
    .venv/bin/python benches/bench_dispersions.py --quick    # 100 and 1000 samples only

1. The full run: 1000 samples x 10 thrusts x 3 notch options (none, fixed, adaptive) of the
   paper's loop, six dispersed parameters, in-process on all cores (target <= 60 s on 2 cores).
2. Scaling: 100, 1000 and 10 000 samples on 2 thrusts x 3 notch options: median wall and CPU
   time, the cost per sample (it should not grow with n_samples).
3. Baseline: one adaptive case done plainly in Python/numpy (the per-sample numpy loop of
   benches/bench_loop.py, 2 s at 1 kHz), against flexlv's cost per case.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

import numpy as np

import flexlv
from _common import PARAMETERS, wall_and_cpu
from flexlv.dispersions.run import critical_thrust


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="skip the 10 000-sample and the full run")
    args = ap.parse_args()
    loop = flexlv.PitchLoop()
    crit = critical_thrust(loop)  # N
    print(f"load average: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; critical thrust {crit:.4g} N")

    def run(n, p0s):
        return flexlv.dispersions(loop, PARAMETERS, n, p0s, progress=False)

    if not args.quick:
        p0s = np.linspace(0.0, 0.95, 10) * crit
        wall, cpu = wall_and_cpu(lambda: run(1000, p0s), 1)
        print(
            f"full run 1000 samples x 10 P0 x 3 notches: {wall:6.1f} s wall, {cpu:6.1f} s CPU (target <= 60 s)"
        )

    small = np.array([0.5, 0.93]) * crit
    sizes = [(100, 5), (1000, 3)] + ([] if args.quick else [(10_000, 1)])
    per_case = None
    for n, repeats in sizes:
        wall, cpu = wall_and_cpu(lambda n=n: run(n, small), repeats)
        per_case = wall / (n * small.size * 3)
        print(
            f"n_samples = {n:6d} x 2 P0 x 3 notches: median {wall:7.2f} s wall, {cpu:7.2f} s CPU "
            f"({repeats} runs); per sample {1e3 * wall / n:6.2f} ms wall, {1e3 * cpu / n:6.2f} ms CPU"
        )

    sys.path.insert(0, str(Path(__file__).parent))
    try:
        from bench_loop import numpy_loop
    except ImportError as exc:
        print(f"baseline unavailable: {exc}")
        return
    p0_n = float(small[0])  # the loop takes thrusts in N
    fb = loop.bending_frequency(p0_n)
    base, _ = wall_and_cpu(lambda: numpy_loop(loop, p0_n, 2.0, "adaptive", fb, math.radians(0.2)), 3)
    print(
        f"baseline: one adaptive case (2 s at 1 kHz) in plain numpy {base:.3f} s; flexlv {1e3 * per_case:.2f} ms "
        f"per case (all three notch options averaged): {base / per_case:.0f}x"
    )


if __name__ == "__main__":
    main()
