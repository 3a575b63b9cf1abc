"""Vehicle fields named by path: ``segments[i].length | ei | mass_per_length | shear_stiffness |
rotary_inertia``, ``joints[i].kr |
ks | cr | cs``, ``point_masses[i].x | mass | inertia`` — the axes of the stability maps and the
dispersed structure of :func:`flexlv.dispersions`.

The paper's map (:func:`flexlv.stability_map`) has the non-dimensional axes ``l1`` (joint
position, the vehicle length fixed), ``kr`` and ``ks`` of the jointed beam ``L = EI = m = 1``.
"""

from __future__ import annotations

import dataclasses
import re
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from flexlv.dynamics.vehicle import Vehicle

__all__ = [
    "CONTROL_AXES",
    "FIELDS",
    "PAPER_AXES",
    "UNITS",
    "axis_description",
    "axis_unit",
    "parse_path",
    "path_name",
    "structure_json",
    "vehicle_from_json",
    "vehicle_json",
    "vehicle_of",
]

#: Each vehicle field: its SI unit and what it is.
_FIELD_INFO = {
    ("segments", "length"): ("m", "segment length"),
    ("segments", "ei"): ("N m^2", "segment bending stiffness"),
    ("segments", "mass_per_length"): ("kg/m", "segment mass per length"),
    ("segments", "shear_stiffness"): ("N", "segment shear stiffness kappa G A"),
    ("segments", "rotary_inertia"): ("kg m", "segment rotary inertia per length"),
    ("joints", "kr"): ("N m/rad", "joint rotational spring"),
    ("joints", "ks"): ("N/m", "joint shear spring"),
    ("joints", "cr"): ("N m s/rad", "joint rotational dashpot"),
    ("joints", "cs"): ("N s/m", "joint shear dashpot"),
    ("point_masses", "x"): ("m", "point mass position from the nose"),
    ("point_masses", "mass"): ("kg", "point mass"),
    ("point_masses", "inertia"): ("kg m^2", "point mass rotary inertia"),
}
#: The fields of each list of a vehicle.
FIELDS = {
    part: tuple(f for p, f in _FIELD_INFO if p == part) for part in ("segments", "joints", "point_masses")
}
#: SI unit of each vehicle field.
UNITS = {k: unit for k, (unit, _) in _FIELD_INFO.items()}
_DESCRIPTION = {k: what for k, (_, what) in _FIELD_INFO.items()}
#: The paper's map axes and their units / descriptions.
PAPER_AXES = ("l1", "kr", "ks")
_PAPER = {
    "l1": ("L", "joint position from the nose"),
    "kr": ("EI/L", "rotational joint stiffness"),
    "ks": ("EI/L^3", "shear joint stiffness"),
}
_PATH = re.compile(r"^(segments|joints|point_masses)\[(\d{1,6})\]\.([a-z_]{1,20})$")
#: The direction-control axes of a vehicle map (:class:`flexlv.DirectionControl`'s fields):
#: name -> (unit, description).
CONTROL_AXES = {
    "control.gain": ("rad/rad", "direction-control gain"),
    "control.sensor_x": ("m", "direction-control sensor position from the nose"),
}
_ALLOWED = (
    "segments[i].(length|ei|mass_per_length|shear_stiffness|rotary_inertia), joints[i].(kr|ks|cr|cs), "
    "point_masses[i].(x|mass|inertia)"
)

Path_ = tuple[str, int, str]


def parse_path(vehicle, path, what: str = "parameters") -> Path_:
    """``(list, index, field)`` of a field path of ``vehicle``; a ValueError naming ``what`` and
    the path otherwise (TypeError for a key that is not a string)."""
    if not isinstance(path, str):
        raise TypeError(f"{what}: keys must be strings like 'joints[0].kr', got {path!r}")
    m = _PATH.match(path)
    if not m:
        raise ValueError(f"{what}: {path!r} is not a vehicle field; allowed: {_ALLOWED}")
    lst, i, f = m.group(1), int(m.group(2)), m.group(3)
    items = getattr(vehicle, lst)
    if i >= len(items):
        have = f"index 0..{len(items) - 1}" if items else "none"
        raise ValueError(f"{what}: {path!r}: the vehicle has {len(items)} {lst} ({have})")
    if f not in FIELDS[lst]:
        raise ValueError(f"{what}: {path!r}: {lst} have the fields {', '.join(FIELDS[lst])}")
    return lst, i, f


def path_name(p: Path_) -> str:
    if p[0] == "control":
        return f"control.{p[2]}"
    return f"{p[0]}[{p[1]}].{p[2]}"


def _axis(name: str) -> tuple[str, str]:
    """The unit and description of a map axis (a field path, a control axis or one of the
    paper's axes); ``("", name)`` for another name."""
    if name in _PAPER:
        return _PAPER[name]
    if name in CONTROL_AXES:
        return CONTROL_AXES[name]
    m = _PATH.match(name)
    if m is None:
        return "", name
    key = (m.group(1), m.group(3))
    return UNITS[key], _DESCRIPTION[key]


def axis_unit(name: str) -> str:
    """The unit of a map axis (a field path or one of the paper's axes)."""
    return _axis(name)[0]


def axis_description(name: str) -> str:
    """What a map axis is (a field path or one of the paper's axes)."""
    return _axis(name)[1]


def vehicle_of(vehicle, changes) -> Vehicle:
    """``vehicle``'s structure with the ``changes`` ``(list, index, field, value)`` applied (the
    default IMU and force point: the critical thrust depends on neither)."""
    from flexlv.dynamics.vehicle import Vehicle

    lists = {
        "segments": list(vehicle.segments),
        "joints": list(vehicle.joints),
        "point_masses": list(vehicle.point_masses),
    }
    for lst, i, f, v in changes:
        lists[lst][i] = dataclasses.replace(lists[lst][i], **{f: float(v)})
    return Vehicle(lists["segments"], lists["joints"], lists["point_masses"])


def structure_json(vehicle) -> dict:
    return {
        "segments": [dataclasses.asdict(s) for s in vehicle.segments],
        "joints": [dataclasses.asdict(j) for j in vehicle.joints],
        "point_masses": [dataclasses.asdict(p) for p in vehicle.point_masses],
    }


def vehicle_json(vehicle) -> dict:
    return {**structure_json(vehicle), "x_imu": vehicle.x_imu, "x_force": vehicle.x_force}


def vehicle_from_json(d) -> Vehicle:
    from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle

    if not isinstance(d, dict) or set(d) != {"segments", "joints", "point_masses", "x_imu", "x_force"}:
        raise ValueError("a vehicle needs exactly segments, joints, point_masses, x_imu, x_force")
    lists: dict[str, list[Any]] = {}
    for key, cls in (("segments", Segment), ("joints", Joint), ("point_masses", PointMass)):
        items = d[key]
        if not isinstance(items, list) or len(items) > 10_000 or not all(isinstance(x, dict) for x in items):
            raise ValueError(f"{key} must be a list of tables")
        lists[key] = [cls(**x) for x in items]
    return Vehicle(
        lists["segments"], lists["joints"], lists["point_masses"], x_imu=d["x_imu"], x_force=d["x_force"]
    )
