"""``flexlv paper``: the whole study on the embedded defaults (grows with each stage)."""

from __future__ import annotations

import json
from pathlib import Path

import flexlv

__all__ = ["run"]


def run(out: str | Path = "out/paper", progress: bool = True) -> dict:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    summary: dict = {"flexlv_version": flexlv.__version__}
    (out / "summary.json").write_text(json.dumps(summary, indent=2))
    if progress:
        print(f"wrote {out / 'summary.json'}")
    return summary
