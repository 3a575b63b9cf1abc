"""The pitch loop with the flight parts (docs/theory.md §9.7): the default loop on the 70 m
launcher at lift-off, its adaptive notch, and independent checks of the loop's plant and open
loop against python-control and the flight module's own plant."""

import math

import control
import numpy as np
import pytest

import flexlv
from flexlv.control.flight_loop import sensor_station
from flexlv.control.parts import SecondOrderActuator
from flexlv.flight import Sensor


@pytest.fixture(scope="module")
def loop(launcher_loop):
    # the default loop: only the launcher's parts and its actuator are given
    return launcher_loop()


def test_default_loop_is_stable_at_lift_off(launcher, loop):
    for notch in (None, "fixed", "adaptive"):
        e = loop.analyse(launcher.thrust, notch)
        assert e.stable, notch
    # the defaults follow the launcher's first bending mode (1.05 Hz), not the paper's 65 Hz
    assert loop.rolloff_hz == pytest.approx(loop.first_mode_hz)
    assert loop.notch_bandwidth == pytest.approx(0.3 * loop.first_mode_hz)
    assert loop.filters.notch.estimator.band_low == pytest.approx(loop.first_mode_hz / 3)
    # the rigid pitch at lift-off is the thrust moment T·l_g/I (theory Eq. 9.24)
    p = launcher.plant(max_q=False).flight
    assert loop.rigid.b1 == pytest.approx(launcher.thrust * (68.3 - p.x_cg) / p.inertia, rel=1e-12)
    assert loop.rigid.a == (0.0, 0.0, 0.0, 0.0, 1.0, 0.0)


def test_adaptive_notch_locks_onto_a_bending_mode(launcher, loop):
    run = loop.simulate(launcher.thrust, 40.0, "adaptive")
    assert run.diverged_at is None
    assert np.all(np.isfinite(run.theta_t))
    # the run follows the 0.2° step and settles
    tail = run.theta_t[-4000:]
    assert abs(np.mean(tail) - math.radians(0.2)) < 0.2 * math.radians(0.2)
    # the estimate at the end of the run within 3 % of a bending frequency of the operating point
    modes = np.array([f for f, _ in loop.airframe(launcher.thrust).modes])
    f_end = float(np.median(run.notch_frequency[-2000:]))
    assert np.min(np.abs(modes - f_end) / modes) < 0.03, (f_end, modes[:4])
    # it started away from it (start_factor above the first mode)
    assert abs(run.notch_frequency[0] - f_end) > 0.1 * f_end


def test_plant_is_the_flight_plant_and_shows_the_tail_wags_dog_zero(launcher, loop):
    # the loop's plant at lift-off against the flight module's state space with the same actuator
    mine = loop.at(launcher.thrust).plant()
    ref = launcher.plant(max_q=False)
    w = 2 * np.pi * np.array([0.05, 0.4, 1.7, 3.9, 12.0])
    got = np.array([mine(1j * x)[:, 0] for x in w])
    want = np.array([ref(1j * x)[:, 0] for x in w])
    np.testing.assert_allclose(got, want, rtol=1e-7)
    # rigid vehicle, massive engine, ideal-enough actuator: the zeros of attitude/δ at
    # ±j sqrt(T l_g / (m_e l_e l_g + I_G)) (theory Eq. 9.11)
    rigid = loop.at(launcher.thrust, elastic=False).plant()
    e = launcher.engine
    fp = ref.flight
    lg = e.x_gimbal - fp.x_cg
    wz = math.sqrt(launcher.thrust * lg / (e.mass * e.cg_offset * lg + e.inertia_about_gimbal))
    zeros = control.zeros(control.ss(rigid.A, rigid.B, rigid.C[:1], rigid.D[:1]))
    near = np.min(np.abs(zeros - 1j * wz)) / wz
    assert near < 0.02, (wz, zeros)


def test_open_loop_is_the_series_of_plant_filters_and_controller(launcher, loop):
    # oracle: python-control's sampled plant (c2d zoh) in series with the roll-off and notch
    # biquads (scipy's bilinear forms) and the PD law, broken at the actuator command
    pt = loop.at(launcher.thrust, "fixed")
    fs = loop.fs
    T = 1 / fs
    plant = control.c2d(pt.plant(), T, "zoh")
    f = np.array([0.02, 0.3, 0.9, 1.04, 1.1, 2.5, 6.0])
    z = np.exp(2j * np.pi * f * T)
    from scipy import signal

    fr = loop.rolloff_hz
    wr = 2 * fs * np.tan(np.pi * fr / fs)  # pre-warped corner
    zr = loop.rolloff_damping
    br, ar = signal.bilinear([wr**2], [1, 2 * zr * wr, wr**2], fs)
    f0, bw = pt.notch_frequency, loop.notch_bandwidth
    bn, an = signal.iirnotch(f0, f0 / bw, fs)
    filt = np.polyval(br, z) / np.polyval(ar, z) * np.polyval(bn, z) / np.polyval(an, z)
    g = np.array([plant(zi)[:, 0] for zi in z])  # attitude, rate
    law = loop.kp * g[:, 0] + loop.kd * g[:, 1]
    # the open loop's output is minus the controller's command (negative unit feedback)
    want = -law * filt * z ** (-loop.delay_samples)
    np.testing.assert_allclose(pt.frequency_response(f), want, rtol=1e-6)
    ol = pt.open_loop()
    cl = control.feedback(ol)
    assert np.max(np.abs(cl.poles())) < 1.0


def test_sensor_station_rule_and_required_thrust(launcher):
    v = launcher.vehicle
    assert sensor_station(v) == 8.5  # the launcher's own x_imu
    bare = flexlv.Vehicle(list(v.segments), list(v.joints), list(v.point_masses))
    assert not bare.x_imu_given
    assert sensor_station(bare) == pytest.approx(8.0 + 0.7)  # aft of the 8 m fairing
    lp = flexlv.PitchLoop(
        bare, engine=launcher.engine, actuator=SecondOrderActuator(8.0, 0.7), thrust=launcher.thrust
    )
    assert lp.x_imu == pytest.approx(8.7)
    with pytest.raises(ValueError, match="thrust"):
        flexlv.PitchLoop(bare, engine=launcher.engine, actuator=SecondOrderActuator(8.0, 0.7))
    with pytest.raises(ValueError, match="second-order"):
        flexlv.PitchLoop(bare, engine=launcher.engine, thrust=launcher.thrust).analyse(launcher.thrust)
    with pytest.raises(ValueError, match="rate"):
        flexlv.PitchLoop(
            bare,
            engine=launcher.engine,
            sensors=[Sensor("attitude", 8.7)],
            actuator=SecondOrderActuator(8.0, 0.7),
            thrust=launcher.thrust,
        )
    with pytest.raises(TypeError, match="slosh"):
        flexlv.PitchLoop(bare, slosh=[1.0], thrust=launcher.thrust)


def test_margins_with_the_flight_plant(launcher, loop):
    m = loop.margins([0.8 * launcher.thrust, launcher.thrust], "fixed")
    assert len(m.p0) == 2
    one = loop.at(launcher.thrust, "fixed").margins()
    assert one.phase_margin_deg[0] == pytest.approx(m.phase_margin_deg[1], rel=1e-9)
    assert bool(m.stable[1])
    # the modes assessed are the launcher's bending modes under the thrust
    modes = [f for f, _ in loop.airframe(launcher.thrust).modes]
    np.testing.assert_allclose(m.mode_frequency_hz[1][: len(modes)], modes, rtol=1e-9)
