//! What Ctrl+C, SIGTERM or SIGHUP (terminal closed) does to a running command: the temporary
//! files of unfinished atomic writes are deleted, so the output folder holds the old file and
//! nothing else, and then the process dies of the signal as it would have without a handler, so
//! that the shell or script that started it sees the interruption (exit status 130 for Ctrl+C).
//!
//! With signal-hook: its iterator turns the signal into a message for an ordinary thread, which
//! may then take locks and delete files (a signal handler itself may not), and it can re-raise
//! the signal with its default action. Its low-level part is already in the tree.

/// Starts the thread that waits for the signals; commands run as before until one arrives.
#[cfg(unix)]
pub fn remove_unfinished_writes_on_stop() -> anyhow::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new()
        .name("stop signals".to_owned())
        .spawn(move || {
            if let Some(signal) = signals.forever().next() {
                // Held until the process is gone, so that no write renames its file into place.
                let _writes_stopped = cagefree_core::io::remove_unfinished();
                let _ = signal_hook::low_level::emulate_default_handler(signal);
                // Not reached for these signals, whose default action ends the process.
                std::process::exit(128 + signal);
            }
        })?;
    Ok(())
}

/// Not handled on Windows, which has no such signals: a console Ctrl+C there ends the process
/// at once and can leave a temporary file.
#[cfg(not(unix))]
pub fn remove_unfinished_writes_on_stop() -> anyhow::Result<()> {
    Ok(())
}
