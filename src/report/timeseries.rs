//! `timeseries.csv`: the record of a run, streamed row by row in a fixed format.

use std::path::{Path, PathBuf};

use crate::channel::Sink;
use crate::error::{Error, Result};

/// Streams `timeseries.csv` row by row (fixed 6-decimal format), flushing every 1000 rows so
/// that a killed run keeps most of its record in the staging folder.
pub struct TimeseriesWriter {
    w: csv::Writer<std::fs::File>,
    path: PathBuf,
    rows: usize,
}

impl TimeseriesWriter {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, header: &[String]) -> Result<TimeseriesWriter> {
        let io = |e: csv::Error| Error::Output {
            what: path.display().to_string(),
            reason: e.to_string(),
        };
        let mut w = csv::Writer::from_path(path).map_err(io)?;
        w.write_record(header).map_err(io)?;
        Ok(TimeseriesWriter {
            w,
            path: path.to_path_buf(),
            rows: 0,
        })
    }

    /// Writes one row (refusing non-finite values).
    pub fn write(&mut self, row: &[f64]) -> Result<()> {
        let what = self.path.display().to_string();
        super::output::check_finite(&self.path, &[], self.rows + 1, row)?;
        self.w
            .write_record(row.iter().map(|v| {
                // A small negative value rounds to "-0.000000": written as 0.
                let s = format!("{v:.6}");
                match s.strip_prefix('-') {
                    Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
                    _ => s,
                }
            }))
            .map_err(|e| Error::Output {
                what: what.clone(),
                reason: e.to_string(),
            })?;
        self.rows += 1;
        if self.rows.is_multiple_of(1000) {
            self.flush()?;
        }
        Ok(())
    }

    /// Flushes what is written to the file.
    pub fn flush(&mut self) -> Result<()> {
        self.w.flush().map_err(|e| Error::Output {
            what: self.path.display().to_string(),
            reason: e.to_string(),
        })
    }
}

impl Sink for TimeseriesWriter {
    fn row(&mut self, row: &[f64]) -> Result<()> {
        self.write(row)
    }

    fn finish(&mut self) -> Result<()> {
        self.flush()
    }
}

/// Writes a whole time series (header and rows) to `path` (fixed 6-decimal format, so
/// identical runs give identical bytes).
pub fn write_timeseries(path: &Path, header: &[String], rows: &[Vec<f64>]) -> Result<()> {
    let mut w = TimeseriesWriter::create(path, header)?;
    for r in rows {
        w.write(r)?;
    }
    w.flush()
}
