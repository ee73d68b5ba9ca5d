//! `tyreopt validate`: rerun thesis chapter 4 with the defaults; write `report.md` (the thesis's
//! numbers beside ours, one row per trend of docs/MODEL.md §9) and Figures 13–22 as PNG and SVG.

use crate::output;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use tyreopt::study::validate::{self, Panels, ValidationSettings};
use tyreopt::study::{RESPONSE_TITLES, Responses, response_labels};

#[derive(Args, Debug)]
pub struct ValidateArgs {
    /// Output folder (created if missing).
    #[arg(long, default_value = "validation")]
    pub out: PathBuf,
    /// Simulation distance step [m] (default: the missions' own, 10 m).
    #[arg(long)]
    pub step_m: Option<f64>,
    /// Points per sweep.
    #[arg(long, default_value_t = 21)]
    pub points: usize,
    /// Also write a self-contained HTML report (trends and figures), DIR/report.html.
    #[arg(long, value_name = "DIR")]
    pub html: Option<PathBuf>,
    /// The VECTO reference data folder (the repository's data/vecto): the report then includes
    /// `vecto-check` of the shipped VECTO vehicles against their `.vsum`; skipped (and said so)
    /// when the folder is not there.
    #[arg(long, value_name = "DIR", default_value = "data/vecto")]
    pub vecto_data: PathBuf,
}

/// The shipped VECTO vehicles with a `.vsum`: (label, job, vsum, file overlay), relative to the
/// VECTO data folder.
const VECTO_VEHICLES: &[(&str, &str, &str, &str)] = &[
    (
        "generic Class 5 tractor-semitrailer, LongHaul",
        "class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vecto",
        "class5-tractor-4x2_vecto3.x/Class5_Tractor_DECL.vsum",
        "class5-parity.toml",
    ),
    (
        "generic Class 2 rigid + trailer T1, LongHaul (five of six gear maps reconstructed)",
        "class2-parity/Class2_RigidTruck_DECL.vecto",
        "class2-rigid-4x2_vecto3.x/Class2_RigidTruck_DECL.vsum",
        "class2-parity.toml",
    ),
];

/// `vecto-check` of the shipped VECTO vehicles as a markdown section (and HTML tables).
fn vecto_section(dir: &std::path::Path, page: Option<&mut crate::html::Page>) -> Result<String> {
    use std::fmt::Write as _;
    let mut md =
        String::from("\n## VECTO parity (`tyreopt vecto-check`, docs/VECTO-PARITY.md)\n\n");
    if !dir.join(VECTO_VEHICLES[0].1).is_file() {
        let _ = writeln!(
            md,
            "Skipped: no VECTO data at {} (give the repository's data/vecto with --vecto-data).",
            dir.display()
        );
        return Ok(md);
    }
    let mut tables = Vec::new();
    for (label, job, vsum, files) in VECTO_VEHICLES {
        let bytes = tyreopt::formats::load::read_bytes(&dir.join(vsum))?;
        let rows = tyreopt::formats::vsum::parse_vsum(&bytes, vsum)?;
        let run = crate::cmd_evaluate::vecto_run(
            "embedded:longhaul".into(),
            None,
            Some(&dir.join(files)),
            false,
        )?;
        let check = tyreopt::study::vecto::check(&dir.join(job), &rows, "LongHaul.vdri", &run)?;
        let _ = writeln!(md, "### {label}\n");
        let mut header = vec!["term".to_string()];
        for r in &check {
            header.push(format!("{:.0} kg: tyreopt / VECTO (gap)", r.loading_kg));
        }
        let _ = writeln!(md, "| {} |", header.join(" | "));
        let _ = writeln!(md, "|{}", "---|".repeat(header.len()));
        let mut html_rows = Vec::new();
        for (k, t) in check[0].terms.iter().enumerate() {
            let mut cells = vec![t.term.to_string()];
            for r in &check {
                let x = &r.terms[k];
                cells.push(format!(
                    "{:.3} / {:.3} ({:+.1} %)",
                    x.tyreopt,
                    x.vecto,
                    x.rel * 100.0
                ));
            }
            let _ = writeln!(md, "| {} |", cells.join(" | "));
            html_rows.push((cells, false));
        }
        md.push('\n');
        tables.push((label.to_string(), header, html_rows));
    }
    if let Some(page) = page {
        page.h2("VECTO parity");
        for (label, header, rows) in &tables {
            page.h2(label);
            page.table(header, rows);
        }
    }
    Ok(md)
}

pub fn run(a: &ValidateArgs) -> Result<()> {
    let settings = ValidationSettings {
        step_m: a.step_m,
        sweep_points: a.points,
    };
    if let Some(s) = a.step_m {
        tyreopt::error::check_range("--step-m", s, 0.5, 200.0)?;
    }
    let v = validate::run(&settings)?;
    let trends = validate::trends(&v);
    let set = output::OutputSet::begin(&a.out)?;
    let out = set.dir();
    let mut page = crate::html::Page::new("tyreopt validate — thesis chapter 4 rerun");
    if a.html.is_some() {
        page.h2("Trends");
        let rows: Vec<(Vec<String>, bool)> = trends
            .iter()
            .map(|t| {
                (
                    vec![
                        t.name.clone(),
                        t.source.clone(),
                        t.thesis.clone(),
                        t.ours.clone(),
                        (if t.agrees { "yes" } else { "NO" }).into(),
                    ],
                    !t.agrees,
                )
            })
            .collect();
        let header: Vec<String> = ["trend", "source", "thesis", "ours", "agrees"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        page.table(&header, &rows);
        page.h2("Figures");
    }
    for f in &v.figures {
        let x_label = f.param.label();
        let title = format!("Figure {} — {}", f.number, f.title);
        let stem = format!("fig{}", f.number);
        match f.panels {
            Panels::Six => {
                let series: Vec<(String, &[tyreopt::study::sweep::SweepPoint])> = f
                    .series
                    .iter()
                    .map(|s| (s.tyre.clone(), s.points.as_slice()))
                    .collect();
                let panels = crate::plot::six_panels(&x_label, &series, &f.markers, &v.currency);
                crate::plot::render(out, &stem, &title, &panels, 3)?;
                if a.html.is_some() {
                    page.figure(&crate::plot::svg(&title, &panels, 3)?, &title);
                }
            }
            Panels::Fuel | Panels::Wear => {
                let k = if f.panels == Panels::Fuel { 0 } else { 1 };
                let panel = crate::plot::Panel {
                    title: RESPONSE_TITLES[k].into(),
                    x_label,
                    y_label: response_labels(&v.currency)[k].clone(),
                    lines: f
                        .series
                        .iter()
                        .map(|s| crate::plot::Line {
                            label: s.tyre.clone(),
                            points: s
                                .points
                                .iter()
                                .map(|p| (p.value, Responses::of(&p.report).values()[k]))
                                .collect(),
                        })
                        .collect(),
                    markers: vec![],
                    legend: true,
                    limits: vec![],
                    min_y_span: crate::plot::MIN_SPAN[k],
                };
                crate::plot::render(out, &stem, &title, std::slice::from_ref(&panel), 1)?;
                if a.html.is_some() {
                    page.figure(&crate::plot::svg(&title, &[panel], 1)?, &title);
                }
            }
        }
    }
    let mut md = validate::report_markdown(&v, &trends);
    md.push_str(&vecto_section(
        &a.vecto_data,
        if a.html.is_some() {
            Some(&mut page)
        } else {
            None
        },
    )?);
    output::write_atomic(&out.join("report.md"), md.as_bytes())?;
    set.commit()?;
    if let Some(dir) = &a.html {
        let p = page.write(dir)?;
        eprintln!("validate: wrote {}", p.display());
    }
    let agree = trends.iter().filter(|t| t.agrees).count();
    println!(
        "validate: {agree} of {} trends agree with the thesis; report and figures in {}",
        trends.len(),
        a.out.display()
    );
    for t in trends.iter().filter(|t| !t.agrees) {
        println!(
            "  disagrees: {} — thesis: {} — ours: {}",
            t.name, t.thesis, t.ours
        );
    }
    Ok(())
}
