//! Saves and restores a DQN run so `--resume` continues it and a crash loses at most one
//! evaluation interval.
//!
//! Each save writes a new generation of network files, the optimizer's state and the replay
//! buffer (`replay-<generation>/`), then `state.json` (atomically) naming that generation, then
//! deletes older generations: whatever moment a crash hits, `state.json` names a complete set of
//! files. With the random generator's position and the unfinished episode's actions in
//! `state.json`, a resumed run is the run that never stopped: the same evaluations and the same
//! final network, value for value (on the same machine). Without the buffer
//! ([`DqnCheckpoint::without_replay_buffer`], for buffers of many gigabytes of frames) a resumed
//! run refills it first, waiting `learning_starts` steps before it updates again, and from then
//! on differs from the uninterrupted run.

use super::trainer::{DqnTrainer, EvalPoint, adam};
use super::{DqnConfig, trainer::build_network};
use crate::io::atomic::write_json;
use crate::io::module_file::{load_module, save_module};
use crate::rl::replay::ReplayBuffer;
use crate::train::seeding::{RngPosition, run_rng};
use crate::{Error, Result};
use burn::prelude::*;
use burn::tensor::Bytes;
use perceptual_goals_envs::EnvSpec;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The checkpoint directory of a run.
pub struct DqnCheckpoint {
    dir: PathBuf,
    /// Save the replay buffer with each generation.
    replay_buffer: bool,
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
    evaluations: Vec<SavedPoint>,
    best: Option<SavedPoint>,
    wall_seconds: f64,
    /// Where the exploration and sampling generator stood (absent in older checkpoints).
    #[serde(default)]
    rng: Option<RngPosition>,
    /// The unfinished training episode's actions.
    #[serde(default)]
    episode_actions: Vec<usize>,
    /// Whether `replay-<generation>/` holds the replay buffer.
    #[serde(default)]
    replay_buffer: bool,
}

/// An [`EvalPoint`] as a checkpoint keeps it. serde_json reads a float back to within one unit
/// in the last place, and a resumed run must carry on with the very values the run saved, so
/// the floats are written as text that Rust's parser reads back exactly.
#[derive(Serialize, Deserialize)]
struct SavedPoint {
    env_steps: usize,
    gradient_steps: usize,
    episodes: usize,
    eval_return_mean: String,
    eval_return_std: String,
    epsilon: String,
    loss: Option<String>,
    wall_seconds: String,
}

impl SavedPoint {
    fn of(point: &EvalPoint) -> Self {
        Self {
            env_steps: point.env_steps,
            gradient_steps: point.gradient_steps,
            episodes: point.episodes,
            eval_return_mean: point.eval_return_mean.to_string(),
            eval_return_std: point.eval_return_std.to_string(),
            epsilon: point.epsilon.to_string(),
            loss: point.loss.map(|l| l.to_string()),
            wall_seconds: point.wall_seconds.to_string(),
        }
    }

    fn point(&self, path: &Path) -> Result<EvalPoint> {
        let float = |text: &str| {
            text.parse::<f64>()
                .map_err(|_| Error::data(path, format!("not a number in the checkpoint: {text}")))
        };
        Ok(EvalPoint {
            env_steps: self.env_steps,
            gradient_steps: self.gradient_steps,
            episodes: self.episodes,
            eval_return_mean: float(&self.eval_return_mean)?,
            eval_return_std: float(&self.eval_return_std)?,
            epsilon: float(&self.epsilon)?,
            loss: self.loss.as_deref().map(float).transpose()?,
            wall_seconds: float(&self.wall_seconds)?,
        })
    }
}

impl DqnCheckpoint {
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self {
            dir: dir.into(),
            replay_buffer: true,
        }
    }

    /// Checkpoints without the replay buffer: smaller and faster to write, but a resumed run
    /// refills its buffer and so differs from the uninterrupted one.
    pub fn without_replay_buffer(self) -> Self {
        Self {
            replay_buffer: false,
            ..self
        }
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

    fn replay_dir(&self, generation: u64) -> PathBuf {
        self.dir.join(format!("replay-{generation}"))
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
        crate::io::atomic::write_atomic(&self.file("optimizer", generation), &optimizer)?;
        if self.replay_buffer {
            trainer.buffer.save(&self.replay_dir(generation))?;
        }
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
                evaluations: trainer.evaluations.iter().map(SavedPoint::of).collect(),
                best: trainer.best.as_ref().map(|(p, _)| SavedPoint::of(p)),
                wall_seconds: trainer
                    .evaluations
                    .last()
                    .map_or(trainer.wall_seconds_before, |p| p.wall_seconds),
                rng: Some(RngPosition::of(&trainer.rng)),
                episode_actions: trainer.episode_actions.clone(),
                replay_buffer: self.replay_buffer,
            },
        )?;
        if let Some(old) = previous {
            for what in ["online", "target", "best", "optimizer"] {
                let _ = std::fs::remove_file(self.file(what, old));
            }
            let _ = std::fs::remove_dir_all(self.replay_dir(old));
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
        let state_path = self.state_path();
        let evaluations = state
            .evaluations
            .iter()
            .map(|p| p.point(&state_path))
            .collect::<Result<Vec<_>>>()?;
        let best = match &state.best {
            Some(point) => Some((
                point.point(&state_path)?,
                load_module(fresh()?, &self.file("best", generation))?.valid(),
            )),
            None => None,
        };
        let optimizer_path = self.file("optimizer", generation);
        let bytes = std::fs::read(&optimizer_path).map_err(|e| Error::io(&optimizer_path, e))?;
        let optimizer = adam(&config)
            .from_bytes(Bytes::from_bytes_vec(bytes))
            .map_err(|e| Error::data(&optimizer_path, format!("corrupt optimizer state: {e}")))?;
        let buffer = if state.replay_buffer {
            let buffer = ReplayBuffer::load(&self.replay_dir(generation))?;
            if buffer.space() != state.spec.observation
                || buffer.capacity() != config.buffer_capacity
            {
                return Err(Error::data(
                    self.replay_dir(generation),
                    "the saved replay buffer does not match the run's observations or capacity",
                ));
            }
            buffer
        } else {
            ReplayBuffer::new(state.spec.observation, config.buffer_capacity)?
        };
        // Exactly where the run stopped; older checkpoints and those without the buffer (whose
        // run differs anyway) draw afresh.
        let rng = match (state.rng, state.replay_buffer) {
            (Some(position), true) => position.restore(),
            _ => run_rng(state.seed ^ (state.env_steps as u64).rotate_left(32)),
        };
        Ok(DqnTrainer {
            buffer,
            rng,
            episode_actions: state.episode_actions,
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
            evaluations,
            best,
            wall_seconds_before: state.wall_seconds,
        })
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }
}
