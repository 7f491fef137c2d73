//! Frames of a run: the droplet at one time as the result line's JSON.

use crate::droplet::{element_viscosity, Droplet};
use crate::model::Physics;

/// One snapshot as `impact --frames` prints it (and `pipeline vtk` reads it): nodes (m), P2
/// triangles (corners, then the mid-edge nodes of edges 0-1, 1-2, 2-0), nodal velocity (m/s),
/// temperature (K) and contact flags, the element viscosity the solver used (Pa s), the
/// unmelted marker and the solidification time per node (s, null while molten), and the
/// melting range (K) from which readers derive the liquid fraction.
pub fn frame_json(d: &Droplet, phys: &Physics, isothermal: Option<f64>) -> serde_json::Value {
    serde_json::json!({
        "t_s": d.t,
        "nodes_m": d.mesh.x,
        "triangles_p2": d.mesh.tri,
        "velocity_m_s": d.v,
        "temperature_K": d.temperature,
        "in_contact": d.in_contact,
        "viscosity_Pa_s": element_viscosity(d, phys, isothermal),
        "unmelted": d.unmelted,
        "solidification_time_s": d.solidified_s,
        "solidus_K": phys.solidus_K,
        "liquidus_K": phys.liquidus_K,
    })
}
