//! Fuzzing of the argument parser (issue 11): clap over arbitrary argument lists must return a
//! parse or an error, never panic. The vocabulary is read from the parser itself (every
//! subcommand and every long and short option), mixed with values that have broken parsers
//! before (negative numbers, infinities, NaN, empty strings, `-`, `--`, huge and tiny numbers,
//! invalid UTF-8) and arbitrary strings.
//!
//! `PITTED_FUZZ_CASES` sets the number of argument lists (default 3000: a second or two in
//! debug). The long run reported in the README: `PITTED_FUZZ_CASES=1000000 cargo test
//! --release -p pitted-cli --bin pitted fuzz_args -- --nocapture`.

use super::Cli;
use clap::{CommandFactory, Parser};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::ffi::OsString;

fn cases() -> u32 {
    std::env::var("PITTED_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3000)
}

/// Subcommand names and every option spelling of the parser.
fn vocabulary() -> (Vec<String>, Vec<String>) {
    let cmd = Cli::command();
    let mut subcommands = Vec::new();
    let mut options = vec!["--help".to_string(), "-h".into(), "--version".into()];
    for sub in cmd.get_subcommands() {
        subcommands.push(sub.get_name().to_string());
        for arg in sub.get_arguments() {
            if let Some(long) = arg.get_long() {
                options.push(format!("--{long}"));
                options.push(format!("--{long}=1"));
            }
            if let Some(short) = arg.get_short() {
                options.push(format!("-{short}"));
            }
        }
    }
    options.sort();
    options.dedup();
    (subcommands, options)
}

const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "30",
    "-30",
    "90",
    "91",
    "180",
    "360",
    "1e308",
    "-1e308",
    "1e-320",
    "inf",
    "-inf",
    "+inf",
    "nan",
    "NaN",
    "-0",
    "0.5",
    "",
    "-",
    "--",
    "=",
    "x",
    "all",
    "pitted",
    "lambert",
    "oren-nayar",
    "exact",
    "png",
    "exr",
    "-i",
    "-1e9999",
    "18446744073709551616",
    "-9223372036854775809",
    "65536",
    "4294967296",
    "/dev/null",
    "/nonexistent/x",
    "θ",
];

fn token(subcommands: Vec<String>, options: Vec<String>) -> impl Strategy<Value = OsString> {
    prop_oneof![
        3 => prop::sample::select(options).prop_map(OsString::from),
        3 => prop::sample::select(VALUES).prop_map(OsString::from),
        1 => prop::sample::select(subcommands).prop_map(OsString::from),
        1 => "\\PC{0,12}".prop_map(OsString::from),
        1 => prop::collection::vec(any::<u8>(), 0..8).prop_map(os_bytes),
    ]
}

/// Bytes as an argument: as they are on Unix (invalid UTF-8 included), lossily elsewhere.
fn os_bytes(b: Vec<u8>) -> OsString {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStringExt;
        OsString::from_vec(b)
    }
    #[cfg(not(unix))]
    {
        OsString::from(String::from_utf8_lossy(&b).into_owned())
    }
}

#[test]
fn the_parser_is_consistent() {
    Cli::command().debug_assert();
}

#[test]
fn arbitrary_argument_lists_never_panic() {
    let (subcommands, options) = vocabulary();
    assert!(subcommands.len() >= 9 && options.len() > 50);
    let argv = (
        prop::sample::select(subcommands.clone()),
        prop::collection::vec(token(subcommands, options), 0..10),
    );
    let n = cases();
    let mut runner = TestRunner::new(Config {
        cases: n,
        failure_persistence: None,
        ..Config::default()
    });
    let parsed = std::sync::atomic::AtomicUsize::new(0);
    let start = std::time::Instant::now();
    runner
        .run(&argv, |(sub, rest)| {
            let mut args = vec![OsString::from("pitted"), OsString::from(sub)];
            args.extend(rest);
            // an error is a fine outcome; rendering its message must not panic either
            match Cli::try_parse_from(&args) {
                Ok(_) => {
                    parsed.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                }
                Err(e) => {
                    let _ = e.to_string();
                }
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let parsed = parsed.into_inner();
    eprintln!(
        "argv: {n} argument lists, {parsed} parsed, no panic, {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert!(n < 1000 || parsed > 0, "no argument list parsed");
}
