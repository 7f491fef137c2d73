//! What goes in and comes out: the settings and scene files (`scene`), one particle from
//! settings or a flight profile to its result (`particle`), the typed result line (`output`) and
//! the frames it carries (`record`). The part that changes with the schemas.

pub mod output;
pub mod particle;
pub mod prediction;
pub mod record;
pub mod scene;
