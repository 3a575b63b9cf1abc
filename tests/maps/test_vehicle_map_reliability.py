"""Vehicle stability maps on the shared map machinery: executors give identical results, an
interrupted or killed map resumes from its checkpoint to the same bits, Ctrl-C stops it within a
second keeping what finished, progress is reported."""

from __future__ import annotations

import concurrent.futures as cf
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest
from test_maps_checkpoint import CountingPool, FailingPool, Interrupt, count_chunks, interrupt_after
from test_vehicle_map import VK, _assert_same

import flexlv
from clusters import local_client
from flexlv.maps import vehicle_grid

AXES = {"joints[1].kr": np.logspace(9.0, 12.0, 3), "point_masses[0].x": np.linspace(2.0, 9.0, 4)}
TOTAL = 12
CHUNK = 3  # -> 4 chunks
TESTS = Path(__file__).parent


@pytest.fixture(scope="module")
def reference():
    return flexlv.vehicle_stability_map(VK, AXES, progress=False)


@pytest.fixture
def counting(monkeypatch):
    """The sizes of the chunks actually computed in this process."""
    return count_chunks(
        monkeypatch, vehicle_grid, "compute_vehicle_chunk", lambda _s, _p, columns, *_: columns[0].size
    )


def _interrupt_after(k):
    return interrupt_after(k, CHUNK, TOTAL)


def test_chunking_and_executors_agree(reference):
    assert reference.summary()["kinds"] == {"flutter": 8, "divergence": 4, "none": 0, "failed": 0}
    _assert_same(flexlv.vehicle_stability_map(VK, AXES, progress=False, chunk_size=5), reference)
    with cf.ThreadPoolExecutor(2) as ex:
        _assert_same(
            flexlv.vehicle_stability_map(VK, AXES, executor=ex, progress=False, chunk_size=2), reference
        )
    with cf.ProcessPoolExecutor(2) as ex:
        _assert_same(
            flexlv.vehicle_stability_map(VK, AXES, executor=ex, progress=False, chunk_size=4), reference
        )


def test_dask_client_agrees(reference):
    with local_client(1, 2, processes=True) as client:
        m = flexlv.vehicle_stability_map(
            VK, AXES, executor=client.get_executor(), progress=False, chunk_size=3
        )
    _assert_same(m, reference)


@pytest.mark.parametrize("k", [1, 3])
def test_interrupt_then_resume(tmp_path, reference, counting, k):
    ck = tmp_path / "map.ckpt"
    with pytest.raises(Interrupt):
        flexlv.vehicle_stability_map(VK, AXES, progress=_interrupt_after(k), checkpoint=ck, chunk_size=CHUNK)
    # in this process the chunks are sized by measured time, at most CHUNK points
    done = sum(counting)
    assert max(counting) <= CHUNK and k * CHUNK <= done < TOTAL
    counting.clear()
    m = flexlv.vehicle_stability_map(VK, AXES, progress=False, checkpoint=ck, chunk_size=CHUNK)
    assert sum(counting) == TOTAL - done  # only the missing points are computed
    assert (m.resumed, m.computed) == (done, TOTAL - done)
    _assert_same(m, reference)
    counting.clear()
    m3 = flexlv.vehicle_stability_map(VK, AXES, progress=False, checkpoint=ck)
    assert counting == [] and m3.computed == 0
    _assert_same(m3, reference)


def test_executor_failure_keeps_finished_chunks_and_resumes(tmp_path, reference):
    ck = tmp_path / "map.ckpt"
    with FailingPool(k=2) as ex, pytest.raises(Interrupt, match="worker lost"):
        flexlv.vehicle_stability_map(VK, AXES, executor=ex, progress=False, checkpoint=ck, chunk_size=CHUNK)
    with CountingPool() as ex:
        m = flexlv.vehicle_stability_map(
            VK, AXES, executor=ex, progress=False, checkpoint=ck, chunk_size=CHUNK
        )
        assert ex.submitted == TOTAL // CHUNK - 2
    assert m.resumed == 2 * CHUNK
    _assert_same(m, reference)


def test_checkpoint_of_other_arguments_is_refused(tmp_path):
    ck = tmp_path / "map.ckpt"
    flexlv.vehicle_stability_map(VK, AXES, n_modes=6, progress=False, checkpoint=ck)
    size = ck.stat().st_size
    others = [
        dict(vehicle=VK, parameters=AXES, n_modes=6, damping=0.01),
        dict(vehicle=VK, parameters=AXES, n_modes=7),
        dict(vehicle=VK, parameters={**AXES, "point_masses[0].x": [2.0, 3.0]}, n_modes=6),
        dict(vehicle=VK.replace(point_masses=VK.point_masses[:2]), parameters=AXES, n_modes=6),
    ]
    for kw in others:
        with pytest.raises(ValueError, match="checkpoint.*other arguments"):
            flexlv.vehicle_stability_map(**kw, progress=False, checkpoint=ck)
    assert ck.stat().st_size == size


def test_progress_bar_and_callback(capsys):
    seen = []
    flexlv.vehicle_stability_map(VK, AXES, n_modes=4, progress=lambda d, t: seen.append((d, t)), chunk_size=5)
    done = [d for d, _ in seen]
    assert {t for _, t in seen} == {12} and done[-1] == 12
    assert all(0 < b - a <= 5 for a, b in zip([0, *done], done))  # chunks of at most chunk_size
    flexlv.vehicle_stability_map(VK, AXES, n_modes=4, progress=True, chunk_size=5)
    err = capsys.readouterr().err
    assert "12/12" in err and "vehicle stability map" in err
    flexlv.vehicle_stability_map(VK, AXES, n_modes=4, progress="auto")  # stderr is no terminal
    assert capsys.readouterr().err == ""


_SCRIPT = """
import sys, time
import numpy as np
sys.path.insert(0, {tests!r})
import flexlv
from test_vehicle_map import VK
print("start", flush=True)
try:
    flexlv.vehicle_stability_map(VK, {axes}, progress={progress}, checkpoint={ckpt!r}, **{kwargs!r})
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
print("finished", flush=True)
"""


def _records_written(path: Path) -> int:
    """Record tags in the file (read only: the map may still be appending)."""
    return path.read_bytes().count(b"CHNK") if path.exists() else 0


def _start(tmp_path, axes: str, progress: str, ckpt: Path, kwargs: dict) -> subprocess.Popen:
    script = textwrap.dedent(_SCRIPT).format(
        tests=str(TESTS), axes=axes, progress=progress, ckpt=str(ckpt), kwargs=kwargs
    )
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    return subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=env)


def _wait_for_records(proc, path: Path, n: int, timeout: float = 60.0) -> None:
    t_end = time.monotonic() + timeout
    while _records_written(path) < n:
        assert proc.poll() is None, "the map finished before it could be stopped"
        assert time.monotonic() < t_end, "no checkpoint records written"
        time.sleep(0.02)


def test_sigkill_then_resume_is_identical(tmp_path):
    """A map killed (SIGKILL: no cleanup at all) resumes from its checkpoint to the same bits as
    an uninterrupted one, computing only the missing points."""
    axes = {"joints[1].kr": np.logspace(9.0, 12.0, 8), "point_masses[0].x": np.linspace(2.0, 9.0, 5)}
    axes_src = "{'joints[1].kr': np.logspace(9.0, 12.0, 8), 'point_masses[0].x': np.linspace(2.0, 9.0, 5)}"
    ck = tmp_path / "map.ckpt"
    # chunks of one point, slowed by the progress callback, so that the kill lands mid-map
    proc = _start(tmp_path, axes_src, "lambda d, t: time.sleep(0.05)", ck, {"chunk_size": 1, "n_modes": 6})
    assert proc.stdout.readline().strip() == "start"
    _wait_for_records(proc, ck, 10)
    proc.kill()
    proc.wait(10)
    assert proc.returncode == -signal.SIGKILL
    m = flexlv.vehicle_stability_map(VK, axes, n_modes=6, progress=False, checkpoint=ck)
    assert 9 <= m.resumed < 40 and m.resumed + m.computed == 40
    _assert_same(m, flexlv.vehicle_stability_map(VK, axes, n_modes=6, progress=False))


def _key(axes: dict, n_modes: int, damping: float) -> str:
    names = tuple(axes)
    values = tuple(np.asarray(v, dtype=float) for v in axes.values())
    return vehicle_grid._map_key(
        vehicle_grid._structure(VK), names, values, n_modes, 4, [damping] * n_modes, None
    )
