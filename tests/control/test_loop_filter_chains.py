"""Filter chains per channel on the paper's loop (docs/theory.md §6.8, Eq. 6.26-6.28): several
fixed notches multiply the open loop by their scipy transfer functions, a notch on the rate
channel changes only the rate path, and the per-channel form of the paper's own chain is the
paper's loop sample for sample."""

from __future__ import annotations

import control
import numpy as np
import pytest
from scipy import signal

import flexlv
from flexlv.control.parts import MAX_ADAPTIVE_SECTIONS, MAX_FIXED_NOTCHES

P0 = 0.0


@pytest.fixture(scope="module")
def base():
    return flexlv.PitchLoop()


def _notch_response(f0, bw, fs, f):
    b, a = signal.iirnotch(f0, f0 / bw, fs=fs)
    return signal.freqz(b, a, worN=f, fs=fs)[1]


FREQS = np.array([3.0, 20.0, 47.0, 65.0, 72.0, 110.0, 149.0, 151.0, 230.0, 400.0])


@pytest.mark.parametrize("notch", [None, "fixed"])
def test_fixed_notches_multiply_the_open_loop(base, notch):
    extra = (flexlv.FixedNotch(150.0, 10.0), flexlv.FixedNotch(230.0, 6.0), flexlv.FixedNotch(72.0))
    lp = flexlv.PitchLoop(filters=flexlv.FilterChain(notches=extra))
    # the width of a FixedNotch follows the vehicle like the loop's notch (Eq. 6.24)
    assert lp.channel_filters.attitude.notches[2].bandwidth == pytest.approx(base.notch_bandwidth)
    f0 = None if notch is None else 66.0
    L0 = base.frequency_response(P0, FREQS, notch, f0)
    L = lp.frequency_response(P0, FREQS, notch, f0)
    # the oracle: scipy's iirnotch of every extra notch, in series with the loop without them
    H = np.ones_like(FREQS, dtype=complex)
    for n in lp.channel_filters.attitude.notches:
        H *= _notch_response(n.f0, n.bandwidth, base.fs, FREQS)
    assert np.allclose(L, L0 * H, rtol=1e-8, atol=1e-14)
    # the notches act: at 150 Hz the loop gain drops by the notch's depth
    assert abs(L[FREQS == 151.0][0]) < 0.5 * abs(L0[FREQS == 151.0][0])
    # the state space has the extra sections on both channels and closes into the analysed loop
    ol = lp.at(P0, notch, notch_frequency=f0).open_loop()
    names = ol.state_labels
    n_extra = 2 * len(extra)
    n_base = sum(
        1 for s in base.at(P0, notch, notch_frequency=f0).open_loop().state_labels if "filter_theta" in s
    )
    assert sum(1 for s in names if "filter_theta" in s) == n_base + n_extra
    assert sum(1 for s in names if "filter_rate" in s) == n_base + n_extra
    z = np.sort_complex(np.asarray(lp.analyse(P0, notch, f0).z))
    poles = np.linalg.eigvals(control.feedback(ol).A)
    for zi in z:
        assert np.min(np.abs(poles - zi)) < 1e-7


def _paths(lp, filters, f):
    """The attitude and the rate path of the open loop (Eq. 6.28: L is linear in kp and kd)."""
    out = []
    for kp, kd in ((lp.kp, 0.0), (0.0, lp.kd)):
        one = flexlv.PitchLoop(
            controller=flexlv.PDController(kp, kd, lp.ki, lp.delay_samples),
            filters=filters,
        )
        out.append(one.frequency_response(P0, f, None))
    return out


def test_a_notch_on_the_rate_channel_changes_only_the_rate_path(base):
    rate_only = flexlv.ChannelFilters(
        attitude=flexlv.FilterChain(),
        rate=flexlv.FilterChain(notches=(flexlv.FixedNotch(110.0, 12.0),)),
    )
    lp = flexlv.PitchLoop(filters=rate_only)
    att0, rate0 = _paths(base, flexlv.FilterChain(), FREQS)
    att, rate = _paths(lp, rate_only, FREQS)
    # the two paths add up to the loop
    assert np.allclose(att + rate, lp.frequency_response(P0, FREQS, None), rtol=1e-9)
    # the attitude path is the paper's, the rate path the paper's times the notch (scipy)
    assert np.allclose(att, att0, rtol=1e-10, atol=0.0)
    H = _notch_response(110.0, 12.0, base.fs, FREQS)
    assert np.allclose(rate, rate0 * H, rtol=1e-8, atol=1e-14)
    assert abs(rate[FREQS == 110.0][0]) < 1e-6 * abs(rate0[FREQS == 110.0][0])
    # the state space: two more filter states on the rate channel only
    names = lp.at(P0).open_loop().state_labels
    names0 = base.at(P0).open_loop().state_labels
    assert sum("filter_rate" in s for s in names) == sum("filter_rate" in s for s in names0) + 2
    assert sum("filter_theta" in s for s in names) == sum("filter_theta" in s for s in names0)


def test_the_paper_chain_per_channel_is_the_paper_loop(base):
    same = flexlv.PitchLoop(filters=flexlv.ChannelFilters(flexlv.FilterChain(), flexlv.FilterChain()))
    a = base.simulate(P0, 0.5, "adaptive")
    b = same.simulate(P0, 0.5, "adaptive")
    for name in ("theta_t", "delta", "notch_frequency", "residual"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.notch_frequencies.shape == (a.time.size, 1)
    assert np.array_equal(a.notch_frequencies[:, 0], a.notch_frequency)
    za, zb = base.analyse(P0, "adaptive").z, same.analyse(P0, "adaptive").z
    assert np.array_equal(np.sort_complex(za), np.sort_complex(zb))


def test_the_notch_on_one_channel_only():
    # the loop's notch only on the attitude channel: the rate path keeps the roll-off alone
    lp = flexlv.PitchLoop(
        filters=flexlv.ChannelFilters(attitude=flexlv.FilterChain(), rate=flexlv.FilterChain(notch=None))
    )
    base = flexlv.PitchLoop()
    f = np.array([40.0, 66.0, 90.0])
    both = base.frequency_response(P0, f, "fixed", 66.0)
    one = lp.frequency_response(P0, f, "fixed", 66.0)
    plain = base.frequency_response(P0, f, None)
    assert not np.allclose(one, both) and not np.allclose(one, plain)
    run = lp.simulate(P0, 0.3, "adaptive")
    assert run.diverged_at is None and np.all(np.isfinite(run.notch_frequency))


def test_filter_parts_are_validated():
    with pytest.raises(ValueError, match="FixedNotch.f0"):
        flexlv.FixedNotch(-1.0)
    with pytest.raises(TypeError, match="FixedNotch.f0"):
        flexlv.FixedNotch("70")
    with pytest.raises(ValueError, match="FixedNotch.bandwidth"):
        flexlv.FixedNotch(70.0, 0.0)
    with pytest.raises(TypeError, match=r"FilterChain.notches\[0\]"):
        flexlv.FilterChain(notches=(70.0,))
    with pytest.raises(TypeError, match="FilterChain.notches"):
        flexlv.FilterChain(notches=flexlv.FixedNotch(70.0))
    with pytest.raises(ValueError, match="at most 8"):
        flexlv.FilterChain(notches=[flexlv.FixedNotch(10.0 + i) for i in range(MAX_FIXED_NOTCHES + 1)])
    with pytest.raises(ValueError, match="AdaptiveCascade.f0"):
        flexlv.AdaptiveCascade(f0=())
    with pytest.raises(ValueError, match="1 to 4"):
        flexlv.AdaptiveCascade(f0=[10.0 * (i + 1) for i in range(MAX_ADAPTIVE_SECTIONS + 1)])
    with pytest.raises(TypeError, match="AdaptiveCascade.f0"):
        flexlv.AdaptiveCascade(f0=3.0)
    with pytest.raises(ValueError, match=r"AdaptiveCascade.f0\[1\]"):
        flexlv.AdaptiveCascade(f0=(3.0, float("nan")))
    with pytest.raises(ValueError, match="AdaptiveCascade.min_separation"):
        flexlv.AdaptiveCascade(f0=(3.0,), min_separation=-1.0)
    with pytest.raises(ValueError, match="AdaptiveCascade.forgetting"):
        flexlv.AdaptiveCascade(f0=(3.0,), forgetting=1.0)
    with pytest.raises(TypeError, match="ChannelFilters.rate"):
        flexlv.ChannelFilters(rate=flexlv.FixedNotch(3.0))
    with pytest.raises(ValueError, match="share the loop's notch"):
        flexlv.ChannelFilters(rate=flexlv.FilterChain(notch=flexlv.Notch(bandwidth=3.0)))
    with pytest.raises(ValueError, match="FilterChain.adaptive"):
        flexlv.FilterChain(notch=None, adaptive=flexlv.AdaptiveCascade(f0=(3.0,)))
    with pytest.raises(TypeError, match="filters"):
        flexlv.PitchLoop(filters={"notches": []})
    # the core's range of a notch, at the loop's rate
    with pytest.raises(ValueError, match="f0"):
        flexlv.PitchLoop(filters=flexlv.FilterChain(notches=(flexlv.FixedNotch(600.0),)))


def test_the_dispersions_refuse_chains_they_do_not_carry():
    from flexlv.dispersions.run import loop_spec

    assert loop_spec(flexlv.PitchLoop())["loop"]["notch_bandwidth"] > 0
    lp = flexlv.PitchLoop(filters=flexlv.FilterChain(notches=(flexlv.FixedNotch(150.0),)))
    assert lp.per_channel
    with pytest.raises(ValueError, match="per-channel chains"):
        loop_spec(lp)


def test_a_chain_without_the_loop_notch_is_never_notched(base):
    lp = flexlv.PitchLoop(filters=flexlv.FilterChain(notch=None))
    f = np.array([40.0, 66.0, 90.0])
    # the call's notch filters no channel: the loop with the roll-off alone
    assert np.allclose(
        lp.frequency_response(P0, f, "fixed", 66.0), base.frequency_response(P0, f, None), rtol=1e-12
    )
    # a cascade analysed at its initial centres in the margins sweep as at one operating point
    cascade = flexlv.PitchLoop(filters=flexlv.FilterChain(adaptive=flexlv.AdaptiveCascade(f0=(60.0, 120.0))))
    assert cascade.at(P0, "adaptive").notch_frequency == 60.0
    one = cascade.at(P0, "adaptive").margins()
    sweep = cascade.margins([P0], "adaptive")
    assert np.array_equal(np.asarray(one.notch_frequency), np.asarray(sweep.notch_frequency))
    for name in ("gain_margin_db", "phase_margin_deg", "mode_gain_margin_db"):
        assert np.allclose(getattr(one, name), getattr(sweep, name), rtol=1e-9, equal_nan=True), name
