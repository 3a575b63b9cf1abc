//! The pitch loop of the flexible vehicle (paper §3, §4.3; docs/theory.md §6), simulated at a fixed
//! control rate and analysed as a sampled linear system.
//!
//! ```text
//! θref ─►(−)─► PID ─► clamp ─► [delay] ─► actuator (τ, rate, deflection limits) ─► δp
//!          ▲                                                                          │
//!          │                                        ┌─ rigid pitch (Eq. 18) ─► θ ─────┤
//!       notch ◄─ roll-off ◄─ IMU: θT = θ − θb, θ̇T ◄──┤                                 │
//!          ▲                   (Eq. 16–17)          └─ elastic modes, F0 = k·δp ─► θb ◄┘
//!          │
//!     FRLS (α) ◄── θT − θ̂ (onboard rigid model driven by the same command, §3.3)
//! ```
//! Each channel (θT, θ̇T) runs its own [`ChannelChain`] — roll-off, fixed notches, then the
//! loop's notch or adaptive cascade ([`NotchMode`]) — or, without [`LoopConfig::channels`], the
//! shared roll-off and notch drawn above (docs/theory.md §6.8).
//!
//! * [`Airframe`] — any continuous single-input plant from the effector angle to the blended
//!   sensed attitude and rate; [`Airframe::paper`] is the paper's (rigid pitch of Eq. 18 and the
//!   [`ElasticModel`], the modal matrices in SI units however they were computed).
//! * [`ClosedLoop`] — the loop stepped one control sample at a time (exact zero-order-hold
//!   discretisation of the continuous plant between samples, see [`plant`]); [`simulate`] runs it.
//! * [`analyse`] — the discrete closed-loop matrix with sampling, actuator, filters and notch, and
//!   its eigenvalues as growth rates and frequencies.
//! * [`open_loop`] — the same loop broken at the actuator command, its frequency response, and
//!   [`margins`]: rigid gain, phase and delay margins and the margins of every bending mode;
//!   [`margins_sweep_until`] builds the operating points of a thrust sweep in the core, in parallel.
//! * [`dispersions_batch`] — a chunk of Monte Carlo samples in one call: each sample's vehicle and
//!   loop from its factors, then analysis, margins and the adaptive run at every thrust.

mod config;
mod defaults;
mod dispersions;
mod elastic;
mod linear;
mod margins;
mod open_loop;
pub mod plant;
mod sim;
mod sweep;

pub use crate::notch::AdaptiveNotchConfig;
pub use config::{
    check_rolloff_damping, ChannelChain, LoopConfig, NotchMode, MAX_ADAPTIVE_SECTIONS,
    MAX_FIXED_NOTCHES,
};
pub use defaults::{
    default_forgetting, vehicle_defaults, LoopDefaults, VehicleDefaults, DEFAULT_LOOP,
    FS_PER_FIRST_MODE, MAX_BATCH, MAX_SAMPLES,
};
pub use dispersions::{
    dispersions_batch, Dispersed, DispersionBatch, DispersionCase, LoopSettings, NotchOption,
    NotchSetting,
};
pub use elastic::ElasticModel;
pub use linear::{analyse, LinearAnalysis};
pub use margins::{
    elastic_modes, frequency_response, margins, margins_and_eigenvalues, margins_batch,
    margins_batch_until, modes_of_poles, structural_modes, structural_poles, LoopMargins,
    MarginCriteria, ModeMargin, RigidMarginSearch, RigidMargins, DEFAULT_CRITERIA,
};
pub use open_loop::{open_loop, open_loop_transfer, FrequencyResponse, LoopTransfer, OpenLoop};
pub use plant::{Airframe, Layout};
pub use sim::{
    run, run_until, sample_count, simulate, simulate_until, ClosedLoop, LoopResponse, Sample,
};
pub use sweep::{
    margins_sweep_given_until, margins_sweep_until, notch_target, ElasticSource, NotchCentre,
    SweepPoint, VehicleSource,
};
