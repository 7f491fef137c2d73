//! # Fuzzing the input parsers and a short flight run: no input makes a program panic
//!
//! A mutation fuzzer on stable Rust (cargo-fuzz needs nightly sanitizers): seeds are the
//! repository's own inputs (`data/scenes`, `data/jets`) and the corpus in `tests/corpus/`
//! (histories, profile lines, scenes); each case applies 1-4 random mutations (byte flips,
//! insertions of JSON/CSV tokens and extreme numbers, deletions, duplications, splices from
//! another seed, number replacement) and feeds the result to one target:
//! - `history`: `GasHistory::from_csv`;
//! - `flight_scene`: `flight::scene::build_cases` (parse, paths, validation of every field);
//! - `impact_scene`: `impact::io::scene::Settings::load` and the particle it describes;
//! - `pipeline_scene`: `pipeline::run::Scene::load` (which also loads the flight and impact
//!   scenes it names);
//! - `profile`: a flight profile line through `serde_json` and `Particle::from_profile`;
//! - `flight_run`: a short flight (≤ 1 ms of gas history, 40 µm) of every history that
//!   parses, checked for a finite result and a closed energy balance when it succeeds (1e-6:
//!   the scheme closes it to ~1e-13 on the shipped histories; the margin is for arbitrary ones).
//!
//! Every call may return an error; none may panic. The cases per target come from
//! `SPLAT_FUZZ_CASES` (default 3000: the CI smoke run, a few seconds); the long run,
//! `SPLAT_FUZZ_CASES=1000000 cargo test --release -p pipeline --test fuzz_parsers`, is recorded in
//! the README. The generator is a fixed-seed xorshift, so a failure names its case and can be
//! replayed; the offending input is written to `CARGO_TARGET_TMPDIR/fuzz/crash-*`.

use std::path::{Path, PathBuf};

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&str] = &[
    "{",
    "}",
    "[",
    "]",
    "\"",
    ",",
    ":",
    "\n",
    "-",
    ".",
    "e",
    "E",
    "+",
    "0",
    "1",
    "null",
    "true",
    "false",
    "NaN",
    "inf",
    "1e309",
    "-1e309",
    "1e-320",
    "-0",
    "18446744073709551616",
    "\"\"",
    "#",
    ",,",
    "\r\n",
    "\u{feff}",
    "é",
    "{\"schema\": 1}",
    "[]",
    "{}",
];
const NUMBERS: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e-320",
    "NaN",
    "18446744073709551616",
    "-0",
    "1e2",
    "3.5",
    "0.0000001",
    "99999",
];

fn mutate(rng: &mut Rng, seed: &[u8], others: &[Vec<u8>]) -> Vec<u8> {
    let mut s = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(s.len() + 1);
        match rng.below(7) {
            0 if !s.is_empty() => {
                let i = at.min(s.len() - 1);
                s[i] ^= 1 << rng.below(8);
            }
            1 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                s.splice(at..at, t.iter().copied());
            }
            2 => {
                let end = (at + 1 + rng.below(16)).min(s.len());
                s.drain(at.min(end)..end);
            }
            3 => {
                let end = (at + 1 + rng.below(64)).min(s.len());
                let span = s[at.min(end)..end].to_vec();
                s.splice(at..at, span);
            }
            4 => {
                let o = &others[rng.below(others.len())];
                if !o.is_empty() {
                    let a = rng.below(o.len());
                    let b = (a + 1 + rng.below(128)).min(o.len());
                    s.splice(at..at, o[a..b].iter().copied());
                }
            }
            _ => {
                // replace the number at or after `at` by an extreme one
                if let Some(start) = (at..s.len()).find(|&i| s[i].is_ascii_digit()) {
                    let end = (start..s.len())
                        .find(|&i| !(s[i].is_ascii_digit() || b".eE+-".contains(&s[i])))
                        .unwrap_or(s.len());
                    let n = NUMBERS[rng.below(NUMBERS.len())].as_bytes();
                    s.splice(start..end, n.iter().copied());
                }
            }
        }
    }
    s
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read_dir(dir: &Path, ext: &str) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(ext))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

fn cases() -> usize {
    std::env::var("SPLAT_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3000)
}

/// A scratch copy of `data/scenes`, `data/jets` and `data/populations`, so that mutated files written into
/// `scenes/` resolve the relative paths their seeds use.
fn workspace(name: &str) -> PathBuf {
    let w = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("fuzz")
        .join(name);
    let _ = std::fs::remove_dir_all(&w);
    for sub in ["scenes", "jets", "populations"] {
        std::fs::create_dir_all(w.join(sub)).unwrap();
        for (f, bytes) in read_dir(&repo().join("data").join(sub), "") {
            std::fs::write(w.join(sub).join(f), bytes).unwrap();
        }
    }
    w
}

/// Runs `target` on `cases()` mutants of the seeds; a panic fails with the case and keeps the
/// input. Returns how many inputs the target accepted.
fn fuzz(name: &str, seeds: &[Vec<u8>], stream: u64, target: &dyn Fn(&[u8]) -> bool) -> usize {
    assert!(!seeds.is_empty(), "{name}: no seeds");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15 ^ stream);
    let mut accepted = 0;
    // the panic hook is left alone: the tests of this file run in parallel threads, and a
    // swapped hook would silence (or fail to restore) the others' messages
    for case in 0..cases() {
        let seed = &seeds[rng.below(seeds.len())];
        let input = if case < seeds.len() {
            seeds[case].clone()
        } else {
            mutate(&mut rng, seed, seeds)
        };
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| target(&input))) {
            Ok(ok) => accepted += ok as usize,
            Err(e) => {
                let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz");
                std::fs::create_dir_all(&dir).unwrap();
                let path = dir.join(format!("crash-{name}-{case}"));
                std::fs::write(&path, &input).unwrap();
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                panic!(
                    "{name}: case {case} panicked ({msg}); input in {}",
                    path.display()
                );
            }
        }
    }
    accepted
}

fn seeds(dir: &str, ext: &str) -> Vec<Vec<u8>> {
    read_dir(&repo().join(dir), ext)
        .into_iter()
        .map(|(_, b)| b)
        .collect()
}

#[test]
fn history_parser_and_a_short_flight_never_panic() {
    let mut s = seeds("tests/corpus/history", ".csv");
    s.extend(seeds("data/scenes", ".gas.csv"));
    let table = flight::plasma::PlasmaTable::ar_h2();
    let parsed = fuzz("history", &s, 1, &|b| {
        flight::history::GasHistory::from_csv(&String::from_utf8_lossy(b), "fuzz").is_ok()
    });
    // the short flight: every history that parses and lasts at most 1 ms
    let runs = std::cell::Cell::new(0);
    fuzz("flight_run", &s, 2, &|b| {
        let Ok(h) = flight::history::GasHistory::from_csv(&String::from_utf8_lossy(b), "fuzz")
        else {
            return false;
        };
        if h.end_s() - h.start_s() > 1e-3 {
            return false;
        }
        let case = flight::run::Case::reference(flight::run::Gas::History(h));
        runs.set(runs.get() + 1);
        match flight::run::run_case(&case, &table, &[], serde_json::Value::Null) {
            Ok(p) => {
                assert!(
                    p.temperature_K.iter().all(|t| t.is_finite()),
                    "non-finite profile"
                );
                assert!(
                    p.energy_balance_rel_error.abs() < 1e-6,
                    "balance {}",
                    p.energy_balance_rel_error
                );
                true
            }
            Err(_) => false,
        }
    });
    assert!(parsed > 0 && runs.get() > 0, "the seeds must parse and run");
}

#[test]
fn scene_parsers_never_panic() {
    let mut all = seeds("data/scenes", ".json");
    all.extend(seeds("tests/corpus/scene", ".json"));
    let w = workspace("scenes");
    let file = w.join("scenes").join("fuzz-case.json");
    let write = |b: &[u8]| std::fs::write(&file, b).unwrap();
    let flight_seeds: Vec<Vec<u8>> = all
        .iter()
        .filter(|b| contains(b, "flight-scene"))
        .cloned()
        .collect();
    let impact_seeds: Vec<Vec<u8>> = all
        .iter()
        .filter(|b| contains(b, "impact-scene"))
        .cloned()
        .collect();
    let pipeline_seeds: Vec<Vec<u8>> = all
        .iter()
        .filter(|b| contains(b, "splat.scene/1"))
        .cloned()
        .collect();
    let f = fuzz("flight_scene", &flight_seeds, 3, &|b| {
        write(b);
        flight::scene::build_cases(Some(&file), &flight::scene::Overrides::default()).is_ok()
    });
    let i = fuzz("impact_scene", &impact_seeds, 4, &|b| {
        write(b);
        match impact::io::scene::Settings::load(&file) {
            Ok(s) => {
                // a loaded scene prepares (nothing in it fails a second parse)
                let run = s.prepare().expect("a loaded scene prepares");
                if let Some(p) = run.particle() {
                    let _ = run.physics(&p);
                }
                true
            }
            Err(_) => false,
        }
    });
    let p = fuzz("pipeline_scene", &pipeline_seeds, 5, &|b| {
        write(b);
        pipeline::run::Scene::load(&file).is_ok()
    });
    assert!(
        f > 0 && i > 0 && p > 0,
        "accepted: flight {f}, impact {i}, pipeline {p}"
    );
}

/// The population parser on mutations of the shipped populations: an error or a population
/// whose draws are all inside their distributions' cuts, never a panic.
#[test]
fn population_parser_never_panics() {
    let seeds = seeds("data/populations", ".json");
    let w = workspace("populations");
    let file = w.join("populations").join("fuzz-case.json");
    let n = fuzz("population", &seeds, 6, &|b| {
        std::fs::write(&file, b).unwrap();
        match pipeline::population::Population::load(&file) {
            Ok(pop) => {
                for k in 0..pop.particles.min(3) {
                    let d = pop.sampler.draw(k);
                    assert!(d.diameter_m > 0.0 && d.offset_m >= 0.0, "{d:?}");
                }
                true
            }
            Err(_) => false,
        }
    });
    assert!(n > 0, "the shipped populations must parse");
}

fn contains(b: &[u8], what: &str) -> bool {
    String::from_utf8_lossy(b).contains(what)
}

#[test]
fn profile_lines_never_panic() {
    let s = seeds("tests/corpus/profile", ".json");
    let accepted = fuzz("profile", &s, 6, &|b| {
        let Ok(p) = serde_json::from_slice::<flight::profile::Profile>(b) else {
            return false;
        };
        impact::io::particle::Particle::from_profile(&p, None, None, "fuzz")
            .or_else(|_| {
                impact::io::particle::Particle::from_profile(&p, Some(180.0), None, "fuzz")
            })
            .map(|q| q.temperature_at(0.25 * q.diameter).is_finite())
            .unwrap_or(false)
    });
    assert!(accepted > 0);
}
