//! The command line (clap) and dispatch. Each subcommand and its arguments live in `cmd_*.rs`;
//! arguments shared by several commands in `args.rs`.

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// tyreopt — what a truck tyre costs to run (fuel + wear) under startability, handling and ride
/// limits.
///
/// After the TyreOpt thesis (Chalmers/Volvo GTT 2013). Start with `tyreopt compare`, or write
/// input templates with `tyreopt init DIR`; `tyreopt COMMAND --help` describes a command's options.
#[derive(Parser, Debug)]
#[command(name = "tyreopt", version)]
pub struct Cli {
    #[command(subcommand)]
    pub cmd: Cmd,
}

#[derive(Subcommand, Debug)]
pub enum Cmd {
    /// Compare tyres on roads (thesis Tables 4, 5): the default tyres on both default roads.
    Compare(crate::cmd_compare::CompareArgs),
    /// Evaluate one scenario (default: the first default tyre on LongHaul, full liquid load).
    Evaluate(crate::cmd_evaluate::EvaluateArgs),
    /// Time `evaluate` on the default LongHaul scenario.
    Bench(crate::cmd_bench::BenchArgs),
    /// The RRC surrogate: fit, predict, generate.
    #[command(subcommand)]
    Rrc(crate::cmd_rrc::RrcCmd),
    /// Tyre wear: calibrate the wear constant.
    #[command(subcommand)]
    Wear(crate::cmd_wear::WearCmd),
    /// Sweep one parameter over a range: six responses as CSV and the thesis's 2×3 figure.
    Sweep(crate::cmd_sweep::SweepArgs),
    /// Rank a tyre catalogue for a mission (feasible first, then by total cost).
    Select(crate::cmd_select::SelectArgs),
    /// Optimise a tyre design under the constraints, or a cost–ride Pareto front.
    Optimize(crate::cmd_optimize::OptimizeArgs),
    /// A catalogue on many missions: the best tyre per mission and one for the fleet.
    Fleet(crate::cmd_fleet::FleetArgs),
    /// Write commented input templates (truck, tyre, mission, road, catalogue) into a folder.
    Init(crate::cmd_init::InitArgs),
    /// Print the JSON Schema of the input files or of the report.
    Schema(crate::cmd_schema::SchemaArgs),
    /// Write a self-contained HTML report: ranking, margins, drive trace, energy, sweeps.
    Report(crate::cmd_report::ReportArgs),
    /// Rerun thesis chapter 4 (Tables 2–6, Figures 13–22) and write a validation report.
    Validate(crate::cmd_validate::ValidateArgs),
    /// List the embedded vehicles (`--vehicle NAME`): axle groups, masses, loads.
    Vehicles(crate::cmd_vehicles::VehiclesArgs),
    /// tyreopt against VECTO's results (`.vsum`), term by term, for a VECTO job.
    VectoCheck(crate::cmd_vecto_check::VectoCheckArgs),
}

/// Per-command wording of the shared scenario options: (command, option, help); an empty help
/// hides the option from that command's help (it is accepted but has no use there).
const OPTION_HELP: &[(&str, &str, &str)] = &[
    (
        "compare",
        "mission",
        "Mission TOML file; repeat for several (default: LongHaul and RegionalDelivery)",
    ),
    (
        "compare",
        "tyre",
        "Tyre TOML file: one tyre or a list, all compared (default: the thesis's three tyres)",
    ),
    (
        "report",
        "mission",
        "Mission TOML file; repeat for several, the first gets the drive trace and sweeps \
         (default: LongHaul and RegionalDelivery)",
    ),
    (
        "report",
        "tyre",
        "Tyre TOML file: one tyre or a list, all compared (default: the thesis's three tyres)",
    ),
    (
        "evaluate",
        "mission",
        "Mission TOML file (default: LongHaul, full liquid load)",
    ),
    (
        "evaluate",
        "tyre",
        "Tyre TOML file or catalogue name; its first tyre is evaluated at every position \
         without --steer-tyre/--drive-tyre/--trailer-tyre (default: the thesis's Tyre 1)",
    ),
    (
        "sweep",
        "tyre",
        "Tyre TOML file; the first tyre is the base, and for tyre parameters every tyre is also \
         marked at its own value (default: the thesis's three tyres)",
    ),
    (
        "select",
        "tyre",
        "Tyre TOML list to rank instead of a catalogue",
    ),
    (
        "optimize",
        "tyre",
        "Tyre TOML file; its first tyre is the base design: rim, minimum depth, inertia, label \
         RRC (default: the thesis's Tyre 1)",
    ),
    (
        "fleet",
        "mission",
        "Mission TOML file; repeat for several (default: LongHaul, RegionalDelivery and \
         UrbanDelivery, each empty, half and fully loaded)",
    ),
    (
        "bench",
        "tyre",
        "Tyre TOML file; its first tyre is timed (default: the thesis's Tyre 1)",
    ),
];

/// The command line with each command's own option wording.
pub fn command() -> clap::Command {
    let mut cmd = Cli::command();
    for &(sub, opt, help) in OPTION_HELP {
        cmd = cmd.mut_subcommand(sub, |s| {
            if s.get_arguments().any(|a| a.get_id() == opt) {
                s.mut_arg(opt, |a| {
                    if help.is_empty() {
                        a.hide(true)
                    } else {
                        a.help(help)
                    }
                })
            } else {
                s
            }
        });
    }
    cmd
}

/// Parse the process arguments.
pub fn parse() -> Result<Cli, clap::Error> {
    let m = command().try_get_matches()?;
    Cli::from_arg_matches(&m)
}

pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.cmd {
        Cmd::Compare(a) => crate::cmd_compare::run(&a),
        Cmd::Evaluate(a) => crate::cmd_evaluate::run(&a),
        Cmd::Bench(a) => crate::cmd_bench::run(&a),
        Cmd::Rrc(c) => crate::cmd_rrc::run(&c),
        Cmd::Wear(c) => crate::cmd_wear::run(&c),
        Cmd::Fleet(a) => crate::cmd_fleet::run(&a),
        Cmd::Sweep(a) => crate::cmd_sweep::run(&a),
        Cmd::Select(a) => crate::cmd_select::run(&a),
        Cmd::Optimize(a) => crate::cmd_optimize::run(&a),
        Cmd::Validate(a) => crate::cmd_validate::run(&a),
        Cmd::Report(a) => crate::cmd_report::run(&a),
        Cmd::Init(a) => crate::cmd_init::run(&a),
        Cmd::Schema(a) => crate::cmd_schema::run(&a),
        Cmd::Vehicles(a) => crate::cmd_vehicles::run(&a),
        Cmd::VectoCheck(a) => crate::cmd_vecto_check::run(&a),
    }
}
