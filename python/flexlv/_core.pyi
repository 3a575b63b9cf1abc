"""Type stub of the Rust extension ``flexlv._core`` (each stage adds its section)."""

from collections.abc import Sequence
from typing import Protocol, final

import numpy as np
import numpy.typing as npt
from numpy.typing import NDArray

__version__: str
# the names the module registers (PyO3 builds the runtime list from the registrations)
__all__ = [
    "AdaptiveNotchCascadeCore",
    "AdaptiveNotchCore",
    "Airframe",
    "CODE_DIVERGENCE",
    "CODE_FAILED",
    "CODE_FLUTTER",
    "CODE_NONE",
    "ConvergenceError",
    "CriticalForceBatch",
    "CriticalThrust",
    "DEFAULT_CONVERGENCE_RTOL",
    "DEFAULT_N_MAX",
    "DEFAULT_N_MONITOR",
    "DEFAULT_P0_MAX",
    "DEFAULT_REL_TOL",
    "DispersionBatch",
    "DivergenceError",
    "FLOQUET_DEFAULT_TOL",
    "FLOQUET_FIRST_STEPS",
    "FLOQUET_MAX_FREQUENCY",
    "FLOQUET_MAX_STEPS",
    "FLOQUET_MAX_TOL",
    "FLOQUET_MIN_TOL",
    "FlightPlant",
    "JointedBeam",
    "ChannelChain",
    "LoopConfig",
    "LoopDefaults",
    "LoopEigen",
    "LoopRun",
    "MAX_BATCH",
    "MAX_CONVERGENCE_RTOL",
    "MAX_DAMPING",
    "MAX_GAIN",
    "MAX_LAM",
    "MAX_MODAL_FREQUENCY",
    "MAX_MODES",
    "MAX_REL_TOL",
    "MAX_STIFFNESS",
    "MIN_CONVERGENCE_RTOL",
    "MIN_L1",
    "MIN_REL_TOL",
    "MIN_STIFFNESS",
    "MarginCriteria",
    "MarginTable",
    "ModalModel",
    "ModalStepper",
    "ModalTrajectory",
    "ModeSet",
    "NotchFilter",
    "OUTCOMES",
    "OpenLoop",
    "P0_LIMIT",
    "RitzModel",
    "STABLE_LN_RHO",
    "StopFlag",
    "ThrustModel",
    "VEHICLE_MIN_PIECE",
    "VehicleLoopDefaults",
    "VehicleStructure",
    "__version__",
    "adaptive_notch_defaults",
    "check_aero",
    "check_engine",
    "check_sensor",
    "check_slosh",
    "converged_critical_force",
    "convergence",
    "critical_force_many",
    "dispersions_batch",
    "flight_airframe",
    "flight_condition_defaults",
    "flight_plant",
    "flight_rigid_pitch",
    "flight_sensor_station",
    "flight_slosh_frequencies",
    "flight_mode_boundary",
    "integrate_modal",
    "loop_analyse",
    "loop_continuous_plant",
    "loop_default_forgetting",
    "loop_defaults",
    "loop_frequency_response",
    "loop_margins",
    "loop_margins_given",
    "loop_margins_sweep",
    "loop_notch_target",
    "loop_open_loop",
    "loop_sample_count",
    "loop_simulate",
    "loop_vehicle_defaults",
    "lowpass_coefficients",
    "modal_critical_thrust",
    "notch_coefficients",
    "nulling_weights",
    "pd_gains",
    "rigid_from_flight",
    "rigid_state_space",
]

class ConvergenceError(RuntimeError): ...
class DivergenceError(RuntimeError): ...

# --- notch: lattice notch and FRLS adaptive notch ------------------------------------

def notch_coefficients(
    f0: float, bandwidth: float, fs: float
) -> tuple[tuple[float, float, float], tuple[float, float, float]]: ...
def adaptive_notch_defaults() -> tuple[float, float, float, float, float, int, int, float, float]:
    """(forgetting, p0, p_max, hold_level, gate, outlier_run, max_sections, band_below, band_above)
    of the core's defaults."""

@final
class NotchFilter:
    def __new__(cls, f0: float, bandwidth: float, fs: float) -> NotchFilter: ...
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def b(self) -> tuple[float, float, float]: ...
    @property
    def a(self) -> tuple[float, float, float]: ...
    def process(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def reset(self) -> None: ...

@final
class AdaptiveNotchCore:
    def __new__(
        cls,
        fs: float,
        f0: float,
        bandwidth: float,
        forgetting: float,
        p0: float,
        p_max: float,
        f_min: float | None,
        f_max: float | None,
        hold_level: float,
        gate: float,
    ) -> AdaptiveNotchCore: ...
    def process(
        self, x: npt.NDArray[np.float64], record: bool = False
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None]: ...
    def update(self, x: float) -> float: ...
    @property
    def frequency(self) -> float: ...
    @property
    def alpha(self) -> float: ...
    @property
    def beta(self) -> float: ...
    @property
    def coefficients(self) -> tuple[tuple[float, float, float], tuple[float, float, float]]: ...
    @property
    def covariance(self) -> float: ...
    @property
    def level(self) -> float: ...
    @property
    def holding(self) -> bool: ...
    @property
    def rejected(self) -> int: ...
    @property
    def outliers(self) -> int: ...
    @property
    def restarts(self) -> int: ...
    def reset(self) -> None: ...
    def retune(self, f0: float) -> None: ...

@final
class AdaptiveNotchCascadeCore:
    def __new__(
        cls,
        fs: float,
        f0: Sequence[float],
        bandwidth: Sequence[float],
        forgetting: Sequence[float],
        p0: float,
        p_max: float,
        f_min: Sequence[float] | None,
        f_max: Sequence[float] | None,
        hold_level: float,
        gate: float,
        min_separation: float | None,
    ) -> AdaptiveNotchCascadeCore: ...
    def process(
        self, x: npt.NDArray[np.float64], record: bool = False
    ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64] | None]: ...
    def update(self, x: float) -> float: ...
    @property
    def sections(self) -> int: ...
    @property
    def min_separation(self) -> float: ...
    @property
    def band(self) -> list[tuple[float, float]]: ...
    @property
    def frequency(self) -> list[float]: ...
    @property
    def alpha(self) -> list[float]: ...
    @property
    def estimate(self) -> list[float]: ...
    @property
    def beta(self) -> list[float]: ...
    @property
    def coefficients(self) -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]: ...
    @property
    def covariance(self) -> list[float]: ...
    @property
    def level(self) -> list[float]: ...
    @property
    def holding(self) -> list[bool]: ...
    @property
    def rejected(self) -> list[int]: ...
    @property
    def outliers(self) -> list[int]: ...
    @property
    def restarts(self) -> list[int]: ...
    def reset(self) -> None: ...
    def retune(self, f0: Sequence[float]) -> None: ...

# --- structure: modes, Ritz matrices, stability ---------------------------------------
# --- structure: the vehicle's modes, Ritz model, critical thrust (src/bind/structure.rs) ---
@final
class ModeSet:
    @property
    def lam(self) -> NDArray[np.float64]: ...
    @property
    def coefficients(self) -> NDArray[np.float64]: ...
    @property
    def joints(self) -> NDArray[np.float64]: ...
    def shape(self, x: npt.NDArray[np.float64], derivative: int = 0) -> npt.NDArray[np.float64]: ...
    def rotation(self, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def __len__(self) -> int: ...

@final
class RitzModel:
    def __new__(cls, structure: VehicleStructure, n_modes: int) -> RitzModel: ...
    @property
    def n(self) -> int: ...
    @property
    def modes(self) -> ModeSet: ...
    @property
    def omega1(self) -> float: ...
    @property
    def mass(self) -> NDArray[np.float64]: ...
    @property
    def k0(self) -> NDArray[np.float64]: ...
    @property
    def g(self) -> NDArray[np.float64]: ...
    @property
    def f(self) -> NDArray[np.float64]: ...
    @property
    def c_joint(self) -> NDArray[np.float64]: ...
    def stiffness(self, p0: float) -> npt.NDArray[np.float64]: ...
    def damping_matrix(self, damping: list[float]) -> npt.NDArray[np.float64]: ...
    def mu(self, p0: float) -> npt.NDArray[np.complex128]: ...
    def frequencies(self, p0: float) -> npt.NDArray[np.complex128]: ...
    def sweep(self, p0s: npt.NDArray[np.float64]) -> npt.NDArray[np.complex128]: ...
    def state_eigenvalues(
        self, p0: float, damping: list[float] | None = None
    ) -> npt.NDArray[np.complex128]: ...
    def critical_force(
        self,
        n_monitor: int = ...,
        damping: list[float] | None = None,
        p0_max: float = ...,
        rel_tol: float = ...,
    ) -> CriticalThrust: ...
    def elastic_model(self, p0: float, damping: list[float], x_imu: float, x_force: float) -> ModalModel: ...

@final
class CriticalThrust:
    """The fields of ``flexlv.CriticalThrust`` (a test checks that the two lists agree)."""

    @property
    def thrust(self) -> float: ...
    @property
    def p0_bar(self) -> float: ...
    @property
    def kind(self) -> str: ...
    @property
    def modes(self) -> tuple[int, int]: ...
    @property
    def frequency_rad_s(self) -> float: ...
    @property
    def frequency_bar(self) -> float: ...
    @property
    def n_modes(self) -> int: ...
    @property
    def damped(self) -> bool: ...
    @property
    def thrust_max(self) -> float: ...
    @property
    def p0_bar_max(self) -> float: ...

@final
class CriticalForceBatch:
    @property
    def p0(self) -> NDArray[np.float64]: ...
    @property
    def kind(self) -> NDArray[np.int8]: ...
    @property
    def mode_a(self) -> NDArray[np.int16]: ...
    @property
    def mode_b(self) -> NDArray[np.int16]: ...
    @property
    def frequency(self) -> NDArray[np.float64]: ...
    @property
    def error(self) -> list[str]: ...
    def __len__(self) -> int: ...

def JointedBeam(l1: float, kr: float, ks: float) -> VehicleStructure: ...  # noqa: N802
def convergence(
    structure: VehicleStructure,
    ns: list[int],
    n_monitor: int = ...,
    damping: float | None = None,
    p0_max: float = ...,
    rel_tol: float = ...,
) -> list[CriticalThrust]: ...
def converged_critical_force(
    structure: VehicleStructure,
    n_monitor: int = ...,
    damping: float | None = None,
    rtol: float = ...,
    n_max: int = ...,
    p0_max: float = ...,
    rel_tol: float = ...,
) -> list[CriticalThrust]: ...
def critical_force_many(
    l1: npt.NDArray[np.float64],
    kr: npt.NDArray[np.float64],
    ks: npt.NDArray[np.float64],
    n_modes: int = 8,
    n_monitor: int = ...,
    p0_max: float = ...,
    rel_tol: float = ...,
) -> CriticalForceBatch: ...

MAX_MODES: int
MAX_LAM: float
MIN_L1: float
MIN_STIFFNESS: float
MAX_STIFFNESS: float
DEFAULT_N_MONITOR: int
DEFAULT_P0_MAX: float
P0_LIMIT: float
DEFAULT_REL_TOL: float
MIN_REL_TOL: float
MAX_REL_TOL: float
MAX_DAMPING: float
DEFAULT_CONVERGENCE_RTOL: float
MIN_CONVERGENCE_RTOL: float
MAX_CONVERGENCE_RTOL: float
DEFAULT_N_MAX: int
MAX_BATCH: int
CODE_FLUTTER: int
CODE_DIVERGENCE: int
CODE_NONE: int
CODE_FAILED: int
OUTCOMES: list[tuple[int, str]]

# --- integrate: Newmark-beta and RK4 on q'' + C q' + K q = b F(t), M = I ------------

def integrate_modal(
    method: str,  # "newmark" | "rk4"
    k: NDArray[np.float64],  # (n, n)
    b: NDArray[np.float64],  # (n,)
    dt: float,
    forces: NDArray[np.float64],  # (m + 1,) F at t0 + j dt
    midpoints: NDArray[np.float64] | None = None,  # (m,) F at the middle of each step
    c: NDArray[np.float64] | None = None,  # (n, n) damping
    c_diag: NDArray[np.float64] | None = None,  # (n,) diagonal damping
    q0: NDArray[np.float64] | None = None,
    qdot0: NDArray[np.float64] | None = None,
    t0: float = 0.0,
    divergence_bound: float = 1e100,
    with_velocity: bool = True,
) -> ModalTrajectory:
    """The trajectory; rows 0..=steps of the (m + 1, n) arrays are filled."""

@final
class ModalTrajectory:
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def qdot(self) -> NDArray[np.float64] | None: ...
    @property
    def steps(self) -> int: ...
    @property
    def diverged_at(self) -> float | None: ...

@final
class ModalStepper:
    def __new__(
        cls,
        method: str,
        k: NDArray[np.float64],
        b: NDArray[np.float64],
        dt: float,
        c: NDArray[np.float64] | None = None,
        c_diag: NDArray[np.float64] | None = None,
        divergence_bound: float = 1e100,
    ) -> ModalStepper: ...
    def set_state(self, t: float, q: list[float], qdot: list[float], force: float = 0.0) -> None: ...
    def step(self, f_start: float, f_end: float, f_mid: float | None = None) -> None: ...
    @property
    def q(self) -> NDArray[np.float64]: ...
    @property
    def qdot(self) -> NDArray[np.float64]: ...
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def steps(self) -> int: ...
    @property
    def n(self) -> int: ...
    @property
    def method(self) -> str: ...

# --- vehicle: segments, joints, point masses (src/bind/vehicle.rs) ---------------------
class _SegmentLike(Protocol):
    @property
    def length(self) -> float: ...
    @property
    def ei(self) -> float: ...
    @property
    def mass_per_length(self) -> float: ...

class _JointLike(Protocol):
    @property
    def kr(self) -> float: ...
    @property
    def ks(self) -> float: ...
    @property
    def cr(self) -> float: ...
    @property
    def cs(self) -> float: ...

class _PointMassLike(Protocol):
    @property
    def x(self) -> float: ...
    @property
    def mass(self) -> float: ...
    @property
    def inertia(self) -> float: ...

VEHICLE_MIN_PIECE: float
MAX_MODAL_FREQUENCY: float

@final
class VehicleStructure:
    def __new__(
        cls,
        segments: Sequence[_SegmentLike],
        joints: Sequence[_JointLike],
        point_masses: Sequence[_PointMassLike],
    ) -> VehicleStructure: ...
    @staticmethod
    def jointed_beam(l1: float, kr: float, ks: float) -> VehicleStructure: ...
    @property
    def length(self) -> float: ...
    @property
    def mass(self) -> float: ...
    @property
    def ei_ref(self) -> float: ...
    @property
    def m_ref(self) -> float: ...
    @property
    def time_scale(self) -> float: ...
    @property
    def force_scale(self) -> float: ...
    @property
    def stations(self) -> NDArray[np.float64]: ...
    @property
    def joints(self) -> NDArray[np.float64]: ...
    def axial_load(self, x: list[float]) -> NDArray[np.float64]: ...
    def roots(self, n: int) -> NDArray[np.float64]: ...
    def count_below(self, lam: float) -> int: ...
    def root_function(self, lam: float) -> float: ...
    def modes(self, n: int) -> ModeSet: ...
    def ritz(self, n_modes: int) -> RitzModel: ...
    @staticmethod
    def default_p0_max() -> float: ...

@final
class ModalModel:
    @property
    def k(self) -> NDArray[np.float64]: ...
    @property
    def c(self) -> NDArray[np.float64]: ...
    @property
    def b(self) -> NDArray[np.float64]: ...
    @property
    def slope(self) -> NDArray[np.float64]: ...
    @property
    def deflection(self) -> NDArray[np.float64]: ...

def modal_critical_thrust(
    omega: list[float],
    c: list[float],
    g: list[float],
    f: list[float],
    n_monitor: int,
    damped: bool,
    p0_max: float,
    rel_tol: float = 1e-6,
) -> CriticalThrust: ...

# --- pitch loop (src/bind/closed_loop.rs) ----------------------------------------------
_ElasticArgs = tuple[
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
    NDArray[np.float64],
]

@final
class ChannelChain:
    """The structural filters of one channel: roll-off, fixed notches, then the loop's notch."""

    def __new__(
        cls,
        *,
        rolloff_hz: float | None = None,
        rolloff_damping: float = ...,
        notches: Sequence[tuple[float, float]] = ...,
        notch: bool = True,
    ) -> ChannelChain: ...
    @property
    def rolloff_hz(self) -> float | None: ...
    @property
    def rolloff_damping(self) -> float: ...
    @property
    def notches(self) -> list[tuple[float, float]]: ...
    @property
    def notch(self) -> bool: ...

@final
class LoopConfig:
    """The loop configuration (SI), validated by the core on construction."""

    def __new__(
        cls,
        *,
        fs: float,
        a: list[float],
        b: list[float],
        tau: float | None,
        rate_limit: float,
        deflection_limit: float,
        kp: float,
        kd: float,
        ki: float,
        force_per_rad: float,
        rolloff_hz: float | None,
        actuator_frequency: float | None = None,
        actuator_damping: float | None = None,
        rolloff_damping: float = ...,
        delay_samples: int = ...,
        divergence_bound: float = ...,
        rate_substeps: int = ...,
        notch: str | None = None,
        notch_f0: float | None = None,
        notch_bandwidth: float = ...,
        forgetting: float = ...,
        f_min: float | None = None,
        f_max: float | None = None,
        estimator_highpass_hz: float | None = ...,
        observer_hz: float = ...,
        hold_level: float = ...,
        notch_sections: Sequence[float] | None = None,
        min_separation: float | None = None,
        attitude_chain: ChannelChain | None = None,
        rate_chain: ChannelChain | None = None,
    ) -> LoopConfig: ...
    @property
    def fs(self) -> float: ...
    @property
    def a(self) -> list[float]: ...
    @property
    def b(self) -> list[float]: ...
    @property
    def tau(self) -> float | None: ...
    @property
    def actuator_frequency(self) -> float | None: ...
    @property
    def actuator_damping(self) -> float | None: ...
    @property
    def rate_limit(self) -> float: ...
    @property
    def deflection_limit(self) -> float: ...
    @property
    def kp(self) -> float: ...
    @property
    def kd(self) -> float: ...
    @property
    def ki(self) -> float: ...
    @property
    def force_per_rad(self) -> float: ...
    @property
    def rolloff_hz(self) -> float | None: ...
    @property
    def rolloff_damping(self) -> float: ...
    @property
    def delay_samples(self) -> int: ...
    @property
    def divergence_bound(self) -> float: ...
    @property
    def rate_substeps(self) -> int: ...
    @property
    def notch(self) -> str | None: ...
    @property
    def notch_f0(self) -> float | None: ...
    @property
    def notch_bandwidth(self) -> float: ...
    @property
    def forgetting(self) -> float: ...
    @property
    def f_min(self) -> float | None: ...
    @property
    def f_max(self) -> float | None: ...
    @property
    def estimator_highpass_hz(self) -> float | None: ...
    @property
    def observer_hz(self) -> float: ...
    @property
    def hold_level(self) -> float: ...
    @property
    def notch_sections(self) -> list[float] | None: ...
    @property
    def min_separation(self) -> float | None: ...
    @property
    def attitude_chain(self) -> ChannelChain | None: ...
    @property
    def rate_chain(self) -> ChannelChain | None: ...

@final
class LoopDefaults:
    fs: float
    bandwidth: float
    bandwidth_damping: float
    ki: float
    tau: float
    actuator_damping: float
    rate_limit: float
    deflection_limit: float
    rolloff_hz: float
    rolloff_damping: float
    delay_samples: int
    notch_bandwidth: float
    forgetting: float
    notch_start_factor: float
    estimator_highpass_hz: float
    estimator_band_low: float
    estimator_band_high: float
    observer_hz: float
    hold_level: float
    force_per_rad: float
    damping: float
    divergence_bound: float
    rate_substeps: int
    n_modes: int
    reference: float
    t_end: float
    max_samples: int
    max_batch: int

def loop_defaults() -> LoopDefaults: ...

@final
class VehicleLoopDefaults:
    fs: float
    bandwidth: float
    rolloff_hz: float
    notch_bandwidth: float
    estimator_band_low: float
    estimator_band_high: float
    estimator_highpass_hz: float

def loop_vehicle_defaults(first_mode_hz: float) -> VehicleLoopDefaults: ...
def loop_default_forgetting(band_low_hz: float, fs_hz: float) -> float: ...

@final
class Airframe:
    """A continuous single-input airframe: ``ẋ = A x + B δ``, sensed attitude and rate rows."""

    def __new__(
        cls,
        a: NDArray[np.float64],
        b: list[float],
        c_attitude: list[float],
        c_rate: list[float],
        *,
        c_theta: list[float] | None = None,
        c_slope: list[float] | None = None,
        c_deflection: list[float] | None = None,
        modes: list[tuple[float, float]] | None = None,
    ) -> Airframe: ...
    @staticmethod
    def paper(
        a: list[float], b: list[float], force_per_rad: float, elastic: _ElasticArgs | None = None
    ) -> Airframe: ...
    @property
    def n_states(self) -> int: ...
    @property
    def a(self) -> NDArray[np.float64]: ...
    @property
    def b(self) -> NDArray[np.float64]: ...
    @property
    def c_attitude(self) -> NDArray[np.float64]: ...
    @property
    def c_rate(self) -> NDArray[np.float64]: ...
    @property
    def c_theta(self) -> NDArray[np.float64]: ...
    @property
    def c_slope(self) -> NDArray[np.float64]: ...
    @property
    def c_deflection(self) -> NDArray[np.float64]: ...
    @property
    def modes(self) -> list[tuple[float, float]]: ...
    @property
    def layout(self) -> str: ...

@final
class MarginCriteria:
    def __new__(
        cls,
        *,
        rigid_gain_db: float = ...,
        rigid_phase_deg: float = ...,
        bending_gain_db: float = ...,
        bending_phase_deg: float = ...,
        rigid_band_fraction: float = ...,
    ) -> MarginCriteria: ...
    @property
    def rigid_gain_db(self) -> float: ...
    @property
    def rigid_phase_deg(self) -> float: ...
    @property
    def bending_gain_db(self) -> float: ...
    @property
    def bending_phase_deg(self) -> float: ...
    @property
    def rigid_band_fraction(self) -> float: ...

@final
class LoopRun:
    @property
    def time(self) -> NDArray[np.float64]: ...
    @property
    def delta(self) -> NDArray[np.float64]: ...
    @property
    def delta_cmd(self) -> NDArray[np.float64]: ...
    @property
    def theta(self) -> NDArray[np.float64]: ...
    @property
    def theta_b(self) -> NDArray[np.float64]: ...
    @property
    def theta_t(self) -> NDArray[np.float64]: ...
    @property
    def rate_t(self) -> NDArray[np.float64]: ...
    @property
    def deflection(self) -> NDArray[np.float64]: ...
    @property
    def notch_frequency(self) -> NDArray[np.float64]: ...
    @property
    def notch_frequencies(self) -> NDArray[np.float64]: ...
    @property
    def residual(self) -> NDArray[np.float64]: ...
    @property
    def diverged_at(self) -> float | None: ...

@final
class LoopEigen:
    @property
    def z(self) -> NDArray[np.complex128]: ...
    @property
    def growth(self) -> NDArray[np.float64]: ...
    @property
    def frequency(self) -> NDArray[np.float64]: ...
    @property
    def matrix(self) -> NDArray[np.float64]: ...

@final
class OpenLoop:
    @property
    def a(self) -> NDArray[np.float64]: ...
    @property
    def b(self) -> NDArray[np.float64]: ...
    @property
    def c(self) -> NDArray[np.float64]: ...
    @property
    def d(self) -> NDArray[np.float64]: ...
    @property
    def dt(self) -> float: ...
    @property
    def plant_states(self) -> int: ...

@final
class MarginTable:
    @property
    def stable(self) -> NDArray[np.bool_]: ...
    @property
    def spectral_radius(self) -> NDArray[np.float64]: ...
    @property
    def gain_margin_db(self) -> NDArray[np.float64]: ...
    @property
    def gain_margin_hz(self) -> NDArray[np.float64]: ...
    @property
    def lower_gain_margin_db(self) -> NDArray[np.float64]: ...
    @property
    def lower_gain_margin_hz(self) -> NDArray[np.float64]: ...
    @property
    def phase_margin_deg(self) -> NDArray[np.float64]: ...
    @property
    def crossover_hz(self) -> NDArray[np.float64]: ...
    @property
    def delay_margin_s(self) -> NDArray[np.float64]: ...
    @property
    def rigid_band_hz(self) -> NDArray[np.float64]: ...
    @property
    def rigid_meets_criteria(self) -> NDArray[np.bool_]: ...
    @property
    def mode_frequency_hz(self) -> NDArray[np.float64]: ...
    @property
    def mode_alias_hz(self) -> NDArray[np.float64]: ...
    @property
    def peak_frequency_hz(self) -> NDArray[np.float64]: ...
    @property
    def peak_gain_db(self) -> NDArray[np.float64]: ...
    @property
    def peak_phase_deg(self) -> NDArray[np.float64]: ...
    @property
    def mode_gain_margin_db(self) -> NDArray[np.float64]: ...
    @property
    def mode_phase_margin_deg(self) -> NDArray[np.float64]: ...
    @property
    def phase_stabilised(self) -> NDArray[np.bool_]: ...
    @property
    def mode_margin(self) -> NDArray[np.float64]: ...
    @property
    def mode_meets_criterion(self) -> NDArray[np.bool_]: ...

def loop_sample_count(t_end: float, fs: float) -> int: ...
def loop_simulate(
    config: LoopConfig,
    airframe: Airframe,
    t_end: float,
    reference: NDArray[np.float64] | None = None,
    initial: NDArray[np.float64] | None = None,
) -> LoopRun: ...
def loop_analyse(
    config: LoopConfig, airframe: Airframe, notch_frequency: float | None = None
) -> LoopEigen: ...
def loop_open_loop(
    config: LoopConfig, airframe: Airframe, notch_frequency: float | None = None
) -> OpenLoop: ...
def loop_frequency_response(
    config: LoopConfig,
    airframe: Airframe,
    notch_frequency: float | None,
    frequencies: NDArray[np.float64],
) -> NDArray[np.complex128]: ...
def loop_margins(
    config: LoopConfig,
    airframes: list[Airframe],
    notch_frequency: list[float | None],
    criteria: MarginCriteria,
) -> MarginTable: ...
def loop_margins_sweep(
    config: LoopConfig,
    ritz: RitzModel,
    damping: list[float],
    x_imu: float,
    x_force: float,
    p0s: list[float],
    notch_frequency: float | None,
    dominant: bool,
    min_frequency: float,
    criteria: MarginCriteria,
) -> tuple[MarginTable, NDArray[np.float64]]: ...

@final
class StopFlag:
    def __new__(cls) -> StopFlag: ...
    def set(self) -> None: ...
    @property
    def is_set(self) -> bool: ...

@final
class DispersionBatch:
    @property
    def stable(self) -> NDArray[np.bool_]: ...
    @property
    def growth_rate(self) -> NDArray[np.float64]: ...
    @property
    def growth_frequency(self) -> NDArray[np.float64]: ...
    @property
    def notch_frequency(self) -> NDArray[np.float64]: ...
    @property
    def diverged(self) -> NDArray[np.bool_]: ...
    @property
    def gain_margin_db(self) -> NDArray[np.float64]: ...
    @property
    def phase_margin_deg(self) -> NDArray[np.float64]: ...
    @property
    def delay_margin_s(self) -> NDArray[np.float64]: ...
    @property
    def bending_frequency(self) -> NDArray[np.float64]: ...
    @property
    def structural_growth(self) -> NDArray[np.float64]: ...
    @property
    def failed(self) -> NDArray[np.bool_]: ...
    @property
    def reason_code(self) -> NDArray[np.uint32]: ...
    @property
    def reasons(self) -> list[str]: ...

def dispersions_batch(
    config: LoopConfig,
    vehicle: VehicleStructure,
    n_modes: int,
    damping: list[float],
    x_imu: float,
    x_force: float,
    columns: list[list[tuple[str, int, str]]],
    factors: NDArray[np.float64],
    p0s: list[float],
    notches: list[str],
    nominal_frequency: list[float],
    t_end: float,
    criteria: MarginCriteria,
    stop: StopFlag | None = None,
) -> DispersionBatch: ...
def loop_margins_given(
    config: LoopConfig,
    elastic: list[_ElasticArgs],
    notch_frequency: float | None,
    dominant: bool,
    min_frequency: float,
    criteria: MarginCriteria,
) -> tuple[MarginTable, NDArray[np.float64]]: ...
def loop_notch_target(config: LoopConfig, airframe: Airframe, min_frequency: float) -> float: ...
def loop_continuous_plant(
    config: LoopConfig, airframe: Airframe
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], int]: ...
def rigid_from_flight(
    *,
    mass_per_length: float,
    length: float,
    speed: float,
    dynamic_pressure: float,
    reference_area: float,
    cn_alpha: float,
    cp_ahead_of_cg: float,
    pitch_damping: float,
    control_force_per_rad: float,
    control_arm: float,
) -> tuple[list[float], list[float]]: ...
def flight_condition_defaults() -> list[tuple[str, float]]: ...
def pd_gains(
    a: list[float], b: list[float], bandwidth: float, bandwidth_damping: float
) -> tuple[float, float]: ...
def rigid_state_space(a: list[float], b: list[float]) -> tuple[list[list[float]], list[float]]: ...
def lowpass_coefficients(
    fc: float, zeta: float, fs: float, highpass: bool = False
) -> tuple[list[float], list[float]]: ...

# --- flight: the flight plant of a flexible launcher (docs/theory.md §9) -------------

class _EngineLike(Protocol):
    @property
    def x_gimbal(self) -> float: ...
    @property
    def mass(self) -> float: ...
    @property
    def cg_offset(self) -> float: ...
    @property
    def inertia(self) -> float: ...

class _TransverseForceLike(Protocol):
    @property
    def x(self) -> float: ...
    @property
    def force_per_rad(self) -> float: ...

class _ActuatorLike(Protocol):
    @property
    def kind(self) -> str: ...
    @property
    def tau(self) -> float: ...
    @property
    def omega(self) -> float: ...
    @property
    def zeta(self) -> float: ...

class _SloshLike(Protocol):
    @property
    def x_hinge(self) -> float: ...
    @property
    def mass(self) -> float: ...
    @property
    def length(self) -> float: ...
    @property
    def damping(self) -> float: ...

class _AeroLike(Protocol):
    @property
    def dynamic_pressure(self) -> float: ...
    @property
    def speed(self) -> float: ...
    @property
    def reference_area(self) -> float: ...
    @property
    def cn_alpha(self) -> float: ...
    @property
    def x_cp(self) -> float: ...
    @property
    def axial_coefficient(self) -> float: ...

class _SensorLike(Protocol):
    @property
    def kind(self) -> str: ...
    @property
    def x(self) -> float: ...
    @property
    def weight(self) -> float: ...

def check_engine(engine_: _EngineLike) -> None: ...
def check_slosh(slosh_: _SloshLike) -> None: ...
def check_aero(aero_: _AeroLike) -> None: ...
def check_sensor(sensor_: _SensorLike) -> None: ...

@final
class FlightPlant:
    @property
    def a(self) -> NDArray[np.float64]: ...
    @property
    def b(self) -> NDArray[np.float64]: ...
    @property
    def c(self) -> NDArray[np.float64]: ...
    @property
    def d(self) -> NDArray[np.float64]: ...
    @property
    def states(self) -> list[str]: ...
    @property
    def outputs(self) -> list[str]: ...
    @property
    def input(self) -> str: ...
    @property
    def axial_acceleration(self) -> float: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def x_cg(self) -> float: ...
    @property
    def inertia(self) -> float: ...
    @property
    def structure_mass(self) -> float: ...
    @property
    def counts(self) -> tuple[int, int, int]: ...

def flight_plant(
    structure: VehicleStructure,
    ritz: RitzModel | None,
    thrust: float,
    engine_: _EngineLike | None,
    transverse_force: _TransverseForceLike | None,
    actuator_: _ActuatorLike,
    slosh_: Sequence[_SloshLike],
    aero_: _AeroLike | None,
    sensors: Sequence[_SensorLike],
    damping: Sequence[float],
) -> FlightPlant: ...
def flight_airframe(
    structure: VehicleStructure,
    ritz: RitzModel | None,
    thrust: float,
    engine_: _EngineLike | None,
    transverse_force: _TransverseForceLike | None,
    slosh_: Sequence[_SloshLike],
    aero_: _AeroLike | None,
    sensors: Sequence[_SensorLike],
    damping: Sequence[float],
) -> Airframe: ...
def flight_rigid_pitch(
    structure: VehicleStructure,
    thrust: float,
    engine_: _EngineLike | None,
    transverse_force: _TransverseForceLike | None,
    slosh_: Sequence[_SloshLike],
    aero_: _AeroLike | None,
    sensors: Sequence[_SensorLike],
) -> tuple[list[float], list[float]]: ...
def nulling_weights(slopes: Sequence[float]) -> NDArray[np.float64]: ...
def flight_sensor_station(structure: VehicleStructure, x_imu: float | None) -> float: ...
def flight_slosh_frequencies(
    structure: VehicleStructure, thrust: float, slosh_: Sequence[_SloshLike], aero_: _AeroLike | None
) -> list[float]: ...
def flight_mode_boundary(slosh_hz: Sequence[float], first_mode_hz: float) -> float: ...

# --- direction control and pulsating thrust (src/bind/pulsating.rs) ----------------------
MAX_GAIN: float
FLOQUET_DEFAULT_TOL: float
FLOQUET_MIN_TOL: float
FLOQUET_MAX_TOL: float
FLOQUET_FIRST_STEPS: int
FLOQUET_MAX_STEPS: int
FLOQUET_MAX_FREQUENCY: float
STABLE_LN_RHO: float

@final
class ThrustModel:
    """A Ritz model given by its matrices (non-dimensional), under direction control if given."""

    def __new__(
        cls,
        mass: NDArray[np.float64],
        k0: NDArray[np.float64],
        g: NDArray[np.float64],
        f: NDArray[np.float64],
        omega: list[float],
        damping_matrix: NDArray[np.float64] | None = None,
        discrete_damping: bool = False,
        control: tuple[float, list[float], list[float]] | None = None,
    ) -> ThrustModel: ...
    @property
    def n(self) -> int: ...
    @property
    def follower(self) -> NDArray[np.float64]: ...
    def critical_thrust(
        self,
        n_monitor: int,
        damping: list[float] | None,
        p0_max: float,
        rel_tol: float,
        force_scale: float,
        omega1: float,
    ) -> CriticalThrust: ...
    def critical_map(
        self,
        tip: list[float],
        gains: list[float],
        slopes: NDArray[np.float64],
        n_monitor: int,
        damping: list[float] | None,
        p0_max: float,
        rel_tol: float,
        force_scale: float,
        omega1: float,
    ) -> tuple[
        NDArray[np.float64],
        NDArray[np.int8],
        NDArray[np.int64],
        NDArray[np.int64],
        NDArray[np.float64],
        list[str],
    ]: ...
    def system_matrices(
        self, thrust: float
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]: ...
    def static_eigenvalues(self, thrust: float) -> NDArray[np.complex128]: ...
    def static_mu(self, thrust: float) -> NDArray[np.complex128]: ...
    def floquet(
        self, thrust: float, amplitude: float, frequency: float, tol: float = ...
    ) -> tuple[NDArray[np.complex128], float, int, float]: ...
    def floquet_many(
        self,
        thrust: float,
        amplitudes: NDArray[np.float64],
        frequencies: NDArray[np.float64],
        tol: float = ...,
    ) -> tuple[
        NDArray[np.complex128],
        NDArray[np.float64],
        NDArray[np.int64],
        NDArray[np.float64],
        list[str],
    ]: ...
    def response(
        self,
        thrust: float,
        amplitude: float,
        frequency: float,
        q0: list[float],
        qdot0: list[float],
        t0: float,
        dt: float,
        n_steps: int,
        stride: int,
        method: str,
        divergence_bound: float,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], float | None]: ...
