//! Saves and restores ILPO's remapping (step 2) at its evaluation points, so that a run stopped
//! at one and resumed gives the curve and the final network of the run that never stopped:
//! the remapping network, Adam's state, the replay buffer with each transition's latent label
//! (and importance weight), the random generator's position and the unfinished episode.
//!
//! Each save writes a new generation of files (`remap-<g>.bpk`, `optimizer-<g>.bin`,
//! `replay-<g>/`), then `state.json` (atomically) naming it, then removes the generation before:
//! a crash while saving leaves the previous checkpoint whole.

use super::IlpoConfig;
use crate::io::atomic::{write_atomic, write_json};
use crate::io::module_file::{load_module, save_module};
use crate::rl::evaluation::CurvePoint;
use crate::rl::replay::ReplayBuffer;
use crate::train::seeding::{RngPosition, RunRng};
use crate::{Error, Result};
use burn::optim::ModuleOptimizer;
use burn::tensor::Bytes;
use perceptual_goals_models::ActionRemapNetwork;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The directory a remapping keeps its checkpoint in.
#[derive(Debug, Clone)]
pub struct RemapCheckpoint {
    dir: PathBuf,
}

/// Everything of a remapping run but its networks, buffer and optimizer.
#[derive(Serialize, Deserialize)]
struct State {
    generation: u64,
    /// The run's settings: a checkpoint resumes only the run it was saved by.
    config: IlpoConfig,
    seed: u64,
    /// Environment steps taken.
    step: usize,
    curve: Vec<CurvePoint>,
    labels: Vec<i64>,
    weights: Vec<f32>,
    rng: RngPosition,
    episodes: usize,
    episode_actions: Vec<usize>,
}

/// A remapping run's state at an evaluation point.
pub(super) struct RemapState {
    pub step: usize,
    pub curve: Vec<CurvePoint>,
    pub labels: Vec<i64>,
    pub weights: Vec<f32>,
    pub rng: RunRng,
    pub episodes: usize,
    pub episode_actions: Vec<usize>,
    pub remap: ActionRemapNetwork,
    pub optimizer: ModuleOptimizer,
    pub buffer: ReplayBuffer,
}

impl RemapCheckpoint {
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Whether a complete checkpoint is there.
    pub fn exists(&self) -> bool {
        self.state_path().is_file()
    }

    fn state_path(&self) -> PathBuf {
        self.dir.join("state.json")
    }

    fn file(&self, what: &str, generation: u64) -> PathBuf {
        self.dir.join(format!("{what}-{generation}.bin"))
    }

    fn replay_dir(&self, generation: u64) -> PathBuf {
        self.dir.join(format!("replay-{generation}"))
    }

    fn read_state(&self) -> Result<State> {
        let path = self.state_path();
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::data(&path, format!("corrupt remapping checkpoint: {e}")))
    }

    /// Saves `state` of the run of `config` seeded `seed` as a new generation.
    pub(super) fn save(&self, state: &RemapState, config: &IlpoConfig, seed: u64) -> Result<()> {
        std::fs::create_dir_all(&self.dir).map_err(|e| Error::io(&self.dir, e))?;
        let previous = self.read_state().ok().map(|s| s.generation);
        let generation = previous.map_or(0, |g| g + 1);
        save_module(&state.remap, &self.file("remap", generation))?;
        let optimizer = state
            .optimizer
            .into_bytes()
            .map_err(|e| Error::Model(format!("cannot serialise the optimizer: {e}")))?;
        write_atomic(&self.file("optimizer", generation), &optimizer)?;
        state.buffer.save(&self.replay_dir(generation))?;
        write_json(
            &self.state_path(),
            &State {
                generation,
                config: config.clone(),
                seed,
                step: state.step,
                curve: state.curve.clone(),
                labels: state.labels.clone(),
                weights: state.weights.clone(),
                rng: RngPosition::of(&state.rng),
                episodes: state.episodes,
                episode_actions: state.episode_actions.clone(),
            },
        )?;
        if let Some(old) = previous {
            let _ = std::fs::remove_file(self.file("remap", old));
            let _ = std::fs::remove_file(self.file("optimizer", old));
            let _ = std::fs::remove_dir_all(self.replay_dir(old));
        }
        Ok(())
    }

    /// The state saved by the run of `config` seeded `seed`, its networks loaded into `fresh`
    /// and `optimizer` (built as that run built them); an error naming what differs if another
    /// run saved it.
    pub(super) fn load(
        &self,
        config: &IlpoConfig,
        seed: u64,
        fresh: ActionRemapNetwork,
        optimizer: ModuleOptimizer,
    ) -> Result<RemapState> {
        let state = self.read_state()?;
        if state.seed != seed || &state.config != config {
            return Err(Error::data(
                self.state_path(),
                format!(
                    "this checkpoint is of another remapping (seed {}, or other settings); \
                     remove {} to start afresh",
                    state.seed,
                    self.dir.display()
                ),
            ));
        }
        let generation = state.generation;
        let remap = load_module(fresh, &self.file("remap", generation))?;
        let optimizer_path = self.file("optimizer", generation);
        let bytes = std::fs::read(&optimizer_path).map_err(|e| Error::io(&optimizer_path, e))?;
        let optimizer = optimizer
            .from_bytes(Bytes::from_bytes_vec(bytes))
            .map_err(|e| Error::data(&optimizer_path, format!("corrupt optimizer state: {e}")))?;
        let buffer = ReplayBuffer::load(&self.replay_dir(generation))?;
        if state.labels.len() != buffer.len() {
            return Err(Error::data(
                self.state_path(),
                format!(
                    "{} latent labels for {} stored transitions",
                    state.labels.len(),
                    buffer.len()
                ),
            ));
        }
        Ok(RemapState {
            step: state.step,
            curve: state.curve,
            labels: state.labels,
            weights: state.weights,
            rng: state.rng.restore(),
            episodes: state.episodes,
            episode_actions: state.episode_actions,
            remap,
            optimizer,
            buffer,
        })
    }
}
