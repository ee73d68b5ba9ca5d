//! Handling: the steady-state understeer gradient of the single-track model (thesis 3.4.2,
//! eq 31; docs/PHYSICS-NOTES.md §6.4).
//!
//! With `a` = CoG distance behind the front axle, `b = L − a` = CoG ahead of the rear axle, and
//! `C_f`, `C_r` the axle cornering stiffnesses [N/rad] (tyres on the axle × per-tyre stiffness at
//! that tyre's load, see [`crate::tyre::stiffness::axle_cornering_stiffness_n_per_rad`]):
//!
//! ```text
//! thesis eq 31:   K_us/m = (C_r·b − C_f·a) / (C_f·C_r·L)        [rad/N]
//! classic:        K_us   = m·(C_r·b − C_f·a) / (C_f·C_r·L)      [rad/(m/s²)]
//!                 K_us·g                                         [rad/g], reported in deg/g
//! ```
//!
//! The thesis's `L_r` is the CoG–rear distance `b` and `L_f` the CoG–front distance `a`, so its
//! eq 31 equals the classic gradient divided by the mass. Positive = understeer.
//!
//! Acceptance band: no published band for trucks was found (docs/PHYSICS-NOTES.md §6.4 \[U\]). Defaults:
//! `min_deg_per_g = 0` — a truck must not oversteer (an oversteering vehicle has a critical
//! speed `v = sqrt(L/|K_us|)` above which it is unstable; textbook single-track result);
//! `max_deg_per_g = 15` \[U\] — a generous sluggishness bound that contains the strongly
//! understeering twin-tyre example of docs/PHYSICS-NOTES.md §6.4 (13.9 deg/g).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_positive};
use crate::units::G;

/// Acceptance band of the understeer gradient [deg/g].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HandlingBand {
    /// Lowest acceptable understeer gradient [deg/g] (default 0: no oversteer).
    pub min_deg_per_g: f64,
    /// Highest acceptable understeer gradient [deg/g] (default 15, an assumption).
    pub max_deg_per_g: f64,
}

impl Default for HandlingBand {
    fn default() -> Self {
        Self {
            min_deg_per_g: 0.0,
            max_deg_per_g: 15.0,
        }
    }
}

/// Inputs of the handling check, filled from the truck (mass, CoG, wheelbase), the tyres (axle
/// cornering stiffness at the axle loads) and the mission (band).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandlingParams {
    /// Vehicle mass \[kg\], > 0.
    pub mass_kg: f64,
    /// CoG distance behind the front axle \[m\], in (0, wheelbase).
    pub cog_x_from_front_m: f64,
    /// Wheelbase \[m\], > 0.
    pub wheelbase_m: f64,
    /// Front axle cornering stiffness C_f [N/rad], > 0 (sum over its tyres).
    pub front_axle_cornering_stiffness_n_per_rad: f64,
    /// Rear axle cornering stiffness C_r [N/rad], > 0 (sum over its tyres).
    pub rear_axle_cornering_stiffness_n_per_rad: f64,
    /// Understeer the rigid-body tyre model lacks: steering compliance, aligning moments, roll
    /// steer (zero by default: eq 31 alone).
    #[serde(default)]
    pub compliance: Compliance,
    /// Acceptance band.
    #[serde(default)]
    pub band: HandlingBand,
}

/// The chassis's own understeer terms, additive to eq 31 to first order (classical
/// single-track terms, e.g. Gillespie ch. 6):
///
/// ```text
/// steering compliance  K_str = m_f·(t_m + t_p) / K_st            [rad/(m/s²)]
/// aligning moments     K_at  = m·t_p·(C_f + C_r) / (L·C_f·C_r)   [rad/(m/s²)]
/// roll steer           K_rs  (given directly, deg/g)
/// ```
///
/// m_f = static front-axle mass, t_m + t_p = the steer axle's total (caster + pneumatic) trail,
/// K_st = steering stiffness at the road wheels, t_p = pneumatic trail.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Compliance {
    /// Static front-axle mass \[kg\] (for the steering-compliance term).
    pub front_axle_mass_kg: f64,
    /// Total trail of the steer axle, caster + pneumatic \[m\], ≥ 0.
    pub steer_trail_m: f64,
    /// Steering-system torsional stiffness at the road wheels \[N·m/rad\]; 0 = rigid (no term).
    pub steering_stiffness_nm_per_rad: f64,
    /// Pneumatic trail of the tyres for the aligning-moment term \[m\], ≥ 0.
    pub pneumatic_trail_m: f64,
    /// Roll-steer understeer \[deg/g\] (sign set by the suspension geometry).
    pub roll_steer_deg_per_g: f64,
}

/// Result of the handling check.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct HandlingResult {
    /// Thesis eq 31, `(C_r·b − C_f·a)/(C_f·C_r·L)` [rad/N] (= classic gradient / mass).
    pub k_us_rad_per_n: f64,
    /// Understeer gradient, tyres and compliance [rad/(m/s²)].
    pub k_us_rad_per_mps2: f64,
    /// Understeer gradient [deg/g] (positive = understeer): the tyres' eq 31 term plus the
    /// chassis's compliance terms.
    pub k_us_deg_per_g: f64,
    /// Of it, the tyres' term (eq 31) [deg/g].
    pub tyres_deg_per_g: f64,
    /// Of it, steering compliance, aligning moments and roll steer [deg/g].
    pub compliance_deg_per_g: f64,
    /// Band lower bound [deg/g].
    pub min_deg_per_g: f64,
    /// Band upper bound [deg/g].
    pub max_deg_per_g: f64,
    /// Whether the gradient is inside the band (inclusive).
    pub ok: bool,
}

/// Understeer gradient and band check (formulas in the module docs). Invalid parameters →
/// [`Error::Invalid`].
pub fn handling(p: &HandlingParams) -> Result<HandlingResult> {
    validate(p)?;
    Ok(handling_unchecked(p))
}

/// The checks of [`handling`]'s parameters.
fn validate(p: &HandlingParams) -> Result<()> {
    check_positive("handling.mass_kg", p.mass_kg)?;
    check_positive("handling.wheelbase_m", p.wheelbase_m)?;
    if !(p.cog_x_from_front_m.is_finite()
        && p.cog_x_from_front_m > 0.0
        && p.cog_x_from_front_m < p.wheelbase_m)
    {
        return Err(Error::invalid(
            "handling.cog_x_from_front_m",
            format!(
                "must be between 0 and the wheelbase ({} m), exclusive, got {}",
                p.wheelbase_m, p.cog_x_from_front_m
            ),
        ));
    }
    check_positive(
        "handling.front_axle_cornering_stiffness_n_per_rad",
        p.front_axle_cornering_stiffness_n_per_rad,
    )?;
    check_positive(
        "handling.rear_axle_cornering_stiffness_n_per_rad",
        p.rear_axle_cornering_stiffness_n_per_rad,
    )?;
    let HandlingBand {
        min_deg_per_g,
        max_deg_per_g,
    } = p.band;
    if !(min_deg_per_g.is_finite() && max_deg_per_g.is_finite() && min_deg_per_g <= max_deg_per_g) {
        return Err(Error::invalid(
            "handling.band",
            format!(
                "needs finite min_deg_per_g <= max_deg_per_g, got {min_deg_per_g} and {max_deg_per_g}"
            ),
        ));
    }
    let c = &p.compliance;
    for (f, v) in [
        (
            "handling.compliance.front_axle_mass_kg",
            c.front_axle_mass_kg,
        ),
        ("handling.compliance.steer_trail_m", c.steer_trail_m),
        (
            "handling.compliance.steering_stiffness_nm_per_rad",
            c.steering_stiffness_nm_per_rad,
        ),
        ("handling.compliance.pneumatic_trail_m", c.pneumatic_trail_m),
    ] {
        crate::error::check_non_negative(f, v)?;
    }
    if !c.roll_steer_deg_per_g.is_finite() {
        return Err(Error::invalid(
            "handling.compliance.roll_steer_deg_per_g",
            "must be a finite number",
        ));
    }
    Ok(())
}

/// [`handling`] for parameters assembled from validated specs (the evaluation path): no
/// validation.
pub(crate) fn handling_unchecked(p: &HandlingParams) -> HandlingResult {
    let HandlingBand {
        min_deg_per_g,
        max_deg_per_g,
    } = p.band;
    let l = p.wheelbase_m;
    let a = p.cog_x_from_front_m;
    let b = l - a;
    let cf = p.front_axle_cornering_stiffness_n_per_rad;
    let cr = p.rear_axle_cornering_stiffness_n_per_rad;
    let k_us_rad_per_n = (cr * b - cf * a) / (cf * cr * l);
    let tyres_rad_per_mps2 = k_us_rad_per_n * p.mass_kg;
    let c = &p.compliance;
    let steering = if c.steering_stiffness_nm_per_rad > 0.0 {
        c.front_axle_mass_kg * c.steer_trail_m / c.steering_stiffness_nm_per_rad
    } else {
        0.0
    };
    let aligning = p.mass_kg * c.pneumatic_trail_m * (cf + cr) / (l * cf * cr);
    let compliance_rad_per_mps2 = steering + aligning + (c.roll_steer_deg_per_g.to_radians() / G);
    let k_us_rad_per_mps2 = tyres_rad_per_mps2 + compliance_rad_per_mps2;
    let k_us_deg_per_g = (k_us_rad_per_mps2 * G).to_degrees();
    HandlingResult {
        k_us_rad_per_n,
        k_us_rad_per_mps2,
        k_us_deg_per_g,
        tyres_deg_per_g: (tyres_rad_per_mps2 * G).to_degrees(),
        compliance_deg_per_g: (compliance_rad_per_mps2 * G).to_degrees(),
        min_deg_per_g,
        max_deg_per_g,
        ok: (min_deg_per_g..=max_deg_per_g).contains(&k_us_deg_per_g),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn physics_notes_worked_example() {
        // docs/PHYSICS-NOTES.md §6.4: m 18 t, L 4 m, a 1.2 m, Cf 2×200 kN/rad, Cr 4×200 kN/rad
        // → 0.02475 rad/(m/s²) = 13.9 deg/g.
        let r = handling(&HandlingParams {
            mass_kg: 18_000.0,
            cog_x_from_front_m: 1.2,
            wheelbase_m: 4.0,
            front_axle_cornering_stiffness_n_per_rad: 400e3,
            rear_axle_cornering_stiffness_n_per_rad: 800e3,
            compliance: Default::default(),
            band: HandlingBand::default(),
        })
        .unwrap();
        assert_relative_eq!(r.k_us_rad_per_mps2, 0.02475, max_relative = 1e-12);
        assert!((r.k_us_deg_per_g - 13.9).abs() < 0.05);
        assert_relative_eq!(r.k_us_rad_per_n, 0.02475 / 18_000.0, max_relative = 1e-12);
        assert!(r.ok);
    }

    #[test]
    fn oversteer_is_negative_and_outside_default_band() {
        // Weak rear axle, CoG forward of the neutral point → oversteer.
        let r = handling(&HandlingParams {
            mass_kg: 10_000.0,
            cog_x_from_front_m: 2.0,
            wheelbase_m: 4.0,
            front_axle_cornering_stiffness_n_per_rad: 400e3,
            rear_axle_cornering_stiffness_n_per_rad: 200e3,
            compliance: Default::default(),
            band: HandlingBand::default(),
        })
        .unwrap();
        // (m/L)(b/Cf − a/Cr) = 2500·(2/400e3 − 2/200e3) = −0.0125 rad/(m/s²).
        assert_relative_eq!(r.k_us_rad_per_mps2, -0.0125, max_relative = 1e-12);
        assert!(!r.ok);
    }

    #[test]
    fn compliance_terms_add_by_their_closed_forms() {
        // Steering compliance of a 7.08 t front axle, 0.08 m trail, 200 kN·m/rad:
        // 7080·0.08/200e3 rad/(m/s²) = 1.59 deg/g (the worked value of the multi-axle notes).
        let base = HandlingParams {
            mass_kg: 18_500.0,
            cog_x_from_front_m: 2.3,
            wheelbase_m: 3.7,
            front_axle_cornering_stiffness_n_per_rad: 394e3,
            rear_axle_cornering_stiffness_n_per_rad: 654e3,
            compliance: Compliance::default(),
            band: HandlingBand::default(),
        };
        let r0 = handling(&base).unwrap();
        let r = handling(&HandlingParams {
            compliance: Compliance {
                front_axle_mass_kg: 7080.0,
                steer_trail_m: 0.08,
                steering_stiffness_nm_per_rad: 200e3,
                ..Compliance::default()
            },
            ..base.clone()
        })
        .unwrap();
        let expect = (7080.0 * 0.08 / 200e3 * G).to_degrees();
        assert_relative_eq!(r.compliance_deg_per_g, expect, max_relative = 1e-12);
        assert!((expect - 1.59).abs() < 0.01);
        assert_relative_eq!(
            r.k_us_deg_per_g,
            r0.k_us_deg_per_g + expect,
            max_relative = 1e-12
        );
        assert_relative_eq!(r.tyres_deg_per_g, r0.k_us_deg_per_g, max_relative = 1e-12);
        // Aligning moments: m·t_p·(Cf + Cr)/(L·Cf·Cr).
        let ra = handling(&HandlingParams {
            compliance: Compliance {
                pneumatic_trail_m: 0.045,
                roll_steer_deg_per_g: 0.5,
                ..Compliance::default()
            },
            ..base
        })
        .unwrap();
        let at = (18_500.0 * 0.045 * (394e3 + 654e3) / (3.7 * 394e3 * 654e3) * G).to_degrees();
        assert_relative_eq!(ra.compliance_deg_per_g, at + 0.5, max_relative = 1e-12);
    }

    #[test]
    fn rejects_bad_input() {
        let ok = HandlingParams {
            mass_kg: 18_000.0,
            cog_x_from_front_m: 1.2,
            wheelbase_m: 4.0,
            front_axle_cornering_stiffness_n_per_rad: 400e3,
            rear_axle_cornering_stiffness_n_per_rad: 800e3,
            compliance: Default::default(),
            band: HandlingBand::default(),
        };
        let bad_c = HandlingParams {
            front_axle_cornering_stiffness_n_per_rad: 0.0,
            ..ok.clone()
        };
        assert!(matches!(handling(&bad_c), Err(Error::Invalid { field, .. })
            if field == "handling.front_axle_cornering_stiffness_n_per_rad"));
        let bad_band = HandlingParams {
            band: HandlingBand {
                min_deg_per_g: 5.0,
                max_deg_per_g: 1.0,
            },
            ..ok.clone()
        };
        assert!(handling(&bad_band).is_err());
        let bad_m = HandlingParams {
            mass_kg: f64::NAN,
            ..ok
        };
        assert!(handling(&bad_m).is_err());
    }
}
