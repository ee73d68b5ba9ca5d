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
}

pub fn run(a: &EvaluateArgs) -> Result<()> {
    let inp = output::inputs(&a.scenario, false)?;
    let tyre = inp.tyres[0].clone();
    let m = &inp.missions[0];
    let rear = match &a.scenario.rear_tyre {
        Some(p) => tyreopt::scenario::read_tyres(p)?.remove(0),
        None => tyre.clone(),
    };
    let fit = inp.fitment(&FitmentSpec { front: tyre, rear })?;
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
        let mut kv = Vec::new();
        output::flatten(&serde_json::to_value(&r)?, "", &mut kv);
        let w = kv.iter().map(|(k, _)| k.len()).max().unwrap_or(10);
        for (k, v) in kv {
            println!("{k:<w$}  {v}");
        }
    }
    Ok(())
}
