//! Tyre surface temperature: thesis eq 27 (which the thesis took from Li, Zuo, Lei, Yang, Wu 2011,
//! "Analysis of impact factors of tire wear", *J. Vib. Control* 18(6), not retrievable here —
//! docs/PHYSICS-NOTES.md §7).
//!
//! # The equation as printed (thesis eq 27)
//!
//! ```text
//!        0.0447 · γ · V^0.16 · F · d^-0.5 · [ α1·F/(2P) + sqrt( (α1·F/(2P))² + α2·F ) ]^0.5
//! T_s = ───────────────────────────────────────────────────────────────────────────────── + T∞
//!        π · β · [ 2·d·c + 0.4·(d² − r²) + 0.4·(d² + d·r + r²) − 0.6·r·(d + r) ]
//! ```
//!
//! # Symbols, and the reading we chose (an assumption: the thesis gives neither units nor values)
//!
//! | symbol | meaning (our reading) | unit the equation needs here | default | source |
//! |---|---|---|---|---|
//! | V | vehicle speed | m/s | — | thesis NOTATIONS: V [m/s] |
//! | F | vertical load on the tyre | N | — | thesis NOTATIONS: F_z \[N\] |
//! | P | inflation pressure | psi | — | thesis NOTATIONS: P \[psi\] |
//! | d | tyre outer (free) radius | m | — | assumption: d appears with r in an area term |
//! | c | tyre section width | m | — | assumption: 2π·d·c is then the tread band's area |
//! | r | rim radius | m | — | thesis NOTATIONS: r \[m\], radius of wheel rim |
//! | γ | hysteresis (loss) coefficient | – | 0.45 | \[U\] chosen so the heat generated equals a rolling resistance of RRC ≈ 0.005 at the reference point (C3 label class B, docs/PHYSICS-NOTES.md §5.2) |
//! | α1 | pressure term of the deflection law | m·psi/N | 8.7e-5 | \[D\] least-squares fit to the Goodyear 335/65R22.5 deflections of docs/PHYSICS-NOTES.md §4 |
//! | α2 | carcass term of the deflection law | m²/N | 1.0e-8 | \[D\] same fit |
//! | β | convective heat-transfer coefficient at 1 m/s, h(V) = β·V^0.84 | W/(m²·K) | 6.0 | \[U\] gives h ≈ 81 W/(m²·K) at 80 km/h, the order of flat-plate forced convection at that air speed |
//! | T∞ | ambient temperature | °C | — | thesis NOTATIONS: T∞ [°C] |
//!
//! How the reading was found. The square-bracket term is the positive root of
//! `x² = (α1·F/P)·x + α2·F`, a load–deflection law (air term ∝ P·x plus a carcass term), so we read
//! it as the tyre's vertical deflection x \[m\]; with the fitted α1, α2 it gives 31.9 mm at 30 kN and
//! 800 kPa (secant stiffness 0.94 MN/m, inside docs/PHYSICS-NOTES.md §4's 0.8–1.4 MN/m truck band).
//! Then `0.0447·γ·F·sqrt(x/d)` is a force — the heat generated per metre rolled, i.e. an equivalent
//! rolling-resistance force — and the denominator `π·β·[…]` is a heat-transfer area (π·[…] =
//! 1.40 m² for a 315/70R22.5: tread band 2π·d·c plus the sidewall-like rest) times a film
//! coefficient. The V^0.16 is what is left of heat generation ∝ V over forced convection ∝ V^0.84.
//! So eq 27 is the steady-state energy balance `RRC_eq·F·V = β·V^0.84 · A · (T_s − T∞)`, which
//! fixes the units: lengths in m (the area must be in m² for β to be a film coefficient),
//! F in N, V in m/s. Numerically, with the defaults, for a 315/70R22.5 (d = 0.50625 m,
//! c = 0.315 m, r = 0.28575 m) at 800 kPa, 30 kN, 80 km/h, 20 °C ambient:
//!
//! | reading | T_s − T∞ | plausible? |
//! |---|---|---|
//! | **V m/s, F N, P psi, lengths m (chosen)** | **29.6 K** (T_s = 49.6 °C) | yes |
//! | V in km/h instead | 36.3 K | yes, but NOTATIONS says m/s |
//! | lengths in mm | ≈ 3e-5 K | no (area term 10⁶× larger) |
//! | F in kN | ≈ 0.004 K | no |
//! | P in kPa with the same α1 | ≈ 23 K | not identifiable: only rescales α1 |
//!
//! Truck tread surface temperatures of 40–60 °C at 20 °C ambient on a highway are the plausible
//! band \[U\]. The γ and β values are assumptions; users with Li et al.'s values or measurements
//! should override them.

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result, check_non_negative, check_positive, check_range};
use crate::units::kpa_to_psi;

/// One inch in metres (exact by definition). Kept here until `units.rs` has it.
pub const M_PER_INCH: f64 = 0.0254;
/// The leading constant of thesis eq 27 [–].
pub const EQ27_CONSTANT: f64 = 0.0447;
/// The speed exponent of thesis eq 27 [–].
pub const EQ27_SPEED_EXPONENT: f64 = 0.16;
/// Speed exponent of the convective film coefficient h = β·V^0.84 implied by our reading of eq 27
/// (1 − 0.16; heat generation ∝ V).
pub const CONVECTION_SPEED_EXPONENT: f64 = 1.0 - EQ27_SPEED_EXPONENT;

/// Material and heat-transfer coefficients of thesis eq 27. See the module docs for the meaning,
/// unit and source of each; all defaults are assumptions except α1, α2 (fitted, docs/PHYSICS-NOTES.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TemperatureParams {
    /// γ, hysteresis (loss) coefficient [–], valid 0 < γ ≤ 5 (default 0.45, \[U\]).
    pub hysteresis_gamma: f64,
    /// α1, pressure term of the deflection law x² = (α1·F/P)·x + α2·F [m·psi/N], ≥ 0
    /// (default 8.7e-5, fitted).
    pub deflection_alpha1_m_psi_per_n: f64,
    /// α2, carcass term of the same law [m²/N], ≥ 0 (default 1.0e-8, fitted). α1 and α2 must not
    /// both be zero.
    pub deflection_alpha2_m2_per_n: f64,
    /// β, convective heat-transfer coefficient at 1 m/s, h(V) = β·V^0.84 [W/(m²·K)], > 0
    /// (default 6.0, \[U\]).
    pub heat_transfer_beta_w_per_m2_k: f64,
}

impl Default for TemperatureParams {
    fn default() -> Self {
        Self {
            hysteresis_gamma: 0.45,
            deflection_alpha1_m_psi_per_n: 8.7e-5,
            deflection_alpha2_m2_per_n: 1.0e-8,
            heat_transfer_beta_w_per_m2_k: 6.0,
        }
    }
}

impl TemperatureParams {
    /// Check every coefficient; errors name `temperature.<field>`.
    pub fn validate(&self) -> Result<()> {
        self.validate_at("temperature")
    }

    /// Check every coefficient; errors name `<prefix>.<field>` (e.g. `tyre[2].temperature`).
    pub fn validate_at(&self, prefix: &str) -> Result<()> {
        let f = |name: &str| format!("{prefix}.{name}");
        at(
            prefix,
            check_range("hysteresis_gamma", self.hysteresis_gamma, 0.0, 5.0),
        )?;
        if self.hysteresis_gamma <= 0.0 {
            return Err(Error::invalid(
                f("hysteresis_gamma"),
                "must be > 0 (a tyre without hysteresis does not heat up)",
            ));
        }
        at(
            prefix,
            check_non_negative(
                "deflection_alpha1_m_psi_per_n",
                self.deflection_alpha1_m_psi_per_n,
            ),
        )?;
        at(
            prefix,
            check_non_negative(
                "deflection_alpha2_m2_per_n",
                self.deflection_alpha2_m2_per_n,
            ),
        )?;
        if self.deflection_alpha1_m_psi_per_n == 0.0 && self.deflection_alpha2_m2_per_n == 0.0 {
            return Err(Error::invalid(
                f("deflection_alpha2_m2_per_n"),
                "alpha1 and alpha2 must not both be 0 (the tyre would not deflect)",
            ));
        }
        at(
            prefix,
            check_positive(
                "heat_transfer_beta_w_per_m2_k",
                self.heat_transfer_beta_w_per_m2_k,
            ),
        )
    }

    /// The convective film coefficient h(V) = β·V^0.84 [W/(m²·K)] of our reading of eq 27, for
    /// `speed_mps` ≥ 0 [m/s].
    pub fn film_coefficient_w_per_m2_k(&self, speed_mps: f64) -> f64 {
        self.heat_transfer_beta_w_per_m2_k * speed_mps.max(0.0).powf(CONVECTION_SPEED_EXPONENT)
    }
}

/// The tyre dimensions eq 27 needs, in metres (see the module docs for the reading).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TyreThermalGeometry {
    /// d: outer (free) radius \[m\], > rim radius.
    pub outer_radius_m: f64,
    /// c: section width \[m\], > 0.
    pub section_width_m: f64,
    /// r: rim radius \[m\], > 0.
    pub rim_radius_m: f64,
}

impl TyreThermalGeometry {
    /// From radii and width in metres; checks 0 < r < d and c > 0.
    pub fn new(outer_radius_m: f64, section_width_m: f64, rim_radius_m: f64) -> Result<Self> {
        check_positive("tyre.outer_radius_m", outer_radius_m)?;
        check_positive("tyre.section_width_m", section_width_m)?;
        check_positive("tyre.rim_radius_m", rim_radius_m)?;
        if rim_radius_m >= outer_radius_m {
            return Err(Error::invalid(
                "tyre.rim_radius_m",
                format!(
                    "must be smaller than the outer radius {outer_radius_m} m, got {rim_radius_m} m"
                ),
            ));
        }
        Ok(Self {
            outer_radius_m,
            section_width_m,
            rim_radius_m,
        })
    }

    /// From the catalogue dimensions: outer diameter \[mm\], section width \[mm\], rim diameter
    /// \[inch\] (e.g. 1012.5, 315, 22.5 for a 315/70R22.5).
    pub fn from_tyre_dimensions(
        outer_diameter_mm: f64,
        section_width_mm: f64,
        rim_diameter_in: f64,
    ) -> Result<Self> {
        check_positive("tyre.outer_diameter_mm", outer_diameter_mm)?;
        check_positive("tyre.section_width_mm", section_width_mm)?;
        check_positive("tyre.rim_diameter_in", rim_diameter_in)?;
        Self::new(
            outer_diameter_mm / 2000.0,
            section_width_mm / 1000.0,
            rim_diameter_in * M_PER_INCH / 2.0,
        )
        .map_err(|e| match e {
            Error::Invalid { message, .. } => Error::invalid("tyre.rim_diameter_in", message),
            other => other,
        })
    }

    /// [`TyreThermalGeometry::from_tyre_dimensions`] for a resolved tyre's dimensions (checked
    /// when the tyre was loaded: the evaluation path).
    pub(crate) fn from_tyre_dimensions_unchecked(
        outer_diameter_mm: f64,
        section_width_mm: f64,
        rim_diameter_in: f64,
    ) -> Self {
        Self {
            outer_radius_m: outer_diameter_mm / 2000.0,
            section_width_m: section_width_mm / 1000.0,
            rim_radius_m: rim_diameter_in * M_PER_INCH / 2.0,
        }
    }

    /// The bracket of eq 27's denominator, `2dc + 0.4(d²−r²) + 0.4(d²+dr+r²) − 0.6r(d+r)` \[m²\]
    /// (exactly as printed; π times it is the heat-transfer area in our reading).
    pub fn eq27_area_term_m2(&self) -> f64 {
        let (d, c, r) = (self.outer_radius_m, self.section_width_m, self.rim_radius_m);
        2.0 * d * c + 0.4 * (d * d - r * r) + 0.4 * (d * d + d * r + r * r) - 0.6 * r * (d + r)
    }
}

/// The square-bracket term of eq 27, read as the tyre's vertical deflection \[m\]:
/// the positive root of x² = (α1·F/P)·x + α2·F, with F = `load_n` \[N\] ≥ 0 and
/// P = `pressure_kpa` \[kPa\] > 0 (converted to psi, thesis NOTATIONS). Unchecked.
#[inline]
pub fn eq27_deflection_m(params: &TemperatureParams, load_n: f64, pressure_kpa: f64) -> f64 {
    let half = params.deflection_alpha1_m_psi_per_n * load_n / (2.0 * kpa_to_psi(pressure_kpa));
    half + (half * half + params.deflection_alpha2_m2_per_n * load_n).sqrt()
}

/// The heat generated per metre rolled in our reading of eq 27, divided by the load:
/// `0.0447·γ·sqrt(x/d)` [–] — the rolling-resistance coefficient the temperature equation implies.
/// Inputs as in [`surface_temperature_rise_k`]; unchecked.
pub fn implied_rolling_resistance_coefficient(
    params: &TemperatureParams,
    geometry: &TyreThermalGeometry,
    load_n: f64,
    pressure_kpa: f64,
) -> f64 {
    EQ27_CONSTANT
        * params.hysteresis_gamma
        * (eq27_deflection_m(params, load_n, pressure_kpa) / geometry.outer_radius_m).sqrt()
}

fn check_operating_point(load_n: f64, pressure_kpa: f64) -> Result<()> {
    check_non_negative("load_n", load_n)?;
    check_positive("pressure_kpa", pressure_kpa)
}

/// The surface temperature rise T_s − T∞ \[K\] of thesis eq 27, exactly as printed.
///
/// Inputs: `speed_mps` [m/s] ≥ 0; `load_n` per-tyre vertical load \[N\] ≥ 0; `pressure_kpa`
/// inflation pressure \[kPa\] > 0. Returns 0 at zero speed or zero load; rises with speed
/// (∝ V^0.16) and with load; falls with pressure. NaN/negative inputs → [`Error::Invalid`].
pub fn surface_temperature_rise_k(
    params: &TemperatureParams,
    geometry: &TyreThermalGeometry,
    speed_mps: f64,
    load_n: f64,
    pressure_kpa: f64,
) -> Result<f64> {
    params.validate()?;
    check_non_negative("speed_mps", speed_mps)?;
    check_operating_point(load_n, pressure_kpa)?;
    Ok(rise_unchecked(
        params,
        geometry,
        speed_mps,
        load_n,
        pressure_kpa,
    ))
}

/// The tyre surface temperature T_s [°C] of thesis eq 27: [`surface_temperature_rise_k`] plus
/// `ambient_c` T∞ [°C], valid −60…+60 °C.
pub fn surface_temperature_c(
    params: &TemperatureParams,
    geometry: &TyreThermalGeometry,
    speed_mps: f64,
    load_n: f64,
    pressure_kpa: f64,
    ambient_c: f64,
) -> Result<f64> {
    check_range("ambient_c", ambient_c, -60.0, 60.0)?;
    Ok(ambient_c + surface_temperature_rise_k(params, geometry, speed_mps, load_n, pressure_kpa)?)
}

fn rise_unchecked(
    params: &TemperatureParams,
    geometry: &TyreThermalGeometry,
    speed_mps: f64,
    load_n: f64,
    pressure_kpa: f64,
) -> f64 {
    rise_per_speed_power(params, geometry, load_n, pressure_kpa)
        * speed_mps.max(0.0).powf(EQ27_SPEED_EXPONENT)
}

/// Everything of eq 27 except V^0.16 [K/(m/s)^0.16].
fn rise_per_speed_power(
    params: &TemperatureParams,
    geometry: &TyreThermalGeometry,
    load_n: f64,
    pressure_kpa: f64,
) -> f64 {
    let x = eq27_deflection_m(params, load_n, pressure_kpa);
    let numerator = EQ27_CONSTANT
        * params.hysteresis_gamma
        * load_n
        * geometry.outer_radius_m.powf(-0.5)
        * x.sqrt();
    numerator
        / (std::f64::consts::PI
            * params.heat_transfer_beta_w_per_m2_k
            * geometry.eq27_area_term_m2())
}

/// Eq 27 prepared for one tyre at one load and pressure: the per-step call is one `powf`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceTemperatureModel {
    /// Eq 27 without the V^0.16 factor [K/(m/s)^0.16].
    rise_coefficient: f64,
}

impl SurfaceTemperatureModel {
    /// Validate and precompute. `load_n` per-tyre load \[N\] ≥ 0, `pressure_kpa` \[kPa\] > 0.
    pub fn new(
        params: &TemperatureParams,
        geometry: &TyreThermalGeometry,
        load_n: f64,
        pressure_kpa: f64,
    ) -> Result<Self> {
        params.validate()?;
        check_operating_point(load_n, pressure_kpa)?;
        Ok(Self::new_unchecked(params, geometry, load_n, pressure_kpa))
    }

    /// [`SurfaceTemperatureModel::new`] for checked inputs (the evaluation path).
    pub(crate) fn new_unchecked(
        params: &TemperatureParams,
        geometry: &TyreThermalGeometry,
        load_n: f64,
        pressure_kpa: f64,
    ) -> Self {
        Self {
            rise_coefficient: rise_per_speed_power(params, geometry, load_n, pressure_kpa),
        }
    }

    /// T_s − T∞ \[K\] at `speed_mps` [m/s] (negative speeds are treated as 0; not validated).
    #[inline]
    pub fn rise_k(&self, speed_mps: f64) -> f64 {
        self.rise_coefficient * speed_mps.max(0.0).powf(EQ27_SPEED_EXPONENT)
    }
}

use crate::error::at;

#[cfg(test)]
mod tests {
    use super::*;

    fn geom_315_70() -> TyreThermalGeometry {
        // 315/70R22.5: D = 2·0.70·315 + 22.5·25.4 = 1012.5 mm.
        TyreThermalGeometry::from_tyre_dimensions(1012.5, 315.0, 22.5).unwrap()
    }

    #[test]
    fn geometry_from_catalogue_units() {
        let g = geom_315_70();
        assert!((g.outer_radius_m - 0.50625).abs() < 1e-12);
        assert!((g.section_width_m - 0.315).abs() < 1e-12);
        assert!((g.rim_radius_m - 0.28575).abs() < 1e-12);
        // The printed bracket simplifies to 2dc + 0.2(4d + 3r)(d − r).
        let (d, c, r) = (0.50625, 0.315, 0.28575);
        let closed = 2.0 * d * c + 0.2 * (4.0 * d + 3.0 * r) * (d - r);
        assert!((g.eq27_area_term_m2() - closed).abs() < 1e-12);
    }

    #[test]
    fn deflection_solves_its_quadratic_and_fits_goodyear_data() {
        let p = TemperatureParams::default();
        // x² = (α1 F/P) x + α2 F, P in psi.
        let (f, kpa) = (30_000.0, 800.0);
        let x = eq27_deflection_m(&p, f, kpa);
        let residual = x * x
            - p.deflection_alpha1_m_psi_per_n * f / kpa_to_psi(kpa) * x
            - p.deflection_alpha2_m2_per_n * f;
        assert!(residual.abs() < 1e-15);
        // docs/PHYSICS-NOTES.md §4, Goodyear 335/65R22.5 deflections at FNOMIN (bar, N, m): within 3 %.
        for (bar, fz, defl) in [
            (2.7, 16_929.0, 0.0416),
            (4.8, 24_046.0, 0.0373),
            (6.5, 29_912.0, 0.0353),
        ] {
            let x = eq27_deflection_m(&p, fz, bar * 100.0);
            assert!((x / defl - 1.0).abs() < 0.03, "{bar} bar: {x} vs {defl}");
        }
    }

    #[test]
    fn reference_point_matches_hand_arithmetic() {
        // Hand arithmetic (module docs): x = 0.0318989 m, bracket = 0.4460447 m²,
        // ΔT = 0.0447·0.45·22.222^0.16·30000·0.50625^-0.5·x^0.5 / (π·6·0.4460447) = 29.59 K.
        let p = TemperatureParams::default();
        let g = geom_315_70();
        let v = 80.0 / 3.6;
        let t = surface_temperature_c(&p, &g, v, 30_000.0, 800.0, 20.0).unwrap();
        assert!((t - 49.59).abs() < 0.01, "{t}");
        assert!(
            (20.0..=60.0).contains(&(t - 20.0)),
            "tens of K above ambient"
        );
    }

    #[test]
    fn equation_is_the_steady_energy_balance() {
        // RRC_eq·F·V (heat generated) = β V^0.84 · π·bracket · ΔT (heat convected), any point.
        let p = TemperatureParams::default();
        let g = geom_315_70();
        for &(v, f, kpa) in &[
            (5.0, 10_000.0, 600.0),
            (22.0, 30_000.0, 800.0),
            (30.0, 45_000.0, 900.0),
        ] {
            let dt = surface_temperature_rise_k(&p, &g, v, f, kpa).unwrap();
            let heat_w = implied_rolling_resistance_coefficient(&p, &g, f, kpa) * f * v;
            let loss_w = p.film_coefficient_w_per_m2_k(v)
                * std::f64::consts::PI
                * g.eq27_area_term_m2()
                * dt;
            assert!((heat_w / loss_w - 1.0).abs() < 1e-12);
        }
        // γ was chosen so the implied RRC at the reference point is a C3 class-B value.
        let rrc = implied_rolling_resistance_coefficient(&p, &g, 30_000.0, 800.0);
        assert!((0.004..=0.006).contains(&rrc), "{rrc}");
    }

    #[test]
    fn other_unit_readings_are_implausible() {
        // Same coefficients, lengths in mm: the bracket grows 1e6× (sqrt(x/d) is unchanged).
        let p = TemperatureParams::default();
        let g = geom_315_70();
        let v = 80.0 / 3.6;
        let chosen = surface_temperature_rise_k(&p, &g, v, 30_000.0, 800.0).unwrap();
        let g_mm = TyreThermalGeometry::new(506.25, 315.0, 285.75).unwrap();
        let p_mm = TemperatureParams {
            deflection_alpha1_m_psi_per_n: p.deflection_alpha1_m_psi_per_n * 1e3,
            deflection_alpha2_m2_per_n: p.deflection_alpha2_m2_per_n * 1e6,
            ..p.clone()
        };
        let mm = surface_temperature_rise_k(&p_mm, &g_mm, v, 30_000.0, 800.0).unwrap();
        assert!((mm / chosen - 1e-6).abs() < 1e-9);
        let kn = surface_temperature_rise_k(&p, &g, v, 30.0, 800.0).unwrap();
        assert!(kn < 0.1 && chosen > 10.0);
    }

    #[test]
    fn zero_speed_is_ambient_and_rises_with_speed_load_falls_with_pressure() {
        let p = TemperatureParams::default();
        let g = geom_315_70();
        assert_eq!(
            surface_temperature_c(&p, &g, 0.0, 30_000.0, 800.0, 15.0).unwrap(),
            15.0
        );
        assert_eq!(
            surface_temperature_c(&p, &g, 20.0, 0.0, 800.0, 15.0).unwrap(),
            15.0
        );
        let t = |v: f64, f: f64, kpa: f64| surface_temperature_rise_k(&p, &g, v, f, kpa).unwrap();
        assert!(t(25.0, 30_000.0, 800.0) > t(15.0, 30_000.0, 800.0));
        assert!(t(20.0, 40_000.0, 800.0) > t(20.0, 30_000.0, 800.0));
        assert!(t(20.0, 30_000.0, 900.0) < t(20.0, 30_000.0, 700.0));
        // Speed law: ratio is exactly (V2/V1)^0.16.
        assert!(
            (t(30.0, 30_000.0, 800.0) / t(10.0, 30_000.0, 800.0) - 3f64.powf(0.16)).abs() < 1e-12
        );
    }

    #[test]
    fn prepared_model_equals_direct_equation() {
        let p = TemperatureParams::default();
        let g = geom_315_70();
        let m = SurfaceTemperatureModel::new(&p, &g, 35_000.0, 850.0).unwrap();
        for v in [0.0, 3.0, 17.5, 25.0] {
            let direct = surface_temperature_rise_k(&p, &g, v, 35_000.0, 850.0).unwrap();
            assert!((m.rise_k(v) - direct).abs() <= 1e-12 * direct.max(1.0));
        }
    }

    #[test]
    fn bad_inputs_are_invalid() {
        let p = TemperatureParams::default();
        let g = geom_315_70();
        let is_invalid = |r: Result<f64>, field: &str| match r {
            Err(Error::Invalid { field: f, .. }) => assert!(f.contains(field), "{f}"),
            other => panic!("expected Invalid({field}), got {other:?}"),
        };
        is_invalid(
            surface_temperature_rise_k(&p, &g, f64::NAN, 1e4, 800.0),
            "speed_mps",
        );
        is_invalid(
            surface_temperature_rise_k(&p, &g, -1.0, 1e4, 800.0),
            "speed_mps",
        );
        is_invalid(
            surface_temperature_rise_k(&p, &g, 10.0, -1.0, 800.0),
            "load_n",
        );
        is_invalid(
            surface_temperature_rise_k(&p, &g, 10.0, 1e4, 0.0),
            "pressure_kpa",
        );
        is_invalid(
            surface_temperature_rise_k(&p, &g, 10.0, 1e4, f64::INFINITY),
            "pressure_kpa",
        );
        is_invalid(
            surface_temperature_c(&p, &g, 10.0, 1e4, 800.0, f64::NAN),
            "ambient_c",
        );
        for bad in [
            TemperatureParams {
                hysteresis_gamma: -0.1,
                ..p.clone()
            },
            TemperatureParams {
                hysteresis_gamma: f64::NAN,
                ..p.clone()
            },
            TemperatureParams {
                heat_transfer_beta_w_per_m2_k: 0.0,
                ..p.clone()
            },
            TemperatureParams {
                deflection_alpha1_m_psi_per_n: -1e-5,
                ..p.clone()
            },
            TemperatureParams {
                deflection_alpha1_m_psi_per_n: 0.0,
                deflection_alpha2_m2_per_n: 0.0,
                ..p.clone()
            },
        ] {
            assert!(
                matches!(bad.validate(), Err(Error::Invalid { .. })),
                "{bad:?}"
            );
        }
        assert!(TyreThermalGeometry::from_tyre_dimensions(500.0, 315.0, 22.5).is_err());
        assert!(TyreThermalGeometry::new(0.5, f64::NAN, 0.28).is_err());
        // A TOML file with a typo is rejected; missing keys take defaults.
        assert!(toml::from_str::<TemperatureParams>("hysteresis_gama = 0.3").is_err());
        let partial: TemperatureParams = toml::from_str("hysteresis_gamma = 0.3").unwrap();
        assert_eq!(partial.heat_transfer_beta_w_per_m2_k, 6.0);
    }
}
