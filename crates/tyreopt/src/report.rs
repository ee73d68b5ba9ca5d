//! The one output schema. Tables, JSON, CSV and plots are views of [`Report`].
//!
//! Keys are stable: `distance_km`, `duration_s`, `mean_speed_kmh`, `fuel.*`, `energy_kwh.*`,
//! `rrc.*`, `wear.*`, `cost.*`, `co2.*`, `constraints.*`, `feasible`, `warnings`.

use crate::constraints::{HandlingResult, LimitsResult, RideResult, StartabilityResult};
use crate::cost::{CostBreakdown, CostMode};
use crate::truck::LoadType;
use crate::tyre::RrcChoice;
use serde::{Deserialize, Serialize};

/// Fuel results.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Fuel {
    /// Fuel consumption [L/100 km].
    pub l_per_100km: f64,
    /// Fuel used over the mission \[L\].
    pub litres: f64,
    /// Fuel used over the mission \[kg\].
    pub kg: f64,
    /// Mean brake-specific fuel consumption over positive engine work [g/kWh].
    pub bsfc_g_per_kwh: f64,
}

/// Energy bookkeeping \[kWh\]; `engine_positive = roll_steer + roll_drive + roll_trailer + air +
/// grade + inertia + brake + engine_drag + driveline_loss + retarder + aux` (see `drive` module
/// docs).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyKwh {
    /// Work against the steer axle's rolling resistance \[kWh\].
    pub roll_steer: f64,
    /// Work against the drive axle's rolling resistance \[kWh\].
    pub roll_drive: f64,
    /// Work against the semitrailer axles' rolling resistance \[kWh\] (0 without one).
    pub roll_trailer: f64,
    /// Aerodynamic work \[kWh\].
    pub air: f64,
    /// Net potential energy change (signed) \[kWh\].
    pub grade: f64,
    /// Net kinetic energy change (signed) \[kWh\].
    pub inertia: f64,
    /// Service brake: braking beyond what engine drag, driveline losses and retarder drag
    /// absorb (VECTO's `E_brake`) \[kWh\].
    pub brake: f64,
    /// Absorbed by the motored engine (fuel cut) \[kWh\].
    pub engine_drag: f64,
    /// Gearbox, final drive, clutch and drive-tyre slip losses \[kWh\].
    pub driveline_loss: f64,
    /// A retarder's idling drag (VECTO's `E_ret_loss`) \[kWh\]; 0 without one.
    pub retarder: f64,
    /// Of `driveline_loss`, the drive tyres' longitudinal slip \[kWh\] (information).
    pub tyre_slip: f64,
    /// Auxiliaries \[kWh\].
    pub aux: f64,
    /// Of `aux`, the part while the engine is motored (then the wheels drive the auxiliaries;
    /// VECTO's `E_clutch_neg` includes it) \[kWh\] (information).
    pub aux_motored: f64,
    /// Positive engine work \[kWh\].
    pub engine_positive: f64,
}

impl EnergyKwh {
    /// Sum of the demand and loss terms; equals `engine_positive` to rounding.
    pub fn demand_sum(&self) -> f64 {
        self.roll_steer
            + self.roll_drive
            + self.roll_trailer
            + self.air
            + self.grade
            + self.inertia
            + self.brake
            + self.engine_drag
            + self.driveline_loss
            + self.retarder
            + self.aux
    }
}

/// Rolling-resistance summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RrcSummary {
    /// Model used on each axle; JSON: `surrogate` or `declared`, `front/rear` when they differ.
    pub model: RrcModels,
    /// Distance-weighted mean front RRC [-].
    pub front_mean: f64,
    /// Distance-weighted mean rear RRC [-].
    pub rear_mean: f64,
    /// Front RRC of a new tyre (full groove) [-]; `front_mean` is the life average.
    pub front_mean_new: f64,
    /// Rear RRC of a new tyre (full groove) [-]; `rear_mean` is the life average.
    pub rear_mean_new: f64,
    /// Share of the RRC tables' speed points outside the surrogate's validity region (and its
    /// extended region), clamped under the `clamp` policy [-].
    pub outside_validity_fraction: f64,
}

/// The RRC model of each axle. Serialised as one word when both axles use the same model, else as
/// `front/rear` (e.g. `surrogate/declared`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct RrcModels {
    /// Steer axle.
    pub front: RrcChoice,
    /// Drive axle.
    pub rear: RrcChoice,
}

impl RrcModels {
    fn word(c: RrcChoice) -> &'static str {
        c.as_str()
    }
}

impl std::fmt::Display for RrcModels {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.front == self.rear {
            f.write_str(Self::word(self.front))
        } else {
            write!(f, "{}/{}", Self::word(self.front), Self::word(self.rear))
        }
    }
}

impl Serialize for RrcModels {
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for RrcModels {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let text = String::deserialize(d)?;
        let one = |w: &str| -> std::result::Result<RrcChoice, D::Error> {
            w.parse().map_err(serde::de::Error::custom)
        };
        Ok(match text.split_once('/') {
            Some((f, r)) => RrcModels {
                front: one(f)?,
                rear: one(r)?,
            },
            None => {
                let c = one(&text)?;
                RrcModels { front: c, rear: c }
            }
        })
    }
}

/// Tyre wear results.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Wear {
    /// Front tyre wear [mm/100 km].
    pub front_mm_per_100km: f64,
    /// Rear tyre wear [mm/100 km].
    pub rear_mm_per_100km: f64,
    /// Front tyre life to the minimum depth \[km\].
    pub front_life_km: f64,
    /// Rear tyre life to the minimum depth \[km\].
    pub rear_life_km: f64,
    /// Distance-weighted mean front surface temperature [°C].
    pub front_surface_temp_c: f64,
    /// Distance-weighted mean rear surface temperature [°C].
    pub rear_surface_temp_c: f64,
    /// Share of the front wear by slip source [-] (adds to 1).
    pub front_sources: WearShares,
    /// Share of the rear wear by slip source [-] (adds to 1).
    pub rear_sources: WearShares,
    /// What the `lateral` share stands for: the road's curvature, or the mission's assumed
    /// lateral-acceleration allowance on a road without curvature (VECTO cycles have none).
    pub lateral_source: String,
    /// The worst-wearing axle group of each position (`steer`, `drive`, `tag`, `trailer`, in
    /// the vehicle's order), for vehicles with more axle groups than the rigid's steer and drive
    /// (whose `front_*` and `rear_*` say it all; absent then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub by_position: Option<Vec<PositionWear>>,
}

/// The worst-wearing axle group at one position.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PositionWear {
    /// `steer`, `drive`, `tag` or `trailer`.
    pub position: String,
    /// The group's unit (`rigid`, `tractor`, `semitrailer`, `drawbar-trailer`).
    pub unit: String,
    /// The group's tyre.
    pub tyre: String,
    /// Wear [mm/100 km].
    pub wear_mm_per_100km: f64,
    /// Life to the minimum depth \[km\].
    pub life_km: f64,
}

impl PositionWear {
    /// The worst group of each position among `axles`, positions in their first order; `None`
    /// for two groups or fewer (a rigid's steer and drive).
    pub fn worst_of(axles: &[AxleReport]) -> Option<Vec<PositionWear>> {
        if axles.len() <= 2 {
            return None;
        }
        let mut out: Vec<PositionWear> = Vec::new();
        for a in axles {
            let w = PositionWear {
                position: a.position.clone(),
                unit: a.unit.clone(),
                tyre: a.tyre.clone(),
                wear_mm_per_100km: a.wear_mm_per_100km,
                life_km: a.life_km,
            };
            match out.iter_mut().find(|p| p.position == a.position) {
                Some(p) if a.wear_mm_per_100km > p.wear_mm_per_100km => *p = w,
                Some(_) => {}
                None => out.push(w),
            }
        }
        Some(out)
    }
}

/// Shares of an axle's wear by the slip that causes it [-].
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct WearShares {
    /// Longitudinal slip while driving.
    pub traction: f64,
    /// Longitudinal slip while braking.
    pub braking: f64,
    /// Toe.
    pub toe: f64,
    /// Lateral slip in curves (see `lateral_source`).
    pub lateral: f64,
}

impl WearShares {
    /// Shares of `w` (all 0 without wear).
    pub fn of(w: &crate::drive::WearSources) -> Self {
        let t = w.traction_mm + w.braking_mm + w.toe_mm + w.lateral_mm;
        if t <= 0.0 {
            return WearShares::default();
        }
        WearShares {
            traction: w.traction_mm / t,
            braking: w.braking_mm / t,
            toe: w.toe_mm / t,
            lateral: w.lateral_mm / t,
        }
    }
}

/// Costs [currency/100 km]: the mission's prices and the [`CostBreakdown`] (read its fields
/// through `Deref`, e.g. `cost.total_per_100km`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Cost {
    /// Currency code.
    pub currency: String,
    /// `thesis` (eq 32) or `per-axle`.
    pub mode: CostMode,
    /// Fuel price [currency/L].
    pub fuel_price_per_l: f64,
    /// Distance per truck and year \[km\] (`null`: the mission gives none).
    pub annual_km: Option<f64>,
    /// Costs per truck and year (`null` without `annual_km`).
    pub per_year: Option<PerYear>,
    /// Fuel, tyre and total cost; `per_tonne_km` is `null` when empty.
    #[serde(flatten)]
    pub breakdown: CostBreakdown,
}

/// Costs per truck and year at the mission's `annual_km`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PerYear {
    /// Fuel cost [currency/year].
    pub fuel: f64,
    /// Tyre cost [currency/year].
    pub tyre: f64,
    /// Total [currency/year].
    pub total: f64,
    /// Fuel [L/year].
    pub fuel_l: f64,
}

impl std::ops::Deref for Cost {
    type Target = CostBreakdown;
    fn deref(&self) -> &CostBreakdown {
        &self.breakdown
    }
}

/// CO2 emissions.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Co2 {
    /// Tank-to-wheel CO2 [kg/100 km].
    pub kg_per_100km: f64,
}

/// Handling constraint: the [`HandlingResult`] (through `Deref`) and the axles' stiffnesses.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct HandlingReport {
    /// Understeer gradient and band check.
    #[serde(flatten)]
    pub result: HandlingResult,
    /// Distance to the nearest bound [deg/g] (negative when outside).
    pub margin_deg_per_g: f64,
    /// Front axle cornering stiffness [N/rad].
    pub c_front_n_per_rad: f64,
    /// Rear axle cornering stiffness [N/rad] (a rear group's: the sum over its axles).
    pub c_rear_n_per_rad: f64,
    /// A rear group's stiffness-weighted centre behind the front axle, L_c \[m\] (the
    /// wheelbase the understeer gradient uses); absent for a single rear axle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rear_centroid_m: Option<f64>,
    /// A rear group's equivalent wheelbase L_eq = L_c + σ²/L_c·(1 + C_r/C_f) \[m\]: the
    /// wheelbase of the two-axle vehicle that needs the same low-speed steer (docs/MULTI-AXLE.md
    /// §9); absent for a single rear axle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equivalent_wheelbase_m: Option<f64>,
}

impl std::ops::Deref for HandlingReport {
    type Target = HandlingResult;
    fn deref(&self) -> &HandlingResult {
        &self.result
    }
}

/// Ride-comfort constraint: the [`RideResult`] (through `Deref`), the margin, road and speed.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RideReport {
    /// Seat a_w, modes, label, limit and check.
    #[serde(flatten)]
    pub result: RideResult,
    /// limit − a_w [m/s²].
    pub margin_m_s2: f64,
    /// Road Φ0 used \[m³\].
    pub phi0_m3: f64,
    /// Mean moving speed of the drive [km/h].
    pub speed_kmh: f64,
}

impl std::ops::Deref for RideReport {
    type Target = RideResult;
    fn deref(&self) -> &RideResult {
        &self.result
    }
}

/// The constraints: the hard limits and the thesis's three.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Constraints {
    /// Load capacity, axle loads, gross mass, pressure, speed rating and packaging.
    pub limits: LimitsResult,
    /// Longitudinal, on the mission's surface.
    pub startability: StartabilityResult,
    /// Longitudinal on a wet road (information: grip of the drive tyre's life-average tread;
    /// the requirement applies to `startability`).
    pub startability_wet: StartabilityResult,
    /// With a liftable tag axle: startability on the mission's surface with the tag lifted
    /// ("traction help": the drive axle takes the tag's load; information, the requirement
    /// applies to `startability`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub startability_tag_lifted: Option<StartabilityResult>,
    /// Lateral.
    pub handling: HandlingReport,
    /// Vertical.
    pub ride: RideReport,
}

/// One axle position group of the vehicle as evaluated (the semitrailer's axles are one group
/// of equal loads).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct AxleReport {
    /// `steer`, `drive`, `tag` or `trailer` (VECTO's VehicleNonDriven / VehicleDriven /
    /// VehicleNonDriven / Trailer); a rear group lists each of its axles.
    pub position: String,
    /// `rigid`, `tractor` or `semitrailer`.
    pub unit: String,
    /// Number of axles in the group.
    pub axles: u32,
    /// Number of tyres in the group.
    pub tyres: u32,
    /// Static load of the group \[kg\].
    pub load_kg: f64,
    /// Static load per tyre \[kg\].
    pub load_per_tyre_kg: f64,
    /// The tyre's name.
    pub tyre: String,
    /// RRC model used.
    pub rrc_model: crate::tyre::RrcChoice,
    /// Distance-weighted mean RRC [-].
    pub rrc_mean: f64,
    /// Wear [mm/100 km].
    pub wear_mm_per_100km: f64,
    /// Life to the minimum depth \[km\] (`null` without wear).
    pub life_km: f64,
    /// Distance-weighted mean surface temperature [°C].
    pub surface_temp_c: f64,
    /// Tyre wear cost of the group's tyres [currency/100 km].
    pub tyre_cost_per_100km: f64,
}

/// What was evaluated.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Tyre (or `front + rear`) name.
    pub tyre: String,
    /// Front tyre name.
    pub tyre_front: String,
    /// Rear tyre name.
    pub tyre_rear: String,
    /// Truck name.
    pub truck: String,
    /// Mission name.
    pub mission: String,
    /// Road name.
    pub road: String,
    /// Payload \[kg\].
    pub payload_kg: f64,
    /// `liquid` or `solid`.
    pub load_type: LoadType,
    /// Total mass \[kg\].
    pub mass_kg: f64,
    /// Static front axle load \[kg\].
    pub front_axle_kg: f64,
    /// Static rear axle load \[kg\] (with further rear axles: the whole rear group's; `axles[]`
    /// splits it).
    pub rear_axle_kg: f64,
    /// Front tyre's new tread depth \[mm\].
    pub tread_depth_mm: f64,
    /// Each axle's tyre as rated and labelled.
    pub tyre_data: TyrePair<TyreData>,
    /// Front tyre's price \[currency\].
    pub tyre_price: f64,
}

/// Something per axle position.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TyrePair<T> {
    /// Steer axle.
    pub front: T,
    /// Drive axle.
    pub rear: T,
}

/// A tyre's size, ratings and label as the evaluation used them.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct TyreData {
    /// Size designation (`null` for a design given by dimensions).
    pub size: Option<String>,
    /// Load index `single/dual` (`null` for a design: the volume law gives its capacity).
    pub load_index: Option<String>,
    /// Where the load rating comes from: `tyre`, `size-table` or `design-law`.
    pub rating_source: Option<crate::tyre::RatingSource>,
    /// Speed symbol (`null`: unknown).
    pub speed_symbol: Option<String>,
    /// Rated maximum pressure \[kPa\].
    pub max_pressure_kpa: f64,
    /// Label RRC at the ISO 28580 conditions \[kg/t\] (`null`: no label).
    pub declared_rrc_kg_per_t: Option<f64>,
    /// Label fuel-efficiency class (`null`: no label).
    pub rrc_class: Option<String>,
    /// The class band \[kg/t\] when the label RRC is the band's middle (class given alone).
    pub rrc_band_kg_per_t: Option<(f64, f64)>,
    /// Wet-grip class.
    pub wet_grip_class: String,
    /// RRC model used: `anchored`, `surrogate` or `declared`.
    pub rrc_model: RrcChoice,
    /// Tyre mass \[kg\].
    pub mass_kg: f64,
}

/// The result of one evaluation.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    /// What was evaluated.
    pub subject: Subject,
    /// Distance \[km\].
    pub distance_km: f64,
    /// Duration including stops \[s\].
    pub duration_s: f64,
    /// Mean speed including stops [km/h].
    pub mean_speed_kmh: f64,
    /// Fuel.
    pub fuel: Fuel,
    /// Energy bookkeeping.
    pub energy_kwh: EnergyKwh,
    /// Rolling resistance.
    pub rrc: RrcSummary,
    /// Tyre wear.
    pub wear: Wear,
    /// Costs.
    pub cost: Cost,
    /// CO2.
    pub co2: Co2,
    /// Constraints.
    pub constraints: Constraints,
    /// Every limit and constraint met.
    pub feasible: bool,
    /// What makes it infeasible, one phrase each (empty when feasible).
    pub violations: Vec<String>,
    /// Gear changes over the run.
    pub gear_shifts: u32,
    /// Traction interruptions of VECTO's AMT (`shift = "vecto-amt"`): how long the clutch was
    /// open, and how much time that added. Absent for the other shift strategies.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub traction_interruption: Option<TractionInterruption>,
    /// Each axle group: position, unit, load, tyre, RRC, wear, life and cost.
    pub axles: Vec<AxleReport>,
    /// Warnings (validity clamping, torque limits, …).
    pub warnings: Vec<String>,
}

/// The AMT's traction interruptions over a run (see `crate::drive`'s module docs).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TractionInterruption {
    /// Gear changes while moving that opened the clutch.
    pub shifts: u32,
    /// Time with the clutch open \[s\].
    pub clutch_open_s: f64,
    /// Time the interruptions added to the run (behind the trace, then catching up) \[s\];
    /// included in `duration_s`.
    pub delay_s: f64,
}
