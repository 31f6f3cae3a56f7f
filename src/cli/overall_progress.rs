//! The progress of a whole reproduction: on a terminal, one bar over its experiments with the
//! one running and an ETA from the finished ones' measured times; otherwise a line each.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use perceptual_goals::train::learner::Dashboard;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// What the ETA is computed from, shared with the bar, which redraws it every second.
#[derive(Debug, Default)]
struct Timing {
    total: usize,
    done: usize,
    /// When the running experiment began.
    current: Option<Instant>,
    /// Seconds each experiment that ran (not one kept from before) took.
    measured: Vec<f64>,
}

impl Timing {
    /// The mean time of the experiments that ran, and how long the running one has run.
    fn pace(&self) -> Option<(f64, f64)> {
        if self.measured.is_empty() {
            return None;
        }
        let each = self.measured.iter().sum::<f64>() / self.measured.len() as f64;
        let running = self
            .current
            .map_or(0.0, |began| began.elapsed().as_secs_f64());
        Some((each, running))
    }

    /// `, eta 12 min` while experiments are left: the time left if each experiment to come
    /// takes as long as the finished ones did on average.
    fn eta(&self) -> String {
        let left = self.total.saturating_sub(self.done);
        if left == 0 {
            return String::new();
        }
        let Some((each, running)) = self.pace() else {
            return ", eta after the first experiment".into();
        };
        if running <= each {
            return format!(", eta {}", shown(each * left as f64 - running));
        }
        // The running one has outlasted the mean: only the ones after it can be estimated.
        match left - 1 {
            0 => ", eta unknown (past the mean)".into(),
            after => format!(", eta > {}", shown(each * after as f64)),
        }
    }
}

pub struct OverallProgress {
    bar: Option<ProgressBar>,
    timing: Arc<Mutex<Timing>>,
    started: Instant,
}

impl OverallProgress {
    /// Progress over `total` experiments, a bar when `dashboard` is the terminal's.
    pub fn new(total: usize, dashboard: Dashboard) -> Self {
        let timing = Arc::new(Mutex::new(Timing {
            total,
            ..Timing::default()
        }));
        let bar = (dashboard == Dashboard::Tui).then(|| {
            let shared = Arc::clone(&timing);
            let bar = ProgressBar::new(total as u64);
            bar.set_style(
                ProgressStyle::with_template(
                    "reproduce [{elapsed_precise}] {bar:20} {pos}/{len} experiments  {msg}{units_eta}",
                )
                .expect("a valid progress template")
                .with_key(
                    "units_eta",
                    move |_: &ProgressState, out: &mut dyn std::fmt::Write| {
                        let eta = shared.lock().map_or(String::new(), |t| t.eta());
                        let _ = out.write_str(&eta);
                    },
                ),
            );
            // The clock and the ETA move between experiments, which last minutes to hours.
            bar.enable_steady_tick(Duration::from_secs(1));
            bar
        });
        Self {
            bar,
            timing,
            started: Instant::now(),
        }
    }

    fn timing(&self) -> std::sync::MutexGuard<'_, Timing> {
        self.timing.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Experiment `name` begins.
    pub fn begin(&mut self, name: &str) {
        let (done, total) = {
            let mut timing = self.timing();
            timing.current = Some(Instant::now());
            (timing.done, timing.total)
        };
        match &self.bar {
            Some(bar) => bar.set_message(format!("now: {name}")),
            None => println!(
                "experiment {}/{total}: {name} ({:.0} s so far)",
                done + 1,
                self.started.elapsed().as_secs_f64()
            ),
        }
    }

    /// A line above the bar, or on its own.
    pub fn note(&self, line: String) {
        match &self.bar {
            Some(bar) => bar.println(line),
            None => println!("{line}"),
        }
    }

    /// The current experiment ends; `ran` says whether it ran (its time then counts for the
    /// ETA) or was kept from before.
    pub fn end(&mut self, ran: bool) {
        let done = {
            let mut timing = self.timing();
            if let Some(began) = timing.current.take()
                && ran
            {
                timing.measured.push(began.elapsed().as_secs_f64());
            }
            timing.done += 1;
            timing.done
        };
        if let Some(bar) = &self.bar {
            bar.set_position(done as u64);
        }
    }

    pub fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_with_message(format!(
                "done in {}",
                shown(self.started.elapsed().as_secs_f64())
            ));
        }
    }
}

/// `42 s`, `12 min`, `3.4 h`.
fn shown(seconds: f64) -> String {
    match seconds {
        s if s < 90.0 => format!("{s:.0} s"),
        s if s < 5400.0 => format!("{:.0} min", s / 60.0),
        s => format!("{:.1} h", s / 3600.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_eta_counts_the_experiments_left_at_the_finished_ones_mean() {
        let mut timing = Timing {
            total: 4,
            ..Timing::default()
        };
        assert_eq!(timing.eta(), ", eta after the first experiment");
        timing.measured = vec![100.0, 200.0];
        timing.done = 2;
        assert_eq!(timing.eta(), ", eta 5 min");
        // The next one has run 400 s, past the mean of 150 s.
        timing.current = Some(Instant::now() - Duration::from_secs(400));
        assert_eq!(timing.eta(), ", eta > 2 min");
        timing.done = 4;
        assert_eq!(timing.eta(), "");
        assert_eq!(shown(3.0 * 3600.0), "3.0 h");
    }
}
