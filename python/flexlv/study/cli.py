"""The ``flexlv`` command line. Its main job, ``flexlv paper``, reproduces the study."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

__all__ = ["main", "output_folder", "parse_axis"]


def output_folder(text: str, option: str = "--out") -> Path:
    """The output folder ``text`` of a command, created (with its parents) and checked writable.

    Raises
    ------
    ValueError
        ``text`` is empty or blank (it would mean the current folder), names an existing file,
        lies under a file, or cannot be created or written (a read-only or virtual file system
        such as /proc); the message names the option, the path and the reason.
    """
    if not isinstance(text, (str, Path)):
        raise TypeError(f"{option} must be a path, got {type(text).__name__}")
    if not str(text).strip():
        raise ValueError(
            f"{option} needs a folder name, got {str(text)!r} (use {option} . for the current folder)"
        )
    out = Path(text)
    if out.exists() and not out.is_dir():
        raise ValueError(f"{option} {str(out)!r} exists and is not a folder")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise ValueError(f"{option} {str(out)!r} lies under {str(parent)!r}, which is a file")
            break
    try:
        out.mkdir(parents=True, exist_ok=True)
        probe = out / f".flexlv-write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise ValueError(f"{option} {str(out)!r} cannot be written: {reason}") from None
    return out


def _cmd_paper(args: argparse.Namespace) -> int:
    out = output_folder(args.out)
    from flexlv.study import paper

    paper.run(out=out, progress=not args.quiet)
    return 0


#: Most values of one axis given on the command line.
MAX_AXIS_POINTS = 100_000


def _finite(text: str) -> float:
    import math

    v = float(text)
    if not math.isfinite(v):
        raise ValueError(f"{text.strip()!r} is not a finite number")
    return v


def _arg(name: str, convert, what: str):
    """argparse type: ``convert(text)``, the error naming the library's parameter ``name`` and
    saying ``what`` it must be."""

    def parse(text: str):
        try:
            return convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {what}, got {text!r}") from None

    return parse


def _int_arg(name: str):
    """argparse type: an integer, the error naming the library's parameter ``name``."""
    return _arg(name, int, "an integer")


def _float_arg(name: str):
    """argparse type: a finite real number, the error naming the parameter ``name``."""
    return _arg(name, _finite, "a finite real number")


def parse_axis(name: str, text: str):
    """An axis from the command line: ``a:b:n`` (n log-spaced values from a to b, a, b > 0),
    ``lin:a:b:n`` (linearly spaced), ``x,y,z`` (a list) or ``x`` (one value)."""
    import numpy as np

    t = text.strip()
    try:
        if ":" in t:
            parts = t.split(":")
            lin = parts[0].lower() == "lin"
            if lin:
                parts = parts[1:]
            if len(parts) != 3:
                raise ValueError("a range needs three fields a:b:n")
            a, b = _finite(parts[0]), _finite(parts[1])
            n = int(parts[2])
            if not 1 <= n <= MAX_AXIS_POINTS:
                raise ValueError(f"n must be 1 <= n <= {MAX_AXIS_POINTS}")
            if lin:
                return np.linspace(a, b, n)
            if not (a > 0 and b > 0):
                raise ValueError("a log-spaced range needs a > 0 and b > 0 (use lin:a:b:n otherwise)")
            return np.logspace(np.log10(a), np.log10(b), n)
        values = [_finite(v) for v in t.split(",") if v.strip()]
        if not 1 <= len(values) <= MAX_AXIS_POINTS:
            raise ValueError(f"needs 1 to {MAX_AXIS_POINTS} values")
        return np.array(values, dtype=float)
    except ValueError as exc:
        raise ValueError(
            f"--{name.replace('_', '-')} {text!r}: {exc}; expected a:b:n (log-spaced), "
            "lin:a:b:n, or a comma-separated list"
        ) from None


def _cmd_map(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from flexlv._validate import as_finite_float, as_int
    from flexlv.maps.grid import MapConvergence, check_map_arguments, stability_map

    l1 = parse_axis("l1", args.l1)
    kr = parse_axis("kr", args.kr)
    ks = parse_axis("ks", args.ks)
    check_map_arguments(l1, kr, ks, args.n_modes, args.n_monitor, args.chunk_size)  # before any output
    if args.converge is not None:
        from flexlv import _core

        as_int("converge", args.converge, args.n_modes + 1, _core.MAX_MODES)
    as_finite_float("rtol", args.rtol, 0.0, 1.0, "0 < rtol < 1", open_lo=True, open_hi=True)
    as_int("dpi", args.dpi, 10, 1200)
    if args.scheduler is not None and not args.scheduler.strip():
        raise ValueError("scheduler: needs a scheduler address, e.g. tcp://host:8786")
    out = output_folder(args.out)
    progress = False if args.quiet else "auto"
    executor = args.scheduler or None  # a Dask scheduler address: flexlv._work connects to it
    runs = [args.n_modes] + ([args.converge] if args.converge is not None else [])
    maps = []
    for n in runs:
        ckpt = None if args.no_checkpoint else out / f".checkpoint_N{n}.flexlv"
        out.mkdir(parents=True, exist_ok=True)
        m = stability_map(
            l1,
            kr,
            ks,
            n_modes=n,
            n_monitor=args.n_monitor,
            executor=executor,
            progress=progress,
            checkpoint=ckpt,
            chunk_size=args.chunk_size,
        )
        path = m.save(out / f"stability_map_N{n}.nc")
        maps.append(m)
        if not args.quiet:
            print(f"wrote {path}")
        if m.n_failed:
            print(
                f"flexlv: warning: {m.n_failed} configurations failed (N = {n}): {m.summary()['failure_reasons']}",
                file=sys.stderr,
            )
    m = maps[0]
    for i, l in enumerate(m.l1):
        fig = m.plot(l1_index=i, style=args.style)
        path = out / f"p0cr_l1_{l:g}_N{m.n_modes}.png"
        fig.savefig(path, dpi=args.dpi)
        plt.close(fig)
        if not args.quiet:
            print(f"wrote {path}")
    if len(maps) == 2:
        conv = MapConvergence(low=m, high=maps[1])
        fig = conv.plot(rtol=args.rtol)
        path = out / f"convergence_N{m.n_modes}_vs_N{maps[1].n_modes}.png"
        fig.savefig(path, dpi=args.dpi)
        plt.close(fig)
        if not args.quiet:
            print(f"wrote {path}")
            print(conv)
    if not args.quiet:
        print(m)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="flexlv", description=__doc__)
    from flexlv import __version__

    parser.add_argument("--version", action="version", version=f"flexlv {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser(
        "paper",
        help="reproduce the whole study (figures and their data, summary.json, summary.md, report.html)",
    )
    p.add_argument("--out", default="out/paper", help="output folder (default: out/paper)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_paper)

    p = sub.add_parser(
        "map",
        help="stability map P0cr over l1 x kr x ks (data file + one figure per l1)",
        description="Critical follower force over the grid l1 x kr x ks (paper Figs. 7-10). Axes: "
        "a:b:n = n log-spaced values from a to b, lin:a:b:n = linearly spaced, x,y,z = a list. "
        "Reruns with the same arguments resume from the checkpoint in --out.",
    )
    p.add_argument("--l1", default="0.2,0.4,0.6,0.8", help="joint positions (default: 0.2,0.4,0.6,0.8)")
    p.add_argument("--kr", default="1:1e4:41", help="rotational stiffness (default: 1:1e4:41)")
    p.add_argument("--ks", default="1e2:1e4:21", help="shear stiffness (default: 1e2:1e4:21)")
    p.add_argument(
        "--n-modes", type=_int_arg("n_modes"), default=8, help="Ritz modes N (default: 8, as the paper)"
    )
    p.add_argument(
        "--n-monitor", type=_int_arg("n_monitor"), default=4, help="monitored frequencies (default: 4)"
    )
    p.add_argument(
        "--converge",
        type=_int_arg("converge"),
        default=None,
        metavar="N",
        help="also compute the map at N modes and plot where --n-modes is not converged",
    )
    p.add_argument(
        "--rtol", type=_float_arg("rtol"), default=0.01, help="convergence threshold (default: 0.01)"
    )
    p.add_argument("--style", choices=("heatmap", "surface"), default="heatmap")
    p.add_argument("--dpi", type=_int_arg("dpi"), default=120, help="figure resolution (default: 120)")
    p.add_argument("--chunk-size", type=_int_arg("chunk_size"), default=None, help="configurations per chunk")
    p.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run the chunks on a Dask distributed cluster (scheduler address)",
    )
    p.add_argument("--no-checkpoint", action="store_true", help="do not write or reuse a checkpoint")
    p.add_argument("--out", default="out/map", help="output folder (default: out/map)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_map)
    from flexlv.dispersions.cli import add_parser as add_dispersions_parser

    add_dispersions_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:  # bad input: a clear message, no traceback
        print(f"flexlv: error: {exc}", file=sys.stderr)
        return 2
    except TimeoutError as exc:  # a cluster that does not answer: the message says which
        print(f"flexlv: error: {exc}", file=sys.stderr)
        return 3
    except OSError as exc:  # a file that cannot be read or written: which one and why, no traceback
        where = f" {exc.filename!r}" if exc.filename else ""
        print(f"flexlv: error:{where} {exc.strerror or exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # Ctrl-C: the long calls stop within a second, the finished
        # chunks are in the checkpoint (map, dispersions): a rerun resumes from them
        print(
            "flexlv: interrupted (Ctrl-C); map and dispersions resume from their checkpoint", file=sys.stderr
        )
        return 130
