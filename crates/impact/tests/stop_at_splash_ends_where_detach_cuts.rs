//! # `--sheet stop-at-splash` ends the run where `detach` would cut its first free sheet
//!
//! Source: the sheet policy (`run::solver`, `SheetAction`): up to the first free sheet the two
//! policies take the same steps. The stopped run reports the sheet (the line's
//! `fragmentation.flagged`) and has cut nothing off (`splash` none); the detaching run, given
//! the stopped run's step count as its budget, runs out of it at that same time, its last good
//! state the droplet with the sheet cut off.
//! Case: a 20 µm melt at 3400 K and 180 m/s meshed at d/12, carrying from the start a flange
//! 50 nm thick and 2 µm long round its equator: a free film thinner than the 100 nm rupture
//! thickness over more than 10 of it, moving at 180 m/s against its Taylor–Culick speed of
//! 42 m/s (`remesh::sheet::detect_sheet`). The policy acts after the first step. A droplet
//! built with its sheet makes the case independent of whether a run's rim happens to shed one
//! (a spreading melt's first free sheet comes hundreds of steps in, at a time that moves with
//! the round-off of the remeshes).
//! Tolerances: none on the times (the same arithmetic up to the sheet); the volume booked as
//! cut off is the flange's but for the film near its root and tip that the resampled outline
//! keeps (measured 0.85 of the flange): between 0.7 and 1.

use impact::droplet::{droplet_on_mesh, Droplet};
use impact::fe::mesh::{Mesh, Outline, Side};
use impact::numerics::{Numerics, SheetAction};
use impact::physics::model::Physics;
use impact::run::solver::run;
use std::f64::consts::{FRAC_PI_2, PI};

const DIAMETER_M: f64 = 20e-6;
const SPEED_M_S: f64 = 180.0;
const TEMPERATURE_K: f64 = 3400.0;
const FLANGE_THICKNESS_M: f64 = 50e-9;
const FLANGE_LENGTH_M: f64 = 2e-6;

/// An outline under construction: points counter-clockwise with their segments' midpoints.
#[derive(Default)]
struct Builder {
    outline: Vec<([f64; 2], [f64; 2], Side)>,
}

impl Builder {
    /// The sphere's meridian (centre (0, R)) from angle `from` to `to`, at the spacing `size(z)`.
    fn arc(&mut self, from: f64, to: f64, size: &dyn Fn(f64) -> f64) {
        let radius = 0.5 * DIAMETER_M;
        let on_arc = |a: f64| [(radius * a.cos()).max(0.0), radius + radius * a.sin()];
        let mut angles = vec![from];
        while *angles.last().unwrap() < to {
            let a = *angles.last().unwrap();
            angles.push(a + size(on_arc(a)[1]) / radius);
        }
        let n = angles.len() - 1;
        let stretch = (to - from) / (angles[n] - from);
        let angles: Vec<f64> = angles.iter().map(|a| from + (a - from) * stretch).collect();
        for k in 0..n {
            let mut p = on_arc(angles[k]);
            if angles[k] == -FRAC_PI_2 {
                p[0] = 0.0;
            }
            let m = on_arc(0.5 * (angles[k] + angles[k + 1]));
            self.outline.push((p, m, Side::Surface));
        }
    }

    /// The straight segment from `a` towards `b` (b is the next piece's first point), at most
    /// `step` long per segment.
    fn line(&mut self, a: [f64; 2], b: [f64; 2], step: f64, side: Side) {
        let m = ((b[0] - a[0]).hypot(b[1] - a[1]) / step).ceil().max(1.0) as usize;
        let at = |u: f64| [a[0] + u * (b[0] - a[0]), a[1] + u * (b[1] - a[1])];
        for k in 0..m {
            let u = k as f64 / m as f64;
            self.outline.push((at(u), at(u + 0.5 / m as f64), side));
        }
    }
}

/// The sphere touching z = 0 with the flange round its equator, meshed at d/12 away from the
/// flange and at the flange's thickness along it, moving down at the impact speed.
fn flanged_sphere(num: &Numerics, phys: &Physics) -> Droplet {
    let radius = 0.5 * DIAMETER_M;
    let t = FLANGE_THICKNESS_M;
    let h = num.mesh_size_over_d * DIAMETER_M;
    let size = |z: f64| (t + 0.5 * (z - radius).abs()).min(h);
    let root = (0.5 * t / radius).asin();
    let (r_root, r_tip) = (radius * root.cos(), radius + FLANGE_LENGTH_M);
    let (z_low, z_high) = (radius - 0.5 * t, radius + 0.5 * t);
    let mut b = Builder::default();
    b.arc(-FRAC_PI_2, -root, &size);
    b.line([r_root, z_low], [r_tip, z_low], t, Side::Surface);
    b.line([r_tip, z_low], [r_tip, z_high], t, Side::Surface);
    b.line([r_tip, z_high], [r_root, z_high], t, Side::Surface);
    b.arc(root, FRAC_PI_2, &size);
    b.line([0.0, 2.0 * radius], [0.0, 0.0], h, Side::Axis);
    let outline = Outline {
        points: b.outline.iter().map(|s| s.0).collect(),
        midpoints: b.outline.iter().map(|s| s.1).collect(),
        sides: b.outline.iter().map(|s| s.2).collect(),
    };
    let mesh = Mesh::from_outline(&outline, h).expect("the flanged sphere meshes");
    droplet_on_mesh(
        mesh,
        DIAMETER_M,
        SPEED_M_S,
        &|_, _| TEMPERATURE_K,
        &phys.material(),
    )
    .expect("no element folded")
}

#[test]
fn stop_at_splash_ends_at_the_first_free_sheet_detach_cuts() {
    let phys = Physics::default();
    let num = |sheet: SheetAction, max_steps: usize| Numerics {
        mesh_size_over_d: 1.0 / 12.0,
        sheet,
        max_steps,
        ..Numerics::default()
    };
    let policy = |n: &Numerics| {
        let droplet = flanged_sphere(n, &phys);
        let volume_m3 = droplet.volume_m3;
        (
            volume_m3,
            run(droplet, DIAMETER_M, &phys, n, Some(TEMPERATURE_K), 0),
        )
    };

    let (_, stopped) = policy(&num(SheetAction::StopAtSplash, 200_000));
    let stopped = stopped.unwrap_or_else(|f| panic!("{}", f.message));
    assert!(stopped.stopped_by_sheet);
    assert_eq!(
        stopped.stats.steps, 1,
        "the sheet is there after the first step"
    );
    assert!(stopped.stats.splash.is_none(), "nothing cut off");
    let sheet = stopped.stats.sheet.expect("the flange is a sheet");
    assert!(
        sheet.length_m > phys.sheet_aspect * phys.sheet_thickness_m
            && sheet.length_m < FLANGE_LENGTH_M,
        "{sheet:?}"
    );
    assert_eq!(sheet.t_s, stopped.droplet.t);

    let (initial_m3, detached) = policy(&num(SheetAction::Detach, stopped.stats.steps));
    let failure = match detached {
        Ok(o) => panic!("the budget of one step ran out, yet ξ = {}", o.xi),
        Err(f) => f,
    };
    assert!(
        failure.message.contains("step budget"),
        "{}",
        failure.message
    );
    assert_eq!(
        failure.last_good.t, sheet.t_s,
        "the same step up to the sheet"
    );
    let flange_m3 =
        PI * FLANGE_THICKNESS_M * (FLANGE_LENGTH_M.powi(2) + DIAMETER_M * FLANGE_LENGTH_M);
    // the volume booked as splashed; the new mesh's own volume differs from it by the edges
    // the mesher straightened on the cut's stub (1e-3 of the droplet here), restored at the
    // next remesh (`max_remesh_volume_change`)
    let cut = (initial_m3 - failure.last_good.volume_m3) / flange_m3;
    assert!(
        cut > 0.7 && cut < 1.0,
        "cut off {cut:.3} of the flange's volume"
    );
}
