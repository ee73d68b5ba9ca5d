//! Tyre stiffness and grip: vertical stiffness, cornering stiffness, longitudinal slip stiffness
//! and peak friction, as small pure functions of the tyre's design parameters and its load.
//!
//! Every function takes plain numbers (pressure \[kPa\], section width \[mm\], outer diameter \[mm\],
//! groove depth \[mm\], vertical load \[N\]) plus a coefficient struct with documented defaults, so
//! the caller can fill them from any tyre representation. Inputs are validated (finite, positive
//! where required) and an [`Error::Invalid`] names the offending argument.
//!
//! Sources are docs/PHYSICS-NOTES.md §4 (vertical stiffness) and §6.1–6.3 (cornering, slip, friction).

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_non_negative, check_positive};

/// One kilogram-force per millimetre in N/m (9.80665 N / 0.001 m).
pub const N_PER_M_PER_KGF_PER_MM: f64 = 9.806_65e3;

// ---------------------------------------------------------------------------------------------
// Vertical stiffness
// ---------------------------------------------------------------------------------------------

/// Calibration of the vertical-stiffness relation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VerticalStiffnessParams {
    /// Factor [-] multiplying Rhyne's relation, > 0. Default 1.0 (Rhyne as published).
    ///
    /// Rhyne is 20–26 % stiffer than the only measured truck data we have (Goodyear G275 MSA
    /// 335/65R22.5 MF fits, docs/PHYSICS-NOTES.md §4: measured/Rhyne = 0.88, 0.81, 0.80 at 2.7, 4.8,
    /// 6.5 bar). That tyre is a military multi-service tyre, not a highway 315/70–80R22.5, so the
    /// default keeps the published regression; set 0.8 to match the Goodyear data instead.
    pub calibration_factor: f64,
}

impl Default for VerticalStiffnessParams {
    fn default() -> Self {
        Self {
            calibration_factor: 1.0,
        }
    }
}

/// Vertical stiffness of one tyre [N/m] (Rhyne 2005, docs/PHYSICS-NOTES.md §4):
///
/// `K [kgf/mm] = 0.00028 · p[kPa] · sqrt(W[mm] · D[mm]) + 3.45`, times `calibration_factor`,
/// times 9 806.65 to get N/m.
///
/// The unit reading (kgf/mm) is the only one that gives truck-tyre values near measured data
/// (N/mm would be 7–10× too soft); it is an inference [U in docs/PHYSICS-NOTES.md]. Example:
/// 315/80R22.5 (W 315, D 1075.5) at 800 kPa → 1.312 MN/m.
///
/// Valid for belted radial tyres; all inputs must be finite and > 0 (typical truck tyres:
/// 380–1140 kPa, W 228–455 mm, D 917–1120 mm).
pub fn vertical_stiffness_n_per_m(
    pressure_kpa: f64,
    width_mm: f64,
    diameter_mm: f64,
    params: &VerticalStiffnessParams,
) -> Result<f64> {
    check_positive("tyre.pressure_kpa", pressure_kpa)?;
    check_positive("tyre.width_mm", width_mm)?;
    check_positive("tyre.diameter_mm", diameter_mm)?;
    check_positive(
        "vertical_stiffness.calibration_factor",
        params.calibration_factor,
    )?;
    Ok(vertical_stiffness_unchecked(
        pressure_kpa,
        width_mm,
        diameter_mm,
        params,
    ))
}

/// [`vertical_stiffness_n_per_m`] for checked inputs (the evaluation path).
pub(crate) fn vertical_stiffness_unchecked(
    pressure_kpa: f64,
    width_mm: f64,
    diameter_mm: f64,
    params: &VerticalStiffnessParams,
) -> f64 {
    let k_kgf_per_mm = 0.00028 * pressure_kpa * (width_mm * diameter_mm).sqrt() + 3.45;
    k_kgf_per_mm * N_PER_M_PER_KGF_PER_MM * params.calibration_factor
}

// ---------------------------------------------------------------------------------------------
// Cornering stiffness
// ---------------------------------------------------------------------------------------------

/// Coefficients of the cornering-stiffness law (Magic-Formula 5.x form, docs/PHYSICS-NOTES.md §6.1).
///
/// `Cα = p1 · Fz0 · sin(2·atan(Fz / (p2·Fz0))) · (p/p_ref)^a_p · (W/W_ref)^a_w`  [N/rad].
///
/// Defaults describe a 315/70R22.5-class steer/drive tyre at 900 kPa:
/// - shape `p2 = 2.46`: fitted here to the Goodyear 335/65R22.5 6.5-bar MF values of
///   docs/PHYSICS-NOTES.md §6.1 (Kyα = 111.6 / 199.4 / 254.0 kN/rad at 0.5 / 1 / 1.5 · Fz0) — the ratios
///   fix p2 = 2.459, and with p1 = 9.56, Fz0 = 29.9 kN all three points are reproduced within
///   0.1 % \[D\];
/// - `p1 = 8.6`: makes the coefficient Cα/Fz = 6.0 /rad at Fz = Fz0 and the reference
///   pressure/width, inside the 5.5–8 /rad band at nominal load [V2, §6.1] and close to the TMeasy
///   truck guess 5.95 /rad;
/// - `Fz0 = 30 kN` nominal load;
/// - `a_p = −0.4`: at a fixed load the Goodyear fits give a *higher* cornering stiffness at lower
///   pressure (24 kN: 187.8 kN/rad at 4.8 bar vs 168.6 on the 6.5-bar curve, exponent −0.36;
///   16.9 kN: 190.4 at 2.7 bar vs 124.8, exponent −0.48) [D from V1 data]. So a_p < 0: softer
///   tyres corner stiffer in this model. Second source checked: a published Magic Formula 6.2
///   parameter set (a 205/60 R15 car tyre, PPY1 = −0.625, PPY2 = −0.065) gives a local exponent
///   d ln C_α / d ln p = −0.57…−0.64 over 0.5–2 × its nominal load: the same sign, somewhat
///   stronger. No second *truck* set with pressure coefficients was found, so −0.4 stays (flag
///   \[V1\] for trucks; run −0.3…−0.6 as a sensitivity);
/// - `a_w = +0.5`: wider tyres are stiffer (direction from common tyre knowledge); the magnitude
///   is an assumption \[U\] — no source for the exponent was found.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CorneringParams {
    /// Peak-value factor p1 [1/rad], > 0 (MF PKY1 magnitude).
    pub p1_per_rad: f64,
    /// Load at which the stiffness peaks, in units of Fz0 [-], > 0 (MF PKY2).
    pub p2: f64,
    /// Nominal load Fz0 \[N\], > 0.
    pub fz0_n: f64,
    /// Reference inflation pressure \[kPa\], > 0.
    pub pressure_ref_kpa: f64,
    /// Reference section width \[mm\], > 0.
    pub width_ref_mm: f64,
    /// Pressure exponent a_p [-] (negative: lower pressure → stiffer at equal load).
    pub pressure_exponent: f64,
    /// Width exponent a_w [-] (positive: wider → stiffer).
    pub width_exponent: f64,
}

impl Default for CorneringParams {
    fn default() -> Self {
        Self {
            p1_per_rad: 8.6,
            p2: 2.46,
            fz0_n: 30_000.0,
            pressure_ref_kpa: 900.0,
            width_ref_mm: 315.0,
            pressure_exponent: -0.4,
            width_exponent: 0.5,
        }
    }
}

impl CorneringParams {
    /// Check every coefficient (finite; p1, p2, Fz0, references > 0).
    pub fn validate(&self) -> Result<()> {
        check_positive("cornering.p1_per_rad", self.p1_per_rad)?;
        check_positive("cornering.p2", self.p2)?;
        check_positive("cornering.fz0_n", self.fz0_n)?;
        check_positive("cornering.pressure_ref_kpa", self.pressure_ref_kpa)?;
        check_positive("cornering.width_ref_mm", self.width_ref_mm)?;
        check_finite("cornering.pressure_exponent", self.pressure_exponent)?;
        check_finite("cornering.width_exponent", self.width_exponent)
    }
}

/// Cornering stiffness of one tyre [N/rad] at vertical load `fz_n` \[N\] (see [`CorneringParams`]
/// for the law and its sources). Degressive in load: it rises with Fz up to Fz = p2·Fz0 and falls
/// beyond. `fz_n` must be finite and >= 0 (0 gives 0); pressure and width finite and > 0.
pub fn cornering_stiffness_n_per_rad(
    fz_n: f64,
    pressure_kpa: f64,
    width_mm: f64,
    params: &CorneringParams,
) -> Result<f64> {
    check_non_negative("tyre.load_n", fz_n)?;
    check_positive("tyre.pressure_kpa", pressure_kpa)?;
    check_positive("tyre.width_mm", width_mm)?;
    params.validate()?;
    Ok(cornering_stiffness_unchecked(
        fz_n,
        pressure_kpa,
        width_mm,
        params,
    ))
}

/// [`cornering_stiffness_n_per_rad`] for checked inputs (the evaluation path).
pub(crate) fn cornering_stiffness_unchecked(
    fz_n: f64,
    pressure_kpa: f64,
    width_mm: f64,
    p: &CorneringParams,
) -> f64 {
    let shape = (2.0 * (fz_n / (p.p2 * p.fz0_n)).atan()).sin();
    p.p1_per_rad
        * p.fz0_n
        * shape
        * (pressure_kpa / p.pressure_ref_kpa).powf(p.pressure_exponent)
        * (width_mm / p.width_ref_mm).powf(p.width_exponent)
}

/// Cornering stiffness of one axle [N/rad]: `tyre_count` identical tyres sharing `axle_load_n`
/// \[N\] equally, each at its own load (so twin tyres at half the load each are relatively stiffer,
/// the degressive law). `tyre_count` >= 1.
pub fn axle_cornering_stiffness_n_per_rad(
    axle_load_n: f64,
    tyre_count: u32,
    pressure_kpa: f64,
    width_mm: f64,
    params: &CorneringParams,
) -> Result<f64> {
    if tyre_count == 0 {
        return Err(Error::invalid("axle.tyre_count", "must be at least 1"));
    }
    let n = f64::from(tyre_count);
    Ok(n * cornering_stiffness_n_per_rad(axle_load_n / n, pressure_kpa, width_mm, params)?)
}

// ---------------------------------------------------------------------------------------------
// Longitudinal slip stiffness
// ---------------------------------------------------------------------------------------------

/// Coefficients of the longitudinal slip stiffness `Cx = k · Fz · (p/p_ref)^a_p` [N per unit
/// slip] (docs/PHYSICS-NOTES.md §6.2).
///
/// Default `k = 10` per unit slip \[U\]: the sources span 6.3 (Goodyear MF, 6.5 bar) to 17.7
/// (TMeasy truck guess) × Fz; 10 is close to their geometric mean (10.6). Default `a_p = −0.37`:
/// the Goodyear fits give 6.3 / 7.1 / 8.6 × Fz at 6.5 / 4.8 / 2.7 bar (at each pressure's
/// nominal load), i.e. exponents −0.39 and −0.35 [D from V1 data]. Reference pressure 900 kPa.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SlipStiffnessParams {
    /// Slip stiffness per unit vertical load at the reference pressure [1 per unit slip], > 0.
    pub coefficient_per_unit_slip: f64,
    /// Reference inflation pressure \[kPa\], > 0.
    pub pressure_ref_kpa: f64,
    /// Pressure exponent [-] (negative: lower pressure → stiffer per unit load).
    pub pressure_exponent: f64,
}

impl Default for SlipStiffnessParams {
    fn default() -> Self {
        Self {
            coefficient_per_unit_slip: 10.0,
            pressure_ref_kpa: 900.0,
            pressure_exponent: -0.37,
        }
    }
}

/// Longitudinal slip stiffness of one tyre [N per unit slip] at vertical load `fz_n` \[N\] >= 0
/// and pressure \[kPa\] > 0 (see [`SlipStiffnessParams`]).
pub fn longitudinal_slip_stiffness_n(
    fz_n: f64,
    pressure_kpa: f64,
    params: &SlipStiffnessParams,
) -> Result<f64> {
    check_non_negative("tyre.load_n", fz_n)?;
    check_positive("tyre.pressure_kpa", pressure_kpa)?;
    check_positive(
        "slip_stiffness.coefficient_per_unit_slip",
        params.coefficient_per_unit_slip,
    )?;
    check_positive("slip_stiffness.pressure_ref_kpa", params.pressure_ref_kpa)?;
    check_finite("slip_stiffness.pressure_exponent", params.pressure_exponent)?;
    Ok(longitudinal_slip_stiffness_unchecked(
        fz_n,
        pressure_kpa,
        params,
    ))
}

/// [`longitudinal_slip_stiffness_n`] for checked inputs (the evaluation path).
pub(crate) fn longitudinal_slip_stiffness_unchecked(
    fz_n: f64,
    pressure_kpa: f64,
    params: &SlipStiffnessParams,
) -> f64 {
    params.coefficient_per_unit_slip
        * fz_n
        * (pressure_kpa / params.pressure_ref_kpa).powf(params.pressure_exponent)
}

// ---------------------------------------------------------------------------------------------
// Peak friction
// ---------------------------------------------------------------------------------------------

/// Road surface state for peak friction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Surface {
    /// Dry asphalt (default).
    #[default]
    Dry,
    /// Wet asphalt (water film, no standing water).
    Wet,
    /// Packed snow.
    Snow,
    /// Ice.
    Ice,
}

/// Coefficients of the peak-friction law
/// `μ = μ0(surface) · max(1 − k·(Fz/Fz0 − 1), floor) · tread(surface, d)`.
///
/// - `mu0_dry = 0.80`: dry asphalt, truck tyres 0.75–0.9 [V2, docs/PHYSICS-NOTES.md §6.3]; TMeasy's
///   default μ0 is 0.8.
/// - `mu0_wet = 0.50`: wet asphalt with full tread, for a tyre of wet-grip class C (the
///   label's wet-grip index scales it, see `data/README.md`): truck values 0.5–0.55 and car
///   tables 0.45–0.65 (flag \[U\] for trucks).
/// - `mu0_snow = 0.25`, `mu0_ice = 0.08`: packed snow 0.20–0.40, ice 0.05–0.15 in friction
///   tables (flag \[U\] for truck tyres; `data/README.md`).
/// - `load_sensitivity = 0.15` per Fz0: TMeasy truck guess μx 0.885 at pn and 0.748 at 2pn
///   gives 0.155 [V1, §6.3].
/// - `fz0_n = 30 kN` nominal load.
/// - floor 0.5 of the load factor (reached only above Fz = (1 + 0.5/k)·Fz0 ≈ 4.3·Fz0 with the
///   defaults) keeps μ positive for any load.
/// - tread: wet grip falls as the tread wears (MIRA/BRMA 2003 \[V1\]); no quantitative law was
///   found \[U\], so wet μ is scaled by `1 − wet_worn_loss · (1 − min(d/d_ref, 1))`, default loss
///   0.3 at d = 0 and d_ref = 8 mm (full wet grip at 8 mm and deeper). Dry: no tread effect (dry
///   grip changes little with wear \[U\]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrictionParams {
    /// Peak friction on dry asphalt at Fz0 [-], > 0.
    pub mu0_dry: f64,
    /// Peak friction on wet asphalt at Fz0 with full tread [-], > 0.
    pub mu0_wet: f64,
    /// Load sensitivity k [-] (relative fall of μ per Fz0 of extra load), >= 0.
    pub load_sensitivity: f64,
    /// Nominal load Fz0 \[N\], > 0.
    pub fz0_n: f64,
    /// Groove depth from which wet grip is complete \[mm\], > 0.
    pub wet_groove_ref_mm: f64,
    /// Relative wet grip lost at zero groove depth [-], in [0, 1).
    pub wet_worn_loss: f64,
    /// Peak friction on packed snow at Fz0 [-], > 0.
    pub mu0_snow: f64,
    /// Peak friction on ice at Fz0 [-], > 0.
    pub mu0_ice: f64,
}

impl Default for FrictionParams {
    fn default() -> Self {
        Self {
            mu0_dry: 0.80,
            mu0_wet: 0.50,
            load_sensitivity: 0.15,
            fz0_n: 30_000.0,
            wet_groove_ref_mm: 8.0,
            wet_worn_loss: 0.3,
            mu0_snow: 0.25,
            mu0_ice: 0.08,
        }
    }
}

impl FrictionParams {
    /// Check every coefficient.
    pub fn validate(&self) -> Result<()> {
        check_positive("friction.mu0_dry", self.mu0_dry)?;
        check_positive("friction.mu0_wet", self.mu0_wet)?;
        check_non_negative("friction.load_sensitivity", self.load_sensitivity)?;
        check_positive("friction.fz0_n", self.fz0_n)?;
        check_positive("friction.mu0_snow", self.mu0_snow)?;
        check_positive("friction.mu0_ice", self.mu0_ice)?;
        check_positive("friction.wet_groove_ref_mm", self.wet_groove_ref_mm)?;
        if !(self.wet_worn_loss.is_finite() && (0.0..1.0).contains(&self.wet_worn_loss)) {
            return Err(Error::invalid(
                "friction.wet_worn_loss",
                format!("must be in [0, 1), got {}", self.wet_worn_loss),
            ));
        }
        Ok(())
    }
}

/// Lowest value of the load factor `1 − k·(Fz/Fz0 − 1)` (see [`FrictionParams`]).
pub const FRICTION_LOAD_FACTOR_FLOOR: f64 = 0.5;

/// Peak friction coefficient μ [-] of one tyre at vertical load `fz_n` \[N\] >= 0, groove depth
/// `groove_mm` \[mm\] >= 0, on `surface` (law and sources in [`FrictionParams`]).
pub fn peak_friction(
    fz_n: f64,
    groove_mm: f64,
    surface: Surface,
    params: &FrictionParams,
) -> Result<f64> {
    check_non_negative("tyre.load_n", fz_n)?;
    check_non_negative("tyre.groove_mm", groove_mm)?;
    params.validate()?;
    Ok(peak_friction_unchecked(fz_n, groove_mm, surface, params))
}

/// [`peak_friction`] without the checks (inputs already validated by the caller).
pub(crate) fn peak_friction_unchecked(
    fz_n: f64,
    groove_mm: f64,
    surface: Surface,
    p: &FrictionParams,
) -> f64 {
    let load = (1.0 - p.load_sensitivity * (fz_n / p.fz0_n - 1.0)).max(FRICTION_LOAD_FACTOR_FLOOR);
    match surface {
        Surface::Dry => p.mu0_dry * load,
        Surface::Wet => {
            let worn = 1.0 - (groove_mm / p.wet_groove_ref_mm).min(1.0);
            p.mu0_wet * load * (1.0 - p.wet_worn_loss * worn)
        }
        Surface::Snow => p.mu0_snow * load,
        Surface::Ice => p.mu0_ice * load,
    }
}

fn check_finite(field: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn rhyne_matches_physics_notes_table() {
        // docs/PHYSICS-NOTES.md §4 table (D): 315/80R22.5 (D 1075.5) 1.073/1.312/1.472 MN/m at
        // 650/800/900 kPa; 385/65R22.5 (D 1072) 1.180 MN/m at 650 kPa.
        let p = VerticalStiffnessParams::default();
        for (pk, w, d, want) in [
            (650.0, 315.0, 1075.5, 1.073e6),
            (800.0, 315.0, 1075.5, 1.312e6),
            (900.0, 315.0, 1075.5, 1.472e6),
            (650.0, 385.0, 1072.0, 1.180e6),
            (900.0, 295.0, 1043.5, 1.405e6),
        ] {
            let k = vertical_stiffness_n_per_m(pk, w, d, &p).unwrap();
            assert_relative_eq!(k, want, max_relative = 1e-3);
        }
        let half = VerticalStiffnessParams {
            calibration_factor: 0.5,
        };
        let k1 = vertical_stiffness_n_per_m(800.0, 315.0, 1075.5, &p).unwrap();
        let k2 = vertical_stiffness_n_per_m(800.0, 315.0, 1075.5, &half).unwrap();
        assert_relative_eq!(k2, 0.5 * k1, max_relative = 1e-14);
    }

    #[test]
    fn vertical_stiffness_rejects_bad_input() {
        let p = VerticalStiffnessParams::default();
        assert!(matches!(
            vertical_stiffness_n_per_m(0.0, 315.0, 1075.0, &p),
            Err(Error::Invalid { field, .. }) if field == "tyre.pressure_kpa"
        ));
        assert!(vertical_stiffness_n_per_m(800.0, f64::NAN, 1075.0, &p).is_err());
        assert!(vertical_stiffness_n_per_m(800.0, 315.0, -1.0, &p).is_err());
    }

    #[test]
    fn cornering_default_reproduces_goodyear_shape_and_nominal_coefficient() {
        let p = CorneringParams::default();
        // At the reference pressure/width and Fz0 the coefficient is the documented 6.0 /rad.
        let c0 = cornering_stiffness_n_per_rad(30_000.0, 900.0, 315.0, &p).unwrap();
        assert_relative_eq!(c0 / 30_000.0, 6.0, max_relative = 2e-3);
        // Shape ratios of the Goodyear 6.5-bar fit (docs/PHYSICS-NOTES.md §6.1): Ky(0.5·Fz0)/Ky(Fz0) =
        // 111.6/199.4 and Ky(1.5·Fz0)/Ky(Fz0) = 254.0/199.4.
        let lo = cornering_stiffness_n_per_rad(15_000.0, 900.0, 315.0, &p).unwrap();
        let hi = cornering_stiffness_n_per_rad(45_000.0, 900.0, 315.0, &p).unwrap();
        assert_relative_eq!(lo / c0, 111.6 / 199.4, max_relative = 2e-3);
        assert_relative_eq!(hi / c0, 254.0 / 199.4, max_relative = 2e-3);
        // Directions: softer → stiffer (a_p < 0), wider → stiffer.
        let soft = cornering_stiffness_n_per_rad(30_000.0, 700.0, 315.0, &p).unwrap();
        let wide = cornering_stiffness_n_per_rad(30_000.0, 900.0, 385.0, &p).unwrap();
        assert!(soft > c0 && wide > c0);
        assert_relative_eq!(
            soft / c0,
            (700.0f64 / 900.0).powf(-0.4),
            max_relative = 1e-12
        );
    }

    #[test]
    fn axle_stiffness_is_tyres_times_tyre_at_shared_load() {
        let p = CorneringParams::default();
        let one = cornering_stiffness_n_per_rad(20_000.0, 850.0, 315.0, &p).unwrap();
        let axle = axle_cornering_stiffness_n_per_rad(80_000.0, 4, 850.0, 315.0, &p).unwrap();
        assert_relative_eq!(axle, 4.0 * one, max_relative = 1e-14);
        assert!(axle_cornering_stiffness_n_per_rad(1.0, 0, 850.0, 315.0, &p).is_err());
    }

    #[test]
    fn slip_stiffness_law() {
        let p = SlipStiffnessParams::default();
        assert_relative_eq!(
            longitudinal_slip_stiffness_n(30_000.0, 900.0, &p).unwrap(),
            300_000.0,
            max_relative = 1e-14
        );
        let soft = longitudinal_slip_stiffness_n(30_000.0, 450.0, &p).unwrap();
        assert_relative_eq!(soft, 300_000.0 * 2f64.powf(0.37), max_relative = 1e-12);
        assert!(longitudinal_slip_stiffness_n(-1.0, 900.0, &p).is_err());
    }

    #[test]
    fn friction_load_tread_surface() {
        let p = FrictionParams::default();
        let at = |fz, d, s| peak_friction(fz, d, s, &p).unwrap();
        assert_relative_eq!(at(30_000.0, 10.0, Surface::Dry), 0.8, max_relative = 1e-14);
        // Twice the nominal load: 0.8·(1 − 0.15).
        assert_relative_eq!(at(60_000.0, 10.0, Surface::Dry), 0.68, max_relative = 1e-14);
        // Dry: no tread effect. Wet: full grip from 8 mm, 30 % lost at 0 mm, linear between.
        assert_eq!(
            at(30_000.0, 0.0, Surface::Dry),
            at(30_000.0, 15.0, Surface::Dry)
        );
        assert_relative_eq!(at(30_000.0, 12.0, Surface::Wet), 0.5, max_relative = 1e-14);
        assert_relative_eq!(at(30_000.0, 0.0, Surface::Wet), 0.35, max_relative = 1e-14);
        assert_relative_eq!(at(30_000.0, 4.0, Surface::Wet), 0.425, max_relative = 1e-14);
        // Floor keeps μ positive at absurd loads.
        assert_relative_eq!(at(1e7, 10.0, Surface::Dry), 0.4, max_relative = 1e-14);
        assert!(peak_friction(1.0, -1.0, Surface::Dry, &p).is_err());
        let bad = FrictionParams {
            wet_worn_loss: 1.0,
            ..p
        };
        assert!(peak_friction(1.0, 1.0, Surface::Wet, &bad).is_err());
    }

    #[test]
    fn surface_serde_is_lowercase() {
        assert_eq!(serde_json::to_string(&Surface::Wet).unwrap(), "\"wet\"");
        let s: Surface = serde_json::from_str("\"dry\"").unwrap();
        assert_eq!(s, Surface::Dry);
    }
}
