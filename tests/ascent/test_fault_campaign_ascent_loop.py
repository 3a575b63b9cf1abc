"""The fault campaign of the margins along the ascent: SloshTank, AscentLoop, its margins and its
simulation with hostile values (see tests/fault_campaign.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fault_campaign import bad_counts, bad_values, call
from flexlv.ascent_loop import AscentLoop, AscentMarginTable, AscentResponse, SloshTank, example_ascent_loop
from flexlv.flight import Engine

LOOP = example_ascent_loop(n_points=2)
SCHEDULE = LOOP.margins()


def _slosh_sane(s) -> None:
    assert isinstance(s, SloshTank) and 0 < s.mass_fraction <= 1 and s.length > 0


def _loop_sane(a) -> None:
    assert isinstance(a, AscentLoop) and math.isfinite(a.fs) and a.fs > 0


def _margins_sane(m) -> None:
    assert isinstance(m, AscentMarginTable) and m.n == 2 and np.all(np.isfinite(m.bending_frequency))


def _response_sane(r) -> None:
    assert isinstance(r, AscentResponse) and np.all(np.isfinite(r.theta))


@pytest.mark.parametrize("name", ["tank", "mass_fraction", "length", "hinge_offset", "damping"])
@settings(max_examples=25)
@given(v=bad_values())
def test_slosh_tank(name, v):
    kw = dict(tank="first_stage", mass_fraction=0.05, length=0.5, hinge_offset=0.1, damping=0.01)
    call("ascent_loop.SloshTank", SloshTank, name, kw, v, check=_slosh_sane)


@pytest.mark.parametrize(
    "name",
    [
        "ascent",
        "engine",
        "reference_area",
        "slosh",
        "sensors",
        "actuator",
        "controller",
        "filters",
        "fs",
        "n_modes",
        "damping",
    ],
)
@settings(max_examples=15, deadline=None)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ascent_loop(name, v):
    kw = dict(ascent=LOOP.ascent, engine=Engine(20.0), reference_area=2.0)
    call("ascent_loop.AscentLoop", AscentLoop, name, kw, v, check=_loop_sane)


@settings(max_examples=15, deadline=None)
@given(v=bad_values())
def test_margins(v):
    call("ascent_loop.AscentLoop.margins", LOOP.margins, "notch_frequency", {}, v, check=_margins_sane)
    call("ascent_loop.AscentLoop.margins", LOOP.margins, "criteria", {}, v, check=_margins_sane)


@pytest.mark.parametrize("name", ["schedule", "t_start", "t_end", "segment", "initial_attitude", "frozen"])
@settings(max_examples=12, deadline=None)
@given(v=bad_values())
def test_simulate(name, v):
    kw = dict(schedule=SCHEDULE, t_start=0.0, t_end=0.5, segment=0.25, initial_attitude=0.01, frozen=None)
    call("ascent_loop.AscentLoop.simulate", LOOP.simulate, name, kw, v, check=_response_sane)
