//! `tyreopt evaluate`: one scenario, as a readable summary or JSON, with an optional trace.

use crate::args::ScenarioArgs;
use crate::output;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use tyreopt::FitmentSpec;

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
    /// A VECTO declaration job (`.vecto`, group 5 4x2 tractor): vehicle (all axles, RRC and
    /// Fz_ISO per axle, twin tyres), engine and gearbox from its files, VECTO's standard
    /// semitrailer and trailer tyre, declaration auxiliaries and cross-wind CdA, VECTO's driver
    /// (look-ahead coasting; overspeed 5 km/h if the job's mode is Overspeed); LongHaul at
    /// --payload-kg (default the reference 19 300 kg) unless --road/--vdri names a cycle.
    #[arg(long, value_name = "FILE.vecto", conflicts_with_all = ["truck", "vehicle", "tyre", "mission"])]
    pub vecto_job: Option<PathBuf>,
}

/// `--vecto-job`: the job's vehicle on its cycle under the declared-RRC model (unless
/// --rrc-model says otherwise), with the cross-wind CdA weighted over the drive.
fn vecto_job(a: &EvaluateArgs, job: &std::path::Path) -> Result<tyreopt::Report> {
    use tyreopt::formats::vecto_vehicle::*;
    let sa = &a.scenario;
    let payload = sa
        .payload_kg
        .unwrap_or(GROUP5_LONGHAUL_REFERENCE_PAYLOAD_KG);
    let road = match &sa.road {
        Some(p) => p
            .to_str()
            .ok_or_else(|| output::usage("--road: the path is not UTF-8"))?
            .to_string(),
        None => "embedded:longhaul".into(),
    };
    let mut mission = vecto_job_mission("LongHaul (VECTO)", &road, payload, job)?;
    if let Some(s) = sa.step_m {
        mission.driver.step_m = s;
    }
    let options = tyreopt::Options {
        rrc_model: sa.rrc_model.unwrap_or(tyreopt::tyre::RrcChoice::Declared),
        ..tyreopt::Options::default()
    };
    let run = |v: &VectoVehicle| -> Result<(tyreopt::Inputs, tyreopt::Compiled)> {
        let s = tyreopt::Scenario {
            truck: v.truck.clone(),
            fitment: v.fitment.clone(),
            mission: mission.clone(),
            options: options.clone(),
        };
        let i = s.load()?;
        let c = i.compile()?;
        Ok((i, c))
    };
    let v0 = load_vecto_job(job, payload, None, CrossWind::None)?;
    let (_, c0) = run(&v0)?;
    let cda = cycle_weighted_crosswind_cda_m2(
        c0.cycle(),
        v0.declared_cd_a_m2,
        &CROSSWIND_TRACTOR_SEMITRAILER,
    )?;
    let v = load_vecto_job(job, payload, None, CrossWind::Effective { cd_a_m2: cda })?;
    if v.efficiencies
        .sources
        .iter()
        .any(|s| s.contains("fallback"))
    {
        eprintln!(
            "evaluate: the job's gearbox names loss maps that are not there; constant efficiencies stand in ({})",
            v.efficiencies.sources.join(", ")
        );
    }
    let (i, c) = run(&v)?;
    Ok(c.evaluate(&i.fitment)?)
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
    let tyre = inp.tyres[0].clone();
    let m = &inp.missions[0];
    let one = |p: &Option<PathBuf>| -> Result<Option<tyreopt::TyreSpec>> {
        Ok(match p {
            Some(p) => Some(tyreopt::scenario::read_tyres(p)?.remove(0)),
            None => None,
        })
    };
    let rear = one(&a.scenario.rear_tyre)?.unwrap_or_else(|| tyre.clone());
    let front = one(&a.scenario.steer_tyre)?.unwrap_or(tyre);
    let trailer = one(&a.scenario.trailer_tyre)?;
    let fit = inp.fitment(&FitmentSpec {
        front,
        rear,
        trailer,
    })?;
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
    use crate::term::{fixed, grouped, km_per_mm, sig};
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
                "front {} kg/t, rear {} kg/t (distance-weighted means, {} model); {} % of speed points outside the surrogate's validity region",
                fixed(r.rrc.front_mean * 1000.0, 2),
                fixed(r.rrc.rear_mean * 1000.0, 2),
                r.rrc.model,
                fixed(r.rrc.outside_validity_fraction * 100.0, 1)
            ),
        ),
    ];
    let trailer = r.axles.iter().find(|a| a.position == "trailer");
    for (axle, mm, life, temp) in [
        (
            "Wear front",
            r.wear.front_mm_per_100km,
            r.wear.front_life_km,
            r.wear.front_surface_temp_c,
        ),
        (
            "Wear rear",
            r.wear.rear_mm_per_100km,
            r.wear.rear_life_km,
            r.wear.rear_surface_temp_c,
        ),
    ]
    .into_iter()
    .chain(trailer.map(|a| {
        (
            "Wear trailer",
            a.wear_mm_per_100km,
            a.life_km,
            a.surface_temp_c,
        )
    })) {
        items.push((
            axle,
            format!(
                "{} mm/100 km = {} km per mm of tread; life to the minimum depth {} km; mean surface temperature {} °C",
                sig(mm, 3, 1.0),
                grouped(km_per_mm(mm)),
                grouped(life),
                fixed(temp, 1)
            ),
        ));
    }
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
    }
    out
}
