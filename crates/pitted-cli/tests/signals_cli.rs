//! Interrupted runs leave no temporary file (issue 11). The batch reads its rows from a FIFO that
//! the test holds open, so the program is stopped, deterministically, in the middle of writing
//! its output; then it gets SIGINT, SIGTERM, SIGHUP or SIGKILL.

mod common;
use common::{names, words};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Waits until `ready` holds (polling), at most 20 s.
fn wait_for(what: &str, mut ready: impl FnMut() -> bool) {
    let start = Instant::now();
    while !ready() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "timed out waiting for {what}"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// Whether process `pid` holds open a file in `dir` that has no name (an `O_TMPFILE`).
fn holds_anonymous_file_in(pid: u32, dir: &Path) -> bool {
    let Ok(fds) = std::fs::read_dir(format!("/proc/{pid}/fd")) else {
        return false;
    };
    let dir = std::fs::canonicalize(dir).unwrap();
    fds.filter_map(|e| std::fs::read_link(e.ok()?.path()).ok())
        .any(|t| t.starts_with(&dir) && t.to_string_lossy().contains("(deleted)"))
}

struct Run {
    child: Child,
    _writer: std::fs::File,
    dir: tempfile::TempDir,
}

/// Starts `pitted brdf --input FIFO --output out.csv` with a header and one row written, the
/// FIFO kept open; returns once the output's temporary file exists.
fn start(named_temps: bool) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("in.fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let out: PathBuf = dir.path().join("out.csv");
    let mut cmd = Command::new(assert_cmd::cargo::cargo_bin("pitted"));
    cmd.args(["brdf", "--input"])
        .arg(&fifo)
        .arg("--output")
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    if named_temps {
        cmd.env("PITTED_NO_O_TMPFILE", "1");
    }
    let child = cmd.spawn().unwrap();
    // blocks until the program opens the FIFO
    let mut writer = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
    writer
        .write_all(b"theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n")
        .unwrap();
    let pid = child.id();
    if named_temps {
        wait_for("a named temporary file", || {
            names(dir.path()).iter().any(|n| n.contains(".pitted-"))
        });
    } else {
        wait_for("an anonymous temporary file", || {
            holds_anonymous_file_in(pid, dir.path())
        });
    }
    Run {
        child,
        _writer: writer,
        dir,
    }
}

fn signal(pid: u32, name: &str) {
    assert!(Command::new("kill")
        .arg(format!("-{name}"))
        .arg(pid.to_string())
        .status()
        .unwrap()
        .success());
}

fn interrupt(named_temps: bool, name: &str, code: i32) {
    let mut run = start(named_temps);
    signal(run.child.id(), name);
    let status = run.child.wait().unwrap();
    assert_eq!(status.code(), Some(code), "{name}: {status:?}");
    assert_eq!(names(run.dir.path()), ["in.fifo"], "{name} left files");
}

#[test]
fn sigint_sigterm_sighup_exit_130_143_129_leaving_nothing() {
    interrupt(false, "INT", 130);
    interrupt(false, "TERM", 143);
    interrupt(false, "HUP", 129);
}

#[test]
fn named_temporaries_are_removed_on_signals_too() {
    interrupt(true, "INT", 130);
    interrupt(true, "TERM", 143);
    interrupt(true, "HUP", 129);
}

#[test]
fn sigkill_leaves_nothing_with_anonymous_temporaries() {
    let mut run = start(false);
    signal(run.child.id(), "KILL");
    let status = run.child.wait().unwrap();
    assert_eq!(status.code(), None);
    assert_eq!(names(run.dir.path()), ["in.fifo"]);
}

#[test]
fn finishing_the_input_commits_the_output() {
    let mut run = start(false);
    run._writer.write_all(b"40,0,10,180\n").unwrap();
    drop(std::mem::replace(
        &mut run._writer,
        std::fs::File::open("/dev/null").unwrap(),
    ));
    let status = run.child.wait().unwrap();
    assert!(status.success());
    let out = std::fs::read_to_string(run.dir.path().join("out.csv")).unwrap();
    assert_eq!(out.lines().count(), 3, "{out}");
    assert_eq!(names(run.dir.path()), ["in.fifo", "out.csv"]);
}

#[test]
fn interrupted_exr_texture_leaves_nothing() {
    for (name, code) in [("INT", Some(130)), ("KILL", None)] {
        let dir = tempfile::tempdir().unwrap();
        let mut child = Command::new(assert_cmd::cargo::cargo_bin("pitted"))
            .args(words("texture --size 2048x2048 -o"))
            .arg(dir.path().join("t.exr"))
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let pid = child.id();
        wait_for("the texture's temporary file", || {
            holds_anonymous_file_in(pid, dir.path())
        });
        signal(pid, name);
        assert_eq!(child.wait().unwrap().code(), code, "{name}");
        assert!(names(dir.path()).is_empty(), "{name} left files");
    }
}
