"""Fault campaign of the vehicle stage: Segment, Joint, PointMass, Vehicle and its methods,
forced_response, ModalVehicle.load and vehicle_stability_map with hostile values."""

import json

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import flexlv
from fault_campaign import Entry, bad_arrays, bad_counts, bad_values, call, cases

S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
SEGS = [S(4.0, 2e9, 400.0), S(6.0, 6e9, 900.0), S(10.0, 1.2e10, 1500.0)]
JOINTS = [J(4e8, 3e9), J(9e8, 6e9)]
PMS = [P(1.0, 300.0, 30.0), P(20.0, 500.0, 100.0)]
V = flexlv.Vehicle(SEGS, JOINTS, PMS, x_imu=2.0)
FAST = settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _inf_ok(r):
    return getattr(r, "kind", None) == "none"


def _any(r) -> None:
    """A result of any value is acceptable (only the errors are checked)."""


#: Each part: its class, valid fields, and the vehicle built around one such part.
PARTS = {
    "Segment": (
        S,
        dict(length=4.0, ei=2e9, mass_per_length=400.0),
        lambda s: flexlv.Vehicle([*SEGS[:2], s], JOINTS, []),
    ),
    "Joint": (J, dict(kr=4e8, ks=3e9, cr=0.0, cs=0.0), lambda j: flexlv.Vehicle(SEGS, [j, JOINTS[1]], PMS)),
    "PointMass": (P, dict(x=1.0, mass=300.0, inertia=30.0), lambda pm: flexlv.Vehicle(SEGS, JOINTS, [pm])),
}
VEHICLE = Entry("Vehicle", flexlv.Vehicle, dict(segments=SEGS, joints=JOINTS, point_masses=PMS), check=_any)
LOAD = Entry("ModalVehicle.load", flexlv.ModalVehicle.load, None, check=_any)
MAP = "vehicle_stability_map"


@FAST
@pytest.mark.parametrize("part", PARTS)
@given(v=bad_values())
def test_part_fields(part, v):
    cls, kw, vehicle = PARTS[part]
    for f in kw:
        call(part, lambda x, f=f: vehicle(cls(**{**kw, f: x})), f, None, v, check=_any)


@FAST
@cases(
    (VEHICLE, bad_values(), ("x_imu", "x_force")),
    (VEHICLE, bad_arrays(), ("segments", "joints", "point_masses")),
    (Entry("Vehicle.natural_frequencies", V.natural_frequencies, {}), bad_counts(), ("n",)),
    (Entry("Vehicle.natural_frequencies", V.natural_frequencies, dict(n=4)), bad_values(), ("p0",)),
    (
        Entry("Vehicle.critical_thrust", V.critical_thrust, dict(n_modes=8, n_monitor=4), check=_any),
        bad_counts(),
        ("n_modes", "n_monitor"),
    ),
    (
        Entry("Vehicle.critical_thrust", V.critical_thrust, {}, check=_any),
        bad_values(),
        ("damping", "p0_max"),
    ),
    (
        Entry("Vehicle.elastic_model", V.elastic_model, dict(p0=1e6)),
        bad_values(),
        ("p0", "damping", "x_imu", "x_force"),
    ),
    (
        Entry(
            "Vehicle.forced_response",
            V.forced_response,
            dict(p0=0.0, force=1.0, t=np.arange(0.0, 0.01, 1e-4)),
        ),
        bad_values(),
        ("p0", "x_force", "x_sensor", "damping", "divergence_bound"),
    ),
)
@given(data=st.data())
def test_hostile_values(entry, values, names, data):
    entry.each(names, data.draw(values))


@FAST
@given(v=bad_values())
def test_modal_vehicle_load(tmp_path_factory, v):
    good = V.modal_data(4).to_dict()
    for field in ("length", "x_imu", "frequencies", "damping", "geometric_stiffness"):
        d = json.loads(json.dumps(good))
        try:
            d[field] = v if not isinstance(v, np.ndarray) else v.tolist()
            text = json.dumps(d)
        except (TypeError, ValueError, OverflowError):
            continue
        path = tmp_path_factory.mktemp("m") / "modes.json"
        path.write_text(text)
        LOAD(field, path)


def test_modal_vehicle_load_rejects_damaged_files(tmp_path):
    p = tmp_path / "x.json"
    for text in ("", "not json", "[]", '{"format": "flexlv.modal", "version": 2}', "\x00\xff"):
        p.write_bytes(text.encode("latin-1"))
        LOAD("modal file" if text.startswith("{") or text == "[]" else "path", p)
    LOAD("path", tmp_path / "missing.json")


@FAST
@given(v=bad_arrays())
def test_vehicle_stability_map_values(v):
    call(
        MAP,
        lambda x: flexlv.vehicle_stability_map(V, {"joints[0].kr": x}),
        "joints[0].kr",
        None,
        v,
        check=_any,
    )


def test_vehicle_stability_map_paths():
    for bad in ("joints[5].kr", "segments[0].foo", "kr", "joints[0]kr"):
        call(MAP, lambda k: flexlv.vehicle_stability_map(V, {k: [1e9]}), "parameters", None, bad, check=_any)
    call(MAP, lambda k: flexlv.vehicle_stability_map(V, k), "parameters", None, {}, check=_any)
