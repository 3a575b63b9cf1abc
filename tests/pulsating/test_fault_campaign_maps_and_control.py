"""Fault campaign of the batch entry points of direction control and pulsating thrust: the
direction-control map, the pulsating stability chart and ``Vehicle.critical_thrust(control=...)``
with hostile values, one parameter at a time (see tests/fault_campaign.py). The valid calls are
small (two modes, a 1×1 or 2×1 grid) so that the campaign stays fast."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flexlv
from fault_campaign import Entry, bad_arrays, bad_counts, bad_values, cases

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


MAP = Entry(
    "direction_control_map",
    flexlv.direction_control_map,
    {"vehicle": V, "gains": [0.5], "sensor_x": [20.0], "n_modes": 2, "n_monitor": 2},
    check=_map_sane,
)
CHART = Entry(
    "pulsating_stability_chart",
    flexlv.pulsating_stability_chart,
    {
        "vehicle": V,
        "thrust": T0,
        "amplitudes": [0.0],
        "frequencies": [120.0],
        "n_modes": 2,
        "progress": False,
    },
    check=_chart_sane,
)
CRITICAL = "Vehicle.critical_thrust(control)"


@FAST
@cases(
    (MAP, bad_values(), ("gains", "sensor_x", "p0_max", "damping")),
    (MAP, bad_arrays(), ("gains", "sensor_x")),
    (MAP, bad_counts(), ("n_modes", "n_monitor")),
    (
        CHART,
        bad_values(allow_huge=False),
        ("thrust", "amplitudes", "frequencies", "tol", "damping", "chunk_size"),
    ),
    (CHART, bad_arrays(), ("amplitudes", "frequencies")),
    (CHART, bad_values(), ("control", "executor", "progress", "checkpoint", "vehicle")),
    (
        Entry(CRITICAL, V.critical_thrust, {"n_modes": 4, "control": CONTROL}, check=_critical_sane),
        bad_values(),
        ("p0_max", "rel_tol", "damping", "control"),
    ),
    (
        Entry(
            CRITICAL,
            V.critical_thrust,
            {"n_modes": 4, "n_monitor": 2, "control": CONTROL},
            check=_critical_sane,
        ),
        bad_counts(),
        ("n_modes", "n_monitor"),
    ),
)
@given(data=st.data())
def test_hostile_values(entry, values, names, data):
    entry.each(names, data.draw(values))
