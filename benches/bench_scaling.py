"""The inputs of docs/scaling.md: cost and memory of a dispersion sample, and the Dask overhead.

    .venv/bin/python benches/bench_scaling.py            # about 1-2 minutes
    .venv/bin/python benches/bench_scaling.py --quick    # fewer repeats, 8 workers

1. In-process cost of ``flexlv.dispersions`` per sample and per thrust for each notch option
   alone (none, fixed, adaptive), in process CPU time (all threads), and the memory of the
   result Dataset per sample.
2. The Dask scheduler's overhead per task on a ``distributed.LocalCluster`` of many
   single-thread worker processes on 127.0.0.1: empty and tiny tasks, one at a time (latency)
   and all at once (throughput), with the scheduler's and the workers' own CPU time per task.
3. The same through flexlv's chunk runner (``flexlv._work.run_grid``) with the Client as
   executor: a trivial work (runner + Dask overhead per chunk) and a real dispersion run at two
   chunk sizes, with each worker's peak RSS and the pickled size of one chunk's arguments.

The machine may be shared: every line carries the 1-minute load average, and CPU times (the
process's own, the scheduler's, the workers') are the numbers to read where wall time is
polluted. Everything runs on 127.0.0.1 and stops by itself (the cluster is closed on exit).
"""

from __future__ import annotations

import argparse
import os
import pickle
import resource
import statistics
import time

import numpy as np

import flexlv
from _common import FRACTIONS, NOTCHES, PARAMETERS


def load() -> str:
    return f"[load {os.getloadavg()[0]:.1f}]"


def rss_mib() -> float:
    """Peak resident set size of this process, MiB (Linux: ru_maxrss in KiB)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def cpu_now() -> float:
    return time.process_time()


def noop(i):
    return i


def tiny(i):
    return sum(range(200)) + i


def trivial_compute(count: int) -> dict:
    """A chunk of a trivial GridWork: one float per point."""
    return {"x": np.zeros(count)}


def trivial_arguments(start: int, stop: int) -> tuple:
    return (stop - start,)


# ----------------------------------------------------------------------------------------------
# 1. in process
# ----------------------------------------------------------------------------------------------
def in_process(loop, p0s, n: int, repeats: int) -> dict:
    flexlv.dispersions(loop, PARAMETERS, 2, p0s, progress=False)  # imports and first-call set-up
    costs = {}
    for notch in NOTCHES:
        cpu, wall = [], []
        for r in range(repeats):
            t0, c0 = time.perf_counter(), cpu_now()
            ds = flexlv.dispersions(loop, PARAMETERS, n, p0s, notches=(notch,), seed=r, progress=False)
            wall.append(time.perf_counter() - t0)
            cpu.append(cpu_now() - c0)
        c = statistics.median(cpu) / (n * p0s.size)
        w = statistics.median(wall) / (n * p0s.size)
        costs[notch] = c
        print(
            f"in-process {notch:>8}: {1e3 * c:6.2f} ms CPU per sample and thrust "
            f"({1e3 * w:6.2f} ms wall; {n} samples x {p0s.size} thrusts, median of {repeats}) {load()}"
        )
    c0 = cpu_now()
    ds = flexlv.dispersions(loop, PARAMETERS, n, p0s, progress=False)
    both = (cpu_now() - c0) / (n * p0s.size)
    costs["all"] = both
    print(
        f"in-process all three notch options in one run: {1e3 * both:6.2f} ms CPU per sample and thrust "
        f"(the sum of the three runs alone {1e3 * sum(costs[k] for k in NOTCHES):6.2f}: building the "
        f"sample's loop and its open-loop modes are shared) {load()}"
    )
    per = ds.nbytes / n
    err = ds["error"].dtype
    print(
        f"result Dataset: {per:.0f} bytes per sample at {p0s.size} thrusts x 3 notches "
        f"(error column {err}); process peak RSS {rss_mib():.0f} MiB"
    )
    return {"cpu_per_case": costs, "bytes_per_sample": per}


class Meters:
    """CPU time of the scheduler and of all workers, less what they burn idle (heartbeats, event
    loops) over the same wall time, measured over ``idle_s`` s of doing nothing."""

    def __init__(self, client, idle_s: float = 2.0):
        self.client = client
        s0, w0, t0 = self._raw()
        time.sleep(idle_s)
        s1, w1, t1 = self._raw()
        self.idle = ((s1 - s0) / (t1 - t0), (w1 - w0) / (t1 - t0))
        print(
            f"idle CPU: scheduler {1e3 * self.idle[0]:.1f} ms/s, all workers {1e3 * self.idle[1]:.1f} ms/s "
            "(subtracted below)"
        )

    def _raw(self) -> tuple[float, float, float]:
        return (
            self.client.run_on_scheduler(cpu_now),
            sum(self.client.run(cpu_now).values()),
            time.perf_counter(),
        )

    def start(self) -> None:
        self.t = self._raw()

    def stop(self) -> tuple[float, float, float]:
        """(scheduler CPU, workers CPU, wall) since start, s, idle burn removed; the raw
        scheduler CPU (an upper bound) in ``self.raw_scheduler``."""
        s1, w1, t1 = self._raw()
        s0, w0, t0 = self.t
        dt = t1 - t0
        self.raw_scheduler = s1 - s0
        return s1 - s0 - self.idle[0] * dt, w1 - w0 - self.idle[1] * dt, dt


# ----------------------------------------------------------------------------------------------
# 2. Dask overhead per task
# ----------------------------------------------------------------------------------------------
def overhead(client, meters: Meters, n_tasks: int, repeats: int) -> None:
    n_workers = len(client.scheduler_info()["workers"])

    for fn in (noop, tiny):
        client.gather(client.map(fn, range(2 * n_workers), pure=False))  # warm every worker
        lat = []
        for i in range(20):
            t0 = time.perf_counter()
            client.submit(fn, i, pure=False).result()
            lat.append(time.perf_counter() - t0)
        walls, scpu, wcpu, raw = [], [], [], []
        for _ in range(repeats):
            meters.start()
            t0 = time.perf_counter()
            client.gather(client.map(fn, range(n_tasks), pure=False))
            walls.append(time.perf_counter() - t0)
            sc, wc, _ = meters.stop()
            scpu.append(sc)
            wcpu.append(wc)
            raw.append(meters.raw_scheduler)
        wall = statistics.median(walls)
        print(
            f"dask {fn.__name__:>4} tasks on {n_workers} workers: latency {1e3 * statistics.median(lat):5.2f} ms "
            f"(one at a time); {n_tasks} at once {n_tasks / wall:6.0f} tasks/s = "
            f"{1e3 * wall / n_tasks:5.3f} ms wall per task; CPU per task: scheduler "
            f"{1e3 * statistics.median(scpu) / n_tasks:5.3f} ms (raw, idle burn included: "
            f"{1e3 * statistics.median(raw) / n_tasks:5.3f} ms), workers "
            f"{1e3 * statistics.median(wcpu) / n_tasks:5.3f} ms {load()}"
        )


# ----------------------------------------------------------------------------------------------
# 3. through flexlv's runner
# ----------------------------------------------------------------------------------------------
def runner(
    client, meters: Meters, loop, p0s, n: int, n_trivial: int, chunks: tuple[int, ...], costs: dict
) -> None:
    from flexlv._work import GridWork, run_grid

    n_workers = len(client.scheduler_info()["workers"])
    work = GridWork(
        compute=trivial_compute,
        arguments=trivial_arguments,
        total=n_trivial,
        fields={"x": "<f8"},
        fill={"x": np.nan},
    )
    for k in (1, 8):
        meters.start()
        run_grid(work, executor=client, progress=False, chunk_size=k, max_chunk=10**6, unit="point", desc="")
        sc, wc, wall = meters.stop()
        m = n_trivial // k
        print(
            f"runner, trivial work, chunk {k}: {m} chunks, {1e3 * wall / m:5.3f} ms wall per chunk; CPU per chunk: "
            f"scheduler {1e3 * sc / m:5.3f} ms, workers {1e3 * wc / m:5.3f} ms {load()}"
        )

    flexlv.dispersions(loop, PARAMETERS, 2 * n_workers, p0s, executor=client, progress=False, chunk_size=1)
    from flexlv.dispersions.run import loop_spec

    spec = loop_spec(loop)
    per_case = costs["all"]
    for k in chunks:
        meters.start()
        ds = flexlv.dispersions(loop, PARAMETERS, n, p0s, executor=client, progress=False, chunk_size=k)
        sc, wc, wall = meters.stop()
        w = wc / (n * p0s.size)
        m = -(-n // k)
        args = (
            spec,
            {},
            tuple(PARAMETERS),
            np.zeros((k, len(PARAMETERS))),
            p0s,
            ("none", "fixed", "adaptive"),
        )
        size = len(pickle.dumps(args)) + sum(v.nbytes for v in ds.isel(sample=slice(0, k)).data_vars.values())
        print(
            f"runner, dispersions, chunk {k:3d}: {n} samples x {p0s.size} thrusts x 3 notches in {wall:5.1f} s wall; "
            f"workers {1e3 * w:6.2f} ms CPU per sample and thrust (in-process {1e3 * per_case:6.2f}); "
            f"scheduler {1e3 * sc / m:5.2f} ms CPU per chunk; about {size / 1024:.0f} KiB "
            f"sent and returned per chunk {load()}"
        )
    rss = client.run(rss_mib)
    print(
        f"peak RSS per worker after the runs: median {statistics.median(rss.values()):.0f} MiB, "
        f"max {max(rss.values()):.0f} MiB"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="fewer samples and repeats")
    ap.add_argument("--workers", type=int, default=8, help="single-thread workers of the LocalCluster (8)")
    a = ap.parse_args()
    if not 1 <= a.workers <= 32:
        raise SystemExit(f"--workers must be 1 .. 32, got {a.workers}")
    n, repeats, n_tasks, n_trivial = (8, 1, 200, 400) if a.quick else (16, 3, 1000, 1600)
    loop = flexlv.PitchLoop()
    p0s = np.array(FRACTIONS) * loop.critical_thrust()
    print(f"{load()} on {os.cpu_count()} logical cores")
    res = in_process(loop, p0s, n, repeats)

    import dask
    from distributed import Client, LocalCluster

    t0 = time.perf_counter()
    with dask.config.set({"distributed.worker.daemon": False, "distributed.logging.distributed": "error"}):
        with (
            LocalCluster(
                n_workers=a.workers,
                threads_per_worker=1,
                processes=True,
                host="127.0.0.1",
                dashboard_address=None,
                silence_logs=50,
            ) as cluster,
            Client(cluster) as client,
        ):
            client.wait_for_workers(a.workers, timeout=120)
            print(
                f"LocalCluster of {a.workers} single-thread worker processes up in {time.perf_counter() - t0:.1f} s"
            )
            meters = Meters(client)
            overhead(client, meters, n_tasks, repeats)
            n_runner = 2 * a.workers if a.quick else 4 * a.workers
            runner(client, meters, loop, p0s, n_runner, n_trivial, (1, 8), res["cpu_per_case"])


if __name__ == "__main__":
    main()
