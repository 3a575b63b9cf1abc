"""The flight plant (docs/theory.md §9) through python-control: the tail-wags-dog zero, the slosh
and aerodynamic poles, the paper's preset against the plant of §6.5 assembled here from the
vehicle's elastic model, the nulling blend's residue, the .mat export and the input errors."""

from __future__ import annotations

import math
import pickle

import control
import numpy as np
import pytest
import scipy.io

import flexlv
from flexlv import Actuator, SecondOrderActuator
from flexlv.flight import (
    Aerodynamics,
    Engine,
    Sensor,
    SloshMode,
    TransverseForce,
    nulling_blend,
    plant,
    save_mat,
)


def uniform(length=30.0, mass=30_000.0) -> flexlv.Vehicle:
    return flexlv.Vehicle(segments=[flexlv.Segment(length, 5e10, mass / length)])


def rigid_body(v: flexlv.Vehicle) -> tuple[float, float, float]:
    """Mass, centre of mass and pitch inertia of a single uniform segment, by hand."""
    (s,) = v.segments
    m = s.mass_per_length * s.length
    return m, s.length / 2, m * s.length**2 / 12


def test_tail_wags_dog_zeros_by_python_control():
    v = uniform()
    m, xg, inertia = rigid_body(v)
    t, me, le, ie, xgim = 4.0e5, 600.0, 0.8, 150.0, 29.0
    sys = plant(
        v,
        t,
        engine=Engine(xgim, mass=me, cg_offset=le, inertia=ie),
        actuator=SecondOrderActuator(300.0 / (2 * math.pi), 0.7),
        sensors=[Sensor("attitude", 10.0)],
        n_modes=0,
    )
    assert sys.flight.inertia == pytest.approx(inertia, rel=1e-12)
    lg = xgim - xg
    wz = math.sqrt(t * lg / (me * le * lg + ie + me * le**2))
    z = control.zeros(sys)
    # the drift does not reach the attitude: its double integrator shows as two zeros at 0
    finite = z[np.isfinite(z) & (np.abs(z) > 1e-6 * wz)]
    assert finite.size == 2
    assert np.allclose(np.sort(finite.imag), [-wz, wz], rtol=1e-6)
    assert np.all(np.abs(finite.real) < 1e-6 * wz)


def test_slosh_pole_by_python_control():
    v = uniform()
    t = 4.5e5
    sys = plant(v, t, slosh=[SloshMode(12.0, 10.0, 0.6)], n_modes=0)
    a = t / (30_000.0 + 10.0)
    w = math.sqrt(a / 0.6)
    p = control.poles(sys)
    nearest = p[np.argmin(np.abs(np.abs(p) - w))]
    assert abs(abs(nearest) - w) < 2e-3 * w
    assert sys.flight.axial_acceleration == pytest.approx(a, rel=1e-12)


def test_aerodynamic_divergence_by_python_control():
    v = uniform()
    m, xg, inertia = rigid_body(v)
    q, s, cn, xcp = 3.0e4, 3.0, 2.5, 8.0
    sys = plant(v, 5e5, aero=Aerodynamics(q, 1e5, s, cn, xcp), n_modes=0)
    top = control.poles(sys).real.max()
    assert top == pytest.approx(math.sqrt(q * s * cn * (xg - xcp) / inertia), rel=1e-3)
    # the centre of pressure aft of the centre of mass: no divergence
    stable = plant(v, 5e5, aero=Aerodynamics(q, 1e5, s, cn, 22.0), n_modes=0)
    assert control.poles(stable).real.max() < 1e-3


def test_papers_preset_equals_the_loop_plant_of_section_6_5():
    """No engine, slosh or aero, the transverse force k delta at the tail, first-order actuator:
    the plant of §6.5 in vacuum, assembled here from Vehicle.elastic_model."""
    v = flexlv.Vehicle.paper_example()
    k, tau, thrust, n = 2.0e5, 0.005, 2.0e7, 8
    sys = plant(
        v,
        thrust,
        transverse_force=TransverseForce(v.length, k),
        actuator=Actuator(tau),
        n_modes=n,
        damping=0.005,
    )
    assert sys.output_labels == ["attitude", "rate"] and sys.input_labels == ["delta_cmd"]
    # oracle: [delta, theta, q, eta, eta'] with theta'' = -b1 delta, eta'' = -K eta - C eta' + b k delta
    mass = v.mass
    xg = sum(s.mass_per_length * s.length * x for s, x in zip(v.segments, (2.0, 12.0))) / mass
    inertia = sum(
        s.mass_per_length * s.length * (s.length**2 / 12 + (x - xg) ** 2)
        for s, x in zip(v.segments, (2.0, 12.0))
    )
    b1 = k * (v.length - xg) / inertia
    el = v.elastic_model(thrust, n_modes=n, damping=0.005, x_imu=v.x_imu, x_force=v.length)
    a = np.zeros((3 + 2 * n, 3 + 2 * n))
    b = np.zeros((3 + 2 * n, 1))
    a[0, 0], b[0, 0] = -1 / tau, 1 / tau
    a[1, 2], a[2, 0] = 1.0, -b1
    a[3 : 3 + n, 3 + n :] = np.eye(n)
    a[3 + n :, 3 : 3 + n] = -el.k
    a[3 + n :, 3 + n :] = -el.c
    a[3 + n :, 0] = el.b * k
    c = np.zeros((2, 3 + 2 * n))
    c[0, 1], c[0, 3 : 3 + n] = 1.0, -el.slope
    c[1, 2], c[1, 3 + n :] = 1.0, -el.slope
    oracle = control.ss(a, b, c, np.zeros((2, 1)))
    w = np.array([0.3, 3.0, 30.0, 300.0, 411.0, 1500.0, 6000.0])
    mine = sys(1j * w)
    ref = oracle(1j * w)
    assert np.allclose(mine, ref, rtol=1e-8, atol=0)
    # and the poles (the rigid pitch a double integrator, the drift another)
    assert np.allclose(
        np.sort_complex(control.poles(sys)[np.abs(control.poles(sys)) > 1e-3]),
        np.sort_complex(control.poles(oracle)[np.abs(control.poles(oracle)) > 1e-3]),
        rtol=1e-8,
    )


def _residues(sys: control.StateSpace) -> tuple[np.ndarray, np.ndarray]:
    """Poles and residues (C v_i)(w_i B) of a SISO state space, from its eigen-decomposition."""
    lam, vr = np.linalg.eig(sys.A)
    wl = np.linalg.inv(vr)
    return lam, (sys.C @ vr)[0] * (wl @ sys.B)[:, 0]


def test_nulling_blend_leaves_the_mode_no_residue():
    v = flexlv.Vehicle.paper_example()
    sensors = [Sensor("attitude", 2.0), Sensor("attitude", 9.0)]
    w = nulling_blend(v, sensors, mode=1, n_modes=6)
    assert w.sum() == pytest.approx(1.0, abs=1e-14)
    slopes = v.model(6).modes.shape([2.0 / v.length, 9.0 / v.length], 1)[:, 0]
    assert abs(w @ slopes) < 1e-12 * np.abs(slopes).max()
    w1 = v.natural_frequencies(1)[0]

    def residue(ss):
        kw = dict(
            engine=Engine(19.0, 300.0, 0.5, 40.0),
            actuator=SecondOrderActuator(2000.0 / (2 * math.pi), 0.7),
            n_modes=6,
        )
        lam, r = _residues(plant(v, 0.0, sensors=ss, **kw))
        i = np.argmin(np.abs(lam - 1j * w1) + 1e9 * (lam.imag < 0))
        return abs(r[i])

    blended = [Sensor("attitude", 2.0, w[0]), Sensor("attitude", 9.0, w[1])]
    single = min(residue(sensors[:1]), residue(sensors[1:]))
    assert single > 0
    assert residue(blended) < 1e-8 * single
    # per kind: attitude and rate sensors are blended apart
    mixed = [*sensors, Sensor("rate", 2.0), Sensor("rate", 9.0), Sensor("rate", 15.0)]
    wm = nulling_blend(v, mixed, mode=1, n_modes=6)
    assert np.allclose(wm[:2], w) and wm[2:].sum() == pytest.approx(1.0)
    with pytest.raises(ValueError, match="at least two sensors"):
        nulling_blend(v, sensors[:1])


def test_mat_export_round_trip(tmp_path):
    sys = flexlv.flight.example_launcher().plant(n_modes=3)
    path = save_mat(sys, tmp_path / "plant.mat")
    got = scipy.io.loadmat(path)
    for key in "ABCD":
        assert np.array_equal(got[key], getattr(sys, key))
    assert [str(s[0]) for s in got["states"].ravel()] == sys.state_labels
    assert [str(s[0]) for s in got["outputs"].ravel()] == ["attitude", "rate"]
    assert [str(s[0]) for s in got["inputs"].ravel()] == ["delta_cmd"]


def test_state_names_and_defaults():
    v = flexlv.Vehicle.paper_example()
    sys = plant(v, 1e6, slosh=[SloshMode(5.0, 50.0, 0.3)], n_modes=2)
    assert sys.state_labels == [
        "z",
        "theta",
        "eta1",
        "eta2",
        "slosh1",
        "z_rate",
        "theta_rate",
        "eta1_rate",
        "eta2_rate",
        "slosh1_rate",
    ]
    # default sensors: attitude and rate at the vehicle's IMU; lift-off (speed 0) is valid
    lift_off = plant(v, 1e6, aero=Aerodynamics(0.0, 0.0, 1.0, 2.0, 5.0), n_modes=2)
    assert lift_off.output_labels == ["attitude", "rate"]
    assert np.array_equal(lift_off.A, plant(v, 1e6, n_modes=2).A)


def test_parts_are_validated_by_the_core_and_picklable():
    with pytest.raises(ValueError, match=r"engine\.mass = -1"):
        Engine(10.0, mass=-1.0)
    with pytest.raises(TypeError, match="Engine.x_gimbal"):
        Engine("10")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"slosh\.length = 0"):
        SloshMode(1.0, 5.0, 0.0)
    with pytest.raises(ValueError, match="speed > 0 when dynamic_pressure > 0"):
        Aerodynamics(1e4, 0.0, 1.0, 2.0, 5.0)
    with pytest.raises(ValueError, match="sensor kind"):
        Sensor("gyro", 1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"tau = 0"):
        Actuator(0.0)
    v = uniform()
    with pytest.raises(ValueError, match=r"sensors\[1\]\.x = 40"):
        plant(v, 1e5, sensors=[Sensor("rate", 1.0), Sensor("rate", 40.0)], n_modes=0)
    with pytest.raises(ValueError, match=r"slosh\[0\]\.x_hinge = 31"):
        plant(v, 1e5, slosh=[SloshMode(31.0, 5.0, 1.0)], n_modes=0)
    with pytest.raises(ValueError, match="second-order actuator"):
        plant(v, 1e5, engine=Engine(29.0, mass=100.0, cg_offset=1.0), n_modes=0)
    with pytest.raises(TypeError, match=r"slosh\[0\]"):
        plant(v, 1e5, slosh=[(1.0, 2.0, 3.0)], n_modes=0)  # type: ignore[list-item]
    for part in (Engine(1.0, 2.0, 0.5, 3.0), SloshMode(1.0, 2.0, 3.0, 0.1), Sensor("rate", 2.0, -0.5)):
        assert pickle.loads(pickle.dumps(part)) == part


def test_a_timoshenko_vehicle_is_refused_by_the_flight_plant():
    """The plant's sensors and gimbal read the slope w', not the section rotation psi of a
    Timoshenko segment: an error naming the vehicle, never an approximate plant."""
    v = flexlv.Vehicle(segments=[flexlv.Segment(30.0, 5e10, 1000.0, shear_stiffness=2e9)])
    with pytest.raises(ValueError, match="Bernoulli-Euler segments only"):
        plant(v, 1e5, engine=Engine(29.0), sensors=[Sensor("attitude", 5.0)])
    with pytest.raises(ValueError, match="Bernoulli-Euler segments only"):
        flexlv.PitchLoop(v, engine=Engine(29.0), thrust=1e5)
    assert plant(uniform(), 1e5, engine=Engine(29.0), sensors=[Sensor("attitude", 5.0)]) is not None
