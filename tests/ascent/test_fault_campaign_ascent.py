"""The fault campaign of the ascent: Tank, Ascent (every column), its views, from_csv with
hostile values and hostile files, vehicle_with_propellant, dry_structure and
example_ascent_table (see tests/fault_campaign.py)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fault_campaign
import flexlv
from fault_campaign import assert_finite, bad_arrays, bad_counts, bad_values, call
from flexlv.ascent import Ascent, Tank, dry_structure, example_ascent_table, vehicle_with_propellant

STRUCTURE = flexlv.Vehicle(
    segments=[flexlv.Segment(4.0, 3e10, 600.0), flexlv.Segment(16.0, 8e10, 500.0)],
    joints=[flexlv.Joint(kr=4e10, ks=3e10)],
    point_masses=[flexlv.PointMass(20.0, 1500.0, 300.0)],
    x_imu=0.8,
)
TANKS = [Tank("lox", 6.0, 19.0, 8000.0)]
N = 3
COLUMNS = dict(
    time=np.linspace(0.0, 100.0, N),
    thrust=np.full(N, 4e5),
    propellant={"lox": np.linspace(8000.0, 0.0, N)},
    dynamic_pressure=np.linspace(0.0, 3e4, N),
    speed=np.linspace(0.0, 800.0, N),
    cn_alpha=np.full(N, 2.5),
    x_cp=np.full(N, 7.0),
    drag=np.linspace(0.0, 2e4, N),
)
ASCENT = Ascent(STRUCTURE, TANKS, **COLUMNS)


def _ascent_sane(a) -> None:
    assert isinstance(a, Ascent)
    for c in ("time", "thrust", "dynamic_pressure", "speed", "cn_alpha", "x_cp", "drag", "propellant"):
        assert_finite(getattr(a, c))
    assert np.all(np.diff(a.time) > 0) and np.all(a.mass() > 0)


def _vehicle_sane(v) -> None:
    assert isinstance(v, flexlv.Vehicle) and math.isfinite(v.mass) and v.mass > 0


def _tank_sane(t) -> None:
    assert isinstance(t, Tank) and t.x_end > t.x_start >= 0 and math.isfinite(t.capacity) and t.capacity > 0


@pytest.mark.parametrize("name", ["name", "x_start", "x_end", "capacity"])
@settings(max_examples=30)
@given(v=bad_values())
def test_tank(name, v):
    kw = dict(name="lox", x_start=6.0, x_end=19.0, capacity=8000.0)
    call("ascent.Tank", Tank, name, kw, v, check=_tank_sane)


@pytest.mark.parametrize("name", ["vehicle", "index", "capacity", "name"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_tank_of_segment(name, v):
    kw = dict(vehicle=STRUCTURE, index=1, capacity=8000.0, name=None)
    call("ascent.Tank.of_segment", Tank.of_segment, name, kw, v, check=_tank_sane)


ASCENT_COLUMNS = ["time", "thrust", "propellant", "dynamic_pressure", "speed", "cn_alpha", "x_cp", "drag"]


@pytest.mark.parametrize("name", ASCENT_COLUMNS)
@settings(max_examples=25)
@given(v=st.one_of(bad_arrays(), bad_values()))
def test_ascent_columns(name, v):
    call("ascent.Ascent", lambda **kw: Ascent(STRUCTURE, TANKS, **kw), name, COLUMNS, v, check=_ascent_sane)


@pytest.mark.parametrize("k", range(N))
@pytest.mark.parametrize("name", ASCENT_COLUMNS)
@settings(max_examples=8)
@given(v=st.sampled_from([math.nan, math.inf, -math.inf, -1.0, 1e300, -1e300]))
def test_ascent_one_cell(name, k, v):
    """One hostile cell in a column: a sane table or an error naming the column."""
    cols = {c: (dict(a) if isinstance(a, dict) else np.array(a, dtype=float)) for c, a in COLUMNS.items()}
    if name == "propellant":
        cols["propellant"]["lox"] = cols["propellant"]["lox"].copy()
        cols["propellant"]["lox"][k] = v
    else:
        cols[name][k] = v
    call("ascent.Ascent", lambda c: Ascent(STRUCTURE, TANKS, **c), name, None, cols, check=_ascent_sane)


@pytest.mark.parametrize("name", ["structure", "tanks", "distribution"])
@settings(max_examples=25)
@given(v=bad_values())
def test_ascent_structure_tanks_distribution(name, v):
    kw = dict(structure=STRUCTURE, tanks=TANKS, distribution="settled", **COLUMNS)
    call("ascent.Ascent", Ascent, name, kw, v, check=_ascent_sane)


@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ascent_views(v):
    call("ascent.Ascent.at", ASCENT.at, "t", {}, v, check=lambda s: _vehicle_sane(s.vehicle))
    call("ascent.Ascent.vehicle", ASCENT.vehicle, "i", {}, v, check=_vehicle_sane)
    call("ascent.Ascent.bending_frequencies", ASCENT.bending_frequencies, "n_modes", {}, v)
    call("ascent.Ascent.table", ASCENT.table, "n_modes", {}, v)


@settings(max_examples=10)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_ascent_plot(v):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    try:
        call("ascent.Ascent.plot", ASCENT.plot, "n_modes", {}, v, check=lambda ax: None)
        call("ascent.Ascent.plot", ASCENT.plot, "ax", {}, v, check=lambda ax: None)
    finally:
        plt.close("all")


@pytest.mark.parametrize("name", ["structure", "tanks", "propellant", "distribution"])
@settings(max_examples=25)
@given(v=st.one_of(bad_values(), bad_arrays()))
def test_vehicle_with_propellant(name, v):
    kw = dict(structure=STRUCTURE, tanks=TANKS, propellant=[4000.0], distribution="settled")
    call("ascent.vehicle_with_propellant", vehicle_with_propellant, name, kw, v, check=_vehicle_sane)


@pytest.mark.parametrize("name", ["loaded", "tanks"])
@settings(max_examples=25)
@given(v=bad_values())
def test_dry_structure(name, v):
    loaded = vehicle_with_propellant(STRUCTURE, TANKS, [8000.0])
    kw = dict(loaded=loaded, tanks=TANKS)
    call("ascent.dry_structure", dry_structure, name, kw, v, check=_vehicle_sane)


@pytest.mark.parametrize(
    "name",
    ["vehicle", "tanks", "burn_time", "thrust_to_weight", "diameter", "n_points", "burning", "distribution"],
)
@settings(max_examples=12)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_example_ascent_table(name, v):
    if name == "n_points" and isinstance(v, int) and not isinstance(v, bool) and 20 < v <= 10_000:
        v = 20  # a valid large count is a long run, not a hostile value
    call("ascent.example_ascent_table", example_ascent_table, name, dict(n_points=3), v, check=_ascent_sane)


# -- from_csv -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", ["path", "structure", "tanks", "distribution"])
@settings(max_examples=25)
@given(v=bad_values())
def test_from_csv_parameters(name, v, tmp_path_factory):
    folder = tmp_path_factory.mktemp("csv")
    good = ASCENT.to_csv(folder / "good.csv")
    if name == "path" and isinstance(v, str) and v:
        v = str(folder / "absent" / v.replace("/", "_").replace("\x00", "_"))
    kw = dict(path=good, structure=STRUCTURE, tanks=TANKS, distribution="settled")
    call("ascent.Ascent.from_csv", Ascent.from_csv, name, kw, v, check=_ascent_sane)


def _csv_with_cell(good: bytes, value: str) -> bytes:
    """The table with the thrust of its second data row replaced by ``value`` (line 3)."""
    lines = good.decode().splitlines()
    cells = lines[2].split(",")
    cells[1] = value
    lines[2] = ",".join(cells)
    return "\n".join(lines).encode("utf-8")


def _from_csv(path):
    return Ascent.from_csv(path, STRUCTURE, TANKS)


def test_from_csv_hostile_files(tmp_path):
    good = ASCENT.to_csv(tmp_path / "good.csv").read_bytes()
    files = fault_campaign.hostile_files(tmp_path / "h", good, lambda v: _csv_with_cell(good, v))
    lines = {}
    text = good.decode().splitlines()
    for what, content, line in [
        ("comment_then_bad", "\n".join([text[0], "# a comment", "", text[1], "1,2"] + text[2:]), 5),
        ("short_row", "\n".join(text[:2] + ["1,2,3"] + text[3:]), 3),
        ("nul_in_cell", "\n".join(text[:2] + [text[2].replace(",", ",\x00", 1)] + text[3:]), None),
        ("quote_open", "\n".join(text[:2] + ['"' + text[2]] + text[3:]), 3),
        ("huge_cell", "\n".join(text[:2] + [text[2] + "1" * 200_000] + text[3:]), 3),
        ("header_only", text[0] + "\n", None),
        ("duplicate_column", text[0] + ",time\n" + "\n".join(t + ",1" for t in text[1:] if t), None),
        ("many_columns", ",".join(f"c{k}" for k in range(100_000)) + "\n", None),
    ]:
        p = tmp_path / what
        p.write_bytes(content.encode("utf-8"))
        files[what] = p
        lines[what] = line
    for v in ("nan", "NaN", "inf", "-inf", "1e999"):
        lines[f"field_{v}"] = 3
    refused = set()
    for what, path in files.items():
        if (
            fault_campaign.file_call("ascent.Ascent.from_csv", _from_csv, path, _ascent_sane, lines.get(what))
            != "result"
        ):
            refused.add(what)
    assert fault_campaign.NEVER_READ <= refused
    assert {"garbage", "utf16", "bad_utf8", "field_nan", "field_inf", "huge_cell", "nul_in_cell"} <= refused


def test_from_csv_round_trip(tmp_path):
    a = Ascent.from_csv(ASCENT.to_csv(tmp_path / "a.csv"), STRUCTURE, TANKS)
    np.testing.assert_array_equal(a.propellant, ASCENT.propellant)
    assert Path(tmp_path / "a.csv").is_file()
