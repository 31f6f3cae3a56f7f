//! The output contract of every run: `config.json`, `metrics.csv`, `summary.json`,
//! figures and checkpoints in one directory, each written atomically.

use crate::io::atomic::write_json;
use crate::io::csv_table::write_csv;
use crate::{Error, Result};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// The figures every run reports, plus the method's own (`extra`, flattened into the JSON).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub method: String,
    pub env: String,
    pub seed: u64,
    /// Environment interaction that produced the reported policy (evaluation excluded).
    pub env_steps: usize,
    /// Demonstration transitions the method learned from (0 for pure RL).
    pub demo_transitions: usize,
    pub wall_seconds: f64,
    pub eval_return_mean: Option<f64>,
    pub eval_return_std: Option<f64>,
    pub eval_episodes: usize,
    #[serde(flatten)]
    pub extra: serde_json::Map<String, serde_json::Value>,
}

/// A run's output directory.
pub struct RunDir {
    dir: PathBuf,
}

impl RunDir {
    pub fn create(dir: impl Into<PathBuf>) -> Result<Self> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        Ok(Self { dir })
    }

    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    pub fn write_config(&self, config: &impl Serialize) -> Result<()> {
        write_json(&self.path("config.json"), config)
    }

    pub fn write_summary(&self, summary: &Summary) -> Result<()> {
        write_json(&self.path("summary.json"), summary)
    }

    /// `metrics.csv`: a header, then one row per evaluation point (empty cells for `None`).
    pub fn write_metrics(&self, header: &[&str], rows: &[Vec<Option<f64>>]) -> Result<()> {
        let cells = rows.iter().map(|row| {
            row.iter()
                .map(|c| c.map_or(String::new(), |v| v.to_string()))
                .collect::<Vec<_>>()
        });
        write_csv(&self.path("metrics.csv"), header, cells)
    }
}
