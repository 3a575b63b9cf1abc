"""The flight loop's physics: the pitch-plane plant of a flexible launcher in flight.

================================  ==========================================================
:class:`Engine`                   gimballed engine, tail-wags-dog (theory Eq. 9.5-9.11)
:class:`SloshMode`                propellant slosh pendulum (Eq. 9.14-9.15)
:class:`Aerodynamics`             normal force from q, S, CN_alpha at x_cp (Eq. 9.12-9.13)
:class:`Sensor`                   attitude / rate sensor, blended per kind (Eq. 9.19)
:class:`TransverseForce`          the paper's idealised control force
:func:`plant`                     the ``control.StateSpace`` from the engine command to the sensors
:func:`nulling_blend`             sensor weights that null a bending mode (Eq. 9.20)
:func:`save_mat`                  the state space to a MATLAB ``.mat`` file
:func:`example_launcher`          a 70 m two-stage launcher at max-q (order-of-magnitude data)
================================  ==========================================================
"""

from flexlv.flight.launcher import Launcher, example_launcher
from flexlv.flight.parts import Aerodynamics, Engine, Sensor, SloshMode, TransverseForce
from flexlv.flight.plant import nulling_blend, plant, save_mat

__all__ = [
    "Aerodynamics",
    "Engine",
    "Launcher",
    "Sensor",
    "SloshMode",
    "TransverseForce",
    "example_launcher",
    "nulling_blend",
    "plant",
    "save_mat",
]
