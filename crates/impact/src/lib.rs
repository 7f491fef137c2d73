//! `impact`: axisymmetric Lagrangian finite elements of a viscous droplet hitting a rigid
//! substrate, coupled to heat conduction with solidification, with automatic remeshing; the
//! reduced models beside it and the choice between them (README, "impact").
#![allow(non_snake_case)]
// the result line is one serde_json::json! object with many keys
#![recursion_limit = "256"]

pub mod budget;
pub mod coupling;
pub mod droplet;
pub mod fem;
pub mod flow;
pub mod frames;
pub mod heat;
pub mod linsys;
pub mod mesh;
pub mod model;
pub mod momentum;
pub mod numerics;
pub mod outline;
pub mod output;
pub mod particle;
pub mod problem;
pub mod record;
pub mod reduced;
pub mod regrid;
pub mod remesh;
pub mod scene;
pub mod shape;
pub mod sheet;
pub mod solver;
pub mod substrate;
pub mod surface;
pub mod trace;
