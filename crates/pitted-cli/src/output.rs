//! Every file a command writes goes through this module (CSV, PNG, EXR, SVG, HTML, JSON, Markdown).
//!
//! * `-` is stdout; a FIFO or a character device (`/dev/null`) is opened and streamed into, never
//!   renamed over.
//! * A regular file is replaced atomically: the content goes to a temporary file in the same folder
//!   — anonymous (`O_TMPFILE`) where Linux allows, so that not even SIGKILL leaves it behind — is
//!   flushed to disk, given the old file's permission bits (and owner, when run as root), then linked
//!   under a temporary name and renamed over the destination. A symbolic link is written through: its
//!   final target is replaced, the link kept.
//! * A destination the user may not write (as `faccessat(2)` decides, so root may, like `cp`), a
//!   directory, a missing folder or a socket are errors found before anything is rendered.
//! * [`Transaction`] stages several files and commits them only when every one was rendered, so a
//!   failing command changes no existing file.
//! * [`install_signal_cleanup`]: SIGINT, SIGTERM and SIGHUP remove the named temporary files and
//!   exit with status 130, 143 and 129.

use anyhow::{anyhow, bail, Context, Result};
use std::ffi::CString;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Cursor, Seek, Write};
use std::os::fd::AsRawFd;
use std::os::unix::ffi::OsStrExt;
use std::os::unix::fs::{FileTypeExt, MetadataExt, OpenOptionsExt};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard};

/// A writer that can also seek (OpenEXR writes its offset table last).
pub trait WriteSeek: Write + Seek {}
impl<T: Write + Seek + ?Sized> WriteSeek for T {}

/// Named temporary files that exist now (the fallback where `O_TMPFILE` is unsupported, and the
/// instant between linking an anonymous file and renaming it): the signal handler removes them.
static TEMPS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temps() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPS.lock().unwrap_or_else(|e| e.into_inner())
}

fn unregister(list: &mut Vec<PathBuf>, name: &Path) {
    list.retain(|p| p != name);
}

/// Removes the named temporary files and exits with 128 + signal number on SIGINT, SIGTERM or
/// SIGHUP (130, 143, 129). Call once, first thing in `main`.
pub fn install_signal_cleanup() -> Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
        .context("cannot install the signal handlers")?;
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            // Keep the lock until exit: no temporary can be named or renamed meanwhile, so a
            // commit in progress finishes first or never starts.
            let list = temps();
            for path in list.iter() {
                let _ = std::fs::remove_file(path);
            }
            std::process::exit(128 + signal);
        }
    });
    Ok(())
}

/// Setting this environment variable (to anything) disables `O_TMPFILE`, so that the tests can
/// check the named-temporary fallback too.
pub const NO_ANONYMOUS_TEMPS: &str = "PITTED_NO_O_TMPFILE";

#[derive(Debug)]
enum Place {
    /// `-`.
    Stdout,
    /// A FIFO or character device, opened for writing.
    Stream(PathBuf),
    /// A regular file (existing or not) replaced by rename; `existing` is its metadata.
    Replace {
        target: PathBuf,
        existing: Option<std::fs::Metadata>,
    },
}

/// An output location, checked: the path as the user gave it and where the bytes will go.
#[derive(Debug)]
pub struct Destination {
    shown: String,
    place: Place,
}

impl Destination {
    /// Checks `path` as an output location (see the module documentation) without changing it.
    pub fn check(path: &Path) -> Result<Destination> {
        let shown = path.display().to_string();
        if path.as_os_str() == "-" {
            return Ok(Destination {
                shown: "stdout".into(),
                place: Place::Stdout,
            });
        }
        if path.as_os_str().is_empty() {
            bail!("an output path is empty");
        }
        if path.as_os_str().as_bytes().ends_with(b"/") {
            bail!("cannot write {shown}: it names a directory");
        }
        let target = resolve_links(path).with_context(|| format!("cannot write {shown}"))?;
        let place = match std::fs::metadata(&target) {
            Ok(meta) if meta.is_dir() => bail!("cannot write {shown}: it is a directory"),
            Ok(meta) if meta.is_file() => {
                check_folder(&target, &shown)?;
                may_write(&target, libc::W_OK).with_context(|| format!("cannot write {shown}"))?;
                Place::Replace {
                    target,
                    existing: Some(meta),
                }
            }
            Ok(meta) => {
                let kind = meta.file_type();
                if !(kind.is_fifo() || kind.is_char_device()) {
                    bail!("cannot write {shown}: not a regular file, FIFO or character device");
                }
                may_write(&target, libc::W_OK).with_context(|| format!("cannot write {shown}"))?;
                Place::Stream(target)
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                check_folder(&target, &shown)?;
                Place::Replace {
                    target,
                    existing: None,
                }
            }
            Err(e) => bail!("cannot write {shown}: {e}"),
        };
        Ok(Destination { shown, place })
    }

    /// Whether the bytes go to stdout, a FIFO or a device rather than a replaced file.
    pub fn is_stream(&self) -> bool {
        !matches!(self.place, Place::Replace { .. })
    }

    /// The file a replacement renames over, with its folder made canonical (to find duplicates).
    fn replaced_key(&self) -> Option<PathBuf> {
        match &self.place {
            Place::Replace { target, .. } => {
                let folder = std::fs::canonicalize(folder_of(target)).ok()?;
                Some(folder.join(target.file_name()?))
            }
            _ => None,
        }
    }

    /// Opens a stream destination for writing.
    fn open_stream(&self) -> Result<Box<dyn Write>> {
        match &self.place {
            Place::Stdout => Ok(Box::new(std::io::stdout().lock())),
            Place::Stream(path) => Ok(Box::new(
                OpenOptions::new()
                    .write(true)
                    .open(path)
                    .with_context(|| format!("cannot open {}", self.shown))?,
            )),
            Place::Replace { .. } => bail!("internal error: {} is not a stream", self.shown),
        }
    }
}

/// Follows symbolic links from `path` to the name that is not a link (which may not exist yet).
fn resolve_links(path: &Path) -> Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(meta) if meta.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = if link.is_absolute() {
                    link
                } else {
                    folder_of(&p).join(link)
                };
            }
            _ => return Ok(p),
        }
    }
    bail!("too many levels of symbolic links")
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// The folder of `target` exists, is a folder, and the user may create files in it.
fn check_folder(target: &Path, shown: &str) -> Result<()> {
    let folder = folder_of(target);
    match std::fs::metadata(&folder) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => bail!("cannot write {shown}: {} is not a folder", folder.display()),
        Err(_) => bail!("cannot create {shown}: no folder {}", folder.display()),
    }
    may_write(&folder, libc::W_OK | libc::X_OK)
        .with_context(|| format!("cannot write {shown}: folder {}", folder.display()))
}

/// `faccessat(path, mode, AT_EACCESS)`: the permission check the kernel will apply (root passes).
fn may_write(path: &Path, mode: libc::c_int) -> Result<()> {
    let c = CString::new(path.as_os_str().as_bytes())?;
    // SAFETY: `c` is a valid NUL-terminated string for the duration of the call.
    let r = unsafe { libc::faccessat(libc::AT_FDCWD, c.as_ptr(), mode, libc::AT_EACCESS) };
    if r == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error().into())
    }
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh temporary name beside `target`: `.NAME.pitted-PID-N.tmp`.
fn temp_name(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    folder_of(target).join(format!(".{name}.pitted-{}-{n}.tmp", std::process::id()))
}

/// A temporary file beside its target: anonymous, or named (and registered) as a fallback.
struct Temp {
    file: File,
    named: Option<PathBuf>,
}

impl Temp {
    fn create(target: &Path) -> std::io::Result<Temp> {
        if std::env::var_os(NO_ANONYMOUS_TEMPS).is_none() {
            match OpenOptions::new()
                .read(true)
                .write(true)
                .custom_flags(libc::O_TMPFILE)
                .mode(0o666)
                .open(folder_of(target))
            {
                Ok(file) => return Ok(Temp { file, named: None }),
                // unsupported by the kernel or the file system: fall back to a named file
                Err(e)
                    if matches!(
                        e.raw_os_error(),
                        Some(libc::EOPNOTSUPP | libc::EISDIR | libc::EINVAL)
                    ) => {}
                Err(e) => return Err(e),
            }
        }
        loop {
            let name = temp_name(target);
            let mut list = temps();
            list.push(name.clone());
            match OpenOptions::new()
                .read(true)
                .write(true)
                .create_new(true)
                .mode(0o666)
                .open(&name)
            {
                Ok(file) => {
                    return Ok(Temp {
                        file,
                        named: Some(name),
                    })
                }
                Err(e) => {
                    unregister(&mut list, &name);
                    if e.kind() != std::io::ErrorKind::AlreadyExists {
                        return Err(e);
                    }
                }
            }
        }
    }

    /// Gives the anonymous file the name `name` (already registered by the caller).
    fn link(&self, name: &Path) -> std::io::Result<()> {
        let to = CString::new(name.as_os_str().as_bytes())?;
        let fd = self.file.as_raw_fd();
        let proc = CString::new(format!("/proc/self/fd/{fd}"))?;
        // SAFETY: valid NUL-terminated strings and an open descriptor for the duration of the calls.
        let r = unsafe {
            libc::linkat(
                libc::AT_FDCWD,
                proc.as_ptr(),
                libc::AT_FDCWD,
                to.as_ptr(),
                libc::AT_SYMLINK_FOLLOW,
            )
        };
        if r == 0 {
            return Ok(());
        }
        let first = std::io::Error::last_os_error();
        // without /proc: AT_EMPTY_PATH (needs CAP_DAC_READ_SEARCH)
        let r = unsafe {
            libc::linkat(
                fd,
                c"".as_ptr(),
                libc::AT_FDCWD,
                to.as_ptr(),
                libc::AT_EMPTY_PATH,
            )
        };
        if r == 0 {
            Ok(())
        } else {
            Err(first)
        }
    }
}

impl Drop for Temp {
    fn drop(&mut self) {
        if let Some(name) = self.named.take() {
            let mut list = temps();
            let _ = std::fs::remove_file(&name);
            unregister(&mut list, &name);
        }
    }
}

enum Body {
    /// A regular file's content, flushed to disk.
    Temp(Temp),
    /// A stream's content, written at commit.
    Memory(Vec<u8>),
}

/// An output staged in a [`Transaction`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slot(usize);

/// Several output files written together: every location is checked when added, every content
/// rendered to a temporary, and [`Transaction::commit`] replaces them only when all were rendered.
/// Dropped without commit, it changes nothing.
#[derive(Default)]
pub struct Transaction {
    entries: Vec<(Destination, Option<Body>)>,
}

impl Transaction {
    /// An empty transaction.
    pub fn new() -> Transaction {
        Transaction::default()
    }

    /// Checks `path` as an output location now (before anything is rendered); two outputs naming
    /// one file are an error.
    pub fn add(&mut self, path: &Path) -> Result<Slot> {
        let dest = Destination::check(path)?;
        if let Some(key) = dest.replaced_key() {
            if let Some((other, _)) = self
                .entries
                .iter()
                .find(|(d, _)| d.replaced_key().as_ref() == Some(&key))
            {
                bail!(
                    "{} and {} name the same output file",
                    other.shown,
                    dest.shown
                );
            }
        }
        self.entries.push((dest, None));
        Ok(Slot(self.entries.len() - 1))
    }

    /// Renders the content of `slot` with `fill`, into a temporary file (or memory for a stream).
    pub fn write_with(
        &mut self,
        slot: Slot,
        fill: impl FnOnce(&mut dyn WriteSeek) -> Result<()>,
    ) -> Result<()> {
        let (dest, body) = self
            .entries
            .get_mut(slot.0)
            .ok_or_else(|| anyhow!("internal error: no output slot {}", slot.0))?;
        let shown = dest.shown.clone();
        let new_body = match &dest.place {
            Place::Replace { target, existing } => {
                let temp = Temp::create(target).with_context(|| format!("cannot write {shown}"))?;
                fill_temp(&temp, existing.as_ref(), &shown, fill)?;
                Body::Temp(temp)
            }
            _ => {
                let mut cursor = Cursor::new(Vec::new());
                fill(&mut cursor)?;
                Body::Memory(cursor.into_inner())
            }
        };
        *body = Some(new_body);
        Ok(())
    }

    /// Renders `bytes` as the content of `slot`.
    pub fn write(&mut self, slot: Slot, bytes: &[u8]) -> Result<()> {
        self.write_with(slot, |w| Ok(w.write_all(bytes)?))
    }

    /// Adds `path` and renders `bytes` into it in one step (for outputs discovered while rendering).
    pub fn stage(&mut self, path: &Path, bytes: &[u8]) -> Result<()> {
        let slot = self.add(path)?;
        self.write(slot, bytes)
    }

    /// Replaces every file (then writes every stream) once all were rendered.
    pub fn commit(self) -> Result<()> {
        let mut files = Vec::new();
        let mut streams = Vec::new();
        for (dest, body) in self.entries {
            match (body, dest.place) {
                (Some(Body::Temp(temp)), Place::Replace { target, .. }) => {
                    files.push((dest.shown, target, temp))
                }
                (Some(Body::Memory(bytes)), place) => streams.push((
                    Destination {
                        shown: dest.shown,
                        place,
                    },
                    bytes,
                )),
                (_, _) => bail!("internal error: output {} was not rendered", dest.shown),
            }
        }
        {
            let mut list = temps();
            // 1. every content gets a temporary name beside its target
            let mut named: Vec<PathBuf> = Vec::with_capacity(files.len());
            let mut failure = None;
            for (shown, target, temp) in &mut files {
                if let Some(name) = temp.named.take() {
                    named.push(name);
                    continue;
                }
                let name = temp_name(target);
                list.push(name.clone());
                match temp.link(&name) {
                    Ok(()) => named.push(name),
                    Err(e) => {
                        unregister(&mut list, &name);
                        failure = Some(anyhow!("cannot write {shown}: {e}"));
                        break;
                    }
                }
            }
            if let Some(e) = failure {
                for name in &named {
                    let _ = std::fs::remove_file(name);
                    unregister(&mut list, name);
                }
                return Err(e);
            }
            // 2. rename them all over their targets
            let mut failure = None;
            for ((shown, target, _), name) in files.iter().zip(&named) {
                if failure.is_none() {
                    if let Err(e) = std::fs::rename(name, target) {
                        failure = Some(anyhow!("cannot write {shown}: {e}"));
                    }
                }
                if failure.is_some() {
                    let _ = std::fs::remove_file(name);
                }
                unregister(&mut list, name);
            }
            if let Some(e) = failure {
                return Err(e);
            }
        }
        // the renames themselves reach the disk
        for (_, target, _) in &files {
            if let Ok(folder) = File::open(folder_of(target)) {
                let _ = folder.sync_all();
            }
        }
        for (dest, bytes) in streams {
            let mut w = dest.open_stream()?;
            w.write_all(&bytes)
                .and_then(|()| w.flush())
                .with_context(|| format!("cannot write {}", dest.shown))?;
        }
        Ok(())
    }
}

/// Fills a temporary file through a large buffer, flushes it to disk and gives it the permission
/// bits (and, as root, the owner) of the file it replaces.
fn fill_temp(
    temp: &Temp,
    existing: Option<&std::fs::Metadata>,
    shown: &str,
    fill: impl FnOnce(&mut dyn WriteSeek) -> Result<()>,
) -> Result<()> {
    let mut file = &temp.file;
    let mut w = BufWriter::with_capacity(1 << 20, &mut file);
    fill(&mut w)?;
    w.flush().with_context(|| format!("cannot write {shown}"))?;
    drop(w);
    if let Some(meta) = existing {
        let fd = temp.file.as_raw_fd();
        // SAFETY: `fd` is open; failures are reported (mode) or deliberately ignored (owner: only
        // root may give a file away, and a user replacing their own file needs no change).
        unsafe {
            if meta.uid() != libc::geteuid() || meta.gid() != libc::getegid() {
                let _ = libc::fchown(fd, meta.uid(), meta.gid());
            }
            if libc::fchmod(fd, meta.mode() & 0o7777) != 0 {
                return Err(std::io::Error::last_os_error())
                    .with_context(|| format!("cannot write {shown}: permissions"));
            }
        }
    }
    temp.file
        .sync_all()
        .with_context(|| format!("cannot write {shown}"))
}

/// Writes one output through `fill`: streamed into stdout, a FIFO or a device, or atomically
/// replacing a regular file (see the module documentation).
pub fn write_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> Result<()>) -> Result<()> {
    let dest = Destination::check(path)?;
    if dest.is_stream() {
        let mut w = BufWriter::with_capacity(1 << 16, dest.open_stream()?);
        fill(&mut w)?;
        return w
            .flush()
            .with_context(|| format!("cannot write {}", dest.shown));
    }
    let mut tx = Transaction::new();
    tx.entries.push((dest, None));
    tx.write_with(Slot(0), |w| fill(w))?;
    tx.commit()
}

/// As [`write_with`] for writers that must seek; a stream gets the content rendered in memory.
pub fn write_seekable(
    path: &Path,
    fill: impl FnOnce(&mut dyn WriteSeek) -> Result<()>,
) -> Result<()> {
    let mut tx = Transaction::new();
    let slot = tx.add(path)?;
    tx.write_with(slot, fill)?;
    tx.commit()
}

/// The path `-` (stdout) unless `path` is given.
pub fn or_stdout(path: Option<&Path>) -> &Path {
    path.unwrap_or(Path::new("-"))
}

/// Prints `text` and a newline on stdout, returning the error (a closed pipe ends the program
/// quietly in `main`) instead of panicking as `println!` does.
pub fn print_line(text: &str) -> Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{text}")
        .and_then(|()| out.flush())
        .context("cannot write to stdout")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_transaction_changes_nothing_until_commit() {
        let dir = tempfile::tempdir().unwrap();
        let (a, b) = (dir.path().join("a.txt"), dir.path().join("b.txt"));
        std::fs::write(&a, "old a").unwrap();
        let mut tx = Transaction::new();
        tx.stage(&a, b"new a").unwrap();
        let slot = tx.add(&b).unwrap();
        tx.write(slot, b"new b").unwrap();
        assert!(tx.add(&a).is_err(), "one file named twice");
        assert_eq!(std::fs::read(&a).unwrap(), b"old a");
        assert_eq!(names(dir.path()), ["a.txt"]);
        tx.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"new a");
        assert_eq!(std::fs::read(&b).unwrap(), b"new b");
        // dropped without commit: nothing changes, nothing stays behind
        let mut tx = Transaction::new();
        tx.stage(&a, b"newer a").unwrap();
        drop(tx);
        assert_eq!(std::fs::read(&a).unwrap(), b"new a");
        assert_eq!(names(dir.path()), ["a.txt", "b.txt"]);
    }

    #[test]
    fn an_unrendered_slot_fails_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.txt");
        let mut tx = Transaction::new();
        tx.add(&a).unwrap();
        assert!(tx.commit().is_err());
        assert!(!a.exists());
    }
}
