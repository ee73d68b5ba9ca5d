//! Road profiles over distance, as read from CSV or VECTO `.vdri` files.

use serde::{Deserialize, Serialize};

/// A road profile sampled at increasing distances (the raw input; the driver model resamples it).
///
/// All vectors have the same length. Row `i` holds the conditions from `distance_m[i]` on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
pub struct RoadProfile {
    /// A name for reports (file stem or embedded name).
    pub name: String,
    /// Distance from the start \[m\], strictly increasing.
    pub distance_m: Vec<f64>,
    /// Target speed / speed limit [km/h], >= 0 (0 only where the vehicle stops).
    pub target_speed_kmh: Vec<f64>,
    /// Road grade [%] (rise over run × 100), positive uphill.
    pub grade_pct: Vec<f64>,
    /// Stop duration at this point \[s\], >= 0 (VECTO `<stop>`).
    pub stop_s: Vec<f64>,
    /// Road curvature [1/m] (1 / radius, sign ignored), 0 when the source has none.
    pub curvature_per_m: Vec<f64>,
}
