//! Convergence of ξ and t_s for the reference case (n = 1 of Table III, isothermal, sticking
//! contact) over mesh size and step size (Courant number):
//! `cargo run --release -p impact --example convergence -- OUT.csv [quick]`
//! Each row: mesh size d/N, Courant C, ξ, ξ_contact, t_s, volume error, energy closure, steps,
//! remeshes, wall time (s).

use impact::model::Physics;
use impact::solver::{initial_droplet, run, Numerics};
use std::io::Write;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let out = args
        .get(1)
        .cloned()
        .unwrap_or_else(|| "impact-convergence.csv".into());
    let quick = args.iter().any(|a| a == "quick");
    let phys = Physics {
        friction: 10.0,
        ..Physics::default()
    };
    let sizes: &[f64] = if quick {
        &[12.0, 16.0]
    } else {
        &[12.0, 16.0, 24.0, 32.0, 48.0]
    };
    let courants: &[f64] = if quick { &[0.2] } else { &[0.4, 0.2, 0.1] };
    let mut csv = String::from("cells_per_diameter,courant,xi,xi_contact,t_spread_s,volume_rel_error,energy_closure,steps,remeshes,wall_s,status\n");
    for &n in sizes {
        for &c in courants {
            let num = Numerics {
                mesh_size_over_d: 1.0 / n,
                courant: c,
                ..Numerics::default()
            };
            let t0 = std::time::Instant::now();
            let d =
                initial_droplet(20e-6, 180.0, &|_, _| 3400.0, phys.density_kg_m3, &num).unwrap();
            let row = match run(d, 20e-6, &phys, &num, Some(3400.0), 0) {
                Ok(o) => format!(
                    "{n},{c},{:.5},{:.5},{:.4e},{:.3e},{:.3e},{},{},{:.2},ok\n",
                    o.xi,
                    o.xi_contact,
                    o.t_spread_s,
                    o.volume_rel_error,
                    o.budget.closure_rel_error(),
                    o.steps,
                    o.remeshes,
                    t0.elapsed().as_secs_f64()
                ),
                Err(f) => format!(
                    "{n},{c},,,,,,,,{:.2},failed: {}\n",
                    t0.elapsed().as_secs_f64(),
                    f.message.replace(',', ";")
                ),
            };
            eprint!("{row}");
            csv.push_str(&row);
        }
    }
    let tmp = format!("{out}.tmp");
    std::fs::File::create(&tmp)
        .and_then(|mut f| f.write_all(csv.as_bytes()))
        .expect("write");
    std::fs::rename(&tmp, &out).expect("rename");
}
