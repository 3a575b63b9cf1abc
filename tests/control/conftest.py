"""Fixtures of the pitch-loop tests: the default loop and its thrust unit."""

import pytest

import flexlv


@pytest.fixture(scope="module")
def loop():
    """The default pitch loop (the paper's vehicle)."""
    return flexlv.PitchLoop()


@pytest.fixture(scope="module")
def S(loop):
    """EI/L² [N]: the paper quotes thrusts in this unit."""
    return loop.vehicle.force_scale
