//! The truck's rear axle group: the drive axle at `wheelbase_m` and any further rear axles
//! listed under `[[rear_axles]]` (a tag axle for a 6x2, a second drive axle for a 6x4;
//! docs/MULTI-AXLE.md §9).
//!
//! A rear group of several axles on one frame is statically indeterminate; tyreopt takes the
//! usual load-sharing assumption of an equalising suspension (a walking beam or a common air
//! circuit): the group's load is shared in a fixed ratio, **in proportion to the axles'
//! technically permitted loads**. That is how OEMs set up a load-sharing 6x2 (each axle reaches
//! its permitted load at the same time, e.g. 11.5 t drive + 7.5 t tag, the sum being the EU
//! tandem limit of 19 t, Dir. 96/53/EC Annex I) and, with equal permitted loads, the equal split
//! of a mechanical 6x4 bogie. A lifted axle carries nothing; the others share its part.
//!
//! With shares `s_i` (Σ s_i = 1) at positions `x_i` behind the front axle the group acts at its
//! load centre `x_R = Σ s_i·x_i`, so the rigid's statics keep their form with `x_R` for the
//! wheelbase (`N_R = m·g·x / x_R`, `N_i = s_i·N_R`); a 4x2 has `x_R = wheelbase_m`.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_range};

/// Most further rear axles a truck may list (a tridem rear group).
pub const MAX_REAR_AXLES: usize = 2;

/// Least spacing of two axles \[m\] accepted in `[[rear_axles]]`.
pub const MIN_AXLE_SPACING_M: f64 = 0.5;

/// One further rear axle as written in the truck's TOML (`[[rear_axles]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RearAxleSpec {
    /// Position behind the front axle \[m\] (behind the drive axle for a tag axle, ahead of it
    /// for a pusher axle).
    pub x_m: f64,
    /// Number of tyres: 2 (single) or 4 (twin).
    pub tyres: u32,
    /// Whether the engine drives this axle (a 6x4's second drive axle) or not (a tag axle,
    /// VECTO's `VehicleNonDriven`).
    pub driven: bool,
    /// Whether the axle can be lifted (startability then also reports the start with it lifted,
    /// the "traction help" that moves its load onto the drive axle). Only a non-driven axle can.
    #[serde(default)]
    pub liftable: bool,
    /// Whether the axle runs lifted through the whole mission (e.g. a light or empty run): it
    /// carries no load and its tyres neither roll nor wear. Only a liftable axle.
    #[serde(default)]
    pub lifted: bool,
    /// Technically permitted axle load \[kg\]; sets the axle's share of the group's load.
    pub permitted_kg: f64,
}

/// One axle of the rear group (the drive axle first), as the model uses it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RearAxle {
    /// Position behind the front axle \[m\].
    pub x_m: f64,
    /// Number of tyres.
    pub tyres: u32,
    /// Driven by the engine.
    pub driven: bool,
    /// Can be lifted.
    pub liftable: bool,
    /// Lifted (carries nothing, `share` 0).
    pub lifted: bool,
    /// Technically permitted load \[kg\].
    pub permitted_kg: f64,
    /// Share of the group's static load [-] (in proportion to the permitted loads).
    pub share: f64,
}

impl RearAxle {
    /// The report's position name: `drive` for the drive axle and any driven axle, `tag` for a
    /// non-driven rear axle.
    pub fn position(&self) -> &'static str {
        if self.driven { "drive" } else { "tag" }
    }
}

impl RearAxleSpec {
    /// Check the fields; `i` is the axle's index in `rear_axles` (for the error's key), `others`
    /// the positions of the axles already checked (the drive axle's first).
    pub fn validate(&self, i: usize, others: &[f64]) -> Result<()> {
        let f = |k: &str| format!("truck.rear_axles[{i}].{k}");
        if !(self.x_m.is_finite() && self.x_m > 0.0) {
            return Err(Error::invalid(
                f("x_m"),
                format!("must be > 0, got {}", self.x_m),
            ));
        }
        check_range(&f("x_m"), self.x_m, 0.0, 15.0)?;
        if let Some(o) = others
            .iter()
            .find(|o| (self.x_m - **o).abs() < MIN_AXLE_SPACING_M)
        {
            return Err(Error::invalid(
                f("x_m"),
                format!(
                    "must be at least {MIN_AXLE_SPACING_M} m from the axle at {o} m, got {}",
                    self.x_m
                ),
            ));
        }
        if !matches!(self.tyres, 2 | 4) {
            return Err(Error::invalid(
                f("tyres"),
                format!("must be 2 (single) or 4 (twin), got {}", self.tyres),
            ));
        }
        if self.liftable && self.driven {
            return Err(Error::invalid(
                f("liftable"),
                "only a non-driven axle can be liftable",
            ));
        }
        if self.lifted && !self.liftable {
            return Err(Error::invalid(
                f("lifted"),
                "only a liftable axle can run lifted (set liftable = true)",
            ));
        }
        check_range(&f("permitted_kg"), self.permitted_kg, 500.0, 20_000.0)
    }
}

/// Load shares [-] in proportion to the permitted loads `permitted_kg` \[kg\], 0 for a lifted
/// axle (`lifted[i]`); they add up to 1 when any axle is down.
pub fn load_shares(permitted_kg: &[f64], lifted: &[bool]) -> Vec<f64> {
    let down: f64 = permitted_kg
        .iter()
        .zip(lifted)
        .filter(|(_, l)| !**l)
        .map(|(p, _)| *p)
        .sum();
    permitted_kg
        .iter()
        .zip(lifted)
        .map(|(p, l)| if *l { 0.0 } else { p / down })
        .collect()
}

/// The group's load centre behind the front axle \[m\]: Σ s_i·x_i over shares `s` [-] and
/// positions `x_m` \[m\].
pub fn load_centre_m(x_m: &[f64], shares: &[f64]) -> f64 {
    x_m.iter().zip(shares).map(|(x, s)| x * s).sum()
}

/// Share of the group's load on driven axles [-].
pub fn driven_share(axles: &[RearAxle]) -> f64 {
    axles.iter().filter(|a| a.driven).map(|a| a.share).sum()
}

/// Steady-state equivalent wheelbase of a rigid frame with one front axle of cornering
/// stiffness `c_front` \[N/rad\] and rear axles at `(x_m, c_n_per_rad)` (position behind the front
/// axle \[m\], axle cornering stiffness \[N/rad\]), linear single-track theory (docs/MULTI-AXLE.md
/// §9):
///
/// ```text
/// C_r = Σ C_i,  L_c = Σ C_i·x_i / C_r,  σ² = Σ C_i·(x_i − L_c)² / C_r
/// L_eq = L_c + σ²/L_c · (1 + C_r/C_f)
/// ```
///
/// Returns `(L_c, σ², L_eq)` in \[m\], \[m²\], \[m\]. An infinite `c_front` gives the
/// kingpin-like limit `L_c + σ²/L_c`.
pub fn equivalent_wheelbase(c_front: f64, rear: &[(f64, f64)]) -> (f64, f64, f64) {
    let cr: f64 = rear.iter().map(|(_, c)| c).sum();
    let lc = rear.iter().map(|(x, c)| c * x).sum::<f64>() / cr;
    let s2 = rear.iter().map(|(x, c)| c * (x - lc).powi(2)).sum::<f64>() / cr;
    let ratio = if c_front.is_infinite() {
        0.0
    } else {
        cr / c_front
    };
    (lc, s2, lc + s2 / lc * (1.0 + ratio))
}

/// Low-speed scrub of a rigid frame's non-steered rear group in a curve of curvature κ, per
/// axle as the squared slip per κ² \[m²\] (the wear model's `group_scrub_m2`; docs/MULTI-AXLE.md
/// §9.6). Front axle of stiffness `c_front` \[N/rad\] at 0, rear axles `(x_m, C)` as in
/// [`equivalent_wheelbase`]; linear theory, a_y → 0:
///
/// ```text
/// x_0 = L_c + σ²/L_c                 zero-slip point of the frame
/// α_i = (x_i − x_0)·κ                each rear axle's slip   → (x_i − x_0)²
/// F_y,f = C_r·σ²·κ/L_c,  α_f = F_y,f/C_f   the steer axle holds the group's couple
///                                    → (C_r·σ²/(L_c·C_f))²
/// ```
///
/// Returns `(front, rear per axle)`; all 0 for a single rear axle. The group's scrub energy per
/// metre is Σ C_i·α_i² = C_r·σ²·(1 + σ²/L_c²)·κ².
pub fn group_scrub_m2(c_front: f64, rear: &[(f64, f64)]) -> (f64, Vec<f64>) {
    let (lc, s2, _) = equivalent_wheelbase(c_front, rear);
    if rear.len() < 2 || s2 == 0.0 {
        return (0.0, vec![0.0; rear.len()]);
    }
    let cr: f64 = rear.iter().map(|(_, c)| c).sum();
    let x0 = lc + s2 / lc;
    let front = (cr * s2 / (lc * c_front)).powi(2);
    (front, rear.iter().map(|(x, _)| (x - x0).powi(2)).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shares_follow_permitted_loads_and_lifted_axles_carry_nothing() {
        let s = load_shares(&[11_500.0, 7_500.0], &[false, false]);
        assert!((s[0] - 11.5 / 19.0).abs() < 1e-15 && (s[1] - 7.5 / 19.0).abs() < 1e-15);
        let s = load_shares(&[11_500.0, 7_500.0], &[false, true]);
        assert_eq!(s, vec![1.0, 0.0]);
        // an equal tandem acts at its middle
        let x = load_centre_m(&[3.02, 4.38], &load_shares(&[9_500.0; 2], &[false; 2]));
        assert!((x - 3.70).abs() < 1e-12);
    }

    #[test]
    fn equivalent_wheelbase_of_an_equal_tandem_is_the_closed_form() {
        // equal tandem, half-spread d: L_eq = L + d²/L·(1 + C_r/C_f)
        let (l, d, c, cf) = (3.7, 0.68, 500e3, 400e3);
        let (lc, s2, leq) = equivalent_wheelbase(cf, &[(l - d, c), (l + d, c)]);
        assert!((lc - l).abs() < 1e-12);
        assert!((s2 - d * d).abs() < 1e-12);
        assert!((leq - (l + d * d / l * (1.0 + 2.0 * c / cf))).abs() < 1e-12);
        let (_, _, inf) = equivalent_wheelbase(f64::INFINITY, &[(l - d, c), (l + d, c)]);
        assert!((inf - (l + d * d / l)).abs() < 1e-12);
        // one axle: the geometric wheelbase
        assert_eq!(equivalent_wheelbase(cf, &[(l, c)]), (l, 0.0, l));
    }
}
