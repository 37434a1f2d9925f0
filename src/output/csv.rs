//! CSV time histories: a header of column names, then one row of numbers per output step.
//!
//! [`HistoryWriter`] writes rows as they come (buffered), so a long run keeps little in
//! memory; the file is written under a partial name ([`super::partial_path`]) and renamed
//! into place when finished, so a killed run leaves its rows under that name and never a
//! `history.csv` that looks whole. Numbers are written with
//! Rust's shortest round-trip formatting, so [`read_history`] gives back the exact `f64`s.

use super::OutputError;
use std::fs::File;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::{Path, PathBuf};

/// Writes a time history to a CSV file row by row.
///
/// Call [`HistoryWriter::finish`] to flush and see any error; dropping the writer flushes
/// too, but can only ignore a failure.
pub struct HistoryWriter {
    out: Option<BufWriter<File>>,
    path: PathBuf,
    columns: usize,
    rows: usize,
}

impl HistoryWriter {
    /// Create (truncate) `path` and write the header. Column names must be non-empty and
    /// contain no comma, quote or line break (they are written unquoted).
    pub fn create(path: &Path, columns: &[&str]) -> Result<HistoryWriter, OutputError> {
        if columns.is_empty() {
            return Err(OutputError::Data(format!("{}: a history needs at least one column", path.display())));
        }
        for c in columns {
            if c.is_empty() || c.contains([',', '"', '\n', '\r']) {
                return Err(OutputError::Data(format!(
                    "{}: column name `{c}` must be non-empty without commas, quotes or line breaks",
                    path.display()
                )));
            }
        }
        // Written under its partial name and renamed into place when finished (or dropped):
        // a reader never takes a history being written, or a killed run's, for a whole one.
        let partial = super::partial_path(path);
        let file = File::create(&partial).map_err(|e| OutputError::io(&partial, e))?;
        let mut out = BufWriter::new(file);
        writeln!(out, "{}", columns.join(",")).map_err(|e| OutputError::io(&partial, e))?;
        Ok(HistoryWriter { out: Some(out), path: path.to_path_buf(), columns: columns.len(), rows: 0 })
    }

    /// Append one row; it must have one value per column.
    pub fn write_row(&mut self, row: &[f64]) -> Result<(), OutputError> {
        if row.len() != self.columns {
            return Err(OutputError::Data(format!(
                "{}: row {} has {} values for {} columns",
                self.path.display(),
                self.rows,
                row.len(),
                self.columns
            )));
        }
        let Some(out) = self.out.as_mut() else {
            return Err(OutputError::Data(format!("{}: writer already finished", self.path.display())));
        };
        let mut line = String::with_capacity(24 * row.len());
        for (i, v) in row.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(&v.to_string());
        }
        line.push('\n');
        out.write_all(line.as_bytes()).map_err(|e| OutputError::io(&self.path, e))?;
        self.rows += 1;
        Ok(())
    }

    /// Number of data rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flush buffered rows to the file now (e.g. so a viewer sees progress).
    pub fn flush(&mut self) -> Result<(), OutputError> {
        match self.out.as_mut() {
            Some(out) => out.flush().map_err(|e| OutputError::io(&self.path, e)),
            None => Ok(()),
        }
    }

    /// Flush and close the file and move it to its name, returning any write error.
    pub fn finish(mut self) -> Result<(), OutputError> {
        match self.out.take() {
            Some(out) => {
                let file = out.into_inner().map_err(|e| OutputError::io(&self.path, e.into_error()))?;
                file.sync_all().map_err(|e| OutputError::io(&self.path, e))?;
                std::fs::rename(super::partial_path(&self.path), &self.path).map_err(|e| OutputError::io(&self.path, e))
            }
            None => Ok(()),
        }
    }
}

impl Drop for HistoryWriter {
    fn drop(&mut self) {
        // Best effort only (a panic unwinding through the run): `finish` is the way to see errors.
        if let Some(out) = self.out.as_mut() {
            if out.flush().is_ok() {
                let _ = std::fs::rename(super::partial_path(&self.path), &self.path);
            }
        }
    }
}

/// A time history read back from CSV: column names and rows of numbers.
#[derive(Clone, Debug, PartialEq)]
pub struct History {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl History {
    /// Index of the column named `name`.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of the column named `name`, one per row.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.column_index(name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Read a CSV history written by [`HistoryWriter`] (or any comma-separated file with a
/// header line and numeric rows). Errors name the line and column.
pub fn read_history(path: &Path) -> Result<History, OutputError> {
    let file = File::open(path).map_err(|e| OutputError::io(path, e))?;
    let mut lines = BufReader::new(file).lines();
    let header = match lines.next() {
        Some(l) => l.map_err(|e| OutputError::io(path, e))?,
        None => return Err(OutputError::format(path, "empty file: expected a header line")),
    };
    let columns: Vec<String> = header.trim_end().split(',').map(|s| s.trim().to_string()).collect();
    let mut rows = Vec::new();
    for (n, line) in lines.enumerate() {
        let line = line.map_err(|e| OutputError::io(path, e))?;
        let line = line.trim_end();
        if line.is_empty() {
            continue;
        }
        let row: Vec<f64> = line
            .split(',')
            .enumerate()
            .map(|(j, s)| {
                s.trim().parse::<f64>().map_err(|_| {
                    OutputError::format(path, format!("line {}, column {}: `{s}` is not a number", n + 2, j + 1))
                })
            })
            .collect::<Result<_, _>>()?;
        if row.len() != columns.len() {
            return Err(OutputError::format(
                path,
                format!("line {}: {} values for {} columns", n + 2, row.len(), columns.len()),
            ));
        }
        rows.push(row);
    }
    Ok(History { columns, rows })
}
