//! `pitted`: the command-line program of the pitted-surface reflectance library.
//!
//! Every command takes angles in degrees, prints results on stdout, and on bad input exits with a
//! non-zero status and one line on stderr.

mod commands;
mod images;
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
    /// Write the HTML report: every figure of the paper, validation, measured data.
    Report(commands::report::Args),
    /// Evaluate the BRDF (sr⁻¹) for one pair of directions or a CSV batch.
    Brdf(commands::brdf::Args),
    /// Directional albedo integrated from the exact BRDF, beside the closed form.
    Albedo(commands::albedo::Args),
    /// Fit the pitted surface, Oren–Nayar and Lambert to measured BRDFs (CUReT, NIST, CSV).
    Fit(commands::fit::Args),
    /// Serve the interactive explorer (web page, embedded) on 127.0.0.1.
    Serve(commands::serve::Args),
    /// Render the image of one pit (a texton, paper fig. 13) as PNG or OpenEXR.
    Texton(commands::texton::Args),
    /// Render a surface of many pits (RSA, hexagonal or Poisson-disk layout) as PNG or OpenEXR.
    Texture(commands::texture::Args),
    /// Area-weighted radiance histogram of a texton or texture region (paper fig. 14), as CSV.
    Histogram(commands::histogram::Args),
    /// Panels of the paper's figs. 13 (textons) and 14 (their histograms).
    Textons(commands::textons::Args),
    /// Tabulate the BRDF for other tools: MERL .binary (BRDF Explorer, renderers) or a CSV grid.
    Export(commands::export::Args),
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Report(args) => commands::report::run(args),
        Command::Brdf(args) => commands::brdf::run(args),
        Command::Albedo(args) => commands::albedo::run(args),
        Command::Fit(args) => commands::fit::run(args),
        Command::Serve(args) => commands::serve::run(args),
        Command::Texton(args) => commands::texton::run(args),
        Command::Texture(args) => commands::texture::run(args),
        Command::Histogram(args) => commands::histogram::run(args),
        Command::Textons(args) => commands::textons::run(args),
        Command::Export(args) => commands::export::run(args),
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
