//! # The penalty factors inside their working range leave ξ where it is
//!
//! Source: the penalty studies (`cargo run --release -p impact --example convergence --
//! penalty|contact OUT.csv`, data/studies/impact-penalty.csv, impact-contact.csv; README "Where
//! the methods fail"). Two penalties enforce constraints approximately:
//! - the volumetric penalty κ = k μ on the element-mean divergence (incompressibility): too weak
//!   loses volume, too strong ill-conditions the flow system; over k = 1e3-1e9 the study's ξ lies
//!   within 0.24 % of the default k = 1e7 (1e3: +0.233 %, 1e9: +0.022 %; under backward Euler at
//!   C = 0.2, +0.185 % and +0.034 %: the weak penalty's ξ is the same, 3.2711 against 3.2719,
//!   and the default's fell by the 6.6e-4 of backward Euler's step error);
//! - the contact penalty k_n, a factor times the contact dof's diagonal: too weak misses the
//!   prescribed wall velocity; too strong changes nothing but the round-off, since it enters
//!   only that diagonal (1e12 against the default 1e4: ξ +1.6e-4 in the study, 6e-5 under
//!   backward Euler).
//!
//! Case: n = 1 of Table III, isothermal (20 µm, 180 m/s, 3400 K), default numerics otherwise.
//! Asserted: |ξ(k)/ξ(1e7) − 1| ≤ 0.3 % at k = 1e3 and 1e9 (the study's largest move rounded
//! up); |ξ(k_n = 1e12)/ξ(1e4) − 1| ≤ 3e-4: the round-off spread of the default's ξ, which a
//! change of the inverse isoparametric map's last bits moved by 1.3e-4 (docs/studies.md, "Time
//! scheme of the flow"), and the study's 1.6e-4.
//! What fails it: a penalty whose effect on ξ grows with its size. Breakage tried: the penalty on
//! the whole in-element divergence (the grad-div term at κ in place of γ = 100 μ: P2 velocities
//! lock), and the κ = 1e9 run no longer spreads (the test fails).

use impact::io::particle::Particle;
use impact::numerics::Numerics;
use impact::physics::model::Physics;

/// The bound on ξ over the volumetric penalty range 1e3-1e9 (measured +0.233 % at 1e3).
const VOLUMETRIC_BAND: f64 = 3e-3;
/// The bound on ξ for the contact penalty at 1e12 (measured 1.6e-4; the default's round-off
/// spread 1.3e-4).
const CONTACT_BAND: f64 = 3e-4;

fn xi(num: Numerics) -> f64 {
    let phys = Physics::default();
    Particle::uniform(20e-6, 180.0, 3400.0)
        .solve(&phys, &num, true, 0)
        .unwrap_or_else(|m| panic!("{m}"))
        .xi
}

#[test]
fn volumetric_penalty_1e3_to_1e9_and_contact_penalty_1e12_keep_xi_of_the_default() {
    let base = Numerics::default();
    assert_eq!(
        (base.penalty_factor, base.contact_factor),
        (1e7, 1e4),
        "the defaults this test is written about"
    );
    let variants = [
        ("default", base),
        (
            "penalty 1e3",
            Numerics {
                penalty_factor: 1e3,
                ..base
            },
        ),
        (
            "penalty 1e9",
            Numerics {
                penalty_factor: 1e9,
                ..base
            },
        ),
        (
            "contact 1e12",
            Numerics {
                contact_factor: 1e12,
                ..base
            },
        ),
    ];
    let xis: Vec<(&str, f64)> = std::thread::scope(|s| {
        let handles: Vec<_> = variants
            .iter()
            .map(|&(name, num)| s.spawn(move || (name, xi(num))))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let reference = xis[0].1;
    for &(name, x) in &xis[1..] {
        let moved = x / reference - 1.0;
        eprintln!("{name}: ξ = {x:.6} ({moved:+.2e} from the default's {reference:.6})");
        let band = if name.starts_with("contact") {
            CONTACT_BAND
        } else {
            VOLUMETRIC_BAND
        };
        assert!(moved.abs() <= band, "{name}: ξ = {x}, default {reference}");
    }
}
