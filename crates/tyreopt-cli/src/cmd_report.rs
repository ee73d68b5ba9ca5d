//! `tyreopt report`: one self-contained HTML file — the ranked comparison and recommendation,
//! constraint margins, the drive trace and engine operating points, the energy breakdown, tread
//! life per axle and two sweeps (payload, inflation pressure).

use crate::args::ScenarioArgs;
use crate::html::{self, Page};
use crate::output::{self, usage};
use crate::sections::{check_annual_km, comparison_sections, sweep_sections, trace_sections};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use tyreopt::{Report, Scenario};

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Folder for report.html (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Distance driven per year [km]: savings are also given per year.
    #[arg(long)]
    pub annual_km: Option<f64>,
    /// Values per sweep figure (2–101).
    #[arg(long, default_value_t = 9)]
    pub sweep_points: usize,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

pub fn run(a: &ReportArgs) -> Result<()> {
    check_annual_km(a.annual_km)?;
    if !(2..=101).contains(&a.sweep_points) {
        return Err(usage(format!(
            "--sweep-points {}: allowed 2 to 101",
            a.sweep_points
        )));
    }
    let rs = crate::cmd_compare::reports_for(&a.scenario)?;
    let inp = output::inputs(&a.scenario, true)?;
    let m = inp
        .missions
        .first()
        .ok_or_else(|| usage("no mission given"))?;
    // The recommended tyre of the first mission: the first feasible one in the ranking.
    let first: Vec<&Report> = rs
        .iter()
        .take_while(|r| r.subject.mission == m.name)
        .collect();
    let best_name = first
        .iter()
        .find(|r| r.feasible)
        .or(first.first())
        .map(|r| r.subject.tyre.clone())
        .unwrap_or_default();
    let tyre = inp
        .tyres
        .iter()
        .find(|t| inp.per_position.fitment(t).name() == best_name)
        .or(inp.tyres.first())
        .cloned()
        .ok_or_else(|| usage("no tyre given"))?;
    let mut page = Page::new(&format!("tyreopt report — {}", m.name));
    comparison_sections(&mut page, &rs, a.annual_km);
    let c = inp.compile(m)?;
    let spec = inp.per_position.fitment(&tyre);
    let fit = inp.fitment(&spec)?;
    let r = trace_sections(&mut page, &c, &fit)?;
    page.h2("Energy breakdown");
    html::energy_figure(&mut page, &r);
    let base = Scenario {
        truck: inp.truck.clone(),
        fitment: spec,
        mission: m.clone(),
        options: inp.options.clone(),
    };
    sweep_sections(&mut page, &base, a.sweep_points)?;
    let path = page.write(&a.out)?;
    eprintln!("report: wrote {}", path.display());
    Ok(())
}
