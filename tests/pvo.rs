//! PVO step 1 on A* maze demonstrations: the learned value rises towards the goal.

use perceptual_goals::data::{Demonstrations, Episode, record_maze_episode};
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{ExpertOptions, Maze, MazeConfig, MazeFamily};
use perceptual_goals::envs::pouring::PouringConfig;
use perceptual_goals::envs::{Observation, ObservationSpace};
use perceptual_goals::experiments::pvo::maze_setting::maze_demonstrations;
use perceptual_goals::experiments::pvo::pouring::pouring_demonstrations;
use perceptual_goals::pvo::{PvoConfig, train_value_network, value_map, video_values};
use perceptual_goals::rl::observations::stack;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use perceptual_goals_models::ObservationBatch;

fn maze_demos(episodes: u64, size: usize) -> Demonstrations {
    let mut maze = Maze::new(MazeConfig {
        size,
        ..MazeConfig::default()
    })
    .unwrap();
    let episodes = (0..episodes)
        .map(|seed| record_maze_episode(&mut maze, seed, ExpertOptions::OPTIMAL).unwrap())
        .collect();
    Demonstrations::new(episodes, Some("maze".into()), &|i| {
        format!("episode {i}").into()
    })
    .unwrap()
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

#[test]
fn learned_values_rise_along_an_unseen_demonstration() {
    let device = perceptual_goals::device::ndarray();
    let demos = maze_demos(60, 6);
    let config = PvoConfig {
        gamma: 0.8,
        learning_rate: 3e-4,
        steps: 300,
        filters: [8, 16, 16, 16, 16],
        ..PvoConfig::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let network = train_value_network(&demos, &config, &plan(dir.path()), 0, &device).unwrap();
    // Demonstrations of unseen maze levels (seeds the training never drew).
    let unseen = maze_demos(160, 6);
    let (mut rising, mut total) = (0, 0);
    for episode in unseen
        .episodes
        .iter()
        .skip(60)
        .filter(|e| e.observations.len() >= 4)
    {
        let Some(ObservationBatch::Image(images)) =
            stack(&episode.observations, unseen.space, &device)
        else {
            panic!("maze observations are images");
        };
        let values: Vec<f32> = network.forward(images).into_data().iter().collect();
        rising += (values.last() > values.first()) as usize;
        total += 1;
    }
    assert!(
        total >= 50,
        "{total} unseen demonstrations of 4+ observations"
    );
    assert!(
        rising as f64 >= 0.7 * total as f64,
        "the goal is valued above the start in {rising} of {total} unseen demonstrations"
    );
}

/// The planner learns from obstacle mazes of sizes 6 to 10 what A.3's network does not: values
/// that follow the path around obstacles, on larger unseen mazes too.
#[test]
fn the_planner_values_unseen_larger_obstacle_mazes_by_their_paths() {
    use perceptual_goals::envs::maze::MazeSplit;
    use perceptual_goals_models::ValuePlannerConfig;

    let device = perceptual_goals::device::ndarray();
    let config = |size, split| MazeConfig {
        size,
        family: MazeFamily::Obstacles,
        split,
        cell_pixels: 1,
        canvas_cells: Some(12),
        place_randomly: true,
        ..MazeConfig::default()
    };
    let mut mazes: Vec<Maze> = (6..=10)
        .map(|size| Maze::new(config(size, MazeSplit::Train)).unwrap())
        .collect();
    let episodes = (0..200)
        .map(|i| record_maze_episode(&mut mazes[i % 5], i as u64, ExpertOptions::OPTIMAL).unwrap())
        .collect();
    let demos = Demonstrations::new(episodes, Some("maze".into()), &|i| {
        format!("episode {i}").into()
    })
    .unwrap();
    // gamma 0.9: on mazes this small, 0.99 leaves a detour worth too little to learn walls in
    // a test's few steps.
    let pvo = PvoConfig {
        gamma: 0.9,
        learning_rate: 1e-2,
        steps: 600,
        planner: Some(ValuePlannerConfig::new()),
        symmetry_augmentation: true,
        ..PvoConfig::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let network = train_value_network(&demos, &pvo, &plan(dir.path()), 0, &device).unwrap();
    let mut unseen = Maze::new(config(12, MazeSplit::Validation)).unwrap();
    let rhos: Vec<f64> = (0..5)
        .map(|level| {
            unseen.reset(level);
            value_map(&mut unseen, &network, &device)
                .unwrap()
                .spearman
                .unwrap_or(0.0)
        })
        .collect();
    let mean = rhos.iter().sum::<f64>() / rhos.len() as f64;
    // Minus the Manhattan distance scores about 0.79 on such mazes
    // (examples/diagnostics/pvo_maze_values).
    assert!(
        mean > 0.9,
        "value_spearman {mean:.3} on unseen 12x12 mazes, {rhos:.2?}"
    );
}

#[test]
fn bad_inputs_are_clear_errors() {
    let device = perceptual_goals::device::ndarray();
    let dir = tempfile::tempdir().unwrap();
    let demos = maze_demos(3, 4);
    let bad_gamma = PvoConfig {
        gamma: 1.5,
        ..PvoConfig::default()
    };
    let error = train_value_network(&demos, &bad_gamma, &plan(dir.path()), 0, &device)
        .unwrap_err()
        .to_string();
    assert!(error.contains("gamma"), "{error}");
    let vectors = Demonstrations::new(
        vec![Episode {
            observations: vec![
                Observation::Vector(vec![0.0]),
                Observation::Vector(vec![1.0]),
            ],
            actions: None,
            episode_return: None,
        }],
        None,
        &|_| "vectors".into(),
    )
    .unwrap();
    assert_eq!(vectors.space, ObservationSpace::Vector { dim: 1 });
    // Vectors train an MLP (tests/pvo_vectors.rs), on which the picture augmentations mean nothing.
    let shifted = PvoConfig {
        shift_augmentation: true,
        ..PvoConfig::default()
    };
    let error = train_value_network(&vectors, &shifted, &plan(dir.path()), 0, &device)
        .unwrap_err()
        .to_string();
    assert!(error.contains("shift_augmentation"), "{error}");
}

#[test]
fn the_dqn_plug_ins_compute_values_in_batch_and_refuse_other_images() {
    use burn::module::Module;
    use burn::tensor::Tensor;
    use perceptual_goals::dqn::{BootstrapTarget, RewardSource};
    use perceptual_goals::pvo::{PvoShaping, PvoValueTarget};
    use perceptual_goals::rl::replay::{ReplayBuffer, Transition};
    use perceptual_goals_models::{MlpQNetworkConfig, QNetwork, ValueNetworkConfig};

    let device = perceptual_goals::device::ndarray();
    let demos = maze_demos(2, 5);
    let frames = &demos.episodes[0].observations;
    let value = ValueNetworkConfig::new(3, 10, 10)
        .try_init(&device)
        .unwrap();
    let mut buffer = ReplayBuffer::new(demos.space, 8).unwrap();
    for pair in frames.windows(2) {
        buffer
            .push(Transition {
                observation: &pair[0],
                action: 0,
                reward: 0.5,
                next_observation: &pair[1],
                terminated: false,
                truncated: false,
            })
            .unwrap();
    }
    let indices: Vec<usize> = (0..buffer.len()).collect();
    let batch = buffer.batch(&indices, &device);
    let images = |observations: &[Observation]| {
        let Some(ObservationBatch::Image(images)) = stack(observations, demos.space, &device)
        else {
            panic!("images");
        };
        value.forward(images)
    };
    let n = indices.len();
    let v_now = images(&frames[..n]);
    let v_next = images(&frames[1..=n]);

    let q = QNetwork::Mlp(MlpQNetworkConfig::new(1, 4).init(&device));
    let target = PvoValueTarget::new(&value, demos.space).unwrap();
    let bootstrapped = target.next_state_values(&batch, &q, &q);
    assert!(bootstrapped.all_close(v_next.clone(), None, None));
    // The same task in other units: values and rewards scaled alike.
    let doubled = target.scaled(2.0).next_state_values(&batch, &q, &q);
    assert!(doubled.all_close(v_next.clone().mul_scalar(2.0), None, None));
    let rewards = perceptual_goals::dqn::ScaledReward(2.0).rewards(&batch);
    assert!(rewards.all_close(batch.rewards.clone().mul_scalar(2.0), None, None));

    let mut shaping = PvoShaping::new(&value, demos.space, 0.9).unwrap();
    let expected = v_next.clone().mul_scalar(0.9) - v_now.clone() + 0.5;
    assert!(shaping.rewards(&batch).all_close(expected, None, None));
    // For a goal worth 10 the potential is in the task's units: ten times the value.
    let mut tenfold = PvoShaping::new(&value, demos.space, 0.9)
        .unwrap()
        .scaled(10.0);
    let expected = (v_next.mul_scalar(0.9) - v_now).mul_scalar(10.0) + 0.5;
    assert!(tenfold.rewards(&batch).all_close(expected, None, None));

    // A death (a termination without reward) ends at potential 0; the goal keeps its value.
    let mut endings = ReplayBuffer::new(demos.space, 2).unwrap();
    for (i, reward) in [(0, 0.0), (1, 1.0)] {
        endings
            .push(Transition {
                observation: &frames[i],
                action: 0,
                reward,
                next_observation: &frames[i + 1],
                terminated: true,
                truncated: false,
            })
            .unwrap();
    }
    let ended = endings.batch(&[0, 1], &device);
    let v = images(&frames[..3])
        .into_data()
        .try_to_vec::<f32>()
        .unwrap();
    let expected = Tensor::<1>::from_floats([-v[0], 1.0 + 0.9 * v[2] - v[1]], &device);
    assert!(shaping.rewards(&ended).all_close(expected, None, None));

    let other = ObservationSpace::Image {
        height: 12,
        width: 12,
        channels: 3,
    };
    let error = PvoValueTarget::new(&value, other).unwrap_err().to_string();
    assert!(error.contains("10x10x3"), "{error}");
    assert!(PvoShaping::new(&value, demos.space, 0.0).is_err());

    // The potential is the value in units of the targets' spread the network learned.
    let spread = 0.25;
    let scaled = ValueNetworkConfig::new(3, 10, 10)
        .with_value_scale(spread)
        .try_init(&device)
        .unwrap()
        .load_record(value.clone().into_record());
    let (v_now, v_next) = (
        images(&frames[..n]).mul_scalar(spread),
        images(&frames[1..=n]).mul_scalar(spread),
    );
    let mut shaping = PvoShaping::new(&scaled, demos.space, 0.9).unwrap();
    let expected = (v_next.mul_scalar(0.9) - v_now).div_scalar(spread) + 0.5;
    assert!(shaping.rewards(&batch).all_close(expected, None, None));
    let flat = ValueNetworkConfig::new(3, 10, 10)
        .with_value_scale(0.0)
        .try_init(&device)
        .unwrap();
    let error = PvoShaping::new(&flat, demos.space, 0.9)
        .unwrap_err()
        .to_string();
    assert!(error.contains("value_scale"), "{error}");
}

#[test]
fn a_value_map_covers_every_free_cell_and_leaves_the_agent_where_it_was() {
    use perceptual_goals::envs::maze::{Cell, MazeFamily};
    use perceptual_goals_models::ValueNetworkConfig;

    let device = perceptual_goals::device::ndarray();
    let mut maze = Maze::new(MazeConfig {
        size: 7,
        family: MazeFamily::Obstacles,
        ..MazeConfig::default()
    })
    .unwrap();
    maze.reset(2);
    let start = maze.agent();
    let value = ValueNetworkConfig::new(3, 14, 14)
        .with_filters([4, 4, 4, 4, 4])
        .try_init(&device)
        .unwrap();
    let map = value_map(&mut maze, &value, &device).unwrap();
    assert_eq!(maze.agent(), start);
    let layout = maze.layout();
    for row in 0..7 {
        for col in 0..7 {
            let cell = Cell::new(row, col);
            assert_eq!(
                map.values[layout.index(cell)].is_some(),
                layout.is_free(cell),
                "{cell:?}"
            );
        }
    }
    let rho = map
        .spearman
        .expect("an untrained network still varies across cells");
    assert!((-1.0..=1.0).contains(&rho));
}

#[test]
fn values_learned_from_pouring_videos_rise_through_an_unseen_one() {
    let device = perceptual_goals::device::ndarray();
    let video = PouringConfig {
        width: 24,
        height: 24,
        frames: 12,
    };
    let demos = pouring_demonstrations(&video, 0..6).unwrap();
    assert_eq!(demos.episodes.len(), 6);
    assert!(demos.episodes.iter().all(|e| e.observations.len() == 12));
    let config = PvoConfig {
        learning_rate: 1e-3,
        steps: 150,
        filters: [8, 8, 8, 8, 8],
        validation_share: 0.0,
        ..PvoConfig::default()
    };
    let dir = tempfile::tempdir().unwrap();
    let network = train_value_network(&demos, &config, &plan(dir.path()), 0, &device).unwrap();
    let unseen = pouring_demonstrations(&video, 100..101).unwrap();
    let scored = video_values(&network, &unseen.episodes[0].observations, &device).unwrap();
    assert_eq!(scored.values.len(), 12);
    let rho = scored.spearman.unwrap();
    assert!(rho > 0.8, "value_spearman on the unseen video {rho}");

    // Frames of another size than the network's are refused, with both sizes named.
    let other = pouring_demonstrations(
        &PouringConfig {
            width: 32,
            ..video.clone()
        },
        0..1,
    )
    .unwrap();
    let error = video_values(&network, &other.episodes[0].observations, &device)
        .unwrap_err()
        .to_string();
    assert!(error.contains("24x24"), "{error}");
}

#[test]
fn maze_demonstrations_cover_every_training_size_on_one_canvas() {
    let demos = maze_demonstrations(MazeFamily::Obstacles, 17, ExpertOptions::OPTIMAL).unwrap();
    assert_eq!(demos.episodes.len(), 17);
    assert_eq!(
        demos.space,
        ObservationSpace::Image {
            height: 25,
            width: 25,
            channels: 3
        }
    );
    assert_eq!(demos.env.as_deref(), Some("maze-obstacles"));
    // Every demonstration ends on its goal: the goal colour is gone from its last picture.
    for episode in &demos.episodes {
        let Observation::Image(last) = episode.observations.last().unwrap() else {
            panic!("maze observations are images")
        };
        let goal_pixels = last.pixels.chunks(3).filter(|p| *p == [0, 255, 0]).count();
        assert_eq!(goal_pixels, 0);
    }
}

#[test]
fn a_value_training_resumed_after_its_first_epoch_ends_with_the_uninterrupted_network() {
    let device = perceptual_goals::device::ndarray();
    let demos = maze_demos(8, 5);
    let config = PvoConfig {
        gamma: 0.8,
        learning_rate: 1e-3,
        batch_size: 4,
        steps: 6,
        steps_per_epoch: 3,
        filters: [4, 4, 4, 4, 4],
        kernels: [3, 3, 2, 2, 1],
        ..PvoConfig::default()
    };
    let checkpointed = |dir: &std::path::Path, resume| TrainingPlan {
        checkpoints: true,
        resume,
        ..plan(dir)
    };
    let whole_dir = tempfile::tempdir().unwrap();
    let whole = train_value_network(
        &demos,
        &config,
        &checkpointed(whole_dir.path(), false),
        0,
        &device,
    )
    .unwrap();
    // A run stopped after its first epoch has that epoch's checkpoint and nothing after it.
    let stopped = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(stopped.path().join("checkpoint")).unwrap();
    for part in ["model", "optim", "scheduler"] {
        let file = format!("checkpoint/{part}-1.bpk");
        if whole_dir.path().join(&file).exists() {
            std::fs::copy(whole_dir.path().join(&file), stopped.path().join(&file)).unwrap();
        }
    }
    let resumed = train_value_network(
        &demos,
        &config,
        &checkpointed(stopped.path(), true),
        0,
        &device,
    )
    .unwrap();
    let first_epoch_only = train_value_network(
        &demos,
        &PvoConfig {
            steps: 3,
            ..config.clone()
        },
        &plan(tempfile::tempdir().unwrap().path()),
        0,
        &device,
    )
    .unwrap();
    let observations: Vec<&Observation> = demos.episodes[0].observations.iter().collect();
    let values = |network: &perceptual_goals_models::ValueNetwork| -> Vec<f32> {
        let Some(ObservationBatch::Image(images)) =
            stack(observations.iter().copied(), demos.space, &device)
        else {
            panic!("maze observations are images")
        };
        network.forward(images).into_data().iter::<f32>().collect()
    };
    assert_eq!(values(&resumed), values(&whole));
    // The resumed run trained its second epoch on the second chunk of samples.
    assert_ne!(values(&resumed), values(&first_epoch_only));
}
