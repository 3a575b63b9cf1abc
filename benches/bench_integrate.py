"""Time response: flexlv (Rust Newmark / RK4) beside scipy.integrate.solve_ivp and a plain numpy
Newmark loop, on the same problem: the paper's vehicle, N = 8 modes, P0 = 50 EI/L^2,
F = 100 sin 2t N at the tail, dt = 5e-5 s.

flexlv runs 1e6 steps (repeated, median). The baselines are far slower, so by default they run
a shorter span (``--baseline-steps``, 1e5) and their per-step cost is compared; the printed
ratios are per-step ratios, and the accuracy of each against RK4 at dt/4 is printed too.

    python benches/bench_integrate.py [--steps 1000000] [--baseline-steps 100000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import scipy.integrate
import scipy.linalg

import flexlv
from flexlv import _core


def numpy_newmark(k, b, f, h):
    """Average-acceleration Newmark written as a user would, numpy per step (M = I)."""
    n = k.shape[0]
    a0, a2 = 4.0 / h**2, 4.0 / h
    lu = scipy.linalg.lu_factor(k + a0 * np.eye(n))
    q = np.zeros(n)
    v = np.zeros(n)
    a = b * f[0] - k @ q
    out = np.empty((f.size, n))
    out[0] = q
    for j in range(1, f.size):
        rhs = b * f[j] + a0 * q + a2 * v + a
        q1 = scipy.linalg.lu_solve(lu, rhs)
        a1 = a0 * (q1 - q) - a2 * v - a
        v = v + 0.5 * h * (a + a1)
        q, a = q1, a1
        out[j] = q
    return out


def scipy_ivp(k, b, force_bar, t_bar, rtol=1e-8):
    n = k.shape[0]

    def rhs(t, z):
        return np.concatenate([z[n:], b * force_bar(t) - k @ z[:n]])

    sol = scipy.integrate.solve_ivp(
        rhs, (t_bar[0], t_bar[-1]), np.zeros(2 * n), method="DOP853", t_eval=t_bar, rtol=rtol, atol=1e-14
    )
    return sol.y[:n].T, sol.nfev


def timed(fn, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=1_000_000)
    ap.add_argument("--baseline-steps", type=int, default=100_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()

    v = flexlv.Vehicle.paper_example()
    dt = 5e-5
    tau, fs = v.time_scale, v.force_scale
    m = v.model(8)
    p0_bar = 50.0
    k = m.stiffness(p0_bar)
    b = m.generalized_force(1.0)
    h = dt / tau

    def force(t):
        return 100.0 * np.sin(2.0 * t)

    t = np.arange(args.steps + 1) * dt
    print(f"problem: N = 8, P0 = 50 EI/L^2, dt = {dt} s (dt_bar = {h:.3g}), {args.steps} steps")
    f_bar = force(t) / fs

    res = {}
    for method in ("newmark", "rk4"):
        mid = force(t[:-1] + dt / 2) / fs if method == "rk4" else None
        sec, _ = timed(
            lambda: _core.integrate_modal(method, k, b, h, f_bar, midpoints=mid, with_velocity=False),
            args.repeat,
        )
        res[f"core_{method}"] = sec
        print(
            f"flexlv._core.integrate_modal {method:8s}: {sec * 1e3:8.1f} ms  "
            f"({args.steps / sec / 1e6:.2f} M steps/s, median of {args.repeat})"
        )
        sec, r = timed(
            lambda: v.forced_response(p0=p0_bar * fs, force=force, t=t, method=method),
            max(1, args.repeat // 2),
        )
        res[f"api_{method}"] = sec
        print(
            f"Vehicle.forced_response      {method:8s}: {sec * 1e3:8.1f} ms  "
            f"({args.steps / sec / 1e6:.2f} M steps/s, whole call incl. force sampling and outputs)"
        )

    nb = min(args.baseline_steps, args.steps)
    tb = t[: nb + 1]
    sec_np, q_np = timed(lambda: numpy_newmark(k, b, f_bar[: nb + 1], h), 1)
    sec_ivp, (q_ivp, nfev) = timed(lambda: scipy_ivp(k, b, lambda s: force(s * tau) / fs, tb / tau), 1)
    # reference: RK4 at dt/4 on the baseline span
    tr = np.arange(4 * nb + 1) * (dt / 4)
    q_ref = _core.integrate_modal(
        "rk4", k, b, h / 4, force(tr) / fs, midpoints=force(tr[:-1] + dt / 8) / fs, with_velocity=False
    ).q[::4]
    q_nm = _core.integrate_modal("newmark", k, b, h, f_bar[: nb + 1], with_velocity=False).q
    q_rk = _core.integrate_modal(
        "rk4", k, b, h, f_bar[: nb + 1], midpoints=force(tb[:-1] + dt / 2) / fs, with_velocity=False
    ).q
    scale = np.abs(q_ref).max()

    def err(q):
        return np.abs(q - q_ref).max() / scale

    per = lambda s, n: s / n * 1e9  # noqa: E731  ns per step
    print(f"\nbaselines on {nb} steps:")
    print(
        f"numpy Newmark loop (lu_solve per step): {sec_np:8.2f} s  ({per(sec_np, nb):9.0f} ns/step)  "
        f"max err {err(q_np):.2e}"
    )
    print(
        f"scipy solve_ivp DOP853 rtol 1e-8      : {sec_ivp:8.2f} s  ({per(sec_ivp, nb):9.0f} ns/output step, "
        f"{nfev} rhs calls)  max err {err(q_ivp):.2e}"
    )
    print(f"flexlv Newmark / RK4 on the same span : max err {err(q_nm):.2e} / {err(q_rk):.2e}")
    core_nm = per(res["core_newmark"], args.steps)
    core_rk = per(res["core_rk4"], args.steps)
    api_nm = per(res["api_newmark"], args.steps)
    print("\nper-step ratios (baseline / flexlv):")
    print(f"  numpy Newmark / flexlv core Newmark : {per(sec_np, nb) / core_nm:8.0f}x")
    print(f"  numpy Newmark / Vehicle.forced_response Newmark: {per(sec_np, nb) / api_nm:8.0f}x")
    print(f"  solve_ivp     / flexlv core RK4     : {per(sec_ivp, nb) / core_rk:8.0f}x")
    print(f"  solve_ivp     / flexlv core Newmark : {per(sec_ivp, nb) / core_nm:8.0f}x")


if __name__ == "__main__":
    main()
