//! The user's output files, written so that no input is ever destroyed.
//!
//! - **Checked before any work** ([`Output::open`]): an empty path, a directory, or a path that
//!   names one of the run's input files (same device and inode, whatever the spelling: `./`,
//!   another relative path, a symlink, a hard link) is refused, exit 2.
//! - **Regular files are replaced atomically**: the rows go into a temporary `.kinetik-*.tmp`
//!   beside the target, which is synced and renamed over it only when everything is written. A
//!   symlink keeps pointing where it did (the file it points to is replaced). An existing file
//!   keeps its mode (and, where permitted, its owner); a new file gets `0666 & !umask`, as any
//!   Unix tool's.
//! - **Devices, FIFOs and other non-regular files** (`/dev/null`, `/dev/stdout`, `/dev/full`) are
//!   written directly, never renamed over: `ENOSPC` on `/dev/full` is an error (exit 2).
//! - **Interrupted runs leave nothing behind**: while a temporary exists its path is registered,
//!   and the SIGINT / SIGTERM / SIGHUP handler ([`install_signal_cleanup`]) removes it before the
//!   process exits with 130.

use std::fs::{File, OpenOptions, Permissions};
use std::io::{self, Write};
use std::os::unix::fs::{MetadataExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::CliError;

/// Temporary files that exist right now, for the signal handler.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs the handler that removes pending temporaries on SIGINT, SIGTERM or SIGHUP and exits
/// with 130 (the shell's code for an interrupted command).
pub fn install_signal_cleanup() {
    // A second installation (tests calling main twice) is harmless to skip.
    let _ = ctrlc::set_handler(|| {
        let pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
        for p in pending.iter() {
            let _ = std::fs::remove_file(p);
        }
        eprintln!("kinetik: interrupted; no output written");
        std::process::exit(130);
    });
}

/// Registers a temporary for removal by the signal handler.
pub fn register(p: &Path) {
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).push(p.to_owned());
}

/// Forgets a temporary (written into place, or removed).
pub fn unregister(p: &Path) {
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).retain(|q| q != p);
}

/// Whether `p` is `-`: stdout for an output, stdin for an input, as Unix tools read it.
pub fn is_stdio(p: &Path) -> bool {
    p.as_os_str() == "-"
}

/// An input file of the run, by the flag that named it, for the same-file check.
pub struct Input<'a> {
    /// The flag, e.g. `--targets`.
    pub flag: &'static str,
    /// The path given.
    pub path: &'a Path,
}

/// Refuses `out` if it is empty, a directory, or the same file as one of `inputs`.
pub fn check(flag: &str, out: &Path, inputs: &[Input<'_>]) -> Result<(), CliError> {
    if out.as_os_str().is_empty() {
        return Err(CliError::input(format!("{flag}: the path is empty")));
    }
    if is_stdio(out) {
        return Ok(()); // stdout: nothing to overwrite
    }
    let name = out.display();
    if out.as_os_str().as_encoded_bytes().ends_with(b"/") {
        return Err(CliError::input(format!("{flag} {name}: ends in `/`; give a file name")));
    }
    let Ok(meta) = std::fs::metadata(out) else { return Ok(()) }; // does not exist (yet)
    if meta.is_dir() {
        return Err(CliError::input(format!("{flag} {name}: is a directory; give a file name")));
    }
    for input in inputs {
        if let Ok(m) = std::fs::metadata(input.path)
            && m.dev() == meta.dev()
            && m.ino() == meta.ino()
        {
            return Err(CliError::input(format!(
                "{flag} {name} is the same file as {} {}: refusing to overwrite an input",
                input.flag,
                input.path.display()
            )));
        }
    }
    Ok(())
}

/// The file a dangling symlink points to (followed to the end of a chain of links).
fn dangling_target(link: &Path) -> Option<PathBuf> {
    let mut p = link.to_owned();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {}
            _ => return Some(p), // not a link, or not there yet: the file to create
        }
        let to = std::fs::read_link(&p).ok()?;
        p = match p.parent() {
            Some(dir) if to.is_relative() => dir.join(to),
            _ => to,
        };
    }
    None // a loop of links: let the write fail on the path as given
}

/// An output being written: a temporary beside a regular file, or a device written directly.
pub struct Output {
    name: String,
    /// `None` once finished.
    sink: Option<Sink>,
}

enum Sink {
    /// Renamed over `target` by [`Output::finish`]; removed if dropped unfinished.
    Replace { tmp: tempfile::NamedTempFile, target: PathBuf, writer: io::BufWriter<File> },
    /// A device, FIFO or other non-regular file.
    Direct(io::BufWriter<File>),
    /// `-`: standard output.
    Stdout(io::BufWriter<io::Stdout>),
}

impl Output {
    /// Opens `out` for writing (after [`check`]): before the work, so that an unwritable folder
    /// fails at once.
    pub fn open(flag: &str, out: &Path, inputs: &[Input<'_>]) -> Result<Output, CliError> {
        check(flag, out, inputs)?;
        if is_stdio(out) {
            return Ok(Output { name: "<stdout>".into(), sink: Some(Sink::Stdout(io::BufWriter::new(io::stdout()))) });
        }
        let name = out.display().to_string();
        let fail = |e: &dyn std::fmt::Display| CliError::input(format!("{name}: cannot write: {e}"));
        let existing = std::fs::metadata(out).ok();
        if let Some(m) = &existing
            && !m.is_file()
        {
            let f = OpenOptions::new().write(true).truncate(true).open(out).map_err(|e| fail(&e))?;
            return Ok(Output { name, sink: Some(Sink::Direct(io::BufWriter::new(f))) });
        }
        // A symlink to a regular file: replace the file it points to, keep the link; a dangling
        // one: create the file it points to.
        let target = match &existing {
            Some(_) => std::fs::canonicalize(out).map_err(|e| fail(&e))?,
            None => dangling_target(out).unwrap_or_else(|| out.to_owned()),
        };
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
            _ => PathBuf::from("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".kinetik-")
            .suffix(".tmp")
            .permissions(Permissions::from_mode(0o666)) // the umask applies, as to any new file
            .tempfile_in(&dir)
            .map_err(|e| fail(&e))?;
        register(tmp.path());
        if let Some(m) = &existing {
            // Keep the replaced file's mode and, where permitted (root), its owner.
            let _ = std::os::unix::fs::fchown(tmp.as_file(), Some(m.uid()), Some(m.gid()));
            if let Err(e) = tmp.as_file().set_permissions(Permissions::from_mode(m.mode() & 0o7777)) {
                unregister(tmp.path());
                return Err(fail(&e));
            }
        }
        let writer = io::BufWriter::new(tmp.as_file().try_clone().map_err(|e| fail(&e))?);
        Ok(Output { name, sink: Some(Sink::Replace { tmp, target, writer }) })
    }

    /// The path as given, for messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Flushes, syncs and renames the temporary into place (or flushes the device).
    pub fn finish(mut self) -> Result<(), CliError> {
        let name = std::mem::take(&mut self.name);
        let fail = |what: &str, e: &dyn std::fmt::Display| CliError::input(format!("{name}: cannot {what}: {e}"));
        match self.sink.take() {
            None => Ok(()),
            Some(Sink::Direct(mut w)) => w.flush().map_err(|e| fail("write", &e)),
            Some(Sink::Stdout(mut w)) => w.flush().map_err(|e| stdout_failed(&e)),
            Some(Sink::Replace { tmp, target, mut writer }) => {
                let path = tmp.path().to_owned();
                let done = (|| {
                    writer.flush().map_err(|e| fail("write", &e))?;
                    drop(writer);
                    tmp.as_file().sync_all().map_err(|e| fail("write", &e))?;
                    tmp.persist(&target).map_err(|e| fail("rename into place", &e.error))?;
                    Ok(())
                })();
                unregister(&path);
                done
            }
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        // Unfinished: the NamedTempFile removes itself; forget its path.
        if let Some(Sink::Replace { tmp, .. }) = &self.sink {
            unregister(tmp.path());
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Some(Sink::Replace { writer, .. } | Sink::Direct(writer)) => writer.write(buf),
            Some(Sink::Stdout(w)) => w.write(buf),
            None => Err(io::Error::other("output already finished")),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Some(Sink::Replace { writer, .. } | Sink::Direct(writer)) => writer.flush(),
            Some(Sink::Stdout(w)) => w.flush(),
            None => Ok(()),
        }
    }
}

/// A failed write to stdout: a closed pipe ends the process quietly with 141, as for the
/// summaries (`say_line`); anything else is an error.
fn stdout_failed(e: &io::Error) -> CliError {
    if e.kind() == io::ErrorKind::BrokenPipe {
        std::process::exit(141);
    }
    CliError::input(format!("<stdout>: cannot write: {e}"))
}

/// A CSV output: rows written as they are made, the file replaced only by [`finish`](Self::finish).
pub struct CsvOut {
    w: csv::Writer<Output>,
    name: String,
}

impl CsvOut {
    /// Opens `out` (see [`Output::open`]) and writes the header row.
    pub fn create(flag: &str, out: &Path, inputs: &[Input<'_>], header: &[String]) -> Result<CsvOut, CliError> {
        let o = Output::open(flag, out, inputs)?;
        let name = o.name().to_owned();
        let mut c = CsvOut { w: csv::Writer::from_writer(o), name };
        c.row(header)?;
        Ok(c)
    }

    fn fail(&self, e: &csv::Error) -> CliError {
        if let csv::ErrorKind::Io(io) = e.kind()
            && io.kind() == io::ErrorKind::BrokenPipe
            && self.name == "<stdout>"
        {
            std::process::exit(141);
        }
        CliError::input(format!("{}: cannot write: {e}", self.name))
    }

    /// Writes one row.
    pub fn row(&mut self, fields: &[String]) -> Result<(), CliError> {
        self.w.write_record(fields).map_err(|e| self.fail(&e))
    }

    /// Flushes and puts the file in place.
    pub fn finish(self) -> Result<(), CliError> {
        let name = self.name;
        let o = self.w.into_inner().map_err(|e| {
            if name == "<stdout>" {
                stdout_failed(e.error())
            } else {
                CliError::input(format!("{name}: cannot write: {}", e.error()))
            }
        })?;
        o.finish()
    }
}
