"""Checkpointed stability maps: an interrupted sweep resumes and loses no finished work."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest

import flexlv
from flexlv._checkpoint import Checkpoint
from flexlv.maps import grid as maps

L1 = np.array([0.3, 0.7])
KR = np.logspace(0, 4, 6)
KS = np.logspace(2, 4, 3)
TOTAL = 36
CHUNK = 5  # -> 8 chunks, the last one of 1 configuration
N_CHUNKS = 8


class Interrupt(Exception):
    pass


def _same(a, b):
    for name in ("p0cr", "kind", "modes", "frequency", "thrust_max", "error"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), name


@pytest.fixture(scope="module")
def uninterrupted():
    return flexlv.stability_map(L1, KR, KS, progress=False)


def count_chunks(monkeypatch, module, name: str, size) -> list[int]:
    """The list, growing, of the sizes (``size(*arguments)``) of the chunks that ``module.name``
    computes in this process from now on."""
    calls: list[int] = []
    real = getattr(module, name)

    def wrapped(*args):
        calls.append(size(*args))
        return real(*args)

    monkeypatch.setattr(module, name, wrapped)
    return calls


def interrupt_after(k: int, chunk: int, total: int):
    """A progress callback of a computation of ``total`` points that raises :class:`Interrupt`
    once ``k`` chunks of ``chunk`` points are done."""

    def progress(done, t):
        assert t == total
        if done >= k * chunk:
            raise Interrupt(f"stop after {done}")

    return progress


@pytest.fixture
def counting(monkeypatch):
    """Counts the chunks actually computed in this process (and their sizes)."""
    return count_chunks(monkeypatch, maps, "compute_chunk", lambda l1, *_: l1.size)


def _interrupt_after(k):
    return interrupt_after(k, CHUNK, TOTAL)


def _interrupted(tmp_path, k: int):
    """The checkpoint of the map interrupted (in this process) after ``k`` chunks."""
    ck = tmp_path / "map.ckpt"
    with pytest.raises(Interrupt):
        flexlv.stability_map(L1, KR, KS, progress=_interrupt_after(k), checkpoint=ck, chunk_size=CHUNK)
    return ck


@pytest.mark.parametrize("k", [1, 3])
def test_serial_interrupt_then_resume(tmp_path, uninterrupted, counting, k):
    """In this process the chunks are sized by measured time (at most CHUNK points): the test
    counts points and records, not a chunk layout."""
    ck = _interrupted(tmp_path, k)
    assert max(counting) <= CHUNK
    done = sum(counting)
    assert k * CHUNK <= done < TOTAL
    records = Checkpoint(ck, {"key": maps._map_key(L1, KR, KS, 8, 4)}).records
    assert len(records) == len(counting) and sum(n for _, n, _ in records) == done
    counting.clear()
    m = flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=ck, chunk_size=CHUNK)
    assert sum(counting) == TOTAL - done  # only the remaining points are computed
    assert (m.resumed, m.computed) == (done, TOTAL - done)
    _same(m, uninterrupted)
    # a third run computes nothing at all
    counting.clear()
    m3 = flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=ck, chunk_size=CHUNK)
    assert counting == [] and m3.computed == 0
    _same(m3, uninterrupted)


class FailingPool(cf.ThreadPoolExecutor):
    """A one-thread pool whose chunks fail from the (k+1)-th submission on (a worker crash)."""

    def __init__(self, k):
        super().__init__(max_workers=1)
        self.k = k
        self.submitted = 0

    def submit(self, fn, *args, **kwargs):
        self.submitted += 1
        if self.submitted > self.k:

            def boom(*a, **kw):
                raise Interrupt("worker lost")

            return super().submit(boom, *args, **kwargs)
        return super().submit(fn, *args, **kwargs)


class CountingPool(cf.ThreadPoolExecutor):
    def __init__(self):
        super().__init__(max_workers=2)
        self.submitted = 0

    def submit(self, fn, *args, **kwargs):
        self.submitted += 1
        return super().submit(fn, *args, **kwargs)


def test_executor_failure_keeps_finished_chunks_and_resumes(tmp_path, uninterrupted):
    ck = tmp_path / "map.ckpt"
    with FailingPool(k=4) as ex, pytest.raises(Interrupt, match="worker lost"):
        flexlv.stability_map(L1, KR, KS, executor=ex, progress=False, checkpoint=ck, chunk_size=CHUNK)
    with CountingPool() as ex:
        m = flexlv.stability_map(L1, KR, KS, executor=ex, progress=False, checkpoint=ck, chunk_size=CHUNK)
        assert ex.submitted == N_CHUNKS - 4
    assert m.resumed == 4 * CHUNK
    _same(m, uninterrupted)


def test_resume_with_another_chunk_size_computes_only_missing_points(tmp_path, uninterrupted, counting):
    ck = _interrupted(tmp_path, 2)
    done = sum(counting)
    counting.clear()
    m = flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=ck, chunk_size=7)
    assert sum(counting) == TOTAL - done and max(counting) <= 7
    _same(m, uninterrupted)


def test_torn_record_is_dropped(tmp_path, uninterrupted, counting):
    ck = _interrupted(tmp_path, 2)
    first = len(counting)
    done = sum(counting)
    good = ck.stat().st_size
    with open(ck, "ab") as f:  # the process died while writing a third record
        f.write(b"CHNK" + b"\x07" * 40)
    counting.clear()
    m = flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=ck, chunk_size=CHUNK)
    assert sum(counting) == TOTAL - done
    _same(m, uninterrupted)
    assert ck.stat().st_size > good  # the tail was truncated, new records appended after it
    records = Checkpoint(ck, {"key": maps._map_key(L1, KR, KS, 8, 4)}).records
    assert len(records) == first + len(counting)


def test_checkpoint_of_other_arguments_is_refused(tmp_path):
    ck = tmp_path / "map.ckpt"
    flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=ck)
    size = ck.stat().st_size
    with pytest.raises(ValueError, match="checkpoint.*other arguments"):
        flexlv.stability_map(L1, KR, KS, n_modes=9, progress=False, checkpoint=ck)
    with pytest.raises(ValueError, match="checkpoint.*other arguments"):
        flexlv.stability_map(L1, KR[:-1], KS, progress=False, checkpoint=ck)
    assert ck.stat().st_size == size
    bad = tmp_path / "junk.ckpt"
    bad.write_bytes(b"hello")
    with pytest.raises(ValueError, match="not a flexlv checkpoint"):
        flexlv.stability_map(L1, KR, KS, progress=False, checkpoint=bad)


def test_progress_bar_and_callback(capsys):
    seen = []
    flexlv.stability_map(L1, KR[:2], KS, progress=lambda d, t: seen.append((d, t)), chunk_size=4)
    done = [d for d, _ in seen]
    assert {t for _, t in seen} == {12} and done[-1] == 12
    assert all(0 < b - a <= 4 for a, b in zip([0, *done], done))  # chunks of at most chunk_size
    flexlv.stability_map(L1, KR[:2], KS, progress=True, chunk_size=4)
    assert "12/12" in capsys.readouterr().err
    flexlv.stability_map(L1, KR[:2], KS, progress="auto", chunk_size=4)  # stderr is no terminal
    assert capsys.readouterr().err == ""
