"""Monte Carlo dispersions of the pitch loop: labelled result, sampling, executors, checkpoint,
validation before any work, and the probability of a stable loop with Wilson intervals."""

import concurrent.futures as cf
import math
import os
import signal
import subprocess
import sys
import textwrap
import time

import matplotlib
import numpy as np
import pytest
import scipy.stats as st
import xarray as xr

import flexlv
from clusters import local_client
from flexlv.dispersions import load, wilson_interval
from flexlv.dispersions.parameters import draw_factors
from flexlv.dispersions.run import critical_thrust

matplotlib.use("Agg")

LOOP = flexlv.PitchLoop()
CRIT = critical_thrust(LOOP)  # N
P0S = [0.0, 0.93 * CRIT]
PARAMS = {"kr": st.uniform(0.5, 1.0), "ei": st.uniform(0.8, 0.4), "damping": st.uniform(0.5, 1.0)}
N = 6


@pytest.fixture(scope="module")
def reference():
    return flexlv.dispersions(LOOP, PARAMS, N, P0S, progress=False, chunk_size=4)


def test_labelled_dataset(reference):
    ds = reference
    assert dict(ds.sizes) == {"sample": N, "p0": 2, "notch": 3}
    assert list(ds["notch"].values) == ["none", "fixed", "adaptive"]
    np.testing.assert_array_equal(ds["p0"].values, P0S)
    assert ds["p0"].attrs["units"] == "N"
    assert ds["stable"].dtype == bool and ds["stable"].dims == ("sample", "p0", "notch")
    for v in ("growth_rate", "growth_frequency", "notch_frequency", "bending_frequency"):
        assert ds[v].attrs["units"] and ds[v].attrs["description"]
    # the drawn factors are the coordinates on `sample`, in the documented plan (Latin hypercube)
    plan = draw_factors(dict(PARAMS), N, 0, "lhs")
    for j, name in enumerate(PARAMS):
        np.testing.assert_array_equal(ds[name].values, plan[:, j])
        assert ds[name].dims == ("sample",) and "distribution" in ds[name].attrs
    # Latin hypercube: one draw in each of the N equal-probability strata of every parameter
    for name, dist in PARAMS.items():
        strata = np.floor(dist.cdf(ds[name].values) * N).astype(int)
        assert sorted(strata) == list(range(N))
    assert not ds["failed"].any()
    assert np.all(np.isfinite(ds["growth_rate"])) and np.all(np.isfinite(ds["bending_frequency"]))


def test_agrees_with_an_independent_eigen_analysis(reference):
    """Sample 0 rebuilt by hand from its factors; stability from numpy's eigenvalues of the
    closed-loop matrix; the notch centres: the nominal frequency (fixed), and for the adaptive
    notch an estimate that moved from the nominal frequency towards the sample's own first
    bending frequency, analysed at that estimate."""
    ds = reference.isel(sample=0)
    v0 = LOOP.vehicle
    v = flexlv.Vehicle.two_segment(
        v0.l1, v0.l2, v0.ei * float(ds["ei"]), v0.mass_per_length, v0.kr * float(ds["kr"]), v0.ks
    )
    loop = flexlv.PitchLoop.from_settings(
        v, damping=0.005 * float(ds["damping"]), kp=LOOP.kp, kd=LOOP.kd, rigid=LOOP.rigid
    )
    for a, p0 in enumerate(P0S):
        p = p0
        for notch, f in (("none", None), ("fixed", LOOP.bending_frequency(p0))):
            z = np.linalg.eigvals(loop.analyse(p, None if notch == "none" else "fixed", f).matrix)
            assert bool(ds["stable"].sel(notch=notch)[a]) == bool(np.abs(z).max() < 1.0)
            s = np.log(z[np.argmax(np.abs(z))]) * loop.fs
            assert math.isclose(
                float(ds["growth_rate"].sel(notch=notch)[a]), s.real, rel_tol=1e-6, abs_tol=1e-9
            )
        assert float(ds["notch_frequency"].sel(notch="fixed")[a]) == float(ds["nominal_bending_frequency"][a])
        first = np.abs(loop.elastic_model(p).eigenvalues().imag).min() / (2 * np.pi)
        assert math.isclose(float(ds["bending_frequency"][a]), first, rel_tol=1e-9)
        f_adapt = float(ds["notch_frequency"].sel(notch="adaptive")[a])
        f_nominal = float(ds["nominal_bending_frequency"][a])
        assert abs(f_adapt - first) < abs(f_nominal - first), (f_adapt, first, f_nominal)
        z = np.linalg.eigvals(loop.analyse(p, "fixed", f_adapt).matrix)
        s = np.log(z[np.argmax(np.abs(z))]) * loop.fs
        assert math.isclose(
            float(ds["growth_rate"].sel(notch="adaptive")[a]), s.real, rel_tol=1e-6, abs_tol=1e-9
        )
        assert bool(ds["stable"].sel(notch="adaptive")[a]) == (
            np.abs(z).max() < 1 and not ds["diverged"][a, 2]
        )


def test_netcdf_round_trip(reference, tmp_path):
    path = tmp_path / "d.nc"
    reference.to_netcdf(path, engine="h5netcdf")
    back = load(path)
    xr.testing.assert_identical(back, reference)
    assert back["stable"].dtype == bool


def test_same_result_whatever_the_executor_and_chunking(reference):
    pytest.importorskip("distributed")
    with cf.ThreadPoolExecutor(3) as pool:
        threads = flexlv.dispersions(LOOP, PARAMS, N, P0S, executor=pool, progress=False, chunk_size=1)
    xr.testing.assert_identical(threads, reference)
    with local_client(2, 1, processes=False, timeout="20s") as client:
        dask = flexlv.dispersions(LOOP, PARAMS, N, P0S, executor=client, progress=False, chunk_size=3)
        assert len(client.scheduler_info()["workers"]) == 2
    xr.testing.assert_identical(dask, reference)


def test_a_cluster_that_does_not_answer_fails_fast(monkeypatch):
    from flexlv import _work as run

    monkeypatch.setattr(run, "CLUSTER_TIMEOUT", 0.5)
    t = time.perf_counter()
    with pytest.raises(TimeoutError, match="did not answer"):
        flexlv.dispersions(LOOP, PARAMS, 2, [0.0], executor="tcp://127.0.0.1:9", progress=False)
    assert time.perf_counter() - t < 20 * run.CLUSTER_TIMEOUT  # bounded by the timeout, not a hang


@pytest.mark.parametrize(
    "parameters, match",
    [
        ({"stiffness": st.uniform(0.5, 1.0)}, "unknown name 'stiffness'"),
        ({"segments[2].ei": st.uniform(0.5, 1.0)}, r"the vehicle has 2 segments"),
        ({"ei": st.norm(1.0, float("nan"))}, r"parameters\['ei'\].*invalid shape parameters"),
        ({}, "parameters is empty"),
    ],
)
def test_bad_parameters_are_refused_before_any_work(parameters, match, tmp_path):
    ckpt = tmp_path / "c.flexlv"
    with pytest.raises(ValueError, match=match):
        flexlv.dispersions(LOOP, parameters, 10, P0S, checkpoint=ckpt, progress=False)
    assert not ckpt.exists()


def test_bad_arguments():
    with pytest.raises(TypeError, match=r"parameters\['kr'\]"):
        flexlv.dispersions(LOOP, {"kr": 1.2}, 4, P0S)
    with pytest.raises(ValueError, match="notches"):
        flexlv.dispersions(LOOP, PARAMS, 4, P0S, notches=("none", "kalman"))
    with pytest.raises(ValueError, match="p0s"):
        flexlv.dispersions(LOOP, PARAMS, 4, [-1.0])
    with pytest.raises(TypeError, match="n_samples"):  # a bool is not a count
        flexlv.dispersions(LOOP, PARAMS, True, P0S)


def test_wilson_interval_published_values():
    # Newcombe (1998), Table I: 5 of 10 -> (0.2366, 0.7634); 0 of n -> (0, z^2/(n + z^2))
    lo, hi = wilson_interval([5, 0, 10], [10, 10, 10])
    z2 = st.norm.ppf(0.975) ** 2
    np.testing.assert_allclose(lo, [0.2366, 0.0, 1 - z2 / (10 + z2)], atol=5e-5)
    np.testing.assert_allclose(hi, [0.7634, z2 / (10 + z2), 1.0], atol=5e-5)


def test_probability_and_plot(reference):
    prob = reference.dispersions.stable_probability()
    k = reference["stable"].sum("sample")
    np.testing.assert_array_equal(prob["n_stable"], k)
    np.testing.assert_allclose(prob["probability"], k / N)
    assert np.all(prob["lower"] <= prob["probability"]) and np.all(prob["probability"] <= prob["upper"])
    ax = reference.dispersions.plot()
    assert len(ax.lines) == 3 and ax.get_xlabel() == "thrust P0 [N]"


_CHILD = textwrap.dedent(
    """
    import sys, time
    import scipy.stats as st
    import flexlv
    loop = flexlv.PitchLoop()
    from flexlv.dispersions.run import critical_thrust
    crit = critical_thrust(loop)
    def slow(done, total):
        time.sleep(0.3)
    flexlv.dispersions(loop, {PARAMS}, {N}, [0.0, 0.93 * crit], checkpoint=sys.argv[1],
                       progress=slow, chunk_size=1)
    """
)


def _child(ckpt):
    code = _CHILD.replace(
        "{PARAMS}",
        "{'kr': st.uniform(0.5, 1.0), 'ei': st.uniform(0.8, 0.4), 'damping': st.uniform(0.5, 1.0)}",
    ).replace("{N}", str(N))
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    return subprocess.Popen([sys.executable, "-c", code, str(ckpt)], env=env, stderr=subprocess.PIPE)


def _wait_for_records(ckpt, proc, size=2000):
    t = time.perf_counter()
    while time.perf_counter() - t < 60:
        if ckpt.exists() and ckpt.stat().st_size > size:
            return
        assert proc.poll() is None, proc.stderr.read().decode()
        time.sleep(0.05)
    raise AssertionError("the child wrote no record")


def test_killed_run_resumes_to_the_same_result(reference, tmp_path):
    """A run killed mid-way (SIGKILL: no cleanup) resumes to the same dataset. (Ctrl-C:
    tests/maps/test_interrupts.py.)"""
    killed = tmp_path / "kill.flexlv"
    proc = _child(killed)
    _wait_for_records(killed, proc)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    resumed = flexlv.dispersions(LOOP, PARAMS, N, P0S, checkpoint=killed, progress=False, chunk_size=4)
    assert 0 < resumed.attrs["resumed_samples"] < N
    resumed.attrs["resumed_samples"] = 0
    xr.testing.assert_identical(resumed, reference)


def test_cli_writes_netcdf_and_figure(tmp_path):
    from flexlv.study.cli import main

    cfg = tmp_path / "run.toml"
    cfg.write_text(
        textwrap.dedent(
            """
            n_samples = 4
            notches = ["none", "fixed"]
            p0_fraction_of_critical = [0.0, 0.9]
            [parameters.kr]
            distribution = "uniform"
            args = [0.5, 1.0]
            """
        )
    )
    out = tmp_path / "out"
    assert main(["dispersions", "--config", str(cfg), "--out", str(out), "--quiet"]) == 0
    ds = load(out / "dispersions.nc")
    assert dict(ds.sizes) == {"sample": 4, "p0": 2, "notch": 2}
    assert (out / "dispersions_stability.png").stat().st_size > 1000
    cfg.write_text('n_samples = 4\np0 = [0.0]\n[parameters.ei]\ndistribution = "nope"\nargs = [1.0, 0.1]\n')
    assert main(["dispersions", "--config", str(cfg), "--out", str(out), "--quiet"]) == 2
