//! # tyreopt — which tyre should this truck run, and what would the best tyre be?
//!
//! The TyreOpt cost-of-operation model for heavy trucks (Chalmers/Volvo GTT thesis 2013:67),
//! restated in `MODEL.md`: fuel (quasi-static backward drive-cycle simulation) plus tyre wear,
//! subject to startability, handling and ride comfort.
//!
//! One spine: [`evaluate`] (or [`compile`] once per truck × mission, then
//! [`Compiled::evaluate`] per fitment), one output schema: [`Report`].
//!
//! ```
//! use tyreopt::{Fitment, Scenario, compile};
//! # fn main() -> tyreopt::Result<()> {
//! let s = Scenario::default_scenario()?; // 18 t rigid, Tyre 1, VECTO LongHaul, 11 t liquid load
//! let r = tyreopt::evaluate(&s)?;
//! assert!(r.fuel.l_per_100km > 15.0 && r.fuel.l_per_100km < 35.0);
//! // the energy balance closes: engine work = demands + losses
//! let e = &r.energy_kwh;
//! assert!((e.engine_positive - e.demand_sum()).abs() < 1e-6 * e.engine_positive);
//! // compile once, evaluate many fitments on the same speed trace
//! let c = compile(&s.truck, &s.mission, &s.fitment.rear, &s.options)?;
//! for t in tyreopt::scenario::default_tyres()? {
//!     let r = c.evaluate(&Fitment::same(t))?;
//!     assert!(r.feasible && r.cost.total_per_100km > r.cost.fuel_per_100km);
//! }
//! # Ok(())
//! # }
//! ```

// Doc comments state units in brackets, `[kg]`, `[m/s]`, `[N/rad]`: units, not intra-doc links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod constraints;
pub mod cost;
pub mod error;
pub mod formats;
pub mod mission;
pub mod study;
pub mod surrogate;
pub mod truck;
pub mod tyre;
pub mod units;

pub mod drive;
pub mod model;
pub mod report;
pub mod scenario;

pub use error::{Error, Result};
pub use mission::{Mission, MissionSpec};
pub use model::{Compiled, PreparedFitment, compile};
pub use report::Report;
pub use scenario::{Inputs, Options, Scenario, evaluate};
pub use truck::{Truck, TruckSpec};
pub use tyre::{Fitment, FitmentSpec, Tyre, TyreSpec};
