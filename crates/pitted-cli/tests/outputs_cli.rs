//! Output files under hostile conditions (issue 11): devices, FIFOs, symlinks, read-only files,
//! stdout, directories, missing folders, and commands with several outputs that must change all
//! of their files or none.

mod common;
use common::{check_errors, names, pitted, words};
use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt};
use std::path::Path;

const BATCH: &str = "theta_i,phi_i,theta_o,phi_o\n30,0,20,0\n40,0,10,180\n";

/// `pitted brdf --input INPUT --output OUT`, ready to run.
fn batch_into(input: &Path, out: impl AsRef<std::ffi::OsStr>) -> assert_cmd::Command {
    let mut cmd = pitted();
    cmd.args(["brdf", "--input"])
        .arg(input)
        .arg("--output")
        .arg(out);
    cmd
}

/// The batch output as printed on stdout (the reference every destination must receive).
fn batch_on_stdout(input: &Path) -> Vec<u8> {
    pitted()
        .args(["brdf", "--input"])
        .arg(input)
        .assert()
        .success()
        .get_output()
        .stdout
        .clone()
}

fn setup() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.csv");
    std::fs::write(&input, BATCH).unwrap();
    (dir, input)
}

#[test]
fn dev_null_is_streamed_into_never_replaced() {
    let (dir, input) = setup();
    let before = std::fs::metadata("/dev/null").unwrap();
    assert!(before.file_type().is_char_device());
    batch_into(&input, "/dev/null").assert().success();
    pitted()
        .args(words("histogram --size 16 -o /dev/null"))
        .assert()
        .success();
    pitted()
        .args(words("textons --size 8 --spp 1"))
        .args(["-o", dir.path().join("t.png").to_str().unwrap()])
        .args(["--histograms-csv", "/dev/null"])
        .assert()
        .success();
    let after = std::fs::metadata("/dev/null").unwrap();
    assert!(after.file_type().is_char_device(), "/dev/null was replaced");
    assert_eq!(before.ino(), after.ino());
    assert_eq!(before.rdev(), after.rdev());
}

#[test]
fn dash_is_stdout() {
    let (dir, input) = setup();
    let expected = batch_on_stdout(&input);
    let out = batch_into(&input, "-")
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_eq!(out, expected);
    assert!(String::from_utf8_lossy(&out).starts_with("theta_i,phi_i,theta_o,phi_o,brdf"));
    assert_eq!(names(dir.path()), ["in.csv"], "no file named '-'");
    let csv = pitted()
        .args(words("histogram --size 16 --bins 4 -o -"))
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 5);
}

#[test]
fn fifo_with_a_reader_gets_the_whole_output() {
    let (dir, input) = setup();
    let expected = batch_on_stdout(&input);
    let fifo = dir.path().join("out.fifo");
    assert!(std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    batch_into(&input, &fifo)
        .timeout(std::time::Duration::from_secs(30))
        .assert()
        .success();
    assert_eq!(reader.join().unwrap(), expected);
    assert!(std::fs::symlink_metadata(&fifo)
        .unwrap()
        .file_type()
        .is_fifo());
}

#[test]
fn symlink_is_written_through_and_kept() {
    let (dir, input) = setup();
    let expected = batch_on_stdout(&input);
    let elsewhere = dir.path().join("elsewhere");
    std::fs::create_dir(&elsewhere).unwrap();
    let target = elsewhere.join("real.csv");
    std::fs::write(&target, "old").unwrap();
    let link = dir.path().join("link.csv");
    std::os::unix::fs::symlink("elsewhere/real.csv", &link).unwrap();
    batch_into(&input, &link).assert().success();
    assert!(std::fs::symlink_metadata(&link)
        .unwrap()
        .file_type()
        .is_symlink());
    assert_eq!(
        std::fs::read_link(&link).unwrap(),
        Path::new("elsewhere/real.csv")
    );
    assert_eq!(std::fs::read(&target).unwrap(), expected);
    assert_eq!(names(&elsewhere), ["real.csv"]);
    // a dangling link: its target is created
    std::fs::remove_file(&target).unwrap();
    batch_into(&input, &link).assert().success();
    assert_eq!(std::fs::read(&target).unwrap(), expected);
}

#[test]
fn permissions_of_a_replaced_file_are_kept() {
    let (dir, input) = setup();
    let expected = batch_on_stdout(&input);
    let out = dir.path().join("out.csv");
    std::fs::write(&out, "old").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o640)).unwrap();
    batch_into(&input, &out).assert().success();
    assert_eq!(std::fs::read(&out).unwrap(), expected);
    assert_eq!(std::fs::metadata(&out).unwrap().mode() & 0o7777, 0o640);
    assert_eq!(names(dir.path()), ["in.csv", "out.csv"]);
}

/// A read-only file: root may replace it (as `cp` does), keeping mode 0444; any other user gets
/// an error and the file is unchanged. Run as root, the test checks the second case by starting
/// the program as user `nobody` (uid 65534).
#[test]
fn read_only_file_is_an_error_except_for_root() {
    let (dir, input) = setup();
    let expected = batch_on_stdout(&input);
    let out = dir.path().join("ro.csv");
    std::fs::write(&out, "old").unwrap();
    std::fs::set_permissions(&out, std::fs::Permissions::from_mode(0o444)).unwrap();
    let mut as_user = std::process::Command::new(assert_cmd::cargo::cargo_bin("pitted"));
    as_user
        .args(["brdf", "--input"])
        .arg(&input)
        .arg("-o")
        .arg(&out);
    let root = effective_uid() == 0;
    if root {
        use std::os::unix::process::CommandExt;
        // the folder must be usable by `nobody`
        std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o777)).unwrap();
        as_user.uid(65534).gid(65534);
    }
    let result = as_user.output().unwrap();
    assert_eq!(result.status.code(), Some(1), "{result:?}");
    let stderr = String::from_utf8(result.stderr).unwrap();
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
    assert!(
        stderr.contains("ro.csv") && stderr.contains("ermission denied"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(&out).unwrap(), b"old");
    if root {
        batch_into(&input, &out).assert().success();
        assert_eq!(std::fs::read(&out).unwrap(), expected);
        assert_eq!(std::fs::metadata(&out).unwrap().mode() & 0o7777, 0o444);
    }
    assert_eq!(names(dir.path()), ["in.csv", "ro.csv"]);
}

/// Our effective user: the owner of a file we just created.
fn effective_uid() -> u32 {
    let f = tempfile::NamedTempFile::new().unwrap();
    std::fs::metadata(f.path()).unwrap().uid()
}

#[test]
fn directory_and_missing_folder_are_errors() {
    let (dir, input) = setup();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    let socket = dir.path().join("sock");
    let _listener = std::os::unix::net::UnixListener::bind(&socket).unwrap();
    let none = dir.path().join("none/x.csv");
    check_errors(
        &[
            ("in", input.to_str().unwrap()),
            ("sub", sub.to_str().unwrap()),
            ("none", none.to_str().unwrap()),
            ("socket", socket.to_str().unwrap()),
        ],
        &[
            ("brdf --input {in} -o {sub}", 1, "is a directory"),
            ("brdf --input {in} -o {none}", 1, "no folder"),
            ("histogram --size 16 -o {sub}", 1, "is a directory"),
            (
                "brdf --input {in} -o {socket}",
                1,
                "not a regular file, FIFO or character device",
            ),
        ],
    );
    assert!(sub.is_dir());
    assert!(std::fs::symlink_metadata(&socket)
        .unwrap()
        .file_type()
        .is_socket());
    assert_eq!(names(dir.path()), ["in.csv", "sock", "sub"]);
}

/// Files that exist before a failing multi-output command, with their contents.
fn plant(dir: &Path, files: &[&str]) -> Vec<(std::path::PathBuf, Vec<u8>)> {
    files
        .iter()
        .map(|f| {
            let p = dir.join(f);
            let content = format!("old {f}").into_bytes();
            std::fs::write(&p, &content).unwrap();
            (p, content)
        })
        .collect()
}

fn unchanged(files: &[(std::path::PathBuf, Vec<u8>)]) {
    for (p, content) in files {
        assert_eq!(
            &std::fs::read(p).unwrap(),
            content,
            "{} changed",
            p.display()
        );
    }
}

#[test]
fn multi_output_commands_change_all_files_or_none() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let old = plant(d, &["c.png", "c-histograms.png", "t.png", "h.csv", "s.png"]);
    let path = |f: &str| d.join(f).to_str().unwrap().to_string();
    check_errors(
        &[("d", d.to_str().unwrap())],
        &[
            (
                "textons --grid paper --size 8 --spp 1 -o {d}/c.png --histograms-csv /nonexistent/x.csv",
                1,
                "/nonexistent/x.csv",
            ),
            (
                "texton --size 16 -o {d}/t.png --class-map /nonexistent/m.png",
                1,
                "/nonexistent/m.png",
            ),
            ("histogram --size 16 -o {d}/h.csv --plot /nonexistent/p.png", 1, "/nonexistent/p.png"),
            // two outputs naming one file
            ("texton --size 16 -o {d}/t.png --class-map {d}/t.png", 1, "same output file"),
        ],
    );
    unchanged(&old);
    assert_eq!(
        names(d),
        ["c-histograms.png", "c.png", "h.csv", "s.png", "t.png"]
    );

    // and when everything succeeds, every file is replaced
    pitted()
        .args(["histogram", "--size", "16", "-o", &path("h.csv")])
        .args(["--plot", &path("p.png")])
        .assert()
        .success();
    assert!(std::fs::read_to_string(d.join("h.csv"))
        .unwrap()
        .starts_with("radiance_lo"));
    assert!(std::fs::read(d.join("p.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
}

#[test]
fn fit_table_into_dev_null_leaves_the_device() {
    let Some(curet) = common::curet_dir() else {
        return;
    };
    pitted()
        .args(["fit", "--all", "--curet-dir", &curet, "-o", "/dev/null"])
        .args(["--markdown", "/dev/null"])
        .assert()
        .success();
    assert!(std::fs::metadata("/dev/null")
        .unwrap()
        .file_type()
        .is_char_device());
}
