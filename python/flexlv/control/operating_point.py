"""One frozen operating point of the pitch loop: the loop at one thrust with its elastic model,
its airframe (the continuous plant from the effector angle, :class:`flexlv._core.Airframe`), the
notch and the typed core configuration. :meth:`flexlv.PitchLoop.at` builds it; the simulation,
the eigen-analysis, the open loop, the margins, Bode and Nichols all read the same object."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from flexlv import _core
from flexlv.control.margins import LoopMargins, criteria_or_default
from flexlv.control.response import LoopEigenvalues, LoopResponse, readonly, worst_bending

__all__ = ["OperatingPoint", "PlantGuard"]


class ThrustOverflowError(ValueError):
    """A thrust so large that the elastic model's one-sample transition overflows: a ValueError
    naming the thrust's parameter, with the thrust kept as ``.thrust`` [N] so that a caller that
    took the thrust under another name can say so (:meth:`renamed`)."""

    def __init__(self, name: str, thrust) -> None:
        self.thrust = thrust
        super().__init__(
            f"{name} = {thrust!r} N is out of range: the elastic model at this thrust grows by more "
            "than 1e300 within one control sample (allowed: a thrust whose one-sample transition "
            "stays within 1e300, the headroom of the closed loop's eigen-solve)"
        )

    def renamed(self, name: str) -> ThrustOverflowError:
        """The same error naming ``name``."""
        return ThrustOverflowError(name, self.thrust)


class PlantGuard:
    """Turns the core's overflow of the plant's one-sample transition (a thrust so large that the
    elastic model grows by more than the floating-point range over one sample) into a ValueError
    naming the thrust."""

    def __init__(self, name: str, value) -> None:
        self.name, self.value = name, value

    def __enter__(self):
        return self

    def __exit__(self, typ, exc, tb):
        if typ is not None and issubclass(typ, _core.ConvergenceError) and "matrix exponential" in str(exc):
            raise ThrustOverflowError(self.name, self.value) from None
        return False


def _filter_states(cfg: _core.LoopConfig) -> tuple[int, int]:
    """The filter states of the attitude and the rate channel in the sampled loop: two per
    section of each channel's chain (docs/theory.md Eq. 6.26)."""
    sections = len(cfg.notch_sections) if cfg.notch_sections else int(cfg.notch is not None)
    if cfg.attitude_chain is None or cfg.rate_chain is None:
        n = 2 * (int(cfg.rolloff_hz is not None) + sections)
        return n, n
    return tuple(  # type: ignore[return-value]
        2 * (int(c.rolloff_hz is not None) + len(c.notches) + (sections if c.notch else 0))
        for c in (cfg.attitude_chain, cfg.rate_chain)
    )


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """The loop frozen at one thrust.

    Attributes
    ----------
    thrust : float
        N.
    notch : {None, "fixed", "adaptive"}
        The notch of this point (the adaptive notch is analysed frozen at ``notch_frequency``).
    notch_frequency : float or None
        Notch centre [Hz] of the linear analysis (where the adaptive notch converges).
    notch_start : float or None
        Initial centre [Hz] of the adaptive notch in a run (the fixed notch's centre).
    elastic : flexlv.ElasticModel or None
        The elastic model at the thrust (None: the rigid loop).
    airframe : flexlv._core.Airframe
        The continuous plant from the effector angle δ to the blended sensed attitude and rate
        (its ``a``, ``b``, ``c_attitude``, ``c_rate`` and ``modes``).
    config : flexlv._core.LoopConfig
        The typed loop configuration (the notch at ``notch_start``).
    fs : float
        Control rate, Hz.
    plain_config : flexlv._core.LoopConfig
        The configuration without notch (the dominant bending mode's).
    min_frequency : float
        Hz; the eigenvalues of natural frequency at or above it are bending modes.
    """

    thrust: float
    notch: str | None
    notch_frequency: float | None
    notch_start: float | None
    elastic: object | None
    airframe: _core.Airframe = field(repr=False)
    config: _core.LoopConfig = field(repr=False)
    fs: float
    min_frequency: float
    deflection_limit: float = field(repr=False)
    rate_limit: float = field(repr=False)
    plain_config: _core.LoopConfig = field(repr=False)

    @functools.cached_property
    def bending_frequency(self) -> float | None:
        """Frequency [Hz] of the dominant bending mode of the loop without notch at this thrust
        (None for the rigid loop)."""
        if self.elastic is None:
            return None
        if self.notch is None:
            return self.dominant_bending()[1]
        with PlantGuard("p0", self.thrust):
            out = _core.loop_analyse(self.plain_config, self.airframe, None)
        e = LoopEigenvalues(z=out.z, frequency=out.frequency, matrix=out.matrix, fs=self.fs)
        return worst_bending(e, self.min_frequency)[1]

    # --------------------------------------------------------------- the plant
    def state_space(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(A, B, C, D)`` of the continuous plant from the actuator command [rad] to the sensed
        attitude [rad] and rate [rad/s] (actuator states first, then the airframe's)."""
        a, b, c, _ = _core.loop_continuous_plant(self.config, self.airframe)
        return readonly(a), readonly(b), readonly(c), readonly(np.zeros((2, 1)))

    def plant(self):
        """The continuous plant as a ``control.StateSpace`` (python-control, the ``control``
        extra): input ``actuator_command`` [rad], outputs ``attitude`` [rad] and ``rate``
        [rad/s]."""
        import control

        a, b, c, d = self.state_space()
        return control.ss(a, b, c, d, inputs=["actuator_command"], outputs=["attitude", "rate"], name="plant")

    # ------------------------------------------------------------ simulation
    def simulate(self, t_end: float, reference: np.ndarray, initial=None) -> LoopResponse:
        """Run the loop for ``t_end`` s with the pitch reference ``reference`` [rad, one value per
        sample] from the airframe state ``initial`` (None: at rest); see
        :meth:`flexlv.PitchLoop.simulate` for the checked entry point."""
        with PlantGuard("p0", self.thrust):
            out = _core.loop_simulate(self.config, self.airframe, t_end, reference, initial)
        return LoopResponse(
            time=readonly(out.time),
            delta=readonly(out.delta),
            delta_cmd=readonly(out.delta_cmd),
            theta=readonly(out.theta),
            theta_b=readonly(out.theta_b),
            theta_t=readonly(out.theta_t),
            rate_t=readonly(out.rate_t),
            deflection=readonly(out.deflection),
            notch_frequency=None if self.notch is None else readonly(out.notch_frequency),
            residual=readonly(out.residual) if self.notch == "adaptive" else None,
            diverged_at=out.diverged_at,
            p0=self.thrust,
            notch=self.notch,
            fs=self.fs,
            deflection_limit=self.deflection_limit,
            rate_limit=self.rate_limit,
            bending_frequency=self.bending_frequency,
            notch_frequencies=None if self.notch is None else readonly(out.notch_frequencies),
        )

    # ------------------------------------------------------- linear analysis
    def eigenvalues(self) -> LoopEigenvalues:
        """The closed-loop eigen-analysis of the sampled loop at this point."""
        with PlantGuard("p0", self.thrust):
            out = _core.loop_analyse(self.config, self.airframe, self.notch_frequency)
        return LoopEigenvalues(
            z=readonly(out.z), frequency=readonly(out.frequency), matrix=readonly(out.matrix), fs=self.fs
        )

    def dominant_bending(self) -> tuple[float, float]:
        """``(growth rate [1/s], frequency [Hz])`` of the least stable bending eigenvalue (natural
        frequency ≥ :attr:`min_frequency`) of this point's loop."""
        return worst_bending(self.eigenvalues(), self.min_frequency)

    def open_loop(self):
        """The discrete open loop as a ``control.StateSpace`` (python-control), broken at the
        actuator command.

        Input ``actuator_command`` (the command entering the computational delay), output
        ``feedback_command`` (minus the controller's command): ``control.feedback(L)`` (negative
        unit feedback) is the sampled loop of :meth:`simulate` with the reference at zero, and
        its poles are those of :meth:`eigenvalues`. ``dt = 1/fs``.
        """
        import control

        with PlantGuard("p0", self.thrust):
            ol = _core.loop_open_loop(self.config, self.airframe, self.notch_frequency)
        n_plant = ol.plant_states
        n_act = n_plant - self.airframe.n_states
        names = ["delta"] + (["delta_rate"] if n_act == 2 else [])
        if self.airframe.layout == "rigid_elastic":
            nm = (self.airframe.n_states - 3) // 2
            names += (
                ["theta", "q", "x3"]
                + [f"eta{i + 1}" for i in range(nm)]
                + [f"eta{i + 1}_dot" for i in range(nm)]
            )
        else:
            names += [f"x{i + 1}" for i in range(self.airframe.n_states)]
        has_int = self.config.ki != 0
        n_theta, n_rate = _filter_states(self.config)
        names += [f"filter_theta{i + 1}" for i in range(n_theta)]
        names += [f"filter_rate{i + 1}" for i in range(n_rate)]
        if has_int:
            names.append("integral")
        if self.config.delay_samples:
            names.append("command_delay")
        return control.ss(
            ol.a,
            ol.b,
            ol.c,
            ol.d,
            ol.dt,
            inputs=["actuator_command"],
            outputs=["feedback_command"],
            states=names,
            name="open_loop",
        )

    def frequency_response(self, frequencies) -> np.ndarray:
        """The open-loop frequency response ``L(e^{j2πfT})`` (complex) at ``frequencies`` [Hz],
        ``1e-6·fs <= f <= fs/2``."""
        try:
            f = np.atleast_1d(np.asarray(frequencies))
        except ValueError:
            raise ValueError(
                "frequencies must be a 1-d array of real numbers (Hz), got a ragged sequence"
            ) from None
        if f.dtype.kind not in "iuf" or f.dtype == bool:
            raise TypeError(f"frequencies must be real numbers (Hz), got dtype {f.dtype}")
        f = np.ascontiguousarray(f.astype(float).ravel())
        if not np.all((f >= 1e-6 * self.fs) & (f <= self.fs / 2)):
            # f = 0 is the rigid integrator's pole on the unit circle
            raise ValueError(f"frequencies must satisfy 1e-6·fs <= f <= fs/2 = {self.fs / 2:g} Hz")
        if f.size > _core.loop_defaults().max_samples:
            raise ValueError(f"frequencies: at most {_core.loop_defaults().max_samples} values per call")
        with PlantGuard("p0", self.thrust):
            L = np.asarray(_core.loop_frequency_response(self.config, self.airframe, self.notch_frequency, f))
        if not np.all(np.isfinite(L)):
            raise ValueError(
                f"p0 = {self.thrust!r} N is out of range: the open loop at this thrust overflows the "
                "floating-point range (allowed: a thrust whose frequency response is finite)"
            )
        return L

    def margins(self, criteria=None) -> LoopMargins:
        """The stability margins of this point (:class:`flexlv.control.margins.LoopMargins`, one
        thrust), judged by ``criteria`` (default :func:`flexlv.control.margins.MarginCriteria`)."""
        crit = criteria_or_default(criteria)
        with PlantGuard("p0", self.thrust):
            t = _core.loop_margins(self.config, [self.airframe], [self.notch_frequency], crit)
        nf = math.nan if self.notch_frequency is None else self.notch_frequency
        return LoopMargins.from_table([self.thrust], t, self.notch, [nf], crit)

    def bode(self, ax=None):
        """Bode diagram of the open loop, bending peaks labelled; returns the two axes."""
        from flexlv.control.frequency import bode_diagram

        return bode_diagram(self, ax=ax)

    def nichols(self, ax=None):
        """Nichols chart of the open loop, bending peaks labelled; returns the axes."""
        from flexlv.control.frequency import nichols_chart

        return nichols_chart(self, ax=ax)

    def __repr__(self) -> str:
        nf = "" if self.notch_frequency is None else f" at {self.notch_frequency:.4g} Hz"
        return (
            f"OperatingPoint(thrust={self.thrust:.6g} N, notch={self.notch!r}{nf}, "
            f"{self.airframe.n_states} airframe states, fs={self.fs:g} Hz)"
        )
