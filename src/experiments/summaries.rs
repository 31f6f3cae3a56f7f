//! A reproduction's `summary.json` read back into each experiment's summary type, for the
//! claims: they work on typed figures, so a figure renamed or dropped by an experiment is an
//! error here, not a claim quietly left undecided.

use super::cdpr::CdprSummary;
use super::ilpo::IlpoSummary;
use super::platformer::PlatformerSummary;
use super::prf::PrfSummary;
use super::pvo::PvoSummary;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// What `pgs reproduce` records beside each experiment's figures (its run time, code and
/// settings), which are not part of the experiment's summary type.
const RUN_RECORD_KEYS: [&str; 3] = ["wall_seconds", "provenance", "settings"];

/// An experiment's figures, or why `summary.json`'s object for it is not one of this version's.
pub type Read<T> = Option<Result<T, String>>;

/// Each experiment's summary, where `summary.json` has one.
#[derive(Debug, Clone, Default)]
pub struct Summaries {
    pub ilpo: Read<IlpoSummary>,
    pub pvo: Read<PvoSummary>,
    pub prf: Read<PrfSummary>,
    pub cdpr: Read<CdprSummary>,
    pub platformer: Read<PlatformerSummary>,
}

impl Summaries {
    /// The experiments of `summary`, the object `pgs reproduce` writes, one key per experiment.
    pub fn from_json(summary: &Value) -> Self {
        Self {
            ilpo: experiment(summary, "ilpo"),
            pvo: experiment(summary, "pvo"),
            prf: experiment(summary, "prf"),
            cdpr: experiment(summary, "cdpr"),
            platformer: experiment(summary, "platformer"),
        }
    }
}

/// `summary[name]` as `T`, without the run record beside its figures.
fn experiment<T: DeserializeOwned>(summary: &Value, name: &str) -> Read<T> {
    let mut figures = summary.get(name)?.as_object()?.clone();
    for key in RUN_RECORD_KEYS {
        figures.remove(key);
    }
    Some(serde_json::from_value(Value::Object(figures)).map_err(|e| e.to_string()))
}
