//! A chapter's pin: the commit whose code every unit of its full run must have, and the
//! settings they run with, kept in `OUT/pin.json` beside the units and committed with them.
//! The main line may change while the units run; a unit whose code differs from the pin's is
//! stale, and an assembled report takes none.

use crate::io::atomic::write_json;
use crate::io::provenance::Provenance;
use crate::io::same_code::code_differs;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The pin's file in a chapter's output directory.
pub const PIN_FILE: &str = "pin.json";

/// A chapter's pinned commit and settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Pin {
    pub experiment: String,
    pub commit: String,
    /// [`super::unit_record::settings_hash`] of `settings`.
    pub settings_hash: String,
    pub settings: serde_json::Value,
}

impl Pin {
    /// The pin in `out`, if the chapter was pinned.
    pub fn read(out: &Path) -> Result<Option<Self>> {
        let path = out.join(PIN_FILE);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Ok(None);
        };
        serde_json::from_str(&text)
            .map(Some)
            .map_err(|e| Error::data(&path, format!("not a chapter's pin: {e}")))
    }

    /// Writes the pin into `out`, atomically.
    pub fn write(&self, out: &Path) -> Result<()> {
        write_json(&out.join(PIN_FILE), self)
    }
}

/// Why a unit's results do not stand for the pinned code's.
#[derive(Debug, Clone, PartialEq)]
pub enum Stale {
    /// It ran from a tree with uncommitted changes (or one whose state was unknown).
    Uncommitted,
    /// It ran from this commit, whose experiments' code differs from the pin's.
    OtherCode(String),
    /// Its commit could not be compared with the pin's: why.
    Unknown(String),
}

impl std::fmt::Display for Stale {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stale::Uncommitted => write!(f, "ran from uncommitted code"),
            Stale::OtherCode(commit) => {
                write!(
                    f,
                    "ran from commit {}, whose code differs from the pin's",
                    short(commit)
                )
            }
            Stale::Unknown(why) => write!(f, "{why}"),
        }
    }
}

fn short(commit: &str) -> &str {
    &commit[..commit.len().min(10)]
}

/// Judges units against a pinned commit: a unit is stale exactly when it ran from uncommitted
/// code or from a commit whose experiments' code ([`code_differs`]) differs from the pin's.
pub struct PinnedCode {
    root: PathBuf,
    commit: String,
    /// Each commit compared so far, and whether its code differs (or why it could not be told).
    compared: Mutex<BTreeMap<String, std::result::Result<bool, String>>>,
}

impl PinnedCode {
    /// Judges against `commit` with the repository at `root`.
    pub fn new(root: &Path, commit: &str) -> Self {
        Self {
            root: root.to_path_buf(),
            commit: commit.to_string(),
            compared: Mutex::new(BTreeMap::new()),
        }
    }

    /// Judges against `commit` with the repository this crate was built from.
    pub fn of_this_build(commit: &str) -> Self {
        Self::new(Path::new(env!("CARGO_MANIFEST_DIR")), commit)
    }

    /// The pinned commit.
    pub fn commit(&self) -> &str {
        &self.commit
    }

    /// Why a unit that ran from `provenance` is stale, or `None` when its results stand.
    pub fn stale(&self, provenance: &Provenance) -> Option<Stale> {
        let commit = match (&provenance.commit, provenance.dirty) {
            (Some(commit), Some(false)) => commit,
            (Some(_), _) => return Some(Stale::Uncommitted),
            (None, _) => return Some(Stale::Unknown("ran from no recorded commit".into())),
        };
        let mut compared = self.compared.lock().expect("no comparison panicked");
        let differs = compared
            .entry(commit.clone())
            .or_insert_with(|| {
                code_differs(&self.root, commit, &self.commit).map_err(|e| e.to_string())
            })
            .clone();
        match differs {
            Ok(false) => None,
            Ok(true) => Some(Stale::OtherCode(commit.clone())),
            Err(why) => Some(Stale::Unknown(why)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::provenance::Cpu;

    fn ran_from(commit: Option<&str>, dirty: Option<bool>) -> Provenance {
        Provenance {
            commit: commit.map(String::from),
            dirty,
            cpu: Cpu::detect(),
            date: "2026-12-25T07:45:14Z".into(),
        }
    }

    #[test]
    fn a_unit_from_the_pinned_commit_stands_and_one_from_uncommitted_code_is_stale() {
        let here = Provenance::of_this_build();
        let head = here.commit.clone().expect("built from a git checkout");
        let pinned = PinnedCode::of_this_build(&head);
        assert_eq!(pinned.stale(&ran_from(Some(&head), Some(false))), None);
        assert_eq!(
            pinned.stale(&ran_from(Some(&head), Some(true))),
            Some(Stale::Uncommitted)
        );
        assert_eq!(
            pinned.stale(&ran_from(Some(&head), None)),
            Some(Stale::Uncommitted),
            "an unknown tree state is no committed code"
        );
        let unknown = pinned.stale(&ran_from(Some(&"0".repeat(40)), Some(false)));
        assert!(
            matches!(&unknown, Some(Stale::Unknown(why)) if why.contains(&"0".repeat(40))),
            "{unknown:?}"
        );
    }

    #[test]
    fn a_pin_round_trips_and_a_bad_one_is_named() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(Pin::read(dir.path()).unwrap(), None);
        let pin = Pin {
            experiment: "ilpo".into(),
            commit: "a".repeat(40),
            settings_hash: "0123456789abcdef".into(),
            settings: serde_json::json!({"seeds": 50}),
        };
        pin.write(dir.path()).unwrap();
        assert_eq!(Pin::read(dir.path()).unwrap(), Some(pin));
        std::fs::write(dir.path().join(PIN_FILE), "{}").unwrap();
        let error = Pin::read(dir.path()).unwrap_err().to_string();
        assert!(error.contains(PIN_FILE), "{error}");
    }
}
