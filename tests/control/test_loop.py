"""The coupled rigid + elastic pitch loop with the adaptive notch (paper §4.3, Figs. 13–16)."""

import math

import control
import numpy as np
import pytest
from scipy import signal

import flexlv
from flexlv import _core
from flexlv.control.response import bending_band


@pytest.fixture(scope="module")
def pcr(loop):
    return loop.critical_thrust()


@pytest.fixture(scope="module")
def runs(loop, pcr, S):
    p0 = pcr - 1.0 * S
    ref = math.radians(0.2)
    return {
        None: loop.simulate(p0, t_end=6.0, notch=None, reference=ref),
        "adaptive": loop.simulate(p0, t_end=6.0, notch="adaptive", reference=ref),
    }


def test_damped_critical_force_is_below_the_undamped(loop, pcr, S):
    undamped = flexlv.PitchLoop(damping=0.0).critical_thrust()
    assert abs(undamped / S - 109.2) < 0.3  # the paper's 109.3 EI/L²
    assert pcr < undamped - 3.0 * S  # destabilisation paradox: ζ = 0.5 % lowers P0cr by ~6 EI/L²
    # consistent with the open-loop poles of the dimensional elastic model
    assert loop.structural_growth(pcr - 0.01 * S) < 0 < loop.structural_growth(pcr + 0.01 * S)


def test_coupled_loop_eigenvalues_match_python_control(loop, pcr, S):
    """The same sampled loop assembled in python-control (ZOH of the continuous plant, discrete
    filters, delay, interconnect): identical closed-loop poles."""
    p0 = pcr - 1.0 * S
    em = loop.elastic_model(p0)
    n = em.n_modes
    T = 1.0 / loop.fs
    # continuous plant: actuator, Eq. 18 (python-control's own realisation), modes
    num, den = loop.rigid.transfer_function()
    act = control.ss(control.tf([1.0], [loop.tau, 1.0]))
    rig = control.ss(control.tf(num, den))
    rig_rate = control.ss(control.tf(np.polymul(num, [1.0, 0.0]), den))
    modal = control.ss(
        np.block([[np.zeros((n, n)), np.eye(n)], [-em.k, -em.c]]),
        np.concatenate([np.zeros(n), em.b * loop.force_per_rad]).reshape(-1, 1),
        np.block([[-em.slope, np.zeros(n)], [np.zeros(n), -em.slope]]),
        np.zeros((2, 1)),
    )

    def named(sys, inp, out, name):
        d = control.c2d(sys, T, "zoh")
        return control.ss(d.A, d.B, d.C, d.D, T, inputs=inp, outputs=out, name=name)

    # the actuator output drives rigid and elastic parts: discretise actuator·part together
    p_th = named(rig * act, ["u"], ["th_r"], "p_th")
    p_q = named(rig_rate * act, ["u"], ["q_r"], "p_q")
    p_el = named(modal * act, ["u"], ["th_e", "q_e"], "p_el")
    sum_th = control.ss([], [], [], [[1.0, 1.0]], T, inputs=["th_r", "th_e"], outputs=["th"], name="s1")
    sum_q = control.ss([], [], [], [[1.0, 1.0]], T, inputs=["q_r", "q_e"], outputs=["q"], name="s2")
    bl, al = signal.butter(2, loop.rolloff_hz, fs=loop.fs)
    f0 = loop.bending_frequency(p0)
    bn, an = signal.iirnotch(f0, f0 / loop.notch_bandwidth, fs=loop.fs)
    filt = control.tf(bl, al, T) * control.tf(bn, an, T)
    f_th = control.ss(filt, inputs=["th"], outputs=["thf"], name="f_th")
    f_q = control.ss(filt, inputs=["q"], outputs=["qf"], name="f_q")
    delay = control.ss(control.tf([1.0], [1.0, 0.0], T), inputs=["v"], outputs=["u"], name="d")
    pd = control.ss(
        [], [], [], [[loop.kp, loop.kd, -loop.kp]], T, inputs=["thf", "qf", "r"], outputs=["v"], name="pd"
    )
    cl = control.interconnect(
        [p_th, p_q, p_el, sum_th, sum_q, f_th, f_q, delay, pd], inplist=["r"], outlist=["th"]
    )
    poles = np.linalg.eigvals(cl.A)
    z = loop.analyse(p0, "fixed", f0).z
    for zi in z:
        assert np.min(np.abs(poles - zi)) < 1e-8
    # without the notch: the loop's bending pole is outside the unit circle
    z_off = loop.analyse(p0, None).z
    assert np.max(np.abs(z_off)) > 1.0
    assert np.max(np.abs(z)) < 1.0


def test_default_design_from_the_linear_analysis(loop, pcr, S):
    p0s = np.array([0.0, 50.0 * S, 90.0 * S, pcr - 5.0 * S, pcr - 1.0 * S, pcr - 0.2 * S])
    off = loop.linear_analysis(p0s, notch=None)
    on = loop.linear_analysis(p0s, notch="adaptive")
    # stable at low thrust; control–structure interaction drives the bending unstable below P0cr
    assert np.all(off.growth_rate[:4] < 0) and np.all(off.stable[:4])
    assert off.growth_rate[4] > 0.5  # at P0cr − 1: clearly unstable (≈ +1/s)
    assert pcr - 5.0 * S < off.unstable_from() < pcr - 1.0 * S + 1e-9 * S
    # the unstable mode is the first bending mode (the one damping makes critical)
    fb = loop.bending_frequency(pcr - 1.0 * S)
    assert abs(off.frequency[4] - fb) < 1e-9
    ev = loop.elastic_model(pcr - 1.0 * S).eigenvalues()
    assert abs(fb / (abs(ev[0].imag) / (2 * np.pi)) - 1) < 0.01
    # the notch at the bending frequency restores stability up to P0cr
    assert np.all(on.growth_rate < 0) and np.all(on.stable)
    # at or above P0cr the structure itself is unstable: no loop helps
    assert loop.linear_analysis([pcr + 0.5 * S], notch="adaptive").growth_rate[0] > 0


def test_loop_without_notch_grows_at_the_predicted_rate(loop, pcr, runs, S):
    r = runs[None]
    sigma, fb = loop.dominant_bending(pcr - 1.0 * S)
    hb = bending_band(r.theta_b, r.fs)
    # envelope (peak per 0.1 s window) between 1.5 s and 3.5 s, before the rate limit acts
    win = int(0.1 * r.fs)
    t = r.time[: len(hb) // win * win].reshape(-1, win).mean(axis=1)
    env = np.abs(hb[: len(hb) // win * win]).reshape(-1, win).max(axis=1)
    sel = (t > 1.5) & (t < 3.5)
    rate = np.polyfit(t[sel], np.log(env[sel]), 1)[0]
    assert abs(rate / sigma - 1) < 0.1
    # the actuator oscillates at the bending frequency (spectral peak of its bending band)
    hd = bending_band(r.delta, r.fs)[len(r.time) // 2 :]
    f, p = signal.periodogram(hd, fs=r.fs)
    assert abs(f[np.argmax(p)] / fb - 1) < 0.02


def test_adaptive_notch_reduces_the_actuator_oscillation(runs):
    off, on = runs[None], runs["adaptive"]
    reduction_db = 20 * np.log10(off.bending_rms() / on.bending_rms())
    assert reduction_db >= 20.0

    # the IMU bending vibration stops growing with the notch, and keeps growing without it
    def env(r, a, b):
        hb = bending_band(r.theta_b, r.fs)
        return np.max(np.abs(hb[int(a * r.fs) : int(b * r.fs)]))

    assert env(on, 4.5, 6.0) < env(on, 1.5, 3.0)
    assert env(off, 4.5, 6.0) > 3 * env(off, 1.5, 3.0)


def test_frls_finds_and_holds_the_bending_frequency(loop, pcr, runs, S):
    r = runs["adaptive"]
    fb = loop.bending_frequency(pcr - 1.0 * S)
    err = np.abs(r.notch_frequency / fb - 1)
    assert abs(r.notch_frequency[0] / fb - 1) > 0.2  # started 30 % off
    assert np.all(err[r.time >= 0.5] < 0.01)  # within 1 % from 0.5 s on, and holding
    # the estimator is starved: with the loop cut at the bending frequency its input decays at
    # the (slow, near-critical) structural rate, e^(σ·5 s) ≈ 0.3 for σ ≈ −0.25/s, while it holds
    sigma = loop.linear_analysis([pcr - 1.0 * S], notch="adaptive").growth_rate[0]
    res = bending_band(r.residual, r.fs)
    ratio = np.max(np.abs(res[-1000:])) / np.max(np.abs(res[:1000]))
    assert ratio < 2 * math.exp(sigma * 5.0) < 1.0


def test_overcritical_run_grows_saturates_and_reports_divergence(loop, S):
    r = loop.simulate(109.3 * S, t_end=3.0, notch=None, reference=math.radians(0.2))
    assert r.diverged and r.diverged_at < 3.0
    # stopped at the last sample inside the bound: every output finite, diverged_at one sample on
    assert 0.5 * loop.divergence_bound < np.max(np.abs(r.theta_b)) <= loop.divergence_bound
    for name in ("time", "delta", "delta_cmd", "theta", "theta_b", "theta_t", "rate_t", "deflection"):
        assert np.all(np.isfinite(getattr(r, name))), name
    assert r.diverged_at == pytest.approx(r.time[-1] + 1.0 / r.fs)
    rate = np.abs(np.diff(r.delta)) * r.fs
    assert np.max(rate) >= 0.99 * loop.rate_limit  # the actuator saturates (rate limit)
    hb = bending_band(r.theta_b, r.fs)
    n = len(hb)
    assert np.max(np.abs(hb[n // 2 :])) > 100 * np.max(np.abs(hb[: n // 4]))
    # the adaptive notch cannot save an over-critical structure either
    ra = loop.simulate(109.3 * S, t_end=3.0, notch="adaptive")
    assert ra.diverged and np.all(np.isfinite(ra.notch_frequency)) and np.all(np.isfinite(ra.residual))


def test_fixed_notch_and_rigid_only(loop, pcr, S):
    r = loop.simulate(pcr - 1.0 * S, t_end=2.0, notch="fixed")
    assert np.allclose(r.notch_frequency, loop.bending_frequency(pcr - 1.0 * S))
    assert r.residual is None
    rr = loop.simulate(pcr - 1.0 * S, t_end=1.0, notch=None, elastic=False)
    assert np.all(rr.theta_b == 0.0)
    assert rr.notch_frequency is None and rr.residual is None


def test_residual_is_the_bending_slope_without_noise(loop, pcr, S):
    # the onboard rigid model is driven by the same command: the residual is −θb, up to the
    # slow observer correction (0.5 Hz, first-order roll-off: ≈ 4 % at the 44 Hz bending);
    # the rigid-only loop gives a zero residual
    rr = loop.simulate(0.0, t_end=1.0, notch="adaptive", notch_f0=50.0, elastic=False)
    assert np.max(np.abs(rr.residual)) < 1e-15
    r = loop.simulate(pcr - 1.0 * S, t_end=1.5, notch="adaptive")
    hb, hr = bending_band(r.theta_b, r.fs, 20.0), bending_band(r.residual, r.fs, 20.0)
    late = r.time > 0.3
    np.testing.assert_allclose(hr[late], -hb[late], atol=0.06 * np.max(np.abs(hb[late])))


@pytest.mark.parametrize(
    "build, name",
    [
        (lambda: flexlv.Actuator(tau=0.0), "tau"),
        (lambda: flexlv.Actuator(tau=-0.01), "tau"),
        (lambda: flexlv.Actuator(tau=math.nan), "tau"),
        (lambda: flexlv.PitchLoop(fs=0.0), "fs"),
        (lambda: flexlv.PitchLoop(fs=-10.0), "fs"),
        (lambda: flexlv.Actuator(rate_limit=0.0), "rate_limit"),
        (lambda: flexlv.Actuator(deflection_limit=-1.0), "deflection_limit"),
        (lambda: flexlv.SecondOrderActuator(frequency=0.0), "frequency"),
        (lambda: flexlv.SecondOrderActuator(frequency=20.0, damping=-1.0), "damping"),
        (lambda: flexlv.PDController(kp=-1.0, kd=1.0), "kp"),
        (lambda: flexlv.PitchLoop(filters=flexlv.FilterChain(rolloff=flexlv.Rolloff(600.0))), "rolloff"),
        (lambda: flexlv.PDController(kp=1.0, kd=1.0, delay_samples=2), "delay_samples"),
        (lambda: flexlv.Notch(bandwidth=0.0), "notch_bandwidth"),
        (lambda: flexlv.Notch(forgetting=1.5), "forgetting"),
        (lambda: flexlv.PitchLoop(damping=-0.1), "damping"),
        (lambda: flexlv.PitchLoop(sensor=flexlv.Imu(x=25.0)), "x_imu"),
        (lambda: flexlv.PitchLoop(effector=flexlv.TailForce(x=-1.0)), "x_force"),
        (lambda: flexlv.Rolloff(frequency="50"), "rolloff_hz"),
        (lambda: flexlv.BandwidthDesign(bandwidth=math.inf), "bandwidth"),
        (lambda: flexlv.PitchLoop(n_modes=0), "n_modes"),
        (lambda: flexlv.Estimator(band_low=50.0, band_high=20.0), "band_low"),
        (lambda: flexlv.PitchLoop(actuator=0.005), "actuator"),
        (lambda: flexlv.PitchLoop(controller="pd"), "controller"),
        (lambda: flexlv.PitchLoop(filters=None), "filters"),
        (lambda: flexlv.PitchLoop(vehicle="x"), "vehicle"),
    ],
)
def test_bad_parameters_raise_an_error_naming_them(build, name):
    with pytest.raises((ValueError, TypeError), match=name):
        build()


def test_a_wrong_type_is_a_type_error_naming_it():
    with pytest.raises(TypeError, match="vehicle must be a flexlv.Vehicle"):
        flexlv.PitchLoop(vehicle="x")
    with pytest.raises(TypeError, match="actuator must be a Actuator or SecondOrderActuator"):
        flexlv.PitchLoop(actuator=0.005)
    with pytest.raises(TypeError, match="kp"):
        flexlv.PDController(kp="1", kd=1.0)
    with pytest.raises(TypeError, match="vehicle"):
        flexlv.control.ascent_margins(flexlv.control.example_ascent_points(n_points=2), vehicle="x")
    with pytest.raises(TypeError, match="vehicle"):
        flexlv.control.ascent_margins(flexlv.control.example_ascent_points(n_points=2))  # required


def test_bad_run_arguments(loop, S):
    with pytest.raises(ValueError, match="t_end"):
        loop.simulate(50.0 * S, t_end=0.0)
    with pytest.raises(ValueError, match="p0"):
        loop.simulate(math.nan)
    with pytest.raises(ValueError, match="notch"):
        loop.simulate(50.0 * S, t_end=0.1, notch="bogus")
    with pytest.raises(ValueError, match="reference"):
        loop.simulate(50.0 * S, t_end=0.1, reference=np.ones(3))


def test_typed_core_configuration(loop):
    """The configuration crosses as a typed object: a missing or misspelt field names itself, a
    bad value is rejected by the core naming the parameter."""
    cfg = loop.config(None)
    assert isinstance(cfg, _core.LoopConfig) and cfg.kp == loop.kp
    kw = {
        k: getattr(cfg, k)
        for k in ("fs", "a", "b", "tau", "rate_limit", "deflection_limit", "kp", "kd", "ki")
    }
    assert cfg.actuator_frequency is None and cfg.actuator_damping is None
    kw.update(force_per_rad=cfg.force_per_rad, rolloff_hz=cfg.rolloff_hz)
    assert _core.LoopConfig(**kw).tau == cfg.tau
    with pytest.raises(TypeError, match="force_per_rad"):
        _core.LoopConfig(**{k: v for k, v in kw.items() if k != "force_per_rad"})
    with pytest.raises(TypeError, match="taux"):
        _core.LoopConfig(**kw, taux=1.0)
    with pytest.raises(ValueError, match="tau"):
        _core.LoopConfig(**{**kw, "tau": -1.0})
    with pytest.raises(ValueError, match="fs"):
        _core.LoopConfig(**{**kw, "fs": 0.0})
    with pytest.raises(ValueError, match="notch_f0"):
        _core.LoopConfig(**kw, notch="fixed")


def test_repr_and_plot(loop, runs, pcr, S):
    import matplotlib.pyplot as plt

    assert "PitchLoop(" in repr(loop)
    assert "notch='adaptive'" in repr(runs["adaptive"])
    axes = runs["adaptive"].plot()
    assert len(axes) == 3
    fig, ax = plt.subplots(3, 1)
    assert list(runs[None].plot(ax)) == list(ax)
    la = loop.linear_analysis([90.0 * S, pcr - 1.0 * S])
    assert "LinearAnalysis" in repr(la)
    assert len(la.plot()) == 2
    plt.close("all")
