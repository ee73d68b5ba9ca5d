//! VECTO jobs through tyreopt, and the term-by-term comparison with VECTO's own results
//! (`tyreopt evaluate --vecto-job`, `tyreopt vecto-check`; docs/VECTO-PARITY.md).
//!
//! A job is read with [`load_vecto_job_with`] (vehicle, engine, gearbox, loss maps,
//! declaration trailer and auxiliaries), driven on a VECTO cycle at one payload, with VECTO's
//! declaration cross-wind correction as one cycle-weighted CdA (a first compile with the
//! declared CdA gives the speeds it is weighted over; the parameter set and the trailer's ΔCdA
//! are the job's group's, [`vecto_job_declaration`]: group 5 tractor or group 2 rigid with T1). [`check`] then puts each energy term
//! beside the `.vsum` row of the same payload.

use std::path::Path;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::formats::vecto_vehicle::{
    CrossWind, VectoVehicle, VectoVehicleOptions, cycle_weighted_crosswind_cda_m2,
    load_vecto_job_with, vecto_job_declaration, vecto_job_mission,
};
use crate::formats::vsum::VsumRow;
use crate::report::Report;
use crate::scenario::Scenario;

/// How a VECTO job is run.
#[derive(Debug, Clone)]
pub struct VectoRun {
    /// Road: `embedded:longhaul` (VECTO's LongHaul cycle) or a `.vdri` path.
    pub road: String,
    /// Vehicle options (payload is set per run; the loss model, inertia and file overlay
    /// come from here).
    pub vehicle: VectoVehicleOptions,
    /// Driver grid step \[m\] (`None`: the mission default).
    pub step_m: Option<f64>,
    /// Fuel density for litres [kg/L] (`None`: the mission default).
    pub fuel_density_kg_per_l: Option<f64>,
    /// RRC model (VECTO's own data: `declared`).
    pub rrc_model: crate::tyre::RrcChoice,
}

/// One job at one payload: the vehicle as read, and the report.
#[derive(Debug, Clone)]
pub struct VectoResult {
    /// The vehicle tyreopt built from the job.
    pub vehicle: VectoVehicle,
    /// The cycle-weighted cross-wind CdA used \[m²\].
    pub crosswind_cd_a_m2: f64,
    /// The evaluation (VECTO's own tyres).
    pub report: Report,
}

/// Run `job` at `payload_kg` \[kg\].
pub fn run(job: &Path, payload_kg: f64, r: &VectoRun) -> Result<VectoResult> {
    // VECTO's driver (look-ahead coasting, overspeed as the job says)
    let mut mission = vecto_job_mission("VECTO cycle", &r.road, payload_kg, job)?;
    if let Some(s) = r.step_m {
        mission.driver.step_m = s;
    }
    if let Some(d) = r.fuel_density_kg_per_l {
        mission.economics.fuel_density_kg_per_l = d;
    }
    let options = crate::Options {
        rrc_model: r.rrc_model,
        ..crate::Options::default()
    };
    let compile = |v: &VectoVehicle| -> Result<(crate::Inputs, crate::Compiled)> {
        let s = Scenario {
            truck: v.truck.clone(),
            fitment: v.fitment.clone(),
            mission: mission.clone(),
            options: options.clone(),
        };
        let i = s.load()?;
        let c = i.compile()?;
        Ok((i, c))
    };
    // the group's declaration values (group 2: trailer T1, its shares and auxiliaries)
    let decl = vecto_job_declaration(job)?;
    let vehicle = decl.options(&r.vehicle);
    let opts = |crosswind| VectoVehicleOptions {
        payload_kg,
        crosswind,
        ..vehicle.clone()
    };
    let v0 = load_vecto_job_with(job, &opts(CrossWind::None))?;
    let (_, c0) = compile(&v0)?;
    let cda = cycle_weighted_crosswind_cda_m2(
        c0.cycle(),
        v0.declared_cd_a_m2 + decl.delta_cd_a_m2,
        &decl.crosswind,
    )?;
    let v = load_vecto_job_with(job, &opts(CrossWind::Effective { cd_a_m2: cda }))?;
    let (i, c) = compile(&v)?;
    let report = c.evaluate(&i.fitment)?;
    Ok(VectoResult {
        vehicle: v,
        crosswind_cd_a_m2: cda,
        report,
    })
}

/// One term of the comparison.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Term {
    /// Name (`fuel_g_per_km`, `e_air_kwh`, ...).
    pub term: &'static str,
    /// tyreopt's value (unit in the name).
    pub tyreopt: f64,
    /// The `.vsum`'s value.
    pub vecto: f64,
    /// tyreopt / VECTO − 1 [-] (0 when both are 0).
    pub rel: f64,
}

/// The comparison at one payload.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// The vsum row's job id.
    pub job: String,
    /// Payload \[kg\].
    pub loading_kg: f64,
    /// The terms, in a fixed order.
    pub terms: Vec<Term>,
    /// The vsum's fuel correction (FC-Final / FC-Map) [-], which tyreopt applies on top of
    /// its map fuel for `fuel_g_per_km` (shown as its own number: `fc_map_g_per_km` is before).
    pub vecto_fc_correction: f64,
    /// Loss maps the job names that could not be found (then constant efficiencies stood in).
    pub loss_maps_missing: Vec<String>,
    /// tyreopt's gear changes over the run.
    pub gear_shifts: u32,
    /// tyreopt's traction interruptions (the AMT's or MT's `TracInt` at each shift).
    pub traction_interruption: Option<crate::report::TractionInterruption>,
}

/// The terms of `report` beside `row` (VECTO's definitions, docs/VECTO-PARITY.md §1):
/// fuel, E_air, E_roll (all axles), E_grad, E_brake, E_brake + engine drag at the clutch
/// (with the auxiliaries' energy while motored), gearbox + axle
/// losses (tyreopt's driveline loss less the tyres' slip), retarder, their sum with the
/// retarder, time, and the deceleration time share.
pub fn terms(report: &Report, row: &VsumRow) -> (Vec<Term>, f64) {
    let e = &report.energy_kwh;
    let km = report.distance_km;
    let corr = if row.fc_map_g_per_km > 0.0 {
        row.fc_final_g_per_km / row.fc_map_g_per_km
    } else {
        1.0
    };
    let map_g_km = report.fuel.kg * 1000.0 / km;
    let t = |term, tyreopt: f64, vecto: f64| Term {
        term,
        tyreopt,
        vecto,
        rel: if vecto == 0.0 && tyreopt == 0.0 {
            0.0
        } else {
            tyreopt / vecto - 1.0
        },
    };
    let gbx_axl = e.driveline_loss - e.tyre_slip;
    let v = vec![
        t("fuel_g_per_km", map_g_km * corr, row.fc_final_g_per_km),
        t("fc_map_g_per_km", map_g_km, row.fc_map_g_per_km),
        t("e_air_kwh", e.air, row.e_air_kwh),
        t(
            "e_roll_kwh",
            e.roll_steer + e.roll_drive + e.roll_trailer,
            row.e_roll_kwh,
        ),
        t("e_grad_kwh", e.grade, row.e_grad_kwh),
        t("e_brake_kwh", e.brake, row.e_brake_kwh),
        // VECTO's E_clutch_neg is at the clutch: the motored engine's drag plus the auxiliaries
        // it drives meanwhile
        t(
            "e_brake_plus_engine_drag_kwh",
            e.brake + e.engine_drag + e.aux_motored,
            row.e_brake_kwh - row.e_clutch_neg_kwh,
        ),
        t("e_gbx_axl_loss_kwh", gbx_axl, row.e_gbx_axl_loss_kwh),
        t("e_ret_loss_kwh", e.retarder, row.e_ret_loss_kwh),
        t(
            "e_gbx_axl_ret_loss_kwh",
            gbx_axl + e.retarder,
            row.e_gbx_axl_loss_kwh + row.e_ret_loss_kwh,
        ),
        t("time_s", report.duration_s, row.time_s),
    ];
    (v, corr)
}

/// Run `job` at each `.vsum` row of `cycle_file` (e.g. `LongHaul.vdri`) whose `Input File`
/// is the job's file stem, and compare. Errors: no such row.
pub fn check(
    job: &Path,
    rows: &[VsumRow],
    cycle_file: &str,
    r: &VectoRun,
) -> Result<Vec<CheckRow>> {
    // A vsum may hold several jobs: the rows of this one (by its file stem) on that cycle.
    let stem = job.file_stem().and_then(|s| s.to_str()).unwrap_or("");
    let mine: Vec<&VsumRow> = rows
        .iter()
        .filter(|x| x.cycle == cycle_file && (x.input_file.is_empty() || x.input_file == stem))
        .collect();
    if mine.is_empty() {
        return Err(Error::invalid(
            "vsum",
            format!("no successful row of job {stem:?} on cycle {cycle_file:?}"),
        ));
    }
    mine.into_iter()
        .map(|row| {
            let res = run(job, row.loading_kg, r)?;
            let (terms, corr) = terms(&res.report, row);
            Ok(CheckRow {
                job: row.job.clone(),
                loading_kg: row.loading_kg,
                terms,
                vecto_fc_correction: corr,
                loss_maps_missing: res.vehicle.loss_maps_missing.clone(),
                gear_shifts: res.report.gear_shifts,
                traction_interruption: res.report.traction_interruption,
            })
        })
        .collect()
}
