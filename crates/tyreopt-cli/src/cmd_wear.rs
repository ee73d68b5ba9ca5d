//! `tyreopt wear calibrate`: set the wear constant so a reference tyre reaches a given life.

use crate::args::ScenarioArgs;
use crate::output;
use anyhow::Result;
use clap::{Args, Subcommand};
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
    /// Lateral-acceleration allowance [m/s² r.m.s.] for roads without curvature: the steer
    /// tyre's wear, and so the calibrated constant, rests on it. Required: state what your
    /// target life was measured on (0 = straight roads only).
    #[arg(long, allow_negative_numbers = true)]
    pub lateral_accel_rms_m_s2: f64,
    /// Print JSON.
    #[arg(long)]
    pub json: bool,
}

pub fn run(cmd: &WearCmd) -> Result<()> {
    match cmd {
        WearCmd::Calibrate(a) => {
            let mut inp = output::inputs(&a.scenario, false)?;
            if !(a.lateral_accel_rms_m_s2.is_finite()
                && (0.0..=3.0).contains(&a.lateral_accel_rms_m_s2))
            {
                return Err(output::usage(format!(
                    "--lateral-accel-rms-m-s2 must be between 0 and 3 m/s², got {}",
                    a.lateral_accel_rms_m_s2
                )));
            }
            for m in &mut inp.missions {
                m.lateral_accel_rms_m_s2 = a.lateral_accel_rms_m_s2;
            }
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
            let fit = inp.fitment(&inp.per_position.fitment(&tyre))?;
            let (_, cal) = c.calibrate_wear(&fit, axle, a.target_life_km)?;
            if a.json {
                #[derive(serde::Serialize)]
                struct J<'a> {
                    #[serde(flatten)]
                    cal: &'a tyreopt::model::WearCalibration,
                    lateral_accel_rms_m_s2: f64,
                }
                let j = J {
                    cal: &cal,
                    lateral_accel_rms_m_s2: a.lateral_accel_rms_m_s2,
                };
                println!("{}", serde_json::to_string_pretty(&j)?);
            } else {
                println!(
                    "calibrated with a lateral-acceleration allowance of {} m/s² r.m.s. on roads without curvature: the constant is only valid with that allowance",
                    a.lateral_accel_rms_m_s2
                );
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
