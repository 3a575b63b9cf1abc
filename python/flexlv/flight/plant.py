"""The flight plant of a flexible launcher as a ``control.StateSpace`` (theory §9).

The state space is built in the core (``flexlv._core.flight_plant``); this module gathers the
parts, names the inputs, outputs and states, exports to MATLAB and computes the sensor blend that
nulls a bending mode.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from flexlv import _core
from flexlv._validate import as_finite_float, as_int, instance, instances
from flexlv.control.parts import Actuator, SecondOrderActuator, check_part
from flexlv.dynamics.vehicle import Vehicle, _damping_list
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode, TransverseForce
from flexlv.io.files import as_path

if TYPE_CHECKING:
    import control

__all__ = ["nulling_blend", "plant", "save_mat"]


@dataclass(frozen=True)
class _CoreActuator:
    """The actuator as the core's flight plant takes it (Eq. 9.17): ``kind`` ``"ideal"``,
    ``"first_order"`` (``tau``, s) or ``"second_order"`` (``omega`` rad/s, ``zeta``)."""

    kind: str
    tau: float = 0.0
    omega: float = 0.0
    zeta: float = 0.0

    @classmethod
    def of(cls, part) -> _CoreActuator:
        if part is None:
            return cls("ideal")
        check_part("actuator", part, (Actuator, SecondOrderActuator))
        if isinstance(part, Actuator):
            return cls("first_order", tau=part.tau)
        return cls("second_order", omega=2.0 * math.pi * part.frequency, zeta=part.damping)


def plant(
    vehicle: Vehicle,
    thrust: float,
    *,
    engine: Engine | None = None,
    transverse_force: TransverseForce | None = None,
    actuator: Actuator | SecondOrderActuator | None = None,
    slosh: Sequence[SloshMode] = (),
    aero: Aerodynamics | None = None,
    sensors: Sequence[Sensor] | None = None,
    n_modes: int = 8,
    damping=0.005,
) -> control.StateSpace:
    """The continuous pitch-plane plant from the engine angle command to the blended sensors.

    ``x' = A x + B u``, ``y = C x + D u`` (theory Eq. 9.16-9.19): rigid drift and attitude, the
    vehicle's bending modes under the thrust, the engine's reaction (tail-wags-dog), slosh
    pendulums and the aerodynamics of the flight condition, each optional.

    Parameters
    ----------
    vehicle : Vehicle
        The structure (with the engine's locked mass in its distribution).
    thrust : float
        T, N (0 <= T <= 1e10).
    engine : Engine, optional
        The gimballed engine. Default (and ``transverse_force`` not given): a massless engine
        gimballed at the tail, ``Engine(vehicle.length)``.
    transverse_force : TransverseForce, optional
        Instead of the engine, the paper's transverse control force (no thrust terms on the
        rigid body). Give at most one of ``engine`` and ``transverse_force``.
    actuator : Actuator or SecondOrderActuator, optional
        The pitch loop's actuator parts (:class:`flexlv.Actuator`, first order ``tau``;
        :class:`flexlv.SecondOrderActuator`, ``frequency`` in Hz and ``damping``); their rate and
        deflection limits act in the loop's simulation, not in this linear plant. Default
        ``None``: ideal, the input is the engine angle itself. An engine with mass or inertia
        needs the second order (its reaction is driven by the engine's angular acceleration).
    slosh : sequence of SloshMode
        Slosh pendulums (default none); their masses add to the vehicle's.
    aero : Aerodynamics, optional
        The flight condition; ``None`` is vacuum.
    sensors : sequence of Sensor, optional
        Default: an attitude and a rate sensor at ``vehicle.x_imu``.
    n_modes : int
        Elastic modes (0: rigid vehicle; up to 100).
    damping : float or array_like
        Modal damping ratio(s) of the bending modes (0 <= zeta <= 10).

    Returns
    -------
    control.StateSpace
        Input ``"delta_cmd"`` (rad); outputs ``"attitude"`` (rad) and/or ``"rate"`` (rad/s), the
        kinds present, attitude first; states ``delta``, ``delta_rate`` (actuator), ``z``,
        ``theta``, ``eta1``..., ``slosh1``..., then each with ``_rate``. The core's plant is kept
        as ``.flight`` (axial acceleration, total mass, centre of mass, inertia).

    Raises
    ------
    ValueError
        A part's field out of range, naming it (``slosh[1].x_hinge``, ``sensors[0].x``), or an
        engine with mass behind a first-order or ideal actuator.
    TypeError
        A part of the wrong type.
    """
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
    t = as_finite_float("thrust", thrust)
    if engine is not None and transverse_force is not None:
        raise ValueError("plant: give at most one of engine and transverse_force")
    if transverse_force is not None:
        instance("transverse_force", transverse_force, TransverseForce)
    elif engine is None:
        engine = Engine(vehicle.length)
    else:
        instance("engine", engine, Engine)
    act = _CoreActuator.of(actuator)
    sl = instances("slosh", slosh, SloshMode)
    if aero is not None:
        instance("aero", aero, Aerodynamics)
    se = (
        [Sensor("attitude", vehicle.x_imu), Sensor("rate", vehicle.x_imu)]
        if sensors is None
        else instances("sensors", sensors, Sensor)
    )
    n = as_int("n_modes", n_modes, 0, 100)
    ritz = vehicle.model(n)._core if n > 0 else None
    zeta = (_damping_list(damping, n) or [0.0] * n) if n > 0 else []
    p = _core.flight_plant(vehicle._structure, ritz, t, engine, transverse_force, act, sl, aero, se, zeta)
    import control  # the optional dependency, imported where it is used

    sys = control.StateSpace(
        p.a,
        p.b.reshape(-1, 1),
        p.c,
        p.d.reshape(-1, 1),
        inputs=[p.input],
        outputs=p.outputs,
        states=p.states,
        name="flight_plant",
    )
    sys.flight = p
    return sys


def save_mat(sys: control.StateSpace, path: str | os.PathLike) -> str:
    """Writes a state space to a MATLAB ``.mat`` file (``scipy.io.savemat``): ``A``, ``B``, ``C``,
    ``D`` and the names ``states``, ``inputs``, ``outputs`` (cell arrays of strings, as
    ``ss(A, B, C, D, 'StateName', states, ...)`` takes them) to exactly ``path`` (no suffix
    added). Returns the path.

    Raises
    ------
    TypeError
        ``sys`` not a state space, ``path`` not a file name.
    ValueError
        ``path`` a folder, in a folder that does not exist, or not writable.
    """
    import control
    import scipy.io

    if not isinstance(sys, control.StateSpace):
        raise TypeError(f"sys must be a control.StateSpace, got {type(sys).__name__}")
    target = as_path("path", path)
    if target.is_dir():
        raise ValueError(f"path: {str(target)!r} is a folder; give a file name")
    if not target.parent.is_dir():
        raise ValueError(f"path: the folder of {str(target)!r} does not exist")
    p = str(target)

    def names(labels) -> np.ndarray:
        a = np.empty(len(labels), dtype=object)
        a[:] = list(labels)
        return a

    try:
        # appendmat=False: the file is the path returned (scipy would add ".mat" to a bare name)
        scipy.io.savemat(
            p,
            {
                "A": np.asarray(sys.A),
                "B": np.asarray(sys.B),
                "C": np.asarray(sys.C),
                "D": np.asarray(sys.D),
                "states": names(sys.state_labels),
                "inputs": names(sys.input_labels),
                "outputs": names(sys.output_labels),
            },
            appendmat=False,
        )
    except OSError as e:
        raise ValueError(f"path: cannot write {p!r} ({e.strerror or e})") from None
    return p


def nulling_blend(vehicle: Vehicle, sensors: Sequence[Sensor], mode: int = 1, n_modes: int = 8) -> np.ndarray:
    """The blend weights that null bending mode ``mode``'s slope (theory Eq. 9.20).

    For each kind of sensor present, the least-norm weights with ``sum(w) = 1`` and
    ``sum(w psi_mode(x)) = 0`` (``psi`` the section rotation, ``phi'`` on a Bernoulli-Euler segment) over the sensors of that kind (the vehicle's mode shapes,
    ``mode`` = 1 the first bending mode, of a Ritz model with ``max(n_modes, mode)`` modes).

    Returns
    -------
    numpy.ndarray
        One weight per sensor, in the order given; use them as ``Sensor(kind, x, weight=w)``.

    Raises
    ------
    ValueError
        Fewer than two sensors of a kind, or a mode with the same slope at all of them.
    """
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
    se = instances("sensors", sensors, Sensor)
    k = as_int("mode", mode, 1, 100)
    model = vehicle.model(max(as_int("n_modes", n_modes, 1, 100), k))
    w = np.zeros(len(se))
    for kind in ("attitude", "rate"):
        idx = [i for i, s in enumerate(se) if s.kind == kind]
        if not idx:
            continue
        xs = [se[i].x / vehicle.length for i in idx]
        slopes = model.modes.rotation(xs)[:, k - 1]
        w[idx] = _core.nulling_weights([float(v) for v in slopes])
    return w
