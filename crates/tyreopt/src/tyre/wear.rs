//! Tyre wear: the thesis's Schallamach-type slip-squared law (eqs 25, 26, 28), combined slip
//! (eqs 13–16) extended with road curvature, integration along the road, tyre life and the
//! calibration of the wear constant.
//!
//! # The law
//!
//! Thesis eq 28 (front tyre; we apply it to every tyre):
//!
//! ```text
//! wear [mm/m] = K · c_slip² · C · (1 + α·(T_s − T∞) + β·σ) / 10⁶
//! ```
//!
//! - `c_slip² · C` is the frictional energy dissipated per metre rolled [J/m = N]: for small slip
//!   the force is F = C·s and the power per unit speed is F·s = C·s² (Schallamach & Turner 1960,
//!   Grosch & Schallamach 1961; docs/PHYSICS-NOTES.md §7 [V2 for the form]). The thesis uses one stiffness
//!   (its "C_x", which its NOTATIONS call the axle cornering stiffness) for both slip directions.
//!   We use each direction's own stiffness, the same energy argument applied per direction:
//!
//!   ```text
//!   E' = C_x·s_x² + C_α·(s_y,toe² + s_y,curve²)      [N]   per tyre
//!   ```
//!
//!   with C_x the tyre's longitudinal slip stiffness [N per unit slip] and C_α its cornering
//!   stiffness [N/rad]. When C_x = C_α = C this is exactly eq 28's `c_slip²·C`
//!   ([`wear_rate_eq28_mm_per_m`] is the literal form; a test checks they agree).
//! - K, the wear constant [nm of tread depth per J of slip energy]: the `/10⁶` of eq 28 turns
//!   K [nm/J] × E' [J/m] into mm/m. Linear: wear ∝ K exactly (see [`calibrate_wear_constant`]).
//! - α, temperature coefficient [1/K]; T_s from eq 27 ([`super::temperature`]); the reference is
//!   T∞ (eq 28) unless `reference_temperature_c` sets a fixed t0 (eq 25).
//! - β·σ, the pattern/groove term: eq 25's `c·d`, with σ = the current groove depth \[mm\] and
//!   β [1/mm] (deeper, more flexible tread blocks wear faster).
//!
//! # Slips (thesis eqs 13–16, plus curvature)
//!
//! - longitudinal s_x = F_x / C_x (eq 13), F_x the tyre's longitudinal force \[N\] (front:
//!   its rolling resistance; rear: its traction share);
//! - toe s_y,toe = tan(toe) (eq 14), toe in degrees; rear toe = front toe / 4 by default
//!   ([`REAR_TOE_FRACTION`], thesis 3.2.1);
//! - curvature: in steady cornering each axle carries the lateral force
//!   F_y = (F_z,axle / g)·v²·κ (moment balance about the centre of gravity), so the lateral slip
//!   is s_y,curve = F_y / C_α,axle ([`axle_cornering_force_n`], [`curve_lateral_slip`]);
//! - the toe slip of the left and right wheel has opposite sign while the curve slip has the same
//!   sign on both, so averaged over the axle the squares add: ((t+s)² + (t−s)²)/2 = t² + s².
//!   Hence c_slip = sqrt(s_x² + s_y,toe² + s_y,curve²) ([`combined_slip`]; eqs 15–16 when κ = 0).
//!
//! # Default constants and where the thesis's own figures sit
//!
//! No numeric abradability was verified (docs/PHYSICS-NOTES.md §7 \[U\]), so K is calibrated to a fleet
//! mileage target instead: a long-haul steer tyre lasting about 200 000 km on 14 mm of usable
//! tread (the band 150 000–300 000 km for 14–16 mm is an assumption, docs/PHYSICS-NOTES.md §7 \[U\]).
//! That is 14 mm / 2e5 km = 7.0e-5 mm/km = 7.0e-8 mm/m.
//!
//! The thesis's Table 3 front wear, 0.02427 mm/100 km = 2.427e-4 mm/km, means a life of
//! 15.8 mm / 2.427e-4 mm/km ≈ 65 100 km (≈ 65 800 km with 0.024) — about 2.3–4.6× *shorter*
//! than that fleet band (not slower: it is the same order of magnitude). Its constants came from
//! 1960s papers and its slips from unknown toe and stiffness values, so its absolute wear cannot
//! be trusted either way; we calibrate K instead, and the thesis's *cost arithmetic* (eq 32) is
//! reproduced separately in [`crate::cost`].
//!
//! Default K = 0.00704 nm/J, calibrated: `tyreopt wear calibrate --target-life-km 200000` on the
//! default scenario (Tyre 1, 315/70 R22.5 at 800 kPa, default truck, VECTO LongHaul at full liquid
//! load, with the mission's default 0.3 m/s² r.m.s. lateral acceleration) gives the steer tyre a
//! 200 000 km life to 3 mm (the target is an assumption, docs/PHYSICS-NOTES.md §7: 150 000–300 000 km).
//! The drive tyres then last about 189 000 km on the same mission (with braking shared by axle
//! load and the rear contact-patch force of the drive loop's docs).
//!
//! The straight-road hand estimate below gives 0.064, eight times more, because on a straight
//! road only toe slip wears the steer tyre, while on real roads cornering dominates:
//! LongHaul steer tyre, 7 t front axle → F_z = 7000·9.80665/2 =
//! 34 323 N per tyre; 315/70R22.5 at 800 kPa, 80 km/h, straight road; C_x = 12·F_z (middle of
//! docs/PHYSICS-NOTES.md §6.2's 6–18·F_z) = 411 879 N; C_α = 6.5·F_z /rad (docs/PHYSICS-NOTES.md §6.1) =
//! 223 101 N/rad; F_x = rolling resistance 0.005·F_z = 171.6 N → s_x = 4.17e-4; toe 0.1° →
//! s_y = 1.7453e-3. E' = 171.6²/411 879 + 223 101·1.7453e-3² = 0.0715 + 0.6796 = 0.751 N.
//! Eq 27 gives T_s − T∞ = 35.7 K at that load; with α = 0.01/K and β = 0.01/mm at a mean-over-life
//! groove depth of 9 mm the factor is 1 + 0.357 + 0.09 = 1.447. So
//! K = 7.0e-8 mm/m · 10⁶ / (0.751 N · 1.447) = 0.0644 nm/J (a straight road's value).
//!
//! # Per-step use (the drive loop)
//!
//! Build one [`WearModel`] per tyre position (per axle) and mission with [`WearModel::new`]
//! (validated; everything that depends on the tyre, its load, pressure, toe and ambient is
//! precomputed). Per step call [`WearModel::rate`]`(speed_mps, f_x_n, curvature_per_m)` — no
//! allocation, one `powf`, a few multiplications — and feed `wear_mm_per_m` with the step length
//! into a [`WearAccumulator`]. At the end: [`WearAccumulator::mm_per_100km`] and [`tyre_life_km`].

use serde::{Deserialize, Serialize};

use super::temperature::{SurfaceTemperatureModel, TemperatureParams, TyreThermalGeometry};
use crate::error::{Error, Result, check_non_negative, check_positive, check_range};
use crate::units::G;

/// Rear toe as a fraction of front toe (thesis 3.2.1: "toe_r is assumed to one fourth of toe_f").
pub const REAR_TOE_FRACTION: f64 = 0.25;

/// Wear-law constants of eq 28. Defaults: see the module docs (K is a hand estimate to be
/// calibrated; α and β are assumptions \[U\]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WearParams {
    /// K, wear constant [nm of tread depth per J of slip energy], ≥ 0 (default 0.00704,
    /// calibrated to a 200 000 km steer-tyre life on the default LongHaul scenario; see the
    /// module docs).
    pub wear_constant_k_nm_per_j: f64,
    /// α, temperature coefficient of wear [1/K], ≥ 0 (default 0.01, assumption \[U\]).
    pub temperature_coefficient_per_k: f64,
    /// β, pattern (groove) coefficient [1/mm], multiplies σ = groove depth \[mm\]; ≥ 0
    /// (default 0.01, assumption \[U\]).
    pub pattern_coefficient_per_mm: f64,
    /// Reference temperature of the α term [°C]: `None` = the ambient T∞ (thesis eq 28, default);
    /// `Some(t0)` = a fixed t0 (eq 25), valid −60…+200 °C. The whole correction factor is
    /// floored at 0 so a cold tyre never "un-wears".
    pub reference_temperature_c: Option<f64>,
}

impl Default for WearParams {
    fn default() -> Self {
        Self {
            wear_constant_k_nm_per_j: 0.00704,
            temperature_coefficient_per_k: 0.01,
            pattern_coefficient_per_mm: 0.01,
            reference_temperature_c: None,
        }
    }
}

impl WearParams {
    /// Check the constants; errors name `wear.<field>`.
    pub fn validate(&self) -> Result<()> {
        self.validate_at("wear")
    }

    /// Check the constants; errors name `<prefix>.<field>`.
    pub fn validate_at(&self, prefix: &str) -> Result<()> {
        at(
            prefix,
            check_non_negative("wear_constant_k_nm_per_j", self.wear_constant_k_nm_per_j),
        )?;
        at(
            prefix,
            check_non_negative(
                "temperature_coefficient_per_k",
                self.temperature_coefficient_per_k,
            ),
        )?;
        at(
            prefix,
            check_non_negative(
                "pattern_coefficient_per_mm",
                self.pattern_coefficient_per_mm,
            ),
        )?;
        if let Some(t0) = self.reference_temperature_c {
            at(
                prefix,
                check_range("reference_temperature_c", t0, -60.0, 200.0),
            )?;
        }
        Ok(())
    }
}

/// Toe slip s_y = tan(toe) [–] for `toe_deg` \[deg\] (thesis eq 14).
#[inline]
pub fn toe_slip(toe_deg: f64) -> f64 {
    toe_deg.to_radians().tan()
}

/// The thesis's default rear toe \[deg\]: front toe × 1/4 (thesis 3.2.1).
#[inline]
pub fn rear_toe_deg(front_toe_deg: f64) -> f64 {
    front_toe_deg * REAR_TOE_FRACTION
}

/// Longitudinal slip s_x = F_x / C_x [–] (thesis eq 13), `f_x_n` \[N\], `c_x_n` [N per unit slip] > 0.
#[inline]
pub fn longitudinal_slip(f_x_n: f64, c_x_n: f64) -> f64 {
    f_x_n / c_x_n
}

/// Steady-state lateral force an axle carries in a curve \[N\]: F_y = (F_z,axle / g)·v²·|κ|, with
/// `axle_load_n` the axle's static vertical load \[N\], `speed_mps` [m/s], `curvature_per_m` κ
/// [1/m] (sign ignored). From the moment balance about the centre of gravity, each axle carries
/// the centripetal force of its static load share.
#[inline]
pub fn axle_cornering_force_n(axle_load_n: f64, speed_mps: f64, curvature_per_m: f64) -> f64 {
    axle_load_n / G * speed_mps * speed_mps * curvature_per_m.abs()
}

/// Lateral slip needed to carry `lateral_force_n` \[N\] on an axle of cornering stiffness
/// `cornering_stiffness_n_per_rad` [N/rad] > 0 (linear range): s_y,curve = F_y / C_α \[rad\].
#[inline]
pub fn curve_lateral_slip(lateral_force_n: f64, cornering_stiffness_n_per_rad: f64) -> f64 {
    lateral_force_n / cornering_stiffness_n_per_rad
}

/// Combined slip c = sqrt(s_x² + s_y,toe² + s_y,curve²) [–] (thesis eqs 15–16, plus curvature;
/// see the module docs for why the squares add).
#[inline]
pub fn combined_slip(s_x: f64, s_y_toe: f64, s_y_curve: f64) -> f64 {
    (s_x * s_x + s_y_toe * s_y_toe + s_y_curve * s_y_curve).sqrt()
}

/// Thesis eq 28 literally: K·c²·C·(1 + α·ΔT + β·σ)/10⁶ [mm/m], with `combined_slip` c [–],
/// `stiffness_n` C [N per unit slip], `temperature_above_reference_k` ΔT = T_s − T_ref \[K\],
/// `groove_depth_mm` σ \[mm\]. The correction factor is floored at 0. Unchecked.
#[inline]
pub fn wear_rate_eq28_mm_per_m(
    params: &WearParams,
    combined_slip: f64,
    stiffness_n: f64,
    temperature_above_reference_k: f64,
    groove_depth_mm: f64,
) -> f64 {
    let factor = correction_factor(params, temperature_above_reference_k, groove_depth_mm);
    params.wear_constant_k_nm_per_j * combined_slip * combined_slip * stiffness_n * factor / 1.0e6
}

#[inline]
fn correction_factor(params: &WearParams, above_reference_k: f64, groove_depth_mm: f64) -> f64 {
    (1.0 + params.temperature_coefficient_per_k * above_reference_k
        + params.pattern_coefficient_per_mm * groove_depth_mm)
        .max(0.0)
}

/// Slip energy per metre rolled, per tyre [N = J/m]: E' = C_x·s_x² + C_α·(s_y,toe² + s_y,curve²).
/// Stiffnesses in N per unit slip and N/rad. Unchecked.
#[inline]
pub fn slip_energy_n(
    c_x_n: f64,
    s_x: f64,
    c_alpha_n_per_rad: f64,
    s_y_toe: f64,
    s_y_curve: f64,
) -> f64 {
    c_x_n * s_x * s_x + c_alpha_n_per_rad * (s_y_toe * s_y_toe + s_y_curve * s_y_curve)
}

/// What [`WearModel::new`] needs about one tyre in one mission (per tyre, not per axle).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WearOperatingPoint {
    /// Vertical load on this tyre \[N\], > 0.
    pub load_n: f64,
    /// Inflation pressure \[kPa\], > 0.
    pub pressure_kpa: f64,
    /// Current groove (tread) depth σ \[mm\], ≥ 0 (for a life estimate from new, use the mean over
    /// life, (new + minimum)/2).
    pub groove_depth_mm: f64,
    /// Longitudinal slip stiffness C_x of this tyre [N per unit slip], > 0.
    pub c_x_n_per_slip: f64,
    /// Cornering stiffness C_α of this tyre [N/rad], > 0.
    pub c_alpha_n_per_rad: f64,
    /// Toe angle of this axle \[deg\], −2…2 (rear: [`rear_toe_deg`] of the front by default).
    pub toe_deg: f64,
    /// Ambient temperature T∞ [°C], −60…60.
    pub ambient_c: f64,
    /// Scrub of a non-steered multi-axle group \[m²\], ≥ 0: σ²·(1 + σ²/L_c²), with σ² the
    /// group's axle-position variance and L_c the distance from the steer axle or kingpin to the
    /// group's centre (docs/MULTI-AXLE.md §2); its tyres then slip laterally by a mean square
    /// of this × κ² in a curve of curvature κ. 0 for a single axle.
    #[serde(default)]
    pub group_scrub_m2: f64,
}

/// A group's scrub \[m²\] (see [`WearOperatingPoint::group_scrub_m2`]) for `axles` equally
/// loaded axles `spacing_m` apart whose centre is `centre_x_m` behind the steer axle or kingpin:
/// σ² = spacing²·(n² − 1)/12 (0, s²/4, 2s²/3 for 1, 2, 3 axles).
pub fn group_scrub_m2(axles: u32, spacing_m: f64, centre_x_m: f64) -> f64 {
    let n = f64::from(axles);
    let var = spacing_m * spacing_m * (n * n - 1.0) / 12.0;
    var * (1.0 + var / (centre_x_m * centre_x_m))
}

/// One step's wear result for one tyre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WearRate {
    /// Tread depth worn per metre rolled [mm/m].
    pub wear_mm_per_m: f64,
    /// Surface temperature T_s from eq 27 [°C].
    pub surface_temp_c: f64,
    /// Combined slip c [–].
    pub combined_slip: f64,
}

/// Eqs 13–16, 27 and 28 prepared for one tyre at one load: everything that does not change per
/// step is precomputed. Build with [`WearModel::new`], call [`WearModel::rate`] per step.
///
/// ```
/// use tyreopt::tyre::temperature::{TemperatureParams, TyreThermalGeometry};
/// use tyreopt::tyre::wear::{WearAccumulator, WearModel, WearOperatingPoint, WearParams, tyre_life_km};
/// # fn main() -> tyreopt::Result<()> {
/// let geometry = TyreThermalGeometry::from_tyre_dimensions(1012.5, 315.0, 22.5)?; // 315/70R22.5
/// let fz = 34_323.0; // 7 t steer axle, per tyre [N]
/// let op = WearOperatingPoint {
///     load_n: fz, pressure_kpa: 800.0, groove_depth_mm: 9.0,
///     c_x_n_per_slip: 12.0 * fz, c_alpha_n_per_rad: 6.5 * fz, toe_deg: 0.1, ambient_c: 20.0,
///     group_scrub_m2: 0.0,
/// };
/// // the straight-road hand estimate of K (module docs)
/// let k = WearParams { wear_constant_k_nm_per_j: 0.064, ..WearParams::default() };
/// let model = WearModel::new(&k, &TemperatureParams::default(), &geometry, &op)?;
/// let mut acc = WearAccumulator::default();
/// for _ in 0..1000 {
///     // speed [m/s], this tyre's longitudinal force [N], road curvature [1/m]; step 100 m
///     acc.add(model.rate(22.2, 0.005 * fz, 0.0).wear_mm_per_m, 100.0);
/// }
/// let life_km = tyre_life_km(16.0, 2.0, acc.mm_per_100km().unwrap())?.unwrap();
/// assert!((150_000.0..300_000.0).contains(&life_km));
/// # Ok(())
/// # }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WearModel {
    /// K·10⁻⁶ [mm/J].
    k_mm_per_j: f64,
    alpha_per_k: f64,
    /// 1 + β·σ + α·(T∞ − T_ref) [–].
    base_factor: f64,
    c_x_n: f64,
    c_alpha_n_per_rad: f64,
    /// tan²(toe) [–].
    toe_slip_sq: f64,
    /// (F_z/g)/C_α [rad·s²/m]: s_y,curve = this · v²·|κ|.
    curve_slip_per_v2k: f64,
    /// Group scrub \[m²\]: mean-square scrub slip = this · κ².
    scrub_m2: f64,
    ambient_c: f64,
    temperature: SurfaceTemperatureModel,
}

impl WearModel {
    /// Validate the constants, the geometry-derived temperature model and the operating point,
    /// and precompute. Errors name the field (`wear.*`, `temperature.*`, or the operating-point
    /// field).
    pub fn new(
        params: &WearParams,
        temperature: &TemperatureParams,
        geometry: &TyreThermalGeometry,
        op: &WearOperatingPoint,
    ) -> Result<Self> {
        params.validate()?;
        check_positive("load_n", op.load_n)?;
        check_non_negative("groove_depth_mm", op.groove_depth_mm)?;
        check_positive("c_x_n_per_slip", op.c_x_n_per_slip)?;
        check_positive("c_alpha_n_per_rad", op.c_alpha_n_per_rad)?;
        check_range("toe_deg", op.toe_deg, -2.0, 2.0)?;
        check_range("ambient_c", op.ambient_c, -60.0, 60.0)?;
        check_range("group_scrub_m2", op.group_scrub_m2, 0.0, 25.0)?;
        SurfaceTemperatureModel::new(temperature, geometry, op.load_n, op.pressure_kpa)?;
        Ok(Self::new_unchecked(params, temperature, geometry, op))
    }

    /// [`WearModel::new`] for parameters and an operating point built from validated specs
    /// (the evaluation path: the tyre's constants were checked when it was loaded, the loads,
    /// stiffnesses and toe come from checked specs), so nothing is checked again.
    pub(crate) fn new_unchecked(
        params: &WearParams,
        temperature: &TemperatureParams,
        geometry: &TyreThermalGeometry,
        op: &WearOperatingPoint,
    ) -> Self {
        let temperature = SurfaceTemperatureModel::new_unchecked(
            temperature,
            geometry,
            op.load_n,
            op.pressure_kpa,
        );
        let reference_offset = match params.reference_temperature_c {
            None => 0.0,
            Some(t0) => op.ambient_c - t0,
        };
        let toe = toe_slip(op.toe_deg);
        Self {
            k_mm_per_j: params.wear_constant_k_nm_per_j * 1.0e-6,
            alpha_per_k: params.temperature_coefficient_per_k,
            base_factor: 1.0
                + params.pattern_coefficient_per_mm * op.groove_depth_mm
                + params.temperature_coefficient_per_k * reference_offset,
            c_x_n: op.c_x_n_per_slip,
            c_alpha_n_per_rad: op.c_alpha_n_per_rad,
            toe_slip_sq: toe * toe,
            curve_slip_per_v2k: op.load_n / G / op.c_alpha_n_per_rad,
            scrub_m2: op.group_scrub_m2,
            ambient_c: op.ambient_c,
            temperature,
        }
    }

    /// Wear rate, surface temperature and combined slip at one step: `speed_mps` [m/s] ≥ 0,
    /// `f_x_n` this tyre's longitudinal force \[N\] (sign ignored), `curvature_per_m` the road's
    /// curvature κ [1/m] (sign ignored). Not validated (internal, per step).
    #[inline]
    pub fn rate(&self, speed_mps: f64, f_x_n: f64, curvature_per_m: f64) -> WearRate {
        let (kf, rise) = self.speed_terms(speed_mps);
        self.rate_from_terms(speed_mps, f_x_n, curvature_per_m, kf, rise)
    }

    /// The speed-only part of [`WearModel::rate`]: (K·10⁻⁶·temperature/pattern factor [mm/J],
    /// surface temperature rise \[K\]). The drive loop tabulates these over speed once per
    /// fitment so the per-step cost has no `powf`.
    #[inline]
    pub fn speed_terms(&self, speed_mps: f64) -> (f64, f64) {
        let rise_k = self.temperature.rise_k(speed_mps);
        let factor = (self.base_factor + self.alpha_per_k * rise_k).max(0.0);
        (self.k_mm_per_j * factor, rise_k)
    }

    /// [`WearModel::rate`] from precomputed [`WearModel::speed_terms`].
    #[inline]
    pub fn rate_from_terms(
        &self,
        speed_mps: f64,
        f_x_n: f64,
        curvature_per_m: f64,
        k_factor_mm_per_j: f64,
        rise_k: f64,
    ) -> WearRate {
        let (s_x, s_y_sq, energy_n) = self.slip_energy(speed_mps, f_x_n, curvature_per_m);
        WearRate {
            wear_mm_per_m: k_factor_mm_per_j * energy_n,
            surface_temp_c: self.ambient_c + rise_k,
            combined_slip: (s_x * s_x + s_y_sq).sqrt(),
        }
    }
}

impl WearModel {
    /// (wear [mm/m], surface temperature [°C]) of [`WearModel::rate_from_terms`], without the
    /// combined slip (a square root only traces need). The same operations, so bit for bit
    /// the same values.
    #[inline(always)]
    pub fn wear_and_temperature(
        &self,
        speed_mps: f64,
        f_x_n: f64,
        curvature_per_m: f64,
        k_factor_mm_per_j: f64,
        rise_k: f64,
    ) -> (f64, f64) {
        let (_, _, energy_n) = self.slip_energy(speed_mps, f_x_n, curvature_per_m);
        (k_factor_mm_per_j * energy_n, self.ambient_c + rise_k)
    }

    /// The longitudinal part of [`WearModel::wear_and_temperature`]'s slip energy per metre
    /// per squared force, C_x·s_x²/F_x² = 1/C_x \[1/N\] (s_x = F_x/C_x): the energy of a
    /// tyre's force F_x \[N\] is F_x² times this.
    pub fn longitudinal_energy_per_force_sq(&self) -> f64 {
        1.0 / self.c_x_n
    }

    /// The lateral slip energy per metre as a polynomial in speed v \[m/s\] and curvature κ
    /// \[1/m\]: (toe \[N\], a [N·s⁴/m²], b [N·m²]) with energy = toe + a·v⁴·κ² + b·κ² (the
    /// sum of [`WearModel::lateral_energy_n`]'s parts), so sums over cells can be taken once.
    pub fn lateral_energy_coefficients(&self) -> (f64, f64, f64) {
        let c = self.c_alpha_n_per_rad;
        (
            c * self.toe_slip_sq,
            c * self.curve_slip_per_v2k * self.curve_slip_per_v2k,
            c * self.scrub_m2,
        )
    }

    /// Ambient temperature \[°C\] (the surface temperature is this plus the rise).
    pub fn ambient_c(&self) -> f64 {
        self.ambient_c
    }

    /// The lateral parts of the slip energy per metre \[N\] at a speed \[m/s\] and a road
    /// curvature \[1/m\]: (toe, curvature or lateral allowance); the longitudinal part is the rest.
    #[inline(always)]
    pub fn lateral_energy_n(&self, speed_mps: f64, curvature_per_m: f64) -> (f64, f64) {
        let s_curve = self.curve_slip_per_v2k * speed_mps * speed_mps * curvature_per_m.abs();
        let scrub = self.scrub_m2 * curvature_per_m * curvature_per_m;
        (
            self.c_alpha_n_per_rad * self.toe_slip_sq,
            self.c_alpha_n_per_rad * (s_curve * s_curve + scrub),
        )
    }

    /// (longitudinal slip [-], lateral slip² [-], slip energy per metre [N]) at a speed [m/s],
    /// a longitudinal force [N] and a road curvature [1/m] (eqs 13–16, 25).
    #[inline(always)]
    fn slip_energy(&self, speed_mps: f64, f_x_n: f64, curvature_per_m: f64) -> (f64, f64, f64) {
        let s_x = f_x_n / self.c_x_n;
        let s_curve = self.curve_slip_per_v2k * speed_mps * speed_mps * curvature_per_m.abs();
        let scrub = self.scrub_m2 * curvature_per_m * curvature_per_m;
        let s_y_sq = self.toe_slip_sq + s_curve * s_curve + scrub;
        let energy_n = self.c_x_n * s_x * s_x + self.c_alpha_n_per_rad * s_y_sq;
        (s_x, s_y_sq, energy_n)
    }
}

/// Running sum of wear along the road: Σ rate·Δs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WearAccumulator {
    /// Tread depth worn so far \[mm\].
    pub wear_mm: f64,
    /// Distance rolled so far \[m\].
    pub distance_m: f64,
}

impl WearAccumulator {
    /// Add one step: `wear_mm_per_m` [mm/m] over `step_m` \[m\] (rectangle rule at the step's rate).
    #[inline]
    pub fn add(&mut self, wear_mm_per_m: f64, step_m: f64) {
        self.wear_mm += wear_mm_per_m * step_m;
        self.distance_m += step_m;
    }

    /// Mean wear [mm/100 km], `None` before any distance was rolled.
    pub fn mm_per_100km(&self) -> Option<f64> {
        (self.distance_m > 0.0).then(|| self.wear_mm / self.distance_m * 1.0e5)
    }
}

/// Mean wear [mm/100 km] from `total_wear_mm` \[mm\] ≥ 0 over `distance_m` \[m\] > 0.
pub fn mm_per_100km(total_wear_mm: f64, distance_m: f64) -> Result<f64> {
    check_non_negative("total_wear_mm", total_wear_mm)?;
    check_positive("distance_m", distance_m)?;
    Ok(total_wear_mm / distance_m * 1.0e5)
}

/// Tyre life \[km\] to the minimum depth: (new − min) / (mm per km), with `new_depth_mm` >
/// `min_depth_mm` ≥ 0 \[mm\] and `wear_mm_per_100km` ≥ 0. `None` when the wear is zero (the tyre
/// never wears out under this mission).
pub fn tyre_life_km(
    new_depth_mm: f64,
    min_depth_mm: f64,
    wear_mm_per_100km: f64,
) -> Result<Option<f64>> {
    check_positive("new_tread_depth_mm", new_depth_mm)?;
    check_non_negative("min_tread_depth_mm", min_depth_mm)?;
    if min_depth_mm >= new_depth_mm {
        return Err(Error::invalid(
            "min_tread_depth_mm",
            format!("must be below the new tread depth {new_depth_mm} mm, got {min_depth_mm} mm"),
        ));
    }
    check_non_negative("wear_mm_per_100km", wear_mm_per_100km)?;
    if wear_mm_per_100km == 0.0 {
        return Ok(None);
    }
    Ok(Some(
        (new_depth_mm - min_depth_mm) / (wear_mm_per_100km / 100.0),
    ))
}

/// The wear constant that gives `target_life_km`, from a run at `k_current` (any unit, > 0) that
/// gave `life_km_at_k_current` \[km\]: K_new = K_current · life_current / life_target.
///
/// Exact, not iterative: K multiplies the wear rate and nothing feeds back into the slips, the
/// temperature or the groove depth used in a mission evaluation, so wear ∝ K and life ∝ 1/K.
///
/// Recipe for the default: run the default mission with the default tyre, read the steer
/// axle's mm/100 km, compute its life with [`tyre_life_km`], then
/// `calibrate_wear_constant(0.064, life_km, 200_000.0)` and put the result in [`WearParams`]'
/// default (and its doc comment).
pub fn calibrate_wear_constant(
    k_current: f64,
    life_km_at_k_current: f64,
    target_life_km: f64,
) -> Result<f64> {
    check_positive("wear_constant_k_nm_per_j", k_current)?;
    check_positive("life_km", life_km_at_k_current)?;
    check_positive("target_life_km", target_life_km)?;
    Ok(k_current * life_km_at_k_current / target_life_km)
}

use crate::error::at;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn geometry() -> TyreThermalGeometry {
        TyreThermalGeometry::from_tyre_dimensions(1012.5, 315.0, 22.5).unwrap()
    }

    fn op(load_n: f64, toe_deg: f64) -> WearOperatingPoint {
        WearOperatingPoint {
            load_n,
            pressure_kpa: 800.0,
            groove_depth_mm: 9.0,
            c_x_n_per_slip: 12.0 * load_n,
            c_alpha_n_per_rad: 6.5 * load_n,
            toe_deg,
            ambient_c: 20.0,
            group_scrub_m2: 0.0,
        }
    }

    fn model(p: &WearParams, o: &WearOperatingPoint) -> WearModel {
        WearModel::new(p, &TemperatureParams::default(), &geometry(), o).unwrap()
    }

    #[test]
    fn slips_follow_eqs_13_to_16() {
        assert!((toe_slip(0.1) - 0.001_745_331_024_188_8).abs() < 1e-15);
        assert_eq!(rear_toe_deg(0.2), 0.05);
        assert_eq!(longitudinal_slip(300.0, 3.0e5), 1.0e-3);
        assert_eq!(combined_slip(3.0e-3, 4.0e-3, 0.0), 5.0e-3);
        // 20 t axle at 20 m/s on a 500 m radius: m v² κ = 20000 · 400 / 500 = 16 000 N.
        let fy = axle_cornering_force_n(20_000.0 * G, 20.0, -1.0 / 500.0);
        assert!((fy - 16_000.0).abs() < 1e-9);
        assert!((curve_lateral_slip(fy, 8.0e5) - 0.02).abs() < 1e-15);
    }

    #[test]
    fn energy_form_is_eq28_when_stiffnesses_are_equal() {
        let p = WearParams::default();
        let mut o = op(30_000.0, 0.12);
        o.c_alpha_n_per_rad = o.c_x_n_per_slip;
        let m = model(&p, &o);
        let (v, fx, kappa) = (22.0, 450.0, 1.0 / 800.0);
        let r = m.rate(v, fx, kappa);
        let s_x = fx / o.c_x_n_per_slip;
        let s_c = (o.load_n / G) * v * v * kappa / o.c_alpha_n_per_rad;
        let c = combined_slip(s_x, toe_slip(0.12), s_c);
        assert!((r.combined_slip - c).abs() < 1e-15);
        let literal =
            wear_rate_eq28_mm_per_m(&p, c, o.c_x_n_per_slip, r.surface_temp_c - 20.0, 9.0);
        assert!((r.wear_mm_per_m / literal - 1.0).abs() < 1e-12);
    }

    #[test]
    fn axle_average_of_left_and_right_tyres() {
        // Left tyre slips toe + curve, right tyre toe − curve (eq 28 per tyre, C_x = C_α):
        // their mean equals our per-tyre rate with the squares added.
        let p = WearParams::default();
        let mut o = op(35_000.0, 0.15);
        o.c_alpha_n_per_rad = o.c_x_n_per_slip;
        let m = model(&p, &o);
        let (v, kappa) = (15.0, 1.0 / 300.0);
        let r = m.rate(v, 0.0, kappa);
        let t = toe_slip(0.15);
        let s = curve_lateral_slip(
            axle_cornering_force_n(o.load_n, v, kappa),
            o.c_alpha_n_per_rad,
        );
        let dt = r.surface_temp_c - 20.0;
        let one = |c: f64| wear_rate_eq28_mm_per_m(&p, c, o.c_x_n_per_slip, dt, 9.0);
        let mean = 0.5 * (one((t + s).abs()) + one((t - s).abs()));
        assert!((r.wear_mm_per_m / mean - 1.0).abs() < 1e-12);
    }

    #[test]
    fn hand_estimate_of_the_default_constant() {
        // Module docs: 7 t steer axle, toe 0.1°, RRC 0.005, 80 km/h → ≈ 7.0e-8 mm/m
        // (200 000 km on 14 mm), by the hand arithmetic K = 0.0644.
        let fz = 7000.0 * G / 2.0;
        let straight = WearParams {
            wear_constant_k_nm_per_j: 0.064,
            ..WearParams::default()
        };
        let m = model(&straight, &op(fz, 0.1));
        let r = m.rate(80.0 / 3.6, 0.005 * fz, 0.0);
        let life = tyre_life_km(16.0, 2.0, r.wear_mm_per_m * 1e5)
            .unwrap()
            .unwrap();
        assert!((life / 200_000.0 - 1.0).abs() < 0.01, "{life}");
    }

    #[test]
    fn zero_slip_means_zero_wear_and_k_is_linear() {
        let p = WearParams::default();
        let m = model(&p, &op(30_000.0, 0.0));
        assert_eq!(m.rate(25.0, 0.0, 0.0).wear_mm_per_m, 0.0);
        let p2 = WearParams {
            wear_constant_k_nm_per_j: 2.0 * p.wear_constant_k_nm_per_j,
            ..p.clone()
        };
        let a = model(&p, &op(30_000.0, 0.1)).rate(20.0, 300.0, 1e-3);
        let b = model(&p2, &op(30_000.0, 0.1)).rate(20.0, 300.0, 1e-3);
        assert!((b.wear_mm_per_m / a.wear_mm_per_m - 2.0).abs() < 1e-12);
    }

    #[test]
    fn fixed_reference_temperature_shifts_the_factor() {
        let p = WearParams {
            reference_temperature_c: Some(20.0),
            ..WearParams::default()
        };
        // With t0 = T∞ eq 25 and eq 28 coincide.
        let a = model(&WearParams::default(), &op(30_000.0, 0.1)).rate(20.0, 300.0, 0.0);
        let b = model(&p, &op(30_000.0, 0.1)).rate(20.0, 300.0, 0.0);
        assert!((a.wear_mm_per_m - b.wear_mm_per_m).abs() < 1e-20);
        // A very warm reference floors the factor at zero, never negative.
        let cold = WearParams {
            reference_temperature_c: Some(200.0),
            temperature_coefficient_per_k: 0.1,
            ..WearParams::default()
        };
        let mut o = op(30_000.0, 0.1);
        o.ambient_c = -40.0;
        assert_eq!(model(&cold, &o).rate(5.0, 300.0, 0.0).wear_mm_per_m, 0.0);
    }

    #[test]
    fn integration_life_and_calibration_closed_forms() {
        let mut acc = WearAccumulator::default();
        assert_eq!(acc.mm_per_100km(), None);
        for _ in 0..1000 {
            acc.add(2.0e-7, 100.0); // 0.02 mm/100 km over 100 km
        }
        assert!((acc.mm_per_100km().unwrap() - 0.02).abs() < 1e-12);
        assert!((mm_per_100km(acc.wear_mm, acc.distance_m).unwrap() - 0.02).abs() < 1e-12);
        // Thesis Table 3: 0.02427 mm/100 km on 15.8 mm → 65 101 km.
        let life = tyre_life_km(15.8, 0.0, 0.02427).unwrap().unwrap();
        assert!((life - 65_100.95).abs() < 0.1, "{life}");
        assert_eq!(tyre_life_km(16.0, 2.0, 0.0).unwrap(), None);
        assert!(
            (calibrate_wear_constant(0.064, 100_000.0, 200_000.0).unwrap() - 0.032).abs() < 1e-15
        );
    }

    #[test]
    fn bad_constants_and_inputs_are_invalid() {
        let field_of = |e: Error| match e {
            Error::Invalid { field, .. } => field,
            other => panic!("{other:?}"),
        };
        let d = WearParams::default();
        for (bad, field) in [
            (
                WearParams {
                    wear_constant_k_nm_per_j: -1.0,
                    ..d.clone()
                },
                "wear.wear_constant_k_nm_per_j",
            ),
            (
                WearParams {
                    wear_constant_k_nm_per_j: f64::NAN,
                    ..d.clone()
                },
                "wear.wear_constant_k_nm_per_j",
            ),
            (
                WearParams {
                    temperature_coefficient_per_k: -0.01,
                    ..d.clone()
                },
                "wear.temperature_coefficient_per_k",
            ),
            (
                WearParams {
                    pattern_coefficient_per_mm: f64::INFINITY,
                    ..d.clone()
                },
                "wear.pattern_coefficient_per_mm",
            ),
            (
                WearParams {
                    reference_temperature_c: Some(f64::NAN),
                    ..d.clone()
                },
                "wear.reference_temperature_c",
            ),
        ] {
            assert_eq!(field_of(bad.validate().unwrap_err()), field);
        }
        let t = TemperatureParams::default();
        let g = geometry();
        let mut o = op(30_000.0, 0.1);
        o.c_x_n_per_slip = 0.0;
        assert_eq!(
            field_of(WearModel::new(&d, &t, &g, &o).unwrap_err()),
            "c_x_n_per_slip"
        );
        let mut o = op(30_000.0, 0.1);
        o.groove_depth_mm = -1.0;
        assert_eq!(
            field_of(WearModel::new(&d, &t, &g, &o).unwrap_err()),
            "groove_depth_mm"
        );
        let mut o = op(30_000.0, 0.1);
        o.toe_deg = f64::NAN;
        assert_eq!(
            field_of(WearModel::new(&d, &t, &g, &o).unwrap_err()),
            "toe_deg"
        );
        assert!(tyre_life_km(16.0, 16.0, 0.1).is_err());
        assert!(tyre_life_km(16.0, 2.0, -0.1).is_err());
        assert!(mm_per_100km(1.0, 0.0).is_err());
        assert!(calibrate_wear_constant(0.064, f64::NAN, 2e5).is_err());
        assert!(toml::from_str::<WearParams>("wear_constant = 1.0").is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn wear_never_falls_with_force_curvature_or_speed(
            fx in 0.0f64..3000.0, dfx in 0.0f64..1000.0,
            kappa in 0.0f64..0.01, dk in 0.0f64..0.005,
            v in 0.0f64..35.0, dv in 0.0f64..5.0,
        ) {
            let m = model(&WearParams::default(), &op(30_000.0, 0.1));
            let base = m.rate(v, fx, kappa).wear_mm_per_m;
            prop_assert!(base >= 0.0);
            prop_assert!(m.rate(v, fx + dfx, kappa).wear_mm_per_m >= base);
            prop_assert!(m.rate(v, -(fx + dfx), kappa).wear_mm_per_m >= base);
            prop_assert!(m.rate(v, fx, kappa + dk).wear_mm_per_m >= base);
            prop_assert!(m.rate(v + dv, fx, kappa).wear_mm_per_m >= base);
        }
    }
}
