//! Recorders for airride runs. They read [`airride_sim::StepRecord`]s and never recompute
//! physics; the simulator knows nothing of them.

mod atomic;
mod csv;

pub use atomic::AtomicFile;
pub use csv::{CsvWriter, csv_header};

use std::path::PathBuf;

/// A recording could not be written.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The output file could not be created, written or moved into place.
    #[error("{}: {source}", path.display())]
    Io {
        /// The output file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}
