//! `pipeline`: runs the flight and impact stages on scenes and writes what a user looks at:
//! VTK time series for ParaView/pyvista (`vtk`), charts (`plot`) and drawings of the r-z
//! section (`sections`: meshes; `fields`: nodal fields).
#![allow(non_snake_case)]

pub mod example;
pub mod fields;
pub mod interrupt;
pub mod plot;
pub mod population;
pub mod run;
pub mod sections;
pub mod sweep;
pub mod views;
pub mod vtk;
