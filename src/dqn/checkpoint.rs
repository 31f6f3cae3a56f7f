//! Saves and restores a DQN run so `--resume` continues it and a crash loses at most one
//! evaluation interval.
//!
//! Each save writes a new generation of network files, then `state.json` (atomically) naming
//! that generation, then deletes older generations: whatever moment a crash hits, `state.json`
//! names a complete set of files. The replay buffer is not saved (it can hold gigabytes of
//! frames); a resumed run refills it, waiting `learning_starts` steps again before updating.

use super::trainer::{DqnTrainer, EvalPoint, adam};
use super::{DqnConfig, trainer::build_network};
use crate::atomic::write_json;
use crate::module_file::{load_module, save_module};
use crate::replay::ReplayBuffer;
use crate::{Error, Result};
use burn::prelude::*;
use burn::tensor::Bytes;
use perceptual_goals_envs::EnvSpec;
use rand::SeedableRng;
use rand::rngs::StdRng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The checkpoint directory of a run.
pub struct DqnCheckpoint {
    dir: PathBuf,
}

#[derive(Serialize, Deserialize)]
struct State {
    generation: u64,
    config: DqnConfig,
    spec: EnvSpec,
    seed: u64,
    env_steps: usize,
    gradient_steps: usize,
    episodes: usize,
    evaluations: Vec<EvalPoint>,
    best: Option<EvalPoint>,
    wall_seconds: f64,
}

impl DqnCheckpoint {
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self { dir: dir.into() }
    }

    /// True when a complete checkpoint is present.
    pub fn exists(&self) -> bool {
        self.state_path().is_file()
    }

    fn state_path(&self) -> PathBuf {
        self.dir.join("state.json")
    }

    fn file(&self, what: &str, generation: u64) -> PathBuf {
        self.dir.join(format!("{what}-{generation}.bpk"))
    }

    /// Saves the trainer's state as a new generation.
    pub fn save(&self, trainer: &DqnTrainer) -> Result<()> {
        let previous = self.read_state().ok().map(|s| s.generation);
        let generation = previous.map_or(0, |g| g + 1);
        save_module(&trainer.online, &self.file("online", generation))?;
        save_module(&trainer.target, &self.file("target", generation))?;
        if let Some((_, best)) = &trainer.best {
            save_module(best, &self.file("best", generation))?;
        }
        let optimizer = trainer
            .optimizer
            .into_bytes()
            .map_err(|e| Error::Model(format!("cannot serialise the optimizer: {e}")))?;
        crate::atomic::write_atomic(&self.file("optimizer", generation), &optimizer)?;
        write_json(
            &self.state_path(),
            &State {
                generation,
                config: trainer.config.clone(),
                spec: trainer.spec.clone(),
                seed: trainer.seed,
                env_steps: trainer.env_steps,
                gradient_steps: trainer.gradient_steps,
                episodes: trainer.episodes,
                evaluations: trainer.evaluations.clone(),
                best: trainer.best.as_ref().map(|(p, _)| p.clone()),
                wall_seconds: trainer
                    .evaluations
                    .last()
                    .map_or(trainer.wall_seconds_before, |p| p.wall_seconds),
            },
        )?;
        if let Some(old) = previous {
            for what in ["online", "target", "best", "optimizer"] {
                let _ = std::fs::remove_file(self.file(what, old));
            }
        }
        Ok(())
    }

    fn read_state(&self) -> Result<State> {
        let path = self.state_path();
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        serde_json::from_str(&text)
            .map_err(|e| Error::data(&path, format!("corrupt checkpoint state: {e}")))
    }

    /// Restores a trainer on `device`. `total_env_steps` may be raised to train further.
    pub fn load(&self, device: &Device, total_env_steps: Option<usize>) -> Result<DqnTrainer> {
        let state = self.read_state()?;
        let mut config = state.config;
        if let Some(total) = total_env_steps {
            config.total_env_steps = total;
        }
        let device = device.clone().autodiff();
        let generation = state.generation;
        let fresh = || build_network(&config.network, &state.spec, &device);
        let online = load_module(fresh()?, &self.file("online", generation))?;
        let target = load_module(fresh()?, &self.file("target", generation))?.valid();
        let best = match state.best {
            Some(point) => Some((
                point,
                load_module(fresh()?, &self.file("best", generation))?.valid(),
            )),
            None => None,
        };
        let optimizer_path = self.file("optimizer", generation);
        let bytes = std::fs::read(&optimizer_path).map_err(|e| Error::io(&optimizer_path, e))?;
        let optimizer = adam(&config)
            .from_bytes(Bytes::from_bytes_vec(bytes))
            .map_err(|e| Error::data(&optimizer_path, format!("corrupt optimizer state: {e}")))?;
        Ok(DqnTrainer {
            buffer: ReplayBuffer::new(state.spec.observation, config.buffer_capacity)?,
            rng: StdRng::seed_from_u64(state.seed ^ (state.env_steps as u64).rotate_left(32)),
            config,
            spec: state.spec,
            seed: state.seed,
            device,
            online,
            target,
            optimizer,
            env_steps: state.env_steps,
            gradient_steps: state.gradient_steps,
            episodes: state.episodes,
            evaluations: state.evaluations,
            best,
            wall_seconds_before: state.wall_seconds,
        })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }
}
