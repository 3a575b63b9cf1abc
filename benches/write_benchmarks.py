"""Run every benchmark once and write docs/benchmarks.md from that run (``make bench``).

1. The criterion benches of the core (``cargo bench -p flexlv-core``): the median of each
   benchmark, read from criterion's own ``estimates.json``, with its 95 % confidence interval.
2. The Python benches (``benches/bench_*.py``), each beside its plain numpy/scipy (or plain
   Python) baseline: their printed medians and ratios, verbatim. ``bench_scaling.py`` prints the
   inputs of docs/scaling.md (cost and memory per sample, the Dask overhead per task and per
   chunk on a LocalCluster of single-thread workers on 127.0.0.1).

The page records the machine, the date, the load average before and after, the versions and the
git revision, so that one run can be told from another. Nothing in it is typed by hand.

    python benches/write_benchmarks.py [--out docs/benchmarks.md] [--quick]
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CRITERION = ROOT / "target" / "criterion"


def _sh(cmd: list[str], **kw) -> str:
    return subprocess.run(cmd, capture_output=True, text=True, check=True, cwd=ROOT, **kw).stdout.strip()


def _machine() -> dict[str, str]:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        mem = next(
            f"{int(line.split()[1]) / 2**20:.1f} GiB"
            for line in Path("/proc/meminfo").read_text().splitlines()
            if line.startswith("MemTotal")
        )
    except (OSError, StopIteration):
        mem = "unknown"
    import numpy
    import scipy

    import flexlv

    try:
        rev = _sh(["git", "rev-parse", "HEAD"])
    except (OSError, subprocess.CalledProcessError):
        rev = "none"
    return {
        "CPU": cpu,
        "logical cores": str(os.cpu_count()),
        "memory": mem,
        "platform": platform.platform(),
        "Python": platform.python_version(),
        "rustc": _sh(["rustc", "--version"]),
        "flexlv": flexlv.__version__,
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "git revision": rev,
    }


def _fmt_time(ns: float) -> str:
    for unit, scale in (("s", 1e9), ("ms", 1e6), ("µs", 1e3)):
        if ns >= scale:
            return f"{ns / scale:.3g} {unit}"
    return f"{ns:.3g} ns"


def _criterion(quick: bool) -> tuple[list[tuple[str, str, str]], float]:
    # the criterion targets only ([[bench]] of the core's Cargo.toml; the lib's libtest harness
    # does not take criterion's options)
    names = re.findall(r'\[\[bench\]\]\s*name\s*=\s*"([^"]+)"', (ROOT / "rust/core/Cargo.toml").read_text())
    args = ["cargo", "bench", "-p", "flexlv-core"]
    for n in names:
        args += ["--bench", n]
    args += ["--", "--noplot"]
    args += (
        ["--warm-up-time", "0.5", "--measurement-time", "1"]
        if quick
        else ["--warm-up-time", "1", "--measurement-time", "3"]
    )
    t0 = time.time()
    subprocess.run(args, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    rows = []
    for est in sorted(CRITERION.glob("**/new/estimates.json")):
        if est.stat().st_mtime < t0:  # a benchmark of an earlier run, not of this one
            continue
        bench = json.loads((est.parent / "benchmark.json").read_text())
        e = json.loads(est.read_text())["median"]
        ci = e["confidence_interval"]
        rows.append(
            (
                bench["full_id"],
                _fmt_time(e["point_estimate"]),
                f"{_fmt_time(ci['lower_bound'])} – {_fmt_time(ci['upper_bound'])}",
            )
        )
        RAW[bench["full_id"]] = e["point_estimate"]
    return rows, time.time() - t0


# criterion medians of this run in ns, by benchmark id (for the floors below)
RAW: dict[str, float] = {}

# The dependent operations on the per-sample chain of each recurrence (docs/theory.md §6.4 and
# the doc comments of rust/core/src/notch): (what, its chain, the criterion row of its 4096-sample
# block, the chain as a sum of latency_floor rows, the target in ns per sample).
FLOORS = (
    (
        "adaptive notch",
        "α(n−1) → α(n): α², then the numerator and R(n) by Estrin (mul, add; mul, add), then the division",
        "notch_block4096/adaptive",
        {"mul": 2, "add": 2, "div": 1},
        8.0,
    ),
    (
        "adaptive notch with fused multiply-adds",
        "the same chain if the two multiply-add pairs were fused (not built: see below)",
        None,
        {"fma": 2, "div": 1},
        8.0,
    ),
    (
        "fixed notch",
        "w(n−1) → w(n): one multiplication by α(1+β), one subtraction",
        "notch_block4096/fixed",
        {"mul": 1, "add": 1},
        3.0,
    ),
)


def _cpu_mhz() -> float | None:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("cpu MHz"):
                return float(line.split(":", 1)[1])
    except (OSError, ValueError):
        pass
    return None


def _floors() -> list[str]:
    lat = {op: RAW.get(f"latency_floor/{op}") for op in ("add", "mul", "div", "fma")}
    if any(lat[op] is None for op in ("add", "mul", "div")):
        return []
    per = {op: v / 1024 for op, v in lat.items() if v is not None}  # CHAIN = 1024 per iteration
    out = [
        "## Latency floors of the per-sample recurrences",
        "",
        "A recurrence whose next value needs the previous one cannot run faster than the latency "
        "of its dependent operations, whatever the throughput of the core. `latency_floor/*` above "
        "times chains of 1024 dependent operations in this run (per operation: "
        + ", ".join(f"{op} {v:.2f} ns" for op, v in per.items())
        + "); the floor of each chain is the sum of its operations, and the ratio measured/floor "
        "shows how much of the time is the chain itself (both measured under the same load).",
        "",
        "| recurrence | dependent chain per sample | floor (this run) | in additions | measured "
        "| measured/floor | target | the target needs one addition ≤ |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for what, chain, row, ops, target in FLOORS:
        if any(op not in per for op in ops):
            continue
        floor = sum(k * per[op] for op, k in ops.items())
        adds = floor / per["add"]
        meas = RAW.get(row) / 4096 if row and row in RAW else None
        m = f"{meas:.2f} ns" if meas else "—"
        r = f"{meas / floor:.2f}" if meas else "—"
        ops_s = " + ".join(f"{k}·{op}" for op, k in ops.items())
        out.append(
            f"| {what} | {chain} ({ops_s}) | {floor:.2f} ns | {adds:.1f} | {m} | {r} | {target:g} ns "
            f"| {target / adds:.2f} ns |"
        )
    mhz = _cpu_mhz()
    out += [
        "",
        f"One addition takes {per['add']:.2f} ns in this run"
        + (
            f"; its latency is a few cycles (3 on current x86-64 cores), {3e3 / mhz:.2f} ns at the "
            f"{mhz:.0f} MHz /proc/cpuinfo reports"
            if mhz
            else ""
        )
        + ". A target that needs a shorter addition than the core has cannot be met by any "
        "ordering of the same recurrence.",
    ]
    out += [
        "",
        "The adaptive notch's chain already has the fewest dependent operations its update "
        "allows (the products with α(n−1) taken last, Eq. 6.4.8): two multiply-add levels and "
        "one division, which alone costs several additions. Fusing the multiply-adds would "
        "shorten the chain by the latency of two additions, but the portable (x86-64 baseline) "
        "build has no FMA, and a second, FMA-only numerical path would break the tested identity "
        "of block and sample-by-sample processing. The fixed notch's chain is one multiplication "
        "and one addition; what it takes above that is the per-sample input check and the loop.",
        "",
    ]
    return out


def _python_benches(quick: bool) -> list[tuple[str, str, float]]:
    out = []
    quick_flags = {
        "bench_critical_force.py": ["--quick"],
        "bench_maps.py": ["--quick"],
        "bench_scaling.py": ["--quick"],  # the inputs of docs/scaling.md (a LocalCluster on 127.0.0.1)
    }
    for script in sorted((ROOT / "benches").glob("bench_*.py")):
        cmd = [sys.executable, str(script)] + (quick_flags.get(script.name, []) if quick else [])
        t0 = time.time()
        res = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, check=True)
        out.append((script.name, res.stdout.rstrip(), time.time() - t0))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--quick", action="store_true", help="short runs (a smoke test, not for the page)")
    a = ap.parse_args(argv)
    start = dt.datetime.now(dt.timezone.utc)
    load0 = os.getloadavg()
    machine = _machine()
    rows, crit_s = _criterion(a.quick)
    pys = _python_benches(a.quick)
    load1 = os.getloadavg()

    lines = [
        "# Benchmarks",
        "",
        f"Written by `make bench` (`benches/write_benchmarks.py`) from one run on "
        f"{start:%Y-%m-%d %H:%M} UTC{' (quick settings)' if a.quick else ''}. Do not edit by hand: run "
        "`make bench` again.",
        "",
        "Load average (1 min) before the run "
        f"{load0[0]:.1f}, after {load1[0]:.1f}, on {machine['logical cores']} logical cores. On a shared "
        "machine wall-clock medians grow with the load; the ratios against the baselines, measured "
        "side by side in the same process, are the steadier numbers.",
        "",
        "## Machine",
        "",
        "| | |",
        "|---|---|",
        *[f"| {k} | {v} |" for k, v in machine.items()],
        "",
        "## Core (criterion)",
        "",
        f"`cargo bench -p flexlv-core` ({crit_s:.0f} s): median time per iteration and its 95 % "
        "confidence interval, from criterion's `estimates.json`.",
        "",
        "| benchmark | median | 95 % CI |",
        "|---|---|---|",
        *[f"| `{n}` | {m} | {ci} |" for n, m, ci in rows],
        "",
        *_floors(),
        "## Python API beside its baselines",
        "",
        "Each script times flexlv's public call and the same computation written plainly with "
        "numpy/scipy (or plain Python), and prints medians and ratios; its docstring says what is "
        "compared.",
        "",
    ]
    for name, text, secs in pys:
        lines += [f"### `benches/{name}` ({secs:.0f} s)", "", "```text", text, "```", ""]
    Path(a.out).write_text("\n".join(lines))
    print(f"wrote {a.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
