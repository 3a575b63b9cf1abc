"""The properties of ``flexlv._core``'s classes in the stub, written from the extension itself.

Every class whose getters the binding writes from one field list carries the private class
attribute ``_fields``: the ``(name, type)`` of each getter in order, the type spelled as the stub
spells it. ``python -m flexlv._stubgen`` writes those properties into
``python/flexlv/_core.pyi`` (each class's properties replaced, in the place of the first one; the
rest of the stub untouched); ``--check`` only reports where the stub differs and exits 1.
"""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

from flexlv import _core

STUB = Path(__file__).with_name("_core.pyi")


def field_classes() -> dict[str, list[tuple[str, str]]]:
    """``{class name: [(field, stub type), ...]}`` of every class of ``_core`` with ``_fields``."""
    out = {}
    for name in sorted(dir(_core)):
        cls = getattr(_core, name)
        if isinstance(cls, type) and "_fields" in vars(cls):
            out[name] = [(str(f), str(t)) for f, t in vars(cls)["_fields"]]
    return out


def _properties(node: ast.ClassDef) -> list[ast.FunctionDef]:
    return [
        item
        for item in node.body
        if isinstance(item, ast.FunctionDef)
        and any(isinstance(d, ast.Name) and d.id == "property" for d in item.decorator_list)
    ]


def _norm(annotation: str) -> str:
    return ast.unparse(ast.parse(annotation, mode="eval"))


def differences(text: str, fields: dict[str, list[tuple[str, str]]]) -> list[str]:
    """Where the stub ``text`` does not declare exactly ``fields`` as each class's properties."""
    classes = {n.name: n for n in ast.parse(text).body if isinstance(n, ast.ClassDef)}
    out = []
    for name, want in fields.items():
        if name not in classes:
            out.append(f"{name}: not in the stub")
            continue
        have = [(p.name, ast.unparse(p.returns) if p.returns else "") for p in _properties(classes[name])]
        expected = [(f, _norm(t)) for f, t in want]
        if have != expected:
            out.append(f"{name}: the stub has {have}, the extension {expected}")
    return out


def written(text: str, fields: dict[str, list[tuple[str, str]]]) -> str:
    """``text`` with the properties of every class of ``fields`` written from the list."""
    lines = text.splitlines(keepends=True)
    tree = ast.parse(text)
    edits = []  # (first line, last line, replacement), 0-based, inclusive
    for node in tree.body:
        if not isinstance(node, ast.ClassDef) or node.name not in fields:
            continue
        block = "".join(f"    @property\n    def {f}(self) -> {t}: ...\n" for f, t in fields[node.name])
        props = _properties(node)
        if not props:
            raise SystemExit(f"{node.name}: no property in the stub to replace")
        for k, p in enumerate(props):
            first = min(d.lineno for d in p.decorator_list) - 1
            last = p.end_lineno if p.end_lineno is not None else p.lineno
            edits.append((first, last - 1, block if k == 0 else ""))
    for first, last, new in sorted(edits, reverse=True):
        lines[first : last + 1] = [new]
    return "".join(lines)


def main(argv: list[str]) -> int:
    fields = field_classes()
    text = STUB.read_text()
    if "--check" in argv:
        diff = differences(text, fields)
        for d in diff:
            print(d)
        return 1 if diff else 0
    new = written(text, fields)
    if new != text:
        STUB.write_text(new)
        # the project's formatter wraps the long lines as the rest of the stub is wrapped
        subprocess.run([sys.executable, "-m", "ruff", "format", "-q", str(STUB)], check=False)
        new = STUB.read_text()
    diff = differences(new, fields)
    for d in diff:
        print(d)
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
