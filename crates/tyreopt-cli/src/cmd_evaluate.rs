//! `tyreopt evaluate`: one scenario, as a readable summary or JSON, with an optional trace.

use crate::args::ScenarioArgs;
use crate::output;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct EvaluateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// Write the per-step trace as CSV to this file.
    #[arg(long)]
    pub trace: Option<PathBuf>,
    /// A VECTO declaration job (`.vecto`, a group 5 4x2 tractor or a group 2 4x2 rigid): vehicle
    /// (all axles, RRC and Fz_ISO per axle, twin tyres), engine and gearbox from its files,
    /// VECTO's standard trailer and trailer tyre, declaration auxiliaries and cross-wind CdA,
    /// VECTO's driver (look-ahead coasting; overspeed 5 km/h if the job's mode is Overspeed) and
    /// AMT with its traction interruption; LongHaul at --payload-kg (default the group's
    /// reference payload: 19 300 kg for group 5, 9 866 kg for the generic Class 2) unless
    /// --road/--vdri names a cycle.
    #[arg(long, value_name = "FILE.vecto", conflicts_with_all = ["truck", "vehicle", "tyre", "mission"])]
    pub vecto_job: Option<PathBuf>,
    /// With --vecto-job: a TOML `[files]` table of file names the VECTO files write → paths, for
    /// maps a job names but does not ship (e.g. data/vecto/class5-parity.toml).
    #[arg(long, value_name = "FILE.toml", requires = "vecto_job")]
    pub vecto_files: Option<PathBuf>,
    /// With --vecto-job: constant driveline efficiencies instead of the loss maps.
    #[arg(long, requires = "vecto_job")]
    pub vecto_efficiencies: bool,
}

/// `--vecto-job`: the job's vehicle on its cycle under the declared-RRC model, with the
/// cross-wind CdA weighted over the drive (`tyreopt::study::vecto::run`).
fn vecto_job(a: &EvaluateArgs, job: &std::path::Path) -> Result<tyreopt::Report> {
    use tyreopt::formats::vecto_vehicle::*;
    let sa = &a.scenario;
    let payload = match sa.payload_kg {
        Some(p) => p,
        None => vecto_job_declaration(job)?.reference_payload_kg(),
    };
    let road = match &sa.road {
        Some(p) => p
            .to_str()
            .ok_or_else(|| output::usage("--road: the path is not UTF-8"))?
            .to_string(),
        None => "embedded:longhaul".into(),
    };
    let mut run = vecto_run(
        road,
        sa.step_m,
        a.vecto_files.as_deref(),
        a.vecto_efficiencies,
    )?;
    if let Some(m) = sa.rrc_model {
        run.rrc_model = m;
    }
    let res = tyreopt::study::vecto::run(job, payload, &run)?;
    if !res.vehicle.loss_maps_missing.is_empty() {
        eprintln!(
            "evaluate: the job names loss maps that are not there ({}); constant efficiencies stand in (give the files with --vecto-files)",
            res.vehicle.loss_maps_missing.join(", ")
        );
    }
    Ok(res.report)
}

/// How `--vecto-job` and `vecto-check` run a job: the road, grid step, file overlay and loss
/// model.
pub fn vecto_run(
    road: String,
    step_m: Option<f64>,
    files: Option<&std::path::Path>,
    efficiencies: bool,
) -> Result<tyreopt::study::vecto::VectoRun> {
    use tyreopt::formats::vecto_vehicle::*;
    let mut vehicle = VectoVehicleOptions::group5_longhaul(0.0);
    if let Some(f) = files {
        vehicle.file_overlay = read_file_overlay(f)?;
    }
    if efficiencies {
        vehicle.loss_model = VectoLossModel::Efficiencies;
    }
    Ok(tyreopt::study::vecto::VectoRun {
        road,
        vehicle,
        step_m,
        fuel_density_kg_per_l: None,
        rrc_model: tyreopt::tyre::RrcChoice::Declared,
    })
}

pub fn run(a: &EvaluateArgs) -> Result<()> {
    if let Some(job) = &a.vecto_job {
        let r = vecto_job(a, job)?;
        if a.json {
            println!("{}", serde_json::to_string_pretty(&r)?);
        } else {
            print!("{}", summary(&r, crate::term::width()));
        }
        return Ok(());
    }
    let inp = output::inputs(&a.scenario, false)?;
    let m = &inp.missions[0];
    let fit = inp.fitment(&inp.per_position.fitment(&inp.tyres[0]))?;
    let c = inp.compile(m)?;
    let r = if let Some(path) = &a.trace {
        let mut steps: Vec<tyreopt::drive::Step> = Vec::with_capacity(c.cycle().len());
        let r = c.evaluate_with(&fit, &mut steps)?;
        output::write_atomic(path, output::csv_text(&steps)?.as_bytes())?;
        r
    } else {
        c.evaluate(&fit)?
    };
    if a.json {
        println!("{}", serde_json::to_string_pretty(&r)?);
    } else {
        print!("{}", summary(&r, crate::term::width()));
    }
    Ok(())
}

fn ok(b: bool) -> &'static str {
    if b { "ok" } else { "VIOLATED" }
}

/// Duration as `1 h 15 min 05 s`.
fn hms(s: f64) -> String {
    let t = s.max(0.0).round() as u64;
    let (h, m, sec) = (t / 3600, (t % 3600) / 60, t % 60);
    if h > 0 {
        format!("{h} h {m:02} min {sec:02} s")
    } else {
        format!("{m} min {sec:02} s")
    }
}

/// The report as readable text with units, one topic per paragraph, wrapped to `width`.
pub fn summary(r: &tyreopt::Report, width: usize) -> String {
    use crate::term::{fixed, grouped, sig};
    let s = &r.subject;
    let e = &r.energy_kwh;
    let cur = &r.cost.currency;
    let c = &r.constraints;
    let scale = e.engine_positive.abs().max(1.0);
    let kwh = |x: f64| {
        let v = sig(x, 3, scale);
        if v == "0" {
            "0".to_string()
        } else {
            fixed(x, 2)
        }
    };
    let mut items: Vec<(&str, String)> = vec![
        (
            "Scenario",
            format!(
                "{} on {} (road {}); truck {}; payload {} kg {}, gross {} kg (front axle {} kg, rear axle {} kg)",
                s.tyre,
                s.mission,
                s.road,
                s.truck,
                grouped(s.payload_kg),
                s.load_type,
                grouped(s.mass_kg),
                grouped(s.front_axle_kg),
                grouped(s.rear_axle_kg)
            ),
        ),
        (
            "Drive",
            format!(
                "{} km in {} (mean {} km/h including stops), {} gear shifts",
                fixed(r.distance_km, 1),
                hms(r.duration_s),
                fixed(r.mean_speed_kmh, 1),
                r.gear_shifts
            ),
        ),
        (
            "Fuel",
            format!(
                "{} L/100 km ({} L, {} kg over the mission); mean BSFC {} g/kWh; CO2 {} kg/100 km",
                fixed(r.fuel.l_per_100km, 2),
                fixed(r.fuel.litres, 2),
                fixed(r.fuel.kg, 2),
                fixed(r.fuel.bsfc_g_per_kwh, 1),
                fixed(r.co2.kg_per_100km, 1)
            ),
        ),
        (
            "Energy",
            format!(
                "positive engine work {} kWh = rolling steer {} + rolling drive {} + rolling trailer {} + air {} + grade {} + inertia {} + braking {} + driveline {} (drive-tyre slip {} of it) + auxiliaries {} kWh",
                kwh(e.engine_positive),
                kwh(e.roll_steer),
                kwh(e.roll_drive),
                kwh(e.roll_trailer),
                kwh(e.air),
                kwh(e.grade),
                kwh(e.inertia),
                kwh(e.brake),
                kwh(e.driveline_loss),
                kwh(e.tyre_slip),
                kwh(e.aux)
            ),
        ),
        (
            "RRC",
            format!(
                "{} model; {} % of speed points outside the surrogate's validity region; per position below",
                r.rrc.model,
                fixed(r.rrc.outside_validity_fraction * 100.0, 1)
            ),
        ),
    ];
    let trailer = r.axles.iter().find(|a| a.position == "trailer");
    items.push((
        "Cost",
        format!(
            "total {} {cur}/100 km = fuel {} + tyre wear {} (front {}, rear {}{}){}; fuel {} {cur}/L, tyre {} {cur}; {} cost mode",
            fixed(r.cost.total_per_100km, 2),
            fixed(r.cost.fuel_per_100km, 2),
            fixed(r.cost.tyre_per_100km, 2),
            fixed(r.cost.tyre_front_per_100km, 2),
            fixed(r.cost.tyre_rear_per_100km, 2),
            trailer
                .map(|_| format!(", trailer {}", fixed(r.cost.tyre_trailer_per_100km, 2)))
                .unwrap_or_default(),
            r.cost
                .per_tonne_km
                .map(|x| format!(", {} {cur} per tonne-km", sig(x, 3, 1.0)))
                .unwrap_or_default(),
            fixed(r.cost.fuel_price_per_l, 2),
            grouped(s.tyre_price),
            crate::term::word(&r.cost.mode)
        ),
    ));
    let st = &c.startability;
    items.push((
        "Startability",
        format!(
            "max start grade {} % ({}°), limited by {}{}; required {} %: margin {} % grade — {}",
            fixed(st.max_grade_pct, 1),
            fixed(st.max_grade_deg, 1),
            crate::term::word(&st.limited_by),
            if st.capped { " (capped)" } else { "" },
            fixed(st.required_grade_pct, 1),
            fixed(st.margin_pct, 1),
            ok(st.ok)
        ),
    ));
    if let Some(l) = &c.startability_tag_lifted {
        items.push((
            "",
            format!(
                "with the tag axle lifted (traction help): {} %, drive axle {} kg at that grade (a temporary overload, not checked against its permitted load)",
                fixed(l.max_grade_pct, 1),
                grouped(l.rear_axle_load_n / tyreopt::units::G)
            ),
        ));
    }
    let hd = &c.handling;
    items.push((
        "Handling",
        format!(
            "understeer gradient {} deg/g, allowed {}–{} deg/g: margin {} deg/g — {}; cornering stiffness front {} kN/rad, rear {} kN/rad",
            fixed(hd.k_us_deg_per_g, 2),
            fixed(hd.min_deg_per_g, 1),
            fixed(hd.max_deg_per_g, 1),
            fixed(hd.margin_deg_per_g, 2),
            ok(hd.ok),
            grouped(hd.c_front_n_per_rad / 1000.0),
            grouped(hd.c_rear_n_per_rad / 1000.0)
        ),
    ));
    if let (Some(lc), Some(leq)) = (hd.rear_centroid_m, hd.equivalent_wheelbase_m) {
        items.push((
            "",
            format!(
                "rear group: stiffness centre L_c {} m, equivalent wheelbase L_eq {} m",
                fixed(lc, 2),
                fixed(leq, 2)
            ),
        ));
    }
    let rd = &c.ride;
    let modes: Vec<String> = rd
        .natural_frequencies_hz
        .iter()
        .map(|f| sig(*f, 3, 1.0))
        .collect();
    items.push((
        "Ride",
        format!(
            "seat a_w {} m/s² r.m.s. ({}) at {} km/h on Φ0 = {:.2e} m³; limit {} m/s²: margin {} m/s² — {}; modes {} Hz",
            fixed(rd.aw_rms_m_s2, 3),
            crate::term::word(&rd.comfort),
            fixed(rd.speed_kmh, 1),
            rd.phi0_m3,
            fixed(rd.limit_m_s2, 3),
            fixed(rd.margin_m_s2, 3),
            ok(rd.ok),
            modes.join(", ")
        ),
    ));
    items.push((
        "Feasible",
        (if r.feasible {
            "yes: all three constraints met"
        } else {
            "NO: a constraint is violated"
        })
        .to_string(),
    ));
    for w in &r.warnings {
        items.push(("Warning", w.clone()));
    }
    let label_w = items.iter().map(|(k, _)| k.len()).max().unwrap_or(8) + 2;
    let mut out = String::new();
    for (k, v) in items {
        out.push_str(&crate::term::hang(k, &v, label_w, width));
        if k == "RRC" {
            out.push_str(&positions_table(r, width));
        }
    }
    out
}

/// One row per axle position: its tyre, load, RRC, wear, life, temperature and tyre cost.
fn positions_table(r: &tyreopt::Report, width: usize) -> String {
    use crate::term::{fixed, grouped, km_per_mm, sig};
    let cur = &r.cost.currency;
    let h = |n: &str, u: &str| (n.to_string(), u.to_string());
    let mut g = crate::term::Grid::new(
        vec![
            h("position", ""),
            h("tyre", ""),
            h("tyres", ""),
            h("load", "kg per tyre"),
            h("RRC", "kg/t"),
            h("wear", "mm/100 km"),
            h("wear", "km per mm"),
            h("life", "km"),
            h("surface", "°C"),
            h("tyre cost", &format!("{cur}/100 km")),
        ],
        2,
    );
    for a in &r.axles {
        g.row(vec![
            a.position.clone(),
            a.tyre.clone(),
            a.tyres.to_string(),
            grouped(a.load_per_tyre_kg),
            fixed(a.rrc_mean * 1000.0, 2),
            sig(a.wear_mm_per_100km, 3, 1.0),
            grouped(km_per_mm(a.wear_mm_per_100km)),
            grouped(a.life_km),
            fixed(a.surface_temp_c, 1),
            fixed(a.tyre_cost_per_100km, 2),
        ]);
    }
    let mut t = g.render(width);
    t.push('\n');
    t
}
