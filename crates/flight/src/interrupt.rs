//! Interruption (SIGINT, SIGTERM) without truncated output, shared by the three binaries.
//!
//! Every file is written under a temporary name and renamed, so a reader never sees a partial
//! file, and every result line is written whole while a guard is held: the handler waits until
//! no writer holds it (writers share it, the handler takes it exclusively), then exits with
//! `EXIT_INTERRUPTED`. A computation in progress is abandoned at once: its results have not been
//! written yet. So the output ends on a complete line or file, or on none.

use std::sync::{RwLock, RwLockReadGuard};

static WRITING: RwLock<()> = RwLock::new(());

/// Installs the handler (once per process; later calls are ignored). `message()` goes to
/// stderr on interruption, after every write in progress has finished (so it can say what was
/// written). `writing()` must not be taken twice by one thread (the lock is not re-entrant).
pub fn install(message: fn() -> String) {
    let _ = ctrlc::set_handler(move || {
        let _all_written = WRITING.write();
        eprintln!("{}", message());
        std::process::exit(crate::error::EXIT_INTERRUPTED);
    });
}

/// Held while a line or a file is written: an interruption waits for it.
pub fn writing() -> RwLockReadGuard<'static, ()> {
    WRITING.read().unwrap_or_else(|e| e.into_inner())
}
