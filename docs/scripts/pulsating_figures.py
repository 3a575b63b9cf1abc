"""The direction-controlled and pulsating thrust on the paper's vehicle (docs/validation.md,
"Direction control and pulsating thrust"): the critical thrust over control gain and sensor
position (Beal's flutter-to-divergence result), a Floquet stability chart with Bolotin's
principal boundaries, and the numbers quoted there (docs/figures/pulsating_numbers.json).

Run: ``.venv/bin/python docs/scripts/pulsating_figures.py``
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import flexlv  # noqa: E402


def control(v: flexlv.Vehicle, out: Path) -> dict:
    gains = np.round(np.linspace(0.0, 1.2, 25), 4)
    sensors = np.array([0.5, 0.8, 0.9, 1.0]) * v.length
    cmap = flexlv.direction_control_map(v, gains, sensors)
    ax = cmap.plot(style="lines")
    ax.figure.tight_layout()
    ax.figure.savefig(out / "control_gain_sensor.png", dpi=120)
    plt.close(ax.figure)
    rows = []
    for j, x in enumerate(sensors):
        kinds = cmap.kind[:, j]
        first_div = next((float(g) for g, k in zip(gains, kinds) if k == "divergence"), None)
        rows.append(
            {
                "sensor_x_m": float(x),
                "thrust_MN_at_gain": {
                    f"{g:g}": round(float(t) / 1e6, 1) for g, t in zip(gains[::4], cmap.thrust[::4, j])
                },
                "kind_at_gain": {f"{g:g}": str(k) for g, k in zip(gains[::4], kinds[::4])},
                "first_divergence_gain": first_div,
            }
        )
    return {"gains": gains.tolist(), "sensors": rows}


def chart(v: flexlv.Vehicle, out: Path) -> dict:
    pcr = v.critical_thrust().thrust
    t0 = 0.3 * pcr
    w = np.sqrt(
        np.sort(
            np.linalg.eigvals(np.linalg.solve(v.model(8).mass, v.model(8).stiffness(t0 / v.force_scale))).real
        )
    )
    f1, f2 = w[:2] / v.time_scale / (2 * math.pi)
    amps = np.linspace(0.0, 0.5, 26) * t0
    freqs = np.linspace(0.6 * f1, 2.3 * f2, 121)
    c = flexlv.pulsating_stability_chart(v, t0, amps, freqs, damping=0.01, progress=False)
    ax = c.plot()
    ax.figure.tight_layout()
    ax.figure.savefig(out / "pulsating_chart.png", dpi=120)
    plt.close(ax.figure)
    labels, counts = np.unique(c.resonance[~c.stable], return_counts=True)
    return {
        "critical_thrust_N": pcr,
        "T0_N": t0,
        "f1_f2_Hz_at_T0": [float(f1), float(f2)],
        "grid": [int(amps.size), int(freqs.size)],
        "unstable_points_by_resonance": {str(k): int(n) for k, n in zip(labels, counts)},
        "max_steps_per_period": int(c.steps.max()),
        "max_error_estimate": float(np.nanmax(c.error_estimate)),
    }


def main() -> None:
    out = Path(__file__).resolve().parents[1] / "figures"
    v = flexlv.Vehicle.paper_example()
    numbers = {"control": control(v, out), "pulsating": chart(v, out)}
    (out / "pulsating_numbers.json").write_text(json.dumps(numbers, indent=1) + "\n")
    print(json.dumps(numbers, indent=1))


if __name__ == "__main__":
    main()
