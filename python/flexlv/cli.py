"""The ``flexlv`` command line. Its main job, ``flexlv paper``, reproduces the study."""

from __future__ import annotations

import argparse
import sys

__all__ = ["main"]


def _cmd_paper(args: argparse.Namespace) -> int:
    from flexlv import paper

    paper.run(out=args.out, progress=not args.quiet)
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="flexlv", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("paper", help="reproduce the whole study (figures, summary.json, summary.md)")
    p.add_argument("--out", default="out/paper", help="output folder (default: out/paper)")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.set_defaults(func=_cmd_paper)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:  # bad input: a clear message, no traceback
        print(f"flexlv: error: {exc}", file=sys.stderr)
        return 2
