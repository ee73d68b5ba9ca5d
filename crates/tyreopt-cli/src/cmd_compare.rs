//! `tyreopt compare`: tyres × roads, like thesis Tables 4 and 5, ranked by total cost per road.

use crate::args::{Format, ScenarioArgs};
use crate::output;
use anyhow::Result;
use clap::Args;
use rayon::prelude::*;
use tyreopt::{FitmentSpec, Report};

#[derive(Args, Debug)]
pub struct CompareArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Name of the tyre to compare against: prints each tyre's saving per truck per year (per
    /// 100 km when the mission gives no `annual_km`).
    #[arg(long)]
    pub baseline: Option<String>,
    /// Also write a self-contained HTML report, DIR/report.html.
    #[arg(long, value_name = "DIR")]
    pub html: Option<std::path::PathBuf>,
    /// Distance driven per year [km], for savings per year in the HTML report (default: the
    /// mission's economics.annual_km).
    #[arg(long)]
    pub annual_km: Option<f64>,
    /// Put the compared tyres at one position (steer, drive or trailer), the other positions
    /// keeping --steer-tyre/--drive-tyre/--trailer-tyre, else the first compared tyre (default:
    /// every position without a tyre flag of its own, as `evaluate --tyre` would).
    #[arg(long)]
    pub position: Option<output::Position>,
}

/// A tyre that could not be evaluated on a mission, and why.
#[derive(Debug, Clone)]
pub struct NotEvaluable {
    pub mission: String,
    pub tyre: String,
    pub reason: String,
}

/// Evaluate every tyre on every mission: missions compiled once each, tyres in parallel, output
/// order fixed (mission order, then ascending total cost, ties by input order).
/// As `reports` was before: every tyre on every mission, now with the tyres that could not be evaluated listed (with the reason) instead of
/// stopping the comparison. Input errors of the truck or mission still stop it.
///
/// Each compared tyre goes at `position` (None: every position without a tyre flag of its
/// own), the other positions keep their flags' tyres, else the first compared tyre
/// ([`output::PositionTyres::place`]): with no `position`, a row is what `evaluate --tyre
/// TYRE` with the same flags reports.
pub fn reports_and_failures(
    a: &ScenarioArgs,
    position: Option<output::Position>,
) -> Result<(Vec<Report>, Vec<NotEvaluable>)> {
    let inp = output::inputs(a, true)?;
    let pt = &inp.per_position;
    let at = pt.varied(position, "the compared tyres")?;
    let base = inp.tyres[0].clone();
    let specs: Vec<FitmentSpec> = inp.tyres.iter().map(|t| pt.place(&base, t, &at)).collect();
    let mut all = Vec::new();
    let mut failed = Vec::new();
    for m in &inp.missions {
        let c = inp.compile(m)?;
        let rrc = inp.rrc()?;
        let results: Vec<(usize, tyreopt::Result<Report>)> = specs
            .par_iter()
            .enumerate()
            .map(|(i, f)| {
                let r = tyreopt::Fitment::new(f, &rrc).and_then(|f| c.evaluate(&f));
                (i, r)
            })
            .collect();
        let mut rs: Vec<(usize, Report)> = Vec::new();
        for (i, r) in results {
            match r {
                Ok(r) => rs.push((i, r)),
                Err(e) if e.is_input_error() => failed.push(NotEvaluable {
                    mission: m.name.clone(),
                    tyre: inp.tyres[i].name.clone(),
                    reason: e.to_string(),
                }),
                Err(e) => return Err(e.into()),
            }
        }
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
    if all.is_empty()
        && let Some(f) = failed.first()
    {
        return Err(output::usage(format!(
            "no tyre could be evaluated; {}: {}",
            f.tyre, f.reason
        )));
    }
    Ok((all, failed))
}

/// Every tyre on every mission (the ones that could not be evaluated left out).
pub fn reports_for(a: &ScenarioArgs) -> Result<Vec<Report>> {
    Ok(reports_and_failures(a, None)?.0)
}

/// Whether a report is the one of the tyre named `name`: its fitment's name, or the tyre at a
/// position the compared tyres took.
fn is_tyre(r: &Report, name: &str, at: &[String]) -> bool {
    r.subject.tyre == name
        || r.axles
            .iter()
            .any(|x| x.tyre == name && at.contains(&x.position))
}

pub fn run(a: &CompareArgs) -> Result<()> {
    crate::sections::check_annual_km(a.annual_km)?;
    let (rs, failed) = reports_and_failures(&a.scenario, a.position)?;
    // the positions the compared tyres took (for --baseline by tyre name)
    let at: Vec<String> = match a.position {
        Some(p) => vec![p.to_string()],
        None => {
            let inp = output::inputs(&a.scenario, false)?;
            inp.per_position
                .free()
                .iter()
                .map(|p| p.to_string())
                .collect()
        }
    };
    if let Some(dir) = &a.html {
        let mut page = crate::html::Page::new("tyreopt compare");
        crate::sections::comparison_sections(&mut page, &rs, a.annual_km);
        if let Some(r) = rs.first() {
            page.h2("Energy breakdown of the first-ranked tyre");
            crate::html::energy_figure(&mut page, r);
        }
        let p = page.write(dir)?;
        eprintln!("compare: wrote {}", p.display());
    }
    if let Some(b) = &a.baseline
        && !rs.iter().any(|r| is_tyre(r, b, &at))
    {
        return Err(output::usage(format!(
            "--baseline {b:?}: no evaluated tyre of that name"
        )));
    }
    match a.format {
        Format::Json => println!("{}", serde_json::to_string_pretty(&rs)?),
        Format::Csv => print!("{}", output::reports_csv(&rs)?),
        Format::Table => {
            print!("{}", table(&rs, &at));
            if let Some(b) = &a.baseline {
                print!("{}", savings(&rs, b, &at));
            }
            for f in &failed {
                println!("not evaluable on {}: {} — {}", f.mission, f.tyre, f.reason);
            }
        }
    }
    if a.format != Format::Table {
        for f in &failed {
            eprintln!("not evaluable on {}: {} — {}", f.mission, f.tyre, f.reason);
        }
    }
    Ok(())
}

/// Each tyre's saving against `baseline` on each mission: per truck and year when the mission
/// gives `annual_km`, else per 100 km (positive = cheaper than the baseline).
pub fn savings(rs: &[Report], baseline: &str, at: &[String]) -> String {
    let mut out = String::new();
    let mut missions: Vec<&str> = Vec::new();
    for r in rs {
        if !missions.contains(&r.subject.mission.as_str()) {
            missions.push(&r.subject.mission);
        }
    }
    for m in missions {
        let on: Vec<&Report> = rs.iter().filter(|r| r.subject.mission == m).collect();
        let Some(base) = on.iter().copied().find(|r| is_tyre(r, baseline, at)) else {
            continue;
        };
        let cur = &base.cost.currency;
        match base.cost.annual_km {
            Some(km) => out.push_str(&format!(
                "savings against {baseline} on {m}, per truck and year ({km:.0} km):\n"
            )),
            None => out.push_str(&format!(
                "savings against {baseline} on {m}, per 100 km (give the mission's economics.annual_km for per year):\n"
            )),
        }
        for r in on {
            let per100 = base.cost.total_per_100km - r.cost.total_per_100km;
            let fuel100 = base.fuel.l_per_100km - r.fuel.l_per_100km;
            let (money, fuel, unit) = match base.cost.annual_km {
                Some(km) => (per100 * km / 100.0, fuel100 * km / 100.0, "year"),
                None => (per100, fuel100, "100 km"),
            };
            out.push_str(&format!(
                "  {:<28} {:>+12.0} {cur}/{unit}  {:>+9.1} L/{unit}{}\n",
                r.subject.tyre,
                money,
                fuel,
                if r.feasible { "" } else { "  (infeasible)" }
            ));
        }
    }
    out
}

/// The thesis Table-4-like view, one table per road, fitted to the terminal width; each row is
/// named by its tyre at the positions `at` the compared tyres took (its fitment's name when
/// that is ambiguous), and each position's tyre, RRC, life and cost sit under the position.
pub fn table(rs: &[Report], at: &[String]) -> String {
    table_width(rs, at, crate::term::width())
}

/// The name of a compared row: the one tyre at the positions `at`, else the fitment's name.
fn row_name(r: &Report, at: &[String]) -> String {
    let mut names: Vec<&str> = r
        .axles
        .iter()
        .filter(|x| at.contains(&x.position))
        .map(|x| x.tyre.as_str())
        .collect();
    names.dedup();
    match names.as_slice() {
        [one] => one.to_string(),
        _ => r.subject.tyre.clone(),
    }
}

fn h(name: &str, unit: &str) -> (String, String, String) {
    (String::new(), name.to_string(), unit.to_string())
}

/// [`table`] at a given width.
pub fn table_width(rs: &[Report], at: &[String], width: usize) -> String {
    use crate::term::fixed;
    let mut out = String::new();
    let mut i = 0;
    while i < rs.len() {
        let road = rs[i].subject.road.clone();
        let mission = rs[i].subject.mission.clone();
        let cur = rs[i].cost.currency.clone();
        let per = format!("{cur}/100km");
        let positions = crate::term::positions(&rs[i]);
        let mut header = vec![
            h("rank", ""),
            h("tyre", ""),
            h("total", &per),
            h("fuel cost", &per),
            h("wear cost", &per),
            h("fuel", "L/100km"),
        ];
        header.extend(crate::term::position_header(&positions, &cur));
        header.extend([
            h("start", "% grade"),
            h("understeer", "deg/g"),
            h("ride a_w", "m/s²"),
            h("ok", ""),
        ]);
        let mut g = crate::term::Grid::new_grouped(header, 2);
        let mut rank = 1;
        let start = i;
        while i < rs.len() && rs[i].subject.road == road && rs[i].subject.mission == mission {
            let r = &rs[i];
            let mut cells = vec![
                rank.to_string(),
                row_name(r, at),
                fixed(r.cost.total_per_100km, 2),
                fixed(r.cost.fuel_per_100km, 2),
                fixed(r.cost.tyre_per_100km, 2),
                fixed(r.fuel.l_per_100km, 2),
            ];
            cells.extend(crate::term::position_cells(r, &positions));
            cells.extend([
                fixed(r.constraints.startability.max_grade_pct, 1),
                fixed(r.constraints.handling.k_us_deg_per_g, 2),
                fixed(r.constraints.ride.aw_rms_m_s2, 3),
                (if r.feasible { "yes" } else { "NO" }).to_string(),
            ]);
            g.row(cells);
            rank += 1;
            i += 1;
        }
        let r0 = &rs[start];
        let title = format!(
            "{} — road {} ({:.1} km, mean {:.1} km/h), payload {:.0} kg {}, {:.0} kg gross, fuel {} {cur}/L",
            mission,
            road,
            r0.distance_km,
            r0.mean_speed_kmh,
            r0.subject.payload_kg,
            r0.subject.load_type,
            r0.subject.mass_kg,
            fixed(r0.cost.fuel_price_per_l, 2),
        );
        out.push_str(&crate::term::hang("", &title, 0, width));
        out.push_str(&g.render(width));
        out.push('\n');
        for r in &rs[start..i] {
            for w in &r.warnings {
                let label = format!("  warning ({}):", row_name(r, at));
                let n = label.chars().count() + 1;
                out.push_str(&crate::term::hang(&label, w, n, width));
            }
        }
        out.push('\n');
    }
    out
}
