"""Frozen-time margins along an ascent.

:func:`example_ascent` is the margins table of an example ascent on which the propellant burns
(:class:`flexlv.AscentMarginTable`, the vehicle, modes, gains and margins of every frozen time:
:mod:`flexlv.ascent_loop`). :func:`example_ascent_points` gives the frozen points of the paper's
idealised loop (the Eq. 18 coefficients of each point from the core's flight-condition model,
the vehicle's own modes), and :func:`ascent_margins` the margins of that loop at every point."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from flexlv.control._params import axes, finish_axes, integer
from flexlv.control.pitch import RigidPitch

__all__ = [
    "AscentPoint",
    "AscentMargins",
    "example_ascent",
    "example_ascent_points",
    "ascent_margins",
    "check_vehicle",
]


@dataclass(frozen=True)
class AscentPoint:
    """One frozen-time point of an ascent: time [s], thrust [N], vehicle mass [kg], air speed
    [m/s], dynamic pressure [Pa] and the Eq. 18 coefficients of that flight condition."""

    time: float
    thrust: float
    mass: float
    speed: float
    dynamic_pressure: float
    rigid: RigidPitch


def example_ascent(vehicle=None, tanks=None, *, n_points: int = 7, **loop):
    """The margins along an example ascent on which the propellant burns: a
    :class:`flexlv.AscentMarginTable` (rigid gain and phase margins, each bending mode's
    stabilisation and margin, ``bending_frequency`` rising as the propellant leaves).

    ``vehicle=None``: the paper's 20 m vehicle with a 12 t first-stage tank
    (:func:`flexlv.ascent_loop.example_ascent_loop`); another vehicle needs its ``tanks``
    (:func:`flexlv.ascent.example_ascent_table`). Extra keyword arguments go to
    :class:`flexlv.AscentLoop`.
    """
    from flexlv.ascent_loop import example_ascent_loop

    return example_ascent_loop(vehicle, tanks, n_points=n_points, **loop).margins()


def example_ascent_points(vehicle=None, n_points: int = 7) -> tuple[AscentPoint, ...]:
    """Frozen points of an example ascent of the paper's 20 m vehicle, for the paper's idealised
    loop (:func:`ascent_margins`; the vehicle's modes are its own at every point — for the
    vehicle of each time with its propellant left see :func:`example_ascent`).

    An illustrative first-stage profile, not flight data: lift-off mass ``vehicle.mass`` (30 t
    at 1500 kg/m), burn time 60 s, 40 % of the lift-off mass burnt (mass ``m(t) = m0 (1 − 0.4
    t/60)``), thrust rising linearly from 0.75 to 1.25 times the loop's structural design point
    of 0.45 P0cr (the undamped critical thrust of the vehicle's 8-mode model) — so the thrust
    sweeps toward the critical load and the margins show the approach; air speed ``V(t) = 10 +
    8.0 t`` m/s and an exponential atmosphere (ρ0 = 1.225 kg/m³, scale height 7.2 km, altitude
    ``h(t) = 0.5·V·t`` m), giving the dynamic pressure ``q̄ = ρ V²/2`` with max-q near 45 s.
    Each point's rigid coefficients come from the core's flight-condition model
    (:meth:`RigidPitch.representative`) with the mass per length ``m(t)/L`` and the point's V, q̄
    (the other aerodynamic data: :data:`flexlv.control.pitch.FLIGHT_CONDITION`). The elastic model
    stays the vehicle's (its stiffness and mass distribution as given).
    """
    n_points = integer("n_points", n_points, 2, 1000)
    if vehicle is None:
        from flexlv.dynamics.vehicle import Vehicle

        vehicle = Vehicle.paper_example()
    else:
        check_vehicle(vehicle)
    m0, length = vehicle.mass, vehicle.length
    p_design = 0.45 * float(vehicle.critical_thrust(n_modes=8, n_monitor=4).thrust)
    t = np.linspace(0.0, 60.0, n_points)
    out = []
    for ti in t:
        mass = m0 * (1.0 - 0.4 * ti / 60.0)
        thrust = p_design * (0.75 + 0.5 * ti / 60.0)
        speed = 10.0 + 8.0 * ti
        rho = 1.225 * math.exp(-0.5 * speed * ti / 7200.0)
        q = 0.5 * rho * speed**2
        rigid = RigidPitch.representative(mass / length, length, speed=speed, dynamic_pressure=q)
        out.append(AscentPoint(float(ti), float(thrust), float(mass), float(speed), float(q), rigid))
    return tuple(out)


@dataclass(frozen=True)
class AscentMargins:
    """Margins at every frozen-time point of an ascent (``points``), one :class:`LoopMargins`
    row per point in ``margins`` (the thrust of each point as its P0)."""

    points: tuple
    margins: tuple

    def table(self) -> list[dict]:
        """One plain dict per point: time, thrust, mass, dynamic pressure, Eq. 18 coefficients,
        the rigid margins and the least bending margin with its mode."""
        rows = []
        for pt, m in zip(self.points, self.margins):
            row = dict(
                time=pt.time,
                thrust=pt.thrust,
                mass=pt.mass,
                speed=pt.speed,
                dynamic_pressure=pt.dynamic_pressure,
                **{f"a{i + 1}": v for i, v in enumerate(pt.rigid.a)},
                b1=pt.rigid.b1,
                b2=pt.rigid.b2,
                stable=bool(m.stable[0]),
                gain_margin_db=float(m.gain_margin_db[0]),
                lower_gain_margin_db=float(m.lower_gain_margin_db[0]),
                phase_margin_deg=float(m.phase_margin_deg[0]),
                delay_margin_s=float(m.delay_margin_s[0]),
            )
            for k in range(min(3, m.n_modes)):
                row[f"mode{k + 1}_stabilisation"] = "phase" if m.phase_stabilised[0, k] else "gain"
                row[f"mode{k + 1}_margin"] = float(m.mode_margin[0, k])
            rows.append(row)
        return rows

    def plot(self, ax=None):
        """Rigid margins and the first bending modes' margins along the ascent; returns the axes."""
        import matplotlib.pyplot as plt

        ax = axes(ax, 3, lambda: plt.subplots(3, 1, sharex=True, figsize=(7, 8))[1])
        t = [p.time for p in self.points]
        ax[0].plot(t, [p.dynamic_pressure / 1e3 for p in self.points], "k-", label="q̄ [kPa]")
        ax0b = ax[0].twinx()
        ax0b.plot(t, [p.thrust / 1e6 for p in self.points], "C1--", label="thrust [MN]")
        ax[0].set_ylabel("dynamic pressure [kPa]")
        ax0b.set_ylabel("thrust [MN]")
        ax[1].plot(t, [m.gain_margin_db[0] for m in self.margins], "o-", label="upper GM [dB]")
        ax[1].plot(t, [m.lower_gain_margin_db[0] for m in self.margins], "s--", label="lower GM [dB]")
        ax[1].plot(t, [m.phase_margin_deg[0] for m in self.margins], "^-", label="PM [deg]")
        ax[1].set_ylabel("rigid margins")
        n = self.margins[0].n_modes
        for k in range(min(3, n)):
            ax[2].plot(t, [m.mode_margin[0, k] for m in self.margins], "o-", label=f"mode {k + 1}")
        ax[2].axhline(0.0, color="k", lw=0.6)
        ax[2].set_ylabel("bending margin [dB or deg]")
        return finish_axes(ax, "flight time [s]", fontsize=7)


def ascent_margins(points, notch: str | None = None, *, vehicle, criteria=None, **parts) -> AscentMargins:
    """Margins at every frozen-time point of ``points`` (:func:`example_ascent_points`) of ``vehicle``
    (required: the vehicle the points were made for, e.g. ``flexlv.Vehicle.paper_example()``):
    at each point a :class:`flexlv.PitchLoop` of the vehicle with that point's rigid coefficients
    (gains from the loop's bandwidth design, so they are rescheduled with the flight condition),
    evaluated at the point's thrust. Extra keyword arguments (the loop's parts) go to every
    :class:`flexlv.PitchLoop`."""
    from flexlv.control.loop import PitchLoop

    check_vehicle(vehicle)
    pts = tuple(points)
    if not pts or not all(isinstance(p, AscentPoint) for p in pts):
        raise TypeError("points must be a non-empty sequence of AscentPoint (see example_ascent_points)")
    out = []
    for p in pts:
        loop = PitchLoop(vehicle, rigid=p.rigid, **parts)
        out.append(loop.margins([p.thrust], notch, criteria=criteria))
    return AscentMargins(points=pts, margins=tuple(out))


def check_vehicle(vehicle) -> None:
    """A TypeError naming ``vehicle`` unless it is a vehicle (``flexlv.Vehicle`` or an object
    with its structural API)."""
    api = ("elastic_model", "length", "mass", "x_imu", "x_force", "critical_thrust")
    if not all(hasattr(vehicle, a) for a in api):
        raise TypeError(
            f"vehicle must be a flexlv.Vehicle (or an object with {', '.join(api)}), "
            f"got {type(vehicle).__name__} {vehicle!r}"
        )
