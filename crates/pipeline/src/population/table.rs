//! The per-particle table: `OUT/particles.csv`, or `OUT/particles-shard-I-of-N.csv` for a
//! shard. One provenance line opens it, then the CSV header and one row per finished particle
//! in the order they finished:
//!
//! ```text
//! # splat.population-table/1 population=NAME identity=HEX grid=HEX particles=N shard=I/N version=V
//! index,diameter_m,offset_m,...
//! ```
//! A row is appended and flushed as soon as its particle is done (while an interruption waits,
//! `interrupt::writing`), so an interrupted table loses at most the row being written: when
//! the table is opened again, an incomplete last line is cut off and the particles it has are
//! not run again. A table of another population (another identity) is refused.

use super::file::Population;
use super::row::Row;
use crate::run::{io_failure, Failure};
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The table's version, part of the population's identity: 2 since rows carry `splashed` (a
/// table written before is refused, not resumed with a column missing); 3 since the flow step's
/// default scheme is BDF2 (a table of the former solver is refused, not resumed with rows of
/// two solvers); 4 since the heat solves factorise simplicial (`heat_factorization = auto`).
pub const TABLE_FORMAT: u32 = 4;

pub const TABLE_SCHEMA: &str = "splat.population-table/1";

/// The table file of a shard.
pub fn table_path(out: &Path, (i, n): (usize, usize)) -> PathBuf {
    if n == 1 {
        out.join("particles.csv")
    } else {
        out.join(format!("particles-shard-{i}-of-{n}.csv"))
    }
}

fn provenance_line(pop: &Population, (i, n): (usize, usize)) -> String {
    format!(
        "# {TABLE_SCHEMA} population={} identity={} grid={} particles={} shard={i}/{n} version={}",
        pop.name,
        pop.identity,
        pop.grid_identity,
        pop.particles,
        env!("CARGO_PKG_VERSION")
    )
}

/// The identity a table's first line names, if it is a population table.
fn identity_of(first_line: &str) -> Option<&str> {
    first_line
        .strip_prefix(&format!("# {TABLE_SCHEMA} "))?
        .split(' ')
        .find_map(|kv| kv.strip_prefix("identity="))
}

/// Rows of a table's text (its lines after the provenance line; an incomplete last line is
/// left out), and the byte length of its complete lines.
fn parse(text: &str, path: &Path) -> Result<(Vec<Row>, usize), Failure> {
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let body = &text[..complete];
    let mut reader = csv::ReaderBuilder::new()
        .comment(Some(b'#'))
        .from_reader(body.as_bytes());
    let rows = reader
        .deserialize::<Row>()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| {
            io_failure(format!(
                "{}: a row cannot be read ({e}); the table is not one this program wrote",
                path.display()
            ))
        })?;
    Ok((rows, complete))
}

/// Reads a table, refusing one of another population.
pub fn read(path: &Path, pop: &Population) -> Result<Vec<Row>, Failure> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| io_failure(format!("{}: cannot read ({e})", path.display())))?;
    let first = text.lines().next().unwrap_or("");
    match identity_of(first) {
        Some(id) if id == pop.identity => Ok(parse(&text, path)?.0),
        Some(id) => Err(Failure {
            message: format!(
                "{}: the table of another population (identity {id}; this file's is {}): give another --out, or remove the table to start again",
                path.display(),
                pop.identity
            ),
            code: flight::error::EXIT_INPUT,
        }),
        None => Err(Failure {
            message: format!(
                "{}: not a population table (its first line is not `# {TABLE_SCHEMA} ...`)",
                path.display()
            ),
            code: flight::error::EXIT_INPUT,
        }),
    }
}

/// Every row of this population in `out`'s tables (this shard's and any other's), by index
/// (the first row of an index found, should two shards overlap).
pub fn read_all(out: &Path, pop: &Population) -> Result<BTreeMap<u64, Row>, Failure> {
    let mut rows = BTreeMap::new();
    let entries = std::fs::read_dir(out)
        .map_err(|e| io_failure(format!("{}: cannot read ({e})", out.display())))?;
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("particles") && n.ends_with(".csv"))
        })
        .collect();
    paths.sort();
    for p in paths {
        for r in read(&p, pop)? {
            rows.entry(r.index).or_insert(r);
        }
    }
    Ok(rows)
}

/// A table open for appending: its rows so far, and the file.
pub struct Table {
    pub path: PathBuf,
    pub done: Vec<Row>,
    writer: csv::Writer<std::fs::File>,
}

impl Table {
    /// Opens (or starts) this shard's table: an existing one must be this population's; its
    /// incomplete last line is cut off.
    pub fn open(out: &Path, pop: &Population, shard: (usize, usize)) -> Result<Table, Failure> {
        let path = table_path(out, shard);
        let cannot = |e: std::io::Error| io_failure(format!("{}: {e}", path.display()));
        let (done, has_header) = if path.exists() {
            let done = read(&path, pop)?;
            let text = std::fs::read_to_string(&path).map_err(cannot)?;
            let (_, complete) = parse(&text, &path)?;
            let file = std::fs::OpenOptions::new()
                .write(true)
                .open(&path)
                .map_err(cannot)?;
            file.set_len(complete as u64).map_err(cannot)?;
            // the header line is written with the first row: a table cut before it has none
            let has_header = text[..complete].lines().nth(1).is_some();
            (done, has_header)
        } else {
            let mut f = std::fs::File::create(&path).map_err(cannot)?;
            writeln!(f, "{}", provenance_line(pop, shard)).map_err(cannot)?;
            (vec![], false)
        };
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .map_err(cannot)?;
        let writer = csv::WriterBuilder::new()
            .has_headers(!has_header)
            .from_writer(file);
        Ok(Table { path, done, writer })
    }

    /// Appends a row and flushes it to the file.
    pub fn append(&mut self, row: &Row) -> Result<(), Failure> {
        let path = &self.path;
        self.writer
            .serialize(row)
            .map_err(|e| io_failure(format!("{}: {e}", path.display())))?;
        self.writer
            .flush()
            .map_err(|e| io_failure(format!("{}: {e}", path.display())))
    }
}
