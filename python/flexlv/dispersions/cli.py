"""``flexlv dispersions --config FILE.toml --out DIR``: a Monte Carlo run from a TOML file.

The configuration (every key but ``[parameters]`` optional)::

    # flexlv dispersions: the paper's loop, 1000 samples, 10 flight points
    n_samples = 1000          # 1 <= n_samples <= 1e7
    seed = 0                  # seed of the sampling plan
    sampling = "lhs"          # "lhs" (Latin hypercube) or "random"
    notches = ["none", "fixed", "adaptive"]
    t_end = 2.0               # s, length of the adaptive-notch simulation
    chunk_size = 64           # samples per chunk (default: sized by measured time)
    scheduler = ""            # a Dask scheduler address (tcp://host:port) to run on a cluster

    # flight points: thrusts in N ...
    p0 = [0.0, 5.0e9, 1.0e10]
    # ... or fractions of the nominal loop's critical thrust (one of the two)
    # p0_fraction_of_critical = [0.0, 0.2, 0.4, 0.6, 0.8, 0.9]

    [vehicle]                 # the paper's vehicle (Vehicle.paper_example) with:
    mass_per_length = 1500.0  # kg/m

    # one table per dispersed parameter: the scipy.stats distribution of the *factor* on the
    # nominal value, by name, with its positional args and keyword args
    [parameters.kr]
    distribution = "uniform"  # scipy.stats.uniform(loc=0.5, scale=1.0): factor in [0.5, 1.5]
    args = [0.5, 1.0]

    [parameters.ei]
    distribution = "lognorm"  # median 1, about 5 % spread
    args = [0.05]

Names: a vehicle field path, quoted (``[parameters."segments[1].ei"]``,
``[parameters."joints[0].kr"]``, ``[parameters."point_masses[0].mass"]``), a loop parameter
(damping, x_imu, tau, force_per_rad, kp, kd, ki, a1, a2, a3, a4, a6, b1, b2) or a short name of the
paper's vehicle (kr, ks: its joint; ei, mass_per_length: every segment). Any continuous
distribution is accepted (``distribution = "norm"``, ``args = [1.0, 0.05]``); a draw that makes
the vehicle or the loop unphysical is a failed sample, with its reason, not clipped (counted in
the summary). The run writes ``DIR/dispersions.nc`` (NetCDF, h5netcdf engine),
``DIR/dispersions_stability.png`` (probability of a stable loop against P0 per notch option, with
Wilson 95 % intervals) and ``DIR/dispersions_summary.json``; ``DIR/.checkpoint.flexlv`` lets an
interrupted run resume.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib  # type: ignore[import-not-found]

import numpy as np

__all__ = ["add_parser", "run", "read_config", "EXAMPLE"]

_KEYS = {
    "n_samples",
    "seed",
    "sampling",
    "notches",
    "t_end",
    "chunk_size",
    "scheduler",
    "p0",
    "p0_fraction_of_critical",
    "vehicle",
    "parameters",
}

#: The example configuration of the module docstring, as a TOML string.
EXAMPLE = """\
n_samples = 200
seed = 0
p0_fraction_of_critical = [0.0, 0.3, 0.6, 0.8, 0.9, 0.95]

[parameters.kr]
distribution = "uniform"
args = [0.5, 1.0]

[parameters.ei]
distribution = "lognorm"
args = [0.05]

[parameters.damping]
distribution = "uniform"
args = [0.5, 1.0]
"""


def add_parser(subparsers) -> argparse.ArgumentParser:
    """Add the ``dispersions`` subcommand to the ``flexlv`` parser's subparsers."""
    p = subparsers.add_parser(
        "dispersions",
        help="Monte Carlo stability of the pitch loop over dispersed parameters (NetCDF + figure)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--config", required=True, metavar="FILE.toml", help="the run's TOML configuration")
    p.add_argument("--out", default="out/dispersions", help="output folder (default: out/dispersions)")
    p.add_argument("--no-checkpoint", action="store_true", help="do not write or reuse a checkpoint")
    p.add_argument("--dpi", type=int, default=120, help="figure resolution (default: 120)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=run)
    return p


def _distribution(name: str, table) -> object:
    import scipy.stats as st
    from scipy.stats._distn_infrastructure import rv_continuous

    where = f"[parameters.{name}]"
    if not isinstance(table, dict):
        raise ValueError(f"{where} must be a table with distribution, args, kwargs")
    extra = set(table) - {"distribution", "args", "kwargs"}
    if extra:
        raise ValueError(f"{where}: unknown keys {sorted(extra)}; allowed: distribution, args, kwargs")
    dname = table.get("distribution")
    family = getattr(st, dname, None) if isinstance(dname, str) else None
    if not isinstance(family, rv_continuous):
        raise ValueError(f"{where}: distribution = {dname!r} is not a continuous scipy.stats distribution")
    args = table.get("args", [])
    kwargs = table.get("kwargs", {})
    if not isinstance(args, list) or not isinstance(kwargs, dict):
        raise ValueError(f"{where}: args must be a list and kwargs a table")
    for v in list(args) + list(kwargs.values()):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise ValueError(f"{where}: the distribution's arguments must be numbers, got {v!r}")
    try:
        return family(*args, **kwargs)
    except TypeError as exc:
        raise ValueError(f"{where}: {exc}") from None


#: Largest configuration file read (bytes).
MAX_CONFIG_BYTES = 1 << 20


def _read_toml(path: Path) -> dict:
    """The TOML table of a regular file of at most ``MAX_CONFIG_BYTES`` (a FIFO, a device or a
    folder is refused without reading it; a longer file without reading it all)."""
    from flexlv.io.files import read_regular

    raw = read_regular("--config", path, MAX_CONFIG_BYTES)
    try:
        return tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ValueError(f"--config {path}: not valid TOML ({exc})") from None
    except RecursionError:
        raise ValueError(f"--config {path}: not valid TOML (nested too deeply)") from None


def read_config(path) -> dict:
    """The validated keyword arguments of :func:`flexlv.dispersions` (plus ``scheduler``) from a
    TOML file (see the module docstring)."""
    import flexlv

    path = Path(path)
    cfg = _read_toml(path)
    unknown = set(cfg) - _KEYS
    if unknown:
        raise ValueError(f"--config {path}: unknown keys {sorted(unknown)}; allowed: {sorted(_KEYS)}")
    vehicle = cfg.get("vehicle", {})
    if not isinstance(vehicle, dict) or set(vehicle) - {"mass_per_length"}:
        raise ValueError(f"--config {path}: [vehicle] takes only mass_per_length (kg/m)")
    v = (
        flexlv.Vehicle.paper_example(vehicle["mass_per_length"])
        if "mass_per_length" in vehicle
        else flexlv.Vehicle.paper_example()
    )
    loop = flexlv.PitchLoop(v)
    params = cfg.get("parameters")
    if not isinstance(params, dict) or not params:
        raise ValueError(f"--config {path}: needs a [parameters.NAME] table per dispersed parameter")
    parameters = {name: _distribution(name, t) for name, t in params.items()}
    if ("p0" in cfg) == ("p0_fraction_of_critical" in cfg):
        raise ValueError(f"--config {path}: give exactly one of p0 (N) and p0_fraction_of_critical")
    if "p0" in cfg:
        p0s = cfg["p0"]
        if (
            not isinstance(p0s, list)
            or not p0s
            or not all(isinstance(p, (int, float)) and not isinstance(p, bool) for p in p0s)
        ):
            raise ValueError(
                f"--config {path}: p0 must be a non-empty list of thrusts in N, got {p0s!r}"[:300]
            )
    else:
        frac = cfg["p0_fraction_of_critical"]
        if not isinstance(frac, list) or not all(
            isinstance(f, (int, float)) and not isinstance(f, bool) and 0 <= f < 10 for f in frac
        ):
            raise ValueError(
                f"--config {path}: p0_fraction_of_critical must be a list of numbers 0 <= f < 10"
            )
        from flexlv.dispersions.run import critical_thrust

        p0s = np.asarray(frac, dtype=float) * critical_thrust(loop)
    scheduler = cfg.get("scheduler", "")
    if not isinstance(scheduler, str):
        raise ValueError(f"--config {path}: scheduler must be an address string")
    kwargs = dict(
        loop=loop,
        parameters=parameters,
        n_samples=cfg.get("n_samples", 100),
        p0s=p0s,
        notches=tuple(cfg.get("notches", ("none", "fixed", "adaptive"))),
        seed=cfg.get("seed", 0),
        sampling=cfg.get("sampling", "lhs"),
        t_end=cfg.get("t_end", 2.0),
        chunk_size=cfg.get("chunk_size"),
    )
    return {"kwargs": kwargs, "scheduler": scheduler or None}


def run(args: argparse.Namespace) -> int:
    """Run the ``dispersions`` subcommand: NetCDF, figure and summary in ``args.out``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from flexlv.dispersions.run import dispersions

    cfg = read_config(args.config)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    kwargs = cfg["kwargs"]
    ckpt = None if args.no_checkpoint else out / ".checkpoint.flexlv"
    ds = dispersions(
        **kwargs,
        executor=cfg["scheduler"],
        checkpoint=ckpt,
        progress=False if args.quiet else "auto",
    )
    nc = out / "dispersions.nc"
    ds.to_netcdf(nc, engine="h5netcdf")
    ax = ds.dispersions.plot()
    fig = ax.figure
    png = out / "dispersions_stability.png"
    fig.savefig(png, dpi=args.dpi, bbox_inches="tight")
    plt.close(fig)
    prob = ds.dispersions.stable_probability()
    summary = {
        "n_samples": int(ds.sizes["sample"]),
        "failed": int(ds["failed"].sum()),
        "p0_N": ds["p0"].values.tolist(),
        "probability_stable": {
            str(n): prob["probability"].sel(notch=n).values.tolist() for n in prob["notch"].values
        },
        "wilson95": {
            str(n): np.stack(
                [prob["lower"].sel(notch=n).values, prob["upper"].sel(notch=n).values], -1
            ).tolist()
            for n in prob["notch"].values
        },
        "netcdf": str(nc),
        "figure": str(png),
    }
    (out / "dispersions_summary.json").write_text(json.dumps(summary, indent=1))
    if not args.quiet:
        print(f"wrote {nc}, {png}", file=sys.stdout)
    return 0
