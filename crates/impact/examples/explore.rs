//! Exploration run of the reference case (n = 1, isothermal): `cargo run --release -p impact --example explore -- [mesh_size_over_d]`
use impact::droplet::initial_droplet;
use impact::numerics::Numerics;
use impact::physics::model::Physics;
use impact::run::solver::run;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut num = Numerics::default();
    if let Some(h) = args.get(1) {
        num.mesh_size_over_d = h.parse().unwrap();
    }
    if let Some(s) = args.get(2) {
        num.max_steps = s.parse().unwrap();
    }
    let mut phys = Physics::default();
    // overrides from the environment: NAME=value sets the field when given
    let set = |name: &str, field: &mut f64| {
        if let Ok(v) = std::env::var(name) {
            *field = v.parse().unwrap_or_else(|_| panic!("{name}: not a number"));
        }
    };
    if let Ok(v) = std::env::var("FRICTION") {
        phys.wall = impact::physics::model::Wall::parse(&v).unwrap();
    }
    set("SIGMA", &mut phys.surface_tension_N_m);
    set("PENALTY", &mut num.penalty_factor);
    set("CONTACT", &mut num.contact_factor);
    set("REMESH_ANGLE", &mut num.remesh_angle_deg);
    set("COURANT", &mut num.courant);
    set("GAP", &mut num.contact_gap_over_d);
    set("POCKET", &mut num.pocket_height_over_d);
    set("ELEMENTS_ACROSS", &mut num.elements_across);
    set("MIN_SIZE", &mut num.min_size_over_d);
    set("GRAD_DIV", &mut num.grad_div_factor);
    if let Ok(v) = std::env::var("CONTACT_ITERATIONS") {
        num.max_contact_iterations = v.parse().unwrap();
    }
    num.trace = std::env::var_os("IMPACT_DEBUG").is_some();
    num.remesh_on_touchdown = std::env::var_os("NO_TOUCHDOWN_REMESH").is_none();
    num.transfer_by_projection = std::env::var_os("IMPACT_INTERPOLATE").is_none();
    let d = 20e-6;
    let drop = initial_droplet(d, 180.0, &|_, _| 3400.0, &phys.material(), &num).unwrap();
    eprintln!(
        "nodes {} elements {}",
        drop.mesh.x.len(),
        drop.mesh.tri.len()
    );
    let t0 = std::time::Instant::now();
    match run(drop, d, &phys, &num, Some(3400.0), 0) {
        Ok(o) => {
            eprintln!(
                "xi {:.4} xi_c {:.4} t {:.3e} steps {} rejected {} remeshes {} vol {:.2e} maxremesh {:.2e} restored {:.2e} closure {:.3e} wall {:.1}s elements {}",
                o.xi, o.xi_contact, o.t_spread_s, o.stats.steps, o.stats.rejected_steps, o.stats.remeshes, o.stats.volume_rel_error, o.stats.max_remesh_volume_change, o.stats.volume_restored_rel, o.stats.energy_budget.closure_rel_error(), t0.elapsed().as_secs_f64(), o.droplet.mesh.tri.len()
            );
            eprintln!("{:?}", o.stats.energy_budget);
            dump(&o.droplet);
            for h in o
                .xi_history
                .iter()
                .step_by((o.xi_history.len() / 20).max(1))
            {
                eprintln!("  t {:.3e} xi {:.4}", h[0], h[1]);
            }
        }
        Err(f) => {
            eprintln!(
                "FAILED at t = {:.3e}: {} (wall {:.1}s)",
                f.last_good.t,
                f.message,
                t0.elapsed().as_secs_f64()
            );
            dump(&f.last_good);
        }
    }
}

fn dump(d: &impact::droplet::Droplet) {
    let tri: Vec<[usize; 6]> = d.mesh.tri.clone();
    let doc =
        serde_json::json!({"t": d.t, "x": d.mesh.x, "tri": tri, "v": d.v, "contact": d.in_contact});
    std::fs::write(
        std::env::var("DUMP").unwrap_or("/tmp/impact-dump.json".into()),
        doc.to_string(),
    )
    .unwrap();
}
