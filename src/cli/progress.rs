//! Progress of long loops: a bar on a terminal, a line per evaluation otherwise.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;

pub struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    /// A bar over `total` steps when stdout is a terminal (and `no_tui` is not set).
    pub fn new(total: u64, no_tui: bool, position: u64) -> Self {
        let bar = (!no_tui && std::io::stdout().is_terminal()).then(|| {
            let bar = ProgressBar::new(total).with_position(position);
            bar.set_style(
                ProgressStyle::with_template("{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} steps ({per_sec}, eta {eta}) {msg}")
                    .expect("a valid progress template"),
            );
            bar
        });
        Self { bar }
    }

    pub fn set(&self, position: u64) {
        if let Some(bar) = &self.bar {
            bar.set_position(position);
        }
    }

    /// Shows `message` on the bar, or prints it as a line without one.
    pub fn report(&self, message: String) {
        match &self.bar {
            Some(bar) => bar.set_message(message),
            None => println!("{message}"),
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
}
