//! `pitted`: the command-line program of the pitted-surface reflectance library.
//!
//! Every command takes angles in degrees, prints results on stdout, and on bad input exits with a
//! non-zero status and one line on stderr.

mod commands;
#[cfg(test)]
mod fuzz_args;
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
    /// Panels of the paper's figs. 13 (a grid of textons) and 14 (their histograms); the old name
    /// `textons` still works.
    #[command(name = "texton-grid", alias = "textons")]
    TextonGrid(commands::texton_grid::Args),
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
        Command::TextonGrid(args) => commands::texton_grid::run(args),
        Command::Export(args) => commands::export::run(args),
    }
}

fn main() -> ExitCode {
    // A closed stdout ends the program quietly, as it ends other Unix tools: restore the default
    // action of SIGPIPE, which Rust's runtime ignores (then `print!` would panic on EPIPE).
    // SAFETY: called before any other thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    if let Err(e) = output::install_signal_cleanup() {
        eprintln!("error: {e:#}");
        return ExitCode::from(1);
    }
    let cli = match Cli::try_parse_from(join_negative_values(std::env::args_os())) {
        Ok(cli) => cli,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                use std::io::Write;
                let _ = write!(std::io::stdout().lock(), "{e}");
                return ExitCode::SUCCESS;
            }
            // One line on stderr: clap's first paragraph, joined (a missing argument is named
            // on the line after "the following required arguments were not provided:").
            let text = e.to_string();
            let words: Vec<&str> = text
                .lines()
                .skip_while(|l| l.trim().is_empty())
                .take_while(|l| !l.trim().is_empty())
                .flat_map(str::split_whitespace)
                .collect();
            if words.is_empty() {
                eprintln!("error: invalid arguments");
            } else {
                eprintln!("{}", words.join(" "));
            }
            return ExitCode::from(2);
        }
    };
    if matches!(cli.command, Command::Serve(_)) {
        // The server writes to sockets: a client that hangs up is its business, not a signal.
        // SAFETY: no other thread is using the signal disposition.
        unsafe {
            libc::signal(libc::SIGPIPE, libc::SIG_IGN);
        }
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.chain().any(is_broken_pipe) => ExitCode::from(141),
        Err(e) if e.chain().any(|c| c.is::<commands::common::UsageError>()) => {
            eprintln!("error: {}", format!("{e:#}").replace('\n', " "));
            ExitCode::from(2)
        }
        Err(e) => {
            // The whole cause chain on one line.
            let msg = format!("{e:#}").replace('\n', " ");
            eprintln!("error: {msg}");
            ExitCode::from(1)
        }
    }
}

/// A write into a closed pipe or FIFO (quiet end, as with SIGPIPE).
fn is_broken_pipe(e: &(dyn std::error::Error + 'static)) -> bool {
    e.downcast_ref::<std::io::Error>()
        .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
}

/// Joins `--flag -VALUE` into `--flag=-VALUE` when VALUE is numeric (`-1`, `-.5`, `-inf`, `-nan`,
/// `-30:1`), so that negative numbers reach the range checks instead of being read as short flags
/// (clap only recognises digits after the minus sign).
fn join_negative_values(args: impl Iterator<Item = std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let mut out: Vec<std::ffi::OsString> = Vec::new();
    for arg in args {
        let joined = match (out.last().and_then(|p| p.to_str()), arg.to_str()) {
            (Some(flag), Some(value))
                if flag.starts_with("--") && flag.len() > 2 && !flag.contains('=') =>
            {
                looks_negative(value).then(|| format!("{flag}={value}"))
            }
            _ => None,
        };
        match joined {
            Some(j) => *out.last_mut().expect("a flag precedes") = j.into(),
            None => out.push(arg),
        }
    }
    out
}

fn looks_negative(value: &str) -> bool {
    let Some(rest) = value.strip_prefix('-') else {
        return false;
    };
    rest.starts_with(|c: char| c.is_ascii_digit() || c == '.') || value.parse::<f64>().is_ok()
}
