//! Opening a file to read: only regular files, each with its length, so that the readers stop
//! where the format says the data ends and never reserve more than the file can hold.
//!
//! A FIFO, a device or a directory passed by mistake would otherwise block, grow without end
//! (`/dev/zero`) or fail with an unhelpful message.

use std::fs::File;
use std::io;
use std::path::Path;

/// Why a path could not be opened for reading.
pub(crate) enum OpenError {
    Io(io::Error),
    /// The path exists but is not a regular file; says what it is ("a directory").
    NotAFile(&'static str),
}

/// Opens `path` (following symbolic links) if it is a regular file, with its length in bytes.
/// The type is checked before opening, since opening a FIFO blocks until someone writes to it.
pub(crate) fn open_regular_file(path: &Path) -> Result<(File, u64), OpenError> {
    let metadata = std::fs::metadata(path).map_err(OpenError::Io)?;
    if !metadata.is_file() {
        return Err(OpenError::NotAFile(describe(&metadata.file_type())));
    }
    let file = File::open(path).map_err(OpenError::Io)?;
    // The path may have been replaced between the two looks; the open file is what counts.
    let metadata = file.metadata().map_err(OpenError::Io)?;
    if !metadata.is_file() {
        return Err(OpenError::NotAFile(describe(&metadata.file_type())));
    }
    Ok((file, metadata.len()))
}

fn describe(file_type: &std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if file_type.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if file_type.is_socket() {
            return "a socket";
        }
        if file_type.is_block_device() || file_type.is_char_device() {
            return "a device";
        }
    }
    if file_type.is_dir() {
        "a directory"
    } else {
        "a special file"
    }
}
