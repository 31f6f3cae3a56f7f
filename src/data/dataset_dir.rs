//! The dataset directory `pgs demos` writes:
//!
//! ```text
//! demos.json                     manifest: env, observation space, episode lengths and returns
//! observations/episode_00000.npy [T+1, dim] f32, or [T+1, H, W, C] u8
//! actions/episode_00000.npy      [T] int64 — read only by behavioural cloning
//! ```

use super::npy::{read_actions, read_observations, write_actions, write_observations};
use super::{Demonstrations, Episode};
use crate::io::atomic::write_json;
use crate::{Error, Result};
use perceptual_goals_envs::ObservationSpace;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// File name of the manifest.
pub const MANIFEST: &str = "demos.json";
const FORMAT: &str = "perceptual-goals demonstrations v1";

#[derive(Debug, Serialize, Deserialize)]
struct Manifest {
    format: String,
    env: Option<String>,
    observation: ObservationSpace,
    /// How the episodes were produced (free text: policy, share of random actions...).
    source: serde_json::Value,
    episodes: Vec<EpisodeEntry>,
}

#[derive(Debug, Serialize, Deserialize)]
struct EpisodeEntry {
    observations: PathBuf,
    actions: Option<PathBuf>,
    transitions: usize,
    episode_return: Option<f64>,
}

/// Writes `demos` under `dir`; `source` records how they were made.
pub fn save(demos: &Demonstrations, dir: &Path, source: serde_json::Value) -> Result<()> {
    let mut entries = Vec::with_capacity(demos.episodes.len());
    for (i, episode) in demos.episodes.iter().enumerate() {
        let observations = PathBuf::from(format!("observations/episode_{i:05}.npy"));
        write_observations(&dir.join(&observations), &episode.observations)?;
        let actions = match &episode.actions {
            Some(actions) => {
                let path = PathBuf::from(format!("actions/episode_{i:05}.npy"));
                write_actions(&dir.join(&path), actions)?;
                Some(path)
            }
            None => None,
        };
        entries.push(EpisodeEntry {
            observations,
            actions,
            transitions: episode.transitions(),
            episode_return: episode.episode_return,
        });
    }
    // The manifest goes last: a directory without one is not a dataset yet.
    write_json(
        &dir.join(MANIFEST),
        &Manifest {
            format: FORMAT.into(),
            env: demos.env.clone(),
            observation: demos.space,
            source,
            episodes: entries,
        },
    )
}

fn read_manifest(dir: &Path) -> Result<Manifest> {
    let path = dir.join(MANIFEST);
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let manifest: Manifest = serde_json::from_str(&text)
        .map_err(|e| Error::data(&path, format!("corrupt manifest: {e}")))?;
    if manifest.format != FORMAT {
        return Err(Error::data(
            &path,
            format!("unknown format '{}', expected '{FORMAT}'", manifest.format),
        ));
    }
    Ok(manifest)
}

/// Loads the observations of a dataset directory, without actions.
pub fn load(dir: &Path) -> Result<Demonstrations> {
    let manifest = read_manifest(dir)?;
    let episodes = manifest
        .episodes
        .iter()
        .map(|entry| {
            let path = dir.join(&entry.observations);
            let observations = read_observations(&path)?;
            if observations.len() != entry.transitions + 1 {
                return Err(Error::data(
                    &path,
                    format!(
                        "holds {} observations, the manifest says {}",
                        observations.len(),
                        entry.transitions + 1
                    ),
                ));
            }
            Ok(Episode {
                observations,
                actions: None,
                episode_return: entry.episode_return,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let demos = Demonstrations::new(episodes, manifest.env, &|i| {
        dir.join(&manifest.episodes[i].observations)
    })?;
    if demos.space != manifest.observation {
        return Err(Error::data(
            dir.join(MANIFEST),
            format!(
                "declares {:?} observations but the files hold {:?}",
                manifest.observation, demos.space
            ),
        ));
    }
    Ok(demos)
}

/// Loads a dataset directory with its actions (for behavioural cloning).
pub fn load_with_actions(dir: &Path) -> Result<Demonstrations> {
    let manifest = read_manifest(dir)?;
    let mut demos = load(dir)?;
    for (episode, entry) in demos.episodes.iter_mut().zip(&manifest.episodes) {
        let Some(actions) = &entry.actions else {
            return Err(Error::data(
                dir.join(MANIFEST),
                format!(
                    "{} has no actions file; BC needs actions",
                    entry.observations.display()
                ),
            ));
        };
        episode.actions = Some(read_actions(&dir.join(actions))?);
    }
    Demonstrations::new(demos.episodes, demos.env, &|i| {
        dir.join(
            manifest.episodes[i]
                .actions
                .as_deref()
                .unwrap_or(Path::new(MANIFEST)),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use perceptual_goals_envs::Observation;

    fn demos() -> Demonstrations {
        let episode = |n: usize| Episode {
            observations: (0..=n)
                .map(|i| Observation::Vector(vec![i as f32, 1.0]))
                .collect(),
            actions: Some(vec![1; n]),
            episode_return: Some(n as f64),
        };
        Demonstrations::new(
            vec![episode(3), episode(2)],
            Some("cartpole".into()),
            &|_| PathBuf::new(),
        )
        .unwrap()
    }

    #[test]
    fn round_trips_with_actions_kept_apart() {
        let dir = tempfile::tempdir().unwrap();
        let original = demos();
        save(&original, dir.path(), serde_json::json!({"policy": "test"})).unwrap();
        let observed = load(dir.path()).unwrap();
        assert!(observed.episodes.iter().all(|e| e.actions.is_none()));
        assert_eq!(observed.transitions(), 5);
        assert_eq!(observed.mean_return(), Some(2.5));
        assert_eq!(load_with_actions(dir.path()).unwrap(), original);
        assert_eq!(super::super::load(dir.path()).unwrap(), observed);
    }

    #[test]
    fn names_missing_and_corrupt_files() {
        let dir = tempfile::tempdir().unwrap();
        save(&demos(), dir.path(), serde_json::Value::Null).unwrap();
        std::fs::remove_file(dir.path().join("observations/episode_00001.npy")).unwrap();
        let err = load(dir.path()).unwrap_err().to_string();
        assert!(err.contains("episode_00001.npy"), "{err}");

        std::fs::write(dir.path().join(MANIFEST), "{ not json").unwrap();
        let err = load(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("demos.json") && err.contains("corrupt manifest"),
            "{err}"
        );
    }
}
