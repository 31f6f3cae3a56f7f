//! Recording demonstrations, the dataset round trip, and behavioural cloning that learns.

mod common;

use common::Balancer;
use perceptual_goals::data::{self, dataset_dir, record_demonstrations};
use perceptual_goals::device::ndarray;
use perceptual_goals::envs::make;
use perceptual_goals::imitation::bc::{BcConfig, train_bc};
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::Greedy;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};

#[test]
fn recorded_demonstrations_round_trip_and_keep_actions_apart() {
    let mut env = make("cartpole").unwrap();
    let demos = record_demonstrations(env.as_mut(), &mut Balancer, 2, 0, 0.25, 3).unwrap();
    assert_eq!(demos.episodes.len(), 2);
    for episode in &demos.episodes {
        let actions = episode.actions.as_ref().unwrap();
        assert_eq!(actions.len() + 1, episode.observations.len());
        assert_eq!(episode.episode_return, Some(actions.len() as f64));
    }
    let dir = tempfile::tempdir().unwrap();
    dataset_dir::save(
        &demos,
        dir.path(),
        serde_json::json!({"policy": "balancer"}),
    )
    .unwrap();
    let observed = data::load(dir.path()).unwrap();
    assert!(observed.episodes.iter().all(|e| e.actions.is_none()));
    assert_eq!(observed.transitions(), demos.transitions());
    assert_eq!(dataset_dir::load_with_actions(dir.path()).unwrap(), demos);

    let err = record_demonstrations(env.as_mut(), &mut Balancer, 1, 0, 1.5, 0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("random actions"), "{err}");
}

#[test]
fn behavioural_cloning_imitates_a_controller() {
    let mut env = make("cartpole").unwrap();
    let demos = record_demonstrations(env.as_mut(), &mut Balancer, 10, 0, 0.0, 11).unwrap();
    let demo_return = demos.mean_return().unwrap();
    assert!(
        demo_return > 150.0,
        "the controller balances: {demo_return}"
    );

    let device = ndarray();
    let dir = tempfile::tempdir().unwrap();
    let plan = TrainingPlan {
        dir: dir.path().to_path_buf(),
        epochs: 4,
        dashboard: Dashboard::Silent,
        checkpoints: true,
        resume: false,
    };
    let config = BcConfig {
        learning_rate: 2e-3,
        ..BcConfig::default()
    };
    let policy = train_bc(&demos, 2, &config, &plan, 0, &device).unwrap();
    assert!(dir.path().join("checkpoint/model-4.bpk").is_file());
    let make_env = || make("cartpole").unwrap();
    let bc_return = evaluate(
        &make_env,
        &mut Greedy::new(&policy, demos.space, &device),
        10,
        0,
    )
    .mean();
    assert!(
        bc_return >= 0.8 * demo_return,
        "BC {bc_return} vs demonstrations {demo_return}"
    );
}

#[test]
fn behavioural_cloning_refuses_bad_demonstrations() {
    let mut env = make("cartpole").unwrap();
    let mut demos = record_demonstrations(env.as_mut(), &mut Balancer, 1, 0, 0.0, 0).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let plan = TrainingPlan {
        dir: dir.path().to_path_buf(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: true,
        resume: false,
    };
    let too_big = BcConfig {
        batch_size: 100_000,
        ..BcConfig::default()
    };
    let err = train_bc(&demos, 2, &too_big, &plan, 0, &ndarray())
        .unwrap_err()
        .to_string();
    assert!(err.contains("fewer than one batch"), "{err}");
    let err = train_bc(&demos, 1, &BcConfig::default(), &plan, 0, &ndarray())
        .unwrap_err()
        .to_string();
    assert!(err.contains("1 actions"), "{err}");
    demos.episodes[0].actions = None;
    let err = train_bc(&demos, 2, &BcConfig::default(), &plan, 0, &ndarray())
        .unwrap_err()
        .to_string();
    assert!(err.contains("needs demonstrations with actions"), "{err}");
}
