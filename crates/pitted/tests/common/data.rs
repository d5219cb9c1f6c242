//! The measured data, which lie outside the project (`../shared/data` beside the checkout, or
//! where `$PITTED_CURET_DIR` / `$PITTED_NIST_FILE` say): a test that needs them skips with a
//! note on stderr when they are absent, unless `PITTED_REQUIRE_DATA=1` (which `.ci/run` sets).
//! Included by the core's tests and, by path, by the CLI's.

use pitted::measured::{curet, nist};
use std::path::PathBuf;

/// Whether tests must fail instead of skipping when the measured data are absent.
pub fn data_required() -> bool {
    std::env::var("PITTED_REQUIRE_DATA").is_ok_and(|v| v == "1")
}

/// `path` if it exists; else `None` after a note on stderr (the test then skips), or a panic
/// when the data are required.
pub fn present(path: PathBuf, what: &str, env: &str) -> Option<PathBuf> {
    if path.exists() {
        return Some(path);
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

/// `$env` when set and not empty, else `beside` under the folder that holds the checkout.
fn located(env: &str, beside: &str) -> PathBuf {
    // The crate's folder as `cargo test` gives it when the test runs, not as compiled in: cargo
    // reuses a test binary built in another checkout that shares the target folder (its
    // fingerprint does not hold the absolute path), which would look beside that checkout.
    let manifest = std::env::var_os("CARGO_MANIFEST_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")));
    std::env::var_os(env)
        .filter(|d| !d.is_empty())
        .map(PathBuf::from)
        .unwrap_or_else(|| manifest.join("../../..").join(beside))
}

/// The CUReT folder, or `None` when absent (see the module's note).
pub fn curet_dir() -> Option<PathBuf> {
    let dir = located(curet::DIR_ENV, "shared/data/curet-brdf");
    present(dir.join("abrdf.dat"), "CUReT data", curet::DIR_ENV).map(|_| dir)
}

/// The NIST PTFE file, or `None` when absent (see the module's note).
pub fn nist_file() -> Option<PathBuf> {
    let file = located(nist::FILE_ENV, "shared/data/nist-ptfe-brdf/PTFE.data.csv");
    present(file, "NIST PTFE data", nist::FILE_ENV)
}
