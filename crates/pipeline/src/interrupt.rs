//! Interruption (SIGINT, SIGTERM) without truncated output: `flight::interrupt`, with the
//! pipeline's message. A scene's files are written while `writing()` is held, so an abrupt stop
//! cannot leave a scene directory half written (some frames, no summary).

pub use flight::error::EXIT_INTERRUPTED as INTERRUPTED;
pub use flight::interrupt::writing;

/// Installs the handler (once per process; later calls are ignored).
pub fn install() {
    flight::interrupt::install("pipeline: interrupted; every file and line written is complete");
}
