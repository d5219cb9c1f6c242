//! Fuzzing of `pitted brdf --input` (the batch CSV, issue 11) through the binary: arbitrary
//! bytes, token soups and mutated valid files as the input. The program must end with 0, 1 or
//! 2 (never a panic's 101 or an abort), with at most one line on stderr, and write its output
//! completely or not at all.
//!
//! Each input is one process, so the default is small (`PITTED_FUZZ_CASES`, default 40: a few
//! seconds in debug); the batch parser lives in the binary (commands/brdf.rs) and has no entry
//! point of its own to fuzz in-process.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::process::Command;

fn cases() -> u32 {
    std::env::var("PITTED_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40)
}

const TOKENS: &[&[u8]] = &[
    b"0",
    b"1",
    b"10",
    b"30",
    b"45",
    b"89",
    b"90",
    b"91",
    b"180",
    b"-",
    b".",
    b"e",
    b"-30",
    b"0.5",
    b"1e308",
    b"nan",
    b"inf",
    b"-inf",
    b",",
    b",",
    b",",
    b" ",
    b"\n",
    b"\n",
    b"\r\n",
    b"\"",
    b"\"\"",
    b"#",
    b"\xEF\xBB\xBF",
    b"\xFF",
    b"\xCE\xB8",
    b"theta_i",
    b"phi_i",
    b"theta_o",
    b"phi_o",
    b"aperture",
    b"albedo",
    b"coverage",
    b"note",
    b"x",
];

const VALID: &[u8] =
    b"theta_i,phi_i,theta_o,phi_o,albedo,note\n30,0,20,0,0.8,a\n45,10,60,190,0.5,\"b, c\"\n";

fn input() -> impl Strategy<Value = Vec<u8>> {
    let soup = prop::collection::vec(prop::sample::select(TOKENS), 0..60).prop_map(|t| t.concat());
    let spliced = prop::collection::vec(
        (any::<prop::sample::Index>(), prop::sample::select(TOKENS)),
        0..4,
    )
    .prop_map(|edits| {
        let mut v = VALID.to_vec();
        for (at, token) in edits {
            let k = at.index(v.len() + 1);
            v.splice(k..k, token.iter().copied());
        }
        v
    });
    prop_oneof![prop::collection::vec(any::<u8>(), 0..200), soup, spliced]
}

#[test]
fn batch_input_never_panics() {
    let dir = tempfile::tempdir().unwrap();
    let (input_path, output_path) = (dir.path().join("in.csv"), dir.path().join("out.csv"));
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
    let succeeded = std::sync::atomic::AtomicUsize::new(0);
    runner
        .run(&input(), |bytes| {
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
        })
        .unwrap_or_else(|e| panic!("{e}"));
    eprintln!(
        "batch: {} inputs, {} succeeded, no panic",
        cases(),
        succeeded.into_inner()
    );
}
