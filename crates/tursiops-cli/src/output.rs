//! Output helpers: the JSON record of a run and atomic file writes.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use anyhow::{Context, bail};

/// One simulated case, with the JSON keys of the CLI contract (DESIGN.md): the library's.
pub type RunRecord = tursiops::spec::RunSummary;

/// Temporary files being written, removed by the signal handler on SIGINT or SIGTERM.
static TEMPORARY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Installs, once, the handler that removes any temporary output on SIGINT, SIGTERM or
/// SIGHUP and exits with status 130, so that an interrupted write leaves nothing
/// half-written. Called before the first temporary file exists; a command that writes no
/// file starts no handler thread.
fn remove_temporaries_on_signal() {
    static INSTALLED: std::sync::Once = std::sync::Once::new();
    INSTALLED.call_once(|| {
        // A platform without signals: nothing to undo.
        let _ = ctrlc::set_handler(|| {
            if let Ok(files) = TEMPORARY.lock() {
                for f in files.iter() {
                    let _ = std::fs::remove_file(f);
                }
            }
            std::process::exit(130);
        });
    });
}

fn kind(t: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if t.is_symlink() {
        "a symbolic link"
    } else if t.is_dir() {
        "a directory"
    } else if t.is_fifo() {
        "a named pipe"
    } else if t.is_char_device() || t.is_block_device() {
        "a device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "not a regular file"
    }
}

/// Whether a read-only output file may be replaced (`--force`).
static FORCE: AtomicBool = AtomicBool::new(false);

/// Lets outputs replace read-only files (the global `--force`).
pub fn allow_replacing_read_only(yes: bool) {
    FORCE.store(yes, Ordering::Relaxed);
}

/// How this tool's temporary outputs end: `.<target>.<random>.tursiops-partial`, hidden,
/// in the target's folder, never the name of an output.
pub const PARTIAL_SUFFIX: &str = ".tursiops-partial";

/// A new temporary file for `path`'s output in its folder: created exclusively
/// (`O_CREAT | O_EXCL`, so no existing file, link or pipe is opened or followed) under an
/// unpredictable name, with `mode` (before the umask).
fn partial_file(path: &Path, mode: u32) -> std::io::Result<tempfile::NamedTempFile> {
    use std::os::unix::fs::PermissionsExt;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".into());
    tempfile::Builder::new()
        .prefix(&format!(".{name}."))
        .suffix(PARTIAL_SUFFIX)
        .permissions(std::fs::Permissions::from_mode(mode))
        .tempfile_in(folder(path))
}

/// Checks before a run that `path` can take its output: a new path or a regular file that
/// is none of `inputs` and not read-only (unless `--force`), in a folder this process can
/// write in (tried by creating and removing a temporary file there). Links, pipes and
/// devices are refused: the atomic rename would replace them with a regular file.
pub fn check_output(flag: &str, path: &Path, inputs: &[&Path]) -> anyhow::Result<()> {
    check_target(flag, path, inputs)?;
    // The probe is removed when it is dropped.
    if let Err(e) = partial_file(path, 0o600) {
        bail!(
            "{flag} {}: cannot write in folder {}: {e}",
            path.display(),
            folder(path).display()
        );
    }
    Ok(())
}

/// What [`check_output`] checks of the target itself (not the folder's writability, which
/// creating the temporary then tries).
fn check_target(flag: &str, path: &Path, inputs: &[&Path]) -> anyhow::Result<()> {
    let shown = path.display();
    match std::fs::symlink_metadata(path) {
        Ok(m) if !m.file_type().is_file() => bail!(
            "{flag} {shown}: {}; output goes only to a new path or over a regular file",
            kind(m.file_type())
        ),
        Ok(m) => {
            let canon = |p: &Path| std::fs::canonicalize(p).ok();
            let target = canon(path);
            if inputs
                .iter()
                .any(|i| target.is_some() && canon(i) == target)
            {
                bail!("{flag} {shown}: refusing to write over an input file");
            }
            if m.permissions().readonly() && !FORCE.load(Ordering::Relaxed) {
                bail!("{flag} {shown}: the file is read-only; --force replaces it");
            }
        }
        Err(_) => {
            let dir = folder(path);
            match std::fs::metadata(dir) {
                Ok(m) if m.is_dir() => {}
                Ok(_) => bail!("{flag} {shown}: {} is not a folder", dir.display()),
                Err(e) => bail!("{flag} {shown}: folder {}: {e}", dir.display()),
            }
        }
    }
    Ok(())
}

fn folder(path: &Path) -> &Path {
    path.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Writes `bytes` to `path` atomically; see [`write_atomic_with`].
pub fn write_atomic(flag: &str, path: &Path, bytes: &[u8], inputs: &[&Path]) -> anyhow::Result<()> {
    write_atomic_with(flag, path, inputs, |w| w.write_all(bytes))
}

/// Writes `path` atomically through `write`: a temporary file in the same folder
/// ([`PARTIAL_SUFFIX`], created exclusively under an unpredictable name), flushed, then
/// renamed over the target, so an interrupted run never leaves a truncated file (and a
/// signal removes the temporary file). A replaced file keeps its mode. Refuses what
/// [`check_output`] refuses, the unwritable folder with the temporary's error.
pub fn write_atomic_with(
    flag: &str,
    path: &Path,
    inputs: &[&Path],
    write: impl FnOnce(&mut (dyn Write + Send)) -> std::io::Result<()>,
) -> anyhow::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    // The target checked again at the write (it may have changed during the run); the
    // temporary's creation is the folder's test.
    check_target(flag, path, inputs)?;
    // A replaced file keeps its mode; a new one gets 0666 less the umask, as any program's.
    let kept = std::fs::metadata(path)
        .ok()
        .map(|m| m.permissions().mode() & 0o7777);
    remove_temporaries_on_signal();
    let result = (|| -> std::io::Result<()> {
        let partial = partial_file(path, kept.unwrap_or(0o666))?;
        let tmp = partial.path().to_path_buf();
        if let Ok(mut files) = TEMPORARY.lock() {
            files.push(tmp.clone());
        }
        let written = (|| {
            let mut w = std::io::BufWriter::with_capacity(1 << 16, partial.as_file());
            write(&mut w)?;
            w.flush()?;
            drop(w);
            // The umask may have narrowed the mode the replaced file had.
            if let Some(mode) = kept {
                partial
                    .as_file()
                    .set_permissions(std::fs::Permissions::from_mode(mode))?;
            }
            partial.as_file().sync_all()?;
            partial.persist(path).map(drop).map_err(|e| e.error)
        })();
        if let Ok(mut files) = TEMPORARY.lock() {
            files.retain(|f| f != &tmp);
        }
        written
    })();
    result.with_context(|| format!("{}: cannot write", path.display()))
}

/// A number for a message: as written for ordinary magnitudes, in exponent form for
/// huge and tiny ones (`1e300`, not three hundred digits).
pub fn num(v: f64) -> String {
    tursiops::robot::shown_number(v)
}

/// A finite value or `None` (JSON null).
pub fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}

/// An angle in degrees as the user wrote it: `rad` converted and rounded to 1e-9 deg, so
/// that `--head-deg 30` prints `30`, not the `29.999999999999996` of the round trip
/// through radians.
pub fn angle_deg(rad: f64) -> f64 {
    tursiops::spec::rounded_deg(rad)
}

#[cfg(test)]
mod tests {
    use super::num;

    #[test]
    fn huge_and_tiny_numbers_are_shown_with_an_exponent() {
        assert_eq!(num(1e300), "1e300");
        assert_eq!(num(1e-320), "1e-320");
        assert_eq!(num(-2.5e9), "-2.5e9");
        assert_eq!(num(300.0), "300");
        assert_eq!(num(0.001), "0.001");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(f64::NAN), "NaN");
    }
}
