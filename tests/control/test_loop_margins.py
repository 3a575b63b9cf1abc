"""Frequency-domain margins of the pitch loop against the closed-loop eigen-analysis and against
python-control on the exported open loop."""

import math

import control
import numpy as np
import pytest

import flexlv
from flexlv import _core


def test_open_loop_is_named_and_closes_into_the_analysed_loop(loop, S):
    for notch in (None, "fixed", "adaptive"):
        p0 = 95.0 * S
        L = loop.open_loop(p0, notch=notch)
        assert isinstance(L, control.StateSpace) and L.dt == pytest.approx(1.0 / loop.fs)
        assert L.input_labels == ["actuator_command"] and L.output_labels == ["feedback_command"]
        assert L.state_labels[:4] == ["delta", "theta", "q", "x3"]
        cl = control.feedback(L)  # negative unit feedback
        poles = np.linalg.eigvals(cl.A)
        z = loop.analyse(p0, notch).z
        assert len(poles) == len(z)
        for zi in z:
            assert np.min(np.abs(poles - zi)) < 1e-7 * max(1.0, abs(zi))


def test_feedback_of_the_open_loop_is_the_simulation(loop, S):
    """An initial pitch error decays identically in the simulation (no actuator limits) and in
    python-control's initial response of feedback(open_loop)."""
    free = flexlv.PitchLoop(actuator=flexlv.Actuator(rate_limit=math.inf, deflection_limit=math.inf))
    p0 = 90.0 * S
    n = 1500
    r = free.simulate(p0, t_end=n / free.fs, notch=None, reference=0.0, initial=(0.01, 0.0, 0.0, 0.0))
    cl = control.feedback(free.open_loop(p0))
    x0 = np.zeros(cl.nstates)
    x0[1] = 0.01
    resp = control.initial_response(cl, T=np.arange(n) / free.fs, X0=x0)
    theta = resp.states[1]
    np.testing.assert_allclose(r.theta, theta, atol=1e-9 * 0.01, rtol=0)
    theta_b = loop.elastic_model(p0).slope @ resp.states[4 : 4 + 8]
    np.testing.assert_allclose(r.theta_b, theta_b, atol=1e-9 * np.max(np.abs(theta_b)), rtol=0)


@pytest.mark.parametrize("p0_bar", [0.0, 50.0, 95.0])
@pytest.mark.parametrize("notch", [None, "adaptive"])
def test_rigid_margins_match_python_control(loop, S, p0_bar, notch):
    """python-control's stability_margins on the exported system (its own frequency response on a
    log grid, spline-interpolated, crossings by brentq) finds the same rigid margins."""
    p0 = p0_bar * S
    m = loop.margins([p0], notch=notch)
    L = loop.open_loop(p0, notch=notch)
    w = np.geomspace(2 * np.pi * 1e-3, np.pi * loop.fs * (1 - 1e-9), 3000)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(control.frd(L, w), returnall=True)
    gm_db = 20 * np.log10(np.asarray(gm))
    f_pc, f_gc = np.asarray(wpc) / (2 * np.pi), np.asarray(wgc) / (2 * np.pi)
    i = np.argmin(np.abs(f_gc - m.crossover_hz[0]))
    assert abs(f_gc[i] / m.crossover_hz[0] - 1) < 1e-8
    assert abs(pm[i] - m.phase_margin_deg[0]) < 1e-6
    j = np.argmin(np.abs(f_pc - m.lower_gain_margin_hz[0]))
    assert abs(gm_db[j] - m.lower_gain_margin_db[0]) < 1e-6
    if math.isfinite(m.gain_margin_db[0]):
        k = np.argmin(np.abs(f_pc - m.gain_margin_hz[0]))
        assert abs(gm_db[k] - m.gain_margin_db[0]) < 1e-6
    # every phase crossover python-control finds in the rigid band is one of ours or beyond it
    rigid = f_pc < m.rigid_band_hz[0]
    assert m.gain_margin_db[0] == pytest.approx(
        min([g for g in gm_db[rigid] if g >= 0], default=math.inf), abs=1e-6
    )
    assert m.lower_gain_margin_db[0] == pytest.approx(
        max([g for g in gm_db[rigid] if g < 0], default=-math.inf), abs=1e-6
    )
    assert m.delay_margin_s[0] == pytest.approx(
        math.radians(m.phase_margin_deg[0]) / (2 * np.pi * m.crossover_hz[0]), rel=1e-12
    )


def _bisect(f, lo, hi, tol):
    flo = f(lo)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if f(mid) == flo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def test_bending_margin_crosses_zero_where_the_eigenvalues_cross(loop, S):
    """Where the closed-loop eigen-analysis puts the first bending mode's growth rate across
    zero, that mode's signed gain and phase margins cross zero, at the same P0 to the
    resolution of the search."""
    p0s = np.linspace(95.0, 100.0, 41) * S
    la = loop.linear_analysis(p0s)
    m = loop.margins(p0s)
    np.testing.assert_array_equal(m.stable, la.stable)
    k = int(np.argmax(~la.stable))
    assert k > 0 and la.stable[k - 1] and not la.stable[k]
    # the mode that goes unstable is the first bending mode, and its margins change sign there
    assert abs(la.frequency[k] / m.mode_frequency_hz[k, 0] - 1) < 0.02
    for name in ("mode_gain_margin_db", "mode_phase_margin_deg"):
        v = getattr(m, name)[:, 0]
        sign_change = np.nonzero(np.diff(np.sign(v)) != 0)[0]
        assert list(sign_change) == [k - 1], name
    assert m.phase_stabilised[k - 1, 0] and m.phase_stabilised[k, 0]
    assert not m.mode_meets_criterion[k, 0]
    # to a finer resolution: bisection of the eigenvalues and of the margin, 1e-6 EI/L²
    lo, hi = p0s[k - 1], p0s[k]
    p_eig = _bisect(lambda p: bool(loop.linear_analysis([p]).stable[0]), lo, hi, 1e-6 * S)
    p_gm = _bisect(lambda p: bool(loop.margins([p]).mode_gain_margin_db[0, 0] > 0), lo, hi, 1e-6 * S)
    p_pm = _bisect(lambda p: bool(loop.margins([p]).mode_phase_margin_deg[0, 0] > 0), lo, hi, 1e-6 * S)
    assert abs(p_gm - p_eig) <= 2e-6 * S and abs(p_pm - p_eig) <= 2e-6 * S


def test_a_negative_bending_margin_never_meets_its_criterion(loop, S):
    """A phase-stabilised mode meets its criterion only with a phase margin of at least the
    criterion (signed): far into the unstable range (phase margin about -60 deg) it fails, and
    wherever a criterion is met the closed loop's mode is on the stable side."""
    p0s = np.array([80.0, 95.0, 98.0, 98.5, 100.0, 102.0]) * S
    m = loop.margins(p0s)
    margin = m.mode_margin[:, 0]
    assert margin[-1] < -30.0 and not m.stable[-1]
    met = m.mode_meets_criterion[:, 0]
    assert not np.any(met & (margin < 0))
    assert np.all(met == np.where(m.phase_stabilised[:, 0], margin >= 30.0, margin >= 6.0))


def test_notch_keeps_the_bending_mode_gain_stabilised(loop, S):
    pcr = loop.critical_thrust()
    p0s = np.linspace(90.0 * S, pcr - 0.5 * S, 12)
    m = loop.margins(p0s, notch="adaptive")
    assert np.all(m.stable)
    # the notch at the bending frequency takes the first mode's peak below 0 dB (right at P0cr
    # the structural damping vanishes and the peak grows without bound)
    assert np.all(~m.phase_stabilised[:, 0]) and np.all(m.mode_margin[:, 0] > 0)
    assert np.all(m.phase_margin_deg > 30.0) and np.all(m.lower_gain_margin_db < -6.0)


def test_criteria_are_configurable_and_validated(loop, S):
    strict = flexlv.MarginCriteria(rigid_phase_deg=70.0)
    m = loop.margins([0.0], criteria=strict)
    assert 30.0 < m.phase_margin_deg[0] < 70.0 and not m.rigid_meets_criteria[0]
    assert loop.margins([0.0]).rigid_meets_criteria[0]
    with pytest.raises(ValueError, match="rigid_band_fraction"):
        flexlv.MarginCriteria(rigid_band_fraction=1.5)
    with pytest.raises(TypeError, match="criteria"):
        loop.margins([0.0], criteria={"rigid_gain_db": 6.0})
    with pytest.raises(TypeError, match="bending_gain_db"):
        flexlv.MarginCriteria(bending_gain_db="6")


def test_margins_result_is_immutable_and_plots(loop, S):
    import matplotlib.pyplot as plt

    m = loop.margins(np.array([0.0, 50.0, 98.5]) * S)
    with pytest.raises(AttributeError):
        m.stable = None
    with pytest.raises(ValueError):
        m.gain_margin_db[0] = 0.0
    assert len(m.table()) == 3 and m.table()[2]["stable"] is False
    assert len(m.plot()) == 3
    ax = loop.nichols(95.0 * S)
    assert any("mode 1" in t.get_text() for t in ax.texts)
    ax = loop.bode(95.0 * S, notch="fixed")
    assert len(ax) == 2 and any("mode 1" in t.get_text() for t in ax[0].texts)
    plt.close("all")


def test_example_ascent_margins_in_one_call():
    from flexlv.control.ascent import ascent_margins, example_ascent_points

    pts = example_ascent_points(n_points=4)
    assert [p.time for p in pts] == [0.0, 20.0, 40.0, 60.0]
    v = flexlv.Vehicle.paper_example()
    # each point's Eq. 18 set is the core's flight-condition model at that point
    p = pts[2]
    ref = flexlv.RigidPitch.representative(
        p.mass / v.length, v.length, speed=p.speed, dynamic_pressure=p.dynamic_pressure
    )
    assert p.rigid == ref
    assert pts[2].dynamic_pressure > pts[0].dynamic_pressure and pts[3].mass < pts[0].mass
    a = ascent_margins(pts, vehicle=v)
    rows = a.table()
    assert len(rows) == 4 and all(r["stable"] for r in rows)
    assert all(r["phase_margin_deg"] > 30.0 for r in rows)
    assert rows[2]["a6"] == pytest.approx(p.rigid.a6)


def test_defaults_live_in_the_core():
    d = _core.loop_defaults()
    assert flexlv.control.loop.DEFAULT_LOOP["observer_hz"] == d.observer_hz == 0.5
    loop = flexlv.PitchLoop()
    cfg = loop.config("adaptive", 40.0)
    assert cfg.observer_hz == d.observer_hz  # the binding's default is the core's one value
    assert cfg.forgetting == d.forgetting and cfg.estimator_highpass_hz == d.estimator_highpass_hz
    # one bound on the number of modes, the core's
    with pytest.raises(ValueError, match=f"n_modes <= {_core.MAX_MODES}"):
        flexlv.PitchLoop(n_modes=_core.MAX_MODES + 1)
    assert flexlv.PitchLoop(n_modes=41).n_modes == 41
    with pytest.raises(TypeError):
        flexlv.control.loop.DEFAULT_LOOP["fs"] = 1.0
