//! Checks on a command's output path, made before any work: its extension names a format the
//! command writes, and it is none of the files the command reads. Files are compared as files
//! (device and inode on Unix), so a hard link, a symbolic link or another spelling of an input's
//! path is refused too.

use std::path::Path;

/// Refuses `out` unless its extension (any case) is one of `extensions`, listed in the message.
pub fn require_extension(out: &Path, extensions: &[&str], what: &str) -> anyhow::Result<()> {
    let extension = out
        .extension()
        .map(|extension| extension.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if extensions.contains(&extension.as_str()) {
        return Ok(());
    }
    let listed: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    anyhow::bail!(
        "--out {}: {what} is written only as {}; give a path with that extension",
        out.display(),
        listed.join(" or ")
    )
}

/// Refuses `out` when it is the same file as `input`, which the command reads as `role`.
pub fn refuse_input(out: &Path, input: &Path, role: &str) -> anyhow::Result<()> {
    // An error means one of them does not exist, so writing `out` replaces nothing read.
    if same_file::is_same_file(out, input).unwrap_or(false) {
        anyhow::bail!(
            "--out {} is {role} {} that this command reads; writing it would destroy the input, choose another --out path",
            out.display(),
            input.display()
        );
    }
    Ok(())
}
