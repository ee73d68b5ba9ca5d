//! Build a tyreopt [`crate::TruckSpec`] and [`crate::FitmentSpec`] from a VECTO vehicle (`.vveh` + `.vgbx` + `.veng`),
//! so that VECTO's own generic vehicles can be run through tyreopt and compared with VECTO's
//! published `.vsum` results (docs/VECTO-NOTES.md §2–4, §7).
//!
//! ## How a VECTO vehicle maps onto a tyreopt truck
//!
//! | VECTO | tyreopt | note |
//! |---|---|---|
//! | `CurbWeight` + `CurbWeightExtra` | `curb_mass_kg` | a solo truck also gets the extra mass (its body) passed in |
//! | group 5 standard semitrailer (7 500 kg, 3 axles, single 385/65 R22.5) | `semitrailer` ([`standard_semitrailer`]) | VECTO adds it from `SegmentTable.csv`; the payload rides on it |
//! | `CdA` | `cd_a_m2` | optionally with VECTO's declaration cross-wind correction ([`vecto_crosswind_cda_m2`]) |
//! | segment-table axle shares (group 5 LH: steer 20 %, drive 25 %, trailer 55 %) | `semitrailer.axle_shares` (a solo truck: the CoG at `(1 − s_steer)·wheelbase`) | VECTO's fixed split of the total mass, not statics |
//! | `Axles[0]` tyre | `fitment.front`, 2 tyres | `RRCISO·1000` → `declared_rrc_kg_per_t`, `FzISO`, `Inertia`, `Wheels` |
//! | driven-axle tyre | `fitment.rear`, 2 or 4 (`TwinTyres`) | |
//! | the declaration's generic trailer tyre | `fitment.trailer` ([`vecto_trailer_tyre`]) | RRC 5.55 kg/t at Fz_ISO 37.5 kN |
//! | `.vgbx` ratios | `powertrain.gear_ratios`, `final_drive_ratio` | |
//! | `.vtlm` loss maps | constant efficiencies at one cruise operating point ([`DrivelineEfficiencies`]) | |
//! | `.veng` | `engine` with `.vmap`/`.vfld` paths resolved next to the `.veng` | |
//! | declaration auxiliaries | `aux_power_kw` (passed in) | |
//!
//! Only 2-axle trucks (steer + drive) are read; VECTO gives no geometry, so the semitrailer's
//! and tractor's (used by startability and handling only) are stated estimates.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::vecto::{
    EngineSpec as VectoEngineSpec, GearboxSpec, LossMap, VehicleSpec, read_vecto_job_file,
    read_veng_file, read_vgbx_file, read_vtlm_file, read_vveh_file,
};
use crate::error::{Error, Result, check_non_negative, check_positive, check_range};
use crate::mission::{Cycle, MissionSpec};
use crate::truck::{EngineSpec, Powertrain, SemitrailerSpec, ShiftSettings, TruckRide, TruckSpec};
use crate::tyre::{FitmentSpec, TyreSpec, VECTO_ROLLING_FACTOR};
use crate::units::{G, kmh_to_mps, radps_to_rpm};

// =============================================================================================
// Declaration constants
// =============================================================================================

/// VECTO declaration air density [kg/m³] (VECTO `DeclarationData.AirDensity`; also tyreopt's
/// mission default).
pub const VECTO_AIR_DENSITY_KG_M3: f64 = 1.188;

/// RRC of VECTO's generic declaration trailer tyre [-] (N/N): 0.00555 in VECTO 3.x
/// (`DeclarationData.Trailer.RollResistanceCoefficient`; current releases have 0.0055). With
/// 0.00555, [`vecto_total_rrc`] reproduces the E_roll of all three LongHaul rows of
/// `Class5_Tractor_DECL.vsum` to 0.02 % (0.0055 gives −0.46 %), so that vsum was made with it.
/// Used only to reproduce VECTO's own RRC and to pick the efficiency operating point, never by
/// the tyreopt drive model.
pub const VECTO_TRAILER_RRC_ISO: f64 = 0.00555;
/// ISO 28580 test load of VECTO's generic trailer tyre (385/65 R22.5, single) \[N\]
/// (`DeclarationData.Trailer.TyreTestLoad`).
pub const VECTO_TRAILER_FZ_ISO_N: f64 = 37_500.0;

/// Group 5 (tractor 4x2 > 16 t) LongHaul axle-load shares from `SegmentTable.csv`
/// (`Truck Axles - Long haul` 20/25, `Trailer Axles - Long haul` 55/3).
pub const GROUP5_LONGHAUL_AXLE_SHARES: AxleShares = AxleShares {
    steer: 0.20,
    drive: 0.25,
    trailer: 0.55,
};
/// Number of trailer axles of group 5 on LongHaul (`SegmentTable.csv`, `55/3`).
pub const GROUP5_TRAILER_AXLES: u32 = 3;
/// Group 5 declaration semitrailer mass \[kg\] (`SegmentTable.csv`, `Mass Extra - Long haul`).
pub const GROUP5_SEMITRAILER_MASS_KG: f64 = 7_500.0;
/// Group 5 LongHaul reference payload \[kg\] (`SegmentTable.csv`, `Payload - Long haul`).
pub const GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG: f64 = 19_300.0;
/// Group 5 gross combination mass \[kg\] (40 t; the vsum's full-load row is 40 000 − 15 729 kg).
pub const GROUP5_MAX_TOTAL_MASS_KG: f64 = 40_000.0;
/// Mean auxiliary power of the generic Class 5 on LongHaul \[kW\]: the declaration's constant
/// power demands (fan, steering pump, HVAC, pneumatics, electrics ÷ η_alt 0.7, docs/VECTO-NOTES.md §2.4),
/// read back from `Class5_Tractor_DECL.vsum` as `E_aux_sum / time` = 5.6580 kWh / 4583.19 s =
/// 4.444 kW (the same 4.444 kW in the empty row: 5.5867 kWh / 4525.39 s). This is a VECTO
/// *input* (fixed by regulation per technology), not a simulated output.
pub const CLASS5_LONGHAUL_AUX_KW: f64 = 4.444;

/// Group 2 (rigid 4x2, 10–12 t) LongHaul body mass \[kg\]: standard body B2 (VECTO 3.x
/// `Body_Trailers_Weights.csv`; also `Mass Extra - Long haul` 1900 in the local 3.0.1
/// `SegmentTable.csv`).
pub const GROUP2_BODY_MASS_KG: f64 = 1_900.0;
/// Group 2 LongHaul standard trailer T1 curb mass \[kg\] (VECTO 3.x `Body_Trailers_Weights.csv`:
/// T1 3 400 kg, 10 500 kg gross, ΔCdA 1.3 m², 2 axles). The local 3.0.1 table has group 2 on
/// LongHaul solo, but `Class2_RigidTruck_DECL.vsum` was made by a later 3.x whose segment table
/// gives group 2 a T1 trailer on LongHaul: its LongHaul vehicle mass is 9 970 = 4 670 + 1 900 +
/// 3 400 kg and its full load 12 520 = (11 990 − 6 570) + (10 500 − 3 400) kg.
pub const GROUP2_TRAILER_MASS_KG: f64 = 3_400.0;
/// Gross mass of the T1 trailer \[kg\] (`Body_Trailers_Weights.csv`).
pub const GROUP2_TRAILER_GROSS_KG: f64 = 10_500.0;
/// T1's drag-area increment on LongHaul \[m²\] (`Body_Trailers_Weights.csv`, "delta CdxA for
/// trailer operation in long haul"), added to the declared CdA before the cross-wind correction.
pub const GROUP2_TRAILER_DELTA_CDA_M2: f64 = 1.3;
/// Group 2 LongHaul axle-load shares of the combination (VECTO 3.x `SegmentTable.csv`: `Truck
/// Axles - Long haul` 22.5/32.5, `Trailer Axles - Long haul` 45). The trailer's 45 % has no
/// axle count, and the 3.x reader (a "p/n" field is n axles of p/n each) takes it as one axle of
/// 2 single generic trailer tyres: that reproduces the vsum's E_roll of all three LongHaul rows to
/// 0.05 %; 2 axles of 22.5 % would give +2.8 % (docs/VECTO-PARITY.md §3b).
pub const GROUP2_LONGHAUL_AXLE_SHARES: AxleShares = AxleShares {
    steer: 0.225,
    drive: 0.325,
    trailer: 0.45,
};
/// Trailer tyres of group 2 on LongHaul [-]: one axle of 2 single tyres (see
/// [`GROUP2_LONGHAUL_AXLE_SHARES`]).
pub const GROUP2_TRAILER_TYRES: u32 = 2;
/// Mean auxiliary power of the generic Class 2 on LongHaul \[kW\]: the VECTO 3.x declaration
/// powers of its technologies ([`CLASS2_GENERIC_AUX`]) for group 2 on LongHaul — fan 818 W
/// (`Fan-Tech.csv`, crankshaft mounted, bimetallic visco clutch), steering pump 340 W × 0.95 +
/// 30 W × 1 = 353 W (`SP-Table.csv` 340/30/0, `SP-Tech.csv` fixed displacement elec. controlled),
/// HVAC 200 W (`HVAC-Table.csv`), pneumatics 600 W (`PS-Table.csv`, medium supply 1-stage + ESS +
/// AMS), electrics 1 200 W ÷ η_alt 0.7 = 1 714 W (`ES-Tech.csv`, standard technology): 3.685 kW.
/// Each equals `E_aux_X / time` of `Class2_RigidTruck_DECL.vsum` (0.818, 0.353, 0.200, 0.600,
/// 1.715 kW; sum 3.686 kW). An input fixed by regulation, not a simulated output.
pub const CLASS2_LONGHAUL_AUX_KW: f64 = 3.685;

/// Constant gear efficiencies used when no loss map is available [-]: indirect 0.98, direct
/// 0.99 (the values of `data/truck.toml`; docs/VECTO-NOTES.md §8: "~97–98 % per gear").
pub const FALLBACK_INDIRECT_GEAR_EFFICIENCY: f64 = 0.98;
/// See [`FALLBACK_INDIRECT_GEAR_EFFICIENCY`].
pub const FALLBACK_DIRECT_GEAR_EFFICIENCY: f64 = 0.99;
/// Constant final-drive efficiency when no axle loss map is available [-] (`data/truck.toml`).
pub const FALLBACK_AXLE_EFFICIENCY: f64 = 0.97;

/// Number of engine cylinders assumed for a VECTO engine [-]: `.veng` files do not give it; it
/// is only used for mg/stroke maps, never for a `.vmap` in g/h (so it does not affect results).
pub const ASSUMED_CYLINDERS: u32 = 6;

// =============================================================================================
// Options
// =============================================================================================

/// Axle-load shares of the whole combination [-] (each 0–1, summing to 1 within 1e-6): the
/// truck's own type, re-exported here for the VECTO options.
pub use crate::truck::AxleShares;

/// Substitute gear loss maps (`.vtlm`) for a gearbox whose own per-gear maps are not available
/// (the current generic Class 5 AMT's `Gear_1..12.vtlm` were not retrievable, SOURCE.md §4).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearLossMaps {
    /// Loss map of an indirect gear (e.g. VECTO 3.0.1 `Indirect Gear.vtlm`).
    pub indirect: PathBuf,
    /// Loss map of the direct gear (e.g. VECTO 3.0.1 `Direct Gear.vtlm`).
    pub direct: PathBuf,
}

/// VECTO's declaration cross-wind correction parameters a1, a2, a3 of
/// ΔCdA(β) = a1·β + a2·β² + a3·β³ [m², β in degrees] (`VCDV/parameters.csv`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CrossWindParams {
    /// a1 [m²/deg].
    pub a1: f64,
    /// a2 [m²/deg²].
    pub a2: f64,
    /// a3 [m²/deg³].
    pub a3: f64,
}

/// `VCDV/parameters.csv`, row `TractorSemitrailer`.
pub const CROSSWIND_TRACTOR_SEMITRAILER: CrossWindParams = CrossWindParams {
    a1: 0.034767,
    a2: 0.039367,
    a3: -0.001897,
};
/// `VCDV/parameters.csv`, row `RigidSolo`.
pub const CROSSWIND_RIGID_SOLO: CrossWindParams = CrossWindParams {
    a1: 0.013526,
    a2: 0.017746,
    a3: -0.000666,
};
/// `VCDV/parameters.csv`, row `RigidTrailer`.
pub const CROSSWIND_RIGID_TRAILER: CrossWindParams = CrossWindParams {
    a1: 0.017125,
    a2: 0.072275,
    a3: -0.004148,
};

/// Whether and how the declared CdA is corrected for cross-wind.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub enum CrossWind {
    /// Use the declared `CdA` as is (VECTO engineering mode `NoCorrection`).
    #[default]
    None,
    /// VECTO's declaration correction ([`vecto_crosswind_cda_m2`]) evaluated at one speed [km/h]
    /// — tyreopt's CdA is constant, VECTO's varies with speed (see
    /// [`cycle_weighted_crosswind_cda_m2`] for a drive-weighted value).
    AtSpeed {
        /// Parameter set.
        params: CrossWindParams,
        /// Speed the correction is evaluated at [km/h].
        speed_kmh: f64,
    },
    /// A given effective CdA \[m²\] (e.g. from [`cycle_weighted_crosswind_cda_m2`]).
    Effective {
        /// The effective CdA \[m²\], > 0.
        cd_a_m2: f64,
    },
}

/// Everything the VECTO files do not say and the declaration adds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VectoVehicleOptions {
    /// Payload the truck is set up for \[kg\], >= 0 (sets the efficiency operating point and the
    /// driveline inertia fraction; the mission's own payload is what the drive uses).
    pub payload_kg: f64,
    /// Extra mass added to the curb mass \[kg\], >= 0 (VECTO's body or trailer; group 5: 7 500).
    pub extra_mass_kg: f64,
    /// Maximum total mass of the combination \[kg\], > curb + extra (sets
    /// `payload_capacity_kg`; group 5: 40 000).
    pub max_total_mass_kg: f64,
    /// Axle-load shares of the combination (segment table).
    pub axle_shares: AxleShares,
    /// Number of trailer tyres added to the rear axle [-] (group 5: 3 axles × 2 single = 6; 0 for
    /// a solo truck).
    pub trailer_tyres: u32,
    /// Constant auxiliary power \[kW\], >= 0 (group 5 LH: [`CLASS5_LONGHAUL_AUX_KW`]).
    pub aux_power_kw: f64,
    /// Cruise speed of the operating point at which loss maps are turned into efficiencies
    /// [km/h], 20–130 (80 km/h: the LongHaul cycle's dominant target speed).
    pub efficiency_speed_kmh: f64,
    /// Gear loss maps to use instead of the `.vgbx`'s own (which are used when they exist).
    pub substitute_gear_loss_maps: Option<GearLossMaps>,
    /// Cross-wind correction of CdA.
    pub crosswind: CrossWind,
    /// Wheelbase \[m\], 2–8 (VECTO has none; 3.7 m is a typical 4x2 tractor — it only places the
    /// CoG, whose *fraction* of the wheelbase sets the axle split).
    pub wheelbase_m: f64,
    /// How the driveline's losses are modelled.
    pub loss_model: VectoLossModel,
    /// Reflect the engine's inertia through the engaged gear, as VECTO does (VECTO's
    /// declaration inertia, [`vecto_engine_inertia_kg_m2`]); `false`: a constant share of the
    /// mass, the top gear's.
    pub per_gear_inertia: bool,
    /// Gear choice (VECTO's AMT polygons by default).
    pub shift: crate::truck::ShiftStrategy,
    /// Files to take in place of those the VECTO files name (file name as written → path),
    /// consulted before the referencing file's own folder: for maps a job names but does not
    /// ship, or ships in another version ([`read_file_overlay`]).
    pub file_overlay: Vec<(String, PathBuf)>,
}

/// How a VECTO vehicle's driveline losses are modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VectoLossModel {
    /// The `.vtlm` gearbox and axle maps and the `.vrlm` retarder map at every step, when every
    /// one of them can be read; otherwise constant efficiencies (the VECTO vehicle says which).
    Maps,
    /// Constant efficiencies from the maps at one cruise point (`efficiency_speed_kmh`).
    Efficiencies,
}

/// VECTO's declaration engine inertia [kg·m²]: clutch (1.3 for manual and AMT gearboxes, 1.2
/// with a torque converter) + 0.41 + 0.27 kg·m² per litre of displacement `displacement_l`
/// \[L\] (VECTO `DeclarationData.Engine.EngineInertia`; the generic Class 5's 12.74 l gives
/// 5.1498, as its `.veng` says).
pub fn vecto_engine_inertia_kg_m2(displacement_l: f64, torque_converter: bool) -> f64 {
    let clutch = if torque_converter { 1.2 } else { 1.3 };
    clutch + 0.41 + 0.27 * displacement_l
}

/// Read a file overlay: a TOML file with a `[files]` table of `"name as referenced" =
/// "path"`, paths relative to the overlay file (see `data/vecto/class5-parity.toml`).
pub fn read_file_overlay(path: &Path) -> Result<Vec<(String, PathBuf)>> {
    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Overlay {
        files: std::collections::BTreeMap<String, String>,
    }
    let text = super::load::read_text(path)?;
    let o: Overlay = super::load::from_toml(&text, &path.display().to_string())?;
    Ok(o.files
        .into_iter()
        .map(|(k, v)| (k, resolve(path, &v)))
        .collect())
}

impl VectoVehicleOptions {
    /// Group 5 (tractor 4x2) on LongHaul: 7 500 kg semitrailer, 40 t, shares 20/25/55, 6 trailer
    /// tyres, 4.444 kW auxiliaries, loss maps (efficiencies at 80 km/h where they are missing),
    /// no substitute maps, no cross-wind correction, wheelbase 3.7 m, engine inertia per gear,
    /// no file overlay.
    pub fn group5_longhaul(payload_kg: f64) -> Self {
        VectoVehicleOptions {
            payload_kg,
            extra_mass_kg: GROUP5_SEMITRAILER_MASS_KG,
            max_total_mass_kg: GROUP5_MAX_TOTAL_MASS_KG,
            axle_shares: GROUP5_LONGHAUL_AXLE_SHARES,
            trailer_tyres: 2 * GROUP5_TRAILER_AXLES,
            aux_power_kw: CLASS5_LONGHAUL_AUX_KW,
            efficiency_speed_kmh: 80.0,
            substitute_gear_loss_maps: None,
            crosswind: CrossWind::None,
            wheelbase_m: 3.7,
            loss_model: VectoLossModel::Maps,
            per_gear_inertia: true,
            shift: crate::truck::ShiftStrategy::VectoAmt,
            file_overlay: Vec::new(),
        }
    }

    /// Group 2 (rigid 4x2, 10–12 t) on LongHaul with the standard trailer T1, for a truck of
    /// technically permitted mass `truck_max_kg` \[kg\] (the `.vveh`'s `MassMax`): body B2 +
    /// trailer T1 (5 300 kg), maximum total `truck_max_kg` + 10 500 kg, shares 22.5/32.5/45, 2
    /// trailer tyres, 3.685 kW auxiliaries; the rest as [`Self::group5_longhaul`]. The cross-wind
    /// parameters and T1's ΔCdA are in [`VectoDeclaration`].
    pub fn group2_longhaul(payload_kg: f64, truck_max_kg: f64) -> Self {
        VectoVehicleOptions {
            extra_mass_kg: GROUP2_BODY_MASS_KG + GROUP2_TRAILER_MASS_KG,
            max_total_mass_kg: truck_max_kg + GROUP2_TRAILER_GROSS_KG,
            axle_shares: GROUP2_LONGHAUL_AXLE_SHARES,
            trailer_tyres: GROUP2_TRAILER_TYRES,
            aux_power_kw: CLASS2_LONGHAUL_AUX_KW,
            ..Self::group5_longhaul(payload_kg)
        }
    }

    fn validate(&self) -> Result<()> {
        let f = |k: &str| format!("vecto_options.{k}");
        check_non_negative(&f("payload_kg"), self.payload_kg)?;
        check_non_negative(&f("extra_mass_kg"), self.extra_mass_kg)?;
        check_positive(&f("max_total_mass_kg"), self.max_total_mass_kg)?;
        let s = &self.axle_shares;
        for (k, v) in [
            ("steer", s.steer),
            ("drive", s.drive),
            ("trailer", s.trailer),
        ] {
            check_range(&f(&format!("axle_shares.{k}")), v, 0.0, 1.0)?;
        }
        if s.steer <= 0.0 || s.steer >= 1.0 {
            return Err(Error::invalid(
                f("axle_shares.steer"),
                format!("must be strictly between 0 and 1, got {}", s.steer),
            ));
        }
        let sum = s.steer + s.drive + s.trailer;
        if (sum - 1.0).abs() > 1e-6 {
            return Err(Error::invalid(
                f("axle_shares"),
                format!("steer + drive + trailer must be 1, got {sum}"),
            ));
        }
        if self.trailer_tyres > 40 {
            return Err(Error::invalid(
                f("trailer_tyres"),
                format!("must be 0–40, got {}", self.trailer_tyres),
            ));
        }
        check_non_negative(&f("aux_power_kw"), self.aux_power_kw)?;
        check_range(
            &f("efficiency_speed_kmh"),
            self.efficiency_speed_kmh,
            20.0,
            130.0,
        )?;
        check_range(&f("wheelbase_m"), self.wheelbase_m, 2.0, 8.0)?;
        match self.crosswind {
            CrossWind::None => {}
            CrossWind::AtSpeed { params, speed_kmh } => {
                for (k, v) in [("a1", params.a1), ("a2", params.a2), ("a3", params.a3)] {
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            f(&format!("crosswind.params.{k}")),
                            format!("must be finite, got {v}"),
                        ));
                    }
                }
                check_range(&f("crosswind.speed_kmh"), speed_kmh, 0.0, 130.0)?;
            }
            CrossWind::Effective { cd_a_m2 } => check_positive(&f("crosswind.cd_a_m2"), cd_a_m2)?,
        }
        Ok(())
    }
}

// =============================================================================================
// Result
// =============================================================================================

/// The constant driveline efficiencies and where they came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DrivelineEfficiencies {
    /// Indirect-gear efficiency [-].
    pub indirect_gear: f64,
    /// Direct-gear efficiency [-].
    pub direct_gear: f64,
    /// Final-drive (axle) efficiency [-].
    pub axle: f64,
    /// Engine speed of the operating point \[rpm\] (top gear at `efficiency_speed_kmh`).
    pub engine_speed_rpm: f64,
    /// Gearbox input torque of the operating point [N·m].
    pub gearbox_input_torque_nm: f64,
    /// Where each value came from (file names or "fallback constant").
    pub sources: Vec<String>,
}

/// A VECTO vehicle as tyreopt sees it, with the parsed VECTO inputs kept for reference.
#[derive(Debug, Clone, PartialEq)]
pub struct VectoVehicle {
    /// The truck (checked; load it with `formats::load::Loader::truck`).
    pub truck: TruckSpec,
    /// The tyres: steer-axle tyre front, drive-axle tyre rear (also standing in for the
    /// trailer's tyres).
    pub fitment: FitmentSpec,
    /// The parsed `.vveh`.
    pub vehicle: VehicleSpec,
    /// The parsed `.vgbx`.
    pub gearbox: GearboxSpec,
    /// The parsed `.veng`.
    pub engine: VectoEngineSpec,
    /// The efficiencies (the whole loss model when `loss_maps_missing` is not empty or the
    /// options ask for efficiencies; otherwise only the driver's traction planning uses them).
    pub efficiencies: DrivelineEfficiencies,
    /// With [`VectoLossModel::Maps`]: the referenced maps that could not be found (then the
    /// efficiencies stand in for all of them); empty when the maps are used.
    pub loss_maps_missing: Vec<String>,
    /// The declared CdA before any cross-wind correction \[m²\].
    pub declared_cd_a_m2: f64,
    /// The options used.
    pub options: VectoVehicleOptions,
}

// =============================================================================================
// Pure functions
// =============================================================================================

/// VECTO's total rolling-resistance coefficient [-] of a vehicle of total mass `mass_kg` \[kg\]
/// (docs/VECTO-NOTES.md §2.4; VECTO user manual "Rolling Resistance Coefficient"):
/// RRC = Σ s_i · RRC_ISO,i · (s_i·m·g / (w_i·Fz_ISO,i))^(β−1), β = 0.9.
///
/// `axles` holds per axle `(s_i share [-], RRC_ISO,i [-], Fz_ISO,i [N], w_i tyres [-])`.
/// Errors: a share outside 0–1, RRC outside 0–0.05, Fz_ISO <= 0, no tyres, mass <= 0.
pub fn vecto_total_rrc(axles: &[(f64, f64, f64, u32)], mass_kg: f64) -> Result<f64> {
    check_positive("mass_kg", mass_kg)?;
    let mut rrc = 0.0;
    for (i, &(s, r, fz, w)) in axles.iter().enumerate() {
        check_range(&format!("axles[{i}].share"), s, 0.0, 1.0)?;
        check_range(&format!("axles[{i}].rrc_iso"), r, 0.0, 0.05)?;
        check_positive(&format!("axles[{i}].fz_iso_n"), fz)?;
        if w == 0 {
            return Err(Error::invalid(
                format!("axles[{i}].tyres"),
                "needs at least one tyre",
            ));
        }
        if s > 0.0 {
            let load = s * mass_kg * G / (f64::from(w) * fz);
            rrc += s * crate::tyre::rrc::declared_rrc(r, 1.0, load);
        }
    }
    Ok(rrc)
}

/// VECTO's declaration-mode effective CdA \[m²\] at vehicle speed `speed_kmh` [km/h] (0–130):
/// the drag area averaged over wind directions α = 0°, 10°, …, 180° (end points half weight) of
/// a 3 m/s wind, CdA(β) = CdA + a1·β + a2·β² + a3·β³ (β the yaw angle in degrees,
/// tan β = v_w·sin α / (v + v_w·cos α)), weighted by (v_air / v)². Below 60 km/h the 60 km/h value
/// applies; between the 5 km/h grid points from 60 to 130 km/h the value is interpolated linearly,
/// as VECTO tabulates it.
///
/// Source: VECTO 3.x `DeclarationDataAdapter.GetDeclarationAirResistanceCurve` (the
/// constant-wind version; later releases add a wind profile over the vehicle height, which gives
/// a ~4 % smaller correction at 80 km/h for the Class 5 tractor). Checked against VECTO's own
/// unit-test values in the `vecto_validation` integration test.
pub fn vecto_crosswind_cda_m2(
    cd_a_m2: f64,
    speed_kmh: f64,
    params: &CrossWindParams,
) -> Result<f64> {
    check_positive("cd_a_m2", cd_a_m2)?;
    check_range("speed_kmh", speed_kmh, 0.0, 130.0)?;
    const V_WIND_MPS: f64 = 3.0;
    let at_grid = |kmh: f64| -> f64 {
        let v = kmh_to_mps(kmh);
        let mut sum = 0.0;
        for k in 0..=18 {
            let alpha = (10.0 * k as f64).to_radians();
            let vx = v + V_WIND_MPS * alpha.cos();
            let vy = V_WIND_MPS * alpha.sin();
            let beta = (vy / vx).atan().to_degrees();
            let d = params.a1 * beta + params.a2 * beta * beta + params.a3 * beta * beta * beta;
            let share = if k == 0 || k == 18 { 0.5 } else { 1.0 } * 10.0 / 180.0;
            sum += share * (cd_a_m2 + d) * (vx * vx + vy * vy) / (v * v);
        }
        sum
    };
    if speed_kmh <= 60.0 {
        return Ok(at_grid(60.0));
    }
    let lo = (speed_kmh / 5.0).floor() * 5.0;
    if lo >= 130.0 {
        return Ok(at_grid(130.0));
    }
    let (c0, c1) = (at_grid(lo), at_grid(lo + 5.0));
    Ok(c0 + (c1 - c0) * (speed_kmh - lo) / 5.0)
}

/// The constant CdA \[m²\] that gives the same aerodynamic work over `cycle` as VECTO's
/// speed-dependent declaration CdA: Σ CdA(v̄_i)·⟨v²⟩_i·ds_i / Σ ⟨v²⟩_i·ds_i over the cells.
pub fn cycle_weighted_crosswind_cda_m2(
    cycle: &Cycle,
    cd_a_m2: f64,
    params: &CrossWindParams,
) -> Result<f64> {
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..cycle.len() {
        let w = cycle.v2_mean[i] * cycle.ds_m[i];
        if w > 0.0 {
            let v = (cycle.v_mean_mps[i] * 3.6).min(130.0);
            num += w * vecto_crosswind_cda_m2(cd_a_m2, v, params)?;
            den += w;
        }
    }
    if den <= 0.0 {
        return Err(Error::invalid("cycle", "the cycle never moves"));
    }
    Ok(num / den)
}

/// Torque loss [N·m] of a loss map at input speed `speed_rpm` \[rpm\] and input torque
/// `torque_nm` [N·m]: linear in torque within each speed block of the map (the points sharing
/// one speed), linear in speed between the two blocks around `speed_rpm`; clamped to the map's
/// first/last speed block and to each block's torque range (VECTO extrapolates instead; the
/// operating points used here lie inside the shipped maps). A bilinear function of the grid is
/// reproduced exactly.
///
/// Errors: an empty map, a speed block with fewer than 2 points or a repeated torque, or
/// non-finite inputs.
pub fn loss_map_torque_loss_nm(map: &LossMap, speed_rpm: f64, torque_nm: f64) -> Result<f64> {
    if !speed_rpm.is_finite() || !torque_nm.is_finite() {
        return Err(Error::invalid(
            "loss_map operating point",
            format!("speed and torque must be finite, got {speed_rpm} rpm, {torque_nm} N·m"),
        ));
    }
    let n_pts = map.input_speed_rpm.len();
    if n_pts == 0 || map.input_torque_nm.len() != n_pts || map.torque_loss_nm.len() != n_pts {
        return Err(Error::invalid(
            "loss_map",
            "needs points, with equally long speed, torque and loss columns",
        ));
    }
    let mut speeds: Vec<f64> = map.input_speed_rpm.clone();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup();
    let block = |n: f64| -> Result<f64> {
        let mut pts: Vec<(f64, f64)> = (0..map.input_speed_rpm.len())
            .filter(|&k| map.input_speed_rpm[k] == n)
            .map(|k| (map.input_torque_nm[k], map.torque_loss_nm[k]))
            .collect();
        if pts.len() < 2 {
            return Err(Error::invalid(
                "loss_map",
                format!("the speed block at {n} rpm needs at least 2 torque points"),
            ));
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let t = torque_nm.clamp(pts[0].0, pts[pts.len() - 1].0);
        let j = pts.partition_point(|p| p.0 <= t).clamp(1, pts.len() - 1);
        let (p0, p1) = (pts[j - 1], pts[j]);
        if p1.0 <= p0.0 {
            return Err(Error::invalid(
                "loss_map",
                format!(
                    "duplicate torque {} N·m in the speed block at {n} rpm",
                    p0.0
                ),
            ));
        }
        Ok(p0.1 + (p1.1 - p0.1) * (t - p0.0) / (p1.0 - p0.0))
    };
    let n = speed_rpm.clamp(speeds[0], speeds[speeds.len() - 1]);
    if speeds.len() == 1 {
        return block(speeds[0]);
    }
    let j = speeds
        .partition_point(|&s| s <= n)
        .clamp(1, speeds.len() - 1);
    let (n0, n1) = (speeds[j - 1], speeds[j]);
    let (l0, l1) = (block(n0)?, block(n1)?);
    Ok(l0 + (l1 - l0) * (n - n0) / (n1 - n0))
}

/// Torque efficiency [-] of a transmission stage with loss map `map` delivering `output_torque_nm`
/// [N·m] > 0 at input speed `speed_rpm` \[rpm\] with ratio `ratio` [-]: solves
/// T_in − loss(n, T_in) = T_out / ratio for T_in by fixed-point iteration and returns
/// (T_in − loss)/T_in and T_in. Errors: non-positive torque or ratio, no convergence, or an
/// efficiency outside 0.5–1.
pub fn loss_map_efficiency(
    map: &LossMap,
    speed_rpm: f64,
    output_torque_nm: f64,
    ratio: f64,
) -> Result<(f64, f64)> {
    check_positive("output_torque_nm", output_torque_nm)?;
    check_positive("ratio", ratio)?;
    let t_net = output_torque_nm / ratio;
    let mut t_in = t_net;
    for _ in 0..50 {
        let next = t_net + loss_map_torque_loss_nm(map, speed_rpm, t_in)?;
        if (next - t_in).abs() < 1e-9 * t_net.max(1.0) {
            t_in = next;
            let eta = t_net / t_in;
            check_range("loss map efficiency", eta, 0.5, 1.0)?;
            return Ok((eta, t_in));
        }
        t_in = next;
    }
    Err(Error::Numerical(format!(
        "loss map: input torque did not converge at {speed_rpm} rpm, {output_torque_nm} N·m out"
    )))
}

// =============================================================================================
// The loader
// =============================================================================================

fn resolve(base_file: &Path, name: &str) -> PathBuf {
    let p = Path::new(name);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        base_file
            .parent()
            .map(|d| d.join(p))
            .unwrap_or_else(|| p.to_path_buf())
    }
}

fn must_exist(path: PathBuf, referenced_by: &Path, field: &str) -> Result<PathBuf> {
    if path.is_file() {
        Ok(path)
    } else {
        Err(Error::Io {
            path: path.display().to_string(),
            message: format!(
                "not found (referenced by {}: Body.{field})",
                referenced_by.display()
            ),
        })
    }
}

/// Make a tyreopt tyre from a VECTO axle; errors name `file: Body.AxleConfig.Axles[i].KEY`.
fn axle_tyre(vveh: &Path, i: usize, a: &super::vecto::AxleSpec, name: &str) -> Result<TyreSpec> {
    let field = |k: &str| format!("{}: Body.AxleConfig.Axles[{i}].{k}", vveh.display());
    if a.wheels.trim().is_empty() {
        return Err(Error::invalid(
            field("Wheels"),
            "missing: a tyre size like `315/70 R22.5`",
        ));
    }
    crate::tyre::parse_tyre_size(&a.wheels).map_err(|e| match e {
        Error::Invalid { message, .. } => Error::invalid(field("Wheels"), message),
        e => e,
    })?;
    let rrc_kg_per_t = a.rrc_iso * 1000.0;
    if !(1.0..=20.0).contains(&rrc_kg_per_t) {
        return Err(Error::invalid(
            field("RRCISO"),
            format!("tyreopt accepts 0.001–0.020 (1–20 kg/t), got {}", a.rrc_iso),
        ));
    }
    Ok(TyreSpec {
        name: format!("{name} {} (RRC {:.2} kg/t)", a.wheels.trim(), rrc_kg_per_t),
        size: Some(a.wheels.trim().to_string()),
        declared_rrc_kg_per_t: Some(rrc_kg_per_t),
        fz_iso_n: Some(a.fz_iso_n),
        wheel_inertia_kg_m2: (a.inertia_kg_m2 > 0.0).then_some(a.inertia_kg_m2),
        ..TyreSpec::default()
    })
}

/// Load a VECTO vehicle: `.vveh`, `.vgbx` and `.veng` paths plus the declaration inputs in
/// `opts`, into a validated tyreopt [`crate::TruckSpec`] and [`crate::FitmentSpec`] (see the module docs for the
/// mapping and its limits).
///
/// Efficiencies: the axle map (`Gears[0].LossMap`) and the direct/indirect gear maps (the
/// `.vgbx`'s own when the files exist — the direct gear's and the one of the gear before it —
/// else `opts.substitute_gear_loss_maps`, else the fallback constants) are evaluated at steady
/// cruise in top gear at `opts.efficiency_speed_kmh` on level road at the total mass
/// curb + extra + payload, with VECTO's total RRC ([`vecto_total_rrc`], trailer tyres VECTO's
/// generic ones) and the truck's CdA — one operating point, since tyreopt's efficiencies are
/// constant (the LongHaul cycle spends most of its time there).
///
/// Driveline inertia: the engine inertia reflected to the wheels in top gear,
/// I_eng·(i_axle·i_top/r_dyn)², as a fraction of the total mass (the tyres' own inertia is added by
/// tyreopt from the tyres).
///
/// Errors: I/O ([`Error::Io`] with the path; referenced files that are missing name the file and
/// field that referenced them), parse errors from the VECTO readers, a vehicle that is not 2
/// axles, or out-of-range values ([`Error::Invalid`] naming `file: Body.FIELD` or
/// `vecto_options.FIELD`).
pub fn load_vecto_vehicle(
    vveh_path: &Path,
    vgbx_path: &Path,
    veng_path: &Path,
    opts: &VectoVehicleOptions,
) -> Result<VectoVehicle> {
    opts.validate()?;
    let veh = read_vveh_file(vveh_path)?;
    let gbx = read_vgbx_file(vgbx_path)?;
    let eng = read_veng_file(veng_path)?;
    let vveh_name = vveh_path.display().to_string();
    // A referenced file: the overlay's entry for its name, else next to the referencing file.
    let resolve = |base: &Path, name: &str| -> PathBuf {
        match opts.file_overlay.iter().find(|(k, _)| k == name) {
            Some((_, p)) => p.clone(),
            None => resolve(base, name),
        }
    };

    // --- axles and tyres -------------------------------------------------------------------
    if veh.axles.len() != 2 {
        return Err(Error::invalid(
            format!("{vveh_name}: Body.AxleConfig.Axles"),
            format!(
                "tyreopt models a 2-axle truck (steer + drive); this vehicle has {} axles",
                veh.axles.len()
            ),
        ));
    }
    let drive_idx = veh
        .axles
        .iter()
        .position(|a| a.axle_type.eq_ignore_ascii_case("VehicleDriven"))
        .unwrap_or(1);
    if drive_idx == 0 {
        return Err(Error::invalid(
            format!("{vveh_name}: Body.AxleConfig.Axles[0].Type"),
            "the first axle is driven; tyreopt's truck has a non-driven steer axle and a driven rear axle",
        ));
    }
    let steer = &veh.axles[0];
    let drive = &veh.axles[drive_idx];
    let front = axle_tyre(vveh_path, 0, steer, "steer")?;
    let rear = axle_tyre(vveh_path, drive_idx, drive, "drive")?;
    let tyres_front = if steer.twin_tyres { 4 } else { 2 };
    let drive_tyres = if drive.twin_tyres { 4 } else { 2 };
    let tyres_rear = drive_tyres;
    if !opts.trailer_tyres.is_multiple_of(2) || opts.trailer_tyres > 6 {
        return Err(Error::invalid(
            "vecto_options.trailer_tyres",
            format!(
                "a semitrailer has 1–3 axles of 2 single tyres (0, 2, 4 or 6), got {}",
                opts.trailer_tyres
            ),
        ));
    }
    let rear_geom = rear.geometry().map_err(|e| e.prefixed("tyre.rear"))?;
    let r_dyn_m = match veh.rdyn_mm {
        Some(r) => r / 1000.0,
        None => {
            rear_geom.diameter_mm * VECTO_ROLLING_FACTOR / (2.0 * std::f64::consts::PI) / 1000.0
        }
    };
    let (front, rear) = match veh.rdyn_mm {
        Some(r) => (
            TyreSpec {
                rolling_radius_mm: Some(r),
                ..front
            },
            TyreSpec {
                rolling_radius_mm: Some(r),
                ..rear
            },
        ),
        None => (front, rear),
    };

    // --- masses ----------------------------------------------------------------------------
    let curb = veh.curb_mass_kg + veh.curb_mass_extra_kg + opts.extra_mass_kg;
    let with_trailer = opts.trailer_tyres > 0;
    let capacity = opts.max_total_mass_kg - curb;
    if capacity <= 0.0 {
        return Err(Error::invalid(
            "vecto_options.max_total_mass_kg",
            format!(
                "must exceed curb + extra mass ({curb} kg), got {}",
                opts.max_total_mass_kg
            ),
        ));
    }
    let total = curb + opts.payload_kg;

    // --- CdA -------------------------------------------------------------------------------
    let cd_a = match opts.crosswind {
        CrossWind::None => veh.cda_m2,
        CrossWind::AtSpeed { params, speed_kmh } => {
            vecto_crosswind_cda_m2(veh.cda_m2, speed_kmh, &params)?
        }
        CrossWind::Effective { cd_a_m2 } => cd_a_m2,
    };

    // --- efficiencies at a cruise point ----------------------------------------------------
    let s = opts.axle_shares;
    let trailer_axle_tyres = opts.trailer_tyres.max(1);
    let rrc = vecto_total_rrc(
        &[
            (s.steer, steer.rrc_iso, steer.fz_iso_n, tyres_front),
            (s.drive, drive.rrc_iso, drive.fz_iso_n, drive_tyres),
            (
                s.trailer,
                VECTO_TRAILER_RRC_ISO,
                VECTO_TRAILER_FZ_ISO_N,
                trailer_axle_tyres,
            ),
        ],
        total,
    )?;
    let v = kmh_to_mps(opts.efficiency_speed_kmh);
    let f_wheel = rrc * total * G + 0.5 * VECTO_AIR_DENSITY_KG_M3 * cd_a * v * v;
    let i_top = *gbx.gear_ratios.last().unwrap_or(&1.0);
    let n_axle_in_rpm = radps_to_rpm(v / r_dyn_m * gbx.axle_ratio);
    let n_engine_rpm = n_axle_in_rpm * i_top;
    let mut sources = Vec::new();
    let axle_map_name = gbx.loss_map_files.first().cloned().unwrap_or_default();
    let (eta_axle, t_axle_in) = if axle_map_name.trim().is_empty() {
        sources.push("axle: fallback constant".to_string());
        (
            FALLBACK_AXLE_EFFICIENCY,
            f_wheel * r_dyn_m / gbx.axle_ratio / FALLBACK_AXLE_EFFICIENCY,
        )
    } else {
        let p = must_exist(
            resolve(vgbx_path, &axle_map_name),
            vgbx_path,
            "Gears[0].LossMap",
        )?;
        let map = read_vtlm_file(&p)?;
        sources.push(format!("axle: {}", p.display()));
        loss_map_efficiency(&map, n_axle_in_rpm, f_wheel * r_dyn_m, gbx.axle_ratio)?
    };
    // The gearbox's own maps: the top gear's and the one before it.
    let ng = gbx.gear_ratios.len();
    let own = |g: usize| -> Option<PathBuf> {
        let name = gbx.loss_map_files.get(g)?;
        if name.trim().is_empty() {
            return None;
        }
        let p = resolve(vgbx_path, name);
        p.is_file().then_some(p)
    };
    let (direct_map, indirect_map) = match (own(ng), own(ng.saturating_sub(1).max(1))) {
        (Some(d), Some(i)) if ng >= 2 => (Some(d), Some(i)),
        _ => match &opts.substitute_gear_loss_maps {
            Some(m) => (Some(m.direct.clone()), Some(m.indirect.clone())),
            None => (None, None),
        },
    };
    let (eta_direct, t_gbx_in) = match direct_map {
        Some(p) => {
            let map = read_vtlm_file(&p)?;
            sources.push(format!("direct gear: {}", p.display()));
            loss_map_efficiency(&map, n_engine_rpm, t_axle_in, i_top)?
        }
        None => {
            sources.push("direct gear: fallback constant".to_string());
            let e = FALLBACK_DIRECT_GEAR_EFFICIENCY;
            (e, t_axle_in / i_top / e)
        }
    };
    // The indirect gear at the same engine speed and gearbox input torque.
    let eta_indirect = match indirect_map {
        Some(p) => {
            let map = read_vtlm_file(&p)?;
            sources.push(format!("indirect gear: {}", p.display()));
            let loss = loss_map_torque_loss_nm(&map, n_engine_rpm, t_gbx_in)?;
            let e = 1.0 - loss / t_gbx_in;
            check_range("indirect gear efficiency", e, 0.5, 1.0)?;
            e
        }
        None => {
            sources.push("indirect gear: fallback constant".to_string());
            FALLBACK_INDIRECT_GEAR_EFFICIENCY
        }
    };
    // --- loss maps at every step ------------------------------------------------------------
    let mut loss_maps_missing = Vec::new();
    let mut gear_loss_maps = Vec::new();
    let mut axle_loss_map = None;
    let mut retarder = None;
    if opts.loss_model == VectoLossModel::Maps {
        let mut found = |name: &str, base: &Path| -> Option<PathBuf> {
            let p = resolve(base, name);
            if !name.trim().is_empty() && p.is_file() {
                Some(p)
            } else {
                loss_maps_missing.push(if name.trim().is_empty() {
                    format!("{}: a gear without LossMap", vgbx_path.display())
                } else {
                    p.display().to_string()
                });
                None
            }
        };
        let maps: Vec<Option<PathBuf>> = (0..=ng)
            .map(|g| {
                found(
                    gbx.loss_map_files.get(g).map_or("", String::as_str),
                    vgbx_path,
                )
            })
            .collect();
        let ret = veh
            .retarder
            .as_ref()
            .map(|r| (r, found(&r.file, vveh_path)));
        if maps.iter().all(Option::is_some) && ret.as_ref().is_none_or(|(_, p)| p.is_some()) {
            let text = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
            axle_loss_map = text(&maps[0]);
            gear_loss_maps = maps[1..].iter().filter_map(text).collect();
            retarder = ret.map(|(r, p)| crate::truck::RetarderSpec {
                loss_map: text(&p).unwrap_or_default(),
                ratio: r.ratio,
                position: if r.kind == "primary" {
                    crate::truck::losses::RetarderPosition::Primary
                } else {
                    crate::truck::losses::RetarderPosition::Secondary
                },
            });
        }
    }
    let efficiencies = DrivelineEfficiencies {
        indirect_gear: eta_indirect,
        direct_gear: eta_direct,
        axle: eta_axle,
        engine_speed_rpm: n_engine_rpm,
        gearbox_input_torque_nm: t_gbx_in,
        sources,
    };

    // --- engine ----------------------------------------------------------------------------
    let veng_name = veng_path.display().to_string();
    if eng.fuel_map_file.trim().is_empty() {
        return Err(Error::invalid(
            format!("{veng_name}: Body.FuelMap"),
            "missing: the `.vmap` fuel map file name",
        ));
    }
    if eng.full_load_curve_file.trim().is_empty() {
        return Err(Error::invalid(
            format!("{veng_name}: Body.FullLoadCurve"),
            "missing: the `.vfld` full-load curve file name",
        ));
    }
    let fuel_map = must_exist(resolve(veng_path, &eng.fuel_map_file), veng_path, "FuelMap")?;
    let full_load = must_exist(
        resolve(veng_path, &eng.full_load_curve_file),
        veng_path,
        "FullLoadCurve",
    )?;
    let engine = EngineSpec {
        name: if eng.model_name.is_empty() {
            "VECTO engine".into()
        } else {
            eng.model_name.clone()
        },
        fuel_map: fuel_map.display().to_string(),
        full_load_curve: full_load.display().to_string(),
        cylinders: ASSUMED_CYLINDERS,
        displacement_l: eng.displacement_ccm / 1000.0,
        idle_speed_rpm: eng.idle_speed_rpm,
        inertia_kg_m2: opts.per_gear_inertia.then(|| {
            vecto_engine_inertia_kg_m2(
                eng.displacement_ccm / 1000.0,
                gbx.gearbox_type.eq_ignore_ascii_case("AT"),
            )
        }),
    };

    // --- geometry: the CoG that reproduces the steer share ---------------------------------
    let wb = opts.wheelbase_m;
    let cog_x = if with_trailer {
        TRACTOR_CURB_COG_FRACTION * wb
    } else {
        (1.0 - s.steer) * wb
    };
    let semitrailer = with_trailer
        .then(|| standard_semitrailer(opts.extra_mass_kg, capacity, opts.trailer_tyres / 2, wb, s));
    let tractor_curb = if with_trailer {
        curb - opts.extra_mass_kg
    } else {
        curb
    };
    let rot_engine = eng.inertia_kg_m2 * (gbx.axle_ratio * i_top / r_dyn_m).powi(2);
    let name = Path::new(vveh_path)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("VECTO vehicle")
        .to_string();
    let truck = TruckSpec {
        name: format!("{name} (VECTO)"),
        curb_mass_kg: tractor_curb,
        curb_cog_x_m: cog_x,
        curb_cog_height_m: 1.1,
        wheelbase_m: wb,
        platform_start_x_m: if with_trailer {
            0.0
        } else {
            (cog_x - 1.0).max(0.0)
        },
        platform_end_x_m: if with_trailer { 0.0 } else { cog_x + 1.0 },
        payload_capacity_kg: if with_trailer { 0.0 } else { capacity },
        liquid_cog_x_m: (!with_trailer).then_some(cog_x),
        payload_cog_height_m: if with_trailer { 0.0 } else { 2.0 },
        tyres_front,
        tyres_rear,
        toe_front_deg: 0.1,
        toe_rear_deg: None,
        cd_a_m2: cd_a,
        driveline_rotating_mass_fraction: if opts.per_gear_inertia {
            0.0
        } else {
            (rot_engine / total).clamp(0.0, 0.5)
        },
        aux_power_kw: opts.aux_power_kw,
        powertrain: Powertrain {
            gear_ratios: gbx.gear_ratios.clone(),
            final_drive_ratio: gbx.axle_ratio,
            gearbox_efficiency: eta_indirect,
            direct_gear_efficiency: eta_direct,
            final_drive_efficiency: eta_axle,
            shift: ShiftSettings {
                strategy: opts.shift,
                traction_interruption_s: Some(gbx.traction_interruption_s),
                ..ShiftSettings::default()
            },
            gear_loss_maps,
            axle_loss_map,
            retarder,
        },
        engine,
        ride: TruckRide::default(),
        // the driver plans with the drive tyre's wheel, as VECTO does
        wheel_rolling_radius_mm: Some(r_dyn_m * 1000.0),
        wheel_inertia_kg_m2: Some(
            rear.wheel_inertia_kg_m2
                .unwrap_or(crate::tyre::DEFAULT_WHEEL_INERTIA_KG_M2),
        ),
        launch_engine_speed_rpm: None,
        // VECTO's masses are without a fitment of our own: no tyre-mass correction
        curb_tyre_mass_kg: None,
        // 96/53/EC: non-driven axle 10 t, driven 11.5 t; the combination's gross mass
        limits: crate::truck::TruckLimits {
            front_axle_kg: 10_000.0,
            rear_axle_kg: 11_500.0,
            gross_kg: opts.max_total_mass_kg,
        },
        packaging: Default::default(),
        compliance: Default::default(),
        semitrailer,
        rear_axles: Vec::new(),
    };
    truck.validate().map_err(|e| match e {
        Error::Invalid { field, message } => {
            Error::invalid(format!("{vveh_name} (as tyreopt {field})"), message)
        }
        e => e,
    })?;
    Ok(VectoVehicle {
        truck,
        fitment: FitmentSpec {
            front,
            rear,
            trailer: with_trailer.then(vecto_trailer_tyre),
        },
        declared_cd_a_m2: veh.cda_m2,
        vehicle: veh,
        gearbox: gbx,
        engine: eng,
        efficiencies,
        loss_maps_missing,
        options: opts.clone(),
    })
}

/// Unladen 4x2 tractor's centre of gravity as a fraction of its wheelbase [-] (0.35: about
/// 65 % of a tractor's curb mass on its steer axle \[U\]; VECTO has no geometry). Used only by
/// startability and handling: with VECTO's axle shares the loads do not depend on it.
pub const TRACTOR_CURB_COG_FRACTION: f64 = 0.35;

/// VECTO's standard semitrailer (ST1: 7 500 kg curb, 3 axles of single 385/65 R22.5, 24 t
/// permitted on the group; docs/VECTO-NOTES.md §8) with the combination's axle shares `s` (so
/// its loads are VECTO's), and a geometry VECTO does not give, used by startability and
/// handling only: kingpin 0.5 m ahead of the drive axle at 1.15 m, kingpin to tridem centre
/// 7.7 m with 1.31 m spacing, curb CoG 5.0 m behind the kingpin at 1.2 m, load space 0–12.6 m
/// behind the kingpin (13.6 m box), payload CoG at 2.0 m (docs/MULTI-AXLE.md §4.1 \[U\]).
pub fn standard_semitrailer(
    curb_mass_kg: f64,
    payload_capacity_kg: f64,
    axles: u32,
    tractor_wheelbase_m: f64,
    s: AxleShares,
) -> SemitrailerSpec {
    SemitrailerSpec {
        name: "VECTO standard semitrailer ST1".into(),
        coupling: crate::truck::Coupling::FifthWheel,
        curb_mass_kg,
        curb_cog_x_m: 5.0,
        curb_cog_height_m: 1.2,
        fifth_wheel_x_m: tractor_wheelbase_m - 0.5,
        fifth_wheel_height_m: 1.15,
        axle_group_x_m: 7.7,
        axles,
        axle_spacing_m: 1.31,
        tyres_per_axle: 2,
        platform_start_x_m: 0.0,
        platform_end_x_m: 12.6,
        payload_capacity_kg: payload_capacity_kg.max(1.0),
        liquid_cog_x_m: None,
        payload_cog_height_m: 2.0,
        toe_deg: 0.0,
        permitted_group_kg: 24_000.0,
        // VECTO's masses are without a fitment of our own: its trailer tyre's mass
        curb_tyre_mass_kg: vecto_trailer_tyre().geometry().ok().map(|g| g.mass_kg),
        axle_shares: Some(s),
    }
}

/// VECTO's generic declaration trailer tyre: 385/65 R22.5, RRC [`VECTO_TRAILER_RRC_ISO`] at
/// Fz_ISO [`VECTO_TRAILER_FZ_ISO_N`], wheel inertia 19.2 kg·m² (`Wheels.csv`).
pub fn vecto_trailer_tyre() -> TyreSpec {
    TyreSpec {
        name: format!(
            "VECTO generic trailer tyre 385/65 R22.5 (RRC {:.2} kg/t)",
            VECTO_TRAILER_RRC_ISO * 1000.0
        ),
        size: Some("385/65 R22.5".into()),
        declared_rrc_kg_per_t: Some(VECTO_TRAILER_RRC_ISO * 1000.0),
        fz_iso_n: Some(VECTO_TRAILER_FZ_ISO_N),
        wheel_inertia_kg_m2: Some(19.2),
        ..TyreSpec::default()
    }
}

/// The auxiliary technologies of VECTO's generic Class 5 job (`Class5_Tractor_DECL.vecto`),
/// whose declaration power [`CLASS5_LONGHAUL_AUX_KW`] tyreopt knows; a job with others is
/// refused (tyreopt does not carry VECTO's auxiliary tables).
pub const CLASS5_GENERIC_AUX: [(&str, &str); 5] = [
    (
        "FAN",
        "Belt driven or driven via transm. - Electronically controlled visco clutch",
    ),
    ("STP", "Fixed displacement with elec. control"),
    ("AC", "Default"),
    ("ES", "Standard technology"),
    ("PS", "Medium Supply 2-stage + ESS + AMS"),
];

/// The auxiliary technologies of tyreopt's job for the generic Class 2
/// (`data/vecto/class2-parity/Class2_RigidTruck_DECL.vecto`; VECTO's own Class 2 job is not
/// public): the technologies whose declaration powers are the vsum's per-auxiliary energies
/// ([`CLASS2_LONGHAUL_AUX_KW`]).
pub const CLASS2_GENERIC_AUX: [(&str, &str); 5] = [
    (
        "FAN",
        "Crankshaft mounted - Bimetallic controlled visco clutch",
    ),
    ("STP", "Fixed displacement with elec. control"),
    ("AC", "Default"),
    ("ES", "Standard technology"),
    ("PS", "Medium Supply 1-stage + ESS + AMS"),
];

/// What the declaration adds to a job beyond [`VectoVehicleOptions`]: the VECTO group, the
/// cross-wind parameter set and the trailer's drag-area increment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VectoDeclaration {
    /// VECTO group (2: rigid 4x2 10–12 t; 5: tractor 4x2 above 16 t).
    pub group: u32,
    /// Technically permitted mass of the truck \[kg\] (`.vveh` `MassMax`).
    pub truck_max_kg: f64,
    /// Cross-wind parameters (VECTO 3.x picks them by vehicle category: group 5
    /// `TractorSemitrailer`, group 2 `RigidSolo` even with the trailer; the later segment
    /// table's `RigidTrailer` gives +17 % E_air on the Class 2 vsum).
    pub crosswind: CrossWindParams,
    /// Drag-area increment of the standard trailer \[m²\] (group 5 ST1: 0, the declared CdA is
    /// the combination's; group 2 T1: 1.3).
    pub delta_cd_a_m2: f64,
}

impl VectoDeclaration {
    /// The group's LongHaul reference payload \[kg\]: group 5 the segment table's 19 300 kg;
    /// group 2 the truck's (VECTO 3.x `Payloads.csv`: 1 900 + (m_max − 7 500)·10/17 kg for
    /// 7.5–17 t) plus 75 % of the T1 trailer's (10 500 − 3 400 kg) — 9 866.18 kg for the generic
    /// Class 2's 11 990 kg, the Class 2 vsum's reference row.
    pub fn reference_payload_kg(&self) -> f64 {
        if self.group == 2 {
            1_900.0
                + (self.truck_max_kg - 7_500.0) * 10.0 / 17.0
                + 0.75 * (GROUP2_TRAILER_GROSS_KG - GROUP2_TRAILER_MASS_KG)
        } else {
            GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG
        }
    }

    /// `opts` with this group's declaration values: unchanged for group 5 (whose values are
    /// [`VectoVehicleOptions::group5_longhaul`]'s, the caller's to change); for group 2 the
    /// mass, shares, trailer tyres and auxiliaries of [`VectoVehicleOptions::group2_longhaul`],
    /// the other options (loss model, overlay, shift, payload, ...) kept.
    pub fn options(&self, opts: &VectoVehicleOptions) -> VectoVehicleOptions {
        if self.group != 2 {
            return opts.clone();
        }
        let g = VectoVehicleOptions::group2_longhaul(opts.payload_kg, self.truck_max_kg);
        VectoVehicleOptions {
            extra_mass_kg: g.extra_mass_kg,
            max_total_mass_kg: g.max_total_mass_kg,
            axle_shares: g.axle_shares,
            trailer_tyres: g.trailer_tyres,
            aux_power_kw: g.aux_power_kw,
            ..opts.clone()
        }
    }
}

/// The declaration data of a job (`.vecto`): its group (from the vehicle it names, checked as
/// [`load_vecto_job_with`] does), cross-wind set and trailer ΔCdA.
pub fn vecto_job_declaration(job_path: &Path) -> Result<VectoDeclaration> {
    let (_, _, _, d) = vecto_job_files(job_path)?;
    Ok(d)
}

/// Load a VECTO declaration job (`.vecto`) for group 5 (4x2 tractor above 16 t) on LongHaul at
/// `payload_kg`: the vehicle, engine and gearbox files it names (next to the job), VECTO's
/// standard semitrailer and trailer tyre, the segment table's axle shares, and the auxiliary
/// power of its technologies. `substitute_gear_loss_maps` stand in for per-gear maps the
/// `.vgbx` names but does not ship (else the fallback constants). Anything else is an
/// [`Error::Invalid`] naming the job's or the vehicle's key: an engineering-mode job, an
/// engine-only job, a vehicle that is not a 4x2 tractor above 16 t, other auxiliary
/// technologies.
pub fn load_vecto_job(
    job_path: &Path,
    payload_kg: f64,
    substitute_gear_loss_maps: Option<GearLossMaps>,
    crosswind: CrossWind,
) -> Result<VectoVehicle> {
    let opts = VectoVehicleOptions {
        substitute_gear_loss_maps,
        crosswind,
        ..VectoVehicleOptions::group5_longhaul(payload_kg)
    };
    load_vecto_job_with(job_path, &opts)
}

/// [`load_vecto_job`] with every vehicle option given (the payload and cross-wind included;
/// the checks of the job and vehicle are the same).
pub fn load_vecto_job_with(job_path: &Path, opts: &VectoVehicleOptions) -> Result<VectoVehicle> {
    let (vveh, vgbx, veng, _) = vecto_job_files(job_path)?;
    load_vecto_vehicle(&vveh, &vgbx, &veng, opts)
}

/// The vehicle, gearbox and engine files of a declaration job and its declaration data, after
/// checking what tyreopt supports (a group 5 tractor or a group 2 rigid, each with its generic
/// auxiliaries).
fn vecto_job_files(job_path: &Path) -> Result<(PathBuf, PathBuf, PathBuf, VectoDeclaration)> {
    let job = read_vecto_job_file(job_path)?;
    let name = job_path.display().to_string();
    if !job.declaration_mode {
        return Err(Error::invalid(
            format!("{name}: Body.SavedInDeclMode"),
            "tyreopt reads declaration-mode jobs only (its trailer, shares and auxiliaries come from the declaration tables)",
        ));
    }
    if job.engine_only {
        return Err(Error::invalid(
            format!("{name}: Body.EngineOnlyMode"),
            "an engine-only job has no vehicle to drive",
        ));
    }
    let vveh = must_exist(
        resolve(job_path, &job.vehicle_file),
        job_path,
        "VehicleFile",
    )?;
    let veng = must_exist(resolve(job_path, &job.engine_file), job_path, "EngineFile")?;
    let vgbx = must_exist(
        resolve(job_path, &job.gearbox_file),
        job_path,
        "GearboxFile",
    )?;
    let veh = read_vveh_file(&vveh)?;
    let vname = vveh.display().to_string();
    let tractor = veh.vehicle_category.eq_ignore_ascii_case("Tractor");
    let rigid = veh.vehicle_category.eq_ignore_ascii_case("RigidTruck");
    let decl = if tractor && veh.max_mass_kg > 16_000.0 {
        VectoDeclaration {
            group: 5,
            truck_max_kg: veh.max_mass_kg,
            crosswind: CROSSWIND_TRACTOR_SEMITRAILER,
            delta_cd_a_m2: 0.0,
        }
    } else if rigid && veh.max_mass_kg > 10_000.0 && veh.max_mass_kg <= 12_000.0 {
        VectoDeclaration {
            group: 2,
            truck_max_kg: veh.max_mass_kg,
            // VECTO 3.x `DeclarationData.AirDrag.Lookup(VehicleCategory)`: RigidTruck → RigidSolo
            // (later releases take RigidTrailer when a trailer is attached)
            crosswind: CROSSWIND_RIGID_SOLO,
            delta_cd_a_m2: GROUP2_TRAILER_DELTA_CDA_M2,
        }
    } else if tractor {
        return Err(Error::invalid(
            format!("{vname}: Body.MassMax"),
            format!(
                "group 5 is above 16 t technically permitted mass, got {} kg",
                veh.max_mass_kg
            ),
        ));
    } else if rigid {
        return Err(Error::invalid(
            format!("{vname}: Body.MassMax"),
            format!(
                "tyreopt reads rigid trucks of group 2 (4x2, above 10 t up to 12 t) only, got {} kg",
                veh.max_mass_kg
            ),
        ));
    } else {
        return Err(Error::invalid(
            format!("{vname}: Body.VehCat"),
            format!(
                "tyreopt reads VECTO group 5 (a 4x2 tractor above 16 t) and group 2 (a 4x2 rigid truck of 10–12 t), got {:?}",
                veh.vehicle_category
            ),
        ));
    };
    let generic: &[(&str, &str)] = if decl.group == 2 {
        &CLASS2_GENERIC_AUX
    } else {
        &CLASS5_GENERIC_AUX
    };
    for (i, (id, tech)) in job.aux.iter().enumerate() {
        let known = generic
            .iter()
            .any(|(k, t)| k == id && tech.len() == 1 && tech[0] == *t);
        if !known {
            return Err(Error::invalid(
                format!("{name}: Body.Aux[{i}].Technology"),
                format!(
                    "tyreopt knows the declaration power of the generic Class {}'s auxiliaries only ({}); got {id} {tech:?}",
                    decl.group,
                    generic
                        .iter()
                        .map(|(k, t)| format!("{k}: {t}"))
                        .collect::<Vec<_>>()
                        .join("; ")
                ),
            ));
        }
    }
    Ok((vveh, vgbx, veng, decl))
}

/// A mission for a VECTO run: `road` (e.g. `embedded:longhaul`) at `payload_kg` \[kg\] with
/// every other setting at its default (air density 1.188 kg/m³ = VECTO's, the `Truck.vacc`
/// driver limits, 10 m step).
pub fn vecto_mission(name: &str, road: &str, payload_kg: f64) -> Result<MissionSpec> {
    check_range("payload_kg", payload_kg, 0.0, 1.0e5)?;
    let m = MissionSpec::new(name, road, payload_kg);
    m.validate()?;
    Ok(m)
}

/// The mission for a VECTO job (`.vecto`): [`vecto_mission`] with VECTO's driver
/// (`model = "vecto"`: look-ahead coasting), and overspeed on descents when the job's
/// `OverSpeedEcoRoll.Mode` is `Overspeed`. The overspeed is 5 km/h, the declaration value of
/// the early VECTO 3.x build the shipped Class 5 `.vsum` was made with; VECTO from about 3.2
/// on uses 2.5 km/h (in declaration mode the job's own `OverSpeed` number is not used).
pub fn vecto_job_mission(
    name: &str,
    road: &str,
    payload_kg: f64,
    job_path: &Path,
) -> Result<MissionSpec> {
    let job = read_vecto_job_file(job_path)?;
    let mut m = vecto_mission(name, road, payload_kg)?;
    m.driver.model = crate::mission::DriverModel::Vecto;
    let overspeed = job
        .overspeed_mode
        .as_deref()
        .is_some_and(|s| s.trim().eq_ignore_ascii_case("overspeed"));
    m.driver.overspeed_kmh = if overspeed {
        VECTO_EARLY_3X_OVERSPEED_KMH
    } else {
        0.0
    };
    m.validate()?;
    Ok(m)
}

/// Overspeed \[km/h\] of VECTO's early 3.x declaration data (`OverSpeedEcoRoll.OverSpeed`;
/// 2.5 km/h from about VECTO 3.2 on).
pub const VECTO_EARLY_3X_OVERSPEED_KMH: f64 = 5.0;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn total_rrc_is_the_iso_value_at_the_iso_load() {
        // One axle carrying everything on w tyres at exactly Fz_ISO each: RRC = RRC_ISO.
        let (w, fz) = (4u32, 30_000.0);
        let m = f64::from(w) * fz / G;
        let r = vecto_total_rrc(&[(1.0, 0.006, fz, w)], m).unwrap();
        assert!((r - 0.006).abs() < 1e-15);
        // Twice the load per tyre: × 2^(β−1) = 2^−0.1.
        let r2 = vecto_total_rrc(&[(1.0, 0.006, fz, w)], 2.0 * m).unwrap();
        assert!((r2 - 0.006 * 2f64.powf(-0.1)).abs() < 1e-15);
    }

    #[test]
    fn group5_options_validate_and_bad_shares_do_not() {
        let o = VectoVehicleOptions::group5_longhaul(19_300.0);
        o.validate().unwrap();
        let mut b = o.clone();
        b.axle_shares.steer = 0.0;
        b.axle_shares.drive = 0.45;
        assert!(b.validate().is_err());
        let mut b = o.clone();
        b.crosswind = CrossWind::Effective { cd_a_m2: 0.0 };
        assert!(b.validate().is_err());
        let mut b = o;
        b.efficiency_speed_kmh = f64::INFINITY;
        assert!(b.validate().is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// With the tractor parameters ΔCdA(β) > 0 for the yaw angles a 3 m/s wind gives above
        /// 60 km/h, and the relative wind matters less the faster the truck goes: the effective
        /// CdA is above the declared one and does not increase with speed.
        #[test]
        fn crosswind_cda_is_above_declared_and_falls_with_speed(
            cda in 3.0f64..10.0, v1 in 0.0f64..130.0, dv in 0.0f64..30.0,
        ) {
            let p = CROSSWIND_TRACTOR_SEMITRAILER;
            let v2 = (v1 + dv).min(130.0);
            let c1 = vecto_crosswind_cda_m2(cda, v1, &p).unwrap();
            let c2 = vecto_crosswind_cda_m2(cda, v2, &p).unwrap();
            prop_assert!(c1 > cda && c2 > cda);
            prop_assert!(c2 <= c1 + 1e-12);
        }
    }
}
