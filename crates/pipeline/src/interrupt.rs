//! Interruption (SIGINT, SIGTERM) without truncated output: `flight::interrupt`, with the
//! pipeline's message. A scene's files and its line on stdout are written while `writing()` is
//! held (`run::execute_announcing`), so an abrupt stop cannot leave a scene half written, nor
//! a finished scene without its line; the message counts the scenes finished.

use std::sync::atomic::{AtomicUsize, Ordering};

pub use flight::error::EXIT_INTERRUPTED as INTERRUPTED;
pub use flight::interrupt::writing;

static FINISHED: AtomicUsize = AtomicUsize::new(0);
static PARTICLES: AtomicUsize = AtomicUsize::new(0);

/// Counts a population particle whose row is written; called while `writing()` is held.
pub fn particle_finished() {
    PARTICLES.fetch_add(1, Ordering::SeqCst);
}

/// Counts a scene whose files (and line) are all written; called while `writing()` is held.
pub fn scene_finished() {
    FINISHED.fetch_add(1, Ordering::SeqCst);
}

/// Installs the handler (once per process; later calls are ignored).
pub fn install() {
    flight::interrupt::install(|| {
        let n = FINISHED.load(Ordering::SeqCst);
        let p = PARTICLES.load(Ordering::SeqCst);
        if p > 0 {
            return format!("pipeline: interrupted; {p} particle row(s) written in this run, each whole; rerun the same command to go on from there");
        }
        format!("pipeline: interrupted; {n} scene(s) finished in this run, each with all its files (and its line); a scene in progress left nothing")
    });
}
