"""The scheduled simulation over the ascent (``AscentLoop.simulate``: a Python loop over the
sampled closed loop of each segment, one core call per segment) beside the core's own frozen-time
simulation of the same samples and scipy's ``signal.dlsim`` of the same closed loop.

    .venv/bin/python benches/bench_ascent.py

Prints medians over repeats (µs per control sample, ms per segment) and the ratios; the three
first agree on the samples (frozen schedule, no actuator limit reached).
"""

from __future__ import annotations

import numpy as np
from scipy import signal

from _common import median_time
from flexlv import _core
from flexlv.ascent_loop import LAUNCHER_CONTROLLER, LAUNCHER_FILTERS, example_launcher_ascent


def main() -> None:
    loop = example_launcher_ascent(n_points=3, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS)
    sched = loop.margins("bending1")
    t = float(loop.ascent.time[1])
    nf = float(sched.notch_frequency[1])
    seconds = 5.0
    n = int(seconds * loop.fs)
    op = loop.operating_point(t, nf)
    x0 = 0.01 * np.asarray(op.airframe.c_theta)
    ol = _core.loop_open_loop(op.config, op.airframe, nf)
    a, b, c = np.asarray(ol.a), np.asarray(ol.b).reshape(-1, 1), np.asarray(ol.c).reshape(1, -1)
    m = a - b @ c
    xcl = np.zeros(a.shape[0])
    xcl[ol.plant_states - op.airframe.n_states : ol.plant_states] = x0
    cl = (m, np.zeros((a.shape[0], 1)), np.eye(a.shape[0]), np.zeros((a.shape[0], 1)), 1.0 / loop.fs)

    ours = loop.simulate(sched, t, t + seconds, segment=seconds, frozen=t)
    core = _core.loop_simulate(op.config, op.airframe, seconds, np.zeros(n), x0)
    np.testing.assert_allclose(ours.theta, core.theta[:n], atol=1e-12)

    t_seg = median_time(lambda: loop._loop(loop.flight_point(t), (0.2, 0.5), nf))
    t_ours = median_time(lambda: loop.simulate(sched, t, t + seconds, segment=seconds, frozen=t)) - t_seg
    t_core = median_time(lambda: _core.loop_simulate(op.config, op.airframe, seconds, np.zeros(n), x0))
    t_scipy = median_time(lambda: signal.dlsim(cl, np.zeros((n, 1)), x0=xcl))
    per = 1e6 / n
    print(f"closed loop of {a.shape[0]} states, {n} samples at {loop.fs:g} Hz")
    print(f"segment (vehicle, flight plant, loop, open loop): {t_seg * 1e3:.1f} ms")
    print(f"scheduled simulation, stepping : {t_ours * per:6.2f} us/sample")
    print(f"core frozen-time simulation    : {t_core * per:6.2f} us/sample")
    print(f"scipy.signal.dlsim (baseline)  : {t_scipy * per:6.2f} us/sample")
    print(f"ratios: stepping / scipy = {t_ours / t_scipy:.2f}, core / scipy = {t_core / t_scipy:.2f}")


if __name__ == "__main__":
    main()
