//! # The unmelted marker keeps the core's mass through a whole impact's remeshing
//!
//! Source: the marker is a material property (Section 4.3: unmelted material is "the respective
//! region" of the droplet), so in the Lagrangian motion its mass is fixed; only the remesh
//! transfers can change it (`solver::marked_by_mass` keeps it to one node's mass per remesh).
//! Case: a two-layer 20 µm particle (molten shell of half the volume at 3400 K over a core at
//! 2800 K), isothermal (the core flows like the shell, the hardest case for a marker: it is
//! sheared into the lamella), coarse mesh d/12, to the end of spreading (~40 remeshes).
//! Tolerances: marked mass (core plus stray) equal to the initial within 2 % of the droplet
//! (a node of the d/12 mesh carries ~0.2 %; half a node per remesh, unbiased, over ~40 remeshes
//! gives ~1 %); the nearest-node transfer it replaced lost 10-40 % of the core in the Table IV
//! cases. The core must be one body: stray marker below 5 % of the droplet.

use impact::droplet::nodal_masses;
use impact::io::particle::{simulate, Particle};
use impact::io::scene::Settings;

#[test]
fn two_layer_core_mass_is_kept_to_two_percent_through_remeshing() {
    let settings = Settings {
        isothermal: true,
        mesh_size_over_d: Some(1.0 / 12.0),
        ..Settings::default()
    };
    let p = Particle::two_layer(20e-6, 180.0, 3400.0, 0.5, 2800.0);
    let (line, failed) = simulate(&p, &settings.prepare().unwrap(), &[]);
    assert!(failed.is_none(), "{failed:?}");
    let fem = line
        .outcome
        .result()
        .and_then(|r| r.fem())
        .expect("a finite-element run");
    let core = fem.unmelted_core.expect("a solid core");
    let marked = core.volume_fraction + core.stray_volume_fraction;
    // the initial marker: nodes below the solidus at t = 0, by nodal mass
    let d0 = p
        .droplet(
            &settings.prepare().unwrap().physics(&p),
            &settings.numerics(),
        )
        .unwrap();
    let m = nodal_masses(&d0);
    let solid: f64 = m
        .iter()
        .zip(d0.thermal.temperature_K())
        .filter(|(_, t)| **t < 2880.0)
        .map(|(m, _)| m)
        .sum();
    let initial = solid / m.iter().sum::<f64>();
    assert!((initial - 0.5).abs() < 0.05, "{initial}");
    assert!(fem.stats.remeshes > 10, "{}", fem.stats.remeshes);
    assert!(
        (marked - initial).abs() < 0.02,
        "marked {marked} against {initial} at impact"
    );
    assert!(core.stray_volume_fraction < 0.05, "{core:?}");
}
