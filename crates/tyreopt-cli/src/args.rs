//! Arguments shared by several commands (each command's own arguments live in its `cmd_*.rs`).

use clap::{Args, ValueEnum};
use std::path::PathBuf;

/// Output format of the commands that print reports.
#[derive(Copy, Clone, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// Inputs shared by the commands that evaluate scenarios.
#[derive(Args, Debug, Clone, Default)]
pub struct ScenarioArgs {
    /// Truck TOML file (default: the embedded 4x2 rigid truck).
    #[arg(long, conflicts_with = "vehicle")]
    pub truck: Option<PathBuf>,
    /// An embedded vehicle by name (`tyreopt vehicles` lists them); without --mission or
    /// --payload-kg it runs fully loaded, as the default missions do the default truck.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Tyre TOML file (one tyre or a list) or the name of a catalogue or default tyre
    /// (default: the thesis's three tyres).
    #[arg(long)]
    pub tyre: Option<PathBuf>,
    /// The drive axle's tyre: a TOML file (its first tyre) or a catalogue name; the --tyre
    /// tyre stays elsewhere: a mixed fitment with per-axle wear, life and cost. `--rear-tyre`
    /// is an alias.
    #[arg(long = "drive-tyre", alias = "rear-tyre")]
    pub rear_tyre: Option<PathBuf>,
    /// The steer axle's tyre: a TOML file or a catalogue name (default: the --tyre tyre).
    #[arg(long)]
    pub steer_tyre: Option<PathBuf>,
    /// The semitrailer's tyre (a vehicle with a semitrailer only): a TOML file or a catalogue
    /// name (default: the drive tyre).
    #[arg(long)]
    pub trailer_tyre: Option<PathBuf>,
    /// Mission TOML file (default: LongHaul).
    #[arg(long)]
    pub mission: Vec<PathBuf>,
    /// Road profile replacing the mission's (`.csv` road or `.vdri` cycle).
    #[arg(long, alias = "vdri")]
    pub road: Option<PathBuf>,
    /// Payload [kg] replacing the mission's.
    #[arg(long, allow_negative_numbers = true)]
    pub payload_kg: Option<f64>,
    /// Load type: liquid or solid.
    #[arg(long)]
    pub load: Option<tyreopt::truck::LoadType>,
    /// Drive the whole road at this constant speed [km/h] (thesis Figure 17).
    #[arg(long, allow_negative_numbers = true)]
    pub constant_speed_kmh: Option<f64>,
    /// Factor on road height (thesis Table 6).
    #[arg(long, allow_negative_numbers = true)]
    pub road_height_scale: Option<f64>,
    /// Road roughness: good, normal, bad, very-bad, or Φ0 in m³.
    #[arg(long)]
    pub roughness: Option<String>,
    /// RRC model for tyres that do not choose one: anchored (default: the label RRC carried to
    /// the operating point by the FEA surrogate), surrogate (FEA alone, the thesis's) or
    /// declared (label with VECTO's load law).
    #[arg(long)]
    pub rrc_model: Option<tyreopt::tyre::RrcChoice>,
    /// Outside the surrogate's validity region: error or clamp.
    #[arg(long)]
    pub rrc_policy: Option<tyreopt::tyre::rrc_surrogate::OutsidePolicy>,
    /// FEA sample CSV for the RRC surrogate (default: the shipped reference set).
    #[arg(long)]
    pub rrc_samples: Option<PathBuf>,
    /// Gear choice: thesis or fuel-optimal.
    #[arg(long)]
    pub shift: Option<tyreopt::truck::ShiftStrategy>,
    /// Simulation distance step [m].
    #[arg(long, allow_negative_numbers = true)]
    pub step_m: Option<f64>,
}
