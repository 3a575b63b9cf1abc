//! A general launch vehicle: uniform segments nose to tail, joints (rotational and shear springs,
//! optional dashpots) between them, and point masses with rotary inertia — its exact modes, Ritz
//! matrices under the real axial load, critical thrust and SI modal model for the pitch loop.
//!
//! | physics | module |
//! |---|---|
//! | SI description, validation, non-dimensional chain | [`layout`] |
//! | exact dynamic stiffness, Wittrick–Williams count | [`dynamic_stiffness`] |
//! | short pieces: power-series basis, rigid-plus-relative DOFs | [`short_piece`] |
//! | natural frequencies (roots by count and Brent) | [`roots`] |
//! | mass-normalised modes | [`modes`] |
//! | Gauss–Legendre quadrature over a piece, the basis by angle addition | `quadrature` |
//! | Ritz matrices M, K0, G, F and the joint dashpots | [`ritz`] |
//! | the SI modal model and the critical thrust | [`si`] |

pub mod dynamic_stiffness;
pub mod layout;
pub mod modes;
pub(crate) mod quadrature;
pub mod ritz;
pub mod roots;
pub mod short_piece;
pub mod si;

pub use layout::{FieldError, Joint, PointMass, Segment, Vehicle};
pub use modes::VehicleModes;
pub use ritz::VehicleRitz;
pub use si::{CriticalThrust, ModalMatrices};
