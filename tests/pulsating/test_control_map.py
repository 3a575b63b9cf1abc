"""The direction control's gain and sensor position as axes of the vehicle map: every point is
the single controlled call, the preset ``direction_control_map`` is the same map, and the axes
mix with vehicle fields, save and resume like any other."""

import numpy as np
import pytest

import flexlv

S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
PAPER = flexlv.Vehicle.paper_example()
TWO = flexlv.Vehicle(
    [S(8.0, 2e10, 900.0), S(12.0, 4e10, 1400.0)], [J(kr=3e9, ks=2e10)], [P(3.0, 200.0, 20.0)]
)


def test_gain_and_sensor_axes_are_the_single_controlled_calls_and_the_preset():
    gains, xs = np.array([0.0, 0.3, 1.0]), np.array([10.0, 16.0, 20.0])
    m = flexlv.vehicle_stability_map(PAPER, {"control.gain": gains, "control.sensor_x": xs}, progress=False)
    assert m.control == flexlv.DirectionControl(0.0, PAPER.length)
    for i, g in enumerate(gains):
        for j, x in enumerate(xs):
            one = PAPER.critical_thrust(control=flexlv.DirectionControl(g, x))
            assert (m.thrust[i, j], m.kind[i, j], tuple(m.modes[i, j])) == (one.thrust, one.kind, one.modes)
            assert m.control_at(i, j) == flexlv.DirectionControl(g, x)
    # gain 0 is the follower thrust at every sensor
    free = PAPER.critical_thrust()
    assert free.kind == "flutter" and np.all(m.thrust[0] == free.thrust) and np.all(m.kind[0] == "flutter")
    # Beal: with the sensor at the tail, gain 1 makes the vehicle diverge
    assert m.kind[2, 2] == "divergence"
    # the preset builds the model once: the same map
    pre = flexlv.direction_control_map(PAPER, gains, xs)
    assert pre.names == m.names and pre.control == m.control
    for name in ("thrust", "kind", "modes", "thrust_max"):
        np.testing.assert_array_equal(getattr(pre, name), getattr(m, name))
    np.testing.assert_array_equal(np.isnan(pre.frequency), np.isnan(m.frequency))
    ok = ~np.isnan(m.frequency)
    np.testing.assert_array_equal(pre.frequency[ok], m.frequency[ok])


def test_control_axes_mix_with_vehicle_fields_and_a_given_control():
    base = flexlv.DirectionControl(0.5, 18.0)
    kr = np.array([1e9, 3e9])
    m = flexlv.vehicle_stability_map(
        TWO, {"joints[0].kr": kr, "control.gain": [0.0, 0.8]}, progress=False, control=base, n_modes=6
    )
    assert m.control == base
    for i, k in enumerate(kr):
        w = TWO.replace(joints=[J(kr=float(k), ks=2e10)])
        for j, g in enumerate((0.0, 0.8)):
            one = w.critical_thrust(n_modes=6, control=flexlv.DirectionControl(g, 18.0))
            assert (m.thrust[i, j], m.kind[i, j]) == (one.thrust, one.kind)
            assert m.control_at(i, j) == flexlv.DirectionControl(g, 18.0)
            assert m.vehicle_at(i, j).joints[0].kr == k
    # a control without control axes: every point controlled
    c = flexlv.vehicle_stability_map(TWO, {"joints[0].kr": kr}, progress=False, control=base, n_modes=6)
    one = TWO.replace(joints=[J(kr=1e9, ks=2e10)]).critical_thrust(n_modes=6, control=base)
    assert c.thrust[0] == one.thrust and c.control == base


def test_a_control_map_saves_loads_and_resumes(tmp_path):
    axes = {"control.gain": np.linspace(0.0, 1.0, 6), "control.sensor_x": [15.0, 20.0]}
    m = flexlv.vehicle_stability_map(PAPER, axes, progress=False)
    back = flexlv.StabilityMap.load(m.save(tmp_path / "c.nc"))
    assert back.control == m.control and back.names == m.names
    np.testing.assert_array_equal(back.thrust, m.thrust)
    t = flexlv.StabilityMap.from_xarray(m.to_xarray().transpose("control_sensor_x", "control_gain", "mode"))
    np.testing.assert_array_equal(t.thrust, m.thrust)
    # a checkpoint written with one base control is refused for another (the key holds it)
    ck = tmp_path / "c.ckpt"
    a = flexlv.vehicle_stability_map(PAPER, axes, progress=False, checkpoint=ck)
    again = flexlv.vehicle_stability_map(PAPER, axes, progress=False, checkpoint=ck)
    assert again.resumed == a.thrust.size and again.computed == 0
    np.testing.assert_array_equal(again.thrust, a.thrust)
    other = flexlv.DirectionControl(0.0, 10.0)
    with pytest.raises(ValueError, match="checkpoint"):
        flexlv.vehicle_stability_map(
            PAPER, {"control.gain": axes["control.gain"]}, progress=False, checkpoint=ck, control=other
        )


def test_bad_control_axes_name_the_axis():
    with pytest.raises(ValueError, match="control.gain"):
        flexlv.vehicle_stability_map(PAPER, {"control.gain": [0.0, 1e6]}, progress=False)
    with pytest.raises(ValueError, match=r"control.sensor_x = 25 m .*L = 20 m"):
        flexlv.vehicle_stability_map(PAPER, {"control.sensor_x": [10.0, 25.0]}, progress=False)
    with pytest.raises(ValueError, match="shortest vehicle"):
        flexlv.vehicle_stability_map(
            TWO, {"segments[1].length": [6.0, 12.0], "control.sensor_x": [19.0]}, progress=False
        )
    with pytest.raises(TypeError, match="control"):
        flexlv.vehicle_stability_map(PAPER, {"control.gain": [0.0]}, progress=False, control=(0.5, 20.0))
    with pytest.raises(ValueError, match="control.gain, control.sensor_x"):
        flexlv.vehicle_stability_map(PAPER, {"control.angle": [0.0]}, progress=False)
    with pytest.raises(ValueError, match="needs the map's control"):
        m = flexlv.direction_control_map(PAPER, [0.0], [20.0])
        flexlv.StabilityMap(**{**m.__dict__, "control": None})


def test_the_lines_plot_draws_one_line_pair_per_sensor():
    import matplotlib

    matplotlib.use("Agg", force=False)
    m = flexlv.direction_control_map(PAPER, np.linspace(0.0, 1.0, 5), [16.0, 20.0])
    ax = m.plot(style="lines")
    assert len(ax.lines) == 4 and "sensor" in ax.get_legend().get_texts()[0].get_text()
    with pytest.raises(ValueError, match="style"):
        m.plot(style="surface")
