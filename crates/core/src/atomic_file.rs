//! Writing a file so that a crash, a full disk or an interrupt never leaves half of it behind:
//! the bytes go to a temporary file in the same folder, which is synced and then renamed over
//! the target.
//!
//! The temporaries being written are listed, so that a program stopped by a signal can remove
//! them on its way out ([`remove_unfinished`]): on SIGINT or SIGTERM the destructors that would
//! delete them do not run. Only SIGKILL and power loss can leave one, named
//! `.<target name>.<random>.tmp` so that it is recognisable.

use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The temporary files being written now, by any thread.
static UNFINISHED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn unfinished() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while holding the lock leaves the list itself consistent.
    UNFINISHED.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Deletes the temporary files of the writes in progress and keeps any from being renamed into
/// place afterwards, for a program about to exit on a signal: the files being replaced keep
/// their old contents. Returns the lock, which the caller holds until the process exits.
pub fn remove_unfinished() -> MutexGuard<'static, Vec<PathBuf>> {
    let mut list = unfinished();
    for path in list.drain(..) {
        // Already gone is fine; nothing else can be done about a failure on the way out.
        let _ = std::fs::remove_file(&path);
    }
    list
}

/// Takes a temporary file off the list when its write ends, however it ends.
struct Listed(PathBuf);

impl Drop for Listed {
    fn drop(&mut self) {
        unfinished().retain(|path| *path != self.0);
    }
}

pub fn write_atomically<E: From<io::Error>>(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> Result<(), E>,
) -> Result<(), E> {
    let folder = match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    };
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let temporary = {
        let mut list = unfinished();
        let temporary = tempfile::Builder::new()
            .prefix(&format!(".{name}."))
            .suffix(".tmp")
            .tempfile_in(folder)?;
        list.push(temporary.path().to_owned());
        temporary
    };
    let _listed = Listed(temporary.path().to_owned());
    let mut out = BufWriter::new(temporary);
    write(&mut out)?;
    let temporary = out.into_inner().map_err(io::IntoInnerError::into_error)?;
    // The temporary file is private (0600); the result keeps the permissions of the file it
    // replaces, or gets the usual rw-r--r-- of a new file.
    let permissions = match std::fs::metadata(path) {
        Ok(existing) => existing.permissions(),
        Err(_) => new_file_permissions(temporary.as_file())?,
    };
    temporary.as_file().set_permissions(permissions)?;
    temporary.as_file().sync_all()?;
    // Renamed under the lock: a signal handler in `remove_unfinished` either deletes the
    // temporary before this or finds it already renamed, never a half-renamed state.
    let list = unfinished();
    if !list.iter().any(|listed| listed == temporary.path()) {
        return Err(io::Error::new(io::ErrorKind::Interrupted, "the program is stopping").into());
    }
    temporary.persist(path).map_err(|error| error.error)?;
    drop(list);
    Ok(())
}

#[cfg(unix)]
fn new_file_permissions(_: &std::fs::File) -> io::Result<std::fs::Permissions> {
    use std::os::unix::fs::PermissionsExt as _;
    Ok(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn new_file_permissions(file: &std::fs::File) -> io::Result<std::fs::Permissions> {
    Ok(file.metadata()?.permissions())
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt as _;

    #[test]
    fn new_files_are_readable_by_others_and_replaced_files_keep_their_mode() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("scene.json");
        let write = |text: &'static str| {
            write_atomically::<io::Error>(&path, |out| out.write_all(text.as_bytes()))
        };
        write("one").unwrap();
        assert_eq!(
            std::fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o644
        );
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o600)).unwrap();
        write("two").unwrap();
        assert_eq!(
            std::fs::metadata(&path).unwrap().permissions().mode() & 0o777,
            0o600
        );
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
    }
}
