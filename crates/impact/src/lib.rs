//! `impact`: axisymmetric Lagrangian finite elements of a viscous droplet hitting a rigid
//! substrate, coupled to heat conduction with solidification, with automatic remeshing; the
//! reduced models beside it and the choice between them (README, "impact").
#![allow(non_snake_case)]
// the result line is one serde_json::json! object with many keys
#![recursion_limit = "256"]

pub mod accuracy;
pub mod droplet;
pub mod fe;
pub mod io;
pub mod numerics;
pub mod physics;
pub mod remesh;
pub mod run;
