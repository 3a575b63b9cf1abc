"""Timoshenko segments (docs/theory.md §13) against the independent finite-element model
(interdependent interpolation elements), the Bernoulli-Euler limit, a closed form and Kim & Choo's
trend (shear deformation lowers the flutter thrust)."""

import math
import pickle

import numpy as np
import pytest

from flexlv import DirectionControl, Joint, PointMass, Segment, Vehicle, critical_thrust_controlled
from flexlv.dynamics.direction_control import model_arrays
from flexlv.oracle.fem import FiniteElementVehicle

EI, M, L = 8.1997e10, 1500.0, 20.0


def paper(shear_parameter=None, gyration=0.0, masses=()):
    """The paper's vehicle with κGA = EI/(shear_parameter·L²) and ρI = m·(gyration·L)²."""
    kga = None if shear_parameter is None else EI / (shear_parameter * L * L)
    rho_i = M * (gyration * L) ** 2
    segs = [Segment(4.0, EI, M, kga, rho_i), Segment(16.0, EI, M, kga, rho_i)]
    return Vehicle(segs, [Joint(3000 * EI / L, 3000 * EI / L**3)], list(masses))


def test_segment_fields_repr_pickle_and_ranges():
    s = Segment(4.0, EI, M, shear_stiffness=1e10, rotary_inertia=50.0)
    assert s.is_timoshenko and not Segment(4.0, EI, M).is_timoshenko
    assert "shear_stiffness=10000000000.0" in repr(s) and "rotary_inertia=50.0" in repr(s)
    assert pickle.loads(pickle.dumps(s)) == s
    with pytest.raises(TypeError):
        Segment(4.0, EI, M, shear_stiffness="stiff")
    with pytest.raises(ValueError, match=r"segments\[1\]\.shear_stiffness"):
        Vehicle([Segment(4.0, EI, M), Segment(16.0, EI, M, -1.0)], [Joint.rigid()])
    with pytest.raises(ValueError, match=r"segments\[0\]\.rotary_inertia"):
        Vehicle([Segment(4.0, EI, M, None, 1e9), Segment(16.0, EI, M)], [Joint.rigid()])


def _observed(core, coarse, fine, order):
    """The FE error ratio between two meshes (h halved; 2**order if the FE converges to the
    core) and the Richardson extrapolation of the two meshes relative to the core."""
    ratio = (coarse - core) / (fine - core)
    extrapolated = (2**order * fine - coarse) / (2**order - 1)
    return ratio, np.abs(extrapolated / core - 1.0)


@pytest.mark.parametrize("shear, gyration", [(0.01, 0.0), (0.0, 0.05), (0.01, 0.05), (0.003, 0.02)])
def test_frequencies_match_the_fe_model(shear, gyration):
    """The interdependent element represents a constant shear force per element, so with shear
    its frequencies converge as h² (as h⁴ with rotary inertia alone, Hermite shapes): measured,
    the error ratio between 120 and 240 elements is 4.00 (16.0), the extrapolated FE frequencies
    agree with the core to 1.5e-7 (6e-11); the raw FE at 240 elements is 3e-4 (4e-8) above."""
    v = paper(shear if shear else None, gyration, [PointMass(9.0, 4000.0, 3e4)])
    w = v.natural_frequencies(8)
    coarse, fine = (FiniteElementVehicle(v, n_elements=n).natural_frequencies(8) for n in (120, 240))
    # the FE model converges from above
    assert np.all(fine >= w * (1.0 - 1e-12)) and np.all(coarse > fine)
    order = 2 if shear else 4
    ratio, err = _observed(w, coarse, fine, order)
    np.testing.assert_allclose(ratio, 2.0**order, rtol=0.01)
    assert err.max() < (5e-7 if shear else 5e-10), err


def test_critical_thrust_matches_the_fe_model():
    """The same Ritz model from both sides: the core's 12 exact modes against the FE model
    reduced on its own 12 modes; the FE converges as h² (measured ratio 3.97 and 4.00 between
    120 and 240 elements), the extrapolated FE thrust agrees with the core to 2e-7."""
    for shear, gyration in ((0.01, 0.05), (0.01, 0.0)):
        v = paper(shear, gyration)
        c = v.critical_thrust(n_modes=12)
        fe = [
            FiniteElementVehicle(v, n_elements=n).critical_thrust(n_modes=12, rel_tol=1e-12)
            for n in (120, 240)
        ]
        assert c.kind == fe[0][1] == fe[1][1] == "flutter"
        ratio, err = _observed(c.thrust, fe[0][0], fe[1][0], 2)
        assert 3.9 < ratio < 4.1, ratio
        assert err < 1e-6, err


def test_bernoulli_limit_is_todays_vehicle():
    """At the stiffest shear allowed (1e14 EI_ref/L²) and a tiny rotary inertia the roots and the
    critical thrust are today's up to the physical shear effect, which is linear in the shear
    compliance (measured: the roots move by 2.1e-11 at 1e13 and 2.1e-12 at 1e14) — no numerical
    floor of the Timoshenko member above that."""
    b = paper()

    def timoshenko(kga):
        segs = [
            Segment(4.0, EI, M, kga * EI / L**2, 1e-15 * M * L**2),
            Segment(16.0, EI, M, kga * EI / L**2, 0.0),
        ]
        return Vehicle(segs, [Joint(3000 * EI / L, 3000 * EI / L**3)])

    rb, cb = b.roots(10), b.critical_thrust().p0_bar
    d13, d14 = (np.abs(timoshenko(k).roots(10) / rb - 1.0).max() for k in (1e13, 1e14))
    assert d14 < 5e-12
    assert math.isclose(d13 / d14, 10.0, rel_tol=0.05), (d13, d14)
    assert math.isclose(timoshenko(1e14).critical_thrust().p0_bar, cb, rel_tol=2e-12)


def test_free_free_above_the_cut_off_matches_the_fe_model():
    """A uniform free-free Timoshenko vehicle up to its second spectrum (above the cut-off
    ω² > κGA/ρI, where one wave number turns imaginary): the FE frequencies converge to the
    core's as h² (measured ratios 3.99 to 4.01 between 200 and 400 elements; extrapolated 7e-7)."""
    v = Vehicle([Segment(10.0, EI, M, EI / (0.02 * 100.0), M * 0.3**2)], [])
    w = v.natural_frequencies(12)
    cutoff = math.sqrt((EI / (0.02 * 100.0)) / (M * 0.3**2))
    assert w[-1] > cutoff
    coarse, fine = (FiniteElementVehicle(v, n_elements=n).natural_frequencies(12) for n in (200, 400))
    ratio, err = _observed(w, coarse, fine, 2)
    np.testing.assert_allclose(ratio, 4.0, rtol=0.02)
    assert err.max() < 3e-6, err


def test_shear_lowers_the_flutter_thrust():
    """Kim & Choo's trend: shear deformation lowers the critical follower thrust (measured,
    P̄0 = 109.30, 95.16, 79.23, 61.26 for EI/(κGA L²) = 0, 0.002, 0.005, 0.01)."""
    p = [paper(s).critical_thrust(n_modes=16).p0_bar for s in (None, 0.002, 0.005, 0.01)]
    assert p[0] > p[1] > p[2] > p[3], p


X = np.linspace(0.0, 1.0, 41)


def test_rotation_is_the_slope_on_bernoulli_segments():
    m = paper().model(8).modes
    np.testing.assert_array_equal(m.rotation(X), m.shape(X, 1))
    with pytest.raises(ValueError, match="x"):
        m.rotation([1.5])


def test_rotation_of_a_timoshenko_mode():
    """ψ differs from the centreline slope w′ by the shear strain γ·Q inside the vehicle, and equals
    it at the free ends (Q = 0 there)."""
    m = paper(0.01, 0.05).model(8).modes
    psi, slope = m.rotation(X), m.shape(X, 1)
    scale = np.abs(slope).max(axis=0)
    assert np.all(np.abs(psi - slope).max(axis=0) > 1e-2 * scale)
    np.testing.assert_allclose(psi[[0, -1]], slope[[0, -1]], rtol=0, atol=1e-9 * scale.max())


def test_direction_control_at_the_tail_is_conservative_on_timoshenko():
    """Gain 1 with the sensor at the tail: the sensor reads the section rotation ψ(L), the follower
    matrix F_ij = w_i(1)·ψ_j(1) is cancelled exactly, and the vehicle can only diverge."""
    v = paper(0.01, 0.05)
    _, _, _, f, _, _, _, (gain, tip, slope) = model_arrays(v, 8, control=DirectionControl(1.0, v.length))
    assert gain == 1.0
    np.testing.assert_array_equal(f - np.outer(tip, slope), 0.0)
    assert critical_thrust_controlled(v, DirectionControl(1.0, v.length)).kind == "divergence"


def test_direction_control_sensor_reads_the_rotation():
    """Inside the vehicle (where the shear strain is not zero) the control law carries ψ(x_s),
    not the centreline slope w′(x_s)."""
    v = paper(0.01, 0.05)
    xs = 0.3 * v.length
    law = model_arrays(v, 8, control=DirectionControl(0.5, xs))[-1]
    modes = v.model(8).modes
    np.testing.assert_array_equal(law[2], modes.rotation([0.3])[0])
    w_slope = modes.shape([0.3], 1)[0]
    assert np.abs(np.asarray(law[2]) - w_slope).max() > 1e-2 * np.abs(w_slope).max()


def test_map_over_the_shear_stiffness_round_trips(tmp_path):
    """``segments[i].shear_stiffness`` and ``rotary_inertia`` are map axes; a Timoshenko vehicle
    travels through the map's file unchanged, and the map's thrusts are the vehicle's own."""
    from flexlv import StabilityMap, vehicle_stability_map

    v = paper(0.01, 0.05)
    kga = [EI / (s * L * L) for s in (0.005, 0.01)]
    m = vehicle_stability_map(v, {"segments[1].shear_stiffness": kga}, n_modes=8, progress=False)
    assert m.vehicle.segments == v.segments
    for k, t in zip(kga, m.thrust):
        segs = [v.segments[0], Segment(16.0, EI, M, k, v.segments[1].rotary_inertia)]
        ref = Vehicle(segs, v.joints, v.point_masses).critical_thrust(n_modes=8).thrust
        assert math.isclose(t, ref, rel_tol=1e-12), (t, ref)
    back = StabilityMap.load(m.save(tmp_path / "shear.nc"))
    assert back.vehicle.segments == v.segments and back.vehicle.joints == v.joints
    np.testing.assert_array_equal(back.thrust, m.thrust)
    m2 = vehicle_stability_map(v, {"segments[0].rotary_inertia": [0.0, 1e4]}, n_modes=8, progress=False)
    assert m2.thrust[0] != m2.thrust[1]
