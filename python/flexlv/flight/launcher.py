"""A realistic 70 m two-stage launcher for the flight loop: structure, engine, slosh, max-q.

The data are **order of magnitude**, put together from public descriptions of medium launchers
of this class (a 3.7 m diameter kerosene/oxygen two-stage vehicle of about 550 t at lift-off,
thrust-to-weight 1.4, first bending modes near 1, 3 and 5 Hz, max-q of about 35 kPa near
Mach 1.5) — not the data of any one vehicle. The bending stiffnesses and the interstage spring
were fitted so that the first three bending frequencies of the lift-off vehicle are 1.05, 2.8
and 5.1 Hz. Slosh masses and pendulum lengths follow the usual equivalent-pendulum estimates for
a cylindrical tank of radius 1.85 m (pendulum length about R/1.84, first-mode slosh mass of the
order of 10 % of the liquid in the tank's upper part). Mass burn-off along the ascent is not in
this helper: the structure is the lift-off one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from flexlv.control.parts import SecondOrderActuator
from flexlv.dynamics.vehicle import Joint, PointMass, Segment, Vehicle
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode

if TYPE_CHECKING:
    import control

__all__ = ["Launcher", "example_launcher"]

#: Lift-off thrust, N (thrust-to-weight 1.4 for the 560 t with the slosh masses).
LIFT_OFF_THRUST = 7.6e6


@dataclass(frozen=True)
class Launcher:
    """A launcher's flight-loop description (see :func:`example_launcher`)."""

    vehicle: Vehicle
    thrust: float
    engine: Engine
    actuator: SecondOrderActuator
    slosh: tuple[SloshMode, ...]
    aero: Aerodynamics
    sensors: tuple[Sensor, ...]

    def plant(self, *, max_q: bool = True, n_modes: int = 8, damping=0.005) -> control.StateSpace:
        """The flight plant at max-q (``max_q=True``) or at lift-off (vacuum terms, speed 0)."""
        from flexlv.flight.plant import plant

        if not isinstance(max_q, (bool, np.bool_)):
            raise TypeError(f"max_q must be a bool (True: max-q, False: lift-off), got {max_q!r}")
        return plant(
            self.vehicle,
            self.thrust,
            engine=self.engine,
            actuator=self.actuator,
            slosh=self.slosh,
            aero=self.aero if max_q else None,
            sensors=self.sensors,
            n_modes=n_modes,
            damping=damping,
        )


def example_launcher() -> Launcher:
    """A 70 m two-stage launcher of about 550 t with a gimballed engine, two slosh modes and its
    max-q flight condition (order-of-magnitude data, see the module notes).

    ==========================  ================================================================
    structure (nose to tail)    fairing + payload 8 m (1200 kg/m, EI 9.5e8 N m^2), stage 2 18 m
                                (6000 kg/m, EI 3.8e9), stage 1 44 m (9500 kg/m, EI 2.93e10);
                                rigid payload adapter, interstage kr = 1.4e9 N m/rad
    engine                      9 t gimballed at 68.3 m, centre of mass 1.0 m aft, 1.5e4 kg m^2
                                (its locked mass a point mass at 69.3 m in the structure)
    bending (lift-off)          1.05, 2.8, 5.1 Hz
    slosh                       stage 1 oxygen: 12 t, hinge 34 m, 0.9 m; stage 2: 3 t, hinge
                                17 m, 0.8 m; damping 1 % (baffled tanks)
    max-q                       q = 35 kPa, V = 480 m/s, S = 10.75 m^2, CN_alpha = 2.8 /rad,
                                x_cp = 22 m, C_A = 0.45
    actuator                    second order, 8 Hz, zeta = 0.7
    sensors                     attitude and rate at 8.5 m (the stage-2 equipment bay)
    thrust                      7.6e6 N
    ==========================  ================================================================
    """
    vehicle = Vehicle(
        segments=[
            Segment(length=8.0, ei=9.5e8, mass_per_length=1200.0),
            Segment(length=18.0, ei=3.8e9, mass_per_length=6000.0),
            Segment(length=44.0, ei=2.93e10, mass_per_length=9500.0),
        ],
        joints=[Joint.rigid(), Joint(kr=1.4e9, ks=math.inf)],
        point_masses=[PointMass(x=69.3, mass=9000.0, inertia=1.5e4)],
        x_imu=8.5,
    )
    return Launcher(
        vehicle=vehicle,
        thrust=LIFT_OFF_THRUST,
        engine=Engine(x_gimbal=68.3, mass=9000.0, cg_offset=1.0, inertia=1.5e4),
        actuator=SecondOrderActuator(8.0, 0.7),
        slosh=(
            SloshMode(x_hinge=34.0, mass=12000.0, length=0.9, damping=0.01),
            SloshMode(x_hinge=17.0, mass=3000.0, length=0.8, damping=0.01),
        ),
        aero=Aerodynamics(
            dynamic_pressure=3.5e4,
            speed=480.0,
            reference_area=10.75,
            cn_alpha=2.8,
            x_cp=22.0,
            axial_coefficient=0.45,
        ),
        sensors=(Sensor("attitude", 8.5), Sensor("rate", 8.5)),
    )
