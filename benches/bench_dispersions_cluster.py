"""A Monte Carlo campaign at scale: 10^5 samples x 2 thrusts x 3 notch options on a Dask
``LocalCluster`` of 2 single-thread worker processes (127.0.0.1 only), with progress, a
checkpoint, one worker killed mid-run (SIGKILL: Dask reruns its chunks on the other worker and
the nanny restarts it), then the same call resumed from the checkpoint, and a slice of samples
recomputed in this process: all three must agree bit for bit.

    .venv/bin/python benches/bench_dispersions_cluster.py                   # 10^5 samples (target <= 5 min)
    .venv/bin/python benches/bench_dispersions_cluster.py --samples 10000   # a shorter run

Also prints the CPU time per sample and thrust of one chunk in this process, for each notch
option alone and all three together (target <= 1 ms for all three), the bytes a chunk returns
per sample, and for the campaign the chunks the runner cut (their number and sizes, read from
the progress callback) and the wall time per sample. Up to ``--compare-all`` samples (default
20 000) the whole campaign is compared with the same run in this process; above, three slices of
1000 samples are recomputed here.
"""

from __future__ import annotations

import argparse
import os
import signal
import statistics
import tempfile
import threading
import time
from pathlib import Path

import numpy as np
import xarray as xr

import flexlv
from _common import FRACTIONS, NOTCHES, PARAMETERS
from flexlv.dispersions.parameters import check_parameters, draw_factors
from flexlv.dispersions.run import compute_samples, critical_thrust, loop_spec


def load() -> str:
    return f"[load {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores]"


def per_sample_cpu(loop, p0s, n: int = 200, repeats: int = 3) -> None:
    """CPU time of one chunk of ``n`` samples, per sample and thrust (median of ``repeats``)."""
    spec = loop_spec(loop)
    params = check_parameters(PARAMETERS, loop.vehicle)
    names = tuple(params)
    targets = {k: [list(t) for t in v[1]] for k, v in params.items()}
    factors = draw_factors(params, n, 0, "lhs")
    f_nom = np.array([loop.bending_frequency(p) for p in p0s])
    out = compute_samples(spec, targets, names, factors, p0s, NOTCHES, f_nom, 2.0)
    size = sum(v.nbytes for v in out.values())
    print(f"one chunk's result: {size / n:.0f} bytes per sample at {len(p0s)} thrusts x 3 notches")
    for notches in (("none",), ("fixed",), ("adaptive",), ("none", "fixed", "adaptive")):
        cpu = []
        for _ in range(repeats):
            c0 = time.thread_time()
            compute_samples(spec, targets, names, factors, p0s, notches, f_nom, 2.0)
            cpu.append(time.thread_time() - c0)
        ms = 1e3 * statistics.median(cpu) / (n * len(p0s))
        print(
            f"{load()} one chunk of {n} samples, notches {'+'.join(notches):20s}: {ms:6.3f} ms CPU per sample and thrust"
        )


def campaign(loop, p0s, n: int, out: Path, workers: int, compare_all: int) -> None:
    import distributed

    ckpt = out / "campaign.flexlv"
    done = {"n": 0, "t": time.perf_counter()}
    chunks: list[int] = []

    def progress(k, total):
        if k > done["n"]:
            chunks.append(k - done["n"])
        done["n"] = k
        now = time.perf_counter()
        if now - done["t"] > 15 or k == total:
            done["t"] = now
            print(f"  progress {k}/{total}", flush=True)

    with (
        distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        client.wait_for_workers(workers)
        pids = list(client.run(os.getpid).values())
        killed = {}

        def kill_one():
            while done["n"] < n // 3:
                time.sleep(0.2)
            os.kill(pids[0], signal.SIGKILL)
            killed["at"] = done["n"]

        killer = threading.Thread(target=kill_one, daemon=True)
        killer.start()
        t0, c0 = time.perf_counter(), time.process_time()
        ds = flexlv.dispersions(loop, PARAMETERS, n, p0s, executor=client, checkpoint=ckpt, progress=progress)
        wall, client_cpu = time.perf_counter() - t0, time.process_time() - c0
        print(
            f"{load()} {n} samples x {len(p0s)} thrusts x 3 notches on {workers} workers: {wall:6.1f} s wall "
            f"(target <= 300 s for 10^5 on 2), {1e3 * wall * workers / n:.2f} ms of worker wall time per "
            f"sample; client CPU {client_cpu:5.1f} s; worker {pids[0]} killed at "
            f"{killed.get('at', 'never')} samples; checkpoint {ckpt.stat().st_size / 1e6:.1f} MB"
        )
        sizes = np.array(chunks)
        print(
            f"  {sizes.size} chunks seen finishing (merged when several came back at once): "
            f"sizes min {sizes.min()}, median {int(np.median(sizes))}, max {sizes.max()}"
        )
        t0 = time.perf_counter()
        resumed = flexlv.dispersions(
            loop, PARAMETERS, n, p0s, executor=client, checkpoint=ckpt, progress=False
        )
        print(
            f"  resumed from the checkpoint in {time.perf_counter() - t0:.1f} s: {resumed.attrs['resumed_samples']} samples"
        )
    resumed.attrs["resumed_samples"] = ds.attrs["resumed_samples"]
    xr.testing.assert_identical(resumed, ds)
    # a slice recomputed here, in one chunk
    m = min(n, 1000)
    t0 = time.perf_counter()
    here = (
        flexlv.dispersions(loop, PARAMETERS, n, p0s, progress=False, checkpoint=None, chunk_size=None)
        if n <= compare_all
        else None
    )
    if here is not None:
        here.attrs["resumed_samples"] = ds.attrs["resumed_samples"]
        xr.testing.assert_identical(here, ds)
        print(
            f"  identical to the in-process run of the whole campaign ({time.perf_counter() - t0:.1f} s wall "
            f"in this process on {os.cpu_count()} cores)"
        )
    else:
        spec = loop_spec(loop)
        params = check_parameters(PARAMETERS, loop.vehicle)
        names = tuple(params)
        targets = {k: [list(t) for t in v[1]] for k, v in params.items()}
        factors = draw_factors(params, n, 0, "lhs")
        f_nom = ds["nominal_bending_frequency"].values
        for s0 in (0, n // 2, n - m):
            part = compute_samples(
                spec, targets, names, factors[s0 : s0 + m], p0s, ds["notch"].values.tolist(), f_nom, 2.0
            )
            for k in ("stable", "growth_rate", "growth_frequency", "notch_frequency", "gain_margin_db"):
                np.testing.assert_array_equal(part[k], ds[k].values[s0 : s0 + m])
        print(f"  identical to samples {0}, {n // 2}, {n - m} + {m} recomputed in this process")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--workers", type=int, default=2, help="single-thread worker processes")
    ap.add_argument("--compare-all", type=int, default=20_000, help="compare the whole run up to this size")
    ap.add_argument("--skip-campaign", action="store_true")
    args = ap.parse_args()
    loop = flexlv.PitchLoop()
    p0s = np.array(FRACTIONS) * critical_thrust(loop)
    per_sample_cpu(loop, p0s)
    if not args.skip_campaign:
        with tempfile.TemporaryDirectory() as d:
            campaign(loop, p0s, args.samples, Path(d), args.workers, args.compare_all)


if __name__ == "__main__":
    main()
