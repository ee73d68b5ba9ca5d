//! Tyres: the design parameters a fitment is made of, and the tyre physics (rolling resistance,
//! stiffness, surface temperature, wear).

pub mod rating;
pub mod rrc;
pub mod rrc_setup;
pub mod rrc_surrogate;
pub mod size;
pub mod stiffness;
pub mod temperature;
pub mod wear;

use crate::error::{Error, Result, check_non_negative, check_range};
use rrc_surrogate::{OutsidePolicy, RrcSurrogate};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

pub use rrc::{RrcChoice, SpeedTable};
pub use rrc_setup::{RrcSetup, embedded_surrogate};
pub use size::{TyreSize, nominal_diameter_mm, parse_tyre_size};

/// Rolling-circumference factor F of VECTO's `Rims.csv` for 5° drop-centre rims (3.03): the
/// dynamic radius is r_dyn = D·F/(2π) (docs/VECTO-NOTES.md 2.4; 488.3 mm for 315/70 R22.5).
pub const VECTO_ROLLING_FACTOR: f64 = 3.03;

/// One tyre model as written in a TOML file or a catalogue row (a design point): the serde shape.
/// Lengths in mm, pressure in kPa, price in the mission's currency. Checked once into a [`Tyre`]
/// by [`Tyre::new`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TyreSpec {
    /// Name for reports.
    pub name: String,
    /// Size designation like `315/70 R22.5`; fills the diameter, width and rim when those are absent.
    #[serde(default)]
    pub size: Option<String>,
    /// Inflation pressure (cold) \[kPa\].
    pub pressure_kpa: f64,
    /// Outer diameter \[mm\] (from `size` when absent).
    #[serde(default)]
    pub diameter_mm: Option<f64>,
    /// Section width \[mm\] (from `size` when absent).
    #[serde(default)]
    pub width_mm: Option<f64>,
    /// Rim diameter \[inch\] (from `size` when absent).
    #[serde(default)]
    pub rim_diameter_in: Option<f64>,
    /// New tread (groove) depth \[mm\].
    pub tread_depth_mm: f64,
    /// Minimum (legal or retread) depth \[mm\]; usable depth = new − minimum.
    #[serde(default = "default_min_depth")]
    pub min_tread_depth_mm: f64,
    /// Price of one tyre \[currency\].
    pub price: f64,
    /// Currency of `price`, `casing_value` and `fitting_cost` (e.g. `SEK`); default: the
    /// mission's. A currency other than the mission's needs the mission's exchange rates.
    #[serde(default)]
    pub currency: Option<String>,
    /// Value of the worn casing per tyre (retread or resale) \[currency\], ≥ 0; default 0.
    #[serde(default)]
    pub casing_value: f64,
    /// Cost of fitting one tyre \[currency\], ≥ 0; default 0.
    #[serde(default)]
    pub fitting_cost: f64,
    /// Declared (label) RRC [kg/t = N/kN] measured at the ISO 28580 test conditions.
    #[serde(default)]
    pub declared_rrc_kg_per_t: Option<f64>,
    /// EU label fuel-efficiency class `A`–`E` (Regulation (EU) 2020/740, C3). Without
    /// `declared_rrc_kg_per_t` the label RRC is the class band's middle; with it, the two must
    /// agree.
    #[serde(default)]
    pub rrc_class: Option<String>,
    /// EU label wet-grip class `A`–`E`; scales the wet peak friction (default `C`, a wet-grip
    /// index of 1.02 ≈ the reference tyre).
    #[serde(default)]
    pub wet_grip_class: Option<String>,
    /// Load index `single/dual` (`154/150`) or `single` (`160`, not for twin fitment);
    /// default: the size table's (`data/README.md`), else a volume law for designs.
    #[serde(default)]
    pub load_index: Option<String>,
    /// Speed symbol (`L` = 120 km/h); default: the size table's.
    #[serde(default)]
    pub speed_symbol: Option<String>,
    /// Rated (sidewall) pressure of the load index, the highest allowed set pressure \[kPa\];
    /// default: the size table's, else 900.
    #[serde(default)]
    pub max_pressure_kpa: Option<f64>,
    /// Tyre mass without rim \[kg\]; default: the size table's, else scaled by rubber volume.
    #[serde(default)]
    pub mass_kg: Option<f64>,
    /// ISO 28580 test load \[N\]; default 85 % of the single load-index load.
    #[serde(default)]
    pub fz_iso_n: Option<f64>,
    /// Rotational inertia of tyre + wheel [kg·m²]; default from the tyre mass (14.9 for a 62 kg
    /// 315/70 R22.5, VECTO `Wheels.csv`).
    #[serde(default)]
    pub wheel_inertia_kg_m2: Option<f64>,
    /// Rolling (dynamic) radius \[mm\]; default D·3.03/(2π) (VECTO).
    #[serde(default)]
    pub rolling_radius_mm: Option<f64>,
    /// Which RRC model this tyre uses; default: the run's choice.
    #[serde(default)]
    pub rrc_model: Option<RrcChoice>,
    /// Wear constants (thesis eqs 25–28).
    #[serde(default)]
    pub wear: wear::WearParams,
    /// Surface-temperature constants (thesis eq 27).
    #[serde(default)]
    pub temperature: temperature::TemperatureParams,
    /// Cornering-stiffness coefficients.
    #[serde(default)]
    pub cornering: stiffness::CorneringParams,
    /// Longitudinal slip-stiffness coefficients.
    #[serde(default)]
    pub slip_stiffness: stiffness::SlipStiffnessParams,
    /// Vertical-stiffness model.
    #[serde(default)]
    pub vertical_stiffness: stiffness::VerticalStiffnessParams,
    /// Peak-friction model.
    #[serde(default)]
    pub friction: stiffness::FrictionParams,
}

fn default_min_depth() -> f64 {
    3.0
}

impl Default for TyreSpec {
    /// A 315/70 R22.5 at 800 kPa with 15.8 mm tread and no price; every model parameter at its
    /// documented default. Meant as a base for `..Tyre::default()`; validated like any tyre.
    fn default() -> Self {
        TyreSpec {
            name: "tyre".into(),
            size: Some("315/70 R22.5".into()),
            pressure_kpa: 800.0,
            diameter_mm: None,
            width_mm: None,
            rim_diameter_in: None,
            tread_depth_mm: 15.8,
            min_tread_depth_mm: default_min_depth(),
            price: 0.0,
            currency: None,
            casing_value: 0.0,
            fitting_cost: 0.0,
            declared_rrc_kg_per_t: None,
            rrc_class: None,
            wet_grip_class: None,
            load_index: None,
            speed_symbol: None,
            max_pressure_kpa: None,
            mass_kg: None,
            fz_iso_n: None,
            wheel_inertia_kg_m2: None,
            rolling_radius_mm: None,
            rrc_model: None,
            wear: Default::default(),
            temperature: Default::default(),
            cornering: Default::default(),
            slip_stiffness: Default::default(),
            vertical_stiffness: Default::default(),
            friction: Default::default(),
        }
    }
}

/// Default ISO 28580 test load \[N\] when a tyre gives none (VECTO, 315/70 R22.5).
pub const DEFAULT_FZ_ISO_N: f64 = 31_300.0;
/// Default tyre + wheel inertia [kg·m²] (VECTO `Wheels.csv`, 315/70 R22.5).
pub const DEFAULT_WHEEL_INERTIA_KG_M2: f64 = 14.9;

/// A tyre's geometry after the size string and defaults are resolved (SI-friendly units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TyreGeometry {
    /// Outer diameter \[mm\].
    pub diameter_mm: f64,
    /// Section width \[mm\].
    pub width_mm: f64,
    /// Rim diameter \[inch\].
    pub rim_diameter_in: f64,
    /// Rolling radius \[m\].
    pub rolling_radius_m: f64,
    /// Life-average groove depth \[mm\]: (new + minimum)/2, the depth the RRC, grip and wear
    /// see (the groove wears down at a near-constant rate over the tyre's life).
    pub groove_mm: f64,
    /// New groove (tread) depth \[mm\].
    pub new_groove_mm: f64,
    /// Tyre + wheel inertia [kg·m²].
    pub inertia_kg_m2: f64,
    /// Tyre mass without rim \[kg\].
    pub mass_kg: f64,
}

/// VECTO's dynamic rolling radius \[m\] of a tyre of outer diameter `diameter_mm` \[mm\]:
/// D·F/(2π) with F = [`VECTO_ROLLING_FACTOR`].
pub fn vecto_rolling_radius_m(diameter_mm: f64) -> f64 {
    diameter_mm * VECTO_ROLLING_FACTOR / (2.0 * std::f64::consts::PI) / 1000.0
}

/// Where a tyre's ratings come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RatingSource {
    /// The tyre's own keys.
    Tyre,
    /// The size table's commonest service description for the tyre's size.
    SizeTable,
    /// A design without a size-table row: the fitted volume law (`rating::design_capacity_kg`).
    DesignLaw,
}

/// What a validated tyre is rated for and what its label says.
#[derive(Debug, Clone, PartialEq)]
pub struct TyreRating {
    /// Load index, if known (designs have none).
    pub load_index: Option<rating::LoadIndex>,
    /// Where the load rating comes from.
    pub source: RatingSource,
    /// Single-fitment load per tyre at the rated pressure \[kg\].
    pub single_kg: f64,
    /// Dual-fitment load per tyre at the rated pressure \[kg\]; `None`: not for twin fitment.
    pub dual_kg: Option<f64>,
    /// Rated (sidewall) pressure, the highest allowed set pressure \[kPa\].
    pub rated_pressure_kpa: f64,
    /// Speed symbol and its speed \[km/h\], if known.
    pub speed: Option<(String, f64)>,
    /// Label RRC at the ISO 28580 test conditions \[kg/t\], if the tyre has a label.
    pub label_rrc_kg_per_t: Option<f64>,
    /// Label fuel-efficiency class (given, or that of the label RRC).
    pub rrc_class: Option<rating::LabelClass>,
    /// The class band \[kg/t\] when the label RRC comes from the class alone.
    pub rrc_band_kg_per_t: Option<(f64, f64)>,
    /// Wet-grip class (default C).
    pub wet_grip_class: rating::LabelClass,
    /// ISO 28580 test load \[N\].
    pub fz_iso_n: f64,
}

impl TyreRating {
    /// Load capacity per tyre \[kg\] at `pressure_kpa`, single or dual fitment; `None` when the
    /// tyre is not rated for dual fitment.
    pub fn capacity_kg(&self, pressure_kpa: f64, dual: bool) -> Option<f64> {
        let rated = if dual { self.dual_kg? } else { self.single_kg };
        Some(rating::capacity_at_pressure_kg(
            rated,
            pressure_kpa,
            self.rated_pressure_kpa,
        ))
    }
}

/// Where a validated tyre's rolling resistance comes from.
#[derive(Debug, Clone)]
pub enum TyreRrc {
    /// The RBF surrogate of FEA results, shared by every tyre fitted from the same sample set.
    Surrogate {
        /// The fitted surrogate.
        surrogate: Arc<RrcSurrogate>,
        /// What to do outside its (extended) validity region.
        policy: OutsidePolicy,
    },
    /// The declared label RRC with VECTO's load law.
    Declared {
        /// Label RRC at the ISO 28580 load [-] (kg/t / 1000).
        rrc_iso: f64,
        /// ISO 28580 test load \[N\].
        fz_iso_n: f64,
    },
    /// The label RRC carried to the operating conditions by the surrogate:
    /// `RRC = RRC_label · S(conditions) / S(ISO 28580 test conditions)`; VECTO's load law where
    /// the surrogate cannot evaluate either point.
    Anchored {
        /// The fitted surrogate.
        surrogate: Arc<RrcSurrogate>,
        /// Label RRC at the ISO 28580 test conditions [-] (kg/t / 1000).
        rrc_iso: f64,
        /// ISO 28580 test load \[N\].
        fz_iso_n: f64,
        /// ISO 28580 test pressure: the rated (sidewall) pressure \[kPa\].
        test_pressure_kpa: f64,
    },
}

impl TyreRrc {
    /// Which model this is.
    pub fn model(&self) -> RrcChoice {
        match self {
            TyreRrc::Surrogate { .. } => RrcChoice::Surrogate,
            TyreRrc::Declared { .. } => RrcChoice::Declared,
            TyreRrc::Anchored { .. } => RrcChoice::Anchored,
        }
    }
}

/// A validated tyre: a [`TyreSpec`] checked once, with its geometry resolved and its RRC model
/// chosen. It cannot hold an invalid value; read its inputs through `Deref` (`tyre.pressure_kpa`)
/// and its resolved values through [`Tyre::geometry`] and [`Tyre::rrc`].
#[derive(Debug, Clone)]
pub struct Tyre {
    spec: TyreSpec,
    geometry: TyreGeometry,
    rating: TyreRating,
    rrc: TyreRrc,
}

impl std::ops::Deref for Tyre {
    type Target = TyreSpec;
    fn deref(&self) -> &TyreSpec {
        &self.spec
    }
}

impl PartialEq for Tyre {
    fn eq(&self, other: &Self) -> bool {
        self.spec == other.spec && self.rrc.model() == other.rrc.model()
    }
}

impl Serialize for Tyre {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        self.spec.serialize(s)
    }
}

impl TryFrom<TyreSpec> for Tyre {
    type Error = Error;
    /// Validate with the default RRC setup (the shipped surrogate, `error` policy).
    fn try_from(spec: TyreSpec) -> Result<Self> {
        Tyre::new(spec, &RrcSetup::default())
    }
}

impl Tyre {
    /// Check `spec` once: resolve the size and defaults, check every range, and choose the RRC
    /// model (the tyre's own `rrc_model`, else `rrc.model`). Error fields are relative to the
    /// tyre (`pressure_kpa`, `size`); callers prefix them (`tyre.front.pressure_kpa`).
    pub fn new(spec: TyreSpec, rrc: &RrcSetup) -> Result<Self> {
        let geometry = resolve_geometry(&spec)?;
        let rating = resolve_rating(&spec, &geometry)?;
        spec.wear.validate_at("wear")?;
        spec.temperature.validate_at("temperature")?;
        crate::error::at("cornering", spec.cornering.validate())?;
        crate::error::at("friction", spec.friction.validate())?;
        // The stiffness laws' and eq 27's inputs, checked here once (the evaluation path
        // computes with them unchecked): the laws at the tyre's pressure and a unit load.
        stiffness::longitudinal_slip_stiffness_n(1.0, spec.pressure_kpa, &spec.slip_stiffness)?;
        stiffness::vertical_stiffness_n_per_m(
            spec.pressure_kpa,
            geometry.width_mm,
            geometry.diameter_mm,
            &spec.vertical_stiffness,
        )?;
        temperature::TyreThermalGeometry::from_tyre_dimensions(
            geometry.diameter_mm,
            geometry.width_mm,
            geometry.rim_diameter_in,
        )?;
        if let Some(c) = &spec.currency
            && (c.trim().is_empty() || c.len() > 8)
        {
            return Err(Error::invalid(
                "currency",
                "must be a currency code such as \"SEK\" or \"EUR\"",
            ));
        }
        let model = spec.rrc_model.unwrap_or(rrc.model);
        let label = rating.label_rrc_kg_per_t.map(|r| r / 1000.0);
        let rrc = match (model, label) {
            (RrcChoice::Surrogate, _) | (RrcChoice::Anchored, None) => TyreRrc::Surrogate {
                surrogate: rrc.surrogate()?,
                policy: rrc.policy,
            },
            (RrcChoice::Declared, None) => {
                return Err(Error::invalid(
                    "declared_rrc_kg_per_t",
                    "the declared RRC model needs the tyre's label RRC (declared_rrc_kg_per_t or rrc_class)",
                ));
            }
            (RrcChoice::Declared, Some(rrc_iso)) => TyreRrc::Declared {
                rrc_iso,
                fz_iso_n: rating.fz_iso_n,
            },
            (RrcChoice::Anchored, Some(rrc_iso)) => TyreRrc::Anchored {
                surrogate: rrc.surrogate()?,
                rrc_iso,
                fz_iso_n: rating.fz_iso_n,
                test_pressure_kpa: rating.rated_pressure_kpa,
            },
        };
        Ok(Tyre {
            spec,
            geometry,
            rating,
            rrc,
        })
    }

    /// The inputs as given.
    pub fn spec(&self) -> &TyreSpec {
        &self.spec
    }

    /// The RRC setup this tyre was validated with (its surrogate and policy, or declared).
    pub fn rrc_setup(&self) -> RrcSetup {
        match &self.rrc {
            TyreRrc::Surrogate { surrogate, policy } => RrcSetup {
                model: RrcChoice::Surrogate,
                policy: *policy,
                surrogate: Some(surrogate.clone()),
            },
            TyreRrc::Declared { .. } => RrcSetup {
                model: RrcChoice::Declared,
                ..RrcSetup::default()
            },
            TyreRrc::Anchored { surrogate, .. } => RrcSetup {
                model: RrcChoice::Anchored,
                policy: OutsidePolicy::default(),
                surrogate: Some(surrogate.clone()),
            },
        }
    }

    /// Validate another spec with this tyre's RRC setup (for design points and sweeps).
    pub fn with_spec(&self, spec: TyreSpec) -> Result<Tyre> {
        Tyre::new(spec, &self.rrc_setup())
    }

    /// Resolved geometry.
    pub fn geometry(&self) -> &TyreGeometry {
        &self.geometry
    }

    /// The RRC model and its data.
    pub fn rrc(&self) -> &TyreRrc {
        &self.rrc
    }

    /// Ratings and label.
    pub fn rating(&self) -> &TyreRating {
        &self.rating
    }
}

impl TyreSpec {
    /// Resolve the size and defaults and check the geometry's ranges (error fields relative to
    /// the tyre, e.g. `size`, `diameter_mm`).
    pub fn geometry(&self) -> Result<TyreGeometry> {
        resolve_geometry(self)
    }

    /// Check the geometry, the ratings and the label (what does not need an RRC setup), with
    /// error fields relative to the tyre.
    pub fn check(&self) -> Result<()> {
        let g = resolve_geometry(self)?;
        resolve_rating(self, &g).map(|_| ())
    }
}

/// Resolve size and defaults and check every range of `t` (no allocation unless it fails).
fn resolve_geometry(t: &TyreSpec) -> Result<TyreGeometry> {
    let from_size = match &t.size {
        Some(s) => {
            let z = parse_tyre_size(s).map_err(|e| match e {
                Error::Invalid { message, .. } => Error::invalid("size", message),
                e => e,
            })?;
            Some((z.width_mm, z.aspect_pct, z.rim_in))
        }
        None => None,
    };
    let width = t
        .width_mm
        .or(from_size.map(|s| s.0))
        .ok_or_else(|| Error::invalid("width_mm", "give width_mm or size"))?;
    let rim = t
        .rim_diameter_in
        .or(from_size.map(|s| s.2))
        .ok_or_else(|| Error::invalid("rim_diameter_in", "give rim_diameter_in or size"))?;
    let diameter = match (t.diameter_mm, from_size) {
        (Some(d), _) => d,
        (None, Some((w, a, r))) => nominal_diameter_mm(w, a, r),
        (None, None) => return Err(Error::invalid("diameter_mm", "give diameter_mm or size")),
    };
    check_range("diameter_mm", diameter, 500.0, 1500.0)?;
    check_range("width_mm", width, 150.0, 700.0)?;
    check_range("rim_diameter_in", rim, 15.0, 25.0)?;
    if rim * 25.4 >= diameter {
        return Err(Error::invalid(
            "rim_diameter_in",
            "the rim must be smaller than the outer diameter",
        ));
    }
    check_range("pressure_kpa", t.pressure_kpa, 100.0, 1500.0)?;
    check_range("tread_depth_mm", t.tread_depth_mm, 0.5, 40.0)?;
    check_non_negative("min_tread_depth_mm", t.min_tread_depth_mm)?;
    if t.min_tread_depth_mm >= t.tread_depth_mm {
        return Err(Error::invalid(
            "min_tread_depth_mm",
            format!(
                "must be below tread_depth_mm ({}), got {}",
                t.tread_depth_mm, t.min_tread_depth_mm
            ),
        ));
    }
    let groove = 0.5 * (t.tread_depth_mm + t.min_tread_depth_mm);
    check_non_negative("price", t.price)?;
    check_non_negative("casing_value", t.casing_value)?;
    check_non_negative("fitting_cost", t.fitting_cost)?;
    if t.casing_value > t.price {
        return Err(Error::invalid(
            "casing_value",
            format!(
                "must not exceed the tyre's price ({}), got {}",
                t.price, t.casing_value
            ),
        ));
    }
    let table = t.size.as_deref().and_then(rating::size_rating);
    let mass = match t.mass_kg {
        Some(m) => {
            check_range("mass_kg", m, 5.0, 300.0)?;
            m
        }
        None => table
            .map(|r| r.mass_kg)
            .unwrap_or_else(|| rating::design_mass_kg(diameter, width, rim)),
    };
    let inertia = t
        .wheel_inertia_kg_m2
        .unwrap_or_else(|| rating::wheel_inertia_kg_m2(mass, diameter));
    check_non_negative("wheel_inertia_kg_m2", inertia)?;
    let rr_mm = t
        .rolling_radius_mm
        .unwrap_or(diameter * VECTO_ROLLING_FACTOR / (2.0 * std::f64::consts::PI));
    check_range("rolling_radius_mm", rr_mm, 0.4 * diameter, 0.5 * diameter)?;
    Ok(TyreGeometry {
        diameter_mm: diameter,
        width_mm: width,
        rim_diameter_in: rim,
        rolling_radius_m: rr_mm / 1000.0,
        groove_mm: groove,
        new_groove_mm: t.tread_depth_mm,
        inertia_kg_m2: inertia,
        mass_kg: mass,
    })
}

/// Resolve the load rating, speed rating and label of `t` (fields relative to the tyre).
fn resolve_rating(t: &TyreSpec, g: &TyreGeometry) -> Result<TyreRating> {
    let table = t.size.as_deref().and_then(rating::size_rating);
    let li = match &t.load_index {
        Some(s) => Some(s.parse::<rating::LoadIndex>()?),
        None => table.map(|r| r.load_index),
    };
    let source = match (&t.load_index, li) {
        (Some(_), _) => RatingSource::Tyre,
        (None, Some(_)) => RatingSource::SizeTable,
        (None, None) => RatingSource::DesignLaw,
    };
    let rated_pressure_kpa = match t.max_pressure_kpa {
        Some(p) => {
            check_range("max_pressure_kpa", p, 300.0, 1200.0)?;
            p
        }
        None => table
            .map(|r| r.rated_pressure_kpa)
            .unwrap_or(rating::DESIGN_RATED_PRESSURE_KPA),
    };
    let (single_kg, dual_kg) = match li {
        Some(li) => (
            rating::load_index_kg(li.single)?,
            li.dual.map(rating::load_index_kg).transpose()?,
        ),
        None => {
            let s = rating::design_capacity_kg(g.diameter_mm, g.width_mm, g.rim_diameter_in)
                * (rated_pressure_kpa / rating::DESIGN_RATED_PRESSURE_KPA)
                    .powf(rating::LOAD_INFLATION_EXPONENT);
            (s, Some(s * rating::DESIGN_DUAL_RATIO))
        }
    };
    let speed = match (&t.speed_symbol, table) {
        (Some(sym), _) => Some((sym.trim().to_string(), rating::speed_symbol_kmh(sym)?)),
        (None, Some(r)) if t.load_index.is_none() => Some((
            r.speed_symbol.to_string(),
            rating::speed_symbol_kmh(r.speed_symbol)?,
        )),
        _ => None,
    };
    let class = t
        .rrc_class
        .as_deref()
        .map(|c| c.parse::<rating::LabelClass>())
        .transpose()
        .map_err(|e| e.prefixed("rrc"))
        .map_err(|e| match e {
            Error::Invalid { message, .. } => Error::invalid("rrc_class", message),
            e => e,
        })?;
    if let Some(r) = t.declared_rrc_kg_per_t {
        check_range("declared_rrc_kg_per_t", r, 1.0, 20.0)?;
    }
    let (label, rrc_class, band) = match (t.declared_rrc_kg_per_t, class) {
        (Some(r), Some(c)) => {
            if rating::rrc_class_of(r) != c {
                let (lo, hi) = rating::rrc_class_band_kg_per_t(c);
                return Err(Error::invalid(
                    "rrc_class",
                    format!(
                        "class {c} means {lo}–{hi} kg/t, but declared_rrc_kg_per_t is {r} (class {})",
                        rating::rrc_class_of(r)
                    ),
                ));
            }
            (Some(r), Some(c), None)
        }
        (Some(r), None) => (Some(r), Some(rating::rrc_class_of(r)), None),
        (None, Some(c)) => (
            Some(rating::rrc_class_mid_kg_per_t(c)),
            Some(c),
            Some(rating::rrc_class_band_kg_per_t(c)),
        ),
        (None, None) => (None, None, None),
    };
    let wet_grip_class = match t.wet_grip_class.as_deref() {
        Some(c) => c.parse().map_err(|e: Error| match e {
            Error::Invalid { message, .. } => Error::invalid("wet_grip_class", message),
            e => e,
        })?,
        None => rating::LabelClass::C,
    };
    let fz_iso_n = match t.fz_iso_n {
        Some(f) => {
            check_range("fz_iso_n", f, 5_000.0, 80_000.0)?;
            f
        }
        None => rating::ISO28580_LOAD_FRACTION * single_kg * crate::units::G,
    };
    Ok(TyreRating {
        load_index: li,
        source,
        single_kg,
        dual_kg,
        rated_pressure_kpa,
        speed,
        label_rrc_kg_per_t: label,
        rrc_class,
        rrc_band_kg_per_t: band,
        wet_grip_class,
        fz_iso_n,
    })
}

/// The tyres of a fitment as written: one [`TyreSpec`] per axle position.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitmentSpec {
    /// Steer-axle tyre.
    pub front: TyreSpec,
    /// Drive-axle tyre.
    pub rear: TyreSpec,
    /// Semitrailer tyre (a tractor-semitrailer only); `None`: the drive tyre.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trailer: Option<TyreSpec>,
}

impl FitmentSpec {
    /// The same tyre on every axle.
    pub fn same(t: TyreSpec) -> Self {
        FitmentSpec {
            front: t.clone(),
            rear: t,
            trailer: None,
        }
    }

    /// A short name: the tyre's name, or `steer + drive` (`+ trailer` when it differs).
    pub fn name(&self) -> String {
        fitment_name(
            &self.front.name,
            &self.rear.name,
            self.trailer.as_ref().map(|t| t.name.as_str()),
        )
    }
}

fn fitment_name(front: &str, rear: &str, trailer: Option<&str>) -> String {
    let two = if front == rear {
        front.to_string()
    } else {
        format!("{front} + {rear}")
    };
    match trailer {
        Some(t) if t != rear => format!("{front} + {rear} + {t}"),
        _ => two,
    }
}

/// The tyres on a truck, validated: one [`Tyre`] per axle position (the thesis uses one model
/// everywhere).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitment {
    /// Steer-axle tyre.
    pub front: Tyre,
    /// Drive-axle tyre.
    pub rear: Tyre,
    /// Semitrailer tyre; `None`: the drive tyre (see [`Fitment::trailer`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trailer: Option<Tyre>,
}

impl Fitment {
    /// Validate the tyres of `spec`; errors name `tyre.front.*` / `tyre.rear.*` /
    /// `tyre.trailer.*`.
    pub fn new(spec: &FitmentSpec, rrc: &RrcSetup) -> Result<Self> {
        Ok(Fitment {
            front: Tyre::new(spec.front.clone(), rrc).map_err(|e| e.prefixed("tyre.front"))?,
            rear: Tyre::new(spec.rear.clone(), rrc).map_err(|e| e.prefixed("tyre.rear"))?,
            trailer: match &spec.trailer {
                Some(t) => Some(Tyre::new(t.clone(), rrc).map_err(|e| e.prefixed("tyre.trailer"))?),
                None => None,
            },
        })
    }

    /// The same validated tyre on every axle.
    pub fn same(t: Tyre) -> Self {
        Fitment {
            front: t.clone(),
            rear: t,
            trailer: None,
        }
    }

    /// The tyre on the semitrailer's axles: its own, or the drive tyre.
    pub fn trailer(&self) -> &Tyre {
        self.trailer.as_ref().unwrap_or(&self.rear)
    }

    /// A short name: the tyre's name, or `steer + drive` (`+ trailer` when it differs).
    pub fn name(&self) -> String {
        fitment_name(
            &self.front.name,
            &self.rear.name,
            self.trailer.as_ref().map(|t| t.name.as_str()),
        )
    }

    /// The inputs as given.
    pub fn spec(&self) -> FitmentSpec {
        FitmentSpec {
            front: self.front.spec.clone(),
            rear: self.rear.spec.clone(),
            trailer: self.trailer.as_ref().map(|t| t.spec.clone()),
        }
    }
}

impl TryFrom<&FitmentSpec> for Fitment {
    type Error = Error;
    fn try_from(spec: &FitmentSpec) -> Result<Self> {
        Fitment::new(spec, &RrcSetup::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn geometry_from_size_matches_vecto_radius() {
        let t = TyreSpec {
            name: "t".into(),
            price: 2876.0,
            ..TyreSpec::default()
        };
        let g = *Tyre::try_from(t.clone()).unwrap().geometry();
        assert!((g.diameter_mm - 1012.5).abs() < 1e-9);
        // VECTO 40t generic vehicle: rdyn 488.2675 mm for 315/70 R22.5.
        assert!((g.rolling_radius_m * 1000.0 - 488.27).abs() < 0.05);
        let mut bad = t.clone();
        bad.pressure_kpa = -1.0;
        let e = Tyre::try_from(bad).unwrap_err().to_string();
        assert!(e.starts_with("pressure_kpa"), "{e}");
    }
}
