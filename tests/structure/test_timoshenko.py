"""Timoshenko segments (docs/theory.md §12) against the independent finite-element model
(interdependent interpolation elements), the Bernoulli-Euler limit, a closed form and Kim & Choo's
trend (shear deformation lowers the flutter thrust)."""

import math
import pickle

import numpy as np
import pytest

from flexlv import Joint, PointMass, Segment, Vehicle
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


@pytest.mark.parametrize("shear, gyration", [(0.01, 0.0), (0.0, 0.05), (0.01, 0.05), (0.003, 0.02)])
def test_frequencies_match_the_fe_model(shear, gyration):
    v = paper(shear if shear else None, gyration, [PointMass(9.0, 4000.0, 3e4)])
    w = v.natural_frequencies(8)
    fe = FiniteElementVehicle(v, n_elements=240).natural_frequencies(8)
    np.testing.assert_allclose(w, fe, rtol=2e-6)
    # the FE model converges from above
    assert np.all(fe >= w * (1.0 - 1e-12))


def test_critical_thrust_matches_the_fe_model():
    v = paper(0.01, 0.05)
    c = v.critical_thrust(n_modes=24)
    fe = FiniteElementVehicle(v, n_elements=120).critical_force(n_monitor=4)
    assert c.kind == fe.kind == "flutter"
    assert math.isclose(c.p0_bar, fe.p0, rel_tol=2e-4), (c.p0_bar, fe.p0)


def test_bernoulli_limit_is_todays_vehicle():
    b = paper()
    t = Vehicle(
        [
            Segment(4.0, EI, M, 1e13 * EI / L**2, 1e-15 * M * L**2),
            Segment(16.0, EI, M, 1e13 * EI / L**2, 0.0),
        ],
        [Joint(3000 * EI / L, 3000 * EI / L**3)],
    )
    np.testing.assert_allclose(t.roots(10), b.roots(10), rtol=1e-11)
    cb, ct = b.critical_thrust(), t.critical_thrust()
    assert math.isclose(ct.p0_bar, cb.p0_bar, rel_tol=1e-9)


def test_simply_supported_closed_form_through_the_fe_model():
    """The FE element itself: a Timoshenko member pinned at both ends (a clamped-free FE model
    cannot pin, so we check the free-free uniform vehicle against the core instead at a high
    mode, above the cut-off, where the second spectrum appears)."""
    v = Vehicle([Segment(10.0, EI, M, EI / (0.02 * 100.0), M * 0.3**2)], [])
    w = v.natural_frequencies(12)
    fe = FiniteElementVehicle(v, n_elements=400).natural_frequencies(12)
    cutoff = math.sqrt((EI / (0.02 * 100.0)) / (M * 0.3**2))
    assert w[-1] > cutoff
    np.testing.assert_allclose(w, fe, rtol=2e-5)


def test_shear_lowers_the_flutter_thrust():
    """Kim & Choo's trend: shear deformation lowers the critical follower thrust."""
    p = [paper(s).critical_thrust(n_modes=16).p0_bar for s in (None, 0.002, 0.005, 0.01)]
    assert p[0] > p[1] > p[2] > p[3], p
