//! ILPO's remapping stopped by a crash and resumed from its checkpoint equals the run that never
//! stopped, value for value.

mod common;

use common::{Balancer, parameters, temp_plan};
use perceptual_goals::data::record_demonstrations;
use perceptual_goals::device::ndarray;
use perceptual_goals::envs::{Env, make};
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, RemapCheckpoint, RemapSession, remap_actions, remap_actions_in, train_latent_policy,
};
use perceptual_goals::train::learner::StepProgress;
use std::cell::Cell;

fn config() -> IlpoConfig {
    IlpoConfig {
        epochs: 1,
        remap_env_steps: 150,
        eval_every: 50,
        eval_episodes: 2,
        // Weights are state the checkpoint keeps too.
        remap_importance_weights: true,
        ..IlpoConfig::default()
    }
}

#[test]
fn a_remapping_resumed_after_a_crash_equals_the_run_that_never_stopped() {
    let device = ndarray();
    let config = config();
    let mut env = make("cartpole").unwrap();
    let demos = record_demonstrations(env.as_mut(), &mut Balancer, 1, 600, 0.25, 3).unwrap();
    let latent = train_latent_policy(&demos, 2, &config, &temp_plan(1).plan, 0, &device).unwrap();
    let make_env = || make("cartpole").unwrap();

    let mut env = make_env();
    let silent = &mut StepProgress::silent();
    let uninterrupted = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &config,
        7,
        &device,
        silent,
    )
    .unwrap();

    // Each evaluation makes `eval_episodes` environments: the third evaluation (step 100)
    // crashes, after the checkpoint of step 50.
    let dir = tempfile::tempdir().unwrap();
    let checkpoint = RemapCheckpoint::new(dir.path().join("remap"));
    let made = Cell::new(0);
    let crashing = || -> Box<dyn Env> {
        made.set(made.get() + 1);
        assert!(
            made.get() <= 2 * config.eval_episodes,
            "the machine went down"
        );
        make_env()
    };
    let with_checkpoint = |seed: u64, make_eval_env: &dyn Fn() -> Box<dyn Env>| {
        let mut env = make_env();
        let session = RemapSession {
            progress: &mut StepProgress::silent(),
            checkpoint: Some(&checkpoint),
        };
        remap_actions_in(
            &latent,
            env.as_mut(),
            make_eval_env,
            &config,
            seed,
            &device,
            session,
        )
    };
    let crashed = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        with_checkpoint(7, &crashing)
    }));
    assert!(crashed.is_err(), "the run crashed at its third evaluation");
    assert!(checkpoint.exists());

    let resumed = with_checkpoint(7, &make_env).unwrap();
    assert_eq!(resumed.curve, uninterrupted.curve);
    assert_eq!(
        parameters(&resumed.policy.remap),
        parameters(&uninterrupted.policy.remap)
    );

    // A checkpoint of another run is refused, not continued.
    let error = with_checkpoint(8, &make_env)
        .err()
        .expect("another seed's checkpoint")
        .to_string();
    assert!(error.contains("another remapping"), "{error}");
}
