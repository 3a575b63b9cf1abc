"""Direction-controlled thrust: the limits of the control law, an independent divergence oracle,
Beal's flutter-to-divergence result and the (gain, sensor) map."""

import numpy as np
import pytest
import scipy.linalg

import flexlv
from flexlv.dynamics.direction_control import thrust_model

PAPER = flexlv.Vehicle.paper_example()
S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
THREE = flexlv.Vehicle(
    [S(4.0, 2e9, 400.0), S(6.0, 6e9, 900.0), S(10.0, 1.2e10, 1500.0)],
    [J(4e8, 3e9, cr=2e5), J(9e8, 6e9)],
    [P(1.0, 300.0, 30.0), P(20.0, 500.0, 100.0)],
    x_imu=2.0,
)


@pytest.mark.parametrize(
    "vehicle, kwargs",
    [(PAPER, {}), (PAPER, {"damping": 0.01, "n_modes": 10}), (THREE, {}), (THREE, {"damping": [0.02] * 8})],
)
def test_zero_gain_is_todays_critical_thrust_exactly(vehicle, kwargs):
    ref = vehicle.critical_thrust(**kwargs)
    for x in (0.0, 0.37 * vehicle.length, vehicle.length):
        got = flexlv.critical_thrust_controlled(vehicle, flexlv.DirectionControl(0.0, x), **kwargs)
        assert (got.thrust, got.kind, got.modes, got.frequency, got.damped, got.thrust_max) == (
            ref.thrust,
            ref.kind,
            ref.modes,
            ref.frequency,
            ref.damped,
            ref.thrust_max,
        )


def test_sensor_at_the_tail_scales_the_follower_matrix():
    """Sign convention: F_s with the sensor at the tail is the follower matrix F itself
    (F_ij = phi_i(1) phi_j'(1), docs/theory.md §3), so the controlled matrix is (1 - g) F."""
    f = PAPER.model(8).f
    for g in (0.25, 1.0, -0.5):
        fc = thrust_model(PAPER, 8, control=flexlv.DirectionControl(g, PAPER.length)).follower
        np.testing.assert_allclose(fc, (1 - g) * f, rtol=0, atol=1e-12 * np.abs(f).max())


def test_unit_gain_at_the_tail_is_the_conservative_axial_load():
    """F - F_s = 0: only K0 - P G remains; its divergence load is the smallest positive
    generalised eigenvalue of (K0, G), computed here by scipy."""
    for vehicle in (PAPER, THREE):
        c = flexlv.DirectionControl(1.0, vehicle.length)
        fc = thrust_model(vehicle, 8, control=c).follower
        assert np.abs(fc).max() <= 1e-12 * np.abs(vehicle.model(8).f).max()
        got = flexlv.critical_thrust_controlled(vehicle, c)
        assert got.kind == "divergence"
        m = vehicle.model(8)
        lam = scipy.linalg.eigvals(m.k0, m.g)
        lam = lam.real[(np.abs(lam.imag) < 1e-9 * np.abs(lam)) & (lam.real > 0)]
        assert got.p0_bar == pytest.approx(lam.min(), rel=1e-5)


def test_control_turns_flutter_into_divergence_on_the_paper_vehicle():
    """Beal: the free follower flutters; enough gain with the sensor aft makes it diverge."""
    gains = np.linspace(0.0, 1.0, 11)
    sensors = [0.8 * PAPER.length, PAPER.length]
    cmap = flexlv.direction_control_map(PAPER, gains, sensors)
    assert cmap.kind[0, 0] == cmap.kind[0, 1] == "flutter"
    assert cmap.kind[-1, 1] == "divergence"
    # every point is the single call
    for i in (0, 5, 10):
        for j, x in enumerate(sensors):
            one = flexlv.critical_thrust_controlled(PAPER, flexlv.DirectionControl(gains[i], x))
            assert (cmap.thrust[i, j], cmap.kind[i, j]) == (one.thrust, one.kind)
    ds = cmap.to_xarray()
    assert ds.thrust.dims == ("control_gain", "control_sensor_x")
    assert ds.control_sensor_x.attrs["units"] == "m"
    np.testing.assert_array_equal(ds.control_gain.values, gains)


def test_bad_arguments_name_the_parameter():
    with pytest.raises(ValueError, match="gain"):
        flexlv.DirectionControl(float("nan"), 1.0)
    with pytest.raises(ValueError, match="gain"):
        flexlv.DirectionControl(1e3, 1.0)
    with pytest.raises(TypeError, match="gain"):
        flexlv.DirectionControl("1", 1.0)
    with pytest.raises(ValueError, match="sensor_x"):
        flexlv.critical_thrust_controlled(PAPER, flexlv.DirectionControl(0.5, 25.0))
    with pytest.raises(TypeError, match="control"):
        flexlv.critical_thrust_controlled(PAPER, (0.5, 20.0))
    with pytest.raises(ValueError, match="sensor_x"):
        flexlv.direction_control_map(PAPER, [0.0], [-1.0])
    with pytest.raises(ValueError, match="gains"):
        flexlv.direction_control_map(PAPER, [np.inf], [1.0])
