//! Fuzzing of `pitted brdf --input` (the batch CSV, issue 11) through the binary: arbitrary
//! bytes, token soups and mutated valid files as the input. The program must end with 0, 1 or
//! 2 (never a panic's 101 or an abort), with at most one line on stderr, and write its output
//! completely or not at all.
//!
//! Each input is one process, so the default is small (`PITTED_FUZZ_CASES`, default 40: a few
//! seconds in debug); the batch parser lives in the binary (commands/brdf.rs) and has no entry
//! point of its own to fuzz in-process.

#[path = "../../pitted/tests/common/fuzz.rs"]
mod fuzz;
use fuzz::{cases, Inputs};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::process::Command;

/// The batch's own columns, beside the common CSV tokens.
const OWN_TOKENS: &[&[u8]] = &[b"aperture", b"albedo", b"coverage"];

const VALID: &[u8] =
    b"theta_i,phi_i,theta_o,phi_o,albedo,note\n30,0,20,0,0.8,a\n45,10,60,190,0.5,\"b, c\"\n";

#[test]
fn batch_input_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let (input_path, output_path) = (dir.path().join("in.csv"), dir.path().join("out.csv"));
    let mut runner = TestRunner::new(Config {
        cases: cases(40),
        failure_persistence: None,
        ..Config::default()
    });
    let succeeded = std::sync::atomic::AtomicUsize::new(0);
    runner
        .run(
            &Inputs::new(OWN_TOKENS, VALID, 60, 200).strategy(),
            |bytes| {
                std::fs::write(&input_path, &bytes).unwrap();
                let _ = std::fs::remove_file(&output_path);
                let out = Command::new(assert_cmd::cargo::cargo_bin("pitted"))
                    .arg("brdf")
                    .arg("--input")
                    .arg(&input_path)
                    .arg("--output")
                    .arg(&output_path)
                    .output()
                    .unwrap();
                let stderr = String::from_utf8_lossy(&out.stderr);
                let code = out.status.code();
                prop_assert!(matches!(code, Some(0..=2)), "exit {code:?}: {stderr}");
                prop_assert!(!stderr.contains("panicked"), "{stderr}");
                prop_assert!(
                    stderr.lines().filter(|l| !l.trim().is_empty()).count() <= 1,
                    "{stderr}"
                );
                if code == Some(0) {
                    prop_assert!(output_path.exists());
                    succeeded.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                } else {
                    prop_assert!(!output_path.exists(), "a failed batch left its output");
                }
                Ok(())
            },
        )
        .unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "batch: {} inputs, {} succeeded, no panic",
        cases(40),
        succeeded.into_inner()
    );
}
