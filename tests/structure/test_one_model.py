"""One structural model: the paper's jointed beam is the vehicle preset, one critical result,
one validation policy, and the finite-element oracle of any vehicle (the beam its preset)."""

from __future__ import annotations

import concurrent.futures as cf
import dataclasses
import math
import multiprocessing
import pickle
import re

import numpy as np
import pytest

import flexlv
from flexlv import _core
from flexlv._validate import count, quote, real, real_array
from flexlv.oracle import FiniteElementBeam, FiniteElementVehicle

S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
PAPER = dict(l1=0.2, kr=3000.0, ks=3000.0)


# ----------------------------------------------------------------------------------------------
# the beam is the vehicle preset
# ----------------------------------------------------------------------------------------------
def test_the_beam_is_the_non_dimensional_vehicle():
    beam = flexlv.JointedBeam(**PAPER)
    assert isinstance(beam, flexlv.Vehicle)
    assert (beam.length, beam.ei_ref, beam.mass_per_length, beam.time_scale, beam.force_scale) == (
        1,
        1,
        1,
        1,
        1,
    )
    assert beam.segments == (S(0.2, 1.0, 1.0), S(0.8, 1.0, 1.0)) and beam.joints == (J(3000.0, 3000.0),)
    # the SI paper vehicle is the same model: the same P0cr in units of EI/L^2
    si = flexlv.Vehicle.paper_example()
    a, b = beam.critical_force(n_modes=8), si.critical_thrust(n_modes=8)
    assert a.p0_bar == pytest.approx(b.p0_bar, rel=1e-9) and a.modes == b.modes == (1, 2)
    assert b.thrust == pytest.approx(b.p0_bar * si.force_scale, rel=1e-15)


def test_the_papers_critical_force_is_the_previous_implementations():
    """P0cr of the former two-segment beam code (its values recorded before it was removed, at
    the default rel_tol) within 1e-9 of the vehicle preset's."""
    beam = flexlv.JointedBeam(**PAPER)
    previous = {
        (8, None): 109.20082881747615,
        (24, None): 109.31201100914788,
        (8, 0.01): 103.03895140777686,
    }
    for (n, zeta), p in previous.items():
        c = beam.critical_force(n_modes=n, damping=zeta)
        assert c.p0_bar == pytest.approx(p, rel=1e-9), (n, zeta)
        assert (c.kind, c.modes) == ("flutter", (1, 2))


def test_every_vehicle_tool_takes_the_beam_and_every_beam_tool_a_vehicle():
    beam = flexlv.JointedBeam(**PAPER)
    v = flexlv.Vehicle.paper_example()
    # vehicle tools on the beam
    assert beam.natural_frequencies(3) == pytest.approx(beam.roots(3) ** 2, rel=1e-14)
    assert beam.elastic_model(50.0).n_modes == 8
    # beam tools on a vehicle: modes, Ritz model, convergence, the paradox
    assert v.modes(4).n == 4 and v.ritz(8).n == 8
    assert v.convergence([8, 12]).p0.shape == (2,)
    par = flexlv.destabilisation_paradox(v, zetas=[1e-3], distributions=("uniform",))
    assert par.p0_undamped == pytest.approx(beam.critical_force().p0_bar, rel=1e-9)


def test_vehicle_beam_and_ritz_model_are_picklable_and_work_in_a_process_pool():
    v = flexlv.Vehicle(
        segments=[S(4.0, 8e9, 600.0), S(12.0, 2e10, 1400.0)],
        joints=[J(4e9, 2e10, cr=1e6)],
        point_masses=[P(9.0, 800.0, 50.0)],
        x_imu=1.0,
    )
    beam = flexlv.JointedBeam(**PAPER)
    for obj in (v, beam, beam.ritz(8)):
        back = pickle.loads(pickle.dumps(obj))
        assert type(back) is type(obj)
    w = pickle.loads(pickle.dumps(v))
    assert (w.segments, w.joints, w.point_masses, w.x_imu, w.x_force) == (
        v.segments,
        v.joints,
        v.point_masses,
        v.x_imu,
        v.x_force,
    )
    with cf.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as ex:
        remote = ex.submit(_critical, v).result(timeout=300)
    assert remote == v.critical_thrust()


def _critical(vehicle):
    return vehicle.critical_thrust()


# ----------------------------------------------------------------------------------------------
# one critical result
# ----------------------------------------------------------------------------------------------
def test_one_critical_result_with_the_cores_fields_and_a_readable_repr():
    core_fields = {n for n in dir(_core.CriticalThrust) if not n.startswith("_")}
    fields = [f.name for f in dataclasses.fields(flexlv.CriticalThrust)]
    assert set(fields) == core_fields
    beam, v = flexlv.JointedBeam(**PAPER), flexlv.Vehicle.paper_example()
    for c in (
        beam.critical_force(),
        v.critical_thrust(),
        v.model(8).critical_force(),
        beam.convergence([8]).converged,
    ):
        assert type(c) is flexlv.CriticalThrust
    c = v.critical_thrust()
    assert c.frequency_rad_s == pytest.approx(c.frequency_bar * v.natural_frequencies(1)[0], rel=1e-9)
    text = repr(c)
    assert re.search(r"flutter of modes 1-2 at \d\.\d+e\+\d\d N \(p0_bar 109\.2\d*\)", text), text
    assert "rad/s" in text and len(text) < 160
    none = v.critical_thrust(p0_max=1e6)
    assert none.kind == "none" and "stable up to 1e+06 N" in repr(none)
    # the former names read the non-dimensional values
    b = beam.critical_force()
    assert (b.p0, b.p0_max, b.frequency) == (b.p0_bar, b.p0_bar_max, b.frequency_bar)


def test_a_critical_result_refuses_inconsistent_fields():
    ok = dict(thrust=2.0, p0_bar=1.0, kind="flutter", modes=(1, 2), frequency_rad_s=3.0, frequency_bar=1.5,
              n_modes=8, damped=False, thrust_max=10.0, p0_bar_max=5.0)  # fmt: skip
    flexlv.CriticalThrust(**ok)
    for change, err in (
        (dict(kind="flutterr"), ValueError),
        (dict(thrust=math.inf), ValueError),
        (dict(modes=(1, 9)), ValueError),
        (dict(p0_bar="1"), TypeError),
        (dict(damped=1), TypeError),
    ):
        with pytest.raises(err):
            flexlv.CriticalThrust(**{**ok, **change})


def test_natural_frequencies_under_thrust_are_real_until_modes_coalesce():
    v = flexlv.Vehicle.paper_example()
    c = v.critical_thrust()
    below = v.natural_frequencies(4, p0=0.5 * c.thrust)
    assert below.dtype == np.float64 and np.all(np.diff(below) > 0)
    above = v.natural_frequencies(4, p0=1.05 * c.thrust)
    assert above.dtype == np.complex128 and np.any(above.imag != 0)


def test_the_default_n_monitor_fits_few_modes_and_a_larger_one_names_both():
    v = flexlv.Vehicle.paper_example()
    assert v.critical_thrust(n_modes=1).n_modes == 1  # formerly blamed n_monitor
    with pytest.raises(ValueError, match=r"n_monitor = 4 exceeds n_modes = 2"):
        v.critical_thrust(n_modes=2, n_monitor=4)


def test_the_positional_two_segment_form_is_a_type_error_naming_two_segment():
    ei = 8.1997e10
    with pytest.raises(TypeError, match="two_segment"):
        flexlv.Vehicle(4.0, 16.0, ei, 1500.0, 3000.0 * ei / 20, 3000.0 * ei / 8000)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="two_segment"):  # not "multiple values for argument 'x_imu'"
        flexlv.Vehicle(4.0, 16.0, ei, 1500.0, 3000.0 * ei / 20, 3000.0 * ei / 8000, x_imu=1.0)  # type: ignore[arg-type]
    # the stations by position or by keyword, never both
    segs, joints = (
        [flexlv.Segment(4.0, ei, 1500.0), flexlv.Segment(16.0, ei, 1500.0)],
        [flexlv.Joint(1e9, 1e10)],
    )
    by_position = flexlv.Vehicle(segs, joints, [], 2.0, 20.0)
    assert (by_position.x_imu, by_position.x_force) == (2.0, 20.0)
    assert flexlv.Vehicle(segs, joints, [], 2.0).x_imu == flexlv.Vehicle(segs, joints, x_imu=2.0).x_imu
    with pytest.raises(TypeError, match="both by position and by keyword"):
        flexlv.Vehicle(segs, joints, [], 2.0, x_imu=3.0)
    v = flexlv.Vehicle(l1=4.0, l2=16.0, ei=ei, mass_per_length=1500.0, kr=3e3 * ei / 20, ks=3e3 * ei / 8e3)
    assert v.critical_thrust().p0_bar == pytest.approx(
        flexlv.JointedBeam(**PAPER).critical_force().p0_bar, rel=1e-9
    )


def test_a_vehicle_pickles_to_an_equal_vehicle():
    import pickle

    for v in (flexlv.Vehicle.paper_example(), flexlv.JointedBeam(0.3, 100.0, 1000.0)):
        back = pickle.loads(pickle.dumps(v))
        assert back == v and hash(back) == hash(v) and type(back) is type(v)
        assert back.critical_thrust().thrust == v.critical_thrust().thrust
    v = flexlv.Vehicle.paper_example()
    assert v.replace(x_imu=3.0) != v and v.replace(x_imu=v.x_imu) == v


# ----------------------------------------------------------------------------------------------
# one validation policy
# ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("bad", ["1", b"1", True, np.bool_(True), 1j, None])
def test_a_non_number_is_a_type_error_everywhere(bad):
    v = flexlv.Vehicle.paper_example()
    calls = [
        lambda: v.static_deflection(bad),
        lambda: v.static_deflection(1.0, p0=bad),
        lambda: v.elastic_model(bad),
        lambda: v.elastic_model(1.0, damping=bad),
        lambda: v.p0_newtons(bad),
        lambda: v.critical_thrust(n_modes=bad),
        lambda: flexlv.JointedBeam(0.2, bad, 3000.0),
        lambda: S(bad, 1.0, 1.0),
    ]
    calls += [lambda: v.axial_load([bad]), lambda: v.frequency_sweep([0.0, bad])]
    for call in calls:
        if bad is None and call is calls[3]:
            continue  # damping=None is "no damping"
        with pytest.raises(TypeError):
            call()


def test_forces_and_models_are_never_converted_from_complex_or_bool():
    v = flexlv.Vehicle.paper_example()
    t = np.linspace(0.0, 0.01, 11)
    for force in (lambda t: 1j * t, lambda t: t > 0.005, lambda t: complex(t), [True] * 11, np.ones(11) * 1j):
        with pytest.raises(TypeError, match="force"):
            v.forced_response(force=force, t=t)
    em = v.elastic_model(0.0)
    with pytest.raises(TypeError, match="k"):
        flexlv.ElasticModel(k=1j * np.eye(8), c=em.c, b=em.b, slope=em.slope, deflection=em.deflection)
    with pytest.raises(ValueError, match=r"k must be \(n, n\) with n = len\(b\) = 3 modes"):
        flexlv.ElasticModel(k=np.eye(2), c=np.eye(3), b=np.ones(3), slope=np.ones(3), deflection=np.ones(3))


def test_counts_accept_integral_floats_and_refuse_fractions_alike():
    v = flexlv.Vehicle.paper_example()
    assert (
        v.critical_thrust(n_modes=8.0)
        == v.critical_thrust(n_modes=np.int64(8))
        == v.critical_thrust(n_modes=8)
    )
    for f in (
        lambda n: v.critical_thrust(n_modes=n),
        lambda n: v.roots(n),
        lambda n: FiniteElementBeam(0.2, 1.0, 1.0, n),
    ):
        with pytest.raises(TypeError, match="must be an integer"):
            f(2.5)
    assert count("n", np.float64(3.0), 1, 5) == 3 and count("n", np.array(4), 1, 5) == 4


def test_values_are_quoted_compactly_in_every_message():
    assert [quote(x) for x in (1e-300, 4.1000000000000005, 3e9, 0.5)] == ["1e-300", "4.1", "3e+09", "0.5"]
    with pytest.raises(ValueError) as e:
        flexlv.Vehicle(segments=[S(1e-300, 1e9, 100.0), S(4.0, 1e9, 100.0)], joints=[J(1e8, 1e8)])
    msg = str(e.value)
    assert "segments[0].length = 1e-300" in msg and len(msg) < 200, msg
    with pytest.raises(ValueError) as e:
        flexlv.Vehicle(segments=[S(4.0, 1e9, 100.0), S(4.0, 1e9, 100.0)], joints=[J(4.1e-12, 1e8)])
    msg = str(e.value)
    assert "joints[0].kr = 4.1e-12" in msg and "e0" not in msg and len(msg) < 300, msg
    with pytest.raises(ValueError, match=r"^l1 = 1e-300 is out of range; allowed: 0.01 <= l1 <= 0.99$"):
        flexlv.JointedBeam(1e-300, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"x = 1e\+300 is out of range"):
        real("x", 1e300, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"has a value out of range \(1e\+300\)"):
        real_array("x", [0.5, 1e300], lo=0.0, hi=1.0)


def test_thrusts_beyond_the_cores_limit_are_refused_not_overflowed():
    v = flexlv.Vehicle.paper_example()
    for call, name in (
        (lambda: v.elastic_model(1e300), "p0"),
        (lambda: v.p0_newtons(1e300), "p0_bar"),
        (lambda: v.natural_frequencies(3, p0=1e300), "p0"),
        (lambda: v.static_deflection(1.0, p0=-1e300), "p0"),
        (lambda: v.critical_thrust(p0_max=1e300), "p0_max"),
    ):
        with pytest.raises(ValueError, match=rf"^{name} = -?1e\+300 is out of range"):
            call()


# ----------------------------------------------------------------------------------------------
# modal data from elsewhere
# ----------------------------------------------------------------------------------------------
def test_modal_vehicle_checks_shapes_ranges_and_dissipation():
    d = flexlv.Vehicle.paper_example().modal_data(4).to_dict()
    flexlv.ModalVehicle.from_dict(d)
    cases = [
        (dict(frequencies=[1e300, 2e300, 3e300, 4e300]), ValueError, "frequencies"),
        (dict(damping=[0.01, 0.01]), ValueError, "damping"),
        (dict(extra_damping=(-np.eye(4)).tolist()), ValueError, "extra_damping must dissipate"),
        (dict(imu={"deflection": [1.0, 2.0, 3.0, 4.0], "slope": [1.0, 2.0, 3.0]}), ValueError, "slope"),
    ]
    for change, err, match in cases:
        with pytest.raises(err, match=match):
            flexlv.ModalVehicle.from_dict({**d, **change})
    m = flexlv.ModalVehicle.from_dict(d)
    with pytest.raises(ValueError, match=r"imu_slope must have shape \(4,\)"):
        dataclasses.replace(m, imu_slope=np.ones(3))
    zero = dataclasses.replace(m, geometric_stiffness=np.zeros((4, 4)), thrust_slope=np.zeros(4))
    with pytest.raises(ValueError, match="F - G are all zero") as e:
        zero.critical_thrust(n_modes=4)
    assert "p0_max" not in str(e.value)
    c = m.critical_thrust(n_modes=4)
    assert type(c) is flexlv.CriticalThrust and c.kind == "flutter"


# ----------------------------------------------------------------------------------------------
# the finite-element oracle: any vehicle, the beam its preset, correct beside a joint
# ----------------------------------------------------------------------------------------------
def _mass_beside_the_joint(distance: float) -> flexlv.Vehicle:
    return flexlv.Vehicle(
        segments=[S(6.0, 2e10, 800.0), S(14.0, 4e10, 1500.0)],
        joints=[J(5e9, 2e10)],
        point_masses=[P(6.0 + distance, 3000.0, 400.0)],
    )


def test_the_fe_oracle_converges_beside_a_joint():
    """A point mass 1 mm behind a joint (an element of 1 mm): the FE mode 1 converges to the
    exact one from above as the mesh is refined (formerly 44 / 34 / 53 rad/s for an exact 50)."""
    v = _mass_beside_the_joint(1e-3)
    exact = v.natural_frequencies(3)
    errs = []
    for ne in (50, 100, 200, 400):
        fe = FiniteElementVehicle(v, ne).natural_frequencies(3)
        assert np.all(fe >= exact * (1 - 1e-12)), (ne, fe, exact)
        errs.append(float(np.max(fe / exact - 1)))
    assert errs[-1] < 1e-7, errs
    assert all(b < a / 8 for a, b in zip(errs, errs[1:])), errs  # ~h^4
    # and its Sturm count brackets every exact root
    fe = FiniteElementVehicle(v, 200)
    assert [fe.sturm_count(w) for w in (0.99 * exact[0], 1.01 * exact[0])] == [0, 1]


def test_the_fe_critical_thrust_beside_a_joint_is_the_cores():
    v = _mass_beside_the_joint(1e-3)
    c = v.critical_thrust(n_modes=12)
    p, kind = FiniteElementVehicle(v, 200).critical_thrust(n_modes=12, n_monitor=4)
    assert kind == c.kind and p == pytest.approx(c.thrust, rel=2e-4)


def test_the_fe_beam_is_the_fe_vehicle_of_the_beam():
    fb = FiniteElementBeam(0.2, 3000.0, 3000.0, 100)
    fv = FiniteElementVehicle(flexlv.JointedBeam(**PAPER), 100)
    assert isinstance(fb, FiniteElementVehicle)
    np.testing.assert_allclose(fb.natural_frequencies(6) ** 2, fv.natural_frequencies(6), rtol=1e-12)
    assert fb.critical_force().p0 == pytest.approx(fv.critical_force().p0, rel=1e-9)


@pytest.mark.parametrize(
    "bad, err",
    [
        (-5, ValueError),
        (0, ValueError),
        (1, ValueError),
        (1001, ValueError),
        (2.5, TypeError),
        ("100", TypeError),
        (True, TypeError),
    ],
)
def test_n_elements_is_an_integer_of_at_least_two(bad, err):
    with pytest.raises(err, match="n_elements"):
        FiniteElementBeam(0.2, 1.0, 1.0, bad)
    with pytest.raises(err, match="n_elements"):
        FiniteElementVehicle(flexlv.Vehicle.paper_example(), bad)
