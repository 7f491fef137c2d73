//! # The user guide's table of numerical parameters is the code's
//!
//! Source: `impact::numerics::Numerics` (its `Default`) and `Numerics::keys` (each field's
//! accepted range, as `Numerics::validate` holds a run to it).
//! Goal: docs/user-guide.md, "Numerical parameters", has one row per field of `Numerics`, none
//! more, each with the default and the accepted values the code has; a new field, a changed
//! default or range fails here until the table follows.
//! Tolerances: none. A default written as a fraction (`1/24`) is the f64 quotient, as the code
//! writes it; any other number reads back to the same bits.

use impact::numerics::{Numerics, Setting};

/// The table's rows: key, default cell, accepted cell.
fn table() -> Vec<(String, String, String)> {
    let guide = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../docs/user-guide.md"
    ))
    .unwrap();
    let start = guide
        .find("### Numerical parameters")
        .expect("a section \"Numerical parameters\" in the user guide");
    let section = &guide[start..];
    let section = &section[..section[3..].find("\n#").map_or(section.len(), |e| e + 3)];
    section
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<&str> = l.split('|').map(str::trim).collect();
            assert!(
                cells.len() >= 5,
                "`{l}`: key, default, accepted, what it sets"
            );
            (
                cells[1].trim_matches('`').to_string(),
                cells[2].to_string(),
                cells[3].to_string(),
            )
        })
        .collect()
}

/// A default cell as a number: `1/24`, `2e-5`, `0.2` (None for a word).
fn number(cell: &str) -> Option<f64> {
    match cell.split_once('/') {
        Some((a, b)) => Some(a.trim().parse::<f64>().ok()? / b.trim().parse::<f64>().ok()?),
        None => cell.parse().ok(),
    }
}

#[test]
fn every_numerics_field_has_a_row_with_its_default_and_range() {
    let rows = table();
    let keys = Numerics::default().keys();
    for (key, setting) in &keys {
        let (_, default, accepted) = rows
            .iter()
            .find(|(k, _, _)| k == key)
            .unwrap_or_else(|| panic!("no row for `{key}` in the user guide's numerics table"));
        match setting {
            Setting::Real { value, .. }
            | Setting::RealOrOff {
                value: Some(value), ..
            } => {
                assert_eq!(
                    number(default),
                    Some(*value),
                    "`{key}`: the code's default is {value}; the table says {default}"
                )
            }
            _ => assert_eq!(
                default.trim_matches('`'),
                setting.value_text(),
                "`{key}`: the code's default; the table says {default}"
            ),
        }
        assert_eq!(
            accepted,
            &setting.range_text(),
            "`{key}`: the code's accepted values; the table says {accepted}"
        );
    }
    let extra: Vec<_> = rows
        .iter()
        .filter(|(k, _, _)| !keys.iter().any(|(key, _)| key == k))
        .collect();
    assert!(extra.is_empty(), "rows for no field of Numerics: {extra:?}");
    assert_eq!(rows.len(), keys.len(), "a key twice in the table");
}
