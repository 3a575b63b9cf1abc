"""Simulated seconds per wall second of the full pitch loop (8 modes, 1 kHz, adaptive notch) in
flexlv, beside the same loop written plainly in Python/numpy (exact ZOH matrices from
scipy.linalg.expm, a per-sample loop with numpy mat-vec products, the biquads and a scalar FRLS).

    .venv/bin/python benches/bench_loop.py

Prints medians over repeats and the ratio. The numpy loop is first checked against flexlv (fixed
notch, linear actuator): both compute the same samples.
"""

from __future__ import annotations

import math
import os
import time

import numpy as np
from scipy import signal
from scipy.linalg import expm

import flexlv
from _common import wall_and_cpu


def numpy_loop(loop: flexlv.PitchLoop, p0: float, t_end: float, notch: str, f0: float, ref: float):
    em = loop.elastic_model(p0)
    n = em.n_modes
    num, den = loop.rigid.transfer_function()
    a3, a4, a5, a6 = loop.rigid.a3, loop.rigid.a4, loop.rigid.a5, loop.rigid.a6
    ns = 4 + 2 * n
    A = np.zeros((ns, ns))
    B = np.zeros(ns)
    A[0, 0], B[0] = -1 / loop.tau, 1 / loop.tau
    A[1, 2] = 1.0
    A[2, 2], A[2, 3], A[2, 0] = a3 + a4, 1.0, num[0]
    A[3, 2], A[3, 0] = a5 * a6 - a3 * a4, num[1]
    A[4 : 4 + n, 4 + n :] = np.eye(n)
    A[4 + n :, 4 : 4 + n] = -em.k
    A[4 + n :, 4 + n :] = -em.c
    A[4 + n :, 0] = em.b * loop.force_per_rad
    T = 1 / loop.fs
    M = np.zeros((ns + 1, ns + 1))
    M[:ns, :ns], M[:ns, ns] = A * T, B * T
    E = expm(M)
    phi, gam = E[:ns, :ns], E[:ns, ns]
    c_th = np.zeros(ns)
    c_q = np.zeros(ns)
    c_th[1], c_q[2] = 1.0, 1.0
    c_th[4 : 4 + n], c_q[4 + n :] = -em.slope, -em.slope
    bl, al = signal.butter(2, loop.rolloff_hz, fs=loop.fs)
    beta = (1 - math.tan(math.pi * loop.notch_bandwidth * T)) / (
        1 + math.tan(math.pi * loop.notch_bandwidth * T)
    )
    alpha = -math.cos(2 * math.pi * f0 * T)
    steps = int(round(t_end * loop.fs))
    x = np.zeros(ns)
    lp = np.zeros((2, 2))
    nst = np.zeros((2, 4))  # x1, x2, w1, w2 per channel
    est = dict(x1=0.0, x2=0.0, w1=0.0, w2=0.0, p1=0.0, p2=0.0, P=1.0)
    lam = loop.forgetting
    u_prev = 0.0
    out = np.zeros(steps)
    for k in range(steps):
        y = (c_th @ x, c_q @ x)
        z = []
        for ch in range(2):
            v = bl[0] * y[ch] + lp[ch, 0]
            lp[ch, 0] = bl[1] * y[ch] - al[1] * v + lp[ch, 1]
            lp[ch, 1] = bl[2] * y[ch] - al[2] * v
            z.append(v)
        if notch == "adaptive":  # scalar FRLS on the raw bending slope (Eq. 20–22)
            r = -(em.slope @ x[4 : 4 + n])
            d = r + est["x2"] - beta * est["w2"]
            ph = 2 * est["x1"] - (1 + beta) * est["w1"]
            e = d + alpha * ph
            psi = ph - alpha * (1 + beta) * est["p1"] - beta * est["p2"]
            D = lam + est["P"] * psi * psi
            alpha = min(max(alpha - est["P"] * psi / D * e, -0.999999), 0.999999)
            est["P"] = min(est["P"] / D, 1e12)
            w = d + alpha * ph
            est.update(x2=est["x1"], x1=r, w2=est["w1"], w1=w, p2=est["p1"], p1=psi)
        for ch in range(2):
            x1, x2, w1, w2 = nst[ch]
            d = z[ch] + x2 - beta * w2
            ph = 2 * x1 - (1 + beta) * w1
            w = d + alpha * ph
            nst[ch] = (z[ch], x1, w, w1)
            z[ch] = 0.5 * (1 + beta) * w
        u = loop.kp * (z[0] - ref) + loop.kd * z[1]
        out[k] = x[1]
        x = phi @ x + gam * u_prev
        u_prev = u
    return out


def median_time(fn, repeats: int) -> tuple[float, float]:
    """Median wall time and median thread-CPU time (:func:`_common.wall_and_cpu`)."""
    return wall_and_cpu(fn, repeats, time.thread_time)


def main():
    loop = flexlv.PitchLoop(actuator=flexlv.Actuator(rate_limit=math.inf, deflection_limit=math.inf))
    pcr = loop.critical_thrust()
    p0 = pcr - 1.0 * loop.vehicle.force_scale  # P0cr − 1 EI/L², in N
    fb = loop.bending_frequency(p0)
    ref = math.radians(0.2)
    # agreement check: fixed notch, linear actuator
    r = loop.simulate(p0, t_end=1.0, notch="fixed", notch_f0=fb, reference=ref)
    base = numpy_loop(loop, p0, 1.0, "fixed", fb, ref)
    print(
        f"numpy loop vs flexlv (θ, fixed notch, 1 s): max |diff| = {np.max(np.abs(base - r.theta)):.2e} rad"
    )

    default = flexlv.PitchLoop()
    t_fl, t_np = 20.0, 2.0
    default.simulate(p0, t_end=0.1, notch="adaptive", reference=ref)  # warm the model cache
    fl, fl_cpu = median_time(lambda: default.simulate(p0, t_end=t_fl, notch="adaptive", reference=ref), 7)
    npy, np_cpu = median_time(lambda: numpy_loop(loop, p0, t_np, "adaptive", 1.3 * fb, ref), 3)
    print(f"load average: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(
        f"flexlv  : {t_fl / fl:10.0f} simulated s per wall s, {t_fl / fl_cpu:10.0f} per CPU s "
        f"(median of 7 runs of {t_fl:g} s, whole PitchLoop.simulate; target >= 1000)"
    )
    print(
        f"numpy   : {t_np / npy:10.2f} simulated s per wall s, {t_np / np_cpu:10.2f} per CPU s "
        f"(median of 3 runs of {t_np:g} s)"
    )
    print(
        f"ratio   : {(t_fl / fl) / (t_np / npy):10.0f}x wall, {(t_fl / fl_cpu) / (t_np / np_cpu):10.0f}x CPU"
    )


if __name__ == "__main__":
    main()
