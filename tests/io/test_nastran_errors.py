"""Malformed or unsupported bulk data: a ValueError naming the file, the line and the card."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

import flexlv
from flexlv.io import nastran, read_vehicle

sys.path.insert(0, str(Path(__file__).parent))
from bulk_writer import write_vehicle  # noqa: E402

GOOD = """BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
GRID,3,,2.,0.,0.
CBAR,11,5,1,2,0.,0.,1.
CBAR,12,5,2,3,0.,0.,1.
PBAR,5,1,1.,1.,1.,1.
MAT1,1,7.+10,,.3,2700.
ENDDATA
"""


def deck(tmp_path, text: str, name: str = "m.bdf") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_the_good_deck_reads(tmp_path):
    v = read_vehicle(deck(tmp_path, GOOD))
    assert v.length == 2.0 and len(v.segments) == 1


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (
            ("GRID,3,,2.,0.,0.", "GRID,3,,2.x,0.,0."),
            r"m\.bdf, line 4: GRID: field 4 = '2\.X' is not a real number",
        ),
        (("CBAR,12,5,2,3", "CBAR,12,5.,2,3"), r"line 6: CBAR: field 3 = '5\.' is not an integer"),
        (
            ("PBAR,5,1,", "PBAR,5,7,"),
            r"PBAR 5 \(m\.bdf, line 7\) references material 7, which is not defined",
        ),
        (
            ("CBAR,12,5,2,3", "CBAR,12,6,2,3"),
            r"CBAR 12 \(m\.bdf, line 6\) references property 6, which is not defined",
        ),
        (("GRID,3,,2.,0.,0.", "GRID,3,,2.,0.,.5"), r"GRID 3 \(m\.bdf, line 4\) is off the stick's line"),
        (("CBAR,12,5,2,3", "CBAR,12,5,2,1"), r"grid 1 .* joins 2 elements .*CBAR 11.*CBAR 12"),
        (("MAT1,1,7.+10,,.3", "MAT1,1,,,.3"), r"MAT1 1 \(m\.bdf, line 8\): E and G may not both be blank"),
        (
            ("GRID,1,,0.,0.,0.", "GRID,1,3,0.,0.,0."),
            r"GRID 1 \(m\.bdf, line 2\) uses coordinate system 3, which is not defined",
        ),
        (("CBAR,11,5,1,2,0.,0.,1.", "CBAR,11,5,1,2,0.,0.,1.\n,1"), r"CBAR 11 .*pin flags"),
        (("PBAR,5,1,1.,1.,1.,1.", "PBAR,5,1,1.,1.,2.,1."), None),  # I1 != I2 with v along z: fine
        (
            ("MAT1,1,7.+10,,.3", "MAT1,1,,2.6+10,"),
            r"CBAR 11 .*: EI = 0 in the pitch plane \(E = 0 of its MAT1",
        ),
        (
            ("MAT1,1,7.+10,,.3,2700.", "MAT1,1,7.+10,,.3,"),
            r"CBAR 11 .*: mass per length WTMASS \(RHO A \+ NSM\) = 0",
        ),
    ],
)
def test_malformed_cards(tmp_path, change, match):
    text = GOOD.replace(*change)
    assert text != GOOD
    p = deck(tmp_path, text)
    if match is None:
        read_vehicle(p)
        return
    with pytest.raises(ValueError, match=match):
        read_vehicle(p)


def test_unsupported_cards_referenced_by_the_stick(tmp_path):
    text = GOOD.replace("PBAR,5,1,1.,1.,1.,1.", "PBARL,5,1,,TUBE\n,1.,.9")
    with pytest.raises(
        ValueError, match=r"CBAR 11 \(m\.bdf, line 5\) references property 5, a PBARL \(m\.bdf, line 7\)"
    ):
        read_vehicle(deck(tmp_path, text))
    text = GOOD.replace("ENDDATA", "CORD2C,3,,0.,0.,0.,0.,0.,1.\n,1.,0.,0.\nENDDATA").replace(
        "GRID,2,,1.,", "GRID,2,3,1.,"
    )
    with pytest.raises(ValueError, match=r"GRID 2 \(m\.bdf, line 3\) uses coordinate system 3, a CORD2C"):
        read_vehicle(deck(tmp_path, text))
    text = GOOD.replace("ENDDATA", "CORD2R,4,,0.,0.,0.,1.,0.,0.\n,0.,0.,1.\nENDDATA").replace(
        "GRID,2,,1.,", "GRID,2,4,1.,"
    )
    with pytest.raises(ValueError, match=r"CORD2R 4 .* is rotated"):
        read_vehicle(deck(tmp_path, text))
    # a translated CORD2R with the basic axes is read
    text = GOOD.replace("ENDDATA", "CORD2R,4,,5.,0.,0.,5.,0.,1.\n,6.,0.,0.\nENDDATA").replace(
        "GRID,3,,2.,", "GRID,3,4,-3.,"
    )
    assert read_vehicle(deck(tmp_path, text)).length == 2.0
    # a shell anywhere is not a stick model
    text = GOOD.replace("ENDDATA", "CQUAD4,99,1,1,2,3,3\nENDDATA")
    with pytest.raises(ValueError, match=r"line 9: CQUAD4 is not a card of a beam-stick model"):
        read_vehicle(deck(tmp_path, text))
    # a rigid element too
    text = GOOD.replace("ENDDATA", "RBE2,99,1,123456,2\nENDDATA")
    with pytest.raises(ValueError, match=r"RBE2 is not a card of a beam-stick model"):
        read_vehicle(deck(tmp_path, text))


def test_continuation_errors(tmp_path):
    small = (
        "BEGIN BULK\nGRID    1               0.      0.      0.\nGRID    2               1.      0.      0.\n"
        "CBAR    11      5       1       2       0.      0.      1.              +A\n"
        "+B      \n"
        "PBAR    5       1       1.      1.      1.      1.\nMAT1    1       7.+10           .3      2700.\n"
    )
    with pytest.raises(ValueError, match=r"line 5: continuation marker '\+B' does not match '\+A'"):
        read_vehicle(deck(tmp_path, small))
    with pytest.raises(ValueError, match=r"line 2: a continuation line without an entry above it"):
        read_vehicle(deck(tmp_path, "BEGIN BULK\n+       1\n"))
    large = "BEGIN BULK\nGRID*   1                               0.              0.\n+       0.\n"
    with pytest.raises(ValueError, match=r"line 3: GRID: a large-field line needs its second half"):
        read_vehicle(deck(tmp_path, large))
    with pytest.raises(ValueError, match=r"line 2: a free-field line holds at most 8 data fields"):
        read_vehicle(deck(tmp_path, "BEGIN BULK\nGRID,1,,0.,0.,0.,,,,,,,\n"))
    with pytest.raises(ValueError, match=r"line 2: '1GRID' is not a bulk-data card name"):
        read_vehicle(deck(tmp_path, "BEGIN BULK\n1GRID   1\n"))


def test_branch_and_disconnected_and_backwards(tmp_path):
    branch = GOOD.replace("ENDDATA", "GRID,4,,1.,.5,0.\nCBAR,13,5,2,4,0.,0.,1.\nENDDATA")
    with pytest.raises(ValueError, match=r"grid 2 .* joins 3 elements .*branches"):
        read_vehicle(deck(tmp_path, branch))
    apart = GOOD.replace("ENDDATA", "GRID,4,,5.,0.,0.\nGRID,5,,6.,0.,0.\nCBAR,13,5,4,5,0.,0.,1.\nENDDATA")
    with pytest.raises(ValueError, match="the stick is in 2 pieces"):
        read_vehicle(deck(tmp_path, apart))
    zigzag = GOOD.replace("GRID,3,,2.,0.,0.", "GRID,3,,.5,0.,0.")
    with pytest.raises(ValueError, match="runs backwards"):
        read_vehicle(deck(tmp_path, zigzag))
    empty = "BEGIN BULK\nGRID,1,,0.,0.,0.\nENDDATA\n"
    with pytest.raises(ValueError, match="no CBAR or CBEAM"):
        read_vehicle(deck(tmp_path, empty))


def test_joint_errors(tmp_path):
    v = flexlv.Vehicle(
        segments=[flexlv.Segment(5.0, 3.0e10, 1000.0), flexlv.Segment(7.0, 4.0e10, 1600.0)],
        joints=[flexlv.Joint(kr=1.5e9, ks=4.0e9)],
    )
    path = write_vehicle(v, tmp_path / "j.bdf", "free")
    text = path.read_text()
    assert "CELAS2,106,1.5+9,5,5,6,5\n" in text
    only_ks = text.replace("CELAS2,106,1.5+9,5,5,6,5\n", "")
    with pytest.raises(ValueError, match=r"has no spring in component 5, its kr"):
        read_vehicle(deck(tmp_path, only_ks, "j2.bdf"))
    grounded = text.replace("CELAS2,106,1.5+9,5,5,6,5", "CELAS2,106,1.5+9,5,5,,")
    assert grounded != text
    with pytest.raises(ValueError, match="a grounded spring"):
        read_vehicle(deck(tmp_path, grounded, "j3.bdf"))
    apart = text.replace("GRID,6,,5.,", "GRID,6,,5.5,")
    assert apart != text
    with pytest.raises(ValueError, match=r"CELAS2 105 .* connects grids 5 and 6, 0.5 apart"):
        read_vehicle(deck(tmp_path, apart, "j4.bdf"))
    spc = text.replace("EIGRL", "SPC1,1,35,3\nEIGRL")
    with pytest.raises(ValueError, match=r"SPC1 1 .* constrains component\(s\) 35 of stick grid 3"):
        read_vehicle(deck(tmp_path, spc, "j5.bdf"))
    ok_spc = text.replace("EIGRL", "SPC1,1,1246,1,THRU,3\nEIGRL")
    read_vehicle(deck(tmp_path, ok_spc, "j6.bdf"))  # out-of-plane constraints leave the pitch free


def test_point_mass_errors(tmp_path):
    v = flexlv.Vehicle(
        segments=[flexlv.Segment(5.0, 3.0e10, 1000.0), flexlv.Segment(7.0, 4.0e10, 1600.0)],
        joints=[flexlv.Joint(kr=1.5e9, ks=4.0e9)],
        point_masses=[flexlv.PointMass(x=5.0, mass=800.0, inertia=60.0)],
    )
    text = write_vehicle(v, tmp_path / "pm.bdf", "free").read_text()
    assert "CONM2,500,5," in text
    with pytest.raises(ValueError, match=r"CONM2 500 .* the tail-side grid of a joint.*put it on grid 5"):
        read_vehicle(deck(tmp_path, text.replace("CONM2,500,5,", "CONM2,500,6,"), "a.bdf"))
    with pytest.raises(ValueError, match=r"CONM2 500 .* grid 77, which is not a grid of the stick"):
        read_vehicle(deck(tmp_path, text.replace("CONM2,500,5,", "CONM2,500,77,"), "b.bdf"))
    off = text.replace("CONM2,500,5,,8.+2", "CONM2,500,5,,8.+2,,.2")
    assert off != text
    with pytest.raises(ValueError, match="a lateral offset"):
        read_vehicle(deck(tmp_path, off, "c.bdf"))
    axial = text.replace("CONM2,500,5,,8.+2", "CONM2,500,5,,8.+2,1.5")
    w = read_vehicle(deck(tmp_path, axial, "d.bdf"))
    assert (
        w.point_masses[0].x == 6.5 and w.point_masses[0].mass == 800.0 and w.point_masses[0].inertia == 60.0
    )
    absolute = text.replace("CONM2,500,5,,8.+2", "CONM2,500,5,-1,8.+2,3.,0.,0.")
    assert read_vehicle(deck(tmp_path, absolute, "e.bdf")).point_masses[0].x == 3.0


def test_include_rules(tmp_path):
    (tmp_path / "sub").mkdir()
    body = GOOD.replace("BEGIN BULK\n", "").replace("ENDDATA\n", "")
    (tmp_path / "sub" / "stick.bdf").write_text(body)
    main = deck(tmp_path, "SOL 103\nCEND\nBEGIN BULK\nINCLUDE 'sub/stick.bdf'\nENDDATA\n", "main.dat")
    assert read_vehicle(main).length == 2.0
    (tmp_path / "a.bdf").write_text("INCLUDE 'b.bdf'\n")
    (tmp_path / "b.bdf").write_text("INCLUDE 'a.bdf'\n")
    with pytest.raises(ValueError, match=r"INCLUDE loop: a\.bdf -> b\.bdf -> a\.bdf"):
        read_vehicle(tmp_path / "a.bdf")
    with pytest.raises(ValueError, match="cannot read"):
        read_vehicle(deck(tmp_path, "BEGIN BULK\nINCLUDE 'missing.bdf'\n", "m2.bdf"))
    with pytest.raises(ValueError, match="closing quote"):
        read_vehicle(deck(tmp_path, "BEGIN BULK\nINCLUDE 'open\n", "m3.bdf"))


def test_only_regular_files_of_limited_size(tmp_path, monkeypatch):
    with pytest.raises(ValueError, match="is not a regular file"):
        read_vehicle(tmp_path)
    if hasattr(os, "mkfifo"):
        fifo = tmp_path / "pipe.bdf"
        os.mkfifo(fifo)
        with pytest.raises(ValueError, match="is not a regular file"):
            read_vehicle(fifo)  # returns at once: a FIFO is never opened
    p = deck(tmp_path, GOOD)
    monkeypatch.setattr(nastran, "MAX_FILE_BYTES", 50)
    with pytest.raises(ValueError, match=r"bytes, larger than allowed: at most 50"):
        read_vehicle(p)
    monkeypatch.undo()
    (tmp_path / "bin.bdf").write_bytes(b"GRID\x00\x01")
    with pytest.raises(ValueError, match="binary file"):
        read_vehicle(tmp_path / "bin.bdf")


def test_parameters_are_checked(tmp_path):
    p = deck(tmp_path, GOOD)
    with pytest.raises(ValueError, match=r"plane = 'yz'; allowed: 'xz' \(T3, R2\) or 'xy' \(T2, R3\)"):
        read_vehicle(p, plane="yz")
    with pytest.raises(ValueError, match="nose = 'top'"):
        read_vehicle(p, nose="top")
    with pytest.raises(ValueError, match="x_imu"):
        read_vehicle(p, x_imu=5.0)


def test_mat1_rule_for_a_blank_e(tmp_path):
    # E blank, G and NU given: E = 2 (1 + NU) G
    v = read_vehicle(deck(tmp_path, GOOD.replace("MAT1,1,7.+10,,.3", "MAT1,1,,2.5+10,.4")))
    assert v.segments[0].ei == 2.0 * 1.4 * 2.5e10
