"""The data behind the time-response and loop figures of ``flexlv paper``, as labelled datasets.

Each function turns the result objects a figure is drawn from into an :class:`xarray.Dataset`:
one variable per plotted quantity with ``units`` and ``long_name``, the run's parameters (thrust,
vehicle, loop design) as attributes. :func:`write` stores a dataset as NetCDF (``h5netcdf``)
beside the figure's PNG. Missing values (a run that stopped early, a mode with no crossing) are
NaN; a result that is ``None`` (``diverged_at`` of a bounded run) is left out of the attributes
and named in ``absent``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

import flexlv

if TYPE_CHECKING:
    from flexlv.control.ascent import AscentMargins
    from flexlv.control.margins import LoopMargins
    from flexlv.control.response import LinearAnalysis, LoopResponse
    from flexlv.dynamics.paradox import DampingParadox
    from flexlv.dynamics.response import TimeResponse

__all__ = [
    "sweep_dataset",
    "time_response_dataset",
    "paradox_dataset",
    "loop_response_dataset",
    "linear_analysis_dataset",
    "margins_dataset",
    "frequency_response_dataset",
    "ascent_dataset",
    "vehicle_attrs",
    "loop_attrs",
    "write",
]


def _attrs(**values) -> dict:
    """NetCDF attributes: numbers as float/int, bool as int, ``None`` named in ``absent``."""
    out: dict = {}
    absent = []
    for k, v in values.items():
        if v is None:
            absent.append(k)
        elif isinstance(v, (bool, np.bool_)):
            out[k] = int(v)
        elif isinstance(v, (int, np.integer)):
            out[k] = int(v)
        elif isinstance(v, (float, np.floating)):
            out[k] = float(v)
        else:
            out[k] = str(v)
    if absent:
        out["absent"] = " ".join(absent)
    return out


def _dataset_attrs(**values) -> dict:
    """A dataset's attributes (:func:`_attrs`), with the flexlv version that wrote it."""
    return _attrs(**values, flexlv_version=flexlv.__version__)


def _mode_coord(n_modes: int, long_name: str = "bending mode (1-based)") -> tuple:
    """The ``mode`` coordinate ``1..n_modes``."""
    return ("mode", np.arange(1, n_modes + 1, dtype=np.int16), {"long_name": long_name})


def _or_nan(runs, name: str) -> np.ndarray:
    """The field ``name`` of each run, NaN where it is None."""
    return np.array([np.nan if getattr(r, name) is None else getattr(r, name) for r in runs], dtype=float)


def _run_coords(dim: str, runs: Mapping, long_name: str, time) -> dict:
    """The coordinates of runs sampled on one time axis: their names along ``dim`` and the
    times (s)."""
    return {
        dim: (dim, list(runs), {"long_name": long_name}),
        "time": ("time", np.asarray(time), {"long_name": "time", "units": "s"}),
    }


def vehicle_attrs(vehicle) -> dict:
    """The vehicle's parameters (SI) as attributes: length, mass, EI, mass per length, joint."""
    a = {"vehicle_length_m": vehicle.length, "vehicle_mass_kg": vehicle.mass}
    for name, unit in (
        ("ei", "N_m2"),
        ("mass_per_length", "kg_m"),
        ("l1", "L"),
        ("kr", "EI_L"),
        ("ks", "EI_L3"),
    ):
        try:
            value = getattr(vehicle, name)
        except (AttributeError, ValueError):  # a general vehicle has no single EI or joint
            continue
        if isinstance(value, (int, float, np.floating)):
            a[f"vehicle_{name}_{unit}"] = float(value)
    return a


def loop_attrs(loop) -> dict:
    """The loop design as attributes (SI) and its ``repr``."""
    return {
        "loop": repr(loop),
        "fs_hz": loop.fs,
        "kp": loop.kp,
        "kd": loop.kd,
        "ki": loop.ki,
        "actuator_tau_s": loop.tau,
        "rate_limit_rad_s": loop.rate_limit,
        "deflection_limit_rad": loop.deflection_limit,
        "modal_damping_ratio": loop.damping,
        "n_modes": loop.n_modes,
        "x_imu_m": loop.x_imu,
        "notch_bandwidth_hz": loop.notch_bandwidth,
        **vehicle_attrs(loop.vehicle),
    }


def _padded(arrays: Sequence[np.ndarray], n: int) -> np.ndarray:
    """Stack 1-d (or 2-d along axis 0) arrays of length <= n, NaN after a run's end."""
    first = np.asarray(arrays[0])
    out = np.full((len(arrays), n, *first.shape[1:]), np.nan)
    for i, a in enumerate(arrays):
        a = np.asarray(a, dtype=float)
        out[i, : a.shape[0]] = a
    return out


def sweep_dataset(sweep, *, title: str, l1: float, kr: float, ks: float, **attrs):
    """The frequencies of a :class:`flexlv.FrequencySweep` versus the follower force: real and
    imaginary parts of ``omega/omega_1(0)`` per mode (a complex pair marks flutter), the
    configuration and the critical force as attributes."""
    import xarray as xr

    w = np.asarray(sweep.frequencies)
    c = sweep.critical
    crit = {}
    if c is not None:
        crit = {
            "p0cr": c.p0,
            "critical_kind": c.kind,
            "critical_modes": " ".join(str(m) for m in c.modes),
            "critical_frequency": c.frequency,
        }
    return xr.Dataset(
        {
            "frequency_real": (
                ("p0", "mode"),
                w.real,
                {"long_name": "real part of the frequency", "units": "omega_1(0)"},
            ),
            "frequency_imag": (
                ("p0", "mode"),
                w.imag,
                {"long_name": "imaginary part of the frequency (non-zero: flutter)", "units": "omega_1(0)"},
            ),
        },
        coords={
            "p0": (
                "p0",
                np.asarray(sweep.p0, dtype=float),
                {"long_name": "follower force", "units": "EI/L^2"},
            ),
            "mode": _mode_coord(w.shape[1], "mode (1-based)"),
        },
        attrs=_dataset_attrs(title=title, l1=l1, kr=kr, ks=ks, **crit, **attrs),
    )


#: The scalars of the longest time response stored as attributes: attribute -> field (the
#: attribute names carry the unit).
_RESPONSE_ATTRS = dict(
    p0_n="p0",
    p0_bar="p0_bar",
    x_sensor_m="x_sensor",
    x_force_m="x_force",
    growth_rate_1_s="growth_rate",
    growth_frequency_rad_s="growth_frequency",
    unstable="unstable",
)


def time_response_dataset(runs: Mapping[str, TimeResponse], *, title: str, **attrs):
    """The responses at the IMU of :class:`flexlv.TimeResponse` runs on one time grid.

    Parameters
    ----------
    runs : mapping of str -> TimeResponse
        The runs by integrator (``"newmark"``, ``"rk4"``); the same time grid, a diverged run
        padded with NaN after its end.
    title : str
        What the figure shows.
    **attrs
        Further parameters (the force, the vehicle), stored as attributes.
    """
    import xarray as xr

    rs = list(runs.values())
    longest = max(rs, key=lambda r: r.time.size)
    n = longest.time.size
    dims = ("integrator", "time")
    ds = xr.Dataset(
        {
            "displacement": (
                dims,
                _padded([r.displacement for r in rs], n),
                {"long_name": "bending deflection at the IMU", "units": "m"},
            ),
            "slope": (
                dims,
                _padded([r.slope for r in rs], n),
                {"long_name": "bending slope at the IMU", "units": "rad"},
            ),
            "force": (
                dims,
                _padded([r.force for r in rs], n),
                {"long_name": "transverse force at the tail", "units": "N"},
            ),
            "measured_growth_rate": (
                ("integrator",),
                _or_nan(rs, "measured_growth_rate"),
                {"long_name": "growth rate fitted to the modal state norm", "units": "1/s"},
            ),
        },
        coords=_run_coords("integrator", runs, "time integrator", longest.time),
        attrs=_dataset_attrs(
            title=title, **{k: getattr(longest, f) for k, f in _RESPONSE_ATTRS.items()}, **attrs
        ),
    )
    return ds


def paradox_dataset(par: DampingParadox, **attrs):
    """The damped critical forces of a :class:`flexlv.dynamics.paradox.DampingParadox` versus
    the damping level, one row per damping distribution."""
    import xarray as xr

    names = list(par.p0)
    return xr.Dataset(
        {
            "p0cr": (
                ("distribution", "zeta"),
                np.array([np.asarray(par.p0[k], dtype=float) for k in names]),
                {"long_name": "damped critical follower force", "units": "EI/L^2"},
            )
        },
        coords={
            "distribution": ("distribution", names, {"long_name": "damping distribution"}),
            "zeta": (
                "zeta",
                np.asarray(par.zeta, dtype=float),
                {"long_name": "damping ratio of mode 1", "units": "1"},
            ),
        },
        attrs=_dataset_attrs(
            title="damped critical force as the damping goes to zero",
            p0cr_undamped=par.p0_undamped,
            n_modes=par.n_modes,
            **attrs,
        ),
    )


def loop_response_dataset(runs: Mapping[str, LoopResponse], *, title: str, band=None, **attrs):
    """Simulated runs of the pitch loop (:class:`flexlv.control.loop.LoopResponse`) by notch
    setting, on the longest run's sample times (a diverged run padded with NaN).

    ``band`` (optional) is the bending-band filter of the figures, ``band(x, fs)``: the bending
    band of the actuator deflection and of the IMU slope are stored with the raw signals.
    """
    import xarray as xr

    rs = list(runs.values())
    longest = max(rs, key=lambda r: r.time.size)
    n = longest.time.size
    dims = ("notch", "time")
    signals = {
        "delta": ("actuator deflection", "rad"),
        "delta_cmd": ("actuator command", "rad"),
        "theta": ("rigid pitch", "rad"),
        "theta_b": ("bending slope at the IMU", "rad"),
        "theta_t": ("sensed total pitch", "rad"),
        "rate_t": ("sensed total pitch rate", "rad/s"),
        "deflection": ("bending deflection at the IMU", "m"),
    }
    data: dict[str, tuple] = {
        k: (dims, _padded([getattr(r, k) for r in rs], n), {"long_name": what, "units": unit})
        for k, (what, unit) in signals.items()
    }
    data["notch_frequency"] = (
        dims,
        _padded(
            [np.full(r.time.size, np.nan) if r.notch_frequency is None else r.notch_frequency for r in rs], n
        ),
        {"long_name": "notch centre in use (FRLS estimate when adaptive)", "units": "Hz"},
    )
    if band is not None:
        data["delta_bending_band"] = (
            dims,
            _padded([band(r.delta, r.fs) for r in rs], n),
            {"long_name": "bending band of the actuator deflection", "units": "rad"},
        )
        data["theta_b_bending_band"] = (
            dims,
            _padded([band(r.theta_b, r.fs) for r in rs], n),
            {"long_name": "bending band of the IMU slope", "units": "rad"},
        )
    data["diverged_at"] = (
        ("notch",),
        _or_nan(rs, "diverged_at"),
        {"long_name": "time the run left the divergence bound (NaN: bounded)", "units": "s"},
    )
    return xr.Dataset(
        data,
        coords=_run_coords("notch", runs, "bending filter", longest.time),
        attrs=_dataset_attrs(
            title=title,
            p0_n=longest.p0,
            bending_frequency_hz=longest.bending_frequency,
            **attrs,
        ),
    )


def linear_analysis_dataset(analyses: Mapping[str, LinearAnalysis], **attrs):
    """Closed-loop eigen-analyses (:class:`flexlv.control.loop.LinearAnalysis`) versus P0 by
    notch setting, on one P0 grid."""
    import xarray as xr

    las = list(analyses.values())
    p0 = np.asarray(las[0].p0, dtype=float)
    for la in las[1:]:
        if not np.array_equal(np.asarray(la.p0), p0):
            raise ValueError("analyses must share one P0 grid")
    dims = ("notch", "p0")

    def stack(name):
        return np.array([np.asarray(getattr(la, name), dtype=float) for la in las])

    return xr.Dataset(
        {
            "growth_rate": (
                dims,
                stack("growth_rate"),
                {"long_name": "growth rate of the least stable bending mode", "units": "1/s"},
            ),
            "frequency": (
                dims,
                stack("frequency"),
                {"long_name": "damped frequency of that mode", "units": "Hz"},
            ),
            "spectral_radius": (
                dims,
                stack("spectral_radius"),
                {"long_name": "largest closed-loop |z|", "units": "1"},
            ),
            "stable": (
                dims,
                np.array([np.asarray(la.stable, dtype=np.int8) for la in las]),
                {"long_name": "closed loop stable (1) or not (0)"},
            ),
            "structural_growth_rate": (
                dims,
                stack("structural_growth_rate"),
                {"long_name": "largest growth rate of the open-loop elastic model", "units": "1/s"},
            ),
            "notch_frequency": (
                dims,
                np.array(
                    [
                        np.full(p0.size, np.nan)
                        if la.notch_frequency is None
                        else np.asarray(la.notch_frequency, dtype=float)
                        for la in las
                    ]
                ),
                {"long_name": "notch centre (frozen adaptive notch)", "units": "Hz"},
            ),
        },
        coords={
            "notch": ("notch", list(analyses), {"long_name": "bending filter"}),
            "p0": ("p0", p0, {"long_name": "thrust", "units": "N"}),
        },
        attrs=_dataset_attrs(
            title="closed-loop eigenvalues versus P0",
            min_frequency_hz=las[0].min_frequency,
            sample_rate_hz=las[0].fs,
            **attrs,
        ),
    )


#: The LoopMargins arrays per P0 and per P0 and bending mode, with their long names and units.
_MARGINS_1D = {
    "stable": ("closed loop stable (1) or not (0)", None),
    "spectral_radius": ("largest closed-loop |z|", "1"),
    "gain_margin_db": ("upper rigid gain margin (inf: none)", "dB"),
    "gain_margin_hz": ("phase-crossover frequency of the upper gain margin", "Hz"),
    "lower_gain_margin_db": ("lower rigid gain margin (-inf: none)", "dB"),
    "lower_gain_margin_hz": ("frequency of the lower gain margin", "Hz"),
    "phase_margin_deg": ("rigid phase margin", "deg"),
    "crossover_hz": ("gain-crossover frequency", "Hz"),
    "delay_margin_s": ("delay margin", "s"),
    "rigid_band_hz": ("upper end of the rigid band", "Hz"),
    "rigid_meets_criteria": ("rigid margins meet the criteria (1) or not (0)", None),
    "notch_frequency": ("notch centre (NaN: no notch)", "Hz"),
}
_MARGINS_2D = {
    "mode_frequency_hz": ("open-loop elastic frequency", "Hz"),
    "mode_alias_hz": ("where the mode appears in the sampled loop", "Hz"),
    "peak_frequency_hz": ("frequency of the mode's open-loop peak", "Hz"),
    "peak_gain_db": ("open-loop gain at the peak", "dB"),
    "peak_phase_deg": ("open-loop phase at the peak", "deg"),
    "mode_gain_margin_db": ("signed gain margin over the mode's cell", "dB"),
    "mode_phase_margin_deg": ("signed phase margin over the mode's cell", "deg"),
    "phase_stabilised": ("phase-stabilised (1) or gain-stabilised (0)", None),
    "mode_margin": ("-peak [dB] if gain-stabilised, phase margin [deg] if phase-stabilised", None),
    "mode_meets_criterion": ("the mode meets its criterion (1) or not (0)", None),
}


def _margin_vars(ms: Sequence[LoopMargins], lead: tuple) -> dict:
    data = {}
    for name, (what, unit) in {**_MARGINS_1D, **_MARGINS_2D}.items():
        arrays = [np.asarray(getattr(m, name)) for m in ms]
        stacked = np.array([a.astype(np.int8) if a.dtype == bool else a.astype(float) for a in arrays])
        dims = lead + (("p0",) if name in _MARGINS_1D else ("p0", "mode"))
        a = {"long_name": what} | ({"units": unit} if unit else {})
        data[name] = (dims, stacked, a)
    return data


def margins_dataset(margins: Mapping[str, LoopMargins], **attrs):
    """Margins (:class:`flexlv.control.margins.LoopMargins`) versus P0 by notch setting, on one
    P0 grid: the rigid margins per P0, the bending modes' per P0 and mode."""
    import xarray as xr

    ms = list(margins.values())
    p0 = np.asarray(ms[0].p0, dtype=float)
    n_modes = np.asarray(ms[0].mode_margin).shape[1]
    return xr.Dataset(
        _margin_vars(ms, ("notch",)),
        coords={
            "notch": ("notch", list(margins), {"long_name": "bending filter"}),
            "p0": ("p0", p0, {"long_name": "thrust", "units": "N"}),
            "mode": _mode_coord(n_modes),
        },
        attrs=_dataset_attrs(
            title="stability margins versus P0",
            criteria=repr(ms[0].criteria),
            **attrs,
        ),
    )


def frequency_response_dataset(
    frequency, responses: Mapping[str, np.ndarray], margins: Mapping[str, LoopMargins], **attrs
):
    """The open-loop frequency response ``L(e^{j2πfT})`` behind a Nichols chart: gain (dB) and
    unwrapped phase (deg) per notch setting on one frequency grid, with the margins at that P0
    (:class:`flexlv.control.margins.LoopMargins` of one thrust)."""
    import xarray as xr

    f = np.asarray(frequency, dtype=float)
    L = np.array([np.asarray(responses[k]) for k in responses])
    ok = np.isfinite(L) & (L != 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        gain = np.where(ok, 20 * np.log10(np.abs(L)), np.nan)
    phase = np.full(L.shape, np.nan)
    for i in range(L.shape[0]):
        phase[i, ok[i]] = np.degrees(np.unwrap(np.angle(L[i, ok[i]])))
    ms = [margins[k] for k in responses]
    data = {
        "gain_db": (("notch", "frequency"), gain, {"long_name": "open-loop gain", "units": "dB"}),
        "phase_deg": (
            ("notch", "frequency"),
            phase,
            {"long_name": "open-loop phase, unwrapped", "units": "deg"},
        ),
        "real": (("notch", "frequency"), L.real, {"long_name": "real part of the open loop", "units": "1"}),
        "imag": (
            ("notch", "frequency"),
            L.imag,
            {"long_name": "imaginary part of the open loop", "units": "1"},
        ),
    }
    data.update(_margin_vars(ms, ("notch",)))
    n_modes = np.asarray(ms[0].mode_margin).shape[1]
    return xr.Dataset(
        data,
        coords={
            "notch": ("notch", list(responses), {"long_name": "bending filter"}),
            "frequency": ("frequency", f, {"long_name": "frequency", "units": "Hz"}),
            "p0": ("p0", np.asarray(ms[0].p0, dtype=float), {"long_name": "thrust", "units": "N"}),
            "mode": _mode_coord(n_modes),
        },
        attrs=_dataset_attrs(
            title="open loop broken at the actuator command (Nichols chart)",
            **attrs,
        ),
    )


def ascent_dataset(ascent: AscentMargins, **attrs):
    """The frozen-time points of an ascent and their margins
    (:class:`flexlv.control.margins.AscentMargins`), one row per point."""
    import xarray as xr

    pts = ascent.points
    t = np.array([p.time for p in pts], dtype=float)
    data = {
        "thrust": (("time",), np.array([p.thrust for p in pts]), {"long_name": "thrust", "units": "N"}),
        "mass": (("time",), np.array([p.mass for p in pts]), {"long_name": "vehicle mass", "units": "kg"}),
        "speed": (("time",), np.array([p.speed for p in pts]), {"long_name": "air speed", "units": "m/s"}),
        "dynamic_pressure": (
            ("time",),
            np.array([p.dynamic_pressure for p in pts]),
            {"long_name": "dynamic pressure", "units": "Pa"},
        ),
        "a": (
            ("time", "coefficient"),
            np.array([list(p.rigid.a) for p in pts], dtype=float),
            {"long_name": "rigid pitch coefficients a1-a6 of Eq. 18"},
        ),
        "b1": (
            ("time",),
            np.array([p.rigid.b1 for p in pts]),
            {"long_name": "rigid pitch coefficient b1 of Eq. 18"},
        ),
        "b2": (
            ("time",),
            np.array([p.rigid.b2 for p in pts]),
            {"long_name": "rigid pitch coefficient b2 of Eq. 18"},
        ),
    }
    ms = ascent.margins
    margin = _margin_vars(ms, ("time",))
    for name, (dims, values, a) in margin.items():
        # one thrust per point: drop the P0 axis of each row
        data[name] = (tuple(d for d in dims if d != "p0"), values[:, 0], a)
    n_modes = np.asarray(ms[0].mode_margin).shape[1]
    return xr.Dataset(
        data,
        coords={
            "time": ("time", t, {"long_name": "flight time", "units": "s"}),
            "coefficient": ("coefficient", [f"a{i + 1}" for i in range(len(pts[0].rigid.a))]),
            "mode": _mode_coord(n_modes),
        },
        attrs=_dataset_attrs(
            title="margins along the example ascent (frozen time)",
            criteria=repr(ms[0].criteria),
            **attrs,
        ),
    )


def write(ds, path: str | Path) -> str:
    """Write ``ds`` as NetCDF (h5netcdf) at ``path``; returns the file name."""
    path = Path(path)
    ds.to_netcdf(path, engine="h5netcdf")
    return path.name
