//! The streamed CSV recorder: `energies.csv` (and `platens.csv`) appended row by row as the
//! runner records them, so that a run that is stopped has them on disk.

use crate::error::Error;
use crate::runner::run::{Recorder, Runner, When};
use std::path::Path;

/// Writes `energies.csv` (and `platens.csv`) row by row as they are recorded.
pub struct StreamRecorder {
    stream: Option<crate::output::RowStream>,
    /// the first write error, if any
    pub error: Option<Error>,
}

impl StreamRecorder {
    /// A recorder writing into `dir`, with `platens` platen columns in `platens.csv`.
    pub fn create(dir: &Path, platens: usize) -> Self {
        match crate::output::RowStream::create(dir, platens) {
            Ok(s) => Self {
                stream: Some(s),
                error: None,
            },
            Err(e) => Self {
                stream: None,
                error: Some(e),
            },
        }
    }
}

impl Recorder for StreamRecorder {
    fn see(&mut self, r: &Runner, when: When) {
        if when == When::Step {
            return;
        }
        if let Some(s) = &mut self.stream
            && let Err(e) = s.append(&r.rows)
        {
            self.error = Some(e);
            self.stream = None;
        }
    }
}
