//! PVO on vector observations: values learned from Acrobot demonstrations rise along unseen
//! ones, and both DQN plug-ins run on Acrobot's states.
//!
//! Acrobot's state (the links' angles as cosines and sines, and their angular velocities) says
//! nothing of time: the value has to learn how far a swing has come from the state alone.

use perceptual_goals::data::{Demonstrations, record_demonstrations};
use perceptual_goals::dqn::DqnConfig;
use perceptual_goals::envs::{Env, Observation, ObservationSpace, make};
use perceptual_goals::pvo::{
    PvoConfig, PvoRlMethod, PvoRlSetup, PvoShaping, PvoValueTarget, pvo_dqn_run,
    train_value_network, value_targets, values_of,
};
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::stats::rank_correlation::{mean_rho, spearman};
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use perceptual_goals_models::{
    ValueMlpConfig, ValueNetwork, ValueNetworkConfig, ValuePlannerConfig,
};
use rand::SeedableRng;
use rand::rngs::StdRng;
use rand::seq::SliceRandom;

/// Episodes trained on; the next [`UNSEEN`] recorded are only valued.
const TRAINED: usize = 40;
const UNSEEN: usize = 10;
/// The values' mean Spearman correlation with the time step along the unseen episodes must
/// exceed this. Trained as below it measured 0.927 (training seeds 1-4: 0.915-0.939); untrained
/// networks reached up to 0.63 on 20 seeds, trainings on episodes in shuffled order -0.58 to
/// -0.14 on 5.
const RISING: f64 = 0.8;
/// The values' share of the targets' variance on the unseen episodes must exceed this: trained
/// 0.30 (seeds 1-4: 0.28-0.35), since early states near rest look alike whether the swing-up
/// takes 70 steps or 200; shuffled order -0.22 to -0.11, untrained below -3.
const FITTED: f64 = 0.15;

/// Pumps energy into the swing: the elbow's torque pushes the first link back by reaction, so
/// torque against the way the first link turns (its angular velocity, the fifth value of the
/// observation) speeds it up. The episodes recorded here swing up in 71 to 205 steps.
struct EnergyPumping;

impl Policy for EnergyPumping {
    fn act(&mut self, observations: &[&Observation]) -> Vec<usize> {
        observations
            .iter()
            .map(|observation| {
                let Observation::Vector(state) = observation else {
                    panic!("Acrobot observes vectors");
                };
                if state[4] >= 0.0 { 0 } else { 2 }
            })
            .collect()
    }
}

/// `episodes` energy-pumping episodes of Acrobot, each checked to end at the goal.
fn acrobot_demos(episodes: usize) -> Demonstrations {
    let mut env = make("acrobot").unwrap();
    let demos = record_demonstrations(env.as_mut(), &mut EnergyPumping, episodes, 0, 0.0, 0)
        .unwrap()
        .without_actions();
    for episode in &demos.episodes {
        let steps = episode.transitions();
        assert!(steps < 500, "the expert swung up in {steps} steps");
    }
    demos
}

fn split(demos: &Demonstrations, range: std::ops::Range<usize>) -> Demonstrations {
    Demonstrations {
        episodes: demos.episodes[range].to_vec(),
        ..demos.clone()
    }
}

fn plan(dir: &std::path::Path) -> TrainingPlan {
    TrainingPlan {
        dir: dir.to_path_buf(),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    }
}

fn config() -> PvoConfig {
    PvoConfig {
        learning_rate: 1e-3,
        steps: 500,
        ..PvoConfig::default()
    }
}

/// Mean Spearman correlation between the value and the time step along each episode.
fn rise_along(value: &ValueNetwork, demos: &Demonstrations) -> f64 {
    let device = perceptual_goals::device::ndarray();
    mean_rho(demos.episodes.iter().map(|episode| {
        let values: Vec<f64> = values_of(value, &episode.observations, &device)
            .unwrap()
            .into_iter()
            .map(f64::from)
            .collect();
        let time: Vec<f64> = (0..values.len()).map(|t| t as f64).collect();
        spearman(&values, &time)
    }))
}

/// `1 - SSE / SST` of the values against the targets `gamma^(T-t-1)` over every state of
/// `demos`: how much of the targets the values explain.
fn explained_share(value: &ValueNetwork, demos: &Demonstrations) -> f64 {
    let device = perceptual_goals::device::ndarray();
    let (mut values, mut targets) = (Vec::new(), Vec::new());
    for episode in &demos.episodes {
        values.extend(values_of(value, &episode.observations, &device).unwrap());
        targets.extend(value_targets(episode.observations.len(), config().gamma).unwrap());
    }
    let mean = targets.iter().map(|&t| f64::from(t)).sum::<f64>() / targets.len() as f64;
    let total: f64 = targets.iter().map(|&t| (f64::from(t) - mean).powi(2)).sum();
    let residual: f64 = values
        .iter()
        .zip(&targets)
        .map(|(&v, &t)| f64::from(v - t).powi(2))
        .sum();
    1.0 - residual / total
}

#[test]
fn values_learned_from_acrobot_states_rise_along_unseen_episodes() {
    let device = perceptual_goals::device::ndarray();
    let demos = acrobot_demos(TRAINED + UNSEEN);
    let (trained, unseen) = (
        split(&demos, 0..TRAINED),
        split(&demos, TRAINED..TRAINED + UNSEEN),
    );
    let dir = tempfile::tempdir().unwrap();
    let value = train_value_network(&trained, &config(), &plan(dir.path()), 0, &device).unwrap();
    assert_eq!(value.vector_dim(), Some(6));
    let (rho, share) = (
        rise_along(&value, &unseen),
        explained_share(&value, &unseen),
    );
    println!(
        "on {UNSEEN} unseen episodes: mean Spearman of value and time step {rho:.3}, \
         share of the targets' variance explained {share:.2}"
    );
    assert!(rho > RISING && share > FITTED, "{rho:.3}, {share:.2}");

    // The same training with each episode's states in shuffled order (their targets no longer
    // follow the swing) fails both checks, and so does the network untrained.
    let mut rng = StdRng::seed_from_u64(0);
    let mut shuffled = trained.clone();
    for episode in &mut shuffled.episodes {
        episode.observations.shuffle(&mut rng);
    }
    let broken = train_value_network(&shuffled, &config(), &plan(dir.path()), 0, &device).unwrap();
    let (rho, share) = (
        rise_along(&broken, &unseen),
        explained_share(&broken, &unseen),
    );
    assert!(
        rho < RISING && share < FITTED,
        "shuffled: {rho:.3}, {share:.2}"
    );
    device.seed(0);
    let untrained = ValueNetworkConfig::for_vectors(ValueMlpConfig::new(6))
        .try_init(&device)
        .unwrap();
    let share = explained_share(&untrained, &unseen);
    assert!(share < FITTED, "untrained: {share:.2}");
}

#[test]
fn picture_augmentations_and_the_planner_are_errors_on_vector_demonstrations() {
    let device = perceptual_goals::device::ndarray();
    let demos = acrobot_demos(2);
    let dir = tempfile::tempdir().unwrap();
    for (name, config) in [
        (
            "shift_augmentation",
            PvoConfig {
                shift_augmentation: true,
                ..config()
            },
        ),
        (
            "symmetry_augmentation",
            PvoConfig {
                symmetry_augmentation: true,
                ..config()
            },
        ),
        (
            "planner",
            PvoConfig {
                planner: Some(ValuePlannerConfig::new()),
                ..config()
            },
        ),
    ] {
        let error = train_value_network(&demos, &config, &plan(dir.path()), 0, &device)
            .unwrap_err()
            .to_string();
        assert!(
            error.contains(name) && error.contains("vectors of 6 values"),
            "{error}"
        );
    }
}

#[test]
fn a_value_network_for_other_vectors_is_an_error_not_a_panic() {
    let device = perceptual_goals::device::ndarray();
    let env = make("acrobot").unwrap();
    let space = env.spec().observation;
    let four = ValueNetworkConfig::for_vectors(ValueMlpConfig::new(4))
        .try_init(&device)
        .unwrap();
    let error = PvoValueTarget::new(&four, space).unwrap_err().to_string();
    assert!(
        error.contains("vectors of 4 values") && error.contains("vectors of 6 values"),
        "{error}"
    );
    assert!(PvoShaping::new(&four, space, 0.99).is_err());
    let image = ObservationSpace::Image {
        height: 6,
        width: 6,
        channels: 3,
    };
    assert!(PvoValueTarget::new(&four, image).is_err());
    let states = acrobot_demos(1).episodes[0].observations.clone();
    let error = values_of(&four, &states, &device).unwrap_err().to_string();
    assert!(error.contains("vectors of 4 values"), "{error}");
}

#[test]
fn the_plug_ins_value_acrobot_states_as_the_network_does() {
    use burn::tensor::Tensor;
    use perceptual_goals::dqn::{BootstrapTarget, RewardSource};
    use perceptual_goals::rl::replay::{ReplayBuffer, Transition};
    use perceptual_goals_models::{MlpQNetworkConfig, QNetwork};

    let device = perceptual_goals::device::ndarray();
    let demos = acrobot_demos(1);
    let states = &demos.episodes[0].observations;
    let value = ValueNetworkConfig::for_vectors(ValueMlpConfig::new(6))
        .with_value_scale(0.25)
        .try_init(&device)
        .unwrap();
    let mut buffer = ReplayBuffer::new(demos.space, states.len()).unwrap();
    for pair in states.windows(2) {
        buffer
            .push(Transition {
                observation: &pair[0],
                action: 0,
                reward: -1.0,
                next_observation: &pair[1],
                terminated: false,
                truncated: false,
            })
            .unwrap();
    }
    let indices: Vec<usize> = (0..buffer.len()).collect();
    let batch = buffer.batch(&indices, &device);
    let n = indices.len();
    let values = |states: &[Observation]| {
        let values = values_of(&value, states, &device).unwrap();
        Tensor::<1>::from_floats(values.as_slice(), &device)
    };
    let (v_now, v_next) = (values(&states[..n]), values(&states[1..=n]));

    let q = QNetwork::Mlp(MlpQNetworkConfig::new(6, 3).init(&device));
    let target = PvoValueTarget::new(&value, demos.space).unwrap();
    let bootstrapped = target.next_state_values(&batch, &q, &q);
    assert!(bootstrapped.all_close(v_next.clone(), None, None));
    // The potential is the value in units of its targets' spread.
    let mut shaping = PvoShaping::new(&value, demos.space, 0.99).unwrap();
    let expected = (v_next.mul_scalar(0.99) - v_now).div_scalar(0.25) - 1.0;
    assert!(shaping.rewards(&batch).all_close(expected, None, None));
}

#[test]
fn pvo_value_and_shaping_run_dqn_on_acrobot_states() {
    let device = perceptual_goals::device::ndarray();
    let demos = acrobot_demos(6);
    let dir = tempfile::tempdir().unwrap();
    let short = PvoConfig {
        steps: 50,
        ..config()
    };
    let value = train_value_network(&demos, &short, &plan(dir.path()), 0, &device).unwrap();
    let dqn = DqnConfig {
        total_env_steps: 300,
        learning_starts: 100,
        eval_every: 300,
        eval_episodes: 1,
        stop_at_return: None,
        ..DqnConfig::acrobot()
    };
    let make_eval = || make("acrobot").unwrap();
    for method in [PvoRlMethod::Value, PvoRlMethod::Shaping] {
        let mut env = make("acrobot").unwrap();
        let setup = PvoRlSetup {
            method,
            value: Some(&value),
            goal_reward: 1.0,
        };
        let outcome =
            pvo_dqn_run(env.as_mut(), &make_eval, &dqn, setup, 0, &device, &mut ()).unwrap();
        assert_eq!(outcome.env_steps, 300, "{}", method.name());
        assert!(outcome.gradient_steps > 0, "{}", method.name());
        let point = outcome.evaluations.last().expect("an evaluation");
        // Returns are the task's: -1 a step, at most 500 steps.
        assert!(
            (-500.0..=0.0).contains(&point.eval_return_mean),
            "{}: {point:?}",
            method.name()
        );
        assert!(
            point.loss.is_some_and(f64::is_finite),
            "{}: {point:?}",
            method.name()
        );
    }
}
