//! The evaluation path, one way through:
//!
//! ```text
//! compile(&truck, &mission) ─> Compiled            once per (truck, mission): driver trace, loads
//!   .prepare(&fitment) ──────> PreparedFitment     once per fitment: per axle RRC table,
//!                                                  stiffnesses, wear model
//!   .evaluate() ─────────────> Report              the drive loop, the constraints, the cost
//! ```
//!
//! Inputs arrive validated ([`crate::Truck`], [`crate::Mission`], [`crate::Fitment`]) and in
//! memory: nothing here reads a file or validates again. The drive loop and the constraints
//! both read the [`PreparedFitment`]; neither recomputes anything in it.

mod assemble;
pub mod axle_pass;
mod calibrate;
mod check;
mod compile;
pub mod feasibility;
mod prepare;
mod report;
pub mod ride_params;
mod rrc_memo;

pub use calibrate::{Axle, WearCalibration};
pub use check::AxleRrcCheck;
pub use compile::{Compiled, compile};
pub use feasibility::{finite_report, top_speed_mps};
pub use prepare::{DEFAULT_CURB_TYRE_MASS_KG, PreparedAxle, PreparedFitment, RearGroupAxle};
