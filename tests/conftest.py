"""Shared pytest configuration: a deterministic hypothesis profile for CI, and every test run in
a fresh folder of its own."""

import os
import sys

# The fault campaign's harness (tests/fault_campaign.py) is imported by the campaign files of
# every stage folder, whatever pytest's import mode.
_HERE = os.path.dirname(os.path.abspath(__file__))
if _HERE not in sys.path:
    sys.path.insert(0, _HERE)

# Before numpy loads: the tests' dense eigenproblems are small, and a multi-threaded BLAS on a
# shared 2-core machine makes a 120×120 eigvals ~100× slower than one thread.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402 - after the BLAS setting above
from hypothesis import HealthCheck, settings  # noqa: E402

settings.register_profile(
    "ci",
    derandomize=True,
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile("dev", max_examples=60, deadline=None)
settings.load_profile("ci" if os.environ.get("CI") else os.environ.get("HYPOTHESIS_PROFILE", "dev"))


@pytest.fixture(autouse=True)
def _run_in_a_fresh_folder(tmp_path_factory, monkeypatch):
    """Every test runs in an empty folder of its own: a relative path a test passes (a hostile
    ``checkpoint="abc"``, a ``save("map.nc")``) lands there, never in the folder pytest was started
    from. (Hypothesis's example database was placed when hypothesis was imported, before this.)"""
    monkeypatch.chdir(tmp_path_factory.mktemp("cwd"))


def pytest_terminal_summary(terminalreporter):
    """The fault campaign's counts per entry point and class (see tests/fault_campaign.py),
    printed and written to build/fault_campaign.md."""
    try:
        from fault_campaign import CLASSES, FAILURES, classified, markdown, write_counts
    except ImportError:
        return
    table = write_counts()
    if not table:
        return
    terminalreporter.section("fault campaign: calls per entry point and class")
    terminalreporter.write_line(
        f"{'entry point':40s} {'calls':>6s}  " + "  ".join(f"{c:>13s}" for c in CLASSES)
    )
    total = dict.fromkeys(CLASSES, 0)
    for entry, row in classified(table).items():
        for c in CLASSES:
            total[c] += row[c]
        cells = "  ".join(f"{row[c]:13d}" for c in CLASSES)
        terminalreporter.write_line(f"{entry:40s} {sum(row.values()):6d}  {cells}")
    cells = "  ".join(f"{total[c]:13d}" for c in CLASSES)
    terminalreporter.write_line(f"{'total':40s} {sum(total.values()):6d}  {cells}")
    out = os.path.join(os.path.dirname(_HERE), "build", "fault_campaign.md")
    try:
        os.makedirs(os.path.dirname(out), exist_ok=True)
        with open(out, "w", encoding="utf-8") as fh:
            fh.write("# Fault campaign: calls per entry point and class\n\n" + markdown(table))
        terminalreporter.write_line(f"written to {out}")
    except OSError as exc:  # a read-only checkout: the table is printed above
        terminalreporter.write_line(f"fault campaign table not written: {exc}")
    if FAILURES:  # only with FLEXLV_FAULT_KEEP_GOING=1 (otherwise a failure fails its test)
        terminalreporter.section(f"fault campaign: {len(FAILURES)} unacceptable outcomes")
        for line in FAILURES:
            terminalreporter.write_line(line)
