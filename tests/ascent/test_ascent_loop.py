"""Margins along an ascent on which the propellant burns, and the simulation with scheduled gains."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest

import flexlv
from flexlv import _core
from flexlv.ascent_loop import (
    LAUNCHER_CONTROLLER,
    LAUNCHER_FILTERS,
    AscentLoop,
    SloshTank,
    example_ascent_loop,
    example_launcher_ascent,
)
from flexlv.control.parts import SecondOrderActuator


@pytest.fixture(scope="module")
def paper():
    return example_ascent_loop(n_points=4)


@pytest.fixture(scope="module")
def paper_margins(paper):
    return paper.margins()


@pytest.fixture(scope="module")
def launcher():
    return example_launcher_ascent(n_points=4)


@pytest.fixture(scope="module")
def launcher_margins(launcher):
    return launcher.margins()


def test_first_bending_frequency_rises_as_the_propellant_leaves(paper, paper_margins):
    m = paper_margins
    f = m.bending_frequency[:, 0]
    assert np.all(np.diff(f) > 0), f
    rows = m.table()
    assert [r["bending_frequency"] for r in rows] == pytest.approx(
        [r["bending_frequency"] for r in paper.ascent.table()], rel=1e-12
    )
    assert rows[0]["mass"] == pytest.approx(flexlv.Vehicle.paper_example().mass, rel=1e-12)
    # lift-off (speed 0) is a frozen time like the others
    assert rows[0]["speed"] == 0.0 and rows[0]["dynamic_pressure"] == 0.0
    assert all(math.isfinite(r["phase_margin_deg"]) for r in rows)
    ds = m.to_xarray()
    assert ds["bending_frequency"].sel(bending_mode=1).values.tolist() == pytest.approx(f.tolist())
    assert ds.sizes["time"] == 4


def test_example_ascent_is_the_margins_table():
    m = flexlv.example_ascent(n_points=3)
    assert isinstance(m, flexlv.AscentMarginTable)
    assert np.all(np.diff(m.bending_frequency[:, 0]) > 0)
    assert np.all(m.stable)
    with pytest.raises(TypeError, match="tanks: give the tanks"):
        flexlv.example_ascent(flexlv.flight.example_launcher().vehicle)


def test_gains_follow_the_flight_condition(paper_margins):
    """kp = (ωn² + Mα)/b1 with b1 = T l_g/I: the gain moves with the rigid model of each time."""
    m = paper_margins
    assert len(set(np.round(m.kp, 12))) == m.n
    assert np.all(m.kp > 0) and np.all(m.kd > 0)


def test_margins_at_one_point_match_python_control(launcher, launcher_margins):
    """python-control's stability_margins on the same exported open loop (its own frequency
    response, crossings by brentq) finds the rigid phase margin and crossover, and the closed
    loop's stability, of the ascent table's row."""
    i = 2
    t = float(launcher.ascent.time[i])
    op = launcher.operating_point(t)
    L = op.open_loop()
    poles = np.linalg.eigvals(control.feedback(L).A)
    assert bool(np.max(np.abs(poles)) < 1.0) == bool(launcher_margins.stable[i])
    w = np.geomspace(2 * np.pi * 1e-3, np.pi * launcher.fs * (1 - 1e-9), 6000)
    gm, pm, _, wpc, wgc, _ = control.stability_margins(control.frd(L, w), returnall=True)
    f_gc = np.asarray(wgc) / (2 * np.pi)
    fc = launcher_margins.crossover_hz[i]
    k = int(np.argmin(np.abs(f_gc - fc)))
    assert abs(f_gc[k] / fc - 1) < 1e-6
    assert abs(pm[k] - launcher_margins.phase_margin_deg[i]) < 1e-4
    gm_db = 20 * np.log10(np.asarray(gm))
    f_pc = np.asarray(wpc) / (2 * np.pi)
    lo = launcher_margins.margins[i].lower_gain_margin_hz[0]
    if math.isfinite(lo):
        j = int(np.argmin(np.abs(f_pc - lo)))
        assert abs(gm_db[j] - launcher_margins.lower_gain_margin_db[i]) < 1e-4


def test_slosh_frequency_follows_the_axial_acceleration(launcher, launcher_margins):
    m = launcher_margins
    a = m.axial_acceleration
    assert np.all(np.diff(a) > 0)  # the mass leaves under a near-constant thrust
    lengths = {s.tank: s.length for s in launcher.slosh}
    for k, name in enumerate(m.slosh_tanks):
        expect = np.sqrt(a / lengths[name]) / (2 * np.pi)
        got = m.slosh_frequency[:, k]
        ok = np.isfinite(got)
        np.testing.assert_allclose(got[ok], expect[ok], rtol=1e-12)
    # the full second-stage tank sloshes all along and its mode is assessed at every time
    k2 = m.slosh_tanks.index("stage2")
    assert np.all(np.isin(m.slosh_stabilisation[:, k2], ["gain", "phase"]))
    # the plant has a pole at each slosh frequency (coupled, within a few per cent)
    fp = launcher.points()[1]
    af = launcher.operating_point(float(launcher.ascent.time[1])).airframe
    mode_f = [f for f, _ in af.modes]
    for f in fp.slosh_frequency[np.isfinite(fp.slosh_frequency)]:
        assert min(abs(g / f - 1) for g in mode_f) < 0.05
    # the first-stage oxygen tank empties at burn-out: no slosh mode there
    k1 = m.slosh_tanks.index("stage1_lox")
    assert math.isnan(m.slosh_frequency[-1, k1]) and m.slosh_stabilisation[-1, k1] == ""


def test_table_rows_are_labelled(launcher_margins):
    row = launcher_margins.table()[1]
    for key in (
        "time",
        "gain_margin_db",
        "lower_gain_margin_db",
        "phase_margin_deg",
        "bending_frequency",
        "bending_stabilisation",
        "bending_margin",
        "bending_frequency_2",
        "slosh_stage1_lox_frequency",
        "slosh_stage1_lox_stabilisation",
        "slosh_stage1_lox_margin",
        "meets_criteria",
    ):
        assert key in row
    assert row["bending_stabilisation"] in ("gain", "phase")


def test_frozen_schedule_equals_the_frozen_time_simulation():
    """With every segment at one time (plant and gains), the segmented loop is the core's
    sampled simulation of that frozen time (no actuator limits reached: linear)."""
    act = SecondOrderActuator(8.0, 0.7, rate_limit=math.inf, deflection_limit=math.inf)
    al = example_launcher_ascent(
        n_points=3, actuator=act, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS
    )
    sched = al.margins("bending1")
    assert np.all(sched.stable)
    t = float(al.ascent.time[1])
    r = al.simulate(sched, t, t + 3.0, segment=0.7, initial_attitude=0.01, frozen=t)
    assert r.kp.tolist() == pytest.approx([sched.kp[1]] * len(r.kp), rel=1e-12)
    op = al.operating_point(t, float(sched.notch_frequency[1]))
    n = r.time.size
    init = 0.01 * np.asarray(op.airframe.c_theta)  # the rigid attitude alone
    assert np.count_nonzero(init) == 1
    run = _core.loop_simulate(op.config, op.airframe, n / al.fs, np.zeros(n), init)
    np.testing.assert_allclose(r.theta, run.theta[:n], rtol=0, atol=1e-9 * 0.01)
    np.testing.assert_allclose(r.theta_t, run.theta_t[:n], rtol=0, atol=1e-9 * 0.01)
    np.testing.assert_allclose(r.delta, run.delta[:n], rtol=0, atol=1e-9 * 0.01)


def test_scheduled_simulation_stays_stable_over_the_ascent(paper):
    """The example's loop with gains interpolated between its frozen times: an attitude error at
    lift-off decays along the whole burn."""
    sched = paper.margins()
    assert np.all(sched.stable)
    r = paper.simulate(sched, segment=15.0, initial_attitude=0.01)
    assert r.time[0] == 0.0 and r.time[-1] == pytest.approx(paper.ascent.time[-1], abs=2.0 / paper.fs)
    assert np.all(np.isfinite(r.theta))
    assert np.max(np.abs(r.theta[r.time > 20.0])) < 1e-3 * 0.01
    # the gains of the segments lie between the frozen rows around them
    assert np.all(r.kp >= sched.kp.min() - 1e-12) and np.all(r.kp <= sched.kp.max() + 1e-12)


def test_errors_name_the_parameter(launcher):
    asc = launcher.ascent
    with pytest.raises(ValueError, match=r"actuator: a first-order actuator with an engine of mass 9000 kg"):
        AscentLoop(asc, engine=flexlv.flight.Engine(68.3, mass=9000.0, cg_offset=1.0), reference_area=10.0)
    with pytest.raises(ValueError, match=r"slosh\[0\]\.tank = 'nope'"):
        AscentLoop(
            asc,
            engine=launcher.engine,
            actuator=launcher.actuator,
            reference_area=10.0,
            slosh=[SloshTank("nope", 0.1, 1.0)],
        )
    with pytest.raises(ValueError, match=r"SloshTank\.mass_fraction = 1\.5 is out of range"):
        SloshTank("stage2", 1.5, 1.0)
    with pytest.raises(TypeError, match="ascent must be"):
        AscentLoop("table", engine=launcher.engine, reference_area=10.0)
    with pytest.raises(ValueError, match="notch_frequency = 'bending9'; allowed: None, a frequency"):
        launcher.margins("bending9")
    with pytest.raises(ValueError, match="notch_frequency = 'middle'"):
        launcher.margins("middle")


def test_the_launcher_design_meets_the_criteria_along_the_ascent():
    """The documented bending filter: every frozen time stable with the rigid, bending and slosh
    criteria met; without it the first bending mode destabilises the loop."""
    plain = example_launcher_ascent(n_points=4, filters=flexlv.FilterChain(rolloff=None)).margins()
    assert not np.any(plain.stable)
    # the vehicle-following default roll-off alone stabilises every frozen time, meets the
    # criteria at none
    default = example_launcher_ascent(n_points=4).margins()
    assert np.all(default.stable) and not np.any(default.meets_criteria)
    designed = example_launcher_ascent(
        n_points=4, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS
    ).margins("bending1")
    assert np.all(designed.meets_criteria), designed.table()
    np.testing.assert_allclose(
        designed.notch_frequency, [m.mode_frequency_hz[0, 0] for m in designed.margins], rtol=1e-12
    )


def test_the_launcher_page_quotes_the_margins():
    """docs/launcher.md's table of the designed loop is the one the code computes."""
    from pathlib import Path

    page = (Path(__file__).resolve().parents[2] / "docs" / "launcher.md").read_text(encoding="utf-8")
    designed = example_launcher_ascent(n_points=11, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS)
    m = designed.margins("bending1")
    assert np.all(m.meets_criteria)
    # the flight with the scheduled gains, as the page tells it
    r = designed.simulate(m, segment=5.0, initial_attitude=math.radians(0.5))
    assert np.degrees(np.max(np.abs(r.theta[r.time > 13.0]))) < 0.02
    assert np.degrees(np.max(np.abs(r.delta))) < 0.09
    assert np.all(r.spectral_radius < 1.0)
    for r in m.table():
        lox = "—" if r["slosh_stage1_lox_stabilisation"] == "" else f"{r['slosh_stage1_lox_margin']:.1f}"
        cells = [
            f"{r['time']:.0f}",
            f"{r['bending_frequency']:.3f}",
            f"{r['kp']:.3f}",
            f"{r['phase_margin_deg']:.1f}",
            f"{r['bending_margin']:.1f}",
            f"{r['bending_margin_2']:.1f}",
            lox,
            f"{r['slosh_stage2_margin']:.1f}",
        ]
        row = next(line for line in page.splitlines() if line.startswith(f"| {cells[0]} | "))
        got = [c.strip() for c in row.strip("|").split("|")]
        assert [got[0], got[4], got[7], got[9], got[11], got[12], got[13], got[14]] == cells, row


def test_plots_draw_apart_from_computing(launcher_margins, paper):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ax = launcher_margins.plot()
    assert len(ax) == 4 and any("slosh" in t.get_text() for t in ax[3].get_legend().get_texts())
    with pytest.raises(TypeError, match="ax must be"):
        launcher_margins.plot(ax="x")
    r = paper.simulate(paper.margins(), 0.0, 2.0, segment=1.0)
    assert len(r.plot()) == 2 and r.segment_start.tolist() == [0.0, 1.0]
    plt.close("all")
