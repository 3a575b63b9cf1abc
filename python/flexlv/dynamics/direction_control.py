"""Direction-controlled thrust: the gimbal steered by the elastic rotation at a sensor.

The gimbal turns the thrust from the tail normal by ``delta = -gain * psi(sensor_x)``, ``psi`` the
elastic rotation of the section at the sensor (the bending slope ``phi'`` on a Bernoulli-Euler
segment, the rotation field on a Timoshenko one, :meth:`flexlv.Modes.rotation`). The follower
matrix of the Ritz model becomes ``F - gain * F_s`` with ``(F_s)_ij = phi_i(L) psi_j(sensor_x)``
(docs/theory.md §10, Eq. C1–C2; §13):

- ``gain = 0`` is the follower thrust, exactly;
- ``gain = 1`` with the sensor at the tail keeps the thrust on the undeformed axis: the follower
  term vanishes, the load is conservative and the vehicle can only diverge.

The matrices are read from the vehicle's Ritz model (:meth:`flexlv.Vehicle.model`); the
analyses run in the core (``flexlv._core.ThrustModel``).

Examples
--------
>>> import flexlv
>>> v = flexlv.Vehicle.paper_example()
>>> free = flexlv.critical_thrust_controlled(v, flexlv.DirectionControl(0.0, v.length))
>>> free.thrust == v.critical_thrust().thrust
True
>>> flexlv.critical_thrust_controlled(v, flexlv.DirectionControl(1.0, v.length)).kind
'divergence'
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from flexlv import _core
from flexlv._validate import as_finite_float, as_int, as_real, real_array

if TYPE_CHECKING:
    from flexlv.dynamics.vehicle import Vehicle
    from flexlv.maps.result import StabilityMap
    from flexlv.structure.critical import CriticalThrust

__all__ = ["DirectionControl", "critical_thrust_controlled", "direction_control_map"]


@dataclass(frozen=True)
class DirectionControl:
    """The control law ``delta = -gain * psi(sensor_x)``.

    Parameters
    ----------
    gain : float
        Gimbal angle per elastic rotation at the sensor (rad/rad), ``|gain| <= flexlv._core.MAX_GAIN``.
    sensor_x : float
        Sensor position from the nose, m (checked against the vehicle's length where used).
    """

    gain: float
    sensor_x: float

    def __post_init__(self):
        g = _core.MAX_GAIN
        object.__setattr__(self, "gain", real_in("gain", self.gain, -g, g, f"-{g:g} <= gain <= {g:g}"))
        object.__setattr__(
            self, "sensor_x", real_in("sensor_x", self.sensor_x, 0.0, allowed="0 <= sensor_x (m)")
        )


def real_in(
    name: str, value, lo: float = -math.inf, hi: float = math.inf, allowed=None, open_lo=False
) -> float:
    """A finite real in [lo, hi]: a TypeError for a value that is not a real number, a
    ValueError naming ``name`` and the range otherwise."""
    as_real(name, value)
    return as_finite_float(name, value, lo, hi, allowed, open_lo)


def _vehicle(vehicle) -> Vehicle:
    from flexlv.dynamics.vehicle import Vehicle

    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"vehicle must be a flexlv.Vehicle, got {type(vehicle).__name__}")
    return vehicle


def _control(control) -> DirectionControl | None:
    if control is None or isinstance(control, DirectionControl):
        return control
    raise TypeError(f"control must be a flexlv.DirectionControl or None, got {type(control).__name__}")


def _sensor(vehicle: Vehicle, x) -> float:
    L = vehicle.length
    return as_finite_float("sensor_x", x, 0.0, L, f"0 <= sensor_x <= L = {L:g} m")


def _zeta(vehicle: Vehicle, damping, n: int) -> list[float] | None:
    """The damping ratios of the critical thrust, as :meth:`flexlv.Vehicle.critical_thrust`
    takes them: the given ones, zeros for a vehicle with dashpots, else None (undamped)."""
    from flexlv.dynamics.vehicle import _damping_list

    z = _damping_list(damping, n)
    if z is None and vehicle.has_dashpots():
        z = [0.0] * n
    return z


def model_arrays(vehicle, n_modes: int = 8, damping=None, control=None) -> tuple:
    """The arguments of ``flexlv._core.ThrustModel`` for ``vehicle`` with ``n_modes`` modes
    (plain arrays and numbers, so that they travel to process pools): its Ritz matrices, the
    damping matrix of ``damping`` (modal ratios, plus the joint dashpots; undamped if neither),
    whether it has dashpots, and the control law ``(gain, phi(L), psi(sensor_x))`` of
    ``control`` (a :class:`DirectionControl` or None)."""
    vehicle = _vehicle(vehicle)
    control = _control(control)
    m = vehicle.model(as_int("n_modes", n_modes, 1, _core.MAX_MODES))
    z = _zeta(vehicle, damping, m.n)
    c = None if z is None else np.ascontiguousarray(m.damping_matrix(z))
    law = None
    if control is not None:
        xs = _sensor(vehicle, control.sensor_x) / vehicle.length
        tip = m.modes.shape([1.0], 0)[0]
        slope = m.modes.rotation([xs])[0]
        law = (control.gain, [float(v) for v in tip], [float(v) for v in slope])
    return (
        np.ascontiguousarray(m.mass),
        np.ascontiguousarray(m.k0),
        np.ascontiguousarray(m.g),
        np.ascontiguousarray(m.f),
        [float(w) for w in m.modes.lam**2],
        c,
        vehicle.has_dashpots(),
        law,
    )


def core_model(arrays: tuple) -> _core.ThrustModel:
    """The core model of :func:`model_arrays`."""
    mass, k0, g, f, omega, c, discrete, law = arrays
    return _core.ThrustModel(mass, k0, g, f, omega, damping_matrix=c, discrete_damping=discrete, control=law)


def thrust_model(vehicle, n_modes: int = 8, damping=None, control=None) -> _core.ThrustModel:
    """The core's model of ``vehicle`` (see :func:`model_arrays`)."""
    return core_model(model_arrays(vehicle, n_modes, damping, control))


def _search(vehicle: Vehicle, n: int, n_monitor, damping, p0_max) -> tuple:
    """The critical-thrust options of :meth:`flexlv.Vehicle.critical_thrust`, checked."""
    nm = as_int("n_monitor", n_monitor, 1, n)
    if p0_max is None:
        pm = _core.DEFAULT_P0_MAX
    else:
        pm = vehicle.p0_nondimensional(as_finite_float("p0_max", p0_max, 0.0, open_lo=True), "p0_max")
    return nm, _zeta(vehicle, damping, n), pm


def critical_thrust_controlled(
    vehicle,
    control: DirectionControl,
    n_modes: int = 8,
    n_monitor: int = 4,
    damping=None,
    p0_max: float | None = None,
) -> CriticalThrust:
    """The critical thrust of ``vehicle`` under direction control.

    Takes the arguments of :meth:`flexlv.Vehicle.critical_thrust` (same meaning, same defaults)
    plus ``control``, and returns the same ``CriticalThrust`` (``.thrust`` N, ``.kind``,
    ``.modes``, ``.frequency`` rad/s). ``DirectionControl(0, x)`` gives the vehicle's own critical
    thrust exactly.

    Raises
    ------
    TypeError
        ``vehicle`` not a :class:`flexlv.Vehicle`, ``control`` not a :class:`DirectionControl`.
    ValueError
        An argument out of range (the sensor off the vehicle, ...), naming it.
    """
    vehicle = _vehicle(vehicle)
    if not isinstance(control, DirectionControl):
        raise TypeError(f"control must be a flexlv.DirectionControl, got {type(control).__name__}")
    model = thrust_model(vehicle, n_modes, damping, control)
    nm, z, pm = _search(vehicle, model.n, n_monitor, damping, p0_max)
    w1 = float(vehicle.model(model.n).modes.lam[0] ** 2) / vehicle.time_scale
    from flexlv.structure.critical import CriticalThrust

    return CriticalThrust.from_core(
        model.critical_thrust(nm, z, pm, _core.DEFAULT_REL_TOL, vehicle.force_scale, w1)
    )


def direction_control_map(
    vehicle,
    gains,
    sensor_x,
    n_modes: int = 8,
    n_monitor: int = 4,
    damping=None,
    p0_max: float | None = None,
) -> StabilityMap:
    """The critical thrust of ``vehicle`` on the grid ``gains`` × ``sensor_x`` (m from the nose),
    computed in the core in parallel with the GIL released; each point exactly as
    :func:`critical_thrust_controlled`. Other arguments as :meth:`flexlv.Vehicle.critical_thrust`.

    The preset of :func:`flexlv.vehicle_stability_map` on the axes ``control.gain`` and
    ``control.sensor_x`` (the same :class:`flexlv.StabilityMap`, the same values; this one
    builds the vehicle's model once); ``.plot(style="lines")`` draws one line per sensor.

    Raises
    ------
    TypeError, ValueError
        A bad argument (gains outside ``|gain| <= MAX_GAIN``, a sensor off the vehicle, ...).
    KeyboardInterrupt
        On Ctrl-C, within one point's time; its ``partial`` is the map of the points finished
        by then (the others ``"failed"`` with the error ``"not computed: interrupted (Ctrl-C)"``).
    """
    vehicle = _vehicle(vehicle)
    g = _core.MAX_GAIN
    gs = real_array("gains", gains, ndim=1, lo=-g, hi=g, allowed=f"-{g:g} <= gain <= {g:g}", scalar=True)
    L = vehicle.length
    xs = real_array(
        "sensor_x", sensor_x, ndim=1, lo=0.0, hi=L, allowed=f"0 <= sensor_x <= L = {L:g} m", scalar=True
    )
    if gs.size == 0 or xs.size == 0:
        raise ValueError("gains and sensor_x must not be empty")
    model = thrust_model(vehicle, n_modes, damping)
    nm, z, pm = _search(vehicle, model.n, n_monitor, damping, p0_max)
    modes = vehicle.model(model.n).modes
    tip = [float(v) for v in modes.shape([1.0], 0)[0]]
    slopes = np.ascontiguousarray(modes.rotation(xs / L))
    w1 = float(modes.lam[0] ** 2) / vehicle.time_scale
    from flexlv.maps.result import StabilityMap
    from flexlv.maps.vehicle_grid import kinds_of

    def result(arrays) -> StabilityMap:
        thrust, code, ma, mb, freq, err = arrays
        kind = kinds_of(np.asarray(code))
        found = np.isin(kind, ("flutter", "divergence"))
        return StabilityMap(
            names=("control.gain", "control.sensor_x"),
            values=(gs, xs),
            thrust=np.where(kind == "failed", np.nan, thrust),
            kind=kind,
            modes=np.stack([ma, mb], axis=-1).astype(np.int64),
            frequency=np.where(found, freq, np.nan),
            thrust_max=np.where(kind == "failed", np.nan, pm * vehicle.force_scale),
            error=np.asarray(err, dtype=str).reshape(code.shape),
            n_modes=model.n,
            n_monitor=nm,
            damping=None if z is None else tuple(float(v) for v in z),
            vehicle=vehicle,
            control=DirectionControl(0.0, L),
        )

    try:
        arrays = model.critical_map(
            tip, [float(v) for v in gs], slopes, nm, z, pm, _core.DEFAULT_REL_TOL, vehicle.force_scale, w1
        )
    except KeyboardInterrupt as stop:
        # the points finished before Ctrl-C; the others "failed", "not computed: interrupted"
        if hasattr(stop, "partial"):
            stop.partial = result(stop.partial)
        raise
    return result(arrays)
