//! Thrust beyond the constant follower: the direction-controlled follower and the pulsating
//! thrust with its Floquet stability (docs/theory.md §10–11).
//!
//! | physics | module |
//! |---|---|
//! | Ritz matrices given as arrays (any model, through [`crate::stability::RitzMatrices`]) | [`matrices`] |
//! | the gimbal steered by a sensor: F − g·F_s, critical force, the (g, x_s) map | [`control`] |
//! | monodromy matrix and Floquet multipliers of q̈ + Cq̇ + [K0 − T(t)(G − F)]q = 0 | [`floquet`] |
//! | time response under T(t) = T0 + T1·cos Ωt (Newmark-β, RK4) | [`response`] |
//!
//! Everything here is non-dimensional like the Ritz model it reads (L = EI_ref = m_ref = 1):
//! thrusts in units of EI_ref/L², frequencies in cycles per unit of t̄.

pub mod control;
pub mod floquet;
pub mod matrices;
pub mod response;

pub use control::{ControlledFollower, DirectionControl};
pub use floquet::{Floquet, FloquetOptions, PulsatingSystem};
pub use matrices::GivenMatrices;
pub use response::{PulsatingMethod, PulsatingResponse, ResponseSpec};
