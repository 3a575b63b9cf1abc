"""The adaptive cascade in the closed loop of the 70 m launcher (docs/theory.md Eq. 6.27): started
20 % away from two bending modes, its two sections lock onto two different modes of the model."""

from __future__ import annotations

import math

import numpy as np
import pytest

import flexlv


@pytest.fixture(scope="module")
def modes(launcher, launcher_loop):
    af = launcher_loop().airframe(launcher.thrust)
    return np.array([f for f, _ in af.modes])


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_two_sections_lock_onto_two_different_bending_modes(launcher, launcher_loop, modes, seed):
    # the model's first two bending modes at lift-off (≈ 1.05 and 2.8 Hz)
    assert modes[0] == pytest.approx(1.04, rel=0.03) and modes[1] == pytest.approx(2.79, rel=0.03)
    f0 = (1.2 * modes[0], 0.8 * modes[1])
    cascade = flexlv.AdaptiveCascade(f0=f0, min_separation=1.0)
    loop = launcher_loop(filters=flexlv.FilterChain(adaptive=cascade))
    # a 0.2° step with a small dither on the reference (the loop's own excitation of its modes)
    t_end = 60.0
    n = int(t_end * loop.fs)
    rng = np.random.default_rng(seed)
    ref = math.radians(0.2) + math.radians(0.05) * rng.standard_normal(n)
    run = loop.simulate(launcher.thrust, t_end, "adaptive", reference=ref)
    assert run.diverged_at is None
    f = run.notch_frequencies
    assert f.shape == (n, 2) and run.frequency is f
    assert np.array_equal(f[:, 0], run.notch_frequency)
    # the first at its guess, the second placed by the separation rule (Eq. 6.4.6) at least
    # min_separation above it
    assert f[0, 0] == pytest.approx(f0[0], rel=1e-6)
    assert f[0, 1] - f[0, 0] >= 1.0 - 1e-9
    end = np.median(f[-5000:], axis=0)
    nearest = [int(np.argmin(np.abs(modes - fe) / modes)) for fe in end]
    err = [abs(fe - modes[k]) / modes[k] for fe, k in zip(end, nearest)]
    assert max(err) < 0.03, (end, modes[:4])
    assert nearest[0] != nearest[1], (end, modes[:4])
    # each section moved more than its guess's error would allow by chance
    assert np.all(np.abs(end - f0) > 0.1 * end)


def test_the_cascade_is_analysed_at_its_initial_centres(launcher, launcher_loop, modes):
    f0 = (1.2 * modes[0], 0.8 * modes[1])
    loop = launcher_loop(filters=flexlv.FilterChain(adaptive=flexlv.AdaptiveCascade(f0=f0)))
    single = launcher_loop()
    pt = loop.at(launcher.thrust, "adaptive")
    assert pt.notch_frequency == pytest.approx(f0[0])
    # both sections in the open loop, on both channels: two more filter states per channel than
    # the loop with one fixed notch, and its poles are the analysed loop's
    ol = pt.open_loop()
    n1 = sum("filter_theta" in s for s in single.at(launcher.thrust, "fixed").open_loop().state_labels)
    assert sum("filter_theta" in s for s in ol.state_labels) == n1 + 2
    assert sum("filter_rate" in s for s in ol.state_labels) == n1 + 2
    # the open loop equals the loop with the two sections as fixed notches at the centres
    fixed = launcher_loop(
        filters=flexlv.FilterChain(
            notches=(flexlv.FixedNotch(f0[1], loop.notch_bandwidth),), notch=flexlv.Notch(f0=f0[0])
        ),
    )
    f = np.array([0.5, 1.0, 1.3, 2.3, 2.8, 5.0])
    assert np.allclose(
        pt.frequency_response(f), fixed.frequency_response(launcher.thrust, f, "fixed", f0[0]), rtol=1e-9
    )
    with pytest.raises(ValueError, match="notch_f0"):
        loop.simulate(launcher.thrust, 1.0, "adaptive", notch_f0=2.0)
