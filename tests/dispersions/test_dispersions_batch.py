"""The dispersions' chunk in one core call against the same quantities computed sample by sample
from the public :class:`flexlv.PitchLoop` (each sample's loop rebuilt with ``from_settings``, then
``elastic_model``, ``analyse``, ``simulate`` and ``margins``), failed samples included; and the
core call stopping on its flag."""

import math
import threading

import numpy as np
import pytest
import scipy.stats as st

import flexlv
from clusters import local_client
from flexlv import _core
from flexlv.dispersions.parameters import check_parameters, draw_factors
from flexlv.dispersions.run import _build_loop, compute_samples, critical_thrust, loop_spec

LOOP = flexlv.PitchLoop()
CRIT = critical_thrust(LOOP)
P0S = np.array([0.2 * CRIT, 0.93 * CRIT])
NOTCHES = ("none", "fixed", "adaptive")
# EI normal wide enough that some draws are <= 0 (failed), plus loop and rigid parameters
PARAMS = {
    "ei": st.norm(1.0, 1.0),
    "kr": st.uniform(0.5, 1.0),
    "damping": st.uniform(0.5, 1.0),
    "tau": st.uniform(0.8, 0.4),
    "kd": st.uniform(0.9, 0.2),
    "b1": st.uniform(0.9, 0.2),
    "x_imu": st.uniform(0.95, 0.1),
}
T_END = 0.5


def _oracle(loop, p0s, notches, f_nom, t_end):
    """One sample computed from the PitchLoop's public methods."""
    n_p, n_n = len(p0s), len(notches)
    out = {k: np.full((n_p, n_n), np.nan) for k in ("growth_rate", "growth_frequency", "notch_frequency")}
    out |= {k: np.full((n_p, n_n), np.nan) for k in ("gain_margin_db", "phase_margin_deg", "delay_margin_s")}
    out["stable"] = np.zeros((n_p, n_n), bool)
    out["diverged"] = np.zeros((n_p, n_n), bool)
    out["bending_frequency"] = np.full(n_p, np.nan)
    out["structural_growth"] = np.full(n_p, np.nan)
    for a, p in enumerate(p0s):
        ev = loop.elastic_model(p).eigenvalues()
        out["bending_frequency"][a] = np.abs(ev.imag[ev.imag > 0]).min() / (2 * math.pi)
        out["structural_growth"][a] = np.max(ev.real)
        for b, notch in enumerate(notches):
            diverged = False
            if notch == "none":
                z, f = loop.analyse(p, None).z, math.nan
                m = loop.margins([p], None)
            else:
                f = f_nom[a]
                if notch == "adaptive":
                    r = loop.simulate(p, t_end, "adaptive", notch_f0=f_nom[a])
                    est = r.frequency[np.isfinite(r.frequency)]
                    f = float(est[-1]) if est.size else f_nom[a]
                    diverged = r.diverged
                z = loop.analyse(p, "fixed", f).z
                m = loop.margins([p], "fixed", notch_frequency=f)
            i = int(np.argmax(np.abs(z)))
            s = np.log(complex(z[i])) * loop.fs
            out["stable"][a, b] = abs(z[i]) < 1 and not diverged
            out["growth_rate"][a, b] = s.real
            out["growth_frequency"][a, b] = abs(s.imag) / (2 * math.pi)
            out["notch_frequency"][a, b] = f
            out["diverged"][a, b] = diverged
            out["gain_margin_db"][a, b] = m.gain_margin_db[0]
            out["phase_margin_deg"][a, b] = m.phase_margin_deg[0]
            out["delay_margin_s"][a, b] = m.delay_margin_s[0]
    return out


@pytest.fixture(scope="module")
def case():
    spec = loop_spec(LOOP)
    params = check_parameters(PARAMS, LOOP.vehicle)
    names = tuple(params)
    targets = {k: [list(t) for t in v[1]] for k, v in params.items()}
    factors = draw_factors(params, 8, 3, "lhs")
    f_nom = np.array([LOOP.bending_frequency(p) for p in P0S])
    out = compute_samples(spec, targets, names, factors, P0S, NOTCHES, f_nom, T_END)
    return spec, targets, names, factors, f_nom, out


def test_one_core_call_matches_the_loop_sample_by_sample(case):
    spec, targets, names, factors, f_nom, out = case
    failed = out["failed"]
    assert failed.any() and not failed.all(), "the plan must hold good and failed samples"
    for i in np.flatnonzero(~failed):
        loop = _build_loop(spec, targets, dict(zip(names, factors[i])))
        ref = _oracle(loop, P0S, NOTCHES, f_nom, T_END)
        for k, v in ref.items():
            got = out[k][i]
            if v.dtype == bool:
                np.testing.assert_array_equal(got, v, err_msg=f"sample {i}: {k}")
            else:
                # the same core arithmetic; only the elastic eigen-solver (numpy vs faer) and the
                # thrust's round trip through P0_bar differ
                np.testing.assert_allclose(got, v, rtol=1e-7, atol=1e-9, err_msg=f"sample {i}: {k}")


def test_batch_margins_are_the_loops_margins(case):
    """The rigid margins of a chunk (one search per thrust shared by the three notch options, on
    the margins' grid up to the rigid band) are ``PitchLoop.margins`` of the same perturbed loop:
    the same evaluations and bisections, so equal but for the thrust's round trip through P0_bar
    into the elastic model (1e-10 relative; the margins' own search tolerance is 1e-13 in
    frequency)."""
    spec, targets, names, factors, f_nom, out = case
    for i in np.flatnonzero(~out["failed"])[:3]:
        loop = _build_loop(spec, targets, dict(zip(names, factors[i])))
        for a, p in enumerate(P0S):
            for b, notch in enumerate(NOTCHES):
                if notch == "none":
                    m = loop.margins([p], None)
                else:
                    m = loop.margins([p], "fixed", notch_frequency=out["notch_frequency"][i, a, b])
                for k in ("gain_margin_db", "phase_margin_deg", "delay_margin_s"):
                    np.testing.assert_allclose(
                        out[k][i, a, b], getattr(m, k)[0], rtol=1e-10, err_msg=f"sample {i}, {notch}: {k}"
                    )
                assert np.isfinite(out["phase_margin_deg"][i, a, b])


def test_failed_samples_have_a_reason_by_code(case):
    _, _, names, factors, _, out = case
    failed = out["failed"]
    ei = factors[:, names.index("ei")]
    np.testing.assert_array_equal(failed, ei <= 0)
    codes, table = out["error"], out["error_messages"]
    assert codes.dtype == np.uint32 and np.all((codes > 0) == failed)
    assert len(set(table)) == len(table) and codes.max() == len(table)
    for c in codes[failed]:
        assert table[c - 1].startswith("unphysical draw: ") and "ei" in table[c - 1]
    assert np.all(np.isnan(out["growth_rate"][failed])) and not out["stable"][failed].any()


def test_the_stop_flag_ends_a_long_call_between_samples():
    spec = loop_spec(LOOP)
    params = check_parameters({"kr": st.uniform(0.5, 1.0)}, LOOP.vehicle)
    targets = {k: [list(t) for t in v[1]] for k, v in params.items()}
    factors = draw_factors(params, 100_000, 0, "lhs")  # far more than the call can do in the test
    f_nom = np.array([LOOP.bending_frequency(p) for p in P0S])
    stop = _core.StopFlag()
    result = {}

    def work():
        try:
            compute_samples(spec, targets, ("kr",), factors, P0S, NOTCHES, f_nom, 2.0, stop=stop)
        except KeyboardInterrupt as exc:
            result["stopped"] = str(exc)

    t = threading.Thread(target=work)
    t.start()
    stop.set()
    t.join(timeout=120)  # a bound against a hang, not a timing: one sample is milliseconds
    assert not t.is_alive()
    assert "stopped after" in result["stopped"]


def test_local_cluster_with_a_killed_worker_and_a_resume_are_the_in_process_run(tmp_path):
    """In this process, on a LocalCluster of 2 worker processes (127.0.0.1) with one worker killed
    (SIGKILL) after the first chunk came back, and resumed from that run's checkpoint: the same
    dataset, bit for bit."""
    import os
    import signal

    import xarray as xr

    pytest.importorskip("distributed")
    params = {"kr": st.uniform(0.5, 1.0), "ei": st.uniform(0.8, 0.4), "tau": st.uniform(0.8, 0.4)}
    n, p0s = 12, [0.0, 0.93 * CRIT]
    here = flexlv.dispersions(LOOP, params, n, p0s, progress=False, t_end=0.5)
    ckpt = tmp_path / "run.flexlv"
    with local_client(2, 1, processes=True, host="127.0.0.1", dashboard_address=None) as client:
        client.wait_for_workers(2, timeout=120)
        pid = next(iter(client.run(os.getpid).values()))
        seen = []

        def progress(k, total):  # kill a worker once a chunk is in: Dask reruns its chunks
            if not seen:
                os.kill(pid, signal.SIGKILL)
            seen.append(k)

        dask = flexlv.dispersions(
            LOOP, params, n, p0s, executor=client, checkpoint=ckpt, progress=progress, chunk_size=2, t_end=0.5
        )
        resumed = flexlv.dispersions(
            LOOP, params, n, p0s, executor=client, checkpoint=ckpt, progress=False, t_end=0.5
        )
    assert seen[-1] == n and resumed.attrs["resumed_samples"] == n
    xr.testing.assert_identical(dask, here)
    resumed.attrs["resumed_samples"] = 0
    xr.testing.assert_identical(resumed, here)
