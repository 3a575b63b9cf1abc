"""Ctrl-C stops every long single call of the core within a second and keeps what finished.

The chunked work (maps, dispersions, the pulsating chart) is tested in
``tests/maps/test_interrupts.py``; here are the calls that are one core call however long: a
batch of jointed beams, a direction-control map, a margins sweep, a long closed-loop run, a
Floquet analysis that runs to its step limit, a convergence study over many mode counts, the
ascent margins (a Python loop over core calls), and the ``flexlv map`` command.

Each test runs the call in a child process that prints its CPU time just before the call. The
parent sends SIGINT once the child has used a further 0.3 s of CPU (so the call is provably
running, on any machine, loaded or not), and checks that the child raised KeyboardInterrupt and
what it kept. The work is sized to last far longer than the test waits (a minute or more here),
so stopping is the interrupt's doing; the time bound on the latency is generous (5 s, against the
second the rule promises), never a bound on the work itself.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import psutil

import flexlv

_PRELUDE = """
import json, os, sys, time
import numpy as np
import flexlv

def calling():
    t = os.times()
    print(f"calling {t.user + t.system!r}", flush=True)

try:
"""
_EPILOGUE = """
except KeyboardInterrupt as stop:
    print(f"interrupted {time.monotonic()!r}", flush=True)
    print("partial " + json.dumps(report(getattr(stop, "partial", None))), flush=True)
    sys.exit(3)
print("finished", flush=True)
"""
#: The generous bound on the time from SIGINT to KeyboardInterrupt, s (the rule: 1 s).
LATENCY = 5.0
#: CPU seconds the call must have used before SIGINT is sent.
STARTED_CPU = 0.3


def _interrupt(
    body: str, report: str = "def report(p):\n    return None\n"
) -> tuple[float, object, list[str]]:
    """Run ``body`` (which calls ``calling()`` right before the long call) in a child, SIGINT it
    once the call is running; returns (latency in s, the child's report of ``partial``, the
    child's stdout lines before the interrupt)."""
    script = report + _PRELUDE + textwrap.indent(textwrap.dedent(body), "    ") + _EPILOGUE
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    try:
        before = []
        while True:
            line = proc.stdout.readline()
            assert line, f"the child ended before the call: {proc.stderr.read()}"
            if line.startswith("calling"):
                cpu0 = float(line.split()[1])
                break
            before.append(line.strip())
        child = psutil.Process(proc.pid)
        deadline = time.monotonic() + 300
        while True:
            t = child.cpu_times()
            if t.user + t.system >= cpu0 + STARTED_CPU:
                break
            assert proc.poll() is None, f"the child ended: {proc.stdout.read()} {proc.stderr.read()}"
            assert time.monotonic() < deadline, "the call used no CPU in 300 s"
            time.sleep(0.02)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        rest = proc.stdout.read().splitlines()
        rc = proc.wait(300)
    finally:
        if proc.poll() is None:
            proc.kill()
    err = proc.stderr.read()
    assert rc == 3, (rc, rest, err)
    stopped = next(ln for ln in rest if ln.startswith("interrupted"))
    latency = float(stopped.split()[1]) - t0
    partial = json.loads(next(ln for ln in rest if ln.startswith("partial"))[len("partial ") :])
    print(f"Ctrl-C latency {latency:.3f} s")
    assert latency < LATENCY, f"KeyboardInterrupt {latency:.2f} s after SIGINT"
    return latency, partial, before


_BATCH_REPORT = """
def report(p):
    if p is None:
        return None
    skipped = [e == "not computed: interrupted (Ctrl-C)" for e in p.error]
    done = [i for i, s in enumerate(skipped) if not s]
    return {"n": len(skipped), "skipped": sum(skipped), "done": done[:5],
            "p0": [float(p.p0[i]) for i in done[:5]], "kind": [int(p.kind[i]) for i in done[:5]]}
"""


def _configurations(n: int):
    rng = np.random.default_rng(7)
    return rng.uniform(0.1, 0.9, n), 10 ** rng.uniform(0, 4, n), 10 ** rng.uniform(2, 4, n)


def test_ctrl_c_stops_critical_force_points_and_keeps_the_finished_configurations():
    n = 20000  # N = 16: about a minute on two cores
    body = f"""
    from test_interrupts_long_calls import _configurations
    l1, kr, ks = _configurations({n})
    calling()
    flexlv.critical_force_points(l1, kr, ks, n_modes=16)
    """
    _, p, _ = _interrupt(body, _BATCH_REPORT)
    assert p is not None, "KeyboardInterrupt without the partial batch"
    assert p["n"] == n and 0 < p["skipped"] < n, p
    # the kept configurations are exactly what an uninterrupted call gives
    l1, kr, ks = _configurations(n)
    i = p["done"]
    again = flexlv.critical_force_points(l1[i], kr[i], ks[i], n_modes=16)
    assert again.p0.tolist() == p["p0"] and again.kind.tolist() == p["kind"]


_MAP_REPORT = """
def report(m):
    if m is None:
        return None
    skipped = m.error == "not computed: interrupted (Ctrl-C)"
    done = np.argwhere(~skipped)[:3].tolist()
    return {"shape": list(m.thrust.shape), "skipped": int(skipped.sum()), "done": done,
            "thrust": [float(m.thrust[tuple(ix)]) for ix in done], "failed": sorted(set(m.kind[skipped]))}
"""


def test_ctrl_c_stops_direction_control_map_and_keeps_the_finished_points():
    body = """
    from test_interrupts_long_calls import _vehicle
    calling()
    flexlv.direction_control_map(_vehicle(), np.linspace(-0.5, 0.5, 100), np.linspace(0.0, 10.0, 100), n_modes=40)
    """
    _, m, _ = _interrupt(body, _MAP_REPORT)
    assert m is not None, "KeyboardInterrupt without the partial map"
    assert m["shape"] == [100, 100] and 0 < m["skipped"] < 100 * 100, m
    assert m["failed"] == ["failed"]
    gains, xs = np.linspace(-0.5, 0.5, 100), np.linspace(0.0, 10.0, 100)
    for (i, j), thrust in zip(m["done"], m["thrust"]):
        again = flexlv.direction_control_map(_vehicle(), gains[i], xs[j], n_modes=40)
        assert float(again.thrust[0, 0]) == thrust


def _vehicle():
    return flexlv.Vehicle(
        [flexlv.Segment(4.0, 2e10, 900.0), flexlv.Segment(6.0, 3e10, 1200.0)],
        [flexlv.Joint(kr=3e9, ks=2e10)],
        [],
    )


def test_ctrl_c_stops_a_floquet_analysis_inside_its_step_doubling():
    # 40 modes at a tolerance it cannot meet: the monodromy runs to 16384 steps (minutes)
    body = """
    from test_interrupts_long_calls import _vehicle
    calling()
    flexlv.floquet(_vehicle(), 2.7e9, 1.1e9, 0.3, n_modes=40, tol=1e-13)
    """
    _interrupt(body)


def test_ctrl_c_stops_a_margins_sweep():
    body = """
    loop = flexlv.PitchLoop()
    p0s = np.linspace(0.0, 0.9 * loop.critical_thrust(), 40000)
    calling()
    loop.margins(p0s)
    """
    _interrupt(body)


def test_ctrl_c_stops_a_long_closed_loop_run():
    # the longest run allowed (MAX_SAMPLES); the child times a short run first, so that the test
    # knows how long the whole would have taken on this machine, now
    body = """
    loop = flexlv.PitchLoop()
    t = time.perf_counter()
    loop.simulate(0.0, t_end=20.0, notch="adaptive")
    per_second = (time.perf_counter() - t) / 20.0
    t_end = 1.99e6 / loop.fs
    print(f"whole {per_second * t_end!r}", flush=True)
    calling()
    loop.simulate(0.0, t_end=t_end, notch="adaptive")
    """
    latency, _, before = _interrupt(body)
    whole = float(next(ln for ln in before if ln.startswith("whole")).split()[1])
    # stopping, not finishing: far sooner than the rest of the run would have taken
    assert latency < 0.5 * whole, (latency, whole)


def test_ctrl_c_stops_the_map_command_with_a_message_and_keeps_its_checkpoint(tmp_path):
    out = tmp_path / "map"
    cmd = [sys.executable, "-m", "flexlv", "map", "--quiet", "--out", str(out), "--n-modes", "24"]
    cmd += ["--l1", "lin:0.1:0.9:20", "--kr", "1:1e4:60", "--ks", "1e2:1e4:40", "--chunk-size", "100000"]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        ckpt = out / ".checkpoint_N24.flexlv"
        deadline = time.monotonic() + 300
        size = 0
        while True:  # the first chunk written: the map is provably under way
            if ckpt.is_file() and size and ckpt.stat().st_size > size:
                break
            if ckpt.is_file() and not size:
                size = ckpt.stat().st_size
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no chunk written in 300 s"
            time.sleep(0.05)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=300)
        exited = time.monotonic() - t0
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted (Ctrl-C)" in err, err
    assert exited < LATENCY + 3.0, f"exit {exited:.2f} s after SIGINT"
    assert ckpt.stat().st_size > size  # what finished is kept


def test_ctrl_c_stops_the_ascent_margins():
    # frozen-time margins over a dense ascent: one loop and one margins call per point
    body = """
    from flexlv.control import ascent_margins, example_ascent_points
    v = flexlv.Vehicle.paper_example()
    pts = example_ascent_points(v, n_points=1000) * 5
    calling()
    ascent_margins(pts, vehicle=v)
    """
    _interrupt(body)


def test_ctrl_c_stops_a_convergence_study_between_its_mode_counts():
    # 8 ... 100 modes, one critical-thrust search each (the largest take seconds each)
    body = """
    from test_interrupts_long_calls import _vehicle
    calling()
    _vehicle().convergence(n_modes=list(range(8, 101, 2)))
    """
    _interrupt(body)
