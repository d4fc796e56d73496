//! A CSV history written row by row. The file on disk is always complete rows: the rows are
//! kept in memory and the whole file is rewritten atomically (temporary name, then rename; see
//! [`super::atomic`]) at most every [`PUBLISH_INTERVAL`] (longer for a large file, so that
//! rewriting costs a few per cent of the run), when the writer is finished and when it is
//! dropped. A run that is killed leaves the rows published up to a moment before the kill,
//! never half a row.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::atomic::write_atomic;
use crate::Result;

/// Shortest time between two rewrites of the file.
pub const PUBLISH_INTERVAL: Duration = Duration::from_millis(250);

/// A CSV file open for appending rows.
pub struct CsvWriter {
    path: PathBuf,
    text: String,
    published: usize,
    last: Instant,
    last_cost: Duration,
}

impl CsvWriter {
    /// Create `path` (replacing it) with the header line.
    pub fn create(path: &Path, header: &str) -> Result<Self> {
        let mut w = Self {
            path: path.to_path_buf(),
            text: String::new(),
            published: 0,
            last: Instant::now(),
            last_cost: Duration::ZERO,
        };
        w.text.push_str(header);
        w.text.push('\n');
        w.publish()?;
        Ok(w)
    }

    /// Append one line; the file gets it at the next publication.
    pub fn line(&mut self, text: &str) -> Result<()> {
        self.text.push_str(text);
        self.text.push('\n');
        // Rewriting is O(file size): wait at least 20 times its last cost between rewrites.
        if self.last.elapsed() >= PUBLISH_INTERVAL.max(20 * self.last_cost) {
            self.publish()?;
        }
        Ok(())
    }

    /// Append one row of numbers in the `{:.9e}` format of delam's histories.
    pub fn row(&mut self, values: &[f64]) -> Result<()> {
        let text = values
            .iter()
            .map(|x| format!("{x:.9e}"))
            .collect::<Vec<_>>()
            .join(",");
        self.line(&text)
    }

    /// Write every row appended so far to the file (atomically).
    pub fn finish(&mut self) -> Result<()> {
        if self.published < self.text.len() {
            self.publish()?;
        }
        Ok(())
    }

    fn publish(&mut self) -> Result<()> {
        let t = Instant::now();
        write_atomic(&self.path, self.text.as_bytes())?;
        self.published = self.text.len();
        self.last = Instant::now();
        self.last_cost = self.last - t;
        Ok(())
    }
}

impl Drop for CsvWriter {
    fn drop(&mut self) {
        // Best effort on the way out of an error: the error that is unwinding matters more.
        let _ = self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finished_rows_are_on_disk_and_a_drop_publishes_the_rest() {
        let dir = std::env::temp_dir().join(format!("delam-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("h.csv");
        let mut w = CsvWriter::create(&path, "a,b").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "a,b\n");
        w.row(&[1.0, 2.5]).unwrap();
        w.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "a,b\n1.000000000e0,2.500000000e0\n");
        w.line("3,4").unwrap();
        drop(w);
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.ends_with("2.500000000e0\n3,4\n"), "{text}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
