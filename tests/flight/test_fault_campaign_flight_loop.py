"""Fault campaign of the pitch loop's flight parts (``PitchLoop(vehicle, engine=…, slosh=…,
aero=…, sensors=…, thrust=…)``): hostile values one keyword at a time (see
tests/fault_campaign.py). An accepted value must give a loop whose linear analysis at its thrust
is finite (at the launcher's lift-off thrust)."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flexlv
from fault_campaign import bad_values, call
from flexlv.control import SecondOrderActuator
from flexlv.flight import example_launcher

FAST = settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
L = example_launcher()
VALID = {
    "engine": L.engine,
    "slosh": list(L.slosh),
    "aero": L.aero,
    "sensors": list(L.sensors),
    "actuator": SecondOrderActuator(8.0, 0.7),
    "thrust": L.thrust,
}


def _loop(**kw):
    return flexlv.PitchLoop(L.vehicle, **kw)


def _sane(loop) -> None:
    e = loop.analyse(L.thrust, None)
    assert np.all(np.isfinite(e.z)) and isinstance(bool(e.stable), bool)


#: Hostile values of the parts' own types: a part where a list is wanted, lists of non-parts.
WRONG_PARTS = st.sampled_from(
    [L.engine, L.aero, L.sensors[0], L.slosh[0], [L.engine], [L.aero], [1.0], [None], (), "x", 1.0]
)


@FAST
@given(v=st.one_of(bad_values(), WRONG_PARTS))
def test_pitch_loop_flight_parts(v):
    for name in ("engine", "slosh", "aero", "sensors", "thrust"):
        call("PitchLoop(flight parts)", _loop, name, VALID, v, check=_sane)
