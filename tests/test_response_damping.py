"""Damping and stability: the destabilisation paradox for the paper's beam."""

import numpy as np
import pytest

import flexlv

BEAM = flexlv.JointedBeam(l1=0.2, kr=3000.0, ks=3000.0)
MODEL = BEAM.ritz(n_modes=8)
V = flexlv.Vehicle.paper_example()


def max_real(p0, zeta):
    """Independent oracle: largest Re s of [[0, I], [-K, -C]] built in numpy."""
    n = MODEL.n
    k = MODEL.k0 - p0 * MODEL.g + p0 * MODEL.f
    c = np.diag(2 * np.asarray(zeta) * MODEL.modes.lam**2)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-k, -c]])
    return np.linalg.eigvals(a).real.max()


def bisect_critical(zeta, lo=50.0, hi=115.0, tol=1e-7):
    """First P0 where max Re s > 0 (scan then bisect), numpy only."""
    grid = np.linspace(lo, hi, 261)
    unstable = [max_real(p, zeta) > 1e-9 for p in grid]
    j = unstable.index(True)
    a, b = grid[j - 1], grid[j]
    while b - a > tol * b:
        m = 0.5 * (a + b)
        a, b = (a, m) if max_real(m, zeta) > 1e-9 else (m, b)
    return 0.5 * (a + b)


@pytest.mark.parametrize("zeta", [1e-2, 1e-4])
def test_damped_critical_force_matches_an_independent_state_space_oracle(zeta):
    z = np.full(8, zeta)
    assert MODEL.critical_force(damping=z).p0 == pytest.approx(bisect_critical(z), rel=1e-5)


def test_destabilisation_paradox_for_the_paper_case():
    par = flexlv.destabilisation_paradox(BEAM, zetas=[1e-1, 1e-2, 1e-3, 1e-4, 1e-6])
    undamped = MODEL.critical_force().p0
    assert par.p0_undamped == pytest.approx(undamped, rel=1e-12)
    lim = par.p0["uniform"]
    # zeta -> 0 converges, to a limit several per cent below the undamped P0cr
    assert lim[-1] == pytest.approx(lim[-2], rel=1e-5)
    assert 0.03 < par.drop("uniform") < 0.10
    # the limit depends on how the damping is spread over the modes
    assert par.drop("stiffness") > par.drop("uniform")
    assert abs(par.drop("mass")) < 1e-5
    assert "DampingParadox" in repr(par)


def test_small_damping_destabilises_a_run_that_is_stable_without_it():
    # P0 = 106 EI/L^2 lies between the damped limit (~103) and the undamped P0cr (~109.2)
    p0 = 106.0 * V.force_scale
    t = np.arange(0.0, 12.0, 2e-4)
    q0 = np.zeros(8)
    q0[0] = 1e-6
    free = V.forced_response(p0=p0, t=t, initial=(q0, np.zeros(8)))
    damped = V.forced_response(p0=p0, t=t, initial=(q0, np.zeros(8)), damping=0.01)
    assert not free.diverged
    assert np.abs(free.q).max() < 10 * 1e-6
    assert damped.unstable and damped.growth_rate > 0
    assert damped.growth_rate == pytest.approx(max_real(106.0, np.full(8, 0.01)) / V.time_scale, rel=1e-8)
    assert damped.measured_growth_rate == pytest.approx(damped.growth_rate, rel=0.02)
    assert np.abs(damped.q[-1]).max() > 100 * np.abs(free.q[-1]).max()


def test_damping_ratios_are_validated():
    with pytest.raises(ValueError, match="zetas"):
        flexlv.destabilisation_paradox(BEAM, zetas=[0.0])
    with pytest.raises(ValueError, match="distribution"):
        flexlv.destabilisation_paradox(BEAM, zetas=[0.1], distributions=("viscous",))


def test_figures_time_response_writes_the_four_figures(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from flexlv.study.figures_response import figures_time_response

    d = figures_time_response(tmp_path, dt=1e-4)
    for key in ("fig11a", "fig11b", "fig12", "damping_paradox"):
        assert (tmp_path / d[key].split("/")[-1]).stat().st_size > 10_000
    s = d["summary"]
    assert s["fig11_newmark_rk4_rel_diff"] < 2e-3
    assert s["fig12_growth_rate_newmark"] == pytest.approx(s["fig12_growth_rate_predicted"], rel=0.02)
    assert s["p0cr_damped_limit_uniform"] < 0.97 * s["p0cr_undamped"]
    # the data beside the figures: the runs and the paradox they were drawn from
    _check_time_response_data(tmp_path, d)


def _check_time_response_data(out, d):
    import xarray as xr

    from flexlv.study.figures_response import paper_force

    assert d["data"] == ["fig11_imu_response.nc", "fig12_overcritical.nc", "damping_paradox.nc"]
    v = flexlv.Vehicle.paper_example()
    for name, p0_bar in (("fig11_imu_response.nc", 50.0), ("fig12_overcritical.nc", 110.3)):
        with xr.open_dataset(out / name, engine="h5netcdf") as ds:
            ds = ds.load()
        assert ds["displacement"].attrs["units"] == "m" and ds["slope"].attrs["units"] == "rad"
        assert ds.time.attrs["units"] == "s" and ds["displacement"].attrs["long_name"]
        assert ds.attrs["p0_bar"] == pytest.approx(p0_bar, rel=1e-12)
        assert ds.attrs["vehicle_length_m"] == v.length and ds.attrs["dt_s"] == 1e-4
        for method in ("newmark", "rk4"):
            r = v.forced_response(
                p0=p0_bar * v.force_scale, force=paper_force, t=ds.time.values, method=method
            )
            row = ds.sel(integrator=method)
            np.testing.assert_array_equal(row["displacement"].values, r.displacement)
            np.testing.assert_array_equal(row["slope"].values, r.slope)
            np.testing.assert_array_equal(row["force"].values, r.force)
            assert ds.attrs["growth_rate_1_s"] == r.growth_rate
        if p0_bar > 100:
            assert (
                float(ds["measured_growth_rate"].sel(integrator="newmark"))
                == d["summary"]["fig12_growth_rate_newmark"]
            )
        else:
            rel = np.abs(
                ds["displacement"].sel(integrator="newmark") - ds["displacement"].sel(integrator="rk4")
            ).max()
            scale = np.abs(ds["displacement"].sel(integrator="rk4")).max()
            assert float(rel / scale) == pytest.approx(d["summary"]["fig11_newmark_rk4_rel_diff"], rel=1e-12)
    with xr.open_dataset(out / "damping_paradox.nc", engine="h5netcdf") as ds:
        ds = ds.load()
    par = flexlv.destabilisation_paradox(v.beam)
    np.testing.assert_array_equal(ds.zeta.values, par.zeta)
    for k, p in par.p0.items():
        np.testing.assert_array_equal(ds["p0cr"].sel(distribution=k).values, p)
    assert ds.attrs["p0cr_undamped"] == par.p0_undamped and ds["p0cr"].attrs["units"] == "EI/L^2"
