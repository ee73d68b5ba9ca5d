//! `tyreopt fleet`: a catalogue on many missions — the best tyre per mission, and the one tyre
//! that is best for the whole fleet.

use crate::args::{Format, ScenarioArgs};
use crate::output;
use anyhow::Result;
use clap::Args;
use comfy_table::{Cell, CellAlignment, Table, presets::UTF8_FULL_CONDENSED};
use std::path::PathBuf;
use tyreopt::study::{fleet, select};

#[derive(Args, Debug)]
pub struct FleetArgs {
    /// Catalogue CSV (default: the embedded illustrative catalogue).
    #[arg(long)]
    pub catalogue: Option<PathBuf>,
    /// Weight of each mission (e.g. km per year), comma-separated, one per `--mission`.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub weights: Vec<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Choose a tyre per position (steer, drive, trailer) instead of one tyre everywhere;
    /// always so for a vehicle with a semitrailer.
    #[arg(long)]
    pub per_position: bool,
    /// Missions (`--mission FILE`, repeatable; default: LongHaul, RegionalDelivery and
    /// UrbanDelivery, each empty, half and fully loaded), truck and model flags.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

pub fn run(a: &FleetArgs) -> Result<()> {
    let mut tyres = match &a.catalogue {
        Some(p) => {
            let text = tyreopt::formats::load::read_text(p)?;
            select::read_catalogue(&text, &p.display().to_string())?
        }
        None => select::default_catalogue()?,
    };
    let inp = output::inputs(&a.scenario, false)?;
    let missions = if a.scenario.mission.is_empty() {
        fleet::demo_missions(&inp.missions[0])
    } else {
        inp.missions.clone()
    };
    let missions = missions
        .iter()
        .map(|m| inp.mission(m))
        .collect::<tyreopt::Result<Vec<_>>>()?;
    let weights = (!a.weights.is_empty()).then_some(a.weights.as_slice());
    let truck = inp.truck()?;
    // --steer-tyre/--drive-tyre/--trailer-tyre pin their positions; the catalogue's tyres go
    // at the others (per position: each position chosen on its own)
    let pt = &inp.per_position;
    if !a.per_position && truck.semitrailer.is_none() {
        pt.varied(None, "the catalogue's tyres")?;
    }
    let mut pinned = select::NO_PINS;
    for p in pt.positions() {
        if let Some(t) = pt.at(p) {
            tyres.push(t.clone());
            pinned[p as usize] = Some(tyres.len() - 1);
        }
    }
    let r = if a.per_position || truck.semitrailer.is_some() {
        fleet::run_per_position_pinned(&truck, &missions, weights, &tyres, &inp.rrc()?, &pinned)?
    } else {
        fleet::run_pinned(&truck, &missions, weights, &tyres, &inp.rrc()?, &pinned)?
    };
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&r)?),
        Format::Csv => print!("{}", output::csv_text(&r.missions)?),
        Format::Table => {
            let cur = &r.currency;
            let mut t = Table::new();
            t.load_style(UTF8_FULL_CONDENSED).set_header(vec![
                "mission".to_string(),
                "payload kg".into(),
                "weight".into(),
                "best tyre".into(),
                format!("best {cur}/100km"),
                format!("fleet tyre {cur}/100km"),
                "feasible / evaluable".into(),
            ]);
            let num = |x: Option<f64>| {
                Cell::new(x.map(|v| format!("{v:.2}")).unwrap_or_else(|| "–".into()))
                    .set_alignment(CellAlignment::Right)
            };
            for m in &r.missions {
                t.add_row(vec![
                    Cell::new(&m.mission),
                    Cell::new(format!("{:.0}", m.payload_kg)).set_alignment(CellAlignment::Right),
                    Cell::new(format!("{}", m.weight)).set_alignment(CellAlignment::Right),
                    Cell::new(format!(
                        "{}{}",
                        m.best.clone().unwrap_or_else(|| "none evaluable".into()),
                        if m.best_feasible { "" } else { " (infeasible)" }
                    )),
                    num(m.best_total_per_100km),
                    num(m.fleet_tyre_total_per_100km),
                    Cell::new(format!("{} / {}", m.feasible_count, m.evaluable_count)),
                ]);
            }
            println!("{t}");
            match (
                &r.fleet_tyre,
                r.fleet_tyre_total_per_100km,
                r.per_mission_total_per_100km,
            ) {
                (Some(f), Some(ft), Some(pm)) => println!(
                    "one tyre for the whole fleet: {f}, {ft:.2} {cur}/100 km (weighted mean); the best tyre per mission: {pm:.2} {cur}/100 km, saving {:.2} {cur}/100 km ({:.2} %)",
                    ft - pm,
                    (ft - pm) / ft * 100.0
                ),
                (Some(f), Some(ft), None) => {
                    println!("one tyre for the whole fleet: {f}, {ft:.2} {cur}/100 km")
                }
                _ => println!("no tyre of the catalogue is feasible on every mission"),
            }
        }
    }
    Ok(())
}
