//! Studies (docs/MODEL.md §8): what users run on top of the [`crate::evaluate`] spine.
//!
//! - [`sweep`]: one parameter over a range, six responses (thesis Figures 15–22).
//! - [`select`]: rank a tyre catalogue (or every front × rear pair) for a mission.
//! - [`optimize`]: continuous tyre design inside the RRC validity region, subject to the three
//!   constraints (COBYLA, multi-start), and a cost–ride Pareto front.
//! - [`validate`]: thesis chapter 4 rerun with the defaults, and the docs/MODEL.md §9 trends.
//! - [`batch`]: many fitments on one compiled mission, in parallel (rayon), in input order.
//!
//! Every study compiles a (truck, mission) once per distinct mission and evaluates fitments on
//! it; results never depend on the number of threads (they are collected in input order and
//! ties are broken by input position).

pub mod batch;
pub mod fleet;
pub mod optimize;
pub mod select;
pub mod sweep;
pub mod validate;
pub mod vecto;

use crate::report::Report;
use serde::{Deserialize, Serialize};

/// The six responses of the thesis's validation figures (top row: fuel, front wear, total cost;
/// bottom row: startability, handling, ride comfort), taken from a [`Report`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Responses {
    /// Fuel consumption [L/100 km] (`fuel.l_per_100km`).
    pub fuel_l_per_100km: f64,
    /// Front tyre wear [mm/100 km] (`wear.front_mm_per_100km`).
    pub front_wear_mm_per_100km: f64,
    /// Total cost of operation [currency/100 km] (`cost.total_per_100km`).
    pub total_cost_per_100km: f64,
    /// Steepest start grade [%] (`constraints.startability.max_grade_pct`).
    pub startability_pct: f64,
    /// Understeer gradient [deg/g] (`constraints.handling.k_us_deg_per_g`).
    pub handling_deg_per_g: f64,
    /// ISO 2631 Wk-weighted seat r.m.s. acceleration [m/s²] (`constraints.ride.aw_rms_m_s2`).
    pub ride_m_s2: f64,
    /// All three constraints met (`feasible`).
    pub feasible: bool,
}

impl Responses {
    /// The six responses of a report.
    pub fn of(r: &Report) -> Self {
        Responses {
            fuel_l_per_100km: r.fuel.l_per_100km,
            front_wear_mm_per_100km: r.wear.front_mm_per_100km,
            total_cost_per_100km: r.cost.total_per_100km,
            startability_pct: r.constraints.startability.max_grade_pct,
            handling_deg_per_g: r.constraints.handling.k_us_deg_per_g,
            ride_m_s2: r.constraints.ride.aw_rms_m_s2,
            feasible: r.feasible,
        }
    }

    /// The six numeric responses in figure order (fuel, wear, cost, startability, handling, ride).
    pub fn values(&self) -> [f64; 6] {
        [
            self.fuel_l_per_100km,
            self.front_wear_mm_per_100km,
            self.total_cost_per_100km,
            self.startability_pct,
            self.handling_deg_per_g,
            self.ride_m_s2,
        ]
    }
}

/// Panel titles of the six responses, figure order.
pub const RESPONSE_TITLES: [&str; 6] = [
    "Fuel consumption",
    "Front tyre wear",
    "Total cost",
    "Startability",
    "Handling",
    "Ride comfort",
];

/// Axis labels (with units) of the six responses, figure order; `{cur}` is the currency.
pub fn response_labels(currency: &str) -> [String; 6] {
    [
        "fuel [L/100 km]".into(),
        "front wear [mm/100 km]".into(),
        format!("total cost [{currency}/100 km]"),
        "max start grade [%]".into(),
        "understeer gradient [deg/g]".into(),
        "Wk r.m.s. seat acc. [m/s²]".into(),
    ]
}

/// CSV column names of the six responses and feasibility, in [`Responses`] order.
pub const RESPONSE_COLUMNS: [&str; 7] = [
    "fuel_l_per_100km",
    "front_wear_mm_per_100km",
    "total_cost_per_100km",
    "startability_max_grade_pct",
    "handling_k_us_deg_per_g",
    "ride_aw_rms_m_s2",
    "feasible",
];
