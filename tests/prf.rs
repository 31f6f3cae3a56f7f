//! PRF on the robot face: the perceptual rewards prefer the goal expression's own action units,
//! the wrappers keep their contracts, and a short DQN run produces a complete result.

use burn::prelude::*;
use perceptual_goals::envs::face::{ActionUnit, Expression, FaceAction};
use perceptual_goals::envs::{Env, ObservationSpace};
use perceptual_goals::experiments::prf::face_task::{
    FaceGoals, FaceTaskConfig, RewardKind, face_env, replay, template_distances, train_face,
};
use perceptual_goals::prf::{EpisodeRecord, MotionTemplate};

fn device() -> Device {
    perceptual_goals::device::ndarray()
}

/// An episode applying each unit until its bound, then resting.
fn expression_actions(expression: Expression, steps: usize) -> Vec<usize> {
    let mut actions: Vec<usize> = expression
        .action_units()
        .iter()
        .flat_map(|&u| std::iter::repeat_n(FaceAction::Unit(u).index(), u.applications_to_bound()))
        .collect();
    actions.resize(steps, FaceAction::NoOp.index());
    actions
}

/// No-ops, then `unit` as often as it moves the face, ending the episode: the episode's last
/// motion is the one its template keeps longest (a template erases motion older than `delta`).
fn unit_actions(unit: ActionUnit, steps: usize) -> Vec<usize> {
    let moves = unit.applications_to_bound().min(steps);
    let mut actions = vec![FaceAction::NoOp.index(); steps - moves];
    actions.resize(steps, FaceAction::Unit(unit).index());
    actions
}

/// Total training reward of playing `actions` in `kind`'s training env.
fn episode_reward(
    kind: RewardKind,
    goals: &FaceGoals,
    config: &FaceTaskConfig,
    actions: &[usize],
) -> f64 {
    let mut env = face_env(kind, goals, config, true, &device()).unwrap();
    env.reset(0);
    actions.iter().map(|&a| env.step(a).reward).sum()
}

#[test]
fn the_motion_prf_rewards_the_goal_expression_above_the_other_one() {
    let config = FaceTaskConfig::appendix(10);
    let steps = config.face.episode_steps;
    for (goal, other) in [
        (Expression::Happiness, Expression::Surprise),
        (Expression::Surprise, Expression::Happiness),
    ] {
        let goals = FaceGoals::rendered(goal, &config).unwrap();
        let right = episode_reward(
            RewardKind::Motion,
            &goals,
            &config,
            &expression_actions(goal, steps),
        );
        let wrong = episode_reward(
            RewardKind::Motion,
            &goals,
            &config,
            &expression_actions(other, steps),
        );
        let idle = episode_reward(RewardKind::Motion, &goals, &config, &vec![0; steps]);
        assert!(
            right > wrong && right > idle,
            "{goal:?}: right {right}, wrong {wrong}, idle {idle}"
        );
    }
}

#[test]
fn the_happiness_motion_template_is_closest_for_the_lip_corner_puller() {
    let config = FaceTaskConfig::appendix(10);
    let goals = FaceGoals::rendered(Expression::Happiness, &config).unwrap();
    let episodes: Vec<EpisodeRecord> = ActionUnit::ALL
        .iter()
        .map(|&u| EpisodeRecord {
            actions: unit_actions(u, config.face.episode_steps),
            rewards: vec![],
        })
        .collect();
    let distances = template_distances(&episodes, &goals, &config, &device()).unwrap();
    let best = distances
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert_eq!(
        ActionUnit::ALL[best],
        ActionUnit::LipCornerPuller,
        "{distances:?}"
    );
}

#[test]
fn the_motion_observation_is_the_template_of_the_episode_so_far() {
    let config = FaceTaskConfig::appendix(10);
    let goals = FaceGoals::rendered(Expression::Surprise, &config).unwrap();
    let mut env = face_env(RewardKind::Motion, &goals, &config, false, &device()).unwrap();
    let start = env.reset(0);
    let still = start.as_image().unwrap().pixels.iter().all(|&p| p == 0);
    assert!(still, "ten neutral faces show no motion");
    let jaw = FaceAction::Unit(ActionUnit::JawDrop).index();
    let moved = env.step(jaw).observation;
    assert!(moved.as_image().unwrap().pixels.iter().any(|&p| p > 0));
    // The evaluation env keeps the standard reward whatever the learner trains on.
    let standard = face_env(RewardKind::Standard, &goals, &config, false, &device()).unwrap();
    assert_eq!(env.spec().num_actions(), standard.spec().num_actions());
}

#[test]
fn replaying_the_goal_units_reaches_the_standard_goal() {
    let config = FaceTaskConfig::appendix(10);
    for expression in Expression::ALL {
        let actions = expression_actions(expression, config.face.episode_steps);
        let (frames, state) = replay(expression, &config, &actions).unwrap();
        assert_eq!(frames.len(), actions.len() + 1);
        assert!(state.distance(&expression.goal_state()) < 1e-6);
    }
}

#[test]
fn a_short_dqn_run_reports_a_complete_result() {
    let mut config = FaceTaskConfig::appendix(4);
    config.dqn.learning_starts = 8;
    config.dqn.batch_size = 4;
    config.dqn.eval_every = 20;
    let goals = FaceGoals::rendered(Expression::Happiness, &config).unwrap();
    let run = train_face(RewardKind::Face, &goals, &config, 3, &device(), &mut ())
        .unwrap()
        .run;
    assert_eq!(run.episodes.len(), 4);
    assert!(
        run.episodes
            .iter()
            .all(|e| e.actions.len() == 10 && e.rewards.len() == 10)
    );
    // The face PRF's rewards are e^{-D} with D per block in [0, 2].
    let rewards = run.episodes.iter().flat_map(|e| e.rewards.iter());
    assert!(
        rewards.clone().all(|&r| r > 0.13 && r <= 1.0 + 1e-9),
        "{:?}",
        rewards.collect::<Vec<_>>()
    );
    assert_eq!(run.greedy_actions.len(), 10);
    assert_eq!(run.evaluations.len(), 2);
    let (_, state) = replay(Expression::Happiness, &config, &run.greedy_actions).unwrap();
    assert!((state.distance(&goals.standard) - run.goal_state_distance).abs() < 1e-9);
}

#[test]
fn bad_goal_videos_and_configs_are_errors() {
    let config = FaceTaskConfig::appendix(10);
    let one_frame = vec![image::GrayImage::new(64, 64)];
    let err = FaceGoals::from_video(Expression::Happiness, one_frame, &config)
        .err()
        .unwrap();
    assert!(err.to_string().contains("at least two frames"), "{err}");
    let mut bad = config.clone();
    bad.cell_fraction = 0.0;
    assert!(FaceGoals::rendered(Expression::Happiness, &bad).is_err());
    let mut bad = config;
    bad.agent_template.tau_step = -1.0;
    assert!(FaceGoals::rendered(Expression::Happiness, &bad).is_err());
    // A template of mismatched frames is refused with the sizes named.
    let frames = [image::GrayImage::new(8, 8), image::GrayImage::new(9, 8)];
    let err = MotionTemplate::of_sequence(FaceTaskConfig::appendix(1).goal_template, &frames)
        .unwrap_err();
    assert!(err.to_string().contains("8x8"), "{err}");
}

#[test]
fn dqn_sees_the_shrunk_picture_while_the_reward_reads_the_full_one() {
    let config = FaceTaskConfig::appendix(10);
    assert_eq!(config.dqn_input_side, Some(42));
    let goals = FaceGoals::rendered(Expression::Happiness, &config).unwrap();
    let mut shrunk = face_env(RewardKind::Motion, &goals, &config, true, &device()).unwrap();
    let ObservationSpace::Image { height, width, .. } = shrunk.spec().observation else {
        panic!("the face is a picture");
    };
    assert_eq!((height, width), (42, 42));
    let full_config = FaceTaskConfig {
        dqn_input_side: None,
        ..config.clone()
    };
    let mut full = face_env(RewardKind::Motion, &goals, &full_config, true, &device()).unwrap();
    shrunk.reset(0);
    full.reset(0);
    for action in expression_actions(Expression::Happiness, 4) {
        assert_eq!(shrunk.step(action).reward, full.step(action).reward);
    }

    let too_small = FaceTaskConfig {
        dqn_input_side: Some(20),
        ..config
    };
    let err = train_face(
        RewardKind::Standard,
        &goals,
        &too_small,
        0,
        &device(),
        &mut (),
    )
    .expect_err("20 pixels are below the Nature CNN's 36");
    assert!(err.to_string().contains("at least 36x36"), "{err}");
}
