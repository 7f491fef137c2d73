//! `impact`: axisymmetric Lagrangian finite elements of a viscous droplet hitting a rigid
//! substrate (in development; see README for what exists).
#![allow(non_snake_case)]
// the result line is one serde_json::json! object with many keys
#![recursion_limit = "256"]

pub mod fem;
pub mod flow;
pub mod frames;
pub mod heat;
pub mod linsys;
pub mod mesh;
pub mod model;
pub mod particle;
pub mod reduced;
pub mod remesh;
pub mod scene;
pub mod shape;
pub mod solver;
pub mod substrate;
pub mod surface;
