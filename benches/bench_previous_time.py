"""Side by side with the previous version: the time-domain kernels (loop, Newmark, notches).

Part of ``make bench`` (not of ``make test``); on its own::

    .venv/bin/python benches/bench_previous_time.py [--rev REV] [--repeat 7]

The previous version is the parent of the first commit that brought the fixed-size step kernels
(``git log -- rust/core/src/matvec.rs``), unless ``--rev`` names another. It is built and
installed into its own venv under ``build/previous/`` exactly as ``bench_previous.py`` does (the
build is kept for the next run). Both versions then run the same child script, alternately
(previous, current, previous, ...), so that a changing load hits both alike, and the child
reports thread CPU time beside wall time (the machine is shared: CPU time is what the code
costs):

1. ``PitchLoop().simulate(p0, t_end=20, notch="adaptive")`` (8 modes, 1 kHz, the adaptive
   notch): simulated seconds per second;
2. ``flexlv._core.integrate_modal`` Newmark, N = 8, 10**6 steps: steps per second;
3. ``AdaptiveNotch.process`` and ``NotchFilter.process`` on 10**6 samples: ns per sample.

Prints the medians, the ratios current/previous and the largest difference between the two
versions' outputs (the kernels are meant to give the same numbers).
"""

from __future__ import annotations

import argparse
import statistics
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_previous import _git, build_previous, run  # noqa: E402

CHILD_SPEC = r"""
import math, os, time
import numpy as np
import flexlv
from flexlv import _core

def timed(fn):
    t, c = time.perf_counter(), time.thread_time()
    r = fn()
    return time.perf_counter() - t, time.thread_time() - c, r

loop = flexlv.PitchLoop()
p0 = loop.critical_thrust() - 1.0 * loop.vehicle.force_scale
ref = math.radians(0.2)
loop.simulate(p0, t_end=0.1, notch="adaptive", reference=ref)
w, c, r = timed(lambda: loop.simulate(p0, t_end=20.0, notch="adaptive", reference=ref))
out = {"loop_wall": w, "loop_cpu": c, "loop_theta": np.asarray(r.theta)[::97].tolist()}

v = flexlv.Vehicle.paper_example()
m8 = v.model(8)
k, b = m8.stiffness(50.0), m8.generalized_force(1.0)
steps, h = 1_000_000, 5e-5 / v.time_scale
f = 100.0 * np.sin(2.0 * np.arange(steps + 1) * 5e-5) / v.force_scale
call = lambda: _core.integrate_modal("newmark", k, b, h, f, with_velocity=False)
call()
w, c, tr = timed(call)
out.update(nm_wall=w, nm_cpu=c, nm_q=np.asarray(tr.q)[::9973].ravel().tolist())

rng = np.random.default_rng(1)
x = np.sin(2 * np.pi * 50.0 * np.arange(1_000_000) / 1000.0) + 0.3 * rng.standard_normal(1_000_000)
an = flexlv.AdaptiveNotch(1000.0, f0=35.0, bandwidth=10.0)
an.process(x[:1000])
an = flexlv.AdaptiveNotch(1000.0, f0=35.0, bandwidth=10.0)
w, c, y = timed(lambda: an.process(x))
out.update(an_wall=w, an_cpu=c, an_y=np.asarray(y)[::997].tolist())
nf = flexlv.NotchFilter(50.0, 10.0, 1000.0)
nf.process(x[:1000])
nf = flexlv.NotchFilter(50.0, 10.0, 1000.0)
w, c, y = timed(lambda: nf.process(x))
out.update(nf_wall=w, nf_cpu=c, nf_y=np.asarray(y)[::997].tolist())
"""

CHILD = (
    "import json, os, sys\nspec = json.loads(sys.argv[1])\n"
    + CHILD_SPEC
    + '\nimport flexlv as _f\nout["file"] = _f.__file__\nout["load"] = os.getloadavg()[0]\n'
    + 'print("RESULT " + json.dumps(out))\n'
)


def previous_revision() -> str:
    """Parent of the first commit touching rust/core/src/matvec.rs (else HEAD: nothing to compare)."""
    log = _git("log", "--format=%H", "--", "rust/core/src/matvec.rs").splitlines()
    return _git("rev-parse", f"{log[-1]}^") if log else _git("rev-parse", "HEAD")


def run_child(py: Path) -> dict:
    import bench_previous

    saved = bench_previous.CHILD
    bench_previous.CHILD = CHILD
    try:
        return run(py, {})
    finally:
        bench_previous.CHILD = saved


def _maxdiff(a: list[float], b: list[float]) -> float:
    return max((abs(x - y) for x, y in zip(a, b, strict=True)), default=0.0)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", help="the previous version (default: before the fixed-size kernels)")
    ap.add_argument("--repeat", type=int, default=7, help="runs per version")
    ap.add_argument("--rebuild", action="store_true", help="rebuild the previous version")
    a = ap.parse_args(argv)
    rev = _git("rev-parse", a.rev) if a.rev else previous_revision()
    print(f"previous: {rev[:12]} ({_git('log', '-1', '--format=%s', rev)[:70]})")
    print(f"current:  {_git('rev-parse', '--short', 'HEAD')} (this checkout)")
    pythons = {"previous": build_previous(rev, a.rebuild), "current": Path(sys.executable)}
    res: dict[str, list[dict]] = {"previous": [], "current": []}
    for _ in range(a.repeat):
        for name, py in pythons.items():
            res[name].append(run_child(py))
    load = statistics.median(r["load"] for rs in res.values() for r in rs)
    print(f"load average (median over the runs): {load:.1f}; medians of {a.repeat} runs, wall / thread CPU")
    rows = (
        (
            "closed loop, 8 modes, adaptive notch, 20 s at 1 kHz",
            "loop",
            20.0,
            "x real time",
            lambda t, s: s / t,
        ),
        ("Newmark N = 8, 1e6 steps (integrate_modal)", "nm", 1e6, "M steps/s", lambda t, s: s / t / 1e6),
        ("AdaptiveNotch.process, 1e6 samples", "an", 1e6, "ns/sample", lambda t, s: t / s * 1e9),
        ("NotchFilter.process (fixed), 1e6 samples", "nf", 1e6, "ns/sample", lambda t, s: t / s * 1e9),
    )
    same = {"loop": "loop_theta", "nm": "nm_q", "an": "an_y", "nf": "nf_y"}
    for label, key, size, unit, conv in rows:
        print(f"\n{label}:")
        vals = {}
        for name in ("previous", "current"):
            wall = statistics.median(r[f"{key}_wall"] for r in res[name])
            cpu = statistics.median(r[f"{key}_cpu"] for r in res[name])
            vals[name] = (conv(wall, size), conv(cpu, size))
            print(f"  {name:8s} {vals[name][0]:10.2f} / {vals[name][1]:10.2f} {unit}")
        print(
            f"  ratio current/previous: {vals['current'][0] / vals['previous'][0]:.2f} wall, "
            f"{vals['current'][1] / vals['previous'][1]:.2f} CPU"
        )
        d = _maxdiff(res["previous"][0][same[key]], res["current"][0][same[key]])
        print(f"  largest |difference| of the outputs (sampled): {d:.2e}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
