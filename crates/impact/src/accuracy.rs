//! The mesh and the flow step for a requested accuracy of ξ (scene key `accuracy`, flag
//! `--accuracy REL`): the cheapest pair of the work-precision table whose ξ lies within REL of
//! the table's finest run.
//!
//! ```text
//! table    rows k: (N_k, C_k, ξ_k, wall_k), the initial mesh size d/N_k and the Courant number
//!          C_k of τ = C h_min/|v|_max (`cargo run --release -p impact --example convergence --
//!          mesh OUT.csv`, data/studies/impact-convergence.csv: n = 1 of Table III, isothermal,
//!          3400 K, Re 529, under the default flow scheme)
//! error    e_k = |ξ_k/ξ_ref − 1|,  ref the finest run (the largest N, then the smallest C)
//! choice   k* = argmin wall_k over {k : e_k ≤ REL}
//! floor    e_floor = max e_k over the rows with C_k ≤ C_default: at or below the default step
//!          the rows differ by the remesher's discrete decisions, not by h or τ (docs/studies.md,
//!          "Convergence and the defaults"), so no pair of the table is known to be closer to
//!          the converged ξ than that, and a REL below it is refused
//! ```
//! The table is one case's. A case of higher Reynolds number, or t_es rather than ξ, may need
//! finer numerics than the pair chosen; the population's check and the pins study
//! (`convergence pins`) are where that is measured. The defaults (d/24, C = 0.3) are finer
//! than the pair this table gives for REL ≥ e_floor: they are chosen for the heat and the
//! splat's thickness as well (data/studies/README.md).

use crate::numerics::Numerics;

/// The work-precision table `choose` reads (the mesh study's CSV, compiled in).
pub const TABLE_CSV: &str = include_str!("../../../data/studies/impact-convergence.csv");

/// Where the table comes from, for the result line and the error messages.
pub const TABLE_SOURCE: &str =
    "data/studies/impact-convergence.csv (n = 1 of Table III, isothermal, Re 529)";

/// The largest accuracy accepted: beyond it no finite-element run is needed (the reduced
/// models' bounds start at 3 %, `physics::reduced`), and the cheapest pair is taken anyway.
pub const ACCURACY_MAX: f64 = 0.5;

/// One run of the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    pub cells_per_diameter: f64,
    pub courant: f64,
    pub xi: f64,
    pub wall_s: f64,
}

/// The pair chosen for an accuracy, with what the table measured of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Choice {
    pub mesh_size_over_d: f64,
    pub courant: f64,
    /// |ξ/ξ_ref − 1| of the chosen row in the table.
    pub table_error: f64,
    /// The chosen row's wall time over the default pair's in the table.
    pub cost_over_default: f64,
}

/// The rows of the table that ran to the end (`status` ok).
pub fn table() -> Vec<Row> {
    parse(TABLE_CSV).expect("the compiled-in mesh study parses")
}

/// The rows of a mesh-study CSV whose status is `ok`.
pub fn parse(csv: &str) -> Result<Vec<Row>, String> {
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().ok_or("empty table")?.split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or(format!("no column `{name}`"))
    };
    let (n, c, xi, wall, status) = (
        column("cells_per_diameter")?,
        column("courant")?,
        column("xi")?,
        column("wall_s")?,
        column("status")?,
    );
    let mut rows = vec![];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let f: Vec<&str> = line.split(',').collect();
        if f.get(status) != Some(&"ok") {
            continue;
        }
        let num = |k: usize| -> Result<f64, String> {
            f.get(k)
                .and_then(|s| s.parse().ok())
                .ok_or(format!("row `{line}`: column {k} is not a number"))
        };
        rows.push(Row {
            cells_per_diameter: num(n)?,
            courant: num(c)?,
            xi: num(xi)?,
            wall_s: num(wall)?,
        });
    }
    if rows.is_empty() {
        return Err("no run of the table ended ok".into());
    }
    Ok(rows)
}

/// The finest run: the largest N, then the smallest C.
fn reference(rows: &[Row]) -> Row {
    *rows
        .iter()
        .max_by(|a, b| {
            a.cells_per_diameter
                .total_cmp(&b.cells_per_diameter)
                .then(b.courant.total_cmp(&a.courant))
        })
        .expect("a non-empty table")
}

/// e_k = |ξ_k/ξ_ref − 1|.
fn error(row: &Row, reference: &Row) -> f64 {
    (row.xi / reference.xi - 1.0).abs()
}

/// e_floor: the largest error of the rows at or below the default Courant number.
pub fn floor(rows: &[Row]) -> f64 {
    let reference = reference(rows);
    let c_default = Numerics::default().courant;
    rows.iter()
        .filter(|r| r.courant <= c_default)
        .map(|r| error(r, &reference))
        .fold(0.0, f64::max)
}

/// The accepted range of `accuracy` as text, e.g. `4.7e-4 ≤ accuracy ≤ 0.5`.
pub fn range_text(rows: &[Row]) -> String {
    format!("{:.1e} ≤ accuracy ≤ {ACCURACY_MAX}", floor(rows))
}

/// The cheapest pair of `rows` within `rel` of the finest run; an error naming the accepted
/// range when `rel` lies below the table's floor or above `ACCURACY_MAX`.
pub fn choose(rows: &[Row], rel: f64) -> Result<Choice, String> {
    let e_floor = floor(rows);
    if !(rel >= e_floor && rel <= ACCURACY_MAX) {
        return Err(format!(
            "field `accuracy` (--accuracy) = {rel}: accepted {} (below it the table's runs differ \
             by the remesher's round-off, not by mesh and step: {TABLE_SOURCE})",
            range_text(rows)
        ));
    }
    let reference = reference(rows);
    let best = rows
        .iter()
        .filter(|r| error(r, &reference) <= rel)
        .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
        .expect("the finest run itself has error 0");
    let default = Numerics::default();
    let default_wall = rows
        .iter()
        .find(|r| {
            (1.0 / r.cells_per_diameter - default.mesh_size_over_d).abs() < 1e-12
                && (r.courant - default.courant).abs() < 1e-12
        })
        .map(|r| r.wall_s);
    Ok(Choice {
        mesh_size_over_d: 1.0 / best.cells_per_diameter,
        courant: best.courant,
        table_error: error(best, &reference),
        cost_over_default: default_wall.map_or(f64::NAN, |w| best.wall_s / w),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(n: f64, c: f64, xi: f64, wall_s: f64) -> Row {
        Row {
            cells_per_diameter: n,
            courant: c,
            xi,
            wall_s,
        }
    }

    /// A constructed table: the choice is the cheapest row within REL of the finest, and the
    /// floor the largest error at or below the default Courant number.
    #[test]
    fn the_cheapest_row_within_the_accuracy_of_the_finest_is_chosen() {
        let rows = [
            row(12.0, 0.4, 3.010, 1.0),  // 3.3e-3 off
            row(12.0, 0.3, 3.003, 1.5),  // 1.0e-3 off
            row(24.0, 0.3, 3.0009, 3.0), // 3e-4 off
            row(48.0, 0.15, 3.000, 20.0),
        ];
        assert!((floor(&rows) - 1.0e-3).abs() < 1e-12);
        let pick = |rel| choose(&rows, rel).unwrap();
        assert_eq!(pick(0.5).mesh_size_over_d, 1.0 / 12.0);
        assert_eq!(pick(0.5).courant, 0.4);
        assert_eq!(pick(2e-3).courant, 0.3);
        assert_eq!(pick(2e-3).mesh_size_over_d, 1.0 / 12.0);
        assert!((pick(2e-3).table_error - 1.0e-3).abs() < 1e-12);
        assert_eq!(pick(2e-3).cost_over_default, 0.5);
        let refused = choose(&rows, 5e-4).unwrap_err();
        assert!(refused.contains("field `accuracy`"), "{refused}");
        assert!(refused.contains("1.0e-3 ≤ accuracy ≤ 0.5"), "{refused}");
        assert!(choose(&rows, 0.6).is_err());
        assert!(choose(&rows, f64::NAN).is_err());
    }

    /// The compiled-in table: its floor is the remesher's spread (a few 1e-4, the round-off
    /// study's 1.3e-4 between two branches and the meshes' ±3e-4), and a REL at the floor
    /// picks a pair no dearer than the default's.
    #[test]
    fn the_mesh_study_sets_a_floor_of_a_few_parts_in_ten_thousand() {
        let rows = table();
        assert_eq!(
            rows.len(),
            15,
            "the mesh study's 5 meshes × 3 Courant numbers"
        );
        let e_floor = floor(&rows);
        assert!((1e-4..1e-3).contains(&e_floor), "floor {e_floor}");
        let at_floor = choose(&rows, e_floor).unwrap();
        assert!(at_floor.table_error <= e_floor);
        assert!(at_floor.cost_over_default <= 1.0, "{at_floor:?}");
    }

    /// The user guide's table of what each REL gives ("An accuracy instead of a mesh and a
    /// step") is this table's choice: one line per distinct pair as REL rises from the floor,
    /// the pair changing at the error of the next cheaper row.
    #[test]
    fn user_guide_accuracy_table_is_the_choice() {
        let rows = table();
        let guide = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/user-guide.md"),
        )
        .unwrap();
        let reference = reference(&rows);
        let mut thresholds: Vec<f64> = rows
            .iter()
            .map(|r| error(r, &reference))
            .filter(|&e| e >= floor(&rows))
            .collect();
        thresholds.push(floor(&rows));
        thresholds.sort_by(f64::total_cmp);
        thresholds.dedup();
        // (the smallest REL giving it, the pair) for each distinct pair as REL rises
        let mut groups: Vec<(f64, Choice)> = vec![];
        for &rel in &thresholds {
            let c = choose(&rows, rel).unwrap();
            let same =
                |l: &Choice| l.mesh_size_over_d == c.mesh_size_over_d && l.courant == c.courant;
            if !groups.last().is_some_and(|(_, l)| same(l)) {
                groups.push((rel, c));
            }
        }
        let lines: Vec<String> = groups
            .iter()
            .enumerate()
            .map(|(k, (rel, c))| {
                let span = match groups.get(k + 1) {
                    Some((next, _)) => format!("{rel:.2e} to {next:.2e}"),
                    None => format!("{rel:.2e} and above"),
                };
                format!(
                    "| {span} | d/{} | {} | {:.1e} | {:.2} |",
                    (1.0 / c.mesh_size_over_d).round(),
                    c.courant,
                    c.table_error,
                    c.cost_over_default
                )
            })
            .collect();
        for line in &lines {
            assert!(
                guide.contains(line.as_str()),
                "the user guide lacks `{line}`: {lines:#?}"
            );
        }
        assert!(
            guide.contains(&format!(
                "Accepted: {:.1e} ≤\nREL ≤ {ACCURACY_MAX}",
                floor(&rows)
            )) || guide.contains(&format!(
                "Accepted: {:.1e} ≤ REL ≤ {ACCURACY_MAX}",
                floor(&rows)
            ))
        );
    }
}
