//! Startability: the steepest grade on which the truck can start and hold steady forward motion
//! (thesis 3.4.1, eqs 29–30; docs/MODEL.md §7).
//!
//! Balance along the slope at angle α (quasi-static, no acceleration):
//!
//! ```text
//! rrc_f·Fz_f(α) + rrc_r·Fz_r(α) + m·g·sin α  =  min( T_max·i_1·i_final·η / R ,  μ(Fz_r(α)/n_r)·Fz_r(α) )
//! ```
//!
//! Here `Fz_f(α)`, `Fz_r(α)` are the axle loads *normal to the slope*, so they already contain
//! cos α. Moment balance about the rear contact line (CoG at `a` behind the front axle, `b = L − a`
//! ahead of the rear axle, height `h`; traction and rolling resistance act in the road plane):
//!
//! ```text
//! Fz_f(α) = m·g·(b·cos α − h·sin α) / L        Fz_r(α) = m·g·(a·cos α + h·sin α) / L
//! ```
//!
//! — the rear (driven) axle gains load uphill. With `load_transfer = false` the `h` terms are
//! dropped, `Fz_r = m·g·cos α·a/L`, which is exactly the thesis's `Fzr·cos α` with the static
//! flat-road axle load `Fzr`. With η = 1 and μ constant (`load_sensitivity = 0`) the thesis's form
//! is reproduced.
//!
//! The rolling-resistance coefficients are low-speed values supplied by the caller (the thesis
//! uses constants because its RRC surrogate starts at 10 km/h). μ comes from
//! [`crate::tyre::stiffness::peak_friction`] at the load per rear tyre, so tyre count, tread
//! depth and surface matter.
//!
//! **Tractor-semitrailer** ([`SemitrailerStart`]; docs/MULTI-AXLE.md §4.1): `mass_kg` and the CoG
//! are the tractor's own; the semitrailer (mass m2, CoG d behind the kingpin at height h2, axle
//! group l2 behind it, free-rolling tyres with RRC f3) hangs on the kingpin at x_k, height hk:
//!
//! ```text
//! Fx_k = m2·g·sin α + f3·N3                                      kingpin pull
//! Fz_k = [m2·g·cos α·(l2 − d) − m2·g·sin α·h2 + Fx_k·hk] / l2     kingpin load (solved with N3)
//! N3   = m2·g·cos α − Fz_k
//! N2   = [m1·g·cos α·a1 + m1·g·sin α·h1 + Fz_k·x_k + Fx_k·hk] / L
//! N1   = m1·g·cos α + Fz_k − N2
//! resistance = rrc_f·N1 + rrc_r·N2 + m1·g·sin α + Fx_k
//! ```
//!
//! so the drive axle gains load through the fifth wheel uphill. Grades where the steer axle
//! would lift count as not startable.
//!
//! **Rear axle groups** (docs/MULTI-AXLE.md §9): the rear group's load `Fz_r` acts at its load
//! centre (`wheelbase_m`) and is shared by fixed ratios, so only the driven axles' part,
//! `driven_share·Fz_r`, gives traction: `μ(driven_share·Fz_r/n_driven)·driven_share·Fz_r`. A
//! 6x2's tag axle takes its share off the drive axle; lifting it gives the drive axle the
//! whole group's load again (`driven_share = 1`, the load centre at the drive axle).
//!
//! The largest grade is the first sign change of the surplus `traction − resistance` when α
//! rises from 0, found by a scan of [`SCAN_STEPS`] steps over [0, α_hi] and the Illinois
//! method (safeguarded regula falsi) to 1e-10 rad; α_hi = 60° or just below the angle where the front axle would lift
//! (`tan α = b/h`). When the surplus is still positive at α_hi the grade is reported as α_hi
//! (`capped = true`).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_non_negative, check_positive};
use crate::tyre::stiffness::{FrictionParams, Surface, peak_friction_unchecked};
use crate::units::G;

/// Upper limit of the searched slope angle \[deg\].
pub const MAX_SEARCH_ANGLE_DEG: f64 = 60.0;
/// Number of scan steps over the search interval before bisection.
pub const SCAN_STEPS: usize = 30;

/// Everything the startability check needs, filled by the caller from the truck (masses, CoG,
/// wheelbase, driveline), the rear tyre (count, groove depth, friction coefficients, low-speed
/// RRC) and the mission (surface, required grade).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartabilityParams {
    /// Gross mass on the road \[kg\], > 0.
    pub mass_kg: f64,
    /// Horizontal CoG distance behind the front axle \[m\], in (0, wheelbase).
    pub cog_x_from_front_m: f64,
    /// CoG height above the road \[m\], >= 0 (used only with `load_transfer`).
    pub cog_height_m: f64,
    /// Wheelbase, front axle to (equivalent) rear axle \[m\], > 0.
    pub wheelbase_m: f64,
    /// Maximum engine torque available for the start [N·m], > 0 (e.g. the full-load curve's
    /// value at launch speed).
    pub engine_launch_torque_nm: f64,
    /// First (starting) gear ratio [-], > 0.
    pub first_gear_ratio: f64,
    /// Final-drive ratio [-], > 0.
    pub final_drive_ratio: f64,
    /// Driveline efficiency engine → wheel [-], in (0, 1] (1 reproduces thesis eq 30).
    pub driveline_efficiency: f64,
    /// Rolling radius of the driven (rear) tyres \[m\], > 0.
    pub wheel_radius_m: f64,
    /// Low-speed rolling-resistance coefficient of the front tyres [-], >= 0 (e.g. 0.006).
    pub rrc_front: f64,
    /// Low-speed rolling-resistance coefficient of the rear tyres [-], >= 0.
    pub rrc_rear: f64,
    /// Number of tyres on the driven axle(s) [-], >= 1 (4 for twin tyres on one axle).
    pub rear_tyre_count: u32,
    /// Groove (tread) depth of the driven tyres \[mm\], >= 0 (affects wet grip).
    pub rear_groove_mm: f64,
    /// Road surface state.
    #[serde(default)]
    pub surface: Surface,
    /// Peak-friction law of the driven tyres.
    #[serde(default)]
    pub friction: FrictionParams,
    /// Include the load transfer to the rear axle on the slope (default true); false gives the
    /// thesis's form.
    #[serde(default = "default_true")]
    pub load_transfer: bool,
    /// Grade the mission requires [%], >= 0.
    pub required_grade_pct: f64,
    /// A semitrailer on the fifth wheel (then `mass_kg` and the CoG are the tractor's own).
    #[serde(default)]
    pub semitrailer: Option<SemitrailerStart>,
    /// Share of the rear axle load that sits on driven axles [-], in (0, 1]: 1 for a 4x2 or a
    /// 6x4, a 6x2's drive-axle share of its rear group (the tag axle's part takes no traction;
    /// 1 again with the tag lifted). `wheelbase_m` is then the rear group's load centre and
    /// `rear_tyre_count` the driven axles' tyres.
    #[serde(default = "all_driven")]
    pub driven_share: f64,
}

fn all_driven() -> f64 {
    1.0
}

/// The semitrailer of a tractor-semitrailer start (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SemitrailerStart {
    /// Semitrailer mass with payload \[kg\], > 0.
    pub mass_kg: f64,
    /// Its CoG behind the kingpin \[m\], in [0, `axle_group_x_m`].
    pub cog_x_m: f64,
    /// Its CoG height \[m\], >= 0.
    pub cog_height_m: f64,
    /// Kingpin to the centre of its axle group \[m\], > 0.
    pub axle_group_x_m: f64,
    /// Kingpin behind the tractor's front axle \[m\], >= 0.
    pub kingpin_x_m: f64,
    /// Kingpin (coupling) height \[m\], >= 0.
    pub kingpin_height_m: f64,
    /// Low-speed RRC of its tyres [-], >= 0.
    pub rrc: f64,
    /// A drawbar (full) trailer instead: on its own axles, no vertical load on the truck; the
    /// pull acts at the hitch (`kingpin_x_m`, `kingpin_height_m`).
    #[serde(default)]
    pub drawbar: bool,
}

impl SemitrailerStart {
    /// `(Fz_k, Fx_k, N3)` \[N\] at slope angle `alpha_rad` (module docs); heights ignored
    /// without load transfer.
    pub fn kingpin_n(&self, alpha_rad: f64, load_transfer: bool) -> (f64, f64, f64) {
        let (s, c) = alpha_rad.sin_cos();
        let (h2, hk) = if load_transfer {
            (self.cog_height_m, self.kingpin_height_m)
        } else {
            (0.0, 0.0)
        };
        let (w2, l2, f3) = (self.mass_kg * G, self.axle_group_x_m, self.rrc);
        if self.drawbar {
            // the whole weight on the trailer's axles; the drawbar pulls, at the hitch height
            return (0.0, w2 * s + f3 * w2 * c, w2 * c);
        }
        // Fz_k·(1 + f3·hk/l2) = [w2·c·(l2 − d) − w2·s·h2 + (w2·s + f3·w2·c)·hk] / l2
        let fz = (w2 * c * (l2 - self.cog_x_m) - w2 * s * h2 + (w2 * s + f3 * w2 * c) * hk)
            / (l2 + f3 * hk);
        let n3 = w2 * c - fz;
        (fz, w2 * s + f3 * n3, n3)
    }

    fn validate(&self) -> Result<()> {
        check_positive("startability.semitrailer.mass_kg", self.mass_kg)?;
        check_positive(
            "startability.semitrailer.axle_group_x_m",
            self.axle_group_x_m,
        )?;
        check_non_negative("startability.semitrailer.cog_x_m", self.cog_x_m)?;
        check_non_negative("startability.semitrailer.cog_height_m", self.cog_height_m)?;
        check_non_negative("startability.semitrailer.kingpin_x_m", self.kingpin_x_m)?;
        check_non_negative(
            "startability.semitrailer.kingpin_height_m",
            self.kingpin_height_m,
        )?;
        check_non_negative("startability.semitrailer.rrc", self.rrc)
    }
}

fn default_true() -> bool {
    true
}

/// Which force bounds the traction at the maximum grade.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum StartLimit {
    /// Engine torque through the first gear.
    #[default]
    Engine,
    /// Tyre–road friction on the driven axle.
    Friction,
}

/// Result of the startability check.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct StartabilityResult {
    /// Steepest grade the truck can start on [%] (tan α × 100); 0 if it cannot start on the flat.
    pub max_grade_pct: f64,
    /// The same as an angle \[deg\].
    pub max_grade_deg: f64,
    /// The force that bounds traction at that grade (on the flat when it cannot start).
    pub limited_by: StartLimit,
    /// Grade the mission requires [%].
    pub required_grade_pct: f64,
    /// `max_grade_pct − required_grade_pct` [percentage points].
    pub margin_pct: f64,
    /// Whether the truck can start on the required grade.
    pub ok: bool,
    /// Engine-limited traction `T·i_1·i_f·η/R` \[N\].
    pub engine_force_n: f64,
    /// Friction-limited traction at the maximum grade \[N\].
    pub friction_force_n: f64,
    /// Driven axles' load normal to the road at the maximum grade \[N\] (a 6x2's drive axle
    /// without its tag's share).
    pub rear_axle_load_n: f64,
    /// True when the grade was not bounded inside the search interval and is reported at its
    /// upper end (60° or front-axle lift).
    pub capped: bool,
}

impl StartabilityParams {
    /// Check every field once; errors name the field and what is allowed.
    pub fn validate(&self) -> Result<()> {
        check_positive("startability.mass_kg", self.mass_kg)?;
        check_positive("startability.wheelbase_m", self.wheelbase_m)?;
        if !(self.cog_x_from_front_m.is_finite()
            && self.cog_x_from_front_m > 0.0
            && self.cog_x_from_front_m < self.wheelbase_m)
        {
            return Err(Error::invalid(
                "startability.cog_x_from_front_m",
                format!(
                    "must be between 0 and the wheelbase ({} m), exclusive, got {}",
                    self.wheelbase_m, self.cog_x_from_front_m
                ),
            ));
        }
        check_non_negative("startability.cog_height_m", self.cog_height_m)?;
        check_positive(
            "startability.engine_launch_torque_nm",
            self.engine_launch_torque_nm,
        )?;
        check_positive("startability.first_gear_ratio", self.first_gear_ratio)?;
        check_positive("startability.final_drive_ratio", self.final_drive_ratio)?;
        if !(self.driveline_efficiency.is_finite()
            && self.driveline_efficiency > 0.0
            && self.driveline_efficiency <= 1.0)
        {
            return Err(Error::invalid(
                "startability.driveline_efficiency",
                format!("must be in (0, 1], got {}", self.driveline_efficiency),
            ));
        }
        check_positive("startability.wheel_radius_m", self.wheel_radius_m)?;
        check_non_negative("startability.rrc_front", self.rrc_front)?;
        check_non_negative("startability.rrc_rear", self.rrc_rear)?;
        if self.rear_tyre_count == 0 {
            return Err(Error::invalid(
                "startability.rear_tyre_count",
                "must be at least 1",
            ));
        }
        check_non_negative("startability.rear_groove_mm", self.rear_groove_mm)?;
        check_non_negative("startability.required_grade_pct", self.required_grade_pct)?;
        if !(self.driven_share > 0.0 && self.driven_share <= 1.0) {
            return Err(Error::invalid(
                "startability.driven_share",
                format!("must be in (0, 1], got {}", self.driven_share),
            ));
        }
        if let Some(t) = &self.semitrailer {
            t.validate()?;
        }
        self.friction.validate()
    }

    /// Axle loads normal to the road `(front, rear)` \[N\] at slope angle `alpha_rad`.
    pub fn axle_loads_n(&self, alpha_rad: f64) -> (f64, f64) {
        let l = self.wheelbase_m;
        let a = self.cog_x_from_front_m;
        let b = l - a;
        let h = if self.load_transfer {
            self.cog_height_m
        } else {
            0.0
        };
        let w = self.mass_kg * G;
        let (s, c) = alpha_rad.sin_cos();
        match &self.semitrailer {
            None => (w * (b * c - h * s) / l, w * (a * c + h * s) / l),
            Some(t) => {
                let (fz, fx, _) = t.kingpin_n(alpha_rad, self.load_transfer);
                let hk = if self.load_transfer {
                    t.kingpin_height_m
                } else {
                    0.0
                };
                let n2 = (w * c * a + w * s * h + fz * t.kingpin_x_m + fx * hk) / l;
                (w * c + fz - n2, n2)
            }
        }
    }

    fn engine_force_n(&self) -> f64 {
        self.engine_launch_torque_nm
            * self.first_gear_ratio
            * self.final_drive_ratio
            * self.driveline_efficiency
            / self.wheel_radius_m
    }

    fn friction_force_n(&self, rear_n: f64) -> f64 {
        let driven_n = self.driven_share * rear_n;
        let per_tyre = driven_n / f64::from(self.rear_tyre_count);
        peak_friction_unchecked(per_tyre, self.rear_groove_mm, self.surface, &self.friction)
            * driven_n
    }

    /// Traction surplus [N] at `alpha_rad`: min(engine, friction) − resistance.
    fn surplus_n(&self, alpha_rad: f64) -> f64 {
        let (f, r) = self.axle_loads_n(alpha_rad);
        let mut resist =
            self.rrc_front * f + self.rrc_rear * r + self.mass_kg * G * alpha_rad.sin();
        if let Some(t) = &self.semitrailer {
            if f <= 0.0 {
                return -1.0; // the steer axle lifts
            }
            resist += t.kingpin_n(alpha_rad, self.load_transfer).1;
        }
        self.engine_force_n().min(self.friction_force_n(r)) - resist
    }
}

/// Steepest startable grade (see the module docs for the balance, the load transfer and the
/// solver). Cannot start on the flat → `max_grade_pct = 0`, `ok = false` (not an error); invalid
/// parameters → [`Error::Invalid`].
pub fn startability(p: &StartabilityParams) -> Result<StartabilityResult> {
    p.validate()?;
    startability_unchecked(p)
}

/// [`startability`] for parameters assembled from validated specs (the evaluation path, where
/// the checks would run on every evaluation with the same outcome): no validation, only the
/// numerical errors.
pub(crate) fn startability_unchecked(p: &StartabilityParams) -> Result<StartabilityResult> {
    let mut alpha_hi = MAX_SEARCH_ANGLE_DEG.to_radians();
    if p.load_transfer && p.cog_height_m > 0.0 && p.semitrailer.is_none() {
        // Front axle lifts where b·cos α = h·sin α; stay just below.
        let lift = ((p.wheelbase_m - p.cog_x_from_front_m) / p.cog_height_m).atan();
        alpha_hi = alpha_hi.min(lift * (1.0 - 1e-9));
    }
    let engine = p.engine_force_n();
    let finish = |alpha: f64, capped: bool| {
        let (_, rear) = p.axle_loads_n(alpha);
        let friction = p.friction_force_n(rear);
        let max_grade_pct = alpha.tan() * 100.0;
        StartabilityResult {
            max_grade_pct,
            max_grade_deg: alpha.to_degrees(),
            limited_by: if engine <= friction {
                StartLimit::Engine
            } else {
                StartLimit::Friction
            },
            required_grade_pct: p.required_grade_pct,
            margin_pct: max_grade_pct - p.required_grade_pct,
            ok: max_grade_pct >= p.required_grade_pct && p.surplus_n(0.0) >= 0.0,
            engine_force_n: engine,
            friction_force_n: friction,
            rear_axle_load_n: p.driven_share * rear,
            capped,
        }
    };
    let g0 = p.surplus_n(0.0);
    if !g0.is_finite() {
        return Err(Error::Numerical(
            "startability: non-finite force balance on the flat".into(),
        ));
    }
    if g0 < 0.0 {
        let mut r = finish(0.0, false);
        r.ok = false;
        return Ok(r);
    }
    let (mut lo, mut f_lo) = (0.0, g0);
    let mut hi = None;
    for i in 1..=SCAN_STEPS {
        let a = alpha_hi * i as f64 / SCAN_STEPS as f64;
        let f = p.surplus_n(a);
        if f < 0.0 {
            hi = Some((a, f));
            break;
        }
        (lo, f_lo) = (a, f);
    }
    let Some((hi, f_hi)) = hi else {
        return Ok(finish(alpha_hi, true));
    };
    Ok(finish(
        refine_root(|a| p.surplus_n(a), (lo, f_lo), (hi, f_hi)),
        false,
    ))
}

/// The last α [rad] with `f(α) >= 0` within 1e-10 rad of the sign change in `[lo, hi]`,
/// given `f(lo) >= 0 > f(hi)`: the Illinois method (regula falsi that halves the retained
/// end's value when the same end is kept twice, so both ends close in), with bisection
/// wherever the secant step leaves the bracket or is non-finite. Converges in about ten
/// evaluations where bisection takes about thirty; the bracket always holds the sign change.
fn refine_root(f: impl Fn(f64) -> f64, lo: (f64, f64), hi: (f64, f64)) -> f64 {
    let ((mut lo, mut f_lo), (mut hi, mut f_hi)) = (lo, hi);
    let mut kept = 0i8; // +1: lo kept last time, −1: hi kept
    for _ in 0..200 {
        if hi - lo <= 1e-10 {
            break;
        }
        let secant = lo + (hi - lo) * f_lo / (f_lo - f_hi);
        let mid = if secant > lo && secant < hi {
            secant
        } else {
            0.5 * (lo + hi)
        };
        let fm = f(mid);
        if fm >= 0.0 {
            (lo, f_lo) = (mid, fm);
            if kept == -1 {
                f_hi *= 0.5;
            }
            kept = -1;
        } else {
            (hi, f_hi) = (mid, fm);
            if kept == 1 {
                f_lo *= 0.5;
            }
            kept = 1;
        }
    }
    lo
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn refine_root_closes_in_on_smooth_and_stepped_sign_changes() {
        // cos α − α = 0 at the Dottie number 0.739085133215160641655…
        let n = std::cell::Cell::new(0);
        let f = |a: f64| {
            n.set(n.get() + 1);
            a.cos() - a
        };
        let r = refine_root(f, (0.0, 1.0), (1.0, 1.0f64.cos() - 1.0));
        assert!((r - 0.739_085_133_215_160_6).abs() < 1e-10, "{r}");
        assert!(r.cos() - r >= 0.0);
        assert!(n.get() <= 12, "{} evaluations", n.get());
        // a step (a kink or the steer axle lifting): falls back on halving, still 1e-10
        let step = |a: f64| if a < 0.3 { 1.0 } else { -1.0 };
        let r = refine_root(step, (0.0, 1.0), (1.0, -1.0));
        assert!(r < 0.3 && 0.3 - r <= 1e-10, "{r}");
    }

    /// A 4x2 rigid truck, 18 t, constant μ (no load sensitivity), no load transfer: the thesis form.
    pub(crate) fn truck() -> StartabilityParams {
        StartabilityParams {
            mass_kg: 18_000.0,
            cog_x_from_front_m: 2.6,
            cog_height_m: 1.5,
            wheelbase_m: 4.2,
            engine_launch_torque_nm: 2_400.0,
            first_gear_ratio: 14.94,
            final_drive_ratio: 3.08,
            driveline_efficiency: 0.95,
            wheel_radius_m: 0.5,
            rrc_front: 0.006,
            rrc_rear: 0.007,
            rear_tyre_count: 4,
            rear_groove_mm: 15.0,
            surface: Surface::Dry,
            friction: FrictionParams {
                load_sensitivity: 0.0,
                ..FrictionParams::default()
            },
            load_transfer: false,
            required_grade_pct: 20.0,
            semitrailer: None,
            driven_share: 1.0,
        }
    }

    /// docs/MULTI-AXLE.md §4.1's worked 40 t example: tractor 7.5 t (CoG 0.935 m behind the
    /// front axle at 1.0 m: static front 7.05 t, drive 11.49 t with L = 3.7 m, kingpin 0.5 m
    /// ahead of the drive axle at 1.15 m), semitrailer 32.5 t (d = 5.09 m, h2 = 2.0 m,
    /// l2 = 7.7 m), f = 0.010 everywhere.
    fn combination(mu: f64) -> StartabilityParams {
        StartabilityParams {
            mass_kg: 7_500.0,
            cog_x_from_front_m: 0.935,
            cog_height_m: 1.0,
            wheelbase_m: 3.7,
            engine_launch_torque_nm: 1.0e6,
            rrc_front: 0.010,
            rrc_rear: 0.010,
            rear_tyre_count: 4,
            friction: FrictionParams {
                load_sensitivity: 0.0,
                mu0_dry: mu,
                ..FrictionParams::default()
            },
            load_transfer: true,
            required_grade_pct: 12.0,
            semitrailer: Some(SemitrailerStart {
                mass_kg: 32_500.0,
                cog_x_m: 5.09,
                cog_height_m: 2.0,
                axle_group_x_m: 7.7,
                kingpin_x_m: 3.2,
                kingpin_height_m: 1.15,
                rrc: 0.010,
                drawbar: false,
            }),
            ..truck()
        }
    }

    #[test]
    fn fifth_wheel_load_transfer_reproduces_the_worked_40t_table() {
        // (grade %, front t, drive t, kingpin t) from docs/MULTI-AXLE.md §4.1
        let p = combination(0.3);
        for (g, front, drive, king) in [
            (0.0, 7.05, 11.49, 11.04),
            (12.0, 5.49, 12.49, 10.53),
            (16.0, 4.95, 12.78, 10.33),
            (20.0, 4.42, 13.05, 10.12),
        ] {
            let a = (g / 100.0f64).atan();
            let (f, r) = p.axle_loads_n(a);
            let (k, _, _) = p.semitrailer.unwrap().kingpin_n(a, true);
            let t = |n: f64| n / G / 1000.0;
            assert!((t(f) - front).abs() < 0.03, "{g} %: front {}", t(f));
            assert!((t(r) - drive).abs() < 0.03, "{g} %: drive {}", t(r));
            assert!((t(k) - king).abs() < 0.03, "{g} %: kingpin {}", t(k));
        }
    }

    #[test]
    fn traction_limited_combination_startability_matches_the_worked_example() {
        // μ → startable grade, docs/MULTI-AXLE.md §4.1 (f_start = 0.010)
        for (mu, grade) in [(0.2, 5.0), (0.3, 8.2), (0.5, 15.1)] {
            let r = startability(&combination(mu)).unwrap();
            assert_eq!(r.limited_by, StartLimit::Friction);
            assert!(
                (r.max_grade_pct - grade).abs() < 0.15,
                "μ {mu}: {} %",
                r.max_grade_pct
            );
        }
    }

    #[test]
    fn friction_limited_closed_form_without_load_transfer() {
        // μ·a/L·cos α = (rrc_f·b + rrc_r·a)/L·cos α + sin α  ⇒  tan α = (μ a − rrc_f b − rrc_r a)/L.
        let p = truck();
        let r = startability(&p).unwrap();
        let (a, l) = (2.6, 4.2);
        let t = (0.8 * a - 0.006 * (l - a) - 0.007 * a) / l;
        assert_eq!(r.limited_by, StartLimit::Friction);
        assert_relative_eq!(r.max_grade_pct, 100.0 * t, max_relative = 1e-9);
        assert!(r.ok && !r.capped);
        assert_relative_eq!(r.margin_pct, 100.0 * t - 20.0, max_relative = 1e-9);
    }

    #[test]
    fn friction_limited_closed_form_with_load_transfer() {
        // Divide the balance by cos α: μ(a + h t) = rrc_f(b − h t) + rrc_r(a + h t) + L t.
        let p = StartabilityParams {
            load_transfer: true,
            ..truck()
        };
        let r = startability(&p).unwrap();
        let (a, h, l) = (2.6, 1.5, 4.2);
        let b = l - a;
        let (mu, rf, rr) = (0.8, 0.006, 0.007);
        let t = (mu * a - rf * b - rr * a) / (l + h * (rr - rf - mu));
        assert_eq!(r.limited_by, StartLimit::Friction);
        assert_relative_eq!(r.max_grade_pct, 100.0 * t, max_relative = 1e-9);
        // Load transfer helps a rear-driven truck.
        assert!(r.max_grade_pct > startability(&truck()).unwrap().max_grade_pct);
    }

    #[test]
    fn engine_limited_closed_form() {
        // F_e = m g (sin α + r cos α), r = (rrc_f b + rrc_r a)/L ⇒ α = asin(F_e/(m g √(1+r²))) − atan r.
        let p = StartabilityParams {
            engine_launch_torque_nm: 800.0,
            ..truck()
        };
        let r = startability(&p).unwrap();
        let fe = 800.0 * 14.94 * 3.08 * 0.95 / 0.5;
        let rr: f64 = (0.006 * 1.6 + 0.007 * 2.6) / 4.2;
        let alpha = (fe / (18_000.0 * G * (1.0 + rr * rr).sqrt())).asin() - rr.atan();
        assert_eq!(r.limited_by, StartLimit::Engine);
        assert_relative_eq!(r.max_grade_deg, alpha.to_degrees(), max_relative = 1e-9);
        assert_relative_eq!(r.engine_force_n, fe, max_relative = 1e-14);
    }

    #[test]
    fn cannot_start_on_the_flat_is_zero_not_error() {
        let p = StartabilityParams {
            engine_launch_torque_nm: 1.0,
            ..truck()
        };
        let r = startability(&p).unwrap();
        assert_eq!(r.max_grade_pct, 0.0);
        assert!(!r.ok);
        assert_eq!(r.limited_by, StartLimit::Engine);
    }

    #[test]
    fn invalid_parameters_are_named() {
        for (p, field) in [
            (
                StartabilityParams {
                    mass_kg: 0.0,
                    ..truck()
                },
                "startability.mass_kg",
            ),
            (
                StartabilityParams {
                    wheel_radius_m: -0.5,
                    ..truck()
                },
                "startability.wheel_radius_m",
            ),
            (
                StartabilityParams {
                    cog_x_from_front_m: 5.0,
                    ..truck()
                },
                "startability.cog_x_from_front_m",
            ),
            (
                StartabilityParams {
                    driveline_efficiency: 1.2,
                    ..truck()
                },
                "startability.driveline_efficiency",
            ),
            (
                StartabilityParams {
                    rear_tyre_count: 0,
                    ..truck()
                },
                "startability.rear_tyre_count",
            ),
        ] {
            match startability(&p) {
                Err(Error::Invalid { field: f, .. }) => assert_eq!(f, field),
                other => panic!("expected Invalid for {field}, got {other:?}"),
            }
        }
    }

    #[test]
    fn limit_serde_is_lowercase() {
        assert_eq!(
            serde_json::to_string(&StartLimit::Friction).unwrap(),
            "\"friction\""
        );
    }
}
