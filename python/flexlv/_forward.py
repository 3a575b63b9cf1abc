"""Read-only attributes that show a value of an object the instance holds (``self._core.mass``,
``self.controller.kp``): each written once, by the path it reads and its docstring.

``length: float = forward("_structure.length", "Total length L, m.")`` in a class body is the
read-only property ``self._structure.length`` with that docstring (the annotation is the type
checkers' view of it); ``cached=True`` makes it a :func:`functools.cached_property`, read once
per instance.
"""

from __future__ import annotations

import functools
import operator
from typing import Any

__all__ = ["forward"]


def forward(path: str, doc: str | None = None, *, cached: bool = False) -> Any:
    """A read-only property whose value is ``self.<path>`` (a dotted path) and whose docstring
    is ``doc``; with ``cached`` a :func:`functools.cached_property`."""
    get = operator.attrgetter(path)
    if cached:
        prop = functools.cached_property(get)
        prop.__doc__ = doc
        return prop
    return property(get, doc=doc)
