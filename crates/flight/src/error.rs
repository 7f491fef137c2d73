//! Errors of the flight stage and the exit codes the binaries map them to.
//!
//! The one table of exit codes of `flight`, `impact` and `pipeline` (README, "Exit codes"; each
//! row is tested for each binary in its crate's `tests/exit_codes.rs`):
//!
//! | code | meaning |
//! |------|---------|
//! | 0 | success |
//! | 1 | I/O failure: an input file missing or unreadable (or a directory), an output that cannot be written |
//! | 2 | invalid input: a field out of range, a malformed file, an unknown key; nothing is written |
//! | 3 | numerical failure: the solver could not continue (no convergence, NaN, step budget); the last good state is reported |
//! | 130 | interrupted (SIGINT, SIGTERM): every line and file written is complete |
//!
//! It also holds the accepted ranges that the binaries share for the same quantity.

use std::fmt;

/// Exit code for invalid input.
pub const EXIT_INPUT: i32 = 2;
/// Exit code for a numerical failure.
pub const EXIT_NUMERICS: i32 = 3;
/// Exit code for an I/O failure.
pub const EXIT_IO: i32 = 1;
/// Exit code after SIGINT or SIGTERM (128 + SIGINT).
pub const EXIT_INTERRUPTED: i32 = 130;

/// The exit-code table as the binaries' `--help` shows it.
pub const EXIT_CODES_HELP: &str = "Exit codes (the same for flight, impact and pipeline):
  0    success
  1    I/O failure: an input file missing or unreadable (or a directory), an output that cannot be written
  2    invalid input: a field out of range, a malformed file, an unknown key; nothing is written
  3    numerical failure: the solver could not continue; the last good state is reported
  130  interrupted (SIGINT, SIGTERM): every line and file written is complete";

/// Lowest temperature any input may have (K): injection, surroundings, gas, substrate, particle.
/// Below it a slip of unit is the likelier cause (25 given in °C, for 298 K); the coldest
/// surroundings of a spray booth are well above it.
pub const MIN_TEMPERATURE_K: f64 = 200.0;
/// Highest temperature of a gas or of the surroundings (K): the hottest plasma jets' cores.
pub const MAX_GAS_TEMPERATURE_K: f64 = 2e4;

#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A field has a value outside its accepted range (or of the wrong kind).
    Field {
        /// Where the field came from (file name, `--flag`, or `scene`).
        source: String,
        /// The field name, as the user spells it.
        field: String,
        /// What was found.
        found: String,
        /// The accepted range or form.
        accepted: String,
    },
    /// A file could not be parsed at all.
    Parse { source: String, message: String },
    /// A file could not be read or written.
    Io { path: String, message: String },
    /// The solver could not continue.
    Numerics { message: String },
}

impl Error {
    pub fn field(
        source: impl Into<String>,
        field: impl Into<String>,
        found: impl fmt::Display,
        accepted: impl Into<String>,
    ) -> Self {
        Error::Field {
            source: source.into(),
            field: field.into(),
            found: found.to_string(),
            accepted: accepted.into(),
        }
    }

    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Field { .. } | Error::Parse { .. } => EXIT_INPUT,
            Error::Io { .. } => EXIT_IO,
            Error::Numerics { .. } => EXIT_NUMERICS,
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Field {
                source,
                field,
                found,
                accepted,
            } => write!(
                f,
                "{source}: field `{field}` = {found}: accepted {accepted}"
            ),
            Error::Parse { source, message } => write!(f, "{source}: {message}"),
            Error::Io { path, message } => write!(f, "{path}: {message}"),
            Error::Numerics { message } => write!(f, "numerical failure: {message}"),
        }
    }
}

impl std::error::Error for Error {}

pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and within `[lo, hi]`; the error names `field`.
pub fn check_range(source: &str, field: &str, value: f64, lo: f64, hi: f64) -> Result<()> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(())
    } else {
        Err(Error::field(
            source,
            field,
            value,
            format!("a finite number in [{lo:e}, {hi:e}]"),
        ))
    }
}
