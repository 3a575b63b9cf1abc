"""The fault campaign: every public entry point called with hostile values.

Each ``test_fault_campaign_*.py`` file drives its stage's entry points through :func:`call`,
feeding one parameter at a time a value drawn from :func:`bad_values` (or :func:`bad_arrays`)
while the other parameters keep valid values. The only acceptable outcomes are

* a result whose numbers are all finite and sane (checked by the caller-supplied ``check``,
  default :func:`assert_finite`), or
* a ``ValueError`` or ``TypeError`` whose message names the parameter that was given the bad
  value (``ConvergenceError``, ``OverflowError``, ``AttributeError``, a NaN result, … all fail).

Every call is counted per entry point and per class (:data:`CLASSES`: result, clear error,
unclear error, silent wrong, hang); ``pytest`` prints the table at the end of the run and writes
it to ``build/fault_campaign.md`` (see ``tests/conftest.py``), and
``FLEXLV_FAULT_COUNTS=path.json`` also writes the raw counts to a file. Typical use::

    from fault_campaign import bad_values, call

    @given(v=bad_values())
    def test_jointed_beam_l1(v):
        call("JointedBeam", flexlv.JointedBeam, "l1", dict(l1=0.2, kr=3000.0, ks=3000.0), v)

``call(entry, fn, name, valid_kwargs, value)`` calls ``fn(**{**valid_kwargs, name: value})``; an
:class:`Entry` holds ``entry, fn, valid_kwargs, check`` once for the tests of one entry point
(``CHART.each(("thrust", "tol"), v)`` calls :func:`call` for each name).
For a parameter that is reached as ``segments[2].ei`` pass ``name="segments[2].ei"`` together
with a ``build`` function that makes the call: ``call(entry, build, name, None, value)`` calls
``build(value)`` and expects ``name`` in the message.

A bad value may be *acceptable* for some parameters (a huge but finite float may be in range):
then the result must be finite and sane. ``call`` never lets an unexpected exception type pass.
"""

from __future__ import annotations

import collections
import json
import math
import os
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from hypothesis import strategies as st

__all__ = [
    "COUNTS",
    "FAILURES",
    "assert_finite",
    "bad_arrays",
    "bad_counts",
    "bad_values",
    "CLASSES",
    "Entry",
    "cases",
    "Hang",
    "NEVER_READ",
    "call",
    "file_call",
    "classified",
    "hostile_files",
    "markdown",
    "no_hang",
    "write_counts",
]

#: COUNTS[entry][outcome] -> number of calls; outcome is "result", "ValueError" or "TypeError".
COUNTS: collections.defaultdict[str, collections.Counter] = collections.defaultdict(collections.Counter)
#: The unacceptable outcomes seen with ``FLEXLV_FAULT_KEEP_GOING=1`` (one line each).
FAILURES: list[str] = []


def bad_values(allow_huge: bool = True) -> st.SearchStrategy:
    """Scalars of every hostile kind: NaN, ±inf, huge and tiny magnitudes, zero and negative
    values, numeric and other strings, complex numbers, booleans, ``None``, containers and
    arbitrary objects."""
    special = st.sampled_from(
        [
            math.nan,
            math.inf,
            -math.inf,
            0.0,
            -0.0,
            -1.0,
            1e-300,
            -1e-300,
            5e-324,
            1.7e308,
            -1.7e308,
            1e20,
            -1e20,
            np.float64("nan"),
            np.float32("inf"),
            "1.0",
            "nan",
            "",
            "abc",
            b"1",
            1 + 2j,
            complex(3.0, 0.0),
            np.complex128(1 + 1j),
            True,
            False,
            np.bool_(True),
            None,
            [1.0],
            (1.0, 2.0),
            {},
            {"a": 1},
            object(),
            np.array([1.0, 2.0]),
            np.array([[math.nan]]),
        ]
    )
    floats = st.floats(allow_nan=True, allow_infinity=True)
    if not allow_huge:
        floats = st.one_of(
            st.floats(min_value=-1e6, max_value=1e6), st.sampled_from([math.nan, math.inf, -math.inf])
        )
    ints = st.integers(min_value=-(2**70), max_value=2**70)
    return st.one_of(special, floats, ints)


def bad_counts() -> st.SearchStrategy:
    """Values for a count or size parameter: negative, zero, huge, fractional, non-integers."""
    return st.one_of(
        st.sampled_from([-1, 0, 10**9, 2**63, 2**64 + 1, 1.5, math.nan, math.inf, "3", True, None, 3.0 + 0j]),
        st.integers(min_value=-(2**66), max_value=2**66),
    )


def bad_arrays() -> st.SearchStrategy:
    """Array-valued inputs: NaN/inf entries, wrong shapes, empty arrays, strings, complex,
    object and ragged lists."""
    return st.sampled_from(
        [
            np.array([]),
            np.array([math.nan]),
            np.array([1.0, math.inf]),
            np.array([[1.0, 2.0], [3.0, 4.0]]),
            np.zeros((2, 2, 2)),
            np.array([1 + 1j, 2.0]),
            np.array(["a", "b"]),
            np.array([1.0, None], dtype=object),
            [[1.0], [1.0, 2.0]],
            "1,2,3",
            None,
            True,
            np.full(3, np.inf),
            np.arange(3, dtype=np.int8),
        ]
    )


def _finite_leaves(x: Any, depth: int = 0):
    """Yield every number reachable in ``x`` (arrays, sequences, dataclass-like attributes)."""
    if depth > 4:
        return
    if isinstance(x, (bool, np.bool_, str, bytes)) or x is None:
        return
    if isinstance(x, (int, float, complex, np.number)):
        yield x
        return
    if isinstance(x, np.ndarray):
        if x.dtype.kind in "fciu":
            yield x
        return
    if isinstance(x, dict):
        for v in x.values():
            yield from _finite_leaves(v, depth + 1)
        return
    if isinstance(x, (list, tuple)):
        for v in x:
            yield from _finite_leaves(v, depth + 1)
        return


def assert_finite(result: Any, allow_inf: Callable[[Any], bool] | None = None) -> None:
    """Every number in ``result`` (scalars, arrays, lists, tuples, dicts; one level of a result
    object's public array/float attributes) is finite. ``allow_inf(result)`` may permit a
    documented infinite value (e.g. the critical force of a "none" outcome)."""
    if allow_inf is not None and allow_inf(result):
        return
    leaves = list(_finite_leaves(result))
    if not leaves and result is not None and not isinstance(result, (str, bytes, list, tuple, dict)):
        for k in dir(result):
            if k.startswith("_"):
                continue
            try:
                v = getattr(result, k)
            except Exception:  # noqa: BLE001 - a property that needs arguments or fails is not data
                continue
            if callable(v):
                continue
            leaves.extend(_finite_leaves(v))
    for leaf in leaves:
        a = np.asarray(leaf)
        if a.dtype.kind in "fc" and not np.all(np.isfinite(a)):
            raise AssertionError(f"non-finite number in the result: {a!r}")


def call(
    entry: str,
    fn: Callable[..., Any],
    name: str,
    valid_kwargs: dict[str, Any] | None,
    value: Any,
    check: Callable[[Any], None] = assert_finite,
) -> str:
    """Call ``fn`` with parameter ``name`` set to ``value`` and assert an acceptable outcome.

    Returns the outcome ("result", "ValueError" or "TypeError") after counting it under
    ``entry``. A ValueError/TypeError must name ``name`` (the part before any ``[`` or ``.`` is
    enough for nested names only when the full name is not used by the API). Any other
    exception propagates and fails the test.
    """
    kind = "unclear error"  # the class of an unacceptable outcome (see CLASSES)
    try:
        try:
            result = fn(value) if valid_kwargs is None else fn(**{**valid_kwargs, name: value})
        except (ValueError, TypeError) as exc:
            msg = str(exc)
            if name not in msg:
                raise AssertionError(
                    f"{entry}: {type(exc).__name__} for {name}={value!r} does not name {name!r}: {msg!r}"
                ) from exc
            outcome = type(exc).__name__
        else:
            kind = "silent wrong"
            check(result)
            outcome = "result"
    except Exception as exc:
        # an unacceptable outcome: counted by its class, and a failure of the test
        # (FLEXLV_FAULT_KEEP_GOING=1 counts it and goes on, to survey a stage before its fixes)
        if isinstance(exc, Hang):
            kind = "hang"
        COUNTS[entry][kind] += 1
        if os.environ.get("FLEXLV_FAULT_KEEP_GOING"):
            FAILURES.append(f"{entry}: {name}={value!r}: {kind}: {type(exc).__name__}: {exc}"[:300])
            return kind
        raise
    COUNTS[entry][outcome] += 1
    return outcome


@dataclass(frozen=True)
class Entry:
    """One entry point of the campaign: its name in the table, the callable, the valid keyword
    arguments the hostile value is set into (``None``: ``fn`` takes the value alone, see
    :func:`call`) and the check of a result."""

    entry: str
    fn: Callable[..., Any]
    valid_kwargs: dict[str, Any] | None
    check: Callable[[Any], None] = assert_finite

    def __call__(self, name: str, value: Any) -> str:
        """:func:`call` with parameter ``name`` set to ``value``: the outcome."""
        return call(self.entry, self.fn, name, self.valid_kwargs, value, check=self.check)

    def each(self, names: Iterable[str], value: Any) -> list[str]:
        """:func:`call` for each parameter of ``names`` in turn set to ``value``: the outcomes."""
        return [self(name, value) for name in names]


def cases(*rows: tuple[Entry, st.SearchStrategy, tuple[str, ...]]):
    """The rows ``(entry, values, names)`` as a ``pytest.mark.parametrize`` of a test taking
    ``entry, values, names`` and hypothesis's ``data``, which calls ``entry.each(names,
    data.draw(values))``: every name of a row gets the same hostile values."""
    import pytest

    return pytest.mark.parametrize(
        ("entry", "values", "names"), rows, ids=[f"{e.entry}-{names[0]}" for e, _, names in rows]
    )


class Hang(AssertionError):
    """A call still running after its time (:func:`no_hang`): the class "hang"."""


#: How long a call on a hostile file may block before the campaign calls it a hang (s). Not a
#: timing test: a correct reader refuses such a file at once, a wrong one blocks forever.
HANG_SECONDS = 120.0


def no_hang(fn: Callable[..., Any], *args: Any, timeout: float = HANG_SECONDS, **kwargs: Any) -> Any:
    """``fn(*args, **kwargs)`` in a daemon thread: its result or its exception, or an
    ``AssertionError`` if it is still running after ``timeout`` s (a FIFO or ``/dev/zero`` read
    forever), so that a hang is a failed test and not a hung suite."""
    out: dict[str, Any] = {}

    def run() -> None:
        try:
            out["result"] = fn(*args, **kwargs)
        except BaseException as exc:  # noqa: BLE001 - handed to the caller's thread
            out["error"] = exc

    t = threading.Thread(target=run, daemon=True, name=f"no_hang:{getattr(fn, '__name__', fn)}")
    t.start()
    t.join(timeout)
    if t.is_alive():
        raise Hang(f"{getattr(fn, '__name__', fn)}{args!r} still running after {timeout:g} s: a hang")
    if "error" in out:
        raise out["error"]
    return out.get("result")


#: The hostile files of :func:`hostile_files` that no reader may accept, whatever its format: not
#: a regular file, or larger than any reader reads.
NEVER_READ = frozenset(
    {"a_folder", "fifo", "dev_zero", "link_to_zero", "link_to_fifo", "sparse_10GB", "big_30MB"}
)


def file_call(
    entry: str, fn: Callable[[Path], Any], path: Path, check: Callable[[Any], None], line: int | None = None
) -> str:
    """:func:`call` of ``fn(path)`` under the hang guard (:func:`no_hang`), the parameter being
    the file's name: a sane result, or an error naming the file; a refusal of a fault on one
    ``line`` must be a ValueError naming that line. The outcome."""
    outcome = call(entry, lambda p: no_hang(fn, p), path.name, None, path, check=check)
    if outcome != "result" and line is not None:
        try:
            no_hang(fn, path)
        except ValueError as exc:
            assert f"line {line}" in str(exc), f"{entry}({path.name}): {exc} does not name line {line}"
        else:
            raise AssertionError(f"{entry}({path.name}): refused once, then read")
    return outcome


def hostile_files(
    folder: Path, good: bytes, line_of_fields: Callable[[str], bytes] | None = None
) -> dict[str, Path]:
    """Paths that a reader of text files must refuse (or read sanely) without hanging: a folder, a
    FIFO, ``/dev/zero`` and a symlink to it, an empty file, binary garbage, a sparse file
    declaring 10 GB, a 30 MB file, UTF-16 and invalid UTF-8, lines of 81, 161 and 200 000
    columns and, given ``line_of_fields(value)`` (the bytes of ``good`` with one number field
    replaced by ``value``), NaN and inf fields. ``good`` is a valid file's content."""
    folder.mkdir(parents=True, exist_ok=True)
    out: dict[str, Path] = {}

    def put(name: str, data: bytes) -> None:
        p = folder / name
        p.write_bytes(data)
        out[name] = p

    d = folder / "a_folder"
    d.mkdir(exist_ok=True)
    out["a_folder"] = d
    fifo = folder / "fifo"
    if not fifo.exists():
        os.mkfifo(fifo)
    out["fifo"] = fifo
    out["dev_zero"] = Path("/dev/zero")
    link = folder / "link_to_zero"
    if not link.is_symlink():
        link.symlink_to("/dev/zero")
    out["link_to_zero"] = link
    link_fifo = folder / "link_to_fifo"
    if not link_fifo.is_symlink():
        link_fifo.symlink_to(fifo)
    out["link_to_fifo"] = link_fifo
    out["missing"] = folder / "missing"
    put("empty", b"")
    put("blank_lines", b"\n\n   \n")
    put("garbage", bytes(np.random.default_rng(7).integers(0, 256, 4000, dtype=np.uint8)))
    put("garbage_no_nul", bytes(np.random.default_rng(8).integers(1, 256, 4000, dtype=np.uint8)))
    sparse = folder / "sparse_10GB"
    with open(sparse, "wb") as f:
        f.truncate(10**10)
    out["sparse_10GB"] = sparse
    put("big_30MB", good + b"\n" * (30_000_000 - len(good)))
    put("utf16", good.decode("latin-1").encode("utf-16"))
    put("bad_utf8", good + b"\xff\xfe\xc3\x28\n")
    put("truncated", good[: len(good) // 2])
    put("crlf", good.replace(b"\n", b"\r\n"))
    first, _, rest = good.partition(b"\n")
    for width in (81, 161, 200_000):
        put(f"line_{width}", first + b"\n" + b"1" * width + b"\n" + rest)
    if line_of_fields is not None:
        for v in ("nan", "NaN", "inf", "-inf", "1e999", "0x10", "1_0", "\u00bd"):
            put(f"field_{v.encode('ascii', 'replace').decode()}", line_of_fields(v))
    return out


def write_counts(path: str | os.PathLike[str] | None = None) -> dict[str, dict[str, int]]:
    """The counts as a plain dict, also written as JSON to ``path`` (or ``$FLEXLV_FAULT_COUNTS``)."""
    table = {k: dict(v) for k, v in sorted(COUNTS.items())}
    path = path or os.environ.get("FLEXLV_FAULT_COUNTS")
    if path:
        with open(path, "w", encoding="utf-8") as fh:
            json.dump(table, fh, indent=1, sort_keys=True)
    return table


#: The classes of the table: an acceptable result, a clear error (ValueError/TypeError naming
#: the parameter), and the unacceptable ones — an unclear error (another exception, or one not
#: naming the parameter), a silent wrong answer (a result failing its check: NaN, out of range)
#: and a hang (:func:`no_hang`).
CLASSES = ("result", "clear error", "unclear error", "silent wrong", "hang")


def classified(table: dict[str, dict[str, int]] | None = None) -> dict[str, dict[str, int]]:
    """The counts per entry point and class (:data:`CLASSES`)."""
    table = write_counts() if table is None else table
    out = {}
    for entry, outcomes in table.items():
        row = dict.fromkeys(CLASSES, 0)
        for outcome, n in outcomes.items():
            row["clear error" if outcome in ("ValueError", "TypeError") else outcome] += n
        out[entry] = row
    return out


def markdown(table: dict[str, dict[str, int]] | None = None) -> str:
    """The table by class as Markdown, a total row last."""
    rows = classified(table)
    head = "| entry point | calls | " + " | ".join(CLASSES) + " |"
    lines = [head, "|" + "---|" * (len(CLASSES) + 2)]
    total = dict.fromkeys(CLASSES, 0)
    for entry, row in rows.items():
        lines.append(f"| {entry} | {sum(row.values())} | " + " | ".join(str(row[c]) for c in CLASSES) + " |")
        for c in CLASSES:
            total[c] += row[c]
    lines.append(
        f"| **total** | {sum(total.values())} | " + " | ".join(str(total[c]) for c in CLASSES) + " |"
    )
    return "\n".join(lines) + "\n"
