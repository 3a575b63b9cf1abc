"""
Margins of a two-stage launcher along its ascent
================================================

A 70 m, 545 t two-stage launcher of public order-of-magnitude data
(:func:`flexlv.ascent_loop.example_launcher_ascent`): a gimballed 9 t engine with its inertia
(its reaction, tail-wags-dog, is in the airframe of every time), two slosh tanks (the
first stage's oxygen, draining, and the second stage's, full), the aerodynamics of an ISA gravity
turn with max-q of 32.5 kPa near Mach 1.3, and the first-stage burn as an ascent table on which 347 t of
propellant leave. At every frozen time the vehicle is rebuilt with the propellant left, its
bending modes, slosh frequencies ``sqrt(a/ℓ)`` and aerodynamics recomputed; the loop of that
time is the flight loop (:class:`flexlv.PitchLoop` with the parts of that time, PD gains designed
on its rigid pitch) and the row's margins are that loop's (docs/theory.md §12).
"""

import math

import matplotlib.pyplot as plt
import numpy as np

import flexlv
from flexlv.ascent_loop import LAUNCHER_CONTROLLER, LAUNCHER_FILTERS, example_launcher_ascent

loop = example_launcher_ascent(n_points=11)
print(loop)
loop.ascent.plot()
plt.show()

# %%
# Without a bending filter
# ------------------------
# With neither roll-off nor notch the rigid design alone leaves the bending modes to their own
# damping: the loop is unstable at every frozen time.
plain = example_launcher_ascent(n_points=11, filters=flexlv.FilterChain(rolloff=None)).margins()
for row in plain.table():
    print(
        f"t = {row['time']:5.1f} s  q = {row['dynamic_pressure'] / 1e3:5.1f} kPa  "
        f"f1 = {row['bending_frequency']:.3f} Hz  PM = {row['phase_margin_deg']:5.1f} deg  "
        f"mode 1 {row['bending_stabilisation']} {row['bending_margin']:6.1f}  "
        f"meets criteria: {row['meets_criteria']}"
    )
plain.plot()
plt.show()

# %%
# A bending filter that passes the criteria
# -----------------------------------------
# The rigid bandwidth lowered to 0.46 rad/s, a roll-off at 0.42 Hz and a notch scheduled on each
# time's first bending frequency (``notch_frequency="bending1"``): every bending and slosh mode
# gain-stabilised by at least 6 dB at every time, the rigid margins kept (the page "Launcher"
# discusses the table).
designed = example_launcher_ascent(n_points=11, controller=LAUNCHER_CONTROLLER, filters=LAUNCHER_FILTERS)
m = designed.margins("bending1")
print("criteria met at every time:", bool(np.all(m.meets_criteria)))


def cell(v: float, fmt: str) -> str:
    """A table cell: '—' for a mode that is not there (NaN), the page's minus sign."""
    return "—" if math.isnan(v) else format(v, fmt).replace("-", "−")


# the table of the page "Launcher", row by row
for r in m.table():
    lox = "—" if r["slosh_stage1_lox_stabilisation"] == "" else f"{r['slosh_stage1_lox_margin']:.1f}"
    print(
        f"| {r['time']:.0f} | {r['dynamic_pressure'] / 1e3:.1f} | {r['mass'] / 1e3:.0f} | "
        f"{r['axial_acceleration']:.1f} | {r['bending_frequency']:.3f} | {r['bending_frequency_2']:.2f} | "
        f"{cell(r['slosh_stage1_lox_frequency'], '.2f')} / {r['slosh_stage2_frequency']:.2f} | "
        f"{r['kp']:.3f} | {r['kd']:.3f} | {r['phase_margin_deg']:.1f} | "
        f"{cell(r['lower_gain_margin_db'], '.1f')} | {r['bending_margin']:.1f} | "
        f"{r['bending_margin_2']:.1f} | {lox} | {r['slosh_stage2_margin']:.1f} |"
    )
m.plot()
plt.show()

# %%
# The ascent with the gains scheduled
# -----------------------------------
# The loop flown over the burn with the gains interpolated between the frozen times, from an
# attitude error of 0.5° at lift-off.
r = designed.simulate(m, segment=5.0, initial_attitude=np.radians(0.5))
r.plot()
plt.show()
