"""The loop's parts, its frozen operating point, the general plant, the second-order actuator,
the defaults that follow the vehicle, lift-off, pickling and the checked errors."""

import math
import pickle

import control
import numpy as np
import pytest

import flexlv
from flexlv.control.margins import LoopMargins

LOOP = flexlv.PitchLoop()
S = LOOP.vehicle.force_scale
PCR = LOOP.critical_thrust()


def test_one_operating_point_serves_every_analysis():
    p0 = 0.6 * PCR
    point = LOOP.at(p0, "adaptive")
    assert LOOP.at(p0, "adaptive") is point  # cached: one object
    assert isinstance(point, flexlv.OperatingPoint) and point.thrust == p0
    # the loop's entry points are the point's
    np.testing.assert_array_equal(LOOP.analyse(p0, "adaptive").z, point.eigenvalues().z)
    f = np.array([1.0, 30.0, 200.0])
    np.testing.assert_array_equal(LOOP.frequency_response(p0, f, "adaptive"), point.frequency_response(f))
    assert np.array_equal(LOOP.open_loop(p0, "adaptive").A, point.open_loop().A)
    # the adaptive notch is analysed where it converges: at the dominant bending frequency
    assert point.notch_frequency == pytest.approx(min(LOOP.bending_frequency(p0), 0.45 * LOOP.fs))
    assert point.notch_start == pytest.approx(LOOP.filters.notch.start_factor * point.notch_frequency)
    r = LOOP.simulate(p0, t_end=0.2, notch="adaptive")
    assert r.notch_frequency[0] == pytest.approx(point.notch_start)


def test_the_margin_sweep_in_the_core_equals_each_operating_point():
    """``margins`` builds the elastic models in the core in one call; each point built from
    Python gives the same margins, bit for bit."""
    p0s = np.array([0.1, 0.5, 0.9]) * PCR
    for notch in (None, "fixed", "adaptive"):
        sweep = LOOP.margins(p0s, notch)
        for i, p in enumerate(p0s):
            one = LOOP.at(p, notch).margins()
            for name in ("phase_margin_deg", "gain_margin_db", "lower_gain_margin_db", "spectral_radius"):
                assert getattr(sweep, name)[i] == getattr(one, name)[0], (notch, name)
            np.testing.assert_array_equal(sweep.mode_margin[i], one.mode_margin[0])
            if notch is None:
                assert math.isnan(sweep.notch_frequency[i])
            else:
                assert sweep.notch_frequency[i] == LOOP.at(p, notch).notch_frequency


def test_a_user_elastic_model_takes_the_same_sweep():
    em = LOOP.elastic_model
    user = flexlv.PitchLoop(elastic=em, rigid=LOOP.rigid, sensor=flexlv.Imu(LOOP.x_imu))
    p0s = np.array([0.2, 0.7]) * PCR
    a, b = LOOP.margins(p0s, "fixed"), user.margins(p0s, "fixed")
    np.testing.assert_array_equal(a.phase_margin_deg, b.phase_margin_deg)
    np.testing.assert_array_equal(a.mode_margin, b.mode_margin)


def test_the_continuous_plant_is_what_the_loop_samples():
    """python-control's zero-order-hold discretisation of ``plant()`` is the plant block of the
    discrete open loop (an independent c2d)."""
    p0 = 0.5 * PCR
    point = LOOP.at(p0)
    g = point.plant()
    assert g.ninputs == 1 and g.noutputs == 2
    assert g.input_labels == ["actuator_command"] and g.output_labels == ["attitude", "rate"]
    gd = control.c2d(g, 1.0 / LOOP.fs, "zoh")
    ol = point.open_loop()
    n = g.nstates
    np.testing.assert_allclose(ol.A[:n, :n], gd.A, atol=1e-10 * np.max(np.abs(gd.A)))
    # the actuator pole and the airframe
    assert np.min(np.abs(g.poles() + 1.0 / LOOP.tau)) < 1e-9 / LOOP.tau
    af = point.airframe
    assert af.layout == "rigid_elastic" and af.n_states == 3 + 2 * LOOP.n_modes
    assert len(af.modes) == LOOP.n_modes


def test_any_airframe_plugs_in():
    """A general airframe with the paper's matrices gives the paper's closed loop."""
    point = LOOP.at(0.4 * PCR)
    af = point.airframe
    general = flexlv._core.Airframe(
        af.a,
        list(af.b),
        list(af.c_attitude),
        list(af.c_rate),
        c_theta=list(af.c_theta),
        c_slope=list(af.c_slope),
        c_deflection=list(af.c_deflection),
        modes=af.modes,
    )
    assert general.layout == "general"
    a = flexlv._core.loop_analyse(point.config, af, None)
    b = flexlv._core.loop_analyse(point.config, general, None)
    np.testing.assert_array_equal(a.matrix, b.matrix)
    with pytest.raises(ValueError, match="a"):
        flexlv._core.Airframe(af.a[:, :-1], list(af.b), list(af.c_attitude), list(af.c_rate))


def test_second_order_actuator():
    act = flexlv.SecondOrderActuator(frequency=30.0, damping=0.7)
    loop = flexlv.PitchLoop(actuator=act)
    assert loop.tau is None and "second order" in repr(loop)
    # open loop (no gains): the closed-loop eigenvalues contain the actuator's discrete poles
    free = flexlv.PitchLoop(actuator=act, controller=flexlv.PDController(kp=0.0, kd=0.0))
    z = free.at(0.0, elastic=False).eigenvalues().z
    w = 2 * np.pi * 30.0
    s = -0.7 * w + 1j * w * math.sqrt(1 - 0.7**2)
    assert np.min(np.abs(z - np.exp(s / free.fs))) < 1e-9
    # the loop with it is stable where the first-order loop is, and runs
    assert loop.at(0.3 * PCR).eigenvalues().stable
    r = loop.simulate(0.3 * PCR, t_end=0.5, notch=None)
    assert not r.diverged
    assert np.max(np.abs(np.diff(r.delta))) * loop.fs <= 1.02 * act.rate_limit
    # its settings round-trip
    again = flexlv.PitchLoop.from_settings(loop.vehicle, **loop.settings())
    assert again.actuator == act and again.kp == loop.kp


def test_settings_round_trip_and_named_errors():
    again = flexlv.PitchLoop.from_settings(LOOP.vehicle, **LOOP.settings())
    for name in flexlv.control.loop.SETTINGS:
        a, b = getattr(LOOP, name), getattr(again, name)
        assert np.array_equal(a, b), name
    with pytest.raises(TypeError, match="kpp"):
        flexlv.PitchLoop.from_settings(LOOP.vehicle, kpp=1.0)


def test_the_paper_loop_is_the_default_preset():
    d = flexlv._core.loop_defaults()
    assert LOOP.fs == d.fs and LOOP.bandwidth == d.bandwidth
    est = LOOP.filters.notch.estimator
    assert (est.band_low, est.band_high, est.highpass) == (
        d.estimator_band_low,
        d.estimator_band_high,
        d.estimator_highpass_hz,
    )
    assert LOOP.x_imu == LOOP.vehicle.x_imu == 0.8
    assert "FROM_VEHICLE" in repr(flexlv.Imu()) and "FROM_VEHICLE" in repr(flexlv.BandwidthDesign())


def _launcher():
    """A 70 m two-segment launcher (bending near 1 Hz)."""
    return flexlv.Vehicle.two_segment(20.0, 50.0, 2.0e11, 2000.0, kr=5e10, ks=5e11, x_imu=10.0)


def test_defaults_follow_the_vehicle():
    v = _launcher()
    loop = flexlv.PitchLoop(v)
    f1 = loop.first_mode_hz
    assert f1 < 10.0  # a large launcher
    rules = flexlv._core.loop_vehicle_defaults(f1)
    assert loop.fs == rules.fs == max(1000.0, 10 * f1)
    assert loop.bandwidth == pytest.approx(min(5.0, 2 * np.pi * f1 / 30))
    assert loop.rolloff_hz == pytest.approx(min(50.0, f1))
    assert loop.notch_bandwidth == pytest.approx(min(8.0, 0.3 * f1))
    est = loop.filters.notch.estimator
    assert est.band_low == pytest.approx(min(20.0, f1 / 3)) and est.band_low < f1
    assert est.band_high == pytest.approx(min(400.0, 0.45 * loop.fs, 10 * f1)) and est.band_high > f1
    assert loop.x_imu == v.x_imu
    # every default can be set
    own = flexlv.PitchLoop(
        v,
        fs=500.0,
        controller=flexlv.BandwidthDesign(bandwidth=0.3),
        filters=flexlv.FilterChain(
            notch=flexlv.Notch(estimator=flexlv.Estimator(band_low=0.5, band_high=8.0))
        ),
    )
    assert own.fs == 500.0 and own.bandwidth == 0.3
    assert own.filters.notch.estimator.band_low == 0.5
    cfg = own.config("adaptive", 1.0)
    assert cfg.f_min == 0.5 and cfg.f_max == 8.0


def test_lift_off_is_a_flight_point():
    rigid = flexlv.RigidPitch.representative(speed=0.0, dynamic_pressure=0.0)
    assert rigid.a3 == rigid.a6 == rigid.b2 == 0.0 and not rigid.aerodynamically_unstable
    loop = flexlv.PitchLoop(rigid=rigid)
    assert loop.at(0.3 * PCR).eigenvalues().stable
    with pytest.raises(ValueError, match="dynamic_pressure"):
        flexlv.RigidPitch.representative(speed=0.0, dynamic_pressure=100.0)
    pts = flexlv.control.example_ascent_points(n_points=3)
    assert pts[0].speed > 0  # the example starts after lift-off; lift-off itself is accepted above


def test_margins_repr_says_what_it_counts():
    m = LOOP.margins(np.array([0.2, 0.5, 0.99, 1.1]) * PCR)
    r = repr(m)
    assert "4 thrusts" in r and f"stable at {int(np.sum(m.stable))} of 4 thrusts" in r
    assert isinstance(m, LoopMargins)


def test_plot_rejects_what_is_not_axes():
    import matplotlib.pyplot as plt

    point = LOOP.at(0.5 * PCR)
    m = point.margins()
    r = LOOP.simulate(0.5 * PCR, t_end=0.1, notch=None)
    asc = flexlv.control.ascent_margins(
        flexlv.control.example_ascent_points(n_points=2), vehicle=LOOP.vehicle
    )
    for plot in (m.plot, r.plot, asc.plot, point.bode, point.nichols, LOOP.linear_analysis([0.0]).plot):
        with pytest.raises(TypeError, match="ax must be"):
            plot(ax="x")
    _, ax = plt.subplots(2, 1)
    with pytest.raises(TypeError, match="ax must be 3"):
        m.plot(ax=ax)
    plt.close("all")


def test_the_readme_python_control_call_gives_flexlv_rigid_margins():
    """The exact call of the README and docs/checking.md."""
    loop = LOOP
    p0 = 0.5 * PCR
    L = loop.open_loop(p0, notch="fixed")
    w = np.geomspace(2 * np.pi * 1e-3, np.pi * loop.fs * (1 - 1e-9), 3000)  # rad/s, up to Nyquist
    gm, pm, _, w_pc, w_gc, _ = control.stability_margins(control.frd(L, w), returnall=True)
    m = loop.margins([p0], notch="fixed")
    got = pm[np.argmin(np.abs(np.asarray(w_gc) / (2 * np.pi) - m.crossover_hz[0]))]
    assert got == pytest.approx(m.phase_margin_deg[0], abs=0.05)
    assert 30.0 < m.phase_margin_deg[0] < 90.0


def test_pitch_loop_is_picklable():
    loop = pickle.loads(pickle.dumps(LOOP))
    assert loop.kp == LOOP.kp and loop.fs == LOOP.fs
    np.testing.assert_array_equal(
        loop.margins([0.4 * PCR]).phase_margin_deg, LOOP.margins([0.4 * PCR]).phase_margin_deg
    )
    parts = flexlv.PitchLoop(actuator=flexlv.SecondOrderActuator(40.0))
    again = pickle.loads(pickle.dumps(parts))
    assert again.actuator == parts.actuator
