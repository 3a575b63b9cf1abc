"""The dispersions on any vehicle, by field path and loop parameter, with any frozen continuous
scipy.stats distribution; an unphysical draw is a failed sample (never clipped), counted apart."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.stats as st

import flexlv
from flexlv.dispersions.parameters import check_parameters, draw_factors

V3 = flexlv.Vehicle(
    [flexlv.Segment(4.0, 2e10, 900.0), flexlv.Segment(6.0, 3e10, 1200.0), flexlv.Segment(8.0, 4e10, 1400.0)],
    [flexlv.Joint(kr=3e9, ks=2e10), flexlv.Joint(kr=5e9, ks=4e10)],
    [flexlv.PointMass(x=2.0, mass=500.0, inertia=50.0)],
)


@pytest.fixture(scope="module")
def loop3():
    return flexlv.PitchLoop(V3, n_modes=4)


def test_a_three_segment_vehicle_with_paths_and_loop_parameters(loop3):
    params = {
        "segments[1].ei": st.norm(1.0, 0.05),
        "joints[1].kr": st.uniform(0.5, 1.0),
        "point_masses[0].mass": st.lognorm(0.1),
        "tau": st.uniform(0.8, 0.4),
        "kp": st.uniform(0.9, 0.2),
    }
    ds = flexlv.dispersions(loop3, params, 6, [0.0], notches=("none",), progress=False)
    assert dict(ds.sizes) == {"sample": 6, "p0": 1, "notch": 1}
    assert not ds["failed"].any(), ds["error"].values
    for name in params:
        assert name in ds.coords and ds[name].attrs["distribution"].startswith("scipy.stats.")
    assert (
        ds["segments[1].ei"].attrs["nominal"] == 3e10
        and ds["segments[1].ei"].attrs["nominal_units"] == "N m^2"
    )
    # each sample is the loop rebuilt by hand with its factors: the same stability verdict
    i = 3
    f = {k: float(ds[k].values[i]) for k in params}
    segs = list(V3.segments)
    segs[1] = flexlv.Segment(6.0, 3e10 * f["segments[1].ei"], 1200.0)
    joints = list(V3.joints)
    joints[1] = flexlv.Joint(kr=5e9 * f["joints[1].kr"], ks=4e10)
    pms = [flexlv.PointMass(x=2.0, mass=500.0 * f["point_masses[0].mass"], inertia=50.0)]
    v = flexlv.Vehicle(segs, joints, pms, x_imu=loop3.x_imu, x_force=loop3.x_force)
    by_hand = flexlv.PitchLoop.from_settings(
        v,
        n_modes=4,
        rigid=loop3.rigid,
        tau=loop3.tau * f["tau"],
        kp=loop3.kp * f["kp"],
        kd=loop3.kd,
        ki=loop3.ki,
        force_per_rad=loop3.force_per_rad,
    )
    z = by_hand.analyse(0.0, None).z
    assert bool(ds["stable"].values[i, 0, 0]) == bool(np.max(np.abs(z)) < 1.0)
    ev = by_hand.elastic_model(0.0).eigenvalues()
    first = np.abs(ev.imag[ev.imag > 0]).min() / (2 * np.pi)
    assert float(ds["bending_frequency"].values[i, 0]) == pytest.approx(first, rel=1e-9)


def test_a_normal_on_ei_with_draws_below_zero_fails_those_samples():
    """norm(1, 0.6) on EI draws factors <= 0 for about 5 % of samples: they fail with the reason,
    the others are computed, and stable_probability counts only those."""
    loop = flexlv.PitchLoop(n_modes=4)
    params = {"ei": st.norm(1.0, 0.6)}
    n = 40
    factors = draw_factors(check_parameters(params, loop.vehicle), n, 0)[:, 0]
    bad = factors <= 0
    assert 0 < bad.sum() < n  # the plan has unphysical draws (not clipped)
    ds = flexlv.dispersions(loop, params, n, [0.0], notches=("none",), progress=False)
    np.testing.assert_array_equal(ds["ei"].values, factors)  # the draws as drawn
    np.testing.assert_array_equal(ds["failed"].values, bad)
    for e in ds["error"].values[bad]:
        assert "unphysical draw" in e and "ei" in e
    assert np.all(ds["error"].values[~bad] == "")
    assert np.all(np.isnan(ds["growth_rate"].values[bad]))
    p = ds.dispersions.stable_probability()
    assert int(p["n_failed"]) == bad.sum() and int(p["n_samples"]) == n - bad.sum()
    k = int(ds["stable"].values[~bad, 0, 0].sum())
    assert float(p["probability"].values[0, 0]) == k / (n - bad.sum())


def test_the_paper_short_names_are_paths():
    loop = flexlv.PitchLoop(n_modes=4)
    p = check_parameters({"kr": st.uniform(0.5, 1.0), "ei": st.norm(1, 0.05)}, loop.vehicle)
    assert p["kr"][1] == (("vehicle", "joints[0].kr"),)
    assert p["ei"][1] == (("vehicle", "segments[0].ei"), ("vehicle", "segments[1].ei"))
    with pytest.raises(ValueError, match="both change joints\\[0\\].kr"):
        check_parameters({"kr": st.uniform(0.5, 1.0), "joints[0].kr": st.uniform(0.5, 1.0)}, loop.vehicle)
    with pytest.raises(ValueError, match="vehicle of one joint; this one has 2"):
        check_parameters({"kr": st.uniform(0.5, 1.0)}, V3)
    with pytest.raises(ValueError, match="the vehicle has 3 segments"):
        check_parameters({"segments[3].ei": st.uniform(0.5, 1.0)}, V3)
    with pytest.raises(ValueError, match="unknown name 'wobble'"):
        check_parameters({"wobble": st.uniform(0.5, 1.0)}, V3)
    with pytest.raises(TypeError, match="frozen continuous"):
        check_parameters({"tau": st.poisson(3)}, V3)


def test_the_loop_on_a_user_elastic_model_is_refused():
    loop = flexlv.PitchLoop(n_modes=4)
    with pytest.raises(TypeError, match="PitchLoop"):
        flexlv.dispersions("x", {"tau": st.uniform(0.8, 0.4)}, 2, [0.0])
    assert loop.vehicle is not None


def test_no_legacy_probes_left():
    import inspect

    from flexlv.dispersions import run

    src = inspect.getsource(run)
    for probe in ("_si(", "critical_p0", "_has_margins", 'hasattr(analysis, "z")', "getattr(type(loop)"):
        assert probe not in src, probe
