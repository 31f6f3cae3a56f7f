//! A DQN run stopped at a checkpoint and resumed is the run that never stopped: the same
//! evaluations and the same final network, value for value.

mod common;

use common::parameters;
use perceptual_goals::device::ndarray;
use perceptual_goals::dqn::{
    DqnCheckpoint, DqnConfig, DqnMonitor, DqnOutcome, DqnTrainer, EnvReward, EvalPoint, MaxTargetQ,
    NetworkConfig,
};
use perceptual_goals::envs::make;
use perceptual_goals::{Error, Result};

/// Saves a checkpoint at every evaluation and stops the run after the one at `stop_at` env
/// steps, as a crash right after a checkpoint would.
struct StopAfter {
    checkpoint: DqnCheckpoint,
    stop_at: usize,
}

impl DqnMonitor for StopAfter {
    fn on_eval(&mut self, point: &EvalPoint, trainer: &DqnTrainer) -> Result<()> {
        self.checkpoint.save(trainer)?;
        if point.env_steps == self.stop_at {
            return Err(Error::Config("stopped".into()));
        }
        Ok(())
    }
}

fn config() -> DqnConfig {
    DqnConfig {
        total_env_steps: 1_200,
        learning_starts: 100,
        eval_every: 300,
        eval_episodes: 3,
        stop_at_return: None,
        network: NetworkConfig::Mlp { hidden: vec![16] },
        ..DqnConfig::cartpole()
    }
}

/// The evaluation curve without its wall-clock column, which differs between any two runs.
fn curve(outcome: &DqnOutcome) -> Vec<(usize, usize, usize, f64, f64, Option<f64>)> {
    outcome
        .evaluations
        .iter()
        .map(|p| {
            (
                p.env_steps,
                p.gradient_steps,
                p.episodes,
                p.eval_return_mean,
                p.eval_return_std,
                p.loss,
            )
        })
        .collect()
}

fn uninterrupted() -> DqnOutcome {
    let device = ndarray();
    let make_env = || make("cartpole").unwrap();
    let mut env = make_env();
    let mut trainer = DqnTrainer::new(config(), env.spec(), 3, &device).unwrap();
    trainer
        .run(
            env.as_mut(),
            &make_env,
            &mut EnvReward,
            &MaxTargetQ,
            &mut (),
        )
        .unwrap()
}

/// Runs until the checkpoint after `stop_at` env steps, then resumes from it in a fresh trainer
/// and a fresh environment.
fn stopped_and_resumed(checkpoint: impl Fn() -> DqnCheckpoint, stop_at: usize) -> DqnOutcome {
    let device = ndarray();
    let make_env = || make("cartpole").unwrap();
    let mut env = make_env();
    let mut trainer = DqnTrainer::new(config(), env.spec(), 3, &device).unwrap();
    let mut stopper = StopAfter {
        checkpoint: checkpoint(),
        stop_at,
    };
    let stopped = trainer.run(
        env.as_mut(),
        &make_env,
        &mut EnvReward,
        &MaxTargetQ,
        &mut stopper,
    );
    assert!(stopped.is_err(), "the run stops at {stop_at} env steps");
    drop((trainer, env));

    let mut resumed = checkpoint().load(&device, None).unwrap();
    assert_eq!(resumed.env_steps(), stop_at);
    let mut env = make_env();
    resumed
        .run(
            env.as_mut(),
            &make_env,
            &mut EnvReward,
            &MaxTargetQ,
            &mut (),
        )
        .unwrap()
}

#[test]
fn a_run_resumed_from_a_checkpoint_equals_the_run_that_never_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let whole = uninterrupted();
    // Stopped mid-episode and with a full buffer to carry over.
    let resumed = stopped_and_resumed(|| DqnCheckpoint::new(dir.path().join("full")), 600);
    assert_eq!(curve(&resumed), curve(&whole));
    assert_eq!(parameters(&resumed.last), parameters(&whole.last));
}

#[test]
fn without_the_replay_buffer_a_resumed_run_differs() {
    let dir = tempfile::tempdir().unwrap();
    let whole = uninterrupted();
    let light = || DqnCheckpoint::new(dir.path().join("light")).without_replay_buffer();
    let resumed = stopped_and_resumed(light, 600);
    assert_eq!(
        curve(&resumed)[..2],
        curve(&whole)[..2],
        "the saved evaluations"
    );
    assert_ne!(parameters(&resumed.last), parameters(&whole.last));
}
