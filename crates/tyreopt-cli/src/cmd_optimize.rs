//! `tyreopt optimize`: the cheapest continuous tyre design (pressure, diameter, width, groove)
//! inside the RRC validity region subject to the three constraints, and its saving against the
//! best tyre of the shipped catalogue; `--pareto`: the cost–fuel front.

use crate::args::ScenarioArgs;
use crate::output::{self, usage};
use anyhow::Result;
use clap::{Args, ValueEnum};
use comfy_table::{ContentArrangement, Table, presets::UTF8_FULL_CONDENSED};
use serde::Serialize;
use std::path::PathBuf;
use tyreopt::study::optimize::{self, CatalogueBest, Design, OptimizeSettings, Optimum};
use tyreopt::study::select;

#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum OptFormat {
    Table,
    Json,
}

#[derive(Args, Debug)]
pub struct OptimizeArgs {
    /// Number of starts of the space-filling multi-start design.
    #[arg(long, default_value_t = 16)]
    pub starts: usize,
    /// Seed of the start design.
    #[arg(long, default_value_t = 2013)]
    pub seed: u64,
    /// COBYLA evaluations per start.
    #[arg(long, default_value_t = 150)]
    pub max_evals: usize,
    /// Compute the cost–fuel (CO2) Pareto front (ε-constraint) instead of the single optimum.
    #[arg(long)]
    pub pareto: bool,
    /// Number of Pareto points.
    #[arg(long, default_value_t = 8)]
    pub points: usize,
    /// With --pareto: write pareto.csv, pareto.png and pareto.svg into this folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OptFormat::Table)]
    pub format: OptFormat,
    /// Also write a self-contained HTML report, DIR/report.html.
    #[arg(long, value_name = "DIR")]
    pub html: Option<PathBuf>,
    /// Design the tyre of one position (steer, drive or trailer), the others keeping
    /// --steer-tyre/--drive-tyre/--trailer-tyre, else the base tyre (default: every position
    /// without a tyre flag of its own, as `evaluate --tyre` would place it).
    #[arg(long)]
    pub position: Option<crate::output::Position>,
    /// Mission, truck and model flags (`--tyre FILE`: its first tyre is the base design:
    /// rim, minimum depth, inertia, label RRC).
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

#[derive(Serialize)]
struct OptJson<'a> {
    design: Design,
    total_per_100km: f64,
    feasible: bool,
    active_constraints: &'a [String],
    active_bounds: &'a [String],
    evaluations: usize,
    starts: usize,
    feasible_starts: usize,
    tyre_price: f64,
    currency: &'a str,
    best_catalogue: Option<CatalogueBest>,
    saving_per_100km: Option<f64>,
    report: &'a tyreopt::Report,
    /// The design rounded to an ETRTO size, a 25 kPa pressure step and a 0.5 mm tread step.
    buildable: Option<&'a optimize::Buildable>,
    /// The positions the design runs at (the others keep their tyres).
    positions: Vec<String>,
}

pub fn run(a: &OptimizeArgs) -> Result<()> {
    if a.out.is_some() && !a.pareto {
        return Err(usage("--out is for --pareto (the optimum is printed)"));
    }
    let inp = output::inputs(&a.scenario, false)?;
    let base = inp
        .tyres
        .first()
        .cloned()
        .ok_or_else(|| usage("no tyre given"))?;
    let m = inp
        .missions
        .first()
        .ok_or_else(|| usage("no mission given"))?;
    let pt = &inp.per_position;
    let at = pt.varied(a.position, "the optimised design")?;
    // everywhere (the thesis's one tyre), or at `at` with the other positions fixed
    let place = if at == pt.positions() {
        None
    } else {
        Some(optimize::Placement {
            fixed: inp.fitment(&pt.fixed(&base))?,
            at: at.clone(),
        })
    };
    let base_spec = base.clone();
    let base = inp.tyre(&base).map_err(|e| e.prefixed("tyre"))?;
    let c = inp.compile(m)?;
    let mut st = OptimizeSettings::for_base(&base)?;
    st.starts = a.starts;
    st.seed = a.seed;
    st.max_evals_per_start = a.max_evals;
    let cur = c.mission().economics.currency.clone();
    if a.pareto {
        return pareto(a, &c, &base, &st, &cur, place.as_ref());
    }
    let o = optimize::optimize_at(&c, &base, &st, place.as_ref())?;
    // The best feasible tyre of the shipped catalogue on the same compiled mission, at the
    // same positions.
    let catalogue = select::default_catalogue()?;
    let best_j = match &place {
        None => optimize::best_catalogue(&c, &inp.rrc()?, &catalogue)?,
        Some(_) => {
            let specs: Vec<tyreopt::FitmentSpec> = catalogue
                .iter()
                .map(|t| pt.place(&base_spec, t, &at))
                .collect();
            let reports = tyreopt::study::batch::evaluate_specs(&c, &inp.rrc()?, &specs);
            let mut best: Option<optimize::CatalogueBest> = None;
            for (f, r) in specs.iter().zip(reports) {
                let Ok(r) = r else { continue };
                let better = best.as_ref().is_none_or(|b| {
                    (r.feasible, -r.cost.total_per_100km) > (b.feasible, -b.total_per_100km)
                });
                if better {
                    best = Some(optimize::CatalogueBest {
                        name: f.name(),
                        total_per_100km: r.cost.total_per_100km,
                        feasible: r.feasible,
                    });
                }
            }
            best
        }
    };
    let saving = best_j
        .as_ref()
        .map(|b| b.total_per_100km - o.total_per_100km);
    if let Some(dir) = &a.html {
        let mut page = crate::html::Page::new("tyreopt optimize");
        page.h2("Optimum design");
        let rows: Vec<(Vec<String>, bool)> = optimum_rows(&o, &cur)
            .into_iter()
            .map(|(k, v)| (vec![k, v], false))
            .collect();
        page.table(&["quantity".to_string(), "value".to_string()], &rows);
        if let (Some(b), Some(s)) = (&best_j, saving) {
            page.p_class(
                "rec",
                &format!(
                    "Best catalogue tyre: {} at {} {cur}/100 km; the optimum saves {} {cur}/100 km.",
                    b.name,
                    crate::term::fixed(b.total_per_100km, 2),
                    crate::term::fixed(s, 2)
                ),
            );
        }
        page.h2("Constraint margins of the optimum");
        crate::html::margin_figures(&mut page, &[&o.report]);
        page.h2("Energy breakdown of the optimum");
        crate::html::energy_figure(&mut page, &o.report);
        let p = page.write(dir)?;
        eprintln!("optimize: wrote {}", p.display());
    }
    match a.format {
        OptFormat::Json => {
            let j = OptJson {
                design: o.design,
                total_per_100km: o.total_per_100km,
                feasible: o.feasible,
                active_constraints: &o.active_constraints,
                active_bounds: &o.active_bounds,
                evaluations: o.evaluations,
                starts: o.starts,
                feasible_starts: o.feasible_starts,
                tyre_price: o.tyre.price,
                currency: &cur,
                best_catalogue: best_j,
                saving_per_100km: saving,
                report: &o.report,
                buildable: o.buildable.as_ref(),
                positions: at.iter().map(|p| p.to_string()).collect(),
            };
            println!("{}", serde_json::to_string_pretty(&j)?);
        }
        OptFormat::Table => {
            print!("{}", optimum_table(&o, &cur));
            if place.is_some() {
                let names: Vec<String> = at.iter().map(|p| p.to_string()).collect();
                println!(
                    "the design runs at {}; the other positions keep {}",
                    names.join(" and "),
                    o.report.subject.tyre
                );
            }
            if o.active_constraints.is_empty() && !o.active_bounds.is_empty() {
                println!(
                    "no real constraint binds: the design stops at the RRC model's box ({}), not at a limit of the tyre or truck",
                    o.active_bounds.join(", ")
                );
            }
            match &o.buildable {
                Some(b) => println!(
                    "buildable: {} {} at {:.0} kPa, tread {:.1} mm: {:.2} {cur}/100 km, {}; binding: {}",
                    b.size,
                    b.load_index,
                    b.pressure_kpa,
                    b.tread_depth_mm,
                    b.total_per_100km,
                    if b.feasible { "feasible" } else { "INFEASIBLE" },
                    if b.binding.is_empty() {
                        "none".to_string()
                    } else {
                        b.binding.join(", ")
                    }
                ),
                None => println!(
                    "buildable: no size of the size table fits this truck's axle positions"
                ),
            }
            println!(
                "(designs have no label: their RRC is the surrogate's; catalogue tyres use their label RRC)"
            );
            match (best_j, saving) {
                (Some(b), Some(s)) => println!(
                    "best catalogue tyre: {} at {:.2} {cur}/100 km ({}); saving of the optimum: {:.2} {cur}/100 km",
                    b.name,
                    b.total_per_100km,
                    if b.feasible { "feasible" } else { "INFEASIBLE" },
                    s
                ),
                _ => println!("no catalogue tyre could be evaluated on this mission"),
            }
        }
    }
    Ok(())
}

fn optimum_table(o: &Optimum, cur: &str) -> String {
    let mut t = Table::new();
    t.load_style(UTF8_FULL_CONDENSED)
        .set_content_arrangement(ContentArrangement::Dynamic)
        .set_width(crate::term::width() as u16)
        .set_header(vec!["quantity", "value"]);
    for (k, v) in optimum_rows(o, cur) {
        t.add_row(vec![k, v]);
    }
    format!("{t}\n")
}

fn optimum_rows(o: &Optimum, cur: &str) -> Vec<(String, String)> {
    let d = &o.design;
    let c = &o.report.constraints;
    let rows: Vec<(String, String)> = vec![
        ("pressure [kPa]".into(), format!("{:.1}", d.pressure_kpa)),
        (
            "outer diameter [mm]".into(),
            format!("{:.1}", d.diameter_mm),
        ),
        ("section width [mm]".into(), format!("{:.1}", d.width_mm)),
        (
            "groove (new tread) depth [mm]".into(),
            format!("{:.2}", d.groove_mm),
        ),
        (
            format!("modelled price [{cur}]"),
            format!("{:.0}", o.tyre.price),
        ),
        (
            format!("total cost [{cur}/100 km]"),
            format!("{:.2}", o.total_per_100km),
        ),
        (
            "fuel [L/100 km]".into(),
            format!("{:.3}", o.report.fuel.l_per_100km),
        ),
        (
            "front wear [mm/100 km]".into(),
            format!("{:.5}", o.report.wear.front_mm_per_100km),
        ),
        (
            "startability margin [%]".into(),
            format!("{:.2}", c.startability.margin_pct),
        ),
        (
            "handling margin [deg/g]".into(),
            format!("{:.3}", c.handling.margin_deg_per_g),
        ),
        (
            "ride margin [m/s²]".into(),
            format!("{:.4}", c.ride.margin_m_s2),
        ),
        (
            "feasible".into(),
            (if o.feasible { "yes" } else { "NO" }).into(),
        ),
        ("active constraints".into(), join(&o.active_constraints)),
        ("variables at a bound".into(), join(&o.active_bounds)),
        (
            "evaluations (starts, feasible starts)".into(),
            format!("{} ({}, {})", o.evaluations, o.starts, o.feasible_starts),
        ),
    ];
    rows
}

fn join(v: &[String]) -> String {
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

#[derive(Serialize)]
struct ParetoRow {
    fuel_max_l_per_100km: f64,
    fuel_l_per_100km: f64,
    wet_start_pct: f64,
    ride_m_s2: f64,
    total_per_100km: f64,
    feasible: bool,
    pressure_kpa: f64,
    diameter_mm: f64,
    width_mm: f64,
    groove_mm: f64,
    evaluations: usize,
}

fn pareto(
    a: &OptimizeArgs,
    c: &tyreopt::Compiled,
    base: &tyreopt::Tyre,
    st: &OptimizeSettings,
    cur: &str,
    place: Option<&optimize::Placement>,
) -> Result<()> {
    let front = optimize::pareto_at(c, base, st, a.points, place)?;
    let rows: Vec<ParetoRow> = front
        .iter()
        .map(|p| ParetoRow {
            fuel_max_l_per_100km: p.fuel_max_l_per_100km,
            fuel_l_per_100km: p.optimum.report.fuel.l_per_100km,
            wet_start_pct: p.optimum.report.constraints.startability_wet.max_grade_pct,
            ride_m_s2: p.optimum.report.constraints.ride.aw_rms_m_s2,
            total_per_100km: p.optimum.total_per_100km,
            feasible: p.optimum.feasible,
            pressure_kpa: p.optimum.design.pressure_kpa,
            diameter_mm: p.optimum.design.diameter_mm,
            width_mm: p.optimum.design.width_mm,
            groove_mm: p.optimum.design.groove_mm,
            evaluations: p.optimum.evaluations,
        })
        .collect();
    match a.format {
        OptFormat::Json => println!("{}", serde_json::to_string_pretty(&rows)?),
        OptFormat::Table => {
            let mut t = Table::new();
            t.load_style(UTF8_FULL_CONDENSED)
                .set_content_arrangement(ContentArrangement::Dynamic)
                .set_header(vec![
                    "fuel limit L/100km".to_string(),
                    "fuel L/100km".into(),
                    format!("total {cur}/100km"),
                    "pressure kPa".into(),
                    "diameter mm".into(),
                    "width mm".into(),
                    "groove mm".into(),
                    "feasible".into(),
                ]);
            for r in &rows {
                t.add_row(vec![
                    format!("{:.3}", r.fuel_max_l_per_100km),
                    format!("{:.3}", r.fuel_l_per_100km),
                    format!("{:.2}", r.total_per_100km),
                    format!("{:.1}", r.pressure_kpa),
                    format!("{:.1}", r.diameter_mm),
                    format!("{:.1}", r.width_mm),
                    format!("{:.2}", r.groove_mm),
                    (if r.feasible { "yes" } else { "NO" }).to_string(),
                ]);
            }
            println!("{t}");
            if rows.len() == 1 {
                println!("(fuel does not vary with the design here: the front is one point)");
            }
        }
    }
    let panel = pareto_panel(&rows, cur);
    if let Some(dir) = &a.html {
        let mut page = crate::html::Page::new("tyreopt optimize --pareto");
        page.h2("Cost–fuel Pareto front");
        page.figure(
            &crate::plot::svg("Cost vs fuel", std::slice::from_ref(&panel), 1)?,
            "Each point: the cheapest design for one fuel limit (ε-constraint).",
        );
        let p = page.write(dir)?;
        eprintln!("optimize: wrote {}", p.display());
    }
    if let Some(dir) = &a.out {
        std::fs::create_dir_all(dir).map_err(|e| tyreopt::Error::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        crate::plot::render(dir, "pareto", "tyreopt optimize --pareto", &[panel], 1)?;
        output::write_atomic(&dir.join("pareto.csv"), output::csv_text(&rows)?.as_bytes())?;
        eprintln!(
            "optimize: wrote {} (pareto.csv, pareto.png, pareto.svg)",
            dir.display()
        );
    }
    Ok(())
}

fn pareto_panel(rows: &[ParetoRow], cur: &str) -> crate::plot::Panel {
    crate::plot::Panel {
        title: "Cost vs fuel (Pareto front)".into(),
        x_label: "fuel [L/100 km]".into(),
        y_label: format!("total cost [{cur}/100 km]"),
        lines: vec![crate::plot::Line {
            label: "Pareto front".into(),
            points: rows
                .iter()
                .map(|r| (r.fuel_l_per_100km, r.total_per_100km))
                .collect(),
        }],
        markers: vec![crate::plot::Line {
            label: "optimum per fuel limit".into(),
            points: rows
                .iter()
                .map(|r| (r.fuel_l_per_100km, r.total_per_100km))
                .collect(),
        }],
        legend: true,
        limits: vec![],
        min_y_span: 1.0,
    }
}
