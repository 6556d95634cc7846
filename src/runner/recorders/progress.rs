//! The progress bar recorder: the steps done on the terminal (hidden when not asked for),
//! and the one progress bar style of the batch runs.

use crate::runner::run::{Recorder, Runner, When};

/// A progress bar of `len` with `template`, drawn only when `shown`.
pub fn progress_bar(shown: bool, len: u64, template: &str) -> indicatif::ProgressBar {
    let bar = if shown {
        indicatif::ProgressBar::new(len)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(indicatif::ProgressStyle::with_template(template).expect("valid template"));
    bar
}

/// The progress bar on the terminal (hidden when not asked for).
pub struct ProgressRecorder {
    bar: indicatif::ProgressBar,
}

impl ProgressRecorder {
    /// A bar of `total` steps, drawn when `shown`.
    pub fn new(shown: bool, total: u64) -> Self {
        Self {
            bar: progress_bar(
                shown,
                total,
                "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps ({per_sec}, eta {eta})",
            ),
        }
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Recorder for ProgressRecorder {
    fn see(&mut self, r: &Runner, when: When) {
        if when == When::Chunk {
            self.bar.set_position(r.world.step);
        }
    }
}
