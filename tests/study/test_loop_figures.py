"""figures_closed_loop and figures_margins: the files and the summary keys the paper job relies
on, and the NetCDF data beside each figure checked against the result objects it was drawn from
(recomputed here through the public API)."""

import json
import math

import numpy as np
import pytest

import flexlv
from flexlv.study.figures_loop import (
    figures_closed_loop,
    figures_margins,
    physical_ascent,
    plot_ascent,
    plot_margins,
    plot_nichols,
    unwrap_runs,
    wrap_phase,
)


def _open(path):
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


def _labelled(ds, units: dict):
    """Every variable has a long_name; the named ones carry their units."""
    for name, var in ds.data_vars.items():
        assert var.attrs.get("long_name"), name
    for name, unit in units.items():
        assert ds[name].attrs.get("units") == unit, name
    assert ds.attrs["flexlv_version"] == flexlv.__version__


@pytest.fixture(scope="module")
def closed_loop(tmp_path_factory):
    out = tmp_path_factory.mktemp("loop")
    return out, figures_closed_loop(out)


@pytest.fixture(scope="module")
def margins(tmp_path_factory):
    out = tmp_path_factory.mktemp("margins")
    return out, figures_margins(out, n_p0=30)


def test_figures_closed_loop(closed_loop):
    out, s = closed_loop
    for name in s["figures"].values():
        assert (out / name).stat().st_size > 10_000
    assert s["actuator_rms_reduction_db"] >= 20.0
    assert s["frequency_estimate_error"] < 0.01
    assert s["frequency_within_1pct_after_s"] <= 0.5
    assert s["loop_unstable_from_p0"] < s["loop_p0"] < s["loop_p0_critical_damped"]
    assert s["bending_growth_without_notch"] > 0 > s["bending_growth_with_notch"]
    assert s["overcritical_diverged_at_s"] is not None and s["overcritical_actuator_saturated"]
    json.dumps(s)  # serialisable for summary.json


def test_closed_loop_data_are_the_simulated_runs(closed_loop):
    """fig13 / fig14-16 .nc hold the runs the figures show: the same signals as a fresh
    simulation at the thrust of the summary, the bending band as the figures filter it."""
    from flexlv.control.response import bending_band

    out, s = closed_loop
    assert s["data"] == ["fig13_overcritical.nc", "fig14-16_loop_response.nc", "fig_loop_linear_analysis.nc"]
    loop = flexlv.PitchLoop()
    S = loop.vehicle.force_scale
    ref = math.radians(0.2)
    ds = _open(out / "fig14-16_loop_response.nc")
    _labelled(ds, {"delta": "rad", "theta_b": "rad", "rate_t": "rad/s", "deflection": "m", "time": "s"})
    assert list(ds.notch.values) == ["none", "adaptive"]
    assert ds.attrs["p0_n"] == pytest.approx(s["loop_p0"] * S, rel=1e-12)
    assert ds.attrs["loop"] == repr(loop) and ds.attrs["fs_hz"] == loop.fs
    runs = {}
    for label, notch in (("none", None), ("adaptive", "adaptive")):
        r = runs[label] = loop.simulate(ds.attrs["p0_n"], t_end=6.0, notch=notch, reference=ref)
        row = ds.sel(notch=label)
        np.testing.assert_array_equal(ds.time.values[: r.time.size], r.time)
        for name in ("delta", "delta_cmd", "theta", "theta_b", "theta_t", "rate_t", "deflection"):
            np.testing.assert_array_equal(row[name].values[: r.time.size], getattr(r, name), err_msg=name)
        np.testing.assert_array_equal(row["delta_bending_band"].values, bending_band(r.delta, r.fs))
        if notch is None:
            assert np.all(np.isnan(row["notch_frequency"].values))
        else:
            np.testing.assert_array_equal(row["notch_frequency"].values, r.notch_frequency)
            assert row["notch_frequency"].values[-1] == pytest.approx(
                s["frequency_estimate_final_hz"], rel=1e-12
            )
    # the RMS the summary quotes comes from the stored actuator deflection
    assert runs["none"].bending_rms() == pytest.approx(s["actuator_bending_rms_without_rad"], rel=1e-12)
    assert runs["adaptive"].bending_rms() == pytest.approx(s["actuator_bending_rms_with_rad"], rel=1e-12)

    over = _open(out / "fig13_overcritical.nc")
    r = loop.simulate(s["overcritical_p0"] * S, t_end=2.0, notch=None, reference=ref)
    assert over.attrs["p0_n"] == r.p0
    assert float(over["diverged_at"].sel(notch="none")) == pytest.approx(s["overcritical_diverged_at_s"])
    np.testing.assert_array_equal(over["delta"].sel(notch="none").values[: r.time.size], r.delta)
    assert np.all(np.isnan(over["delta"].sel(notch="none").values[r.time.size :]))


def test_linear_analysis_data_are_the_eigen_analysis(closed_loop):
    out, s = closed_loop
    loop = flexlv.PitchLoop()
    ds = _open(out / "fig_loop_linear_analysis.nc")
    _labelled(ds, {"growth_rate": "1/s", "frequency": "Hz", "p0": "N"})
    for label, notch in (("none", None), ("adaptive", "adaptive")):
        la = loop.linear_analysis(ds.p0.values, notch=notch)
        row = ds.sel(notch=label)
        np.testing.assert_array_equal(row["growth_rate"].values, la.growth_rate)
        np.testing.assert_array_equal(row["frequency"].values, la.frequency)
        np.testing.assert_array_equal(row["stable"].values.astype(bool), la.stable)
        np.testing.assert_array_equal(row["structural_growth_rate"].values, la.structural_growth_rate)
    unstable = ds.p0.values[~ds["stable"].sel(notch="none").values.astype(bool)]
    assert unstable[0] / loop.vehicle.force_scale == pytest.approx(s["loop_unstable_from_p0"], rel=1e-12)


def test_figures_margins(margins):
    out, s = margins
    for name in s["figures"].values():
        assert (out / name).stat().st_size > 10_000
    op = s["margins_operating_point"]
    # at P0cr − 1 the loop without notch is unstable through its first bending mode, the notch
    # at the bending frequency stabilises it with the rigid margins intact
    assert not op["without_notch"]["stable"] and op["with_notch"]["stable"]
    assert op["with_notch"]["phase_margin_deg"] > 30.0
    assert s["margins_unstable_with_notch_from_p0"] is None
    assert len(s["ascent"]) == 7 and all("a6" in r for r in s["ascent"])
    json.dumps(s)


def _same_margins(row, m, i=None):
    """The LoopMargins arrays ``m`` against a dataset row (``i``: one P0 of ``m``)."""
    from flexlv.study.figure_data import _MARGINS_1D, _MARGINS_2D

    for name in (*_MARGINS_1D, *_MARGINS_2D):
        want = np.asarray(getattr(m, name))
        want = want[i] if i is not None else want
        np.testing.assert_array_equal(row[name].values, want.astype(float), err_msg=name)


def test_margins_data_are_the_margins(margins):
    out, s = margins
    assert s["data"] == ["fig_margins.nc", "fig_nichols.nc", "fig_ascent_margins.nc"]
    loop = flexlv.PitchLoop()
    ds = _open(out / "fig_margins.nc")
    _labelled(ds, {"gain_margin_db": "dB", "phase_margin_deg": "deg", "delay_margin_s": "s", "p0": "N"})
    assert ds.sizes["p0"] == 30 and ds.sizes["mode"] == loop.n_modes
    for label, notch in (("none", None), ("adaptive", "adaptive")):
        _same_margins(ds.sel(notch=label), loop.margins(ds.p0.values, notch=notch))


def test_nichols_data_are_the_open_loop(margins):
    """The gain and phase of fig_nichols.nc are those of the open loop at the operating point,
    and its margins those the summary quotes."""
    out, s = margins
    loop = flexlv.PitchLoop()
    ds = _open(out / "fig_nichols.nc")
    _labelled(ds, {"gain_db": "dB", "phase_deg": "deg", "frequency": "Hz"})
    p0 = float(ds.p0.values[0])
    assert p0 / loop.vehicle.force_scale == pytest.approx(s["margins_p0"], rel=1e-12)
    for label, notch, key in (("none", None, "without_notch"), ("adaptive", "adaptive", "with_notch")):
        m = loop.margins([p0], notch=notch)
        row = ds.sel(notch=label)
        _same_margins(row, m)
        nf = None if m.notch is None else float(m.notch_frequency[0])
        L = loop.frequency_response(p0, ds.frequency.values, notch=m.notch, notch_frequency=nf)
        np.testing.assert_array_equal(row["real"].values + 1j * row["imag"].values, L)
        ok = np.isfinite(L) & (L != 0)  # the chart leaves out a zero of the loop (at Nyquist)
        assert ok.mean() > 0.99 and np.all(np.isnan(row["gain_db"].values[~ok]))
        np.testing.assert_allclose(row["gain_db"].values[ok], 20 * np.log10(np.abs(L[ok])), rtol=1e-12)
        phase = np.radians(row["phase_deg"].values[ok])
        np.testing.assert_allclose(np.exp(1j * phase), L[ok] / np.abs(L[ok]), atol=1e-9)
        assert np.all(np.abs(np.diff(phase)) < np.pi)  # unwrapped, as the chart draws it
        assert float(row["phase_margin_deg"].values[0]) == pytest.approx(
            s["margins_operating_point"][key]["phase_margin_deg"], nan_ok=True
        )


def test_ascent_data_are_the_ascent_margins(margins):
    from flexlv.control import ascent_margins

    out, s = margins
    loop = flexlv.PitchLoop()
    ds = _open(out / "fig_ascent_margins.nc")
    _labelled(ds, {"thrust": "N", "dynamic_pressure": "Pa", "time": "s", "phase_margin_deg": "deg"})
    asc = ascent_margins(physical_ascent(loop.vehicle), vehicle=loop.vehicle)
    rows = asc.table()
    np.testing.assert_array_equal(ds.time.values, [r["time"] for r in rows])
    for name in (
        "thrust",
        "mass",
        "speed",
        "dynamic_pressure",
        "b1",
        "b2",
        "gain_margin_db",
        "phase_margin_deg",
    ):
        np.testing.assert_array_equal(ds[name].values, [r[name] for r in rows], err_msg=name)
    np.testing.assert_array_equal(ds["a"].values, [[r[f"a{i}"] for i in range(1, 7)] for r in rows])
    np.testing.assert_array_equal(ds["mode_margin"].values[:, 0], [r["mode1_margin"] for r in rows])
    assert [r["phase_margin_deg"] for r in s["ascent"]] == pytest.approx(list(ds["phase_margin_deg"].values))


def test_physical_ascent_has_a_thrust_for_its_mass():
    """The ascent figure's thrust: 1.5 × the lift-off weight rising to 1.1 × that in vacuum —
    some 0.44-0.48 MN for the 30 t vehicle, not the 10 GN of a thrust set from P0cr; the rest of
    each point is example_ascent_points's."""
    from flexlv.control import example_ascent_points

    v = flexlv.Vehicle.paper_example()
    pts, ref = physical_ascent(v), example_ascent_points(v)
    assert len(pts) == len(ref) == 7
    g = 9.80665
    assert pts[0].thrust == pytest.approx(1.5 * v.mass * g, rel=1e-12)
    for p, r in zip(pts, ref):
        assert (p.time, p.mass, p.speed, p.dynamic_pressure, p.rigid) == (
            r.time,
            r.mass,
            r.speed,
            r.dynamic_pressure,
            r.rigid,
        )
        assert 1.5 * v.mass * g <= p.thrust <= 1.65 * v.mass * g
        assert p.thrust / (p.mass * g) > 1.0  # it climbs
    thrust = [p.thrust for p in pts]
    assert thrust == sorted(thrust)
    assert max(thrust) < 1e-4 * v.critical_thrust(n_modes=8, n_monitor=4).thrust


def test_wrap_phase_is_a_fixed_window():
    x = np.array([-1250.0, -540.0, -180.0, -0.0, 0.0, 179.0, 400.0])
    w = wrap_phase(x)
    assert np.all((w >= -360.0) & (w < 0.0))
    np.testing.assert_allclose(np.exp(1j * np.radians(w)), np.exp(1j * np.radians(x)), atol=1e-12)
    assert wrap_phase(-180.0) == -180.0 and wrap_phase(0.0) == -360.0


def test_unwrap_runs_joins_the_wrap_and_breaks_between_runs():
    v = np.array([130.0, 170.0, -170.0, -130.0, 5.0, 175.0, -175.0])
    ok = np.array([True, True, True, True, False, True, True])
    u = unwrap_runs(v, ok)
    np.testing.assert_allclose(u[:4], [130.0, 170.0, 190.0, 230.0])
    assert np.isnan(u[4])
    np.testing.assert_allclose(u[5:], [175.0, 185.0])
    np.testing.assert_allclose(unwrap_runs([-350.0, -340.0], [True, True]), [10.0, 20.0])


@pytest.fixture(scope="module")
def loop_margins():
    loop = flexlv.PitchLoop()
    S = loop.vehicle.force_scale
    pcr = loop.critical_thrust() / S
    p0s = np.linspace(0.0, pcr - 0.05, 60) * S
    return loop, pcr * S, loop.margins(p0s, notch=None), loop.margins(p0s, notch="adaptive")


def test_margins_figure_has_no_wrap_jumps(loop_margins):
    """The bending phase margins drawn along P0 change by less than 90° between neighbouring
    thrusts (the raw margin jumps by about 280° where it wraps)."""
    import matplotlib.pyplot as plt

    loop, _, m_off, m_on = loop_margins
    raw = np.where(m_off.phase_stabilised[:, 0], m_off.mode_margin[:, 0], np.nan)
    assert np.nanmax(np.abs(np.diff(raw))) > 180.0  # the wrap the figure must not show
    fig, ax = plt.subplots(4, 1)
    try:
        plot_margins(ax, m_off, 1e9, "without notch", "C0")
        plot_margins(ax, m_on, 1e9, "with notch", "C1")
        drawn = [np.asarray(line.get_ydata(), float) for line in ax[2].lines]
        assert any(np.isfinite(y).sum() > 5 for y in drawn)
        for y in drawn:
            assert not np.nanmax(np.abs(np.diff(y)), initial=0.0) > 90.0
        x = np.asarray(ax[0].lines[0].get_xdata())
        assert x.max() == pytest.approx(m_off.p0.max() / 1e9)  # GN
    finally:
        plt.close(fig)


def test_nichols_phase_window_and_labels_apart(loop_margins):
    import matplotlib.pyplot as plt

    loop, pcr, _, _ = loop_margins
    p0 = pcr - loop.vehicle.force_scale
    fig, axes = plt.subplots(2, 1, figsize=(10, 11))
    fig.subplots_adjust(left=0.09, right=0.62, hspace=0.3, top=0.93, bottom=0.06)
    try:
        for ax, notch in zip(axes, (None, "adaptive")):
            m = loop.margins([p0], notch=notch)
            plot_nichols(ax, loop, p0, notch, m)
            x = np.concatenate([np.asarray(line.get_xdata(), float) for line in ax.lines])
            x = x[np.isfinite(x)]
            assert x.min() >= -360.0 and x.max() < 0.0
            assert ax.get_xlim() == (-360.0, 0.0)
            labels = [t for t in ax.texts if t.get_text().startswith("mode ")]
            assert len(labels) == int(np.isfinite(m.peak_frequency_hz[0]).sum()) >= 3
        from matplotlib.text import Text

        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        boxes = [Text.get_window_extent(t, renderer) for ax in axes for t in ax.texts]  # text, not arrow
        assert all(b.x1 <= fig.bbox.x1 for b in boxes), "a label past the figure's edge"
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                assert not a.overlaps(b), "mode labels overprint"
    finally:
        plt.close(fig)


def test_ascent_figure_thrust_in_kilonewtons():
    import matplotlib.pyplot as plt

    from flexlv.control import ascent_margins

    v = flexlv.Vehicle.paper_example()
    asc = ascent_margins(physical_ascent(v, n_points=3), vehicle=v)
    fig, axs = plt.subplots(3, 1)
    try:
        plot_ascent(axs, asc)
        assert axs[0].get_ylabel() == "thrust [kN]"
        y = np.asarray(axs[0].lines[0].get_ydata(), float)
        np.testing.assert_allclose(y, [p.thrust / 1e3 for p in asc.points])
        assert 400.0 < y.min() and y.max() < 500.0
    finally:
        plt.close(fig)
