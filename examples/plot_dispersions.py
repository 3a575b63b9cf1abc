"""
Monte Carlo dispersions of the pitch loop
=========================================

How likely is the loop to stay stable when the joint stiffness, the bending stiffness and the
modal damping are not what the model says? ``flexlv.dispersions`` draws a Latin hypercube of
factors on the nominal values (frozen ``scipy.stats`` distributions), rebuilds the vehicle and
loop for each sample and checks the closed loop at each thrust, with no notch and with a fixed
notch tuned on the nominal vehicle. The result is a labelled ``xarray.Dataset``;
``flexlv.stable_probability`` gives the fraction of stable samples with Wilson intervals.

A real study uses hundreds to thousands of samples (and ``notches`` including ``"adaptive"``,
which simulates every sample); 24 samples keep this example to seconds.
"""

import matplotlib.pyplot as plt
import numpy as np
import scipy.stats as st

import flexlv

loop = flexlv.PitchLoop()
ds = flexlv.dispersions(
    loop,
    {
        "kr": st.uniform(0.5, 1.0),  # factor on the nominal kr: 0.5 ... 1.5
        "ei": st.uniform(0.9, 0.2),  # ±10 % on EI
        "damping": st.lognorm(0.3),  # modal damping, median the nominal
    },
    n_samples=24,
    p0s=np.linspace(0.5, 0.99, 5) * loop.critical_thrust(),
    notches=("none", "fixed"),
    progress=False,
)
print(ds)

prob = flexlv.stable_probability(ds)
print(prob["probability"].to_pandas())

ds.dispersions.plot()
plt.show()
