"""Side by side with the previous version: the jointed-beam critical force and the paper's map grid.

Part of ``make bench`` (not of ``make test``); on its own::

    .venv/bin/python benches/bench_previous.py [--rev REV] [--repeat 7] [--calls 400]

The previous version is the parent of the first commit that brought the general vehicle
(``git log -- rust/core/src/vehicle``), unless ``--rev`` names another. It is checked out in a
temporary git worktree, built with maturin into a wheel (``CARGO_TARGET_DIR`` = this checkout's
``target/``, so faer and nalgebra are reused and only the crates that differ compile; the
previous crates get their own hashed artefacts there) and installed without dependencies into
its own venv under ``build/previous/`` (numpy and the other runtime dependencies come from this
``.venv`` through a ``.pth`` line). The build is kept for the next run; ``--rebuild`` redoes it.

Both versions then run the same child script, alternately (previous, current, previous, ...),
so that a changing load on the shared machine hits both alike:

1. ``JointedBeam(0.2, 3000, 3000).ritz(8).critical_force(n_monitor=4)`` from scratch: the median
   per call over ``--repeat`` runs of ``--calls`` calls each;
2. the paper's map grid as ``flexlv paper`` computes it (``l1 = [0.2, 0.4, 0.6, 0.8]``,
   ``kr = logspace(0, 4, 41)``, ``ks = logspace(2, 4, 21)``, N = 8: 3444 configurations) with
   ``RAYON_NUM_THREADS=2``: the median wall time over ``--repeat`` runs.

Prints both medians, the ratio current/previous and the load average beside each, and checks
that the two versions give the same P0cr (1e-9 relative on the single case, the whole map).
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import sysconfig
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BUILD = ROOT / "build" / "previous"

CHILD = r"""
import json, os, sys, time
import numpy as np
import flexlv
spec = json.loads(sys.argv[1])
out = {"file": flexlv.__file__}
if spec["what"] == "beam":
    f = lambda: flexlv.JointedBeam(0.2, 3000.0, 3000.0).ritz(8).critical_force(n_monitor=4)
    c = f()
    for _ in range(20):
        f()
    t = time.perf_counter()
    for _ in range(spec["calls"]):
        f()
    out["per_call"] = (time.perf_counter() - t) / spec["calls"]
    out["p0"] = float(c.p0)
else:
    l1 = np.array([0.2, 0.4, 0.6, 0.8])
    kr, ks = np.logspace(0, 4, 41), np.logspace(2, 4, 21)
    flexlv.stability_map(l1, kr[:2], ks[:2], n_modes=8, progress=False)  # warm-up (pool, import)
    t = time.perf_counter()
    m = flexlv.stability_map(l1, kr, ks, n_modes=8, progress=False)
    out["wall"] = time.perf_counter() - t
    out["p0"] = np.asarray(m.p0cr).ravel().tolist()
out["load"] = os.getloadavg()[0]
print("RESULT " + json.dumps(out))
"""


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=ROOT, check=True, capture_output=True, text=True).stdout.strip()


def previous_revision() -> str:
    """Parent of the first commit touching rust/core/src/vehicle."""
    first = _git("log", "--format=%H", "--", "rust/core/src/vehicle").splitlines()[-1]
    return _git("rev-parse", f"{first}^")


def build_previous(rev: str, rebuild: bool) -> Path:
    """Builds ``rev`` into its own venv under build/previous; returns its python."""
    venv = BUILD / f"venv-{rev[:12]}"
    py = venv / "bin" / "python"
    if py.exists() and not rebuild:
        return py
    if venv.exists():
        shutil.rmtree(venv)
    BUILD.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="flexlv-previous-") as tmp:
        tree = Path(tmp) / "tree"
        _git("worktree", "add", "--detach", str(tree), rev)
        try:
            wheels = Path(tmp) / "wheels"
            env = dict(os.environ, CARGO_TARGET_DIR=str(ROOT / "target"))
            maturin = Path(sys.executable).with_name("maturin")
            subprocess.run(
                [str(maturin), "build", "--release", "-q", "-i", sys.executable, "--out", str(wheels)],
                cwd=tree,
                env=env,
                check=True,
            )
            subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
            site = Path(
                subprocess.run(
                    [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                    check=True,
                    capture_output=True,
                    text=True,
                ).stdout.strip()
            )
            wheel = next(wheels.glob("*.whl"))
            subprocess.run(
                [
                    sys.executable,
                    "-m",
                    "pip",
                    "install",
                    "-q",
                    "--no-deps",
                    "--target",
                    str(site),
                    str(wheel),
                ],
                check=True,
            )
            # numpy and the other runtime dependencies from this checkout's venv (after its own)
            (site / "zz_runtime_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
        finally:
            _git("worktree", "remove", "--force", str(tree))
    return py


def run(py: Path, spec: dict) -> dict:
    env = dict(os.environ, RAYON_NUM_THREADS="2", PYTHONNOUSERSITE="1")
    env.pop("PYTHONPATH", None)
    p = subprocess.run(
        [str(py), "-c", CHILD, json.dumps(spec)], env=env, capture_output=True, text=True, check=True, cwd="/"
    )
    line = next(ln for ln in p.stdout.splitlines() if ln.startswith("RESULT "))
    return json.loads(line[len("RESULT ") :])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rev", help="the previous version (default: before the general vehicle)")
    ap.add_argument("--repeat", type=int, default=7, help="runs of each measurement per version")
    ap.add_argument("--calls", type=int, default=400, help="critical-force calls per run")
    ap.add_argument("--rebuild", action="store_true", help="rebuild the previous version")
    a = ap.parse_args(argv)
    rev = _git("rev-parse", a.rev) if a.rev else previous_revision()
    cur_rev = _git("rev-parse", "--short", "HEAD")
    print(f"previous: {rev[:12]} ({_git('log', '-1', '--format=%s', rev)[:70]})")
    print(f"current:  {cur_rev} (this checkout, as installed in {Path(sys.executable).parent.parent})")
    prev_py = build_previous(rev, a.rebuild)
    pythons = {"previous": prev_py, "current": Path(sys.executable)}
    for name, py in pythons.items():
        print(f"  {name}: flexlv from {run(py, {'what': 'beam', 'calls': 1})['file']}")
    ok = True
    for what, key, unit, scale in (("beam", "per_call", "ms", 1e3), ("map", "wall", "s", 1.0)):
        res: dict[str, list[dict]] = {"previous": [], "current": []}
        for _ in range(a.repeat):
            for name, py in pythons.items():
                res[name].append(run(py, {"what": what, "calls": a.calls}))
        med = {n: statistics.median(r[key] for r in rs) for n, rs in res.items()}
        loads = {n: statistics.median(r["load"] for r in rs) for n, rs in res.items()}
        label = (
            "JointedBeam(0.2, 3000, 3000).ritz(8).critical_force(n_monitor=4), from scratch"
            if what == "beam"
            else "paper map grid 4 x 41 x 21 = 3444 configurations, N = 8, RAYON_NUM_THREADS=2"
        )
        print(f"\n{label} (median of {a.repeat}):")
        for n in ("previous", "current"):
            runs = ", ".join(f"{r[key] * scale:.3f}" for r in res[n])
            print(f"  {n:8s} {med[n] * scale:8.3f} {unit}   (load {loads[n]:.1f}; runs {runs})")
        print(f"  ratio current/previous: {med['current'] / med['previous']:.3f}")
        p_prev, p_cur = res["previous"][0]["p0"], res["current"][0]["p0"]
        if what == "beam":
            same = abs(p_prev - p_cur) <= 1e-9 * abs(p_prev)
        else:
            same = all(
                (x == y) or (abs(x - y) <= 1e-9 * abs(x)) or (x != x and y != y)
                for x, y in zip(p_prev, p_cur, strict=True)
            )
        print(f"  same P0cr (1e-9 relative): {'yes' if same else 'NO'}")
        ok &= same
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
