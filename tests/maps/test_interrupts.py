"""Ctrl-C stops every long call promptly and keeps what finished — on any machine.

Each test runs the work in a child process whose progress callback prints a line per finished
chunk (with its time stamp). The parent waits until the run is visibly mid-way (some chunks done,
most not), sends SIGINT and checks that the child stopped before the end, raised
KeyboardInterrupt, and kept every chunk it had reported in the checkpoint. The only time bound is
relative to the chunk duration measured in that same run (and generous), so a slower or loaded
machine makes the chunks, and the allowed latency, longer alike. A huge ``chunk_size`` is passed
on purpose: in this process the chunks are sized by measured time whatever it says.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np

from flexlv._checkpoint import Checkpoint

_PRELUDE = """
import sys, time
import numpy as np
import flexlv

def progress(done, total):
    print(f"progress {done} {total} {time.monotonic()!r}", flush=True)

print("start", flush=True)
try:
"""
_EPILOGUE = """
except KeyboardInterrupt:
    print(f"interrupted {time.monotonic()!r}", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def _run_and_interrupt(tmp_path, body: str, min_chunks: int = 3):
    """Start the child, SIGINT it once ``min_chunks`` chunks finished and at most a third of the
    work; returns (lines seen before SIGINT, the child's stdout after it, latency, chunk time)."""
    script = _PRELUDE + textwrap.indent(textwrap.dedent(body), "    ") + _EPILOGUE
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    proc = subprocess.Popen(
        [sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    try:
        assert proc.stdout.readline().strip() == "start", proc.stderr.read()
        stamps, done, total = [], 0, 1
        while True:
            line = proc.stdout.readline()
            assert line.startswith("progress"), f"the run ended before it was interrupted: {line!r}"
            _, d, t, stamp = line.split()
            done, total = int(d), int(t)
            stamps.append(float(stamp))
            if len(stamps) >= min_chunks:
                break
        assert done < total / 3, f"too few chunks before a third of the work: {done} of {total}"
        t0 = time.monotonic()
        proc.send_signal(signal.SIGINT)
        rest = proc.stdout.read()  # to the child's exit
        exited = time.monotonic() - t0
        rc = proc.wait(120)
    finally:
        if proc.poll() is None:
            proc.kill()
    last = rest.strip().splitlines()[-1]
    assert rc == 3 and last.startswith("interrupted"), (rc, rest, proc.stderr.read())
    latency = float(last.split()[1]) - t0
    chunk = float(np.median(np.diff(stamps))) if len(stamps) > 1 else stamps[0] - t0
    more = [ln for ln in rest.splitlines() if ln.startswith("progress")]
    final_done = int(more[-1].split()[1]) if more else done
    # the process exits too (no abandoned chunk keeps it alive long): generous, relative
    assert exited < 5.0 * chunk + 3.0 + latency, f"exit {exited:.2f} s after Ctrl-C, chunks of {chunk:.2f} s"
    return done, final_done, total, latency, chunk


def _assert_prompt(latency: float, chunk: float) -> None:
    # generous, and relative to this run's own chunk duration (no absolute time)
    print(f"Ctrl-C latency {latency:.3f} s, median chunk interval {chunk:.3f} s")
    assert latency < 5.0 * chunk + 1.0, f"Ctrl-C took {latency:.2f} s with chunks of {chunk:.2f} s"


def _kept(ckpt) -> int:
    with open(ckpt, "rb") as f:
        head = f.read()
    # any header key: read the records as stored (the key check is the map's, tested elsewhere)
    import json
    import struct

    from flexlv._checkpoint import MAGIC

    (hlen,) = struct.unpack_from("<I", head, len(MAGIC))
    key = json.loads(head[len(MAGIC) + 4 : len(MAGIC) + 4 + hlen].decode())["key"]
    c = Checkpoint(ckpt, {"key": key})
    assert not c.damaged
    return sum(count for _, count, _ in c.records)


def _assert_stops_and_keeps(tmp_path, body: str, ckpt) -> None:
    """Ctrl-C stops the run of ``body`` promptly, before the end, and the checkpoint ``ckpt``
    keeps every chunk reported finished."""
    done, final, total, latency, chunk = _run_and_interrupt(tmp_path, body)
    _assert_prompt(latency, chunk)
    kept = _kept(ckpt)
    assert done <= final <= kept < total


def test_ctrl_c_stops_the_paper_map_and_keeps_what_finished(tmp_path):
    ckpt = tmp_path / "map.ckpt"
    body = f"""
    flexlv.stability_map(np.linspace(0.1, 0.9, 9), np.logspace(0, 4, 40), np.logspace(2, 4, 40),
                         n_modes=24, progress=progress, checkpoint={str(ckpt)!r}, chunk_size=100000)
    """
    _assert_stops_and_keeps(tmp_path, body, ckpt)


def test_ctrl_c_stops_the_vehicle_map_and_keeps_what_finished(tmp_path):
    ckpt = tmp_path / "map.ckpt"
    body = f"""
    v = flexlv.Vehicle([flexlv.Segment(4.0, 2e10, 900.0), flexlv.Segment(6.0, 3e10, 1200.0),
                        flexlv.Segment(8.0, 4e10, 1400.0)],
                       [flexlv.Joint(kr=3e9, ks=2e10), flexlv.Joint(kr=5e9, ks=4e10)],
                       [flexlv.PointMass(x=2.0, mass=500.0, inertia=50.0)])
    axes = {{"joints[1].kr": np.logspace(9.0, 12.0, 30), "point_masses[0].x": np.linspace(1.0, 3.5, 30)}}
    flexlv.vehicle_stability_map(v, axes, n_modes=16, damping=0.01, progress=progress,
                                 checkpoint={str(ckpt)!r}, chunk_size=100000)
    """
    _assert_stops_and_keeps(tmp_path, body, ckpt)


def test_ctrl_c_stops_the_dispersions_and_keeps_what_finished(tmp_path):
    ckpt = tmp_path / "disp.ckpt"
    body = f"""
    import scipy.stats as st
    loop = flexlv.PitchLoop()
    crit = loop.critical_thrust()
    flexlv.dispersions(loop, {{"kr": st.uniform(0.5, 1.0), "segments[1].ei": st.norm(1.0, 0.05)}}, 400,
                       [0.0, 0.9 * crit], checkpoint={str(ckpt)!r}, progress=progress, chunk_size=100000)
    """
    _assert_stops_and_keeps(tmp_path, body, ckpt)


def test_ctrl_c_stops_the_pulsating_chart_and_keeps_what_finished(tmp_path):
    ckpt = tmp_path / "chart.ckpt"
    body = f"""
    v = flexlv.Vehicle.paper_example()
    t0 = 0.3 * v.critical_thrust().thrust
    flexlv.pulsating_stability_chart(v, t0, np.linspace(0.0, 0.5 * t0, 40), np.linspace(20.0, 400.0, 60),
                                     n_modes=16, progress=progress, checkpoint={str(ckpt)!r},
                                     chunk_size=100000)
    """
    _assert_stops_and_keeps(tmp_path, body, ckpt)
