"""
Stability margins of the pitch loop
===================================

The margins a flight-control review asks for, at frozen flight points: the rigid gain margins
(upper and lower), the phase and delay margins, and for each bending mode whether it is gain- or
phase-stabilised and by how much (``PitchLoop.margins``). Thrusts are in N; the loop is the
paper's vehicle with the default design.
"""

import matplotlib.pyplot as plt
import numpy as np

import flexlv

loop = flexlv.PitchLoop()
p_cr = loop.critical_thrust()  # damped critical thrust, N
p0s = np.linspace(0.0, 0.99, 12) * p_cr
without = loop.margins(p0s, notch=None)
with_notch = loop.margins(p0s, notch="fixed")
print(
    f"rigid gain margin at P0 = 0: {without.gain_margin_db[0]:.1f} dB, phase margin {without.phase_margin_deg[0]:.1f} deg"
)
print("stable without notch:", without.stable)
print("stable with a fixed notch:", with_notch.stable)

axes = without.plot(label="without notch", modes=1)
with_notch.plot(axes, label="fixed notch", modes=1)
plt.show()

# %%
# The open loop at the last of those thrusts, broken at the actuator command: the Nichols chart
# and the Bode diagram with each bending peak labelled.
fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
loop.nichols(p0s[-1], notch=None, ax=ax[0])
loop.nichols(p0s[-1], notch="fixed", ax=ax[1])
fig.tight_layout()
plt.show()

loop.bode(p0s[-1], notch="fixed")
plt.show()

# %%
# Along an example ascent (an illustrative first-stage profile: thrust, mass and dynamic
# pressure at frozen times), the margins point by point.
ascent = flexlv.control.ascent_margins(
    flexlv.control.example_ascent_points(loop.vehicle, n_points=5), vehicle=loop.vehicle
)
for row in ascent.table():
    print(
        f"t = {row['time']:4.0f} s  GM {row['gain_margin_db']:5.1f} dB  PM {row['phase_margin_deg']:5.1f} deg"
    )
ascent.plot()
plt.show()
