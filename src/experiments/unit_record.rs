//! What every finished unit records beside its results: the code, machine and day it ran on,
//! the settings it ran with and its wall time, so that a unit run in one process, on one
//! commit, can be judged by a later one before its results are used.

use crate::io::provenance::Provenance;
use crate::{Error, Result};
use serde::de::{DeserializeOwned, IgnoredAny};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// How a unit ran.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UnitRun {
    /// The code, machine and day it ran on (`date`: when it finished).
    pub provenance: Provenance,
    /// [`settings_hash`] of the experiment's settings.
    pub settings: String,
    /// The commit the chapter was pinned to when it ran, for a full run unit by unit.
    pub pin: Option<String>,
    pub wall_seconds: f64,
}

/// A unit's record file: how it ran, and its results.
#[derive(Serialize, Deserialize)]
pub struct UnitFile<T> {
    pub run: UnitRun,
    pub record: T,
}

/// Unit file `path`, if there is one; an error names a file that is no unit record.
pub fn read_unit_file<T: DeserializeOwned>(path: &Path) -> Result<Option<UnitFile<T>>> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(None);
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| Error::data(path, format!("not a finished unit's record: {e}")))
}

/// How the unit recorded at `path` ran, without reading its results.
pub fn read_unit_run(path: &Path) -> Result<Option<UnitRun>> {
    Ok(read_unit_file::<IgnoredAny>(path)?.map(|file| file.run))
}

/// A short, stable digest of an experiment's settings (64-bit FNV-1a of their JSON, in hex):
/// what a unit records to say which settings it ran with. Left out are the keys that say how
/// trainings are scheduled, not what they compute: `workers` (how many run at once, which
/// differs between machines) and every `lockstep` (seeds trained as one batched computation,
/// which gives each seed the run it has alone: `tests/dqn.rs`, `tests/ilpo.rs`).
pub fn settings_hash(settings: &serde_json::Value) -> String {
    let mut settings = settings.clone();
    if let Some(object) = settings.as_object_mut() {
        object.remove("workers");
    }
    remove_lockstep(&mut settings);
    let text = settings.to_string();
    let hash = text.bytes().fold(0xcbf2_9ce4_8422_2325_u64, |hash, byte| {
        (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3)
    });
    format!("{hash:016x}")
}

/// Removes every `lockstep` key, at any depth.
fn remove_lockstep(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::Object(object) => {
            object.remove("lockstep");
            object.values_mut().for_each(remove_lockstep);
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(remove_lockstep),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_settings_hash_ignores_workers_and_lockstep_and_nothing_else() {
        let settings = json!({"seeds": 5, "workers": 2, "ilpo": {"epochs": 1000}});
        let hash = settings_hash(&settings);
        assert_eq!(hash.len(), 16);
        assert_eq!(
            hash,
            settings_hash(&json!({"seeds": 5, "workers": 16, "ilpo": {"epochs": 1000}}))
        );
        assert_eq!(
            hash,
            settings_hash(&json!({"seeds": 5, "ilpo": {"epochs": 1000, "lockstep": true}}))
        );
        assert_ne!(
            hash,
            settings_hash(&json!({"seeds": 5, "workers": 2, "ilpo": {"epochs": 999}}))
        );
        assert_ne!(
            hash,
            settings_hash(&json!({"seeds": 5, "ilpo": {"epochs": 1000, "locksteps": true}}))
        );
    }

    #[test]
    fn a_file_that_is_no_unit_record_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.json");
        assert!(read_unit_run(&path).unwrap().is_none());
        std::fs::write(&path, "[1, 2]").unwrap();
        let error = read_unit_run(&path).unwrap_err().to_string();
        assert!(error.contains("a.json"), "{error}");
    }
}
