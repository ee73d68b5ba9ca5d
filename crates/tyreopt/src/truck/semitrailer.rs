//! A semitrailer on the truck's fifth wheel: the truck is then a tractor, the payload rides on
//! the semitrailer, and the semitrailer's axle group carries its own tyres (docs/MULTI-AXLE.md).
//!
//! Statics on level ground (docs/MULTI-AXLE.md §1; positions from the kingpin rearwards):
//!
//! ```text
//! m2 = trailer curb + payload,  d = (m_c·d_c + m_p·d_p)/m2       trailer CoG behind the kingpin
//! N3 = m2·g·d/l2                 Fz_k = m2·g·(l2 − d)/l2          trailer axles, kingpin
//! N2 = (m1·g·a1 + Fz_k·x_k)/L    N1 = m1·g + Fz_k − N2            tractor drive, steer
//! ```
//!
//! VECTO's declaration mode does not use statics: it splits the combination's whole mass by
//! fixed shares (group 5 LongHaul: steer 20 %, drive 25 %, trailer 55 %, `SegmentTable.csv`),
//! which at low payloads puts more on the trailer axles than the semitrailer weighs. A spec can
//! ask for that split ([`AxleShares`]) so that tyreopt reproduces VECTO's rolling resistance;
//! every other use gets statics.
//!
//! **Drawbar (full) trailer** (`coupling = "drawbar"`, docs/MULTI-AXLE.md §10): the trailer
//! stands on its own axles (a turntable front axle and a rear group), so it puts no vertical
//! load on the truck; the drawbar, pinned at both ends, carries only the pull. Then the truck is
//! a rigid with its own platform, positions on the trailer run from its front axle, and the
//! payload is shared between the truck's platform and the trailer's load space in proportion
//! to their capacities (both filled to the same fraction):
//!
//! ```text
//! N3 = m2·g,  Fz_k = 0                          trailer axles, hitch
//! p_truck = p·c1/(c1 + c2),  p_trailer = p·c2/(c1 + c2)
//! ```
//!
//! The trailer's axles are one position group at their mean load per tyre (RRC, wear); its
//! front and rear axle loads, W·(l − d)/l and W·d/l, are given by
//! [`SemitrailerSpec::drawbar_axle_loads_n`].

use serde::{Deserialize, Serialize};

use super::LoadType;
use crate::error::{Error, Result, check_non_negative, check_positive, check_range};

/// The combination's mass split over the three position groups as fixed shares (VECTO's
/// declaration `AxleWeightShare`s), used instead of statics when given.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxleShares {
    /// Share of the total weight on the steer axle [-].
    pub steer: f64,
    /// Share on the drive axle [-].
    pub drive: f64,
    /// Share on the semitrailer's axles [-].
    pub trailer: f64,
}

/// How a trailer is coupled to the truck.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Coupling {
    /// A semitrailer on the fifth wheel: its kingpin load sits on the tractor.
    #[default]
    FifthWheel,
    /// A drawbar (full) trailer on its own axles: no vertical load on the truck.
    Drawbar,
}

impl Coupling {
    /// Whether this is the default, [`Coupling::FifthWheel`] (for `skip_serializing_if`).
    pub fn is_fifth_wheel(&self) -> bool {
        *self == Coupling::FifthWheel
    }
}

/// A trailer as written in the truck's TOML (`[semitrailer]`, or `[trailer]`): a semitrailer,
/// or with `coupling = "drawbar"` a drawbar trailer. Positions are measured from the kingpin
/// (a drawbar trailer: its front axle) rearwards \[m\]; heights from the ground \[m\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SemitrailerSpec {
    /// Name for reports.
    pub name: String,
    /// `fifth-wheel` (default) or `drawbar`.
    #[serde(default, skip_serializing_if = "Coupling::is_fifth_wheel")]
    pub coupling: Coupling,
    /// Curb mass of the semitrailer (body included, no payload) \[kg\].
    pub curb_mass_kg: f64,
    /// Curb centre of gravity behind the kingpin \[m\].
    pub curb_cog_x_m: f64,
    /// Curb centre-of-gravity height \[m\].
    pub curb_cog_height_m: f64,
    /// Kingpin (fifth-wheel centre) behind the tractor's front axle \[m\]; a drawbar trailer:
    /// the hitch (drawbar eye) behind the truck's front axle.
    pub fifth_wheel_x_m: f64,
    /// Fifth-wheel (coupling) height \[m\]; a drawbar trailer: the hitch height.
    pub fifth_wheel_height_m: f64,
    /// Kingpin to the centre of the semitrailer's axle group \[m\]; a drawbar trailer: front
    /// axle to rear axle (its wheelbase).
    pub axle_group_x_m: f64,
    /// Number of semitrailer axles (1–3; a drawbar trailer 2–4, front and rear together); they
    /// share the group's load equally (air suspension with load equalisation).
    pub axles: u32,
    /// Spacing of neighbouring semitrailer axles \[m\] (for the group's scrub and reporting); a
    /// drawbar trailer: within its rear group (0 with a single rear axle: the turntable steers
    /// the front axle, so it does not scrub against the rear).
    pub axle_spacing_m: f64,
    /// Tyres per semitrailer axle (2 single, 4 twin).
    pub tyres_per_axle: u32,
    /// Front end of the load space behind the kingpin \[m\].
    pub platform_start_x_m: f64,
    /// Rear end of the load space behind the kingpin \[m\].
    pub platform_end_x_m: f64,
    /// Payload capacity \[kg\]; solid load of this mass fills the load space.
    pub payload_capacity_kg: f64,
    /// Centre of gravity of a liquid load behind the kingpin \[m\]; default: load-space middle.
    #[serde(default)]
    pub liquid_cog_x_m: Option<f64>,
    /// Payload centre-of-gravity height \[m\].
    pub payload_cog_height_m: f64,
    /// Toe of the semitrailer axles \[deg\] (default 0).
    #[serde(default)]
    pub toe_deg: f64,
    /// Technically permitted load of the semitrailer's axle group \[kg\].
    pub permitted_group_kg: f64,
    /// Mass of each tyre that `curb_mass_kg` includes \[kg\] (default: the truck's
    /// `curb_tyre_mass_kg`); a fitment's trailer tyres change the mass by the difference.
    #[serde(default)]
    pub curb_tyre_mass_kg: Option<f64>,
    /// Fixed axle-load shares instead of statics (VECTO declaration mode only).
    #[serde(default)]
    pub axle_shares: Option<AxleShares>,
}

/// Static loads of a tractor-semitrailer's trailer side on level ground.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrailerLoads {
    /// Semitrailer mass with payload \[kg\].
    pub mass_kg: f64,
    /// Its centre of gravity behind the kingpin \[m\].
    pub cog_x_m: f64,
    /// Its centre-of-gravity height \[m\].
    pub cog_height_m: f64,
    /// Vertical kingpin load on the fifth wheel \[N\].
    pub kingpin_n: f64,
    /// Load on the semitrailer's axle group (all axles) \[N\].
    pub axles_n: f64,
}

impl SemitrailerSpec {
    /// The trailer's unit name for reports: `semitrailer` or `drawbar-trailer`.
    pub fn unit(&self) -> &'static str {
        match self.coupling {
            Coupling::FifthWheel => "semitrailer",
            Coupling::Drawbar => "drawbar-trailer",
        }
    }

    /// Check every field; errors name `truck.semitrailer.<field>`.
    pub fn validate(&self, tractor_wheelbase_m: f64) -> Result<()> {
        let f = |k: &str| format!("truck.semitrailer.{k}");
        check_positive(&f("curb_mass_kg"), self.curb_mass_kg)?;
        check_positive(&f("axle_group_x_m"), self.axle_group_x_m)?;
        check_range(
            &f("curb_cog_x_m"),
            self.curb_cog_x_m,
            0.0,
            self.axle_group_x_m,
        )?;
        check_positive(&f("curb_cog_height_m"), self.curb_cog_height_m)?;
        // a fifth wheel sits over the drive axle(s); a drawbar hitch at the end of the frame
        let (hitch_max, axles) = match self.coupling {
            Coupling::FifthWheel => (tractor_wheelbase_m + 1.5, 1..=3),
            Coupling::Drawbar => (tractor_wheelbase_m + 4.0, 2..=4),
        };
        check_range(&f("fifth_wheel_x_m"), self.fifth_wheel_x_m, 0.0, hitch_max)?;
        check_positive(&f("fifth_wheel_height_m"), self.fifth_wheel_height_m)?;
        if !axles.contains(&self.axles) {
            return Err(Error::invalid(
                f("axles"),
                format!(
                    "must be {} to {} for this coupling, got {}",
                    axles.start(),
                    axles.end(),
                    self.axles
                ),
            ));
        }
        if self.coupling == Coupling::Drawbar && self.axle_shares.is_some() {
            return Err(Error::invalid(
                f("axle_shares"),
                "VECTO's fixed shares are for a semitrailer; a drawbar trailer takes statics",
            ));
        }
        check_range(&f("axle_spacing_m"), self.axle_spacing_m, 0.0, 3.0)?;
        if !matches!(self.tyres_per_axle, 2 | 4) {
            return Err(Error::invalid(
                f("tyres_per_axle"),
                format!(
                    "must be 2 (single) or 4 (twin), got {}",
                    self.tyres_per_axle
                ),
            ));
        }
        check_non_negative(&f("platform_start_x_m"), self.platform_start_x_m)?;
        if self.platform_end_x_m.partial_cmp(&self.platform_start_x_m)
            != Some(std::cmp::Ordering::Greater)
        {
            return Err(Error::invalid(
                f("platform_end_x_m"),
                format!(
                    "must be greater than platform_start_x_m ({}), got {}",
                    self.platform_start_x_m, self.platform_end_x_m
                ),
            ));
        }
        check_positive(&f("payload_capacity_kg"), self.payload_capacity_kg)?;
        if let Some(x) = self.liquid_cog_x_m {
            check_range(
                &f("liquid_cog_x_m"),
                x,
                self.platform_start_x_m,
                self.platform_end_x_m,
            )?;
        }
        check_positive(&f("payload_cog_height_m"), self.payload_cog_height_m)?;
        check_range(&f("toe_deg"), self.toe_deg, -2.0, 2.0)?;
        check_range(
            &f("permitted_group_kg"),
            self.permitted_group_kg,
            500.0,
            40_000.0,
        )?;
        if let Some(m) = self.curb_tyre_mass_kg {
            check_range(&f("curb_tyre_mass_kg"), m, 0.0, 300.0)?;
        }
        if let Some(s) = self.axle_shares {
            for (k, v) in [
                ("steer", s.steer),
                ("drive", s.drive),
                ("trailer", s.trailer),
            ] {
                check_range(&f(&format!("axle_shares.{k}")), v, 0.01, 0.98)?;
            }
            let sum = s.steer + s.drive + s.trailer;
            if (sum - 1.0).abs() > 1e-6 {
                return Err(Error::invalid(
                    f("axle_shares"),
                    format!("steer + drive + trailer must be 1, got {sum}"),
                ));
            }
        }
        Ok(())
    }

    /// Number of tyres on the semitrailer.
    pub fn tyres(&self) -> u32 {
        self.axles * self.tyres_per_axle
    }

    /// Payload centre of gravity behind the kingpin \[m\] for the load type (as the rigid's
    /// platform: liquid at its point, solid stacked from the front).
    pub fn payload_cog_x_m(&self, payload_kg: f64, load: LoadType) -> f64 {
        super::payload_cog_x_m(
            self.platform_start_x_m,
            self.platform_end_x_m,
            self.payload_capacity_kg,
            self.liquid_cog_x_m,
            payload_kg,
            load,
        )
    }

    /// A drawbar trailer's (front, rear) axle loads \[N\] on level ground for its loads `tr`:
    /// W·(l − d)/l on the front axle, W·d/l on the rear (`l` = `axle_group_x_m`).
    pub fn drawbar_axle_loads_n(&self, tr: &TrailerLoads) -> (f64, f64) {
        let rear = tr.axles_n * tr.cog_x_m / self.axle_group_x_m;
        (tr.axles_n - rear, rear)
    }

    /// Statics of the loaded trailer on level ground (kingpin and axle-group loads; a drawbar
    /// trailer puts its whole weight on its own axles).
    pub fn loads(&self, payload_kg: f64, load: LoadType) -> TrailerLoads {
        let m2 = self.curb_mass_kg + payload_kg;
        let d = (self.curb_mass_kg * self.curb_cog_x_m
            + payload_kg * self.payload_cog_x_m(payload_kg, load))
            / m2;
        let h = (self.curb_mass_kg * self.curb_cog_height_m
            + payload_kg * self.payload_cog_height_m)
            / m2;
        let axles = match self.coupling {
            Coupling::FifthWheel => m2 * crate::units::G * d / self.axle_group_x_m,
            Coupling::Drawbar => m2 * crate::units::G,
        };
        TrailerLoads {
            mass_kg: m2,
            cog_x_m: d,
            cog_height_m: h,
            kingpin_n: m2 * crate::units::G - axles,
            axles_n: axles,
        }
    }
}
