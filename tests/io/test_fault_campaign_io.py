"""The fault campaign of the Nastran readers: every parameter of read_vehicle, read_stick,
read_bulk, read_punch, read_f06_eigenvalues, read_modal_vehicle and parse_real with hostile
values, and every reader with hostile files (folders, FIFOs, devices, huge or binary files, bad
encodings, NaN fields, over-long lines, INCLUDE loops), each under a guard that turns a hang
into a failure (see tests/fault_campaign.py)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fault_campaign
import flexlv
from fault_campaign import assert_finite, bad_arrays, bad_counts, bad_values, call
from flexlv.io import (
    parse_real,
    read_bulk,
    read_f06_eigenvalues,
    read_modal_vehicle,
    read_punch,
    read_stick,
    read_vehicle,
)

sys.path.insert(0, str(Path(__file__).parent))
from punch_writer import write_f06_table  # noqa: E402
from test_nastran_modes import fe_run, jointed  # noqa: E402


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A valid SOL 103 run: bulk data, punch and .f06 of a jointed vehicle."""
    folder = tmp_path_factory.mktemp("run")
    v = jointed()
    bdf, pch, fe, w2, phi, nodes, eigen = fe_run(v, folder, n_elastic=3, extra_planes=False)
    f06 = write_f06_table(folder / "run_table.f06", eigen, np.ones(eigen.size))
    return dict(bdf=bdf, pch=pch, f06=f06, vehicle=v)


def _path_value(v, folder: Path):
    """A hostile value for a path parameter; a string becomes a name in a fresh folder (it must
    not read or write the folder the suite runs from)."""
    if isinstance(v, str) and v:
        return str(folder / "absent" / v.replace("/", "_").replace("\x00", "_"))
    return v


def _vehicle_sane(v) -> None:
    assert isinstance(v, flexlv.Vehicle)
    assert np.isfinite(v.length) and v.length > 0 and np.isfinite(v.mass) and v.mass > 0


def _modal_sane(mv) -> None:
    assert isinstance(mv, flexlv.ModalVehicle)
    assert_finite(np.asarray(mv.frequencies))
    assert np.all(np.asarray(mv.frequencies) > 0)
    assert_finite(np.asarray(mv.damping))


def _stick_sane(s) -> None:
    _vehicle_sane(s.vehicle)
    assert_finite(np.array(list(s.grids.values())))


# -- parameters ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "entry,fn,check",
    [("io.read_vehicle", read_vehicle, _vehicle_sane), ("io.read_stick", read_stick, _stick_sane)],
)
@pytest.mark.parametrize("name", ["path", "plane", "nose", "x_imu", "x_force"])
@settings(max_examples=20)
@given(v=bad_values())
def test_read_stick_parameters(entry, fn, check, name, v, run, tmp_path_factory):
    if name == "path":
        v = _path_value(v, tmp_path_factory.mktemp("p"))
    call(entry, fn, name, dict(path=run["bdf"], x_imu=2.5), v, check=check)


@pytest.mark.parametrize("name", ["path", "subcase"])
@settings(max_examples=30)
@given(v=st.one_of(bad_values(), bad_counts()))
def test_read_punch_parameters(name, v, run, tmp_path_factory):
    if name == "path":
        v = _path_value(v, tmp_path_factory.mktemp("p"))

    call("io.read_punch", read_punch, name, dict(path=run["pch"], subcase=None), v, check=_eigenvalues_sane)


def _eigenvalues_sane(t) -> None:
    assert_finite(np.asarray(t.eigenvalues))


@pytest.mark.parametrize(
    "entry,fn,check",
    [
        ("io.read_bulk", read_bulk, lambda b: None),
        ("io.read_f06_eigenvalues", read_f06_eigenvalues, _eigenvalues_sane),
    ],
)
@settings(max_examples=30)
@given(v=bad_values())
def test_reader_path(entry, fn, check, v, tmp_path_factory):
    call(entry, fn, "path", {}, _path_value(v, tmp_path_factory.mktemp("p")), check=check)


MODAL_NAMES = [
    "path",
    "results",
    "eigenvalue_table",
    "plane",
    "nose",
    "x_imu",
    "x_force",
    "damping",
    "n_modes",
    "rigid_below_hz",
    "subcase",
]


@pytest.mark.parametrize("name", MODAL_NAMES)
@settings(max_examples=20)
@given(v=st.one_of(bad_values(), bad_counts(), bad_arrays()))
def test_read_modal_vehicle_parameters(name, v, run, tmp_path_factory):
    if name in ("path", "results", "eigenvalue_table"):
        v = _path_value(v, tmp_path_factory.mktemp("p"))
    kw = dict(path=run["bdf"], results=run["pch"], x_imu=2.5)
    call("io.read_modal_vehicle", read_modal_vehicle, name, kw, v, check=_modal_sane)


@settings(max_examples=60)
@given(v=st.one_of(bad_values(), st.text(max_size=20)))
def test_parse_real(v):
    call("io.parse_real", parse_real, "text", {}, v, check=lambda x: assert_finite(x))


def test_parse_real_message_names_the_text():
    """parse_real's errors quote the field (its callers add the file, line and field number)."""
    for t in ("abc", "1+5", "1.e999", "nan", "inf"):
        with pytest.raises(ValueError, match=re.escape(repr(t))):
            parse_real(t)


# -- hostile files ---------------------------------------------------------------------------------
def _bulk_with_field(good: bytes, value: str) -> bytes:
    """The deck with the x of its first GRID replaced by ``value`` (small or large field)."""
    lines = good.decode("latin-1").split("\n")
    for i, ln in enumerate(lines):
        if ln.startswith("GRID*"):
            lines[i] = ln[:40] + f"{value:<16}"[:16] + ln[56:]
            return "\n".join(lines).encode("utf-8")
        if ln.startswith("GRID"):
            lines[i] = ln[:24] + f"{value:<8}"[:8] + ln[32:]
            return "\n".join(lines).encode("utf-8")
    raise AssertionError("no GRID")


def _grid_line(data: bytes) -> int:
    for i, ln in enumerate(data.decode("utf-8", "replace").split("\n"), start=1):
        if ln.startswith("GRID"):
            return i
    raise AssertionError("no GRID")


def test_bulk_readers_hostile_files(run, tmp_path):
    good = run["bdf"].read_bytes()
    files = fault_campaign.hostile_files(tmp_path, good, lambda v: _bulk_with_field(good, v))
    # INCLUDE loops, an INCLUDE of a device, of a FIFO and of a folder
    (tmp_path / "loop_a.bdf").write_text("BEGIN BULK\nINCLUDE 'loop_b.bdf'\nENDDATA\n")
    (tmp_path / "loop_b.bdf").write_text("INCLUDE 'loop_a.bdf'\n")
    (tmp_path / "self.bdf").write_text("BEGIN BULK\nINCLUDE 'self.bdf'\nENDDATA\n")
    (tmp_path / "inc_zero.bdf").write_text("BEGIN BULK\nINCLUDE '/dev/zero'\nENDDATA\n")
    (tmp_path / "inc_fifo.bdf").write_text(f"BEGIN BULK\nINCLUDE '{files['fifo']}'\nENDDATA\n")
    (tmp_path / "inc_dir.bdf").write_text("BEGIN BULK\nINCLUDE '.'\nENDDATA\n")
    deep = tmp_path / "deep"
    deep.mkdir()
    for k in range(40):
        (deep / f"d{k}.bdf").write_text(f"INCLUDE 'd{k + 1}.bdf'\n")
    (deep / "d40.bdf").write_text("ENDDATA\n")
    # 60 MB in 6 includes of 10 MB (each under the per-file limit, together over the deck's)
    (tmp_path / "fat.bdf").write_text("BEGIN BULK\n" + "".join(f"INCLUDE 'fat{k}.inc'\n" for k in range(6)))
    for k in range(6):
        (tmp_path / f"fat{k}.inc").write_bytes(b"$" + b" " * 9_999_998 + b"\n")
    for name in ("loop_a.bdf", "self.bdf", "inc_zero.bdf", "inc_fifo.bdf", "inc_dir.bdf", "fat.bdf"):
        files[name] = tmp_path / name
    files["d0.bdf"] = deep / "d0.bdf"
    lines = {f"field_{v}": _grid_line(good) for v in ("nan", "NaN", "inf", "-inf", "1e999", "0x10", "1_0")}
    refused = set()
    for what, path in files.items():
        if (
            fault_campaign.file_call(
                "io.read_vehicle", lambda p: read_vehicle(p, x_imu=2.5), path, _vehicle_sane, lines.get(what)
            )
            != "result"
        ):
            refused.add(what)
        fault_campaign.file_call("io.read_bulk", read_bulk, path, lambda b: None)
    assert fault_campaign.NEVER_READ <= refused
    assert {
        "loop_a.bdf",
        "self.bdf",
        "inc_zero.bdf",
        "inc_fifo.bdf",
        "d0.bdf",
        "fat.bdf",
        "garbage",
    } <= refused
    assert {f"field_{v}" for v in ("nan", "inf", "-inf", "1e999")} <= refused


def _punch_with_field(good: bytes, value: str) -> bytes:
    lines = good.decode("latin-1").split("\n")
    for i, ln in enumerate(lines):
        if ln[10:18].strip() == "G":
            lines[i] = ln[:18] + f"{value:>18}"[-18:] + ln[36:]
            return "\n".join(lines).encode("utf-8")
    raise AssertionError("no grid record")


def test_results_readers_hostile_files(run, tmp_path):
    good = run["pch"].read_bytes()
    files = fault_campaign.hostile_files(tmp_path, good, lambda v: _punch_with_field(good, v))
    eig = good.decode().split("\n")
    for k, ln in enumerate(eig):
        if ln.startswith("$EIGENVALUE"):
            for v in ("NAN", "INF", "-1.0E+300"):
                bad = list(eig)
                bad[k] = f"$EIGENVALUE = {v:>14}  MODE = {1:>5}"
                (tmp_path / f"eig_{v}").write_text("\n".join(bad))
                files[f"eig_{v}"] = tmp_path / f"eig_{v}"
            break
    huge_mode = good.decode().replace("MODE =     1", "MODE = 99999999999999999999", 1)
    (tmp_path / "mode_huge").write_text(huge_mode)
    files["mode_huge"] = tmp_path / "mode_huge"
    refused = set()
    for what, path in files.items():
        o1 = fault_campaign.file_call(
            "io.read_punch", read_punch, path, lambda e: assert_finite(np.asarray(e.eigenvalues))
        )
        o2 = fault_campaign.file_call(
            "io.read_modal_vehicle",
            lambda p: read_modal_vehicle(run["bdf"], results=p, x_imu=2.5),
            path,
            _modal_sane,
        )
        o3 = fault_campaign.file_call(
            "io.read_f06_eigenvalues",
            read_f06_eigenvalues,
            path,
            lambda t: assert_finite(np.asarray(t.eigenvalues)),
        )
        o4 = fault_campaign.file_call(
            "io.read_modal_vehicle",
            lambda p: read_modal_vehicle(run["bdf"], results=run["pch"], eigenvalue_table=p, x_imu=2.5),
            path,
            _modal_sane,
        )
        if "result" not in (o1, o2):
            refused.add(what)
        assert o3 != "result" and o4 != "result", f"{what} read as an eigenvalue table"
    # 30 MB is within the results readers' limit (a punch file of a large model): read or refused
    assert (fault_campaign.NEVER_READ - {"big_30MB"}) | {"garbage"} <= refused
    assert {"eig_NAN", "eig_INF", "field_nan", "field_inf"} <= refused


def test_modal_vehicle_bulk_hostile_files(run, tmp_path):
    """The bulk data of read_modal_vehicle: the same refusals as read_vehicle."""
    good = run["bdf"].read_bytes()
    files = fault_campaign.hostile_files(tmp_path, good)
    for path in files.values():
        fault_campaign.file_call(
            "io.read_modal_vehicle",
            lambda p: read_modal_vehicle(p, results=run["pch"], x_imu=2.5),
            path,
            _modal_sane,
        )
