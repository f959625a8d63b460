//! A private runtime folder for processes started without `XDG_RUNTIME_DIR` (CI, ssh,
//! containers).
//!
//! Mesa's Vulkan device-selection layer looks for a Wayland display whenever a Vulkan instance
//! starts, and libwayland prints `error: XDG_RUNTIME_DIR is invalid or not set in the
//! environment.` when the variable is unset or not an absolute path: errors that are not errors,
//! in the log of every command that renders or benchmarks, even one that succeeds. With an empty
//! folder of its own the probe finds no display and says nothing, as on a desktop without
//! Wayland; an absolute `WAYLAND_DISPLAY` is still found.

use std::path::Path;

use tempfile::TempDir;

/// When `XDG_RUNTIME_DIR` is unset or not absolute, sets it to a new folder only this user can
/// enter (0700, as the XDG base directory specification asks), removed when the returned guard
/// drops. `None` when the variable is usable, or when no folder could be made (then the noise
/// stays, nothing fails).
///
/// # Safety
///
/// Changes the process environment, which another thread may be reading: call it before any
/// thread is started, first thing in `main`.
pub unsafe fn provide_runtime_dir() -> Option<TempDir> {
    let usable =
        std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|dir| Path::new(&dir).is_absolute());
    if usable {
        return None;
    }
    let dir = private_folder().ok()?;
    // SAFETY: the caller guarantees that no other thread exists.
    unsafe { std::env::set_var("XDG_RUNTIME_DIR", dir.path()) };
    Some(dir)
}

fn private_folder() -> std::io::Result<TempDir> {
    let mut builder = tempfile::Builder::new();
    builder.prefix("cagefree-runtime-");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt as _;
        builder.permissions(std::fs::Permissions::from_mode(0o700));
    }
    builder.tempdir()
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt as _;

    #[test]
    fn the_folder_is_private_and_removed_with_its_guard() {
        let dir = private_folder().unwrap();
        let path = dir.path().to_path_buf();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode();
        assert_eq!(mode & 0o777, 0o700);
        drop(dir);
        assert!(!path.exists());
    }
}
