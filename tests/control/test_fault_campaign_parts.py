"""Fault campaign of the pitch loop's parts, its constructor by parts, ``PitchLoop.from_settings``
and ``PitchLoop.at``: hostile values one field at a time (see tests/fault_campaign.py). A part
that accepts a value must hold a finite number in range; a loop built from it must give a sane
operating point."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings

import flexlv
from fault_campaign import bad_counts, bad_values, call
from flexlv import control
from test_fault_campaign_loop import _margins_sane

FAST = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
LOOP = flexlv.PitchLoop()
P0 = 0.5 * LOOP.critical_thrust()

#: Each part with valid keyword arguments and its numeric fields.
PARTS = {
    "PDController": (control.PDController, {"kp": 2.0, "kd": 0.5}, ["kp", "kd", "ki", "delay_samples"]),
    "BandwidthDesign": (control.BandwidthDesign, {}, ["bandwidth", "damping", "ki", "delay_samples"]),
    "Actuator": (control.Actuator, {}, ["tau", "rate_limit", "deflection_limit"]),
    "SecondOrderActuator": (
        control.SecondOrderActuator,
        {"frequency": 20.0},
        ["frequency", "damping", "rate_limit", "deflection_limit"],
    ),
    "Imu": (control.Imu, {}, ["x"]),
    "TailForce": (control.TailForce, {}, ["force_per_rad", "x"]),
    "Rolloff": (control.Rolloff, {}, ["frequency", "damping"]),
    "Estimator": (control.Estimator, {}, ["band_low", "band_high", "highpass", "observer", "hold_level"]),
    "Notch": (control.Notch, {}, ["bandwidth", "f0", "forgetting", "start_factor"]),
}


#: Fields where inf means "none" (documented): the actuator's limits.
UNLIMITED = ("rate_limit", "deflection_limit")


def _part_sane(name: str):
    def check(part) -> None:
        v = getattr(part, name)
        if v is None or v is control.FROM_VEHICLE:
            return
        assert isinstance(v, (int, float)) and not isinstance(v, bool), (name, v)
        assert math.isfinite(v) or (name in UNLIMITED and v == math.inf), (name, v)

    return check


def _point_sane(op) -> None:
    """The operating point's margins as sane as the loop's own (tests/test_fault_campaign_loop.py)."""
    _margins_sane(op.margins())


@FAST
@given(v=bad_values())
def test_parts_fields(v):
    for entry, (cls, kw, fields) in PARTS.items():
        for name in fields:
            call(f"parts.{entry}", cls, name, kw, v, check=_part_sane(name))


@FAST
@given(v=bad_values())
def test_filter_chain_and_loop_by_parts(v):
    call("parts.FilterChain", control.FilterChain, "rolloff", {}, v, check=lambda r: None)
    call("parts.FilterChain", control.FilterChain, "notch", {}, v, check=lambda r: None)
    for name in (
        "controller",
        "actuator",
        "sensor",
        "effector",
        "filters",
        "fs",
        "rigid",
        "divergence_bound",
    ):
        call("PitchLoop(parts)", flexlv.PitchLoop, name, {}, v, check=lambda r: None)


@FAST
@given(v=bad_values())
def test_from_settings(v):
    for name in ("fs", "kp", "tau", "rolloff_hz", "notch_bandwidth", "forgetting", "x_imu", "bandwidth"):
        kw = {"kp": 2.0, "kd": 0.5} if name == "kp" else {}
        call("PitchLoop.from_settings", flexlv.PitchLoop.from_settings, name, kw, v, check=lambda r: None)


@FAST
@given(v=bad_counts())
def test_from_settings_counts(v):
    for name in ("n_modes", "delay_samples"):
        call("PitchLoop.from_settings", flexlv.PitchLoop.from_settings, name, {}, v, check=lambda r: None)


@FAST
@given(v=bad_values())
def test_at(v):
    kw = {"thrust": P0, "notch": "fixed"}
    for name in ("thrust", "notch", "notch_frequency", "notch_start", "elastic"):
        call("PitchLoop.at", LOOP.at, name, kw, v, check=_point_sane)
