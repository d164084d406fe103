//! CSV input with the `csv` crate: header-aware reading in bounded chunks, with errors that name
//! the file, line and column, and caps that refuse hostile input before it is held in memory.
//!
//! The caps ([`MAX_LINE_BYTES`], [`MAX_FIELDS`]) bound what one row can cost: a file with no line
//! break (`/dev/zero`) is refused after 1 MiB instead of read whole. Messages quote at most
//! [`QUOTE_CHARS`] characters of any field ([`excerpt`]).

use std::io::Read;
use std::path::Path;

use kinetik::kinetik_core::{LENGTH_LIMIT, numeric};
use kinetik::nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};

use crate::CliError;

/// The longest line a CSV input may have: 1 MiB (a row of 2000 joint values needs about 50 KB).
pub const MAX_LINE_BYTES: usize = 1 << 20;
/// The most columns a CSV input may have.
pub const MAX_FIELDS: usize = 10_000;
/// How much of a field an error message quotes.
pub const QUOTE_CHARS: usize = 40;

/// `s` as a message quotes it: whole if short, else its first [`QUOTE_CHARS`] characters and its
/// length, so that a 10 MB field does not become a 10 MB error line (the loaders' rule,
/// `kinetik_core::text`).
pub fn excerpt(s: &str) -> String {
    kinetik::kinetik_core::text::clip_to(s, QUOTE_CHARS, QUOTE_CHARS).into_owned()
}

/// A whole message cut to 400 characters (clap quotes the offending argument whole).
pub fn excerpt_long(s: &str) -> String {
    kinetik::kinetik_core::text::clip_to(s, 10 * QUOTE_CHARS, 10 * QUOTE_CHARS).into_owned()
}

/// A line over [`MAX_LINE_BYTES`], as an I/O error from [`Capped`].
#[derive(Debug)]
struct LineTooLong {
    line: u64,
}

impl std::fmt::Display for LineTooLong {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: a line longer than {MAX_LINE_BYTES} bytes (the limit)", self.line)
    }
}

impl std::error::Error for LineTooLong {}

/// A reader that fails once a line grows past [`MAX_LINE_BYTES`] (quoted line breaks count as
/// line breaks here: the cap is on bytes between any two).
struct Capped<R> {
    inner: R,
    line: u64,
    run: usize,
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
            if b == b'\n' || b == b'\r' {
                // A CR-only file has no `\n` at all: either ends a line for the cap.
                self.line += u64::from(b == b'\n');
                self.run = 0;
            } else {
                self.run += 1;
                if self.run > MAX_LINE_BYTES {
                    return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, LineTooLong { line: self.line }));
                }
            }
        }
        Ok(n)
    }
}

/// A CSV file read a chunk of rows at a time: the header once, then [`Table`]s of at most the
/// asked number of rows, in order, so that memory does not grow with the file.
pub struct CsvStream {
    path: String,
    headers: Vec<String>,
    records: csv::StringRecordsIntoIter<Capped<Box<dyn Read>>>,
    done: bool,
}

impl CsvStream {
    /// Opens `path` (`-`: standard input) and reads its header row.
    pub fn open(path: &Path) -> Result<CsvStream, CliError> {
        let stdin = path.as_os_str() == "-";
        let name = if stdin { "<stdin>".to_owned() } else { path.display().to_string() };
        let file: Box<dyn Read> = if stdin {
            Box::new(std::io::stdin())
        } else {
            Box::new(std::fs::File::open(path).map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?)
        };
        let mut rdr = csv::ReaderBuilder::new().has_headers(true).trim(csv::Trim::All).from_reader(Capped {
            inner: file,
            line: 1,
            run: 0,
        });
        let headers: Vec<String> =
            rdr.headers().map_err(|e| CliError::input(csv_reason(&name, &e)))?.iter().map(str::to_owned).collect();
        if headers.len() > MAX_FIELDS {
            return Err(CliError::input(format!("{name}:1: {} columns; at most {MAX_FIELDS} are read", headers.len())));
        }
        Ok(CsvStream { path: name, headers, records: rdr.into_records(), done: false })
    }

    /// The next at most `max` rows (none at the end of the file).
    pub fn next_table(&mut self, max: usize) -> Result<Table, CliError> {
        let mut rows = Vec::new();
        while !self.done && rows.len() < max {
            match self.records.next() {
                None => self.done = true,
                Some(rec) => {
                    let rec = rec.map_err(|e| CliError::input(csv_reason(&self.path, &e)))?;
                    let line = rec.position().map_or(0, |p| p.line());
                    rows.push((line, rec));
                }
            }
        }
        Ok(Table { path: self.path.clone(), headers: self.headers.clone(), rows })
    }

    /// An empty table with the header: to check the columns before any row is read.
    pub fn header_table(&self) -> Table {
        Table { path: self.path.clone(), headers: self.headers.clone(), rows: Vec::new() }
    }
}

/// Rows of a CSV file (all of them, or one chunk of a [`CsvStream`]) with their line numbers.
pub struct Table {
    path: String,
    headers: Vec<String>,
    rows: Vec<(u64, csv::StringRecord)>,
}

impl Table {
    /// Reads the whole of `path` (header row required): for the small inputs (priors, one
    /// initial guess).
    pub fn read(path: &Path) -> Result<Table, CliError> {
        let mut s = CsvStream::open(path)?;
        s.next_table(usize::MAX)
    }

    /// The file name, for messages.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The line number of data row `row`.
    pub fn line(&self, row: usize) -> u64 {
        self.rows[row].0
    }

    /// Number of data rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Index of the column called `name`, or an error naming the file and the column.
    /// A column named twice is an error too (which one was meant is not known).
    pub fn column(&self, name: &str) -> Result<usize, CliError> {
        let mut found = self.headers.iter().enumerate().filter(|(_, h)| *h == name).map(|(i, _)| i);
        let first = found.next().ok_or_else(|| {
            CliError::input(format!(
                "{}:1: missing column `{name}` (header: {})",
                self.path,
                excerpt(&self.headers.join(","))
            ))
        })?;
        if found.next().is_some() {
            return Err(CliError::input(format!("{}:1: column `{name}` appears more than once", self.path)));
        }
        Ok(first)
    }

    /// The text of row `row`, column `col` (empty if the row is short).
    pub fn text(&self, row: usize, col: usize) -> &str {
        self.rows[row].1.get(col).unwrap_or("")
    }

    /// The finite number in row `row`, column `col`, or an error naming file, line and column.
    pub fn number(&self, row: usize, col: usize) -> Result<f64, CliError> {
        let (line, rec) = &self.rows[row];
        let field = rec.get(col).unwrap_or("");
        let v: f64 = field.parse().map_err(|_| {
            CliError::input(format!(
                "{}:{line}: column `{}`: `{}` is not a number",
                self.path,
                excerpt(&self.headers[col]),
                excerpt(field)
            ))
        })?;
        if !v.is_finite() {
            return Err(CliError::input(format!(
                "{}:{line}: column `{}`: `{}` is not a finite number",
                self.path,
                excerpt(&self.headers[col]),
                excerpt(field)
            )));
        }
        Ok(v)
    }

    /// Rows of the named columns as numbers.
    pub fn numbers(&self, names: &[String]) -> Result<Vec<Vec<f64>>, CliError> {
        let cols: Vec<usize> = names.iter().map(|n| self.column(n)).collect::<Result<_, _>>()?;
        (0..self.len()).map(|r| cols.iter().map(|&c| self.number(r, c)).collect()).collect()
    }

    /// Rows of the joint columns `q0..q{n-1}` of a rig with `n` joints. A column `q{k}` with
    /// `k ≥ n` is an error too: the file was written for a rig with more joints.
    pub fn joint_values(&self, n: usize) -> Result<Vec<Vec<f64>>, CliError> {
        let extra = |h: &String| h.strip_prefix('q').and_then(|k| k.parse::<usize>().ok()).is_some_and(|k| k >= n);
        if let Some(h) = self.headers.iter().find(|h| extra(h)) {
            let cols = if n == 0 { "none".to_owned() } else { format!("q0..q{}", n - 1) };
            return Err(CliError::input(format!(
                "{}:1: column `{h}`: the rig has {n} joints (columns {cols})",
                self.path
            )));
        }
        self.numbers(&(0..n).map(|i| format!("q{i}")).collect::<Vec<_>>())
    }

    /// The number in row `row`, column `col`, as a length: finite and within ±`LENGTH_LIMIT`.
    pub fn length(&self, row: usize, col: usize) -> Result<f64, CliError> {
        let v = self.number(row, col)?;
        if v.abs() > LENGTH_LIMIT {
            return Err(CliError::input(format!(
                "{}:{}: column `{}`: {v:e} is beyond ±{LENGTH_LIMIT:e}, the range kinetik represents",
                self.path,
                self.rows[row].0,
                excerpt(&self.headers[col])
            )));
        }
        Ok(v)
    }

    /// Target frames: `x,y,z` (lengths, see [`length`](Self::length)) and, when
    /// `with_rotation`, `qw,qx,qy,qz` (normalised without overflow; a zero quaternion is an
    /// error), each column found by name with `prefix` (e.g. `"hand."`).
    pub fn frames(&self, prefix: &str, with_rotation: bool) -> Result<Vec<Isometry3<f64>>, CliError> {
        let col = |c: &str| self.column(&format!("{prefix}{c}"));
        let (px, py, pz) = (col("x")?, col("y")?, col("z")?);
        let rot = if with_rotation { Some([col("qw")?, col("qx")?, col("qy")?, col("qz")?]) } else { None };
        (0..self.len())
            .map(|r| {
                let t = Translation3::new(self.length(r, px)?, self.length(r, py)?, self.length(r, pz)?);
                let q = match rot {
                    None => UnitQuaternion::identity(),
                    Some([w, x, y, z]) => {
                        let q = Quaternion::new(
                            self.number(r, w)?,
                            self.number(r, x)?,
                            self.number(r, y)?,
                            self.number(r, z)?,
                        );
                        match numeric::normalize_quaternion(&q) {
                            Some(u) => u,
                            _ => {
                                return Err(CliError::input(format!(
                                    "{}:{}: the quaternion ({prefix}qw,qx,qy,qz) is zero",
                                    self.path, self.rows[r].0
                                )));
                            }
                        }
                    }
                };
                Ok(Isometry3::from_parts(t, q))
            })
            .collect()
    }
}

/// `FILE:LINE: what`, like every other input error.
fn csv_reason(name: &str, e: &csv::Error) -> String {
    let what = match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => {
            format!("{len} fields, but the header has {expected_len}")
        }
        csv::ErrorKind::Io(io) => {
            if let Some(long) = io.get_ref().and_then(|r| r.downcast_ref::<LineTooLong>()) {
                return format!("{name}:{long}");
            }
            io.to_string()
        }
        _ => e.to_string(),
    };
    match e.position() {
        Some(p) => format!("{name}:{}: {what}", p.line()),
        None => format!("{name}: {what}"),
    }
}

/// A number as the output files print it: the shortest digits that read back to the same f64
/// (ryu's form, as serde and csv users expect: `1.1562576065952918e-10`, `0.5`, `2.0`), never
/// the long fixed notation of `{}` for tiny and huge values.
pub fn num(v: f64) -> String {
    if v.is_finite() { ryu::Buffer::new().format_finite(v).to_owned() } else { format!("{v}") }
}
