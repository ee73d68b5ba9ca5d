//! `tyreopt compare`: tyres × roads, like thesis Tables 4 and 5, ranked by total cost per road.

use crate::args::{Format, ScenarioArgs};
use crate::output;
use anyhow::Result;
use clap::Args;
use comfy_table::{Cell, CellAlignment, ContentArrangement, Table, presets::UTF8_FULL_CONDENSED};
use rayon::prelude::*;
use tyreopt::{FitmentSpec, Report};

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

/// Evaluate every tyre on every mission: missions compiled once each, tyres in parallel, output
/// order fixed (mission order, then ascending total cost, ties by input order).
pub fn reports(a: &CompareArgs) -> Result<Vec<Report>> {
    let inp = output::inputs(&a.scenario, true)?;
    let mut all = Vec::new();
    for m in &inp.missions {
        let c = inp.compile(m)?;
        let rrc = inp.rrc()?;
        let mut rs: Vec<(usize, Report)> = inp
            .tyres
            .par_iter()
            .enumerate()
            .map(|(i, t)| {
                let f = tyreopt::Fitment::new(&FitmentSpec::same(t.clone()), &rrc)?;
                c.evaluate(&f).map(|r| (i, r))
            })
            .collect::<tyreopt::Result<Vec<_>>>()?;
        rs.sort_by(|x, y| {
            y.1.feasible
                .cmp(&x.1.feasible)
                .then(
                    x.1.cost
                        .total_per_100km
                        .total_cmp(&y.1.cost.total_per_100km),
                )
                .then(x.0.cmp(&y.0))
        });
        all.extend(rs.into_iter().map(|(_, r)| r));
    }
    Ok(all)
}

pub fn run(a: &CompareArgs) -> Result<()> {
    let rs = reports(a)?;
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&rs)?),
        Format::Csv => print!("{}", output::reports_csv(&rs)?),
        Format::Table => print!("{}", table(&rs)),
    }
    Ok(())
}

fn num(x: f64, d: usize) -> Cell {
    Cell::new(format!("{x:.d$}")).set_alignment(CellAlignment::Right)
}

/// The thesis Table-4-like view, one table per road.
pub fn table(rs: &[Report]) -> String {
    let mut out = String::new();
    let mut i = 0;
    while i < rs.len() {
        let road = rs[i].subject.road.clone();
        let mission = rs[i].subject.mission.clone();
        let cur = rs[i].cost.currency.clone();
        let mut t = Table::new();
        t.load_style(UTF8_FULL_CONDENSED)
            .set_content_arrangement(ContentArrangement::Dynamic)
            .set_header(vec![
                "rank".to_string(),
                "tyre".into(),
                "fuel L/100km".into(),
                format!("fuel price {cur}/L"),
                "RRC front/rear kg/t".into(),
                "front wear mm/100km".into(),
                "rear wear mm/100km".into(),
                "tread mm".into(),
                format!("tyre price {cur}"),
                format!("fuel cost {cur}/100km"),
                format!("wear cost {cur}/100km"),
                format!("total {cur}/100km"),
                "front life km".into(),
                "rear life km".into(),
                "start %".into(),
                "understeer deg/g".into(),
                "ride m/s²".into(),
                "ok".into(),
            ]);
        let mut rank = 1;
        let start = i;
        while i < rs.len() && rs[i].subject.road == road && rs[i].subject.mission == mission {
            let r = &rs[i];
            t.add_row(vec![
                Cell::new(rank),
                Cell::new(&r.subject.tyre),
                num(r.fuel.l_per_100km, 2),
                num(r.cost.fuel_price_per_l, 2),
                Cell::new(format!(
                    "{:.2}/{:.2}",
                    r.rrc.front_mean * 1000.0,
                    r.rrc.rear_mean * 1000.0
                ))
                .set_alignment(CellAlignment::Right),
                num(r.wear.front_mm_per_100km, 4),
                num(r.wear.rear_mm_per_100km, 4),
                num(r.subject.tread_depth_mm, 1),
                num(r.subject.tyre_price, 0),
                num(r.cost.fuel_per_100km, 2),
                num(r.cost.tyre_per_100km, 2),
                num(r.cost.total_per_100km, 2),
                num(r.wear.front_life_km, 0),
                num(r.wear.rear_life_km, 0),
                num(r.constraints.startability.max_grade_pct, 1),
                num(r.constraints.handling.k_us_deg_per_g, 2),
                num(r.constraints.ride.aw_rms_m_s2, 3),
                Cell::new(if r.feasible { "yes" } else { "NO" }),
            ]);
            rank += 1;
            i += 1;
        }
        let r0 = &rs[start];
        out.push_str(&format!(
            "{} — road {} ({:.1} km, mean {:.1} km/h), payload {:.0} kg {}, {:.0} kg gross\n",
            mission,
            road,
            r0.distance_km,
            r0.mean_speed_kmh,
            r0.subject.payload_kg,
            r0.subject.load_type,
            r0.subject.mass_kg
        ));
        out.push_str(&format!("{t}\n"));
        for r in &rs[start..i] {
            for w in &r.warnings {
                out.push_str(&format!("  warning ({}): {w}\n", r.subject.tyre));
            }
        }
        out.push('\n');
    }
    out
}
