//! `tyreopt sweep`: one parameter over a range, six responses (thesis Figures 15–22), as CSV
//! and as the thesis's 2×3 figure.

use crate::args::ScenarioArgs;
use crate::output::{self, usage};
use anyhow::Result;
use clap::Args;
use std::io::IsTerminal;
use std::path::PathBuf;
use tyreopt::Scenario;
use tyreopt::study::sweep::{self, SweepParam};

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// Parameter: payload [kg], speed [km/h], pressure [kPa], diameter [mm], width [mm],
    /// groove [mm], wheelbase [m], height [-], or a scenario path like truck.cd_a_m2,
    /// mission.air_density_kg_m3, tyre.price (values in the input files' units).
    #[arg(long)]
    pub param: String,
    /// First value (default: the thesis's range for named parameters).
    #[arg(long)]
    pub from: Option<f64>,
    /// Last value (default: the thesis's range for named parameters).
    #[arg(long)]
    pub to: Option<f64>,
    /// Number of values, ends included.
    #[arg(long, default_value_t = 21)]
    pub steps: usize,
    /// Write sweep.csv, sweep.png and sweep.svg into this folder (created if missing);
    /// without it the CSV goes to stdout.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// A tyre parameter at one position only (steer, drive or trailer), the others keeping
    /// their tyres (default: every position).
    #[arg(long)]
    pub position: Option<output::Position>,
    #[command(flatten)]
    pub scenario: ScenarioArgs,
}

pub fn run(a: &SweepArgs) -> Result<()> {
    let param = SweepParam::parse(&a.param)?;
    let inp = output::inputs(&a.scenario, false)?;
    let tyres = inp.tyres;
    let base_tyre = tyres
        .first()
        .cloned()
        .ok_or_else(|| usage("no tyre given"))?;
    // the positions a tyre parameter acts on
    let at = match a.position {
        Some(p) if !param.is_tyre_property() => {
            return Err(usage(format!(
                "--position {p}: only a tyre parameter (pressure, diameter, width, groove, \
                 tyre.*) acts at a position; --param {} is not one",
                a.param
            )));
        }
        Some(p) => {
            inp.per_position.check_position(p)?;
            vec![p]
        }
        None => inp.per_position.positions(),
    };
    let base = Scenario {
        truck: inp.truck,
        fitment: inp.per_position.fitment(&base_tyre),
        mission: inp
            .missions
            .into_iter()
            .next()
            .ok_or_else(|| usage("no mission given"))?,
        options: inp.options,
    };
    let (from, to) = match (a.from, a.to, param.thesis_range()) {
        (Some(f), Some(t), _) => (f, t),
        (f, t, Some((lo, hi))) => {
            let hi = if param == SweepParam::Payload {
                base.truck.payload_capacity()
            } else {
                hi
            };
            (f.unwrap_or(lo), t.unwrap_or(hi))
        }
        _ => {
            return Err(usage(format!(
                "--param {}: give --from and --to (no default range for scenario paths)",
                a.param
            )));
        }
    };
    let values = sweep::linspace(from, to, a.steps)?;
    // Bad paths fail here, before anything is printed.
    for v in [values[0], values[values.len() - 1]] {
        param.apply_at(&mut base.clone(), v, &at)?;
    }
    eprintln!(
        "sweep: {} ({}) in {}, {} values from {} to {}; base: {} on {} ({} kg, {} load)",
        param,
        param.key(),
        param.unit(),
        values.len(),
        from,
        to,
        base.fitment.name(),
        base.mission.name,
        base.mission.payload_kg,
        base.mission.load_type
    );
    // A progress bar when stderr is a terminal and the sweep is long.
    let long = values.len() >= 50 || (!param.is_tyre_property() && values.len() >= 10);
    let bar = if long && std::io::stderr().is_terminal() {
        let b = indicatif::ProgressBar::new(values.len() as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} values {elapsed}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let points = sweep::run_with_progress_at(&base, &param, &values, &at, &tick)?;
    if let Some(b) = &bar {
        b.finish_and_clear();
    }
    let csv = sweep::csv(&param, &points);
    match &a.out {
        None => print!("{csv}"),
        Some(target) => {
            let set = output::OutputSet::begin(target)?;
            let dir = set.dir();
            let markers = if param.is_tyre_property() {
                sweep::markers_at(&base, &param, &tyres, &at)?
            } else {
                Vec::new()
            };
            let series = vec![(base.fitment.name(), points.as_slice())];
            let panels = crate::plot::six_panels(
                &param.label(),
                &series,
                &markers,
                &base.mission.economics.currency,
            );
            let title = format!(
                "{} sweep — {} on {}",
                param.label(),
                base.fitment.name(),
                base.mission.name
            );
            crate::plot::render(dir, "sweep", &title, &panels, 3)?;
            output::write_atomic(&dir.join("sweep.csv"), csv.as_bytes())?;
            set.commit()?;
            eprintln!(
                "sweep: wrote {} (sweep.csv, sweep.png, sweep.svg)",
                target.display()
            );
        }
    }
    Ok(())
}
