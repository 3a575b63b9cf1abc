"""Samples per second of flexlv's adaptive notch against plain-Python and scipy baselines.

Runs side by side on a 10**6-sample block (a 50 Hz tone in 10 dB noise, fs = 1 kHz):

* ``flexlv.AdaptiveNotch.process``   - the Rust FRLS notch, one update per sample;
* a per-sample Python FRLS loop       - the same recurrence written in plain Python (the baseline
  an engineer writes without flexlv; checked to give the same output);
* ``scipy.signal.lfilter``            - a *fixed* notch: the non-adaptive floor (C, vectorised);
* ``flexlv.NotchFilter.process``      - flexlv's fixed notch, for the same comparison.

Median of repeated runs (the machine is a noisy shared 2-core box); ratios printed.
Run: ``.venv/bin/python benches/bench_notch.py``.
"""

from __future__ import annotations

import math
import statistics

import numpy as np
from scipy import signal

from _common import wall_times
from flexlv import AdaptiveNotch, NotchFilter

FS, F, BW, N = 1000.0, 50.0, 10.0, 1_000_000
N_PY = 200_000  # the Python loop runs on a 2e5-sample prefix (rate is per sample)


def python_frls(x, fs, f0, bw, lam=0.998, p0=1e-4, p_max=1e-2):
    """Plain per-sample Python FRLS lattice notch (same recurrence as flexlv)."""
    t = math.tan(math.pi * bw / fs)
    beta = (1 - t) / (1 + t)
    amax = 1 - 1e-6
    alpha = -math.cos(2 * math.pi * f0 / fs)
    p = p0
    x1 = x2 = w1 = w2 = s1 = s2 = level = norm = 0.0
    out = np.empty(len(x))
    for n, xn in enumerate(x.tolist()):
        d = xn + x2 - beta * w2
        phi = 2 * x1 - (1 + beta) * w1
        e = d + alpha * phi
        psi = phi - alpha * (1 + beta) * s1 - beta * s2
        level = lam * level + (1 - lam) * abs(xn)
        norm = lam * norm + (1 - lam)
        m2 = (level / norm) ** 2
        den = lam * m2 + p * psi * psi
        alpha = min(max(alpha - p * psi * e / den, -amax), amax)
        p = min(max(p * m2 / den, 2.2250738585072014e-308), p_max)
        w = d + alpha * phi
        x2, x1, w2, w1, s2, s1 = x1, xn, w1, w, s1, psi
        out[n] = (1 + beta) / 2 * w
    return out


def median_time(fn, repeat):
    """(median, best) wall time of ``repeat`` calls."""
    times = wall_times(fn, repeat)
    return statistics.median(times), min(times)


def main():
    rng = np.random.default_rng(0)
    t = np.arange(N) / FS
    x = np.sin(2 * np.pi * F * t) + rng.normal(0, math.sqrt(0.05), N)
    b, a = signal.iirnotch(F, F / BW, FS)
    x2 = x + 0.8 * np.sin(2 * np.pi * 2.4 * F * t)  # a second mode for the cascade

    # same algorithm, same numbers
    y_rust = AdaptiveNotch(FS, f0=35.0, bandwidth=BW).process(x[:20_000])
    y_py = python_frls(x[:20_000], FS, 35.0, BW)
    agree = float(np.max(np.abs(y_rust - y_py)))

    runs = {
        "flexlv AdaptiveNotch": median_time(
            lambda: AdaptiveNotch(fs=FS, f0=35.0, bandwidth=BW).process(x), 7
        ),
        "python FRLS loop": tuple(
            t * N / N_PY for t in median_time(lambda: python_frls(x[:N_PY], FS, 35.0, BW), 3)
        ),
        "scipy lfilter (fixed)": median_time(lambda: signal.lfilter(b, a, x), 7),
        "flexlv NotchFilter (fixed)": median_time(lambda: NotchFilter(F, BW, FS).process(x), 7),
        "flexlv cascade, 2 sections": median_time(
            lambda: AdaptiveNotch(FS, f0=[35.0, 140.0], bandwidth=BW).process(x2), 5
        ),
    }
    med = {k: N / v[0] for k, v in runs.items()}
    best = {k: N / v[1] for k, v in runs.items()}
    print(f"block of {N:.0e} samples; python loop timed on {N_PY:.0e} samples")
    print(f"flexlv vs python loop: max |difference| of outputs on 2e4 samples = {agree:.2e}")
    print(f"  {'':28s} {'median':>16s} {'best':>16s}")
    for k in runs:
        print(
            f"  {k:28s} {med[k] / 1e6:9.2f} Msample/s {best[k] / 1e6:9.2f} Msample/s"
            f"   ({1e9 / med[k]:.1f} / {1e9 / best[k]:.1f} ns/sample)"
        )
    for num, den in [
        ("flexlv AdaptiveNotch", "python FRLS loop"),
        ("flexlv AdaptiveNotch", "scipy lfilter (fixed)"),
        ("flexlv NotchFilter (fixed)", "scipy lfilter (fixed)"),
        ("flexlv cascade, 2 sections", "flexlv AdaptiveNotch"),
    ]:
        print(f"ratio {num} / {den}: median {med[num] / med[den]:.2f}x, best {best[num] / best[den]:.2f}x")
    outlier_recovery()


def outlier_recovery(step: int = 10_000, n: int = 60_000) -> None:
    """Samples to settle (within 0.2 % of 60 Hz for 1 s) after a 50 -> 60 Hz step in 10 dB noise,
    without and with one 1e20 spike right after the step, with the outlier gate (default 8) and
    without it (gate = inf)."""
    rng = np.random.default_rng(5)
    f = np.where(np.arange(n) < step, F, 1.2 * F)
    x = np.sin(2 * np.pi * np.cumsum(f) / FS) + rng.normal(0, math.sqrt(0.05), n)
    spiked = x.copy()
    spiked[step + 1] = 1e20

    def settle(sig, gate):
        a = AdaptiveNotch(fs=FS, f0=0.8 * F, bandwidth=BW, gate=gate, record=True)
        a.process(sig)
        ok = np.abs(a.result().frequency[step:] - 1.2 * F) < 0.002 * 1.2 * F
        run = np.convolve(ok, np.ones(1000), mode="valid") == 1000
        return (int(np.argmax(run)) if run.any() else None), a.outliers

    print(f"settling after a {F:g} -> {1.2 * F:g} Hz step (samples at {FS:g} Hz; None: not in {n - step})")
    for gate in (8.0, math.inf):
        (clean, _), (spike, count) = settle(x, gate), settle(spiked, gate)
        print(
            f"  gate = {gate:g}: without spike {clean}, with a 1e20 spike {spike} ({count} outliers counted)"
        )


if __name__ == "__main__":
    main()
