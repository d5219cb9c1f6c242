//! The one test harness of the CLI tests (each `tests/*.rs` binary has `mod common;`): running
//! the program, command lines as words, the one-line error contract checked on tables of error
//! cases ([`check_errors`]), and the measured data, which lie outside the project and may be
//! absent.
#![allow(dead_code)] // each test binary uses its own part

use assert_cmd::Command;

/// The `pitted` binary of this build, with the data variables of the caller's environment
/// removed (tests pass data locations explicitly).
pub fn pitted() -> Command {
    let mut c = Command::cargo_bin("pitted").unwrap();
    c.env_remove("PITTED_CURET_DIR")
        .env_remove("PITTED_NIST_FILE");
    c
}

/// The words of `line`, split at white space (the tables of command lines below).
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// `base` followed by `extra`, for a table's shared start plus a row's own arguments.
pub fn with<'a>(base: &[&'a str], extra: &[&'a str]) -> Vec<&'a str> {
    [base, extra].concat()
}

/// Runs `args`, expects success and returns stdout as text.
pub fn stdout<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> String {
    output_of(pitted().args(args))
}

/// Runs a prepared command (extra arguments, environment), expects success and returns stdout
/// as text.
pub fn output_of(cmd: &mut Command) -> String {
    let out = cmd.assert().success().get_output().clone();
    String::from_utf8(out.stdout).unwrap()
}

/// Runs `args` with `--json` appended, expects success and parses stdout.
pub fn json<S: AsRef<std::ffi::OsStr>>(args: &[S]) -> serde_json::Value {
    let out = pitted()
        .args(args)
        .arg("--json")
        .assert()
        .success()
        .get_output()
        .clone();
    serde_json::from_slice(&out.stdout).unwrap()
}

/// `v[key]` as a number (panics, naming the key, where it is missing or not a number).
pub fn num(v: &serde_json::Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is not a number in {v}"))
}

/// The names of the entries in `dir`, sorted (to see that no temporary file stayed behind).
pub fn names(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The library's exact BRDF of one pit shape (angles in degrees, φi = 0): what the commands
/// must reproduce. MATH.md's table of values is tested once, against the library, in the core.
pub fn library(aperture: f64, albedo: f64, ti: f64, to: f64, dphi: f64) -> pitted::BrdfValue {
    use pitted::{ApertureDistribution, Brdf, Direction, Exact, Surface};
    let surface = Surface::new(
        albedo,
        1.0,
        ApertureDistribution::Single(aperture.to_radians()),
    )
    .unwrap();
    let i = Direction::from_degrees(ti, 0.0).unwrap();
    let e = Direction::from_degrees(to, dphi).unwrap();
    Exact::new(surface).eval(&i, &e)
}

/// One row of an error table: the command line (words split at white space, then `{name}` in a
/// word replaced by the value of `name` in the table's variables, so that a path with spaces
/// stays one argument), the exit status, and a fragment of the one line on stderr.
pub type ErrorCase<'a> = (&'a str, i32, &'a str);

/// Runs every row of `cases` with the variables `vars` substituted and checks the one-line
/// error contract on each (see [`one_line_error`]); reports every failing row at once.
pub fn check_errors(vars: &[(&str, &str)], cases: &[ErrorCase]) {
    let failures: Vec<String> = cases
        .iter()
        .filter_map(|&(line, code, needle)| {
            let args: Vec<String> = words(line)
                .into_iter()
                .map(|w| {
                    let w = vars.iter().fold(w.to_string(), |w, (name, value)| {
                        w.replace(&format!("{{{name}}}"), value)
                    });
                    assert!(!w.contains('{'), "{line:?}: no variable for {w}");
                    w
                })
                .collect();
            let out = pitted().args(&args).output().unwrap();
            let got = out.status.code();
            match contract(&out, needle) {
                Err(e) => Some(format!("{line:?}: {e} (exit {got:?})")),
                Ok(l) if got != Some(code) => {
                    Some(format!("{line:?}: exit {got:?}, want {code} ({l})"))
                }
                Ok(_) => None,
            }
        })
        .collect();
    assert!(
        failures.is_empty(),
        "{} of {} error cases failed:\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n")
    );
}

/// Runs `args`, expects exit status `code`, exactly one non-empty line on stderr containing
/// `needle`, no panic and nothing on stdout; returns that line.
pub fn fails_with_code<S: AsRef<std::ffi::OsStr>>(args: &[S], code: i32, needle: &str) -> String {
    let out = pitted().args(args).assert().code(code).get_output().clone();
    one_line_error(&out, needle)
}

/// As [`fails_with_code`] for any non-zero status.
pub fn fails_with<S: AsRef<std::ffi::OsStr>>(args: &[S], needle: &str) -> String {
    let out = pitted().args(args).assert().failure().get_output().clone();
    one_line_error(&out, needle)
}

/// As [`fails_with_code`] for a prepared command (extra arguments, environment, stdin).
pub fn command_fails_with(cmd: &mut Command, code: i32, needle: &str) -> String {
    let out = cmd.assert().code(code).get_output().clone();
    one_line_error(&out, needle)
}

/// Checks the one-line error contract on a finished run: no panic, exactly one non-empty line
/// on stderr containing `needle`, nothing on stdout; returns that line.
pub fn one_line_error(out: &std::process::Output, needle: &str) -> String {
    contract(out, needle).unwrap_or_else(|e| panic!("{e}"))
}

/// The one stderr line of a failed run, or what breaks the one-line error contract.
fn contract(out: &std::process::Output, needle: &str) -> Result<String, String> {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    if stderr.contains("panicked") {
        Err(format!("a panic: {stderr:?}"))
    } else if lines.len() != 1 {
        Err(format!("expected one line on stderr, got {stderr:?}"))
    } else if !lines[0].contains(needle) {
        Err(format!("{:?} lacks {needle:?}", lines[0]))
    } else if !out.stdout.is_empty() {
        Err(format!(
            "no output on failure, got {:?}",
            String::from_utf8_lossy(&out.stdout)
        ))
    } else {
        Ok(lines[0].to_string())
    }
}

/// The measured data, shared with the core's tests: where they are, and skipping without them.
#[path = "../../../pitted/tests/common/data.rs"]
mod data;

/// The CUReT folder, or `None` after a note (see [`data`]).
pub fn curet_dir() -> Option<String> {
    data::curet_dir().map(|d| d.to_string_lossy().into_owned())
}

/// The NIST PTFE file, or `None` after a note (see [`data`]).
pub fn nist_file() -> Option<String> {
    data::nist_file().map(|f| f.to_string_lossy().into_owned())
}
