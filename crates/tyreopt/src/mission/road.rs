//! Road profiles over distance, as read from CSV or VECTO `.vdri` files.

use crate::error::{Error, Result};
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

/// Named road condition classes of thesis Table 2 (Volvo GTA), Φ0 at Ω0 = 1 rad/m.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RoadClass {
    /// Good road, Φ0 = 1e-6 m³ (≈ ISO 8608 class A centre).
    Good,
    /// Normal road, Φ0 = 5e-6 m³ (≈ ISO B).
    Normal,
    /// Bad road, Φ0 = 10e-6 m³ (≈ ISO C).
    Bad,
    /// Very bad road, Φ0 = 100e-6 m³ (≈ ISO D).
    VeryBad,
}

impl RoadClass {
    /// Φ0 \[m³\] of the class (thesis Table 2).
    pub fn phi0_m3(self) -> f64 {
        match self {
            RoadClass::Good => 1e-6,
            RoadClass::Normal => 5e-6,
            RoadClass::Bad => 10e-6,
            RoadClass::VeryBad => 100e-6,
        }
    }
}

/// Φ0 \[m³\] (at Ω0 = 1 rad/m) of a mission's `roughness`: `good`, `normal`, `bad`, `very-bad`
/// (case-insensitive, `_` accepted for `-`, thesis Table 2) or a number Φ0 > 0 such as `5e-6`.
pub fn roughness_phi0_m3(s: &str) -> Result<f64> {
    let t = s.trim().to_ascii_lowercase().replace('_', "-");
    let class = match t.as_str() {
        "good" => Some(RoadClass::Good),
        "normal" => Some(RoadClass::Normal),
        "bad" => Some(RoadClass::Bad),
        "very-bad" | "verybad" => Some(RoadClass::VeryBad),
        _ => None,
    };
    if let Some(c) = class {
        return Ok(c.phi0_m3());
    }
    match t.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
        _ => Err(Error::invalid(
            "road.roughness",
            format!("expected good|normal|bad|very-bad or a number Φ0 [m³] > 0, got `{s}`"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parse_classes_and_numbers() {
        let phi = |s: &str| roughness_phi0_m3(s).unwrap();
        assert_eq!(phi("good"), 1e-6);
        assert_eq!(phi("Normal"), 5e-6);
        assert_eq!(phi("bad"), 10e-6);
        assert_eq!(phi("very-bad"), 100e-6);
        assert_eq!(phi("very_bad"), 100e-6);
        assert_eq!(phi("2.5e-5"), 2.5e-5);
        assert!(roughness_phi0_m3("rough").is_err());
        assert!(roughness_phi0_m3("-1e-6").is_err());
        assert!(roughness_phi0_m3("nan").is_err());
        let c: RoadClass = serde_json::from_str("\"very-bad\"").unwrap();
        assert_eq!(c, RoadClass::VeryBad);
    }
}
