//! Fuzzing of the measured-data readers (issue 11): the generic fitting CSV, the NIST file and
//! the two CUReT files, over arbitrary bytes and over "CSV-like" soups of the tokens they care
//! about (digits, signs, exponents, separators, quotes, line ends, the byte-order mark, header
//! names, invalid UTF-8). A reader must return, never panic; what it returns must be sound:
//! measurements with finite non-negative BRDFs, finite non-negative weights and directions in
//! the upper hemisphere, or an error of one line that names the source.
//!
//! `PITTED_FUZZ_CASES` sets the number of inputs per reader (default 5000: well under a second in
//! debug). The long run reported in the README: `PITTED_FUZZ_CASES=1000000 cargo test --release
//! -p pitted --test fuzz_readers`.

mod common;
use common::fuzz::{cases, Inputs};
use pitted::measured::{curet, generic, nist, Measurement};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// The readers' own column names, beside the common CSV tokens.
const OWN_TOKENS: &[&[u8]] = &[
    b"brdf", b"weight", b"lambda", b"thetai", b"phi", b"phii", b"thetar", b"phir", b"f_r11",
];

fn sound(m: &Measurement) -> bool {
    let hemisphere = |t: f64| (0.0..=std::f64::consts::FRAC_PI_2 + 1e-12).contains(&t);
    m.brdf.is_finite()
        && m.brdf >= 0.0
        && m.weight.is_finite()
        && m.weight >= 0.0
        && hemisphere(m.incident.theta())
        && hemisphere(m.exitant.theta())
}

fn one_line_naming(e: &pitted::Error, name: &str) -> bool {
    let text = e.to_string();
    !text.contains('\n') && text.starts_with(name)
}

/// Runs `check` (which returns whether the input was accepted) over the inputs; reports how
/// many were accepted, and requires some to be, so that the fuzzing reaches past the first
/// error paths.
fn run(what: &str, valid: &'static [u8], check: impl Fn(&[u8]) -> Result<bool, TestCaseError>) {
    let accepted = std::sync::atomic::AtomicUsize::new(0);
    let n = cases(5000);
    let mut runner = TestRunner::new(Config {
        cases: n,
        failure_persistence: None,
        ..Config::default()
    });
    let start = std::time::Instant::now();
    runner
        .run(
            &Inputs {
                truncate: true,
                ..Inputs::new(OWN_TOKENS, valid, 80, 300)
            }
            .strategy(),
            |bytes| {
                if check(&bytes)? {
                    accepted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                }
                Ok(())
            },
        )
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    let accepted = accepted.into_inner();
    eprintln!(
        "{what}: {n} inputs, {accepted} accepted, no panic, {:.1} s",
        start.elapsed().as_secs_f64()
    );
    assert!(n < 1000 || accepted > 0, "{what}: no input was accepted");
}

#[test]
fn generic_csv_never_panics_and_returns_sound_data() {
    run(
        "generic",
        b"theta_i,phi_i,theta_o,phi_o,brdf,weight\n10,0,20,180,0.25,1\n# c\n30,45,60,0,0.1,\"2\"\n",
        |bytes| match generic::from_reader("fuzz.csv", bytes) {
            Ok(data) => {
                prop_assert!(!data.is_empty());
                prop_assert!(data.iter().all(sound), "{data:?}");
                Ok(true)
            }
            Err(e) => {
                prop_assert!(one_line_naming(&e, "fuzz.csv"), "{e}");
                Ok(false)
            }
        },
    );
}

#[test]
fn nist_file_never_panics_and_returns_sound_data() {
    run(
        "nist",
        b"lambda,thetai,phi,thetar,phir,f_r11,m12\n0.5,-30,0,30,180,0.3,0\n0.6,-30,0,30,180,0.5,0\n",
        |bytes| {
            match nist::from_reader("fuzz.csv", bytes) {
                Ok(file) => {
                    for selection in [nist::Wavelength::Average, nist::Wavelength::Single(0.5)] {
                        if let Ok(data) = file.measurements(selection) {
                            prop_assert!(data.iter().all(sound), "{data:?}");
                        }
                    }
                    Ok(true)
                }
                Err(e) => {
                    prop_assert!(one_line_naming(&e, "fuzz.csv"), "{e}");
                    Ok(false)
                }
            }
        },
    );
}

const TABLE: &[u8] = b"1 0.5 0.0 0.3 0.0\r\n2 0.2 3.14 1.0 -1.0\n";
const ABRDF: &[u8] = b"3 0.1 -0.2\n7 0.25 0.5\n";

fn check_curet(abrdf: &[u8], table: &[u8]) -> Result<bool, TestCaseError> {
    match curet::from_readers("abrdf.dat", abrdf, "table.txt", table) {
        Ok(db) => {
            for n in db.sample_numbers() {
                let data = db
                    .sample(n)
                    .map_err(|e| TestCaseError::fail(e.to_string()))?;
                // negative values are missing measurements, skipped
                prop_assert!(data.iter().all(sound), "{data:?}");
            }
            Ok(true)
        }
        Err(e) => {
            prop_assert!(
                one_line_naming(&e, "abrdf.dat") || one_line_naming(&e, "table.txt"),
                "{e}"
            );
            Ok(false)
        }
    }
}

#[test]
fn curet_files_never_panic_and_return_sound_data() {
    run("curet abrdf.dat", ABRDF, |bytes| check_curet(bytes, TABLE));
    run("curet table.txt", TABLE, |bytes| check_curet(ABRDF, bytes));
}
