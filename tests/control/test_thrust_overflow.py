"""A thrust at which the elastic model grows by more than the closed loop's eigen-solve can carry
in one sample is refused, naming the caller's parameter; below it every result is finite."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.stats as st

import flexlv


@pytest.fixture(scope="module")
def loop():
    return flexlv.PitchLoop()


def test_growth_is_finite_or_the_thrust_is_refused(loop):
    # up to the thrust where the transition's entries reach 1e308 (there the eigen-solve returned
    # every eigenvalue as 0 and the growth rate as -inf)
    refused = 0
    for p in np.geomspace(1e13, 8.6e14, 30):
        try:
            growth, freq = loop.dominant_bending(float(p))
        except ValueError as e:
            assert str(e).startswith("p0 = ") and "1e300" in str(e)
            refused += 1
            continue
        assert np.isfinite(growth) and np.isfinite(freq) and growth > 0.0
    assert 0 < refused < 30


def test_dispersions_name_p0s(loop):
    with pytest.raises(ValueError, match=r"^p0s = 8\.58e\+14|^p0s = 858000000000000\.0"):
        flexlv.dispersions(
            loop, {"kr": st.uniform(0.8, 0.4)}, n_samples=2, p0s=8.58e14, notches=("none",), progress=False
        )
