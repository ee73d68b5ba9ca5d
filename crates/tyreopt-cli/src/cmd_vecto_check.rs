//! `tyreopt vecto-check JOB.vecto RESULTS.vsum`: tyreopt against VECTO's own results, term by
//! term, at every payload the `.vsum` has for the cycle (`tyreopt::study::vecto::check`).

use std::path::PathBuf;

use anyhow::Result;
use clap::Args;

#[derive(Args, Debug)]
pub struct VectoCheckArgs {
    /// The VECTO declaration job (`.vecto`).
    #[arg(value_name = "JOB.vecto")]
    pub job: PathBuf,
    /// VECTO's summary results for that job (`.vsum`).
    #[arg(value_name = "RESULTS.vsum")]
    pub vsum: PathBuf,
    /// Which cycle's rows: LongHaul or RegionalDelivery (its embedded VECTO cycle is driven).
    #[arg(long, default_value = "LongHaul")]
    pub cycle: String,
    /// A TOML `[files]` table of file names the VECTO files write → paths, for maps a job
    /// names but does not ship (e.g. data/vecto/class5-parity.toml).
    #[arg(long, value_name = "FILE.toml")]
    pub vecto_files: Option<PathBuf>,
    /// Constant driveline efficiencies instead of the loss maps.
    #[arg(long)]
    pub vecto_efficiencies: bool,
    /// Driver grid step [m] (default: the mission's).
    #[arg(long)]
    pub step_m: Option<f64>,
    /// Output format: table or json.
    #[arg(long, value_enum, default_value = "table")]
    pub format: crate::args::Format,
}

pub fn run(a: &VectoCheckArgs) -> Result<()> {
    let (file, road) = match a.cycle.to_ascii_lowercase().as_str() {
        "longhaul" => ("LongHaul.vdri", "embedded:longhaul"),
        "regionaldelivery" => ("RegionalDelivery.vdri", "embedded:regional"),
        other => {
            return Err(crate::output::usage(format!(
                "--cycle: must be LongHaul or RegionalDelivery, got {other:?}"
            )));
        }
    };
    let bytes = tyreopt::formats::load::read_bytes(&a.vsum)?;
    let rows = tyreopt::formats::vsum::parse_vsum(&bytes, &a.vsum.display().to_string())?;
    let run = crate::cmd_evaluate::vecto_run(
        road.into(),
        a.step_m,
        a.vecto_files.as_deref(),
        a.vecto_efficiencies,
    )?;
    let check = tyreopt::study::vecto::check(&a.job, &rows, file, &run)?;
    match a.format {
        crate::args::Format::Json => println!("{}", serde_json::to_string_pretty(&check)?),
        _ => print!("{}", table(&check)),
    }
    Ok(())
}

fn table(rows: &[tyreopt::study::vecto::CheckRow]) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    for r in rows {
        let _ = writeln!(
            s,
            "vsum row {} — payload {:.0} kg (VECTO fuel correction FC-Final/FC-Map = {:.4})",
            r.job, r.loading_kg, r.vecto_fc_correction
        );
        if !r.loss_maps_missing.is_empty() {
            let _ = writeln!(
                s,
                "  constant efficiencies: missing {}",
                r.loss_maps_missing.join(", ")
            );
        }
        if let Some(ti) = r.traction_interruption {
            let _ = writeln!(
                s,
                "  tyreopt: {} gear shifts; clutch open {:.1} s at {} of them (traction interruption), which cost {:.1} s",
                r.gear_shifts, ti.clutch_open_s, ti.shifts, ti.delay_s
            );
        }
        let _ = writeln!(
            s,
            "  {:<30} {:>12} {:>12} {:>8}",
            "term", "tyreopt", "VECTO", "gap"
        );
        for t in &r.terms {
            let _ = writeln!(
                s,
                "  {:<30} {:>12.3} {:>12.3} {:>7.1}%",
                t.term,
                t.tyreopt,
                t.vecto,
                t.rel * 100.0
            );
        }
    }
    s
}
