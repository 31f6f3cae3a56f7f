//! A compact text renderer for burn-train: a line per epoch and split, and a progress line at
//! most every [`progress_every`] within a long split, instead of burn's `CliMetricsRenderer`,
//! which prints a line per batch and floods logs.

use burn::train::logger::{EvaluationProgressLogger, TrainingProgressLogger};
use burn::train::metric::MetricDefinition;
use burn::train::renderer::{
    EvaluationName, MetricState, MetricsRenderer, MetricsRendererEvaluation,
    MetricsRendererTraining,
};
use std::collections::BTreeMap;
use std::time::{Duration, Instant};

/// How often a split still running prints its progress, 30 s unless the environment variable
/// `PGS_PROGRESS_SECONDS` says otherwise: a one-epoch training of many minutes would otherwise be
/// silent until its end.
pub fn progress_every() -> Duration {
    let seconds = std::env::var("PGS_PROGRESS_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .unwrap_or(30.0);
    Duration::from_secs_f64(seconds)
}

/// Prints `epoch 3/20 train: Loss 0.412  Accuracy 81.2` at the end of each split.
pub struct TextRenderer {
    /// `false` collects nothing and prints nothing (a silent dashboard).
    verbose: bool,
    label: String,
    epoch: usize,
    total_epochs: usize,
    split: String,
    names: BTreeMap<String, String>,
    latest: BTreeMap<String, String>,
    /// Items of the current split, when it started, and when its last line was printed.
    split_items: usize,
    split_started: Instant,
    last_line: Instant,
    every: Duration,
}

impl TextRenderer {
    pub fn new(verbose: bool) -> Self {
        Self {
            verbose,
            label: "training".into(),
            epoch: 1,
            total_epochs: 0,
            split: String::new(),
            names: BTreeMap::new(),
            latest: BTreeMap::new(),
            split_items: 0,
            split_started: Instant::now(),
            last_line: Instant::now(),
            every: progress_every(),
        }
    }

    fn record(&mut self, state: MetricState) {
        let entry = match state {
            MetricState::Generic(entry) | MetricState::Numeric(entry, _) => entry,
        };
        if entry.serialized_entry.is_not_available() {
            return;
        }
        let id = format!("{:?}", entry.metric_id);
        self.latest.insert(id, entry.serialized_entry.formatted);
    }

    /// `items 3200/16000 (412/s, eta 31 s)` of the split so far.
    fn progress(&self, items_processed: usize) -> String {
        let seconds = self.split_started.elapsed().as_secs_f64();
        let rate = items_processed as f64 / seconds.max(1e-9);
        let left = self.split_items.saturating_sub(items_processed) as f64;
        format!(
            "items {items_processed}/{} ({rate:.0}/s, eta {:.0} s)",
            self.split_items,
            left / rate.max(1e-9)
        )
    }

    fn line(&self) -> String {
        let metrics: Vec<String> = self
            .latest
            .iter()
            .map(|(id, value)| {
                let name = self.names.get(id).map_or(id.as_str(), String::as_str);
                format!("{name} {value}")
            })
            .collect();
        format!(
            "{} epoch {}/{} {}: {}",
            self.label,
            self.epoch,
            self.total_epochs,
            self.split,
            metrics.join("  ")
        )
    }
}

impl MetricsRendererTraining for TextRenderer {
    fn update_train(&mut self, state: MetricState) {
        self.record(state);
    }

    fn update_valid(&mut self, state: MetricState) {
        self.record(state);
    }
}

impl MetricsRendererEvaluation for TextRenderer {
    fn update_test(&mut self, _name: EvaluationName, state: MetricState) {
        self.record(state);
    }
}

impl TrainingProgressLogger for TextRenderer {
    fn start(
        &mut self,
        total_epochs: usize,
        starting_epoch: usize,
        _items: Option<usize>,
        label: Option<&str>,
    ) {
        self.total_epochs = total_epochs;
        self.epoch = starting_epoch.max(1);
        if let Some(label) = label {
            self.label = label.to_string();
        }
    }

    fn update_epoch(&mut self, epoch: usize) {
        self.epoch = epoch + 1;
    }

    fn start_split(&mut self, split: &str, total_items: usize) {
        self.split = split.to_string();
        self.latest.clear();
        self.split_items = total_items;
        self.split_started = Instant::now();
        self.last_line = self.split_started;
    }

    fn update_split(&mut self, items_processed: usize) {
        if self.verbose && self.last_line.elapsed() >= self.every {
            self.last_line = Instant::now();
            println!("{}  {}", self.line(), self.progress(items_processed));
        }
    }

    fn end_split(&mut self) {
        if self.verbose {
            println!("{}", self.line());
        }
    }

    fn end(&mut self) {}

    /// burn reports every iteration as an event: too fine for a log.
    fn log_event_training(&mut self, _event: String) {}
}

impl EvaluationProgressLogger for TextRenderer {
    fn start_global_progress(&mut self, _total_tests: usize) {}

    fn start_test(&mut self, name: &str, _total_items: usize) {
        self.split = name.to_string();
        self.latest.clear();
    }

    fn update_test_progress(&mut self, _items_processed: usize) {}

    fn end_test(&mut self) {
        if self.verbose {
            println!("{}", self.line());
        }
    }

    fn end_global_progress(&mut self) {}

    fn log_event_evaluation(&mut self, _event: String) {}
}

impl MetricsRenderer for TextRenderer {
    fn manual_close(&mut self) {}

    fn register_metric(&mut self, definition: MetricDefinition) {
        let id = format!("{:?}", definition.metric_id);
        self.names.insert(id, definition.name.to_string());
    }
}
