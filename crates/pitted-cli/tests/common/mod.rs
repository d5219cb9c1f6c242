//! The one test harness of the CLI tests (each `tests/*.rs` binary has `mod common;`): running
//! the program, the one-line error contract, and the measured data, which lie outside the
//! project and may be absent.
#![allow(dead_code)] // each test binary uses its own part

use assert_cmd::Command;
use std::path::PathBuf;

/// The `pitted` binary of this build, with the data variables of the caller's environment
/// removed (tests pass data locations explicitly).
pub fn pitted() -> Command {
    let mut c = Command::cargo_bin("pitted").unwrap();
    c.env_remove("PITTED_CURET_DIR")
        .env_remove("PITTED_NIST_FILE");
    c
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

/// Checks the one-line error contract on a finished run.
pub fn one_line_error(out: &std::process::Output, needle: &str) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(
        lines.len(),
        1,
        "expected one line on stderr, got {stderr:?}"
    );
    assert!(lines[0].contains(needle), "{:?} lacks {needle:?}", lines[0]);
    assert!(
        out.stdout.is_empty(),
        "no output on failure, got {:?}",
        out.stdout
    );
    lines[0].to_string()
}

/// Whether tests must fail instead of skipping when the measured data are absent
/// (`PITTED_REQUIRE_DATA=1`, which `.ci/run` sets).
fn data_required() -> bool {
    std::env::var("PITTED_REQUIRE_DATA").is_ok_and(|v| v == "1")
}

/// `path` if it exists; else `None` after a note on stderr (the test then skips), or a panic
/// when the data are required.
fn data(path: PathBuf, what: &str, env: &str) -> Option<String> {
    if path.exists() {
        return Some(path.to_string_lossy().into_owned());
    }
    assert!(
        !data_required(),
        "{what} not found at {} (PITTED_REQUIRE_DATA=1; set {env})",
        path.display()
    );
    eprintln!(
        "skipped: {what} not found at {} (set {env})",
        path.display()
    );
    None
}

/// The CUReT folder: `$PITTED_CURET_DIR`, else `../shared/data/curet-brdf` beside the checkout.
pub fn curet_dir() -> Option<String> {
    let dir = std::env::var_os("PITTED_CURET_DIR")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/data/curet-brdf"
            ))
        });
    data(dir.join("abrdf.dat"), "CUReT data", "PITTED_CURET_DIR")
        .map(|_| dir.to_string_lossy().into_owned())
}

/// The NIST PTFE file: `$PITTED_NIST_FILE`, else `../shared/data/nist-ptfe-brdf/PTFE.data.csv`.
pub fn nist_file() -> Option<String> {
    let file = std::env::var_os("PITTED_NIST_FILE")
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/data/nist-ptfe-brdf/PTFE.data.csv"
            ))
        });
    data(file, "NIST PTFE data", "PITTED_NIST_FILE")
}
