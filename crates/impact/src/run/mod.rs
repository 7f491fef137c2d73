//! One impact run: the loop with its step control, guards and policies (`solver`), one flow step
//! with contact (`momentum`) and its time scheme (`flow_scheme`), what it gives back (`outcome`), heat and the staggered step (`coupling`), what every piece of a
//! step takes (`problem`), the snapshots (`frames`) and the developer log (`trace`). The part
//! that changes with how a run is driven.

pub mod coupling;
pub mod flow_scheme;
pub(crate) mod frames;
pub mod momentum;
pub mod outcome;
pub(crate) mod problem;
pub mod solver;
pub(crate) mod trace;
