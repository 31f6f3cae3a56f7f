//! DQN on the NdArray CPU backend: TD targets by hand, and a short training that learns.

use burn::prelude::*;
use perceptual_goals::device::ndarray;
use perceptual_goals::dqn::{
    BootstrapTarget, DoubleQ, DqnConfig, DqnTrainer, EnvReward, LockstepDqn, MaxTargetQ,
    NetworkConfig, td_targets,
};
use perceptual_goals::envs::{Env, FixedReset, Observation, ObservationSpace, make};
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::RandomPolicy;
use perceptual_goals::rl::replay::{ReplayBuffer, Transition};
use perceptual_goals_models::{MlpQNetworkConfig, ObservationBatch, QNetwork};
use rand::SeedableRng;

/// A greedy return that the short CartPole runs of seeds 3, 4 and 5 reach at 5,000 env steps,
/// never and at the last evaluation: one seed stops early, the others go on.
const STOP_AT: f64 = 142.0;

fn floats(t: Tensor<1>) -> Vec<f32> {
    t.into_data().try_into_vec::<f32>().unwrap()
}

/// Two transitions with the same reward and next state: one ends in a terminal state, the
/// other is cut by the time limit.
fn terminal_and_truncated() -> ReplayBuffer {
    let mut buffer = ReplayBuffer::new(ObservationSpace::Vector { dim: 2 }, 4).unwrap();
    let s = Observation::Vector(vec![0.5, -1.0]);
    let next = Observation::Vector(vec![1.0, 2.0]);
    for (terminated, truncated) in [(true, false), (false, true)] {
        buffer
            .push(Transition {
                observation: &s,
                action: 1,
                reward: 0.5,
                next_observation: &next,
                terminated,
                truncated,
            })
            .unwrap();
    }
    buffer
}

#[test]
fn td_target_bootstraps_through_truncation_but_not_termination() {
    let device = ndarray();
    let batch = terminal_and_truncated().batch(&[0, 1], &device);
    let target = QNetwork::Mlp(
        MlpQNetworkConfig::new(2, 3)
            .with_hidden(vec![4])
            .init(&device),
    );
    let online = QNetwork::Mlp(
        MlpQNetworkConfig::new(2, 3)
            .with_hidden(vec![4])
            .init(&device),
    );
    let next_q = target.forward(ObservationBatch::Vector(Tensor::from_floats(
        [[1.0, 2.0]],
        &device,
    )));
    let q: Vec<f32> = next_q.clone().into_data().try_into_vec::<f32>().unwrap();
    let max_q = q.iter().copied().fold(f32::NEG_INFINITY, f32::max);

    let next = MaxTargetQ.next_state_values(&batch, &online, &target);
    let y = floats(td_targets(
        batch.rewards.clone(),
        batch.terminated.clone(),
        next,
        Tensor::full([2], 0.9, &device),
    ));
    assert!((y[0] - 0.5).abs() < 1e-6, "terminal: y = r, got {}", y[0]);
    assert!(
        (y[1] - (0.5 + 0.9 * max_q)).abs() < 1e-5,
        "truncated: y = r + gamma max Q, got {}",
        y[1]
    );

    // Double DQN: the online network picks the action, the target network values it.
    let online_q: Vec<f32> = online
        .forward(ObservationBatch::Vector(Tensor::from_floats(
            [[1.0, 2.0]],
            &device,
        )))
        .into_data()
        .try_into_vec::<f32>()
        .unwrap();
    let pick = (0..3)
        .max_by(|&a, &b| online_q[a].total_cmp(&online_q[b]))
        .unwrap();
    let double = floats(DoubleQ.next_state_values(&batch, &online, &target));
    assert!((double[1] - q[pick]).abs() < 1e-6);
}

#[test]
fn short_cartpole_training_beats_random() {
    let device = ndarray();
    let make_env = || make("cartpole").unwrap();
    let mut random = RandomPolicy {
        num_actions: 2,
        rng: rand::rngs::StdRng::seed_from_u64(0),
    };
    let random_mean = evaluate(&make_env, &mut random, 20, 0).mean();

    let mut config = DqnConfig::cartpole();
    config.total_env_steps = 12_000;
    config.network = NetworkConfig::Mlp {
        hidden: vec![64, 64],
    };
    config.eval_every = 2_000;
    config.stop_at_return = None;
    let mut env = make_env();
    let mut trainer = DqnTrainer::new(config, env.spec(), 1, &device).unwrap();
    let outcome = trainer
        .run(&mut env, &make_env, &mut EnvReward, &MaxTargetQ, &mut ())
        .unwrap();
    let (best, _) = outcome.best.unwrap();
    assert_eq!(outcome.env_steps, 12_000);
    assert_eq!(outcome.evaluations.len(), 6);
    assert!(
        best.eval_return_mean > 3.0 * random_mean,
        "best greedy return {} vs random {random_mean}",
        best.eval_return_mean
    );
}

#[test]
fn gradient_step_lowers_the_loss_on_a_fixed_buffer() {
    let device = ndarray();
    let spec = make("cartpole").unwrap().spec();
    let mut config = DqnConfig::cartpole();
    config.network = NetworkConfig::Mlp { hidden: vec![32] };
    config.learning_rate = 1e-3;
    let mut trainer = DqnTrainer::new(config, spec, 0, &device).unwrap();
    for i in 0..64 {
        let s = Observation::Vector(vec![i as f32 / 64.0, 0.0, 0.0, 0.0]);
        trainer
            .remember(Transition {
                observation: &s,
                action: i % 2,
                reward: 1.0,
                next_observation: &s,
                terminated: true,
                truncated: false,
            })
            .unwrap();
    }
    let first = trainer.gradient_step(&mut EnvReward, &MaxTargetQ).unwrap();
    let last = (0..200)
        .map(|_| trainer.gradient_step(&mut EnvReward, &MaxTargetQ).unwrap())
        .last()
        .unwrap();
    assert!(last < 0.1 * first, "loss {first} -> {last}");
}

#[test]
fn bad_configs_are_refused_with_the_field_named() {
    let spec = make("cartpole").unwrap().spec();
    let mut config = DqnConfig::cartpole();
    config.batch_size = 0;
    let err = DqnTrainer::new(config, spec.clone(), 0, &ndarray())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("batch_size"), "{err}");
    let mut config = DqnConfig::cartpole();
    config.n_step = 0;
    let err = DqnTrainer::new(config, spec.clone(), 0, &ndarray())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("n_step"), "{err}");
    let mut config = DqnConfig::cartpole();
    config.network = NetworkConfig::NatureCnn;
    let err = DqnTrainer::new(config, spec.clone(), 0, &ndarray())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("does not fit"), "{err}");
    let mut config = DqnConfig::cartpole();
    config.network = NetworkConfig::CentredMlp { hidden: vec![8, 0] };
    let err = DqnTrainer::new(config, spec.clone(), 0, &ndarray())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("hidden widths"), "{err}");
    let mut config = DqnConfig::cartpole();
    config.eval_exploration = 1.5;
    let err = DqnTrainer::new(config, spec, 0, &ndarray())
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("eval_exploration"), "{err}");
}

#[test]
fn evaluation_episodes_on_a_fixed_start_differ_only_through_random_actions() {
    let make_fixed = || -> Box<dyn Env> { Box::new(FixedReset::new(make("cartpole").unwrap(), 3)) };
    let spec = make_fixed().spec();
    let lengths = |eval_exploration: f64| {
        let config = DqnConfig {
            eval_episodes: 8,
            eval_exploration,
            ..DqnConfig::cartpole()
        };
        let trainer = DqnTrainer::new(config, spec.clone(), 0, &ndarray()).unwrap();
        trainer.evaluate(&make_fixed).lengths
    };
    let greedy = lengths(0.0);
    assert!(greedy.iter().all(|&l| l == greedy[0]), "{greedy:?}");
    let exploring = lengths(0.5);
    assert!(
        exploring.iter().any(|&l| l != exploring[0]),
        "{exploring:?}"
    );
}

/// Every float parameter of `network`, in visiting order.
fn parameters(network: &QNetwork) -> Vec<f32> {
    struct Values(Vec<f32>);
    impl burn::module::ModuleVisitor for Values {
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            let values = param.val().into_data().try_into_vec::<f32>().unwrap();
            self.0.extend(values);
        }
    }
    let mut values = Values(Vec::new());
    network.visit(&mut values);
    values.0
}

/// A CartPole run short enough for a test: 6,000 env steps, updates from step 500 on.
fn short_cartpole(double_dqn: bool, stop_at_return: Option<f64>) -> DqnConfig {
    DqnConfig {
        total_env_steps: 6_000,
        network: NetworkConfig::Mlp {
            hidden: vec![32, 32],
        },
        learning_starts: 500,
        train_freq: 50,
        gradient_steps: 25,
        target_update: perceptual_goals::dqn::TargetUpdate::Hard { every: 40 },
        double_dqn,
        eval_every: 1_000,
        eval_episodes: 5,
        stop_at_return,
        ..DqnConfig::cartpole()
    }
}

/// Seeds 3, 4 and 5 trained in lockstep and one after the other with `config`.
fn lockstep_and_separate(
    config: &DqnConfig,
) -> (
    Vec<perceptual_goals::dqn::DqnOutcome>,
    Vec<perceptual_goals::dqn::DqnOutcome>,
) {
    let device = ndarray();
    let make_env = || make("cartpole").unwrap();
    let seeds = [3, 4, 5];
    let spec = make_env().spec();
    let separate = seeds
        .iter()
        .map(|&seed| {
            let mut env = make_env();
            DqnTrainer::new(config.clone(), spec.clone(), seed, &device)
                .unwrap()
                .run(
                    env.as_mut(),
                    &make_env,
                    &mut EnvReward,
                    config.bootstrap_target(),
                    &mut (),
                )
                .unwrap()
        })
        .collect();
    let mut envs: Vec<Box<dyn Env>> = seeds.iter().map(|_| make_env()).collect();
    let mut rewards: Vec<Box<dyn perceptual_goals::dqn::RewardSource>> =
        seeds.iter().map(|_| Box::new(EnvReward) as _).collect();
    let lockstep = LockstepDqn::new(config.clone(), spec, &seeds, &device)
        .unwrap()
        .run(
            &mut envs,
            &|_| make_env(),
            &mut rewards,
            config.bootstrap_target(),
        )
        .unwrap();
    (lockstep, separate)
}

/// The largest difference between two networks' parameters relative to their size (absolute
/// below 1e-3).
fn parameter_difference(a: &QNetwork, b: &QNetwork) -> f32 {
    parameters(a)
        .iter()
        .zip(parameters(b))
        .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-3))
        .fold(0.0, f32::max)
}

#[test]
fn seeds_trained_in_lockstep_are_the_runs_each_seed_makes_alone() {
    let centred = NetworkConfig::CentredMlp {
        hidden: vec![32, 32],
    };
    let configs = [
        short_cartpole(false, None),
        short_cartpole(true, None),
        DqnConfig {
            network: centred,
            ..short_cartpole(true, None)
        },
    ];
    for config in configs {
        let (lockstep, separate) = lockstep_and_separate(&config);
        let double_dqn = config.double_dqn;
        for (batched, alone) in lockstep.iter().zip(&separate) {
            assert_eq!(batched.env_steps, alone.env_steps);
            assert_eq!(batched.gradient_steps, alone.gradient_steps);
            let returns = |o: &perceptual_goals::dqn::DqnOutcome| {
                o.evaluations
                    .iter()
                    .map(|p| p.eval_return_mean)
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                returns(batched),
                returns(alone),
                "{:?}, double DQN {double_dqn}",
                config.network
            );
            let difference = parameter_difference(&batched.last, &alone.last);
            assert!(difference < 1e-3, "final networks differ by {difference}");
            let best = returns(batched).into_iter().fold(0.0, f64::max);
            // A random policy balances for about 20 steps.
            assert!(
                best > 50.0,
                "the seeds learn to balance: best return {best}"
            );
        }
        // The seeds' runs are not one run three times.
        assert!(parameter_difference(&lockstep[0].last, &lockstep[1].last) > 0.1);
    }
}

#[test]
fn a_seed_that_reaches_its_target_stops_while_the_others_go_on() {
    let (lockstep, separate) = lockstep_and_separate(&short_cartpole(false, Some(STOP_AT)));
    for (batched, alone) in lockstep.iter().zip(&separate) {
        assert_eq!(batched.env_steps, alone.env_steps);
        assert_eq!(batched.reached_target, alone.reached_target);
        assert_eq!(batched.evaluations.len(), alone.evaluations.len());
        let difference = parameter_difference(&batched.last, &alone.last);
        assert!(difference < 1e-3, "final networks differ by {difference}");
    }
    let stopped: Vec<usize> = lockstep.iter().map(|o| o.env_steps).collect();
    assert!(
        stopped.iter().any(|&s| s < 6_000) && stopped.contains(&6_000),
        "the threshold should stop some seeds early and not others: {stopped:?}"
    );
}

#[test]
fn lockstep_runs_name_what_they_cannot_take() {
    let device = ndarray();
    let spec = make("cartpole").unwrap().spec();
    let picture_task = make("maze").unwrap().spec();
    let cnn = DqnConfig {
        network: NetworkConfig::NatureCnn,
        ..short_cartpole(false, None)
    };
    let error = LockstepDqn::new(cnn, picture_task, &[0, 1], &device)
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("MLP and centred MLP"), "{error}");
    let error = LockstepDqn::new(short_cartpole(false, None), spec.clone(), &[], &device)
        .err()
        .unwrap()
        .to_string();
    assert!(error.contains("at least one seed"), "{error}");

    let make_env = || make("cartpole").unwrap();
    let mut envs: Vec<Box<dyn Env>> = vec![make_env()];
    let mut rewards: Vec<Box<dyn perceptual_goals::dqn::RewardSource>> = vec![Box::new(EnvReward)];
    let error = LockstepDqn::new(short_cartpole(false, None), spec, &[0, 1], &device)
        .unwrap()
        .run(&mut envs, &|_| make_env(), &mut rewards, &MaxTargetQ)
        .err()
        .unwrap()
        .to_string();
    assert!(
        error.contains("2 environments and rewards, got 1 and 1"),
        "{error}"
    );
}
