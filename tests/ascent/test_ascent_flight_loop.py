"""The ascent's frozen times are the flight loop's own (docs/theory.md §12.4, §9.7): the margins
of a row are those of a PitchLoop built by hand from the same vehicle and parts, the engine's
inertial reaction (tail-wags-dog) is in the airframe of every time."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import flexlv
from flexlv.ascent import Ascent, vehicle_with_propellant
from flexlv.ascent_loop import LAUNCHER_CONTROLLER, LAUNCHER_FILTERS, example_launcher_ascent
from flexlv.control.parts import SecondOrderActuator
from flexlv.flight import Aerodynamics, SloshMode, example_launcher

ACTUATOR = SecondOrderActuator(8.0, 0.7, rate_limit=0.35, deflection_limit=0.12)


@pytest.fixture(scope="module")
def designed():
    return example_launcher_ascent(n_points=4, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS)


@pytest.fixture(scope="module")
def designed_margins(designed):
    return designed.margins("bending1")


def _by_hand(al, i: int) -> flexlv.PitchLoop:
    """The PitchLoop of row ``i`` from the ascent table's columns, the tanks' geometry and the
    launcher's parts (Eq. 12.1-12.3 written out here, not read from the ascent loop)."""
    asc = al.ascent
    st = asc.points()[i]
    tanks = {tk.name: tk for tk in asc.tanks}
    slosh, fixed = [], dict(st.propellant)
    for spec in al.slosh:
        tk, p = tanks[spec.tank], st.propellant[spec.tank]
        m = spec.mass_fraction * p
        if m <= 1e-3 * spec.mass_fraction * tk.capacity:
            continue  # an empty tank: no slosh mode
        surface = tk.x_end - (tk.x_end - tk.x_start) * p / tk.capacity
        slosh.append(SloshMode(surface - spec.hinge_offset, m, spec.length, spec.damping))
        fixed[spec.tank] = p - m
    vehicle = vehicle_with_propellant(
        asc.structure, asc.tanks, [fixed[tk.name] for tk in asc.tanks], asc.distribution
    )
    s_ref = math.pi * 3.7**2 / 4
    aero = None
    if st.dynamic_pressure > 0:
        aero = Aerodynamics(
            st.dynamic_pressure,
            st.speed,
            s_ref,
            st.cn_alpha,
            st.x_cp,
            st.drag / (st.dynamic_pressure * s_ref),
        )
    lv = example_launcher()
    return flexlv.PitchLoop(
        vehicle,
        controller=flexlv.BandwidthDesign(0.46, 0.72),
        actuator=ACTUATOR,
        filters=LAUNCHER_FILTERS,
        fs=al.fs,
        n_modes=al.n_modes,
        damping=al.damping,
        engine=lv.engine,
        slosh=slosh,
        aero=aero,
        sensors=list(lv.sensors),
        thrust=st.thrust,
    )


@pytest.mark.parametrize("i", [0, 2])  # lift-off (q̄ = 0) and max-q's neighbourhood
def test_a_row_is_the_margins_of_the_flight_loop_built_by_hand(designed, designed_margins, i):
    hand = _by_hand(designed, i)
    thrust = float(designed.ascent.thrust[i])
    nf = hand.airframe(thrust).modes[0][0]  # the notch on the first bending mode under the thrust
    want = hand.margins([thrust], "fixed", notch_frequency=nf)
    got = designed_margins.margins[i]
    assert designed_margins.kp[i] == pytest.approx(hand.kp, rel=1e-9)
    assert designed_margins.kd[i] == pytest.approx(hand.kd, rel=1e-9)
    assert designed_margins.notch_frequency[i] == pytest.approx(nf, rel=1e-9)
    for name in (
        "gain_margin_db",
        "lower_gain_margin_db",
        "phase_margin_deg",
        "crossover_hz",
        "mode_frequency_hz",
        "mode_margin",
        "peak_gain_db",
    ):
        np.testing.assert_allclose(getattr(got, name), getattr(want, name), rtol=1e-9, err_msg=name)
    assert bool(got.stable[0]) == bool(want.stable[0])
    # the modes assessed: the bending modes, then the slosh pendulums present at sqrt(a/ℓ)
    nb = designed.n_modes
    a = designed_margins.axial_acceleration[i]
    present = [s for s in hand.flight.slosh]
    np.testing.assert_allclose(
        got.mode_frequency_hz[0, nb:],
        [math.sqrt(a / s.length) / (2 * math.pi) for s in present],
        rtol=1e-12,
    )


def test_the_engine_reaction_is_accepted_and_matters(designed_margins):
    """The launcher's 9 t engine with its inertia is the ascent loop's engine, and its reaction
    changes the margins (the same ascent with a massless engine gives other numbers)."""
    lv = example_launcher()
    massless = example_launcher_ascent(
        n_points=4,
        controller=LAUNCHER_CONTROLLER,
        filters=LAUNCHER_FILTERS,
        engine=flexlv.Engine(lv.engine.x_gimbal),
    ).margins("bending1")
    assert designed_margins.margins[0].mode_margin.shape == massless.margins[0].mode_margin.shape
    diff = np.nanmax(np.abs(designed_margins.bending_margin - massless.bending_margin))
    assert diff > 0.05, diff  # dB or deg: the reaction acts on the bending modes
    # a first-order actuator cannot drive the reaction: refused, naming the actuator
    with pytest.raises(ValueError, match=r"actuator: a first-order actuator with an engine of mass 9000 kg"):
        example_launcher_ascent(n_points=3, actuator=flexlv.Actuator())


def _tail_wags_dog_zeros(al) -> list[tuple[float, float, float]]:
    """Per frozen time: the expected zero ω_z = sqrt(T l_g / (m_e l_e l_g + I_G)) [rad/s] with the
    thrust and centre of mass of that time, the nearest zero of the rigid attitude / actuator
    command transfer relative to it, and m_e/m."""
    e = al.engine
    out = []
    for fp in al.points():
        thrust = fp.state.thrust
        rigid = al.flight_loop(fp.time).at(thrust, elastic=False).plant()
        # the rigid flight plant's centre of mass (an independent build: the flight module's)
        x_cg = fp.plant(0, actuator=flexlv.SecondOrderActuator(8.0, 0.7)).flight.x_cg
        lg = e.x_gimbal - x_cg
        wz = math.sqrt(thrust * lg / (e.mass * e.cg_offset * lg + e.inertia_about_gimbal))
        zeros = control.zeros(control.ss(rigid.A, rigid.B, rigid.C[:1], rigid.D[:1]))
        out.append((wz, float(np.min(np.abs(zeros - 1j * wz)) / wz), e.mass / fp.vehicle.mass))
    return out


def test_tail_wags_dog_zero_at_every_frozen_time():
    """The attitude / engine-angle transfer of the rigid airframe of every frozen time has its
    zeros at ±j sqrt(T l_g / (m_e l_e l_g + I_G)) (Eq. 9.11), with the thrust and the centre of
    mass of that time: exactly in vacuum (the launcher's burn with q̄ = 0, no slosh), to the order
    of m_e/m on the real ascent with its aerodynamics and slosh."""
    real = example_launcher_ascent(n_points=4)
    src = real.ascent
    n = src.time.size
    vac = Ascent(
        src.structure,
        src.tanks,
        time=src.time,
        thrust=src.thrust,
        propellant=src.propellant,
        dynamic_pressure=np.zeros(n),
        speed=np.zeros(n),
        cn_alpha=src.cn_alpha,
        x_cp=src.x_cp,
        drag=np.zeros(n),
    )
    lv = example_launcher()
    vacuum = flexlv.ascent_loop.AscentLoop(
        vac, engine=lv.engine, reference_area=10.75, sensors=lv.sensors, actuator=ACTUATOR
    )
    got = _tail_wags_dog_zeros(vacuum)
    for wz, near, _ in got:
        assert near < 1e-9, (wz, near)
    # the zero moves with the thrust and the centre of mass along the burn
    assert np.ptp([g[0] for g in got]) > 0.05 * got[0][0]
    for wz, near, ratio in _tail_wags_dog_zeros(real):
        assert near < ratio, (wz, near, ratio)


def test_f1_rises_and_the_scheduled_flight_still_flies(designed, designed_margins):
    m = designed_margins
    assert np.all(np.diff(m.bending_frequency[:, 0]) > 0)
    assert np.all(m.stable)
    r = designed.simulate(m, segment=10.0, initial_attitude=math.radians(0.5))
    assert np.all(np.isfinite(r.theta)) and np.all(r.spectral_radius < 1.0)
    assert np.degrees(np.max(np.abs(r.theta[r.time > 60.0]))) < 0.05
