"""Fault campaign of the batch entry points of direction control and pulsating thrust: the
direction-control map, the pulsating stability chart and ``Vehicle.critical_thrust(control=...)``
with hostile values, one parameter at a time (see tests/fault_campaign.py). The valid calls are
small (two modes, a 1×1 or 2×1 grid) so that the campaign stays fast."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings

import flexlv
from fault_campaign import bad_arrays, bad_counts, bad_values, call

V = flexlv.Vehicle.paper_example()
CRIT = V.critical_thrust()
T0 = 0.3 * CRIT.thrust
CONTROL = flexlv.DirectionControl(0.5, 20.0)
FAST = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _map_sane(m) -> None:
    """Every point computed, or failed with a reason; computed thrusts positive (inf: none)."""
    ok = m.kind != "failed"
    assert np.all(m.error[ok] == ""), m.error
    assert np.all(m.error[~ok] != ""), m.error
    t = m.thrust[ok & (m.kind != "none")]
    assert np.all(np.isfinite(t) & (t > 0)), t


def _chart_sane(c) -> None:
    """Every point finite with no failure, or NaN with its reason; unstable only where finite."""
    ok = np.isfinite(c.ln_rho)
    assert np.all(c.failure[ok] == "") and np.all(c.failure[~ok] != ""), c.failure
    assert not np.any(c.stable[~ok]), c.stable


def _critical_sane(c) -> None:
    assert c.kind in ("flutter", "divergence", "none")
    assert (c.kind == "none" and math.isinf(c.thrust)) or (math.isfinite(c.thrust) and c.thrust > 0)


@FAST
@given(v=bad_values())
def test_direction_control_map_scalars(v):
    kw = {"vehicle": V, "gains": [0.5], "sensor_x": [20.0], "n_modes": 2, "n_monitor": 2}
    for name in ("gains", "sensor_x", "p0_max", "damping"):
        call("direction_control_map", flexlv.direction_control_map, name, kw, v, check=_map_sane)


@FAST
@given(v=bad_arrays())
def test_direction_control_map_arrays(v):
    kw = {"vehicle": V, "gains": [0.5], "sensor_x": [20.0], "n_modes": 2, "n_monitor": 2}
    for name in ("gains", "sensor_x"):
        call("direction_control_map", flexlv.direction_control_map, name, kw, v, check=_map_sane)


@FAST
@given(v=bad_counts())
def test_direction_control_map_counts(v):
    kw = {"vehicle": V, "gains": [0.5], "sensor_x": [20.0], "n_modes": 2, "n_monitor": 2}
    for name in ("n_modes", "n_monitor"):
        call("direction_control_map", flexlv.direction_control_map, name, kw, v, check=_map_sane)


@FAST
@given(v=bad_values(allow_huge=False))
def test_pulsating_stability_chart_scalars(v):
    kw = {
        "vehicle": V,
        "thrust": T0,
        "amplitudes": [0.0],
        "frequencies": [120.0],
        "n_modes": 2,
        "progress": False,
    }
    for name in ("thrust", "amplitudes", "frequencies", "tol", "damping", "chunk_size"):
        call("pulsating_stability_chart", flexlv.pulsating_stability_chart, name, kw, v, check=_chart_sane)


@FAST
@given(v=bad_arrays())
def test_pulsating_stability_chart_arrays(v):
    kw = {
        "vehicle": V,
        "thrust": T0,
        "amplitudes": [0.0],
        "frequencies": [120.0],
        "n_modes": 2,
        "progress": False,
    }
    for name in ("amplitudes", "frequencies"):
        call("pulsating_stability_chart", flexlv.pulsating_stability_chart, name, kw, v, check=_chart_sane)


@FAST
@given(v=bad_values())
def test_pulsating_stability_chart_other_arguments(v):
    kw = {
        "vehicle": V,
        "thrust": T0,
        "amplitudes": [0.0],
        "frequencies": [120.0],
        "n_modes": 2,
        "progress": False,
    }
    for name in ("control", "executor", "progress", "checkpoint", "vehicle"):
        call("pulsating_stability_chart", flexlv.pulsating_stability_chart, name, kw, v, check=_chart_sane)


@FAST
@given(v=bad_values())
def test_vehicle_critical_thrust_with_control(v):
    kw = {"n_modes": 4, "control": CONTROL}
    for name in ("p0_max", "rel_tol", "damping", "control"):
        call("Vehicle.critical_thrust(control)", V.critical_thrust, name, kw, v, check=_critical_sane)


@FAST
@given(v=bad_counts())
def test_vehicle_critical_thrust_with_control_counts(v):
    kw = {"n_modes": 4, "n_monitor": 2, "control": CONTROL}
    for name in ("n_modes", "n_monitor"):
        call("Vehicle.critical_thrust(control)", V.critical_thrust, name, kw, v, check=_critical_sane)
