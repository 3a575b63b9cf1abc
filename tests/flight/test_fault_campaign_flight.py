"""The fault campaign of the flight plant: every field of every part, every parameter of
:func:`flexlv.flight.plant`, :func:`~flexlv.flight.nulling_blend`, :func:`~flexlv.flight.save_mat`
and :meth:`Launcher.plant` with hostile values, one at a time (see tests/fault_campaign.py)."""

from __future__ import annotations

import math
import os
from dataclasses import asdict

import control
import numpy as np
import pytest
import scipy.io
from hypothesis import given, settings
from hypothesis import strategies as st

import flexlv
from fault_campaign import assert_finite, bad_arrays, bad_counts, bad_values, call
from flexlv.flight import example_launcher, nulling_blend, plant, save_mat
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode, TransverseForce

VEHICLE = flexlv.Vehicle.paper_example()
L = VEHICLE.length
LAUNCHER = example_launcher()

PARTS = {
    "Engine": (Engine, dict(x_gimbal=L, mass=100.0, cg_offset=0.5, inertia=10.0)),
    "SloshMode": (SloshMode, dict(x_hinge=0.5 * L, mass=500.0, length=0.5, damping=0.01)),
    # a valid part's fields as keyword arguments (dataclasses.asdict)
    "Aerodynamics": (Aerodynamics, asdict(Aerodynamics(2e4, 400.0, 2.0, 2.5, 5.0, 0.3))),
    "Sensor": (Sensor, dict(kind="attitude", x=2.0, weight=1.0)),
    "TransverseForce": (TransverseForce, dict(x=L, force_per_rad=1e5)),
}
FIELDS = [(part, f) for part, (_, kw) in PARTS.items() for f in kw]


def _part_sane(obj) -> None:
    """A part built from a hostile value holds finite numbers only."""
    for k, v in vars(obj).items():
        if not isinstance(v, str):
            assert isinstance(v, float) and math.isfinite(v), f"{type(obj).__name__}.{k} = {v!r}"


@pytest.mark.parametrize("part,field", FIELDS)
@settings(max_examples=25)
@given(v=bad_values())
def test_part_fields(part, field, v):
    cls, kw = PARTS[part]
    call(part, cls, field, kw, v, check=_part_sane)


def _sys_sane(sys) -> None:
    assert isinstance(sys, control.StateSpace)
    for m in (sys.A, sys.B, sys.C, sys.D):
        assert np.all(np.isfinite(np.asarray(m))), "non-finite plant matrix"
    n = sys.nstates
    assert sys.A.shape == (n, n) and sys.B.shape == (n, 1) and len(sys.state_labels) == n


PLANT = dict(
    vehicle=VEHICLE,
    thrust=2.0e5,
    engine=None,
    transverse_force=None,
    actuator=None,
    slosh=(SloshMode(x_hinge=0.5 * L, mass=500.0, length=0.5, damping=0.01),),
    aero=Aerodynamics(2e4, 400.0, 2.0, 2.5, 5.0, 0.3),
    sensors=None,
    n_modes=2,
    damping=0.005,
)
PLANT_NAMES = [name for name in PLANT if name != "n_modes"]  # the count has its own test


@pytest.mark.parametrize("name", PLANT_NAMES)
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_plant(name, v):
    call("flight.plant", plant, name, PLANT, v, check=_sys_sane)


@settings(max_examples=25)
@given(v=bad_counts())
def test_plant_n_modes(v):
    call("flight.plant", plant, "n_modes", PLANT, v, check=_sys_sane)


@pytest.mark.parametrize("index", [0, 1])
@settings(max_examples=20)
@given(v=bad_values())
def test_plant_items_of_lists(index, v):
    """A hostile item inside ``slosh`` or ``sensors`` is named by its index."""
    good = [Sensor("attitude", 2.0), Sensor("rate", 2.0)]
    good[index] = v
    call(
        "flight.plant",
        lambda s: plant(VEHICLE, 2e5, sensors=s, n_modes=1),
        f"sensors[{index}]",
        None,
        good,
        check=_sys_sane,
    )


def test_plant_parts_out_of_the_vehicle():
    """Positions beyond the vehicle are refused by the plant, naming the part's field."""
    for kw, name in [
        (dict(engine=Engine(2 * L)), "x_gimbal"),
        (dict(slosh=[SloshMode(2 * L, 10.0, 0.5)]), "slosh[0].x_hinge"),
        (dict(sensors=[Sensor("rate", 2.0), Sensor("attitude", 3 * L)]), "sensors[1].x"),
        (dict(aero=Aerodynamics(2e4, 400.0, 2.0, 2.5, 3 * L)), "x_cp"),
        (dict(transverse_force=TransverseForce(5 * L, 1e5)), "x"),
    ]:
        call("flight.plant", lambda k: plant(VEHICLE, 2e5, n_modes=1, **k), name, None, kw, check=_sys_sane)


@pytest.mark.parametrize("name", ["vehicle", "sensors", "mode", "n_modes"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_nulling_blend(name, v):
    kw = dict(vehicle=VEHICLE, sensors=[Sensor("rate", 2.0), Sensor("rate", 8.0)], mode=1, n_modes=2)

    def check(w):
        assert_finite(w)
        assert np.sum(w) == pytest.approx(1.0)

    call("flight.nulling_blend", nulling_blend, name, kw, v, check=check)


SMALL_SYS = plant(VEHICLE, 2e5, n_modes=1)


@settings(max_examples=25)
@given(v=bad_values())
def test_save_mat_sys(v, tmp_path_factory):
    path = tmp_path_factory.mktemp("mat") / "p.mat"
    call("flight.save_mat", save_mat, "sys", dict(sys=SMALL_SYS, path=path), v)


@settings(max_examples=25)
@given(v=st.one_of(bad_values(), st.sampled_from(["/nonexistent/dir/p.mat", "/proc/p.mat", "/", "."])))
def test_save_mat_path(v, tmp_path_factory):
    # relative names land in a fresh folder, never in the folder the suite runs from
    here = os.getcwd()
    os.chdir(tmp_path_factory.mktemp("cwd"))

    def check(p):
        m = scipy.io.loadmat(p, appendmat=False)  # the file written is the path returned
        np.testing.assert_array_equal(m["A"], SMALL_SYS.A)

    try:
        call("flight.save_mat", save_mat, "path", dict(sys=SMALL_SYS), v, check=check)
    finally:
        os.chdir(here)


@pytest.mark.parametrize("name", ["max_q", "n_modes", "damping"])
@settings(max_examples=15)
@given(v=st.one_of(bad_values(), bad_counts(), bad_arrays()))
def test_launcher_plant(name, v):
    kw = dict(max_q=True, n_modes=2, damping=0.005)
    call("Launcher.plant", LAUNCHER.plant, name, kw, v, check=_sys_sane)
