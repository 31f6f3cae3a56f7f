//! Progress of the loops that are not burn Learner epochs (DQN, BCO, ILPO's remapping): a bar
//! on a terminal, a text line at least every [`progress_every`] otherwise, or nothing.

use super::Dashboard;
use super::text_renderer::progress_every;
use indicatif::{ProgressBar, ProgressStyle};
use std::time::{Duration, Instant};

/// Steps done out of a known total, shown the way the run's [`Dashboard`] asks.
pub struct StepProgress {
    label: String,
    total: u64,
    done: u64,
    /// Where this run started counting (a resumed run starts past 0), for the rate.
    first: u64,
    loss: Option<f64>,
    bar: Option<ProgressBar>,
    text: bool,
    started: Instant,
    last_line: Instant,
    every: Duration,
}

impl StepProgress {
    /// A bar over `total` steps (`Dashboard::Tui`), text lines (`Text`) or nothing (`Silent`),
    /// starting at step `position`.
    pub fn new(label: &str, total: u64, position: u64, dashboard: Dashboard) -> Self {
        let bar = (dashboard == Dashboard::Tui).then(|| {
            let bar = ProgressBar::new(total).with_position(position);
            bar.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{elapsed_precise}] {bar:40} {pos}/{len} steps ({per_sec}, eta {eta}) {msg}",
                )
                .expect("a valid progress template"),
            );
            bar.set_prefix(label.to_string());
            bar
        });
        let now = Instant::now();
        Self {
            label: label.to_string(),
            total,
            done: position,
            first: position,
            loss: None,
            bar,
            text: dashboard == Dashboard::Text,
            started: now,
            last_line: now,
            every: progress_every(),
        }
    }

    /// Shows nothing: for runs inside experiments, which report per run instead.
    pub fn silent() -> Self {
        Self::new("", 0, 0, Dashboard::Silent)
    }

    /// `done` steps so far; in text mode, a line once [`progress_every`] has passed.
    pub fn set(&mut self, done: u64) {
        self.done = done;
        if let Some(bar) = &self.bar {
            bar.set_position(done);
        } else if self.text && self.last_line.elapsed() >= self.every {
            self.last_line = Instant::now();
            println!("{}", self.line());
        }
    }

    /// The latest training loss, shown with the steps.
    pub fn set_loss(&mut self, loss: f64) {
        self.loss = Some(loss);
    }

    /// Shows `message` on the bar, or prints it as a line in text mode.
    pub fn report(&self, message: String) {
        match &self.bar {
            Some(bar) => bar.set_message(message),
            None if self.text => println!("{message}"),
            None => {}
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }

    /// `dqn: steps 1200/30000 (410/s, eta 70 s)  loss 0.0123`.
    fn line(&self) -> String {
        let rate = self.done.saturating_sub(self.first) as f64
            / self.started.elapsed().as_secs_f64().max(1e-9);
        let left = self.total.saturating_sub(self.done) as f64;
        let loss = self
            .loss
            .map_or(String::new(), |l| format!("  loss {l:.4}"));
        format!(
            "{}: steps {}/{} ({rate:.0}/s, eta {:.0} s){loss}",
            self.label,
            self.done,
            self.total,
            left / rate.max(1e-9)
        )
    }
}
