"""The documentation's own code: the page on checking a vehicle runs as written, and the table
of ranges it includes is made from the flexlv being documented."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _python_blocks(path: Path) -> list[str]:
    return re.findall(r"```python\n(.*?)```", path.read_text(encoding="utf-8"), re.S)


def test_checking_page_runs_as_written(tmp_path, monkeypatch):
    """Every Python block of docs/checking.md, in order, in one namespace (its asserts included)."""
    pytest.importorskip("control")
    blocks = _python_blocks(ROOT / "docs" / "checking.md")
    assert len(blocks) >= 4
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile("\n".join(blocks), "docs/checking.md", "exec"), namespace)
    # what the page claims, checked on the objects it made
    assert namespace["kind_fe"] == namespace["c"].kind
    assert bool(namespace["m"].stable[0])


def _limits():
    spec = importlib.util.spec_from_file_location("limits", ROOT / "docs" / "scripts" / "limits.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_limits_table_quotes_the_errors_flexlv_raises():
    """Each input of the table is refused today (no row reads "accepted"), with the message the
    table shows, and the exported constants are read from the core."""
    from flexlv import _core

    limits = _limits()
    for _rule, shown, thunk in limits._cases():
        with pytest.raises((ValueError, TypeError)) as exc:
            thunk()
        assert str(exc.value).replace("|", "\\|") in limits.error_table(), shown
    table = limits.exported_table()
    for name, _ in limits.EXPORTED:
        value = getattr(_core, name)
        shown = f"{value:g}" if isinstance(value, float) else str(value)
        assert f"| `{name}` | {shown} |" in table, name
    assert "accepted (no error)" not in limits.error_table()
