//! Shared by the `impact` tests: the CLI runs and the free-drop oscillation's initial state.
#![allow(dead_code)]

use std::process::{Command, Stdio};

/// Runs the `impact` binary from the repository root (scene paths as in the README), stdin
/// empty: exit code, stdout, stderr.
pub fn impact_binary(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_impact"))
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .args(args)
        .stdin(Stdio::null())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// Runs the `impact` binary in `dir` (the test's working directory when None) with `stdin`
/// written to its standard input: exit code, stdout, stderr.
pub fn impact_piped(
    dir: Option<&std::path::Path>,
    args: &[&str],
    stdin: &str,
) -> (i32, String, String) {
    use std::io::Write;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_impact"));
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    let mut child = cmd
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(stdin.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// The profile line flight writes for `case` in the shipped Ar–H2 plasma (in-process).
pub fn flight_line(case: &flight::run::Case) -> String {
    flight::run::run_case(
        case,
        &flight::plasma::PlasmaTable::ar_h2(),
        &[],
        serde_json::Value::Null,
    )
    .unwrap()
    .to_json_line()
}

/// A drop of radius `radius_m` at rest, free of the substrate (centre 20 µm above it), at
/// 3400 K, its surface deformed to r = R(1 + ε P₂(cos θ)), the mass matrices of the deformed
/// mesh (the l = 2 oscillation of `drop_oscillation_lamb.rs` and
/// `flow_scheme_converges_at_its_order.rs`).
pub fn l2_deformed_drop(
    radius_m: f64,
    eps: f64,
    phys: &impact::physics::model::Physics,
    num: &impact::numerics::Numerics,
) -> impact::droplet::Droplet {
    let mut d = impact::droplet::initial_droplet(
        2.0 * radius_m,
        0.0,
        &|_, _| 3400.0,
        &phys.material(),
        num,
    )
    .unwrap();
    let zc = radius_m + 20e-6;
    for p in d.mesh.x.iter_mut() {
        let (r, z) = (p[0], p[1] - radius_m);
        let rho = r.hypot(z);
        let c = if rho > 0.0 { z / rho } else { 1.0 };
        let s = 1.0 + eps * 0.5 * (3.0 * c * c - 1.0);
        *p = [r * s, zc + z * s];
    }
    d.in_contact.iter_mut().for_each(|c| *c = false);
    let (mass, ref_dv) = impact::droplet::mass_with_density(&d.mesh, &d.density_q).unwrap();
    (d.mass, d.ref_dv) = (std::sync::Arc::new(mass), ref_dv);
    d
}
