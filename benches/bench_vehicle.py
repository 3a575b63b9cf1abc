"""Benchmark: a 5-segment vehicle with 4 joints and 6 point masses at N = 8 -- modes, Ritz model
and critical thrust from scratch -- in the core against the plain numpy/scipy way (a Hermite FE
model reduced on its own modes, scipy eigensolvers), and the paper's two-segment case through
the general vehicle path and through the jointed-beam path.

Run: ``.venv/bin/python benches/bench_vehicle.py`` (prints medians and ratios).
"""

from __future__ import annotations

import os

import flexlv
from _common import median_time
from flexlv.oracle import FiniteElementVehicle

S, J, P = flexlv.Segment, flexlv.Joint, flexlv.PointMass


def five_segment() -> flexlv.Vehicle:
    return flexlv.Vehicle(
        segments=[
            S(3.0, 2e9, 300.0),
            S(5.0, 6e9, 700.0),
            S(6.0, 1.2e10, 1200.0),
            S(8.0, 2.5e10, 2000.0),
            S(6.0, 3e10, 2400.0),
        ],
        joints=[J(5e8, 4e9), J(9e8, 8e9), J(2e9, 1.5e10), J(4e9, 3e10)],
        point_masses=[
            P(0.8, 500.0, 40.0),
            P(3.0, 300.0, 20.0),
            P(8.0, 900.0, 90.0),
            P(14.0, 1200.0, 150.0),
            P(22.0, 1500.0, 200.0),
            P(28.0, 3000.0, 600.0),
        ],
    )


def main() -> None:
    v = five_segment()

    def core():
        w = flexlv.Vehicle(v.segments, v.joints, v.point_masses)  # from scratch: no cache
        return w.critical_thrust(n_modes=8, n_monitor=4)

    def numpy_way():
        return FiniteElementVehicle.of(v, n_elements=120).critical_thrust(
            n_modes=8, n_monitor=4, rel_tol=1e-6
        )

    print(f"load average {os.getloadavg()[0]:.1f} (2 cores, shared: medians of many repeats)")
    c = core()
    pf, kind = numpy_way()
    t_core = median_time(core, 201)
    t_np = median_time(numpy_way, 5)
    t_roots = median_time(
        lambda: flexlv.Vehicle(v.segments, v.joints, v.point_masses)._structure.roots(8), 201
    )
    t_ritz = median_time(lambda: flexlv.Vehicle(v.segments, v.joints, v.point_masses)._structure.ritz(8), 201)
    print(
        f"5 segments, 4 joints, 6 point masses, N = 8: thrust {c.thrust:.6e} N ({c.kind}); FE {pf:.6e} N ({kind})"
    )
    print(
        f"  core (modes + Ritz + critical thrust): {t_core * 1e3:8.3f} ms median "
        f"(roots {t_roots * 1e3:.3f} ms, modes + Ritz {t_ritz * 1e3:.3f} ms)"
    )
    print(f"  numpy/scipy FE (120 elements):        {t_np * 1e3:8.3f} ms median  ratio {t_np / t_core:6.1f}x")

    pv = flexlv.Vehicle.paper_example()

    def paper_vehicle():
        return flexlv.Vehicle(pv.segments, pv.joints).critical_thrust(n_modes=8)

    def paper_beam():
        return flexlv.JointedBeam(0.2, 3000.0, 3000.0).ritz(8).critical_force(n_monitor=4)

    def paper_example():
        return flexlv.Vehicle.paper_example().critical_thrust(n_modes=8, n_monitor=4)

    t_v = median_time(paper_vehicle, 401)
    t_e = median_time(paper_example, 401)
    t_b = median_time(paper_beam, 401)
    print(
        f"paper two-segment case, N = 8, n_monitor = 4, from scratch: Vehicle {t_v * 1e3:.3f} ms "
        f"(Vehicle.paper_example() {t_e * 1e3:.3f} ms), JointedBeam {t_b * 1e3:.3f} ms; "
        f"ratio Vehicle/JointedBeam {t_v / t_b:.2f}"
    )
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
