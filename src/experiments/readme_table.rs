//! The README's results table, generated from a reproduction's `summary.json`: the claims
//! checked against its figures, under a line saying which code, CPU and day made them. The
//! README holds exactly what [`readme_table`] prints for `docs/results/quick`, so its figures
//! are one run's and carry no history.

use super::Summaries;
use super::claims::{CLAIMS_RULE, check_claims, claims_table};
use crate::io::provenance::Cpu;
use crate::{Error, Result};
use serde_json::Value;
use std::path::Path;

/// The README's results section body for the reproduction whose `summary.json` is in `dir`.
pub fn readme_table(dir: &Path) -> Result<String> {
    let path = dir.join("summary.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Error::Config(format!("{}: {e}", path.display())))?;
    let summary: Value = serde_json::from_str(&text).map_err(|e| {
        Error::Config(format!(
            "{}: not a reproduction summary: {e}",
            path.display()
        ))
    })?;
    if !summary.is_object() {
        return Err(Error::Config(format!(
            "{}: not a reproduction summary (not a JSON object)",
            path.display()
        )));
    }
    Ok(format!(
        "{}\n\n{CLAIMS_RULE}\n\n{}",
        origin_line(&summary),
        claims_table(&check_claims(&Summaries::from_json(&summary))).trim_end()
    ))
}

/// Which code, CPU, day and split the figures come from, and how long the run took.
fn origin_line(summary: &Value) -> String {
    let short = |commit: &str| format!("`{}`", &commit[..commit.len().min(10)]);
    let origin = match (
        summary["commit"].as_str(),
        summary["mixed_origins"].as_array(),
    ) {
        (Some(commit), _) if summary["dirty"].as_bool() == Some(true) => format!(
            "one `pgs reproduce` run of commit {} with uncommitted changes",
            short(commit)
        ),
        (Some(commit), _) => format!("one `pgs reproduce` run of commit {}", short(commit)),
        (None, Some(origins)) => format!(
            "experiments of different code assembled with `--allow-mixed` ({})",
            origins
                .iter()
                .filter_map(Value::as_str)
                .collect::<Vec<_>>()
                .join("; ")
        ),
        (None, None) => "a summary that records neither its commit nor its CPU".into(),
    };
    let cpu = serde_json::from_value::<Cpu>(summary["cpu"].clone())
        .map_or(String::new(), |cpu| format!(" on {}", cpu.shown()));
    let date = summary["date"]
        .as_str()
        .map_or(String::new(), |date| format!(", {date}"));
    let hours = summary["wall_seconds"].as_f64().map_or(String::new(), |s| {
        format!(", {:.1} h of wall time", s / 3600.0)
    });
    let splits = splits_of(summary);
    let split = if splits.is_empty() {
        "a split the summary does not record".into()
    } else {
        format!("the {} split", splits.join(" and "))
    };
    format!(
        "Figures of {origin} ({}){cpu}{date}{hours}; reported on {split}.",
        experiments_of(summary)
    )
}

/// The experiments the summary holds, in its order.
fn experiments_of(summary: &Value) -> String {
    let names: Vec<&str> = summary
        .as_object()
        .into_iter()
        .flatten()
        .filter(|(_, value)| value.get("wall_seconds").is_some())
        .map(|(name, _)| name.as_str())
        .collect();
    names.join(", ")
}

/// The splits the experiments' figures come from (each experiment's `split`).
fn splits_of(summary: &Value) -> Vec<String> {
    let mut splits: Vec<String> = summary
        .as_object()
        .into_iter()
        .flatten()
        .filter_map(|(_, value)| value.get("split")?.as_str().map(String::from))
        .collect();
    splits.sort();
    splits.dedup();
    splits
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_names_its_run_and_recomputes_the_verdicts() {
        let dir = tempfile::tempdir().unwrap();
        let summary = serde_json::json!({
            "commit": "0123456789abcdef0123456789abcdef01234567", "dirty": false,
            "cpu": { "model_name": "AMD EPYC", "family": 26, "model": 2, "avx512": true,
                     "cores": 2 },
            "date": "2026-12-25T07:45:14Z", "wall_seconds": 7200.0,
            "platformer": { "wall_seconds": 1.0, "split": "test",
                "env_steps_per_second": 9000.0, "expert_success_easy": 1.0,
                "pvo": { "value_spearman": { "mean": 0.9, "per_level": [] } },
                "ilpo": { "easy": { "success": 0.8,
                                    "success_per_seed": [0.8, 0.9, 0.7, 0.8, 0.8] } },
                "bco": { "easy": { "success": 0.1,
                                   "success_per_seed": [0.1, 0.0, 0.2, 0.1, 0.1] } } },
            // Stored verdicts are not what the table shows: it decides them anew.
            "claims": [],
        });
        std::fs::write(dir.path().join("summary.json"), summary.to_string()).unwrap();
        let table = readme_table(dir.path()).unwrap();
        assert!(
            table.starts_with(
                "Figures of one `pgs reproduce` run of commit `0123456789` (platformer) on AMD EPYC"
            ),
            "{table}"
        );
        assert!(
            table.contains("AMD EPYC (family 26 model 2, AVX-512), 2 cores"),
            "{table}"
        );
        assert!(
            table.contains("2.0 h of wall time; reported on the test split"),
            "{table}"
        );
        assert!(
            table.contains(
                "| platformer | easy level: image ILPO collects the coin more often than BCO |"
            ),
            "{table}"
        );
        let easy = table
            .lines()
            .find(|line| line.contains("easy level"))
            .unwrap();
        assert!(easy.ends_with("| holds |"), "{table}");
    }

    #[test]
    fn a_missing_or_malformed_summary_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let missing = readme_table(dir.path()).unwrap_err().to_string();
        assert!(missing.contains("summary.json"), "{missing}");
        std::fs::write(dir.path().join("summary.json"), "[1, 2]").unwrap();
        let malformed = readme_table(dir.path()).unwrap_err().to_string();
        assert!(
            malformed.contains("not a reproduction summary"),
            "{malformed}"
        );
    }

    #[test]
    fn a_summary_of_mixed_or_unrecorded_code_says_so() {
        let line = |summary: Value| origin_line(&summary);
        let mixed = line(serde_json::json!({
            "commit": null, "mixed_origins": ["prf from commit abc", "ilpo from commit def"] }));
        assert!(
            mixed.starts_with("Figures of experiments of different code assembled with `--allow-mixed` (prf from commit abc; ilpo from commit def)"),
            "{mixed}"
        );
        let unrecorded = line(serde_json::json!({ "prf": { "wall_seconds": 3.0 } }));
        assert!(
            unrecorded.contains("records neither its commit nor its CPU (prf)")
                && unrecorded.ends_with("a split the summary does not record."),
            "{unrecorded}"
        );
    }
}
