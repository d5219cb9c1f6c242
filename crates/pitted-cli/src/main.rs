//! `pitted`: the command-line program of the pitted-surface reflectance library.
//!
//! Every command takes angles in degrees, prints results on stdout, and on bad input exits with a
//! non-zero status and one line on stderr.

mod commands;
mod output;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Reflectance of thoroughly pitted surfaces (Koenderink, van Doorn, Dana & Nayar, IJCV 1999).
#[derive(Parser)]
#[command(name = "pitted", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate the BRDF (sr⁻¹) for one pair of directions or a CSV batch.
    Brdf(commands::brdf::Args),
    /// Directional albedo integrated from the exact BRDF, beside the closed form.
    Albedo(commands::albedo::Args),
    /// Serve the interactive explorer (web page, embedded) on 127.0.0.1.
    Serve(commands::serve::Args),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Brdf(args) => commands::brdf::run(args),
        Command::Albedo(args) => commands::albedo::run(args),
        Command::Serve(args) => commands::serve::run(args),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                return ExitCode::SUCCESS;
            }
            // One line on stderr: clap's first line carries the message.
            let text = e.to_string();
            let line = text
                .lines()
                .find(|l| !l.trim().is_empty())
                .unwrap_or("invalid arguments");
            eprintln!("{}", line.trim());
            return ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            // The whole cause chain on one line.
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}
