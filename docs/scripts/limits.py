"""The allowed ranges of a vehicle and the errors outside them, rendered when the docs are built.

``docs/conf.py`` calls :func:`write` before Sphinx reads the sources; ``docs/checking.md``
includes the file it writes. Nothing here is retyped from the core: the exported constants are
read from ``flexlv._core`` and every error message is the one flexlv raises today for the input
shown (its numbers come from the constants of ``rust/core/src/vehicle/layout.rs``).

Run on its own: ``.venv/bin/python docs/scripts/limits.py`` prints the tables.
"""

from __future__ import annotations

import math
from pathlib import Path

import flexlv
from flexlv import _core

#: The constants flexlv exports from its core, with what each bounds.
EXPORTED = [
    ("MAX_MODES", "most modes of a mode set (`n_modes` of the structure, the vehicle, the loop)"),
    ("MIN_L1", "shortest segment of the jointed beam, as a fraction of the length (`l1`)"),
    ("MIN_STIFFNESS", "softest joint spring, in units of EI/L (`kr`) and EI/L³ (`ks`)"),
    ("MAX_STIFFNESS", "stiffest finite joint spring, same units (inf: rigid)"),
    ("DEFAULT_N_MONITOR", "frequencies monitored for the critical force by default"),
    ("DEFAULT_P0_MAX", "default search limit of the critical force, P0·L²/EI (beyond: kind `none`)"),
    ("P0_LIMIT", "largest thrust and `p0_max` accepted, P0·L²/EI"),
    ("MAX_DAMPING", "largest modal damping ratio"),
    ("VEHICLE_MIN_PIECE", "shortest piece a point mass may cut on a vehicle, as a fraction of its length"),
]


def _vehicle(**change) -> flexlv.Vehicle:
    """A two-segment vehicle (20 m), one field changed: the inputs of the error table."""
    S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
    kw = {
        "segments": [
            S(length=4.0, ei=8.2e7, mass_per_length=300.0),
            S(length=16.0, ei=8.2e7, mass_per_length=300.0),
        ],
        "joints": [J(kr=2e8, ks=1e9)],
        "point_masses": [P(x=1.0, mass=300.0, inertia=30.0)],
    }
    kw.update(change)
    return flexlv.Vehicle(**kw)


def _cases():
    """(core constant, input shown, thunk that raises)."""
    S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass
    seg = S(length=1.0, ei=8.2e7, mass_per_length=300.0)
    nominal = _vehicle()
    return [
        (
            "MAX_SEGMENTS",
            "65 segments",
            lambda: _vehicle(segments=[seg] * 65, joints=[J(kr=2e8, ks=1e9)] * 64),
        ),
        (
            "MAX_POINT_MASSES",
            "257 point masses",
            lambda: _vehicle(point_masses=[P(x=20.0 * i / 256, mass=1.0) for i in range(257)]),
        ),
        (
            "MAX_PROPERTY_RATIO",
            "`segments[1].ei` 1e5 times `segments[0].ei`",
            lambda: _vehicle(
                segments=[
                    S(length=4.0, ei=8.2e7, mass_per_length=300.0),
                    S(length=16.0, ei=8.2e12, mass_per_length=300.0),
                ]
            ),
        ),
        ("JOINT_STIFFNESS_RANGE", "`Joint(kr=1e-3, ks=1e9)`", lambda: _vehicle(joints=[J(kr=1e-3, ks=1e9)])),
        ("JOINT_STIFFNESS_RANGE", "`Joint(kr=2e8, ks=1e30)`", lambda: _vehicle(joints=[J(kr=2e8, ks=1e30)])),
        (
            "MAX_DASHPOT",
            "`Joint(kr=2e8, ks=1e9, cr=1e20)`",
            lambda: _vehicle(joints=[J(kr=2e8, ks=1e9, cr=1e20)]),
        ),
        (
            "MIN_PIECE",
            "`PointMass(x=4.00001, ...)`, 10 µm from the joint at 4 m",
            lambda: _vehicle(point_masses=[P(x=4.00001, mass=10.0)]),
        ),
        (
            "MAX_POINT_MASS",
            "`PointMass(x=2.0, mass=1e9)`",
            lambda: _vehicle(point_masses=[P(x=2.0, mass=1e9)]),
        ),
        (
            "—",
            "`PointMass(x=25.0, ...)` on a 20 m vehicle",
            lambda: _vehicle(point_masses=[P(x=25.0, mass=10.0)]),
        ),
        ("—", "no joint between two segments", lambda: _vehicle(joints=[])),
        (
            "—",
            "`Segment(ei=-1.0, ...)`",
            lambda: _vehicle(segments=[S(length=4.0, ei=-1.0, mass_per_length=300.0), seg]),
        ),
        ("MAX_MODES", "`critical_thrust(n_modes=1000)`", lambda: nominal.critical_thrust(n_modes=1000)),
        ("—", "`elastic_model(p0, x_imu=30.0)`", lambda: nominal.elastic_model(1e6, x_imu=30.0)),
        (
            "—",
            "`Segment(length=True, ...)`",
            lambda: _vehicle(segments=[S(length=True, ei=8.2e7, mass_per_length=300.0), seg]),
        ),
    ]


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def exported_table() -> str:
    rows = ["| `flexlv._core` constant | value | bounds |", "|---|---|---|"]
    for name, what in EXPORTED:
        value = getattr(_core, name)
        shown = f"{value:g}" if isinstance(value, float) and math.isfinite(value) else str(value)
        rows.append(f"| `{name}` | {shown} | {what} |")
    return "\n".join(rows)


def error_table() -> str:
    rows = ["| rule (core constant) | input | what flexlv raises |", "|---|---|---|"]
    for name, shown, thunk in _cases():
        try:
            thunk()
        except (ValueError, TypeError) as exc:
            message = f"`{type(exc).__name__}`: {_cell(str(exc))}"
        else:  # an input the tool accepts now: say so rather than show a stale message
            message = "accepted (no error)"
        rule = name if name == "—" else f"`{name}`"
        rows.append(f"| {rule} | {shown} | {message} |")
    return "\n".join(rows)


def markdown() -> str:
    return (
        f"<!-- generated by docs/scripts/limits.py for flexlv {flexlv.__version__}; do not edit -->\n\n"
        + exported_table()
        + "\n\n"
        + error_table()
        + "\n"
    )


def write(path: Path) -> None:
    """Write the tables to ``path`` (only when they change)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    text = markdown()
    if not path.exists() or path.read_text() != text:
        path.write_text(text)


if __name__ == "__main__":
    print(markdown())
