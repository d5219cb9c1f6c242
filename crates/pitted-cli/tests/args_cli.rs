//! Arguments, messages, closed pipes, bounded work and the batch CSV reader under hostile input
//! (issue 11).

mod common;
use common::{check_errors, fails_with_code as fails, output_of, pitted, words};
use std::io::Read;
use std::path::Path;
use std::process::Stdio;

#[test]
fn negative_numbers_reach_the_range_checks() {
    // `unexpected argument` would mean clap took the value for a flag
    check_errors(
        &[],
        &[
            (
                "brdf --theta-i 30 --theta-o 20 --phi-o -inf",
                1,
                "phi_o must be a finite number, got -inf",
            ),
            (
                "brdf --theta-i 30 --theta-o 20 --phi-i -nan",
                1,
                "phi_i must be a finite number",
            ),
            (
                "brdf --theta-i 30 --theta-o 20 --albedo -1",
                1,
                "albedo must be",
            ),
            (
                "brdf --theta-i 30 --theta-o 20 --coverage -.5",
                1,
                "coverage must be",
            ),
            (
                "brdf --theta-i 30 --theta-o 20 --aperture -1e3",
                1,
                "aperture must be",
            ),
            ("texton --albedo -1 --stats", 1, "albedo must be"),
            ("histogram --range -1:-2 --size 8", 1, "range"),
        ],
    );
    // a negative azimuth is a valid direction
    pitted()
        .args(words("brdf --theta-i 30 --theta-o 20 --phi-o -170.5"))
        .assert()
        .success();
    // a range reaching below zero is allowed
    pitted()
        .args(words("histogram --range -1:2 --size 8"))
        .assert()
        .success();
}

#[test]
fn usage_errors_exit_2() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n").unwrap();
    let out = dir.path().join("o.csv");
    // `brdf --theta-o 20` and `brdf --bogus` are in brdf_cli's table
    check_errors(
        &[
            ("in", input.to_str().unwrap()),
            ("out", out.to_str().unwrap()),
        ],
        &[
            ("brdf --theta-i 20", 2, "--theta-o"),
            ("brdf --theta-i x --theta-o 1", 2, "x"),
            // flags that would do nothing in the mode given
            ("brdf --input {in} --json", 2, "--json"),
            ("brdf --input {in} --theta-i 3", 2, "--theta-i"),
            ("brdf --theta-i 3 --theta-o 4 --output {out}", 2, "--input"),
        ],
    );
    assert!(!out.exists());
}

#[test]
fn numbers_in_messages_have_at_most_ten_significant_digits() {
    let line = fails(
        &common::words("brdf --aperture-range 60:30 --theta-i 3 --theta-o 4"),
        1,
        "60° > 30°",
    );
    assert!(!line.contains("9999"), "{line}");
    let line = fails(
        &common::words("brdf --aperture 95 --theta-i 3 --theta-o 4"),
        1,
        "95°",
    );
    assert!(!line.contains("0000"), "{line}");
}

/// Starts `pitted ARGS` with stdout a pipe whose reading end is already closed.
fn into_closed_pipe(args: &[&str]) -> std::process::Output {
    let mut child = std::process::Command::new(assert_cmd::cargo::cargo_bin("pitted"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let mut stderr = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut stderr)
        .unwrap();
    let status = child.wait().unwrap();
    std::process::Output {
        status,
        stdout: Vec::new(),
        stderr: stderr.into_bytes(),
    }
}

#[test]
fn closed_stdout_ends_quietly_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let mut batch = String::from("theta_i,phi_i,theta_o,phi_o\n");
    for k in 0..20_000 {
        batch.push_str(&format!("{},0,{},180\n", k % 90, (k * 7) % 90));
    }
    std::fs::write(&input, batch).unwrap();
    let input = input.to_str().unwrap();
    let runs: Vec<Vec<&str>> = vec![
        vec!["--help"],
        vec!["brdf", "--help"],
        vec!["fit", "--help"],
        vec!["report", "--help"],
        vec!["serve", "--help"],
        vec!["texture", "--help"],
        vec!["--version"],
        vec!["brdf", "--theta-i", "30", "--theta-o", "20"],
        vec!["brdf", "--input", input],
        vec!["albedo"],
        vec!["histogram", "--size", "16"],
        vec!["texton", "--size", "16", "--stats"],
    ];
    for args in runs {
        let out = into_closed_pipe(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stderr.is_empty(), "{args:?}: {stderr}");
        // killed by SIGPIPE, as other Unix tools are, or finished before writing
        use std::os::unix::process::ExitStatusExt;
        assert!(
            out.status.signal() == Some(13) || out.status.success(),
            "{args:?}: {:?}",
            out.status
        );
    }
}

#[test]
fn work_is_bounded() {
    check_errors(
        &[],
        &[
            // tolerance floor
            (
                "albedo --tolerance 1e-16",
                1,
                "tolerance must be in [1e-12, 1)",
            ),
            (
                "albedo --tolerance -1",
                1,
                "tolerance must be in [1e-12, 1)",
            ),
            ("histogram --bins 1048577 --size 8", 1, "bins"),
        ],
    );
    // the largest bin count costs O(samples + bins), not O(bins²) (once ≈ 10¹² operations)
    let text = output_of(pitted().args(words("histogram --size 8 --bins 1048576 -o -")));
    assert_eq!(text.lines().count(), 1_048_577);
    // fractions sum to the share in range (all of it with the automatic range)
    let total: f64 = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse::<f64>().unwrap())
        .sum();
    assert!((total - 1.0).abs() < 1e-9, "{total}");
}

fn batch(input: &Path, output: &Path) -> std::process::Output {
    pitted()
        .args(["brdf", "--input"])
        .arg(input)
        .arg("--output")
        .arg(output)
        .output()
        .unwrap()
}

#[test]
fn batch_accepts_a_byte_order_mark() {
    let dir = tempfile::tempdir().unwrap();
    for body in [
        "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n",
        "theta_i,phi_i,theta_o,phi_o,name\n30,0,20,0,\"a, b\"\n",
    ] {
        let plain = dir.path().join("plain.csv");
        let bom = dir.path().join("bom.csv");
        std::fs::write(&plain, body).unwrap();
        std::fs::write(&bom, format!("\u{feff}{body}")).unwrap();
        let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
        assert!(batch(&plain, &a).status.success());
        let out = batch(&bom, &b);
        assert!(out.status.success(), "{out:?}");
        assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    }
}

#[test]
fn batch_unterminated_quote_is_an_error_with_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,name\n30,0,20,0,ok\n30,0,20,0,\"open\n40,0,10,0,x\n",
    )
    .unwrap();
    let out = batch(&input, &output);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("line 3") && err.contains("unterminated quote"),
        "{err}"
    );
    assert!(!output.exists());
    // to stdout too: nothing is printed
    fails(&["brdf", "--input", input.to_str().unwrap()], 1, "line 3");
    // a quoted newline that is closed is data, passed through
    std::fs::write(
        &input,
        "theta_i,phi_i,theta_o,phi_o,name\n30,0,20,0,\"two\nlines\"\n40,0,10,0,x\n",
    )
    .unwrap();
    let out = batch(&input, &output);
    assert!(out.status.success(), "{out:?}");
    let text = std::fs::read_to_string(&output).unwrap();
    assert!(text.contains("\"two\nlines\""), "{text}");
    let mut reader = csv::Reader::from_path(&output).unwrap();
    assert_eq!(reader.records().count(), 2);
}

#[test]
fn batch_lines_longer_than_one_mib_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    let output = dir.path().join("out.csv");
    let long = "9".repeat(2 << 20);
    for body in [
        format!("theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n30,0,20,{long}\n"),
        format!("theta_i,phi_i,theta_o,phi_o,name\n30,0,20,0,\"q\"\n30,0,20,0,{long}\n"),
        format!("theta_i,phi_i,theta_o,phi_o{long}\n30,0,20,0\n"),
    ] {
        std::fs::write(&input, &body).unwrap();
        let out = batch(&input, &output);
        assert_eq!(out.status.code(), Some(1));
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(err.contains("longer than 1048576 bytes"), "{err}");
        assert!(err.contains("line 3") || err.contains("line 1"), "{err}");
        assert!(!output.exists());
    }
    // just under the bound is fine (the field then fails as a number, on its line)
    let near = "9".repeat((1 << 20) - 20);
    std::fs::write(
        &input,
        format!("theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n30,0,20,0.{near}\n"),
    )
    .unwrap();
    let out = batch(&input, &output);
    assert!(out.status.success(), "{out:?}");
}
