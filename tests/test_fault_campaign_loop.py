"""Fault campaign of the pitch loop: PitchLoop, its methods, RigidPitch and MarginCriteria with
hostile values, one parameter at a time (see tests/fault_campaign.py). Margins carry documented
infinities (no crossover: an infinite gain margin, as python-control) and NaN only where a
quantity does not exist (no rigid gain crossover; a mode aliased into the rigid band)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import flexlv
from fault_campaign import assert_finite, bad_arrays, bad_counts, bad_values, call
from flexlv.control.loop import SETTINGS

VEHICLE = flexlv.Vehicle.paper_example()
LOOP = flexlv.PitchLoop(VEHICLE)
S = VEHICLE.force_scale
P0 = 90.0 * S

#: Every real-valued setting of the loop (the counts apart), and the bandwidth design's two.
LOOP_PARAMS = [n for n in SETTINGS if n not in ("n_modes", "delay_samples")] + [
    "bandwidth",
    "bandwidth_damping",
]


def _response_sane(r) -> None:
    """Every signal finite; the actuator limits may be inf (no limit, documented)."""
    for name in ("time", "delta", "delta_cmd", "theta", "theta_b", "theta_t", "rate_t", "deflection"):
        assert np.all(np.isfinite(getattr(r, name))), name
    for name in ("notch_frequency", "residual"):
        a = getattr(r, name)
        assert a is None or np.all(np.isfinite(a)), name
    assert math.isfinite(r.p0) and math.isfinite(r.fs)
    assert r.rate_limit > 0 and r.deflection_limit > 0
    assert r.diverged_at is None or math.isfinite(r.diverged_at)


def _short_run(**kw):
    """A loop built from the settings ``kw`` (mapped onto its parts) and one short run with the
    adaptive notch."""
    loop = flexlv.PitchLoop.from_settings(VEHICLE, **kw)
    return loop.simulate(P0, t_end=0.05, notch="adaptive")


@pytest.mark.parametrize("name", LOOP_PARAMS)
@given(v=bad_values())
def test_pitch_loop(name, v):
    call("PitchLoop", _short_run, name, {}, v, check=_response_sane)


@pytest.mark.parametrize("name", ["n_modes", "delay_samples"])
@given(v=bad_counts())
def test_pitch_loop_counts(name, v):
    call("PitchLoop", lambda **kw: flexlv.PitchLoop.from_settings(VEHICLE, **kw).rigid, name, {}, v)


@given(v=st.one_of(bad_values(), bad_arrays()))
def test_pitch_loop_rigid_and_elastic(v):
    call("PitchLoop", lambda **kw: flexlv.PitchLoop(VEHICLE, **kw), "rigid", {}, v)
    call("PitchLoop", lambda **kw: flexlv.PitchLoop(VEHICLE, **kw), "elastic", {}, v)


SIM = dict(p0=P0, t_end=0.05, notch="adaptive")


@pytest.mark.parametrize("name", ["p0", "t_end", "notch", "notch_f0", "reference", "elastic"])
@given(v=bad_values())
def test_simulate(name, v):
    call("PitchLoop.simulate", LOOP.simulate, name, SIM, v, check=_response_sane)


@given(v=bad_arrays())
def test_simulate_reference_arrays(v):
    call("PitchLoop.simulate", LOOP.simulate, "reference", SIM, v, check=_response_sane)


@given(v=st.one_of(bad_values(), bad_arrays()))
def test_simulate_initial(v):
    sim = {**SIM, "notch": None}
    call("PitchLoop.simulate", LOOP.simulate, "initial", sim, (v, 0.0, 0.0, 0.0), check=_response_sane)
    call("PitchLoop.simulate", LOOP.simulate, "initial", sim, v, check=_response_sane)


def test_diverged_runs_are_finite_and_reported():
    for notch in (None, "fixed", "adaptive"):
        r = LOOP.simulate(120.0 * S, t_end=3.0, notch=notch)
        assert r.diverged and r.diverged_at <= 3.0
        _response_sane(r)


def test_huge_t_end_names_the_sample_bound():
    with pytest.raises(ValueError, match=r"t_end.*2e6 samples"):
        LOOP.simulate(P0, t_end=1e5)


@pytest.mark.parametrize("name", ["p0", "notch", "notch_frequency"])
@given(v=bad_values())
def test_analyse(name, v):
    call("PitchLoop.analyse", LOOP.analyse, name, dict(p0=P0, notch="fixed"), v)


def _margins_sane(m) -> None:
    assert np.all(np.isfinite(m.p0)) and np.all(np.isfinite(m.spectral_radius))
    assert not np.any(np.isnan(m.gain_margin_db)) and not np.any(np.isnan(m.lower_gain_margin_db))
    assert np.all(np.isnan(m.phase_margin_deg) == np.isnan(m.crossover_hz))
    assert np.all(np.isfinite(m.rigid_band_hz)) and np.all(np.isfinite(m.mode_frequency_hz))
    assessed = (m.mode_frequency_hz > 0) & (m.mode_alias_hz > m.rigid_band_hz[:, None])
    for name in ("peak_gain_db", "peak_phase_deg", "peak_frequency_hz", "mode_margin"):
        a = getattr(m, name)
        assert np.all(np.isfinite(a[assessed])), name
    for name in ("mode_gain_margin_db", "mode_phase_margin_deg"):
        assert not np.any(np.isnan(getattr(m, name)[assessed])), name


@pytest.mark.parametrize("name", ["p0s", "notch", "notch_frequency", "criteria"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_margins(name, v):
    call("PitchLoop.margins", LOOP.margins, name, dict(p0s=[P0]), v, check=_margins_sane)


@pytest.mark.parametrize("name", ["p0s", "notch", "min_frequency"])
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_linear_analysis(name, v):
    call("PitchLoop.linear_analysis", LOOP.linear_analysis, name, dict(p0s=[P0]), v)


def test_linear_analysis_far_above_the_critical_force_is_unstable():
    """Far above P0cr the bending poles are real (divergent): still counted as unstable."""
    la = LOOP.linear_analysis(np.array([200.0, 1000.0, 5000.0]) * S)
    assert not np.any(la.stable)
    assert np.all(la.growth_rate > 0)
    for v in (math.nan, math.inf):
        with pytest.raises(ValueError, match="min_frequency"):
            LOOP.linear_analysis([P0], min_frequency=v)


def _open_loop_sane(sys) -> None:
    for a in (sys.A, sys.B, sys.C, sys.D):
        assert np.all(np.isfinite(a))


@pytest.mark.parametrize("name", ["p0", "notch", "notch_frequency"])
@given(v=bad_values())
def test_open_loop(name, v):
    call("PitchLoop.open_loop", LOOP.open_loop, name, dict(p0=P0, notch="fixed"), v, check=_open_loop_sane)


@given(v=st.one_of(bad_values(), bad_arrays()))
def test_frequency_response(v):
    call("PitchLoop.frequency_response", LOOP.frequency_response, "frequencies", dict(p0=P0), v)
    call("PitchLoop.frequency_response", LOOP.frequency_response, "p0", dict(frequencies=[1.0]), v)


@given(v=bad_values())
def test_critical_thrust(v):
    # a searched limit below the critical thrust gives the outcome "none": inf, documented
    call(
        "PitchLoop.critical_thrust",
        LOOP.critical_thrust,
        "p0_max",
        {},
        v,
        check=lambda r: assert_finite(r, allow_inf=lambda x: x == math.inf),
    )


def test_huge_gain_blames_the_parameter_the_caller_passed():
    """A huge gain is the caller's kp: beyond the core's bound it is named; inside it, the run
    (diverging) is reported with finite outputs, not blamed on a derived notch frequency."""
    with pytest.raises(ValueError, match="kp"):
        flexlv.PDController(kp=1e7, kd=1.0)
    r = flexlv.PitchLoop(VEHICLE, controller=flexlv.PDController(kp=1e6, kd=LOOP.kd)).simulate(
        P0, t_end=0.5, notch="adaptive"
    )
    _response_sane(r)


def test_string_rolloff_is_rejected_not_replaced():
    with pytest.raises(TypeError, match="rolloff_hz"):
        flexlv.Rolloff(frequency="default")
    assert flexlv.PitchLoop(VEHICLE, filters=flexlv.FilterChain(rolloff=None)).rolloff_hz is None


RIGID = dict(a1=-0.0177, a2=-0.318, a3=-0.0177, a4=-0.02, a5=1.0, a6=0.318, b1=2.0, b2=-0.0222)


@pytest.mark.parametrize("name", list(RIGID))
@given(v=bad_values())
def test_rigid_pitch(name, v):
    call("RigidPitch", flexlv.RigidPitch, name, RIGID, v)


FLIGHT = [
    "mass_per_length",
    "length",
    "speed",
    "dynamic_pressure",
    "reference_area",
    "cn_alpha",
    "cp_ahead_of_cg",
    "pitch_damping",
    "control_force_per_rad",
    "control_arm",
]


@pytest.mark.parametrize("name", FLIGHT)
@given(v=bad_values())
def test_rigid_pitch_representative(name, v):
    call("RigidPitch.representative", flexlv.RigidPitch.representative, name, {}, v)


@pytest.mark.parametrize(
    "name",
    ["rigid_gain_db", "rigid_phase_deg", "bending_gain_db", "bending_phase_deg", "rigid_band_fraction"],
)
@given(v=bad_values())
def test_margin_criteria(name, v):
    def make(**kw):
        c = flexlv.MarginCriteria(**kw)
        return [
            c.rigid_gain_db,
            c.rigid_phase_deg,
            c.bending_gain_db,
            c.bending_phase_deg,
            c.rigid_band_fraction,
        ]

    call("MarginCriteria", make, name, {}, v)


@given(v=bad_counts())
def test_example_ascent(v):
    from flexlv.control.ascent import example_ascent_points

    call(
        "example_ascent_points",
        lambda **kw: [p.thrust for p in example_ascent_points(VEHICLE, **kw)],
        "n_points",
        {},
        v,
    )
