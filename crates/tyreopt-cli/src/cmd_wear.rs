//! `tyreopt wear calibrate`: set the wear constant so a reference tyre reaches a given life.

use crate::args::ScenarioArgs;
use crate::output;
use anyhow::Result;
use clap::{Args, Subcommand};
use tyreopt::FitmentSpec;
use tyreopt::model::Axle;

#[derive(Subcommand, Debug)]
pub enum WearCmd {
    /// Calibrate the wear constant K so the (first) tyre reaches `--target-life-km` on the mission.
    Calibrate(CalibrateArgs),
}

#[derive(Args, Debug)]
pub struct CalibrateArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Target life to the minimum tread depth [km].
    #[arg(long)]
    pub target_life_km: f64,
    /// Which axle's life is the target: front or rear.
    #[arg(long, default_value = "front")]
    pub axle: String,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(cmd: &WearCmd) -> Result<()> {
    match cmd {
        WearCmd::Calibrate(a) => {
            let inp = output::inputs(&a.scenario, false)?;
            let axle = match a.axle.as_str() {
                "front" => Axle::Front,
                "rear" => Axle::Rear,
                s => {
                    return Err(output::usage(format!(
                        "--axle must be front or rear, got {s:?}"
                    )));
                }
            };
            let tyre = inp.tyres[0].clone();
            let c = inp.compile(&inp.missions[0])?;
            let fit = inp.fitment(&FitmentSpec::same(tyre.clone()))?;
            let (_, cal) = c.calibrate_wear(&fit, axle, a.target_life_km)?;
            if a.json {
                println!("{}", serde_json::to_string_pretty(&cal)?);
            } else {
                println!(
                    "{} on {} ({:?} axle): life {:.0} km with K = {} nm/J; K = {} nm/J gives {:.0} km (target {:.0} km)",
                    tyre.name,
                    c.cycle().name,
                    cal.axle,
                    cal.life_before_km,
                    cal.k_before_nm_per_j,
                    cal.k_nm_per_j,
                    cal.life_km,
                    cal.target_life_km
                );
                println!(
                    "set it per tyre with `[wear] wear_constant_k_nm_per_j = {}` in the tyre file",
                    cal.k_nm_per_j
                );
            }
            Ok(())
        }
    }
}
