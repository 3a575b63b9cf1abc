"""The fault-campaign harness itself must be able to fail: a NaN result, an exception of the
wrong type and a message that does not name the parameter are all caught."""

import math
import time

import numpy as np
import pytest
from hypothesis import given

from fault_campaign import COUNTS, Hang, assert_finite, bad_values, call, classified, markdown, no_hang


def _checked(x):
    if isinstance(x, bool) or not isinstance(x, (int, float)):
        raise TypeError(f"x must be a real number, got {x!r}")
    if not math.isfinite(x) or x <= 0:
        raise ValueError(f"x = {x} is out of range; allowed: 0 < x < inf")
    return math.sqrt(x)


@given(v=bad_values())
def test_a_validating_function_passes_the_campaign(v):
    assert call("harness", _checked, "x", {}, v) in ("result", "ValueError", "TypeError")


@pytest.fixture(autouse=True)
def _not_in_the_table():
    """The deliberate failures of these tests are the harness's own, not a stage's."""
    yield
    COUNTS.pop("harness-bad", None)


def test_a_failure_is_counted_by_its_class():
    with pytest.raises(AssertionError):
        call("harness-bad", lambda x: x * np.nan, "x", {}, 1.0)
    assert COUNTS["harness-bad"]["silent wrong"] == 1

    def unclear(x):
        raise ValueError("could not convert string to float")

    with pytest.raises(AssertionError):
        call("harness-bad", unclear, "x", {}, "abc")
    with pytest.raises(OverflowError):
        call("harness-bad", lambda x: math.exp(x), "x", {}, 1e308)
    assert COUNTS["harness-bad"]["unclear error"] == 2

    def hangs(x):
        return no_hang(time.sleep, 10.0, timeout=0.05)

    with pytest.raises(Hang):
        call("harness-bad", hangs, "x", {}, 1.0)
    assert COUNTS["harness-bad"]["hang"] == 1
    row = classified({"e": dict(COUNTS["harness-bad"]), "f": {"result": 2, "ValueError": 1, "TypeError": 1}})
    assert row["e"] == {"result": 0, "clear error": 0, "unclear error": 2, "silent wrong": 1, "hang": 1}
    assert row["f"] == {"result": 2, "clear error": 2, "unclear error": 0, "silent wrong": 0, "hang": 0}
    assert "| **total** | 8 | 2 | 2 | 2 | 1 | 1 |" in markdown(
        {"e": dict(COUNTS["harness-bad"]), "f": row["f"]}
    )


def test_a_nan_result_fails():
    with pytest.raises(AssertionError, match="non-finite"):
        call("harness-bad", lambda x: x * np.nan, "x", {}, 1.0)


def test_a_message_without_the_name_fails():
    def bad(x):
        raise ValueError("could not convert string to float")

    with pytest.raises(AssertionError, match="does not name"):
        call("harness-bad", bad, "x", {}, "abc")


def test_another_exception_type_propagates():
    def bad(x):
        raise OverflowError("x too large")

    with pytest.raises(OverflowError):
        call("harness-bad", bad, "x", {}, 1e308)


def test_non_finite_attributes_of_a_result_object_fail():
    class R:
        def __init__(self):
            self.p0 = math.inf
            self.kind = "flutter"

    with pytest.raises(AssertionError):
        assert_finite(R())
    assert_finite(R(), allow_inf=lambda r: r.kind == "flutter")


@given(v=bad_values(allow_huge=False))
def test_bounded_bad_values_stay_within_a_million_or_are_not_finite(v):
    if isinstance(v, float) and math.isfinite(v):
        assert abs(v) <= 1e6 or v in (1.7e308, -1.7e308, 1e20, -1e20)
