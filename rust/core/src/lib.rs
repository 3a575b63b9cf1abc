//! # flexlv-core
//!
//! The numeric core of flexlv, a pure Rust crate (no pyo3). It carries out the study of
//! Kavianipour & Khoshnood, *Reduction of the actuator oscillations in a free–free jointed bipartite
//! beam model under a follower force* (the paper), corrected as derived in the project's docs/theory.md §7:
//!
//! | stage | module | paper |
//! |---|---|---|
//! | the vehicle (segments, joints, point masses); the paper's beam a preset | [`vehicle`] | Eq. 6 |
//! | exact modes, Ritz matrices M, K0, G, F | [`vehicle`] | Eq. 10–15 (sign of Eq. 15 corrected) |
//! | frequencies vs follower force, critical force | [`stability`] | §4.1, Eq. 23 |
//! | Newmark-β and RK4 integration | [`integrate`] | §4.2 |
//! | lattice notch with FRLS tracking (`no_std`) | [`notch`] | Eq. 19–22 |
//! | pitch channel and the coupled loop | [`pitch`], [`closed_loop`] | Eq. 16–18, §4.3 |
//! | the flight plant: engine, slosh, aerodynamics, sensors | [`flight`] | theory §9 |
//! | direction-controlled and pulsating thrust, Floquet | [`pulsating`] | theory §10–11 |
//!
//! Without the default `std` feature only [`notch`] (and [`error`]) build, under `#![no_std]`.
#![cfg_attr(not(feature = "std"), no_std)]

pub mod error;
pub mod notch;

#[cfg(feature = "std")]
pub mod closed_loop;
#[cfg(feature = "std")]
pub mod flight;
#[cfg(feature = "std")]
pub mod integrate;
#[cfg(feature = "std")]
mod matvec;
#[cfg(feature = "std")]
pub mod parallel;
#[cfg(feature = "std")]
pub mod pitch;
#[cfg(feature = "std")]
pub mod pulsating;
#[cfg(feature = "std")]
pub mod stability;
#[cfg(feature = "std")]
pub mod vehicle;

// The unit tests build the vehicles of the integration tests and the benches from the same file,
// which names the crate as its users do.
#[cfg(all(test, feature = "std"))]
extern crate self as flexlv_core;
#[cfg(all(test, feature = "std"))]
#[path = "../tests/common/paper.rs"]
pub(crate) mod test_vehicles;

pub use error::{Compact, CoreError, CoreResult};

/// Re-exported so that users (and the binding) name the same matrix types.
#[cfg(feature = "std")]
pub use faer;
#[cfg(feature = "std")]
pub use nalgebra;
