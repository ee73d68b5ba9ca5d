//! `tyreopt`: which tyre should this truck run? See `tyreopt --help`.
// The doc comments of this binary are clap's help text, where `[kg]` is a unit, not a rustdoc
// link (escaping it as `\[kg\]` would print the backslashes in `--help`).
#![allow(rustdoc::broken_intra_doc_links)]

// `print!`/`println!` for the whole CLI (they shadow std's in every module below): write to
// stdout and flush, and never panic. A closed pipe (EPIPE, `tyreopt … | head`) ends the run
// quietly with exit 0; any other write error (a full disk) ends it with exit 1 and a message
// naming stdout. Files are written by `output::write_atomic`, never through these.
macro_rules! print {
    ($($arg:tt)*) => {
        $crate::output::stdout_write(format_args!($($arg)*))
    };
}
macro_rules! println {
    () => {
        $crate::output::stdout_write(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::output::stdout_write(format_args!("{}\n", format_args!($($arg)*)))
    };
}

mod args;
mod cli;
mod cmd_bench;
mod cmd_compare;
mod cmd_evaluate;
mod cmd_fleet;
mod cmd_init;
mod cmd_optimize;
mod cmd_report;
mod cmd_rrc;
mod cmd_schema;
mod cmd_select;
mod cmd_sweep;
mod cmd_validate;
mod cmd_vecto_check;
mod cmd_vehicles;
mod cmd_wear;
mod html;
mod output;
mod plot;
mod sections;
mod specdoc;
mod term;

use std::process::ExitCode;

fn main() -> ExitCode {
    let args = match cli::parse() {
        Ok(a) => a,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            // One line, like every other input error: clap's first line without its prefix.
            let text = e.render().to_string();
            let line: Vec<&str> = text
                .lines()
                .map(str::trim)
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .filter(|l| !l.is_empty())
                .collect();
            eprintln!(
                "tyreopt: error: {}",
                tyreopt::limits::one_line(line.join(" ").trim_start_matches("error: "))
            );
            return ExitCode::from(2);
        }
    };
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // One line: the library's errors already name the file/field and what is allowed.
            let input = e
                .downcast_ref::<tyreopt::Error>()
                .map(|t| t.is_input_error())
                .unwrap_or_else(|| e.downcast_ref::<output::UsageError>().is_some());
            let msg = tyreopt::limits::one_line(&format!("{e:#}"));
            eprintln!("tyreopt: error: {msg}");
            if input {
                ExitCode::from(2)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
