"""What the benchmarks share: the timers, and the dispersion campaign of the paper's loop (its
dispersed parameters, thrusts and notch options).

The benchmarks run as scripts (``.venv/bin/python benches/bench_x.py``), so this folder is on
``sys.path`` and they import it as ``_common``.
"""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

import scipy.stats as st

#: The six dispersed parameters of the paper's loop (uniform factors on the nominal values).
PARAMETERS = {
    "kr": st.uniform(0.5, 1.0),
    "ks": st.uniform(0.5, 1.0),
    "ei": st.uniform(0.85, 0.3),
    "mass_per_length": st.uniform(0.9, 0.2),
    "damping": st.uniform(0.5, 1.0),
    "tau": st.uniform(0.8, 0.4),
}
#: The thrusts of a campaign, as fractions of the nominal critical thrust.
FRACTIONS = (0.5, 0.93)
#: The notch options of a campaign.
NOTCHES = ("none", "fixed", "adaptive")


def wall_times(fn: Callable[[], object], repeats: int) -> list[float]:
    """The wall time [s] of each of ``repeats`` calls of ``fn``."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def median_time(fn: Callable[[], object], repeats: int = 3) -> float:
    """The median wall time [s] of ``repeats`` calls of ``fn``."""
    return statistics.median(wall_times(fn, repeats))


def wall_and_cpu(
    fn: Callable[[], object], repeats: int, cpu_clock: Callable[[], float] = time.process_time
) -> tuple[float, float]:
    """The median wall time and the median CPU time [s] of ``repeats`` calls of ``fn``;
    ``cpu_clock`` is ``time.process_time`` (all threads) or ``time.thread_time`` (this thread:
    the machine may be shared, CPU time is what the code costs, wall time what a user sees under
    the current load)."""
    wall, cpu = [], []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), cpu_clock()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(cpu_clock() - c0)
    return statistics.median(wall), statistics.median(cpu)
