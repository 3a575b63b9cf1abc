//! A general launch vehicle: uniform segments nose to tail, joints (rotational and shear springs,
//! optional dashpots) between them, and point masses with rotary inertia — its exact modes, Ritz
//! matrices under the real axial load, critical thrust and SI modal model for the pitch loop.
//!
//! It is the only structural model of the core: the paper's jointed beam is its preset
//! [`Vehicle::jointed_beam`] (the non-dimensional vehicle L = EI = m = 1 of two segments and one
//! joint, [`beam`]).
//!
//! | physics | module |
//! |---|---|
//! | SI description, validation, non-dimensional chain | [`layout`] |
//! | the paper's jointed beam, a preset | [`beam`] |
//! | the scaled basis of a uniform piece, member counts | `basis` |
//! | exact dynamic stiffness, Wittrick–Williams count | [`dynamic_stiffness`] |
//! | short pieces: power-series basis, rigid-plus-relative DOFs | [`short_piece`] |
//! | Timoshenko members: exact stiffness, transfer matrix, clamped count | [`timoshenko`] |
//! | natural frequencies (roots by count and Brent) | [`roots`] |
//! | mass-normalised modes | [`modes`] |
//! | Gauss–Legendre quadrature over a piece, the basis by angle addition | `quadrature` |
//! | Ritz matrices M, K0, G, F and the joint dashpots | [`ritz`] |
//! | the SI modal model and the critical thrust | [`si`] |

pub(crate) mod banded;
pub(crate) mod basis;
pub mod beam;
pub mod dynamic_stiffness;
pub mod layout;
pub mod modes;
pub(crate) mod quadrature;
pub mod ritz;
pub mod roots;
pub mod short_piece;
pub mod si;
pub mod timoshenko;

pub use dynamic_stiffness::{Factorisation, Workspace};
pub use layout::{FieldError, Joint, PointMass, Segment, Vehicle};
pub use modes::VehicleModes;
pub use ritz::VehicleRitz;
pub use si::{CriticalThrust, ModalMatrices};

use crate::error::{CoreError, CoreResult};

/// Most modes a Ritz model may hold.
pub const MAX_MODES: usize = 100;

/// Validates a mode count, `1 ≤ n ≤ MAX_MODES`.
pub fn check_count(n: usize) -> CoreResult<usize> {
    if (1..=MAX_MODES).contains(&n) {
        Ok(n)
    } else {
        Err(CoreError::InvalidParameter {
            name: "n_modes",
            allowed: "1 <= n_modes <= 100",
            value: n as f64,
        })
    }
}

/// Validates a non-dimensional position on the vehicle, `0 ≤ x̄ ≤ 1` from the nose.
pub fn check_position(name: &'static str, x: f64) -> CoreResult<f64> {
    crate::error::check_closed(
        name,
        x,
        0.0,
        1.0,
        "0 <= x <= 1 (from the nose, in units of the length)",
    )
}
