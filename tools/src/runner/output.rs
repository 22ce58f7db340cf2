//! Where `run` and `sweep` write their CSV: standard output, or a file
//! written atomically — a temporary file in the same directory, renamed
//! over the target only when everything succeeded, so that a failed or
//! interrupted run leaves an existing file as it was.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};
use tempfile::NamedTempFile;

use super::interrupt::{self, Tracked};

/// Large writes: a run's rows reach the kernel in few calls.
const BUFFER: usize = 1 << 16;

pub enum Output {
    Stdout(BufWriter<std::io::Stdout>),
    /// A device or a pipe (`--out /dev/null`): written in place, never
    /// replaced by a rename.
    Device(BufWriter<File>),
    File {
        writer: BufWriter<NamedTempFile>,
        target: PathBuf,
        _tracked: Tracked,
    },
}

impl Output {
    /// Standard output (`None`) or a temporary file beside `path`.
    pub fn open(path: Option<&Path>) -> Result<Output> {
        let Some(path) = path else {
            return Ok(Output::Stdout(BufWriter::with_capacity(
                BUFFER,
                std::io::stdout(),
            )));
        };
        if path.is_dir() {
            bail!("cannot create {}: it is a directory", path.display());
        }
        if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
            let file =
                File::create(path).with_context(|| format!("cannot open {}", path.display()))?;
            return Ok(Output::Device(BufWriter::with_capacity(BUFFER, file)));
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        let prefix = format!(".{}.", name.as_deref().unwrap_or("out"));
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        // The mode a plain create gives (0666 less the umask), not 0600.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(std::fs::Permissions::from_mode(0o666));
        }
        let (file, tracked) = interrupt::creating(|| builder.tempfile_in(dir), |f| f.path())
            .with_context(|| format!("cannot create {}", path.display()))?;
        Ok(Output::File {
            writer: BufWriter::with_capacity(BUFFER, file),
            target: path.to_path_buf(),
            _tracked: tracked,
        })
    }

    /// Flush, and put the file in place of the target.
    pub fn finish(self) -> Result<()> {
        match self {
            Output::Stdout(mut w) => Ok(w.flush()?),
            Output::Device(mut w) => Ok(w.flush()?),
            Output::File {
                writer,
                target,
                _tracked,
            } => {
                let file = writer
                    .into_inner()
                    .map_err(|e| e.into_error())
                    .with_context(|| format!("cannot write {}", target.display()))?;
                file.persist(&target)
                    .map_err(|e| e.error)
                    .with_context(|| format!("cannot write {}", target.display()))?;
                Ok(())
            }
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Output::Stdout(w) => w.write(buf),
            Output::Device(w) => w.write(buf),
            Output::File { writer, .. } => writer.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match self {
            Output::Stdout(w) => w.write_all(buf),
            Output::Device(w) => w.write_all(buf),
            Output::File { writer, .. } => writer.write_all(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Output::Stdout(w) => w.flush(),
            Output::Device(w) => w.flush(),
            Output::File { writer, .. } => writer.flush(),
        }
    }
}

/// Whether `e` is a write to a closed pipe (`run ... | head -1`): the
/// reader has what it wanted, the run ends quietly.
pub fn is_broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            || c.downcast_ref::<csv::Error>().is_some_and(|c| {
                matches!(c.kind(), csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::BrokenPipe)
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_appears_only_when_finished() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("out.csv");
        std::fs::write(&target, "before\n").unwrap();
        {
            let mut out = Output::open(Some(&target)).unwrap();
            out.write_all(b"half a run").unwrap();
            out.flush().unwrap();
            // Dropped unfinished, as a failed run drops it.
        }
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "before\n");
        let mut out = Output::open(Some(&target)).unwrap();
        out.write_all(b"after\n").unwrap();
        out.finish().unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "after\n");
        // No temporary file left beside it.
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        // A directory is refused before anything runs.
        let msg = format!("{}", Output::open(Some(dir.path())).err().unwrap());
        assert!(msg.contains("it is a directory"), "{msg}");
        // A device is written, not replaced.
        let null = Path::new("/dev/null");
        if null.exists() {
            let mut out = Output::open(Some(null)).unwrap();
            out.write_all(b"x").unwrap();
            out.finish().unwrap();
            assert!(!std::fs::metadata(null).unwrap().is_file());
        }
    }

    #[test]
    fn broken_pipes_are_recognised_through_contexts() {
        let e = anyhow::Error::from(std::io::Error::from(std::io::ErrorKind::BrokenPipe))
            .context("writing");
        assert!(is_broken_pipe(&e));
        assert!(!is_broken_pipe(&anyhow::anyhow!("other")));
    }
}
