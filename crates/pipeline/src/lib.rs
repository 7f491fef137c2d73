//! `pipeline`: runs the flight and impact stages on scenes and writes what a user looks at:
//! VTK time series for ParaView/pyvista (`vtk`).
#![allow(non_snake_case)]

pub mod vtk;
