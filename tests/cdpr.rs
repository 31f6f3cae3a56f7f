//! CDPR on rooms mazes: reward maps cover every free cell, `room_accuracy` tells a reward that
//! favours the goal's room from one that avoids it, the DQN plug-in scores arrival states (also
//! when the learner sees its maze drawn smaller), and bad goal pictures and configurations are
//! errors.

use burn::prelude::*;
use perceptual_goals::cdpr::{
    Cdpr, CdprConfig, GoalBank, GoalDomain, GoalMaze, GoalReward, GoalRewardSource, Start,
    cdpr_towers, level_mazes, random_walk_pictures, reward_map, room_accuracy,
};
use perceptual_goals::dqn::{DqnTrainer, EnvReward, RewardSource};
use perceptual_goals::envs::Env;
use perceptual_goals::envs::maze::{Cell, MazeSplit};
use perceptual_goals::envs::rooms::{AGENT_COLOUR, RoomColour, RoomsConfig, RoomsMaze};
use perceptual_goals::experiments::cdpr::rooms_dqn;
use perceptual_goals::rl::observations::{enlarge, rgb_batch};
use perceptual_goals::rl::replay::{ReplayBuffer, Transition};

fn device() -> Device {
    perceptual_goals::device::ndarray()
}

/// A reward that reads the agent's cell off the picture (its red square) and knows each maze's
/// rooms: `sign` for states in the goal's room, `-sign` elsewhere. Goals are encoded as the
/// colour's index, recognised by looking the picture up in the bank.
struct OracleReward {
    maze: RoomsMaze,
    bank: GoalBank,
    cell_pixels: usize,
    sign: f32,
}

/// The oracle for `maze` drawn at `rooms`' pixels per cell, with one unseen handshape per colour.
fn handshape_oracle(maze: &RoomsMaze, rooms: &RoomsConfig) -> OracleReward {
    OracleReward {
        maze: maze.clone(),
        bank: GoalBank::new(
            GoalDomain::Handshape,
            MazeSplit::Validation,
            1,
            rooms.image_side(),
        ),
        cell_pixels: rooms.cell_pixels,
        sign: 1.0,
    }
}

impl OracleReward {
    fn agent_cell(&self, picture: &[f32], side: usize) -> Cell {
        let red = f32::from(AGENT_COLOUR.0[0]) / 255.0;
        let green = f32::from(AGENT_COLOUR.0[1]) / 255.0;
        let plane = side * side;
        let pixel = (0..plane)
            .find(|&p| (picture[p] - red).abs() < 1e-3 && (picture[plane + p] - green).abs() < 1e-3)
            .expect("the agent is drawn");
        Cell::new(
            pixel / side / self.cell_pixels,
            pixel % side / self.cell_pixels,
        )
    }
}

impl GoalReward for OracleReward {
    fn picture_size(&self) -> (usize, usize) {
        let side = self.maze.size() * self.cell_pixels;
        (side, side)
    }

    fn encode_goal_batch(&self, goal: Tensor<4>, _context: Tensor<4>) -> Tensor<2> {
        let pixels: Vec<f32> = goal.clone().into_data().iter().collect();
        let colour = (0..3)
            .find(|&c| {
                (0..self.bank.per_colour()).any(|k| {
                    let picture = self.bank.picture(RoomColour::ALL[c], k);
                    let theirs: Vec<f32> = picture
                        .as_raw()
                        .iter()
                        .map(|&p| f32::from(p) / 255.0)
                        .collect();
                    // The batch is CHW, the picture HWC: compare the red planes.
                    theirs
                        .iter()
                        .step_by(3)
                        .zip(&pixels)
                        .all(|(a, b)| (a - b).abs() < 1e-6)
                })
            })
            .expect("the goal comes from the bank");
        Tensor::from_data(TensorData::new(vec![colour as f32], [1, 1]), &goal.device())
    }

    fn rewards(&self, states: Tensor<4>, goal: &Tensor<2>) -> Tensor<1> {
        let [batch, _, side, _] = states.dims();
        let colour = RoomColour::ALL[goal.clone().into_scalar::<f32>() as usize];
        let pixels: Vec<f32> = states.clone().into_data().iter().collect();
        let per_state = 3 * side * side;
        let rewards: Vec<f32> = (0..batch)
            .map(|b| {
                let cell = self.agent_cell(&pixels[b * per_state..(b + 1) * per_state], side);
                if self.maze.room_of(cell) == Some(colour) {
                    self.sign
                } else {
                    -self.sign
                }
            })
            .collect();
        Tensor::from_data(TensorData::new(rewards, [batch]), &states.device())
    }
}

/// The first validation level with all three rooms.
fn three_room_maze(rooms: &RoomsConfig) -> RoomsMaze {
    level_mazes(rooms, MazeSplit::Validation, 30)
        .unwrap()
        .into_iter()
        .find(|m| m.rooms().len() == 3)
        .expect("some level has three rooms")
}

#[test]
fn reward_maps_cover_every_free_cell_and_favour_the_oracle_s_room() {
    let rooms = RoomsConfig::default();
    let maze = three_room_maze(&rooms);
    let bank = GoalBank::new(
        GoalDomain::Handshape,
        MazeSplit::Validation,
        2,
        rooms.image_side(),
    );
    let oracle = OracleReward {
        maze: maze.clone(),
        bank: bank.clone(),
        cell_pixels: rooms.cell_pixels,
        sign: 1.0,
    };
    for colour in RoomColour::ALL {
        let context = maze.render(maze.evaluation_start(colour), rooms.cell_pixels);
        let goal = oracle
            .encode_goal(bank.picture(colour, 1), &context, &device())
            .unwrap();
        let map = reward_map(&oracle, &maze, &goal, rooms.cell_pixels, &device());
        let layout = maze.layout();
        for cell in (0..maze.size()).flat_map(|r| (0..maze.size()).map(move |c| Cell::new(r, c))) {
            let reward = map.rewards[layout.index(cell)];
            assert_eq!(reward.is_some(), layout.is_free(cell), "{cell:?}");
            if let Some(reward) = reward {
                let inside = maze.room_of(cell) == Some(colour);
                assert_eq!(reward, if inside { 1.0 } else { -1.0 }, "{cell:?}");
            }
        }
        assert_eq!(map.best_room(&maze), colour);
        assert_eq!(map.room_mean(&maze, colour), Some(1.0));
    }
}

#[test]
fn room_accuracy_is_one_for_the_oracle_and_zero_for_its_opposite() {
    let rooms = RoomsConfig::default();
    let maze = three_room_maze(&rooms);
    let bank = GoalBank::new(
        GoalDomain::Speech,
        MazeSplit::Validation,
        2,
        rooms.image_side(),
    );
    let accuracy = |sign| {
        let oracle = OracleReward {
            maze: maze.clone(),
            bank: bank.clone(),
            cell_pixels: rooms.cell_pixels,
            sign,
        };
        room_accuracy(
            &oracle,
            std::slice::from_ref(&maze),
            &bank,
            2,
            rooms.cell_pixels,
            &device(),
        )
        .unwrap()
    };
    assert_eq!(accuracy(1.0), 1.0);
    assert_eq!(accuracy(-1.0), 0.0);
}

#[test]
fn a_goal_picture_of_the_wrong_size_is_an_error_naming_both_sizes() {
    let config = CdprConfig::default();
    let cdpr = Cdpr::new(&cdpr_towers(&config, &device()).unwrap());
    let side = config.rooms.image_side();
    let picture = GoalDomain::Handshape.picture(RoomColour::Blue, 0, side + 4);
    let right = GoalDomain::Handshape.picture(RoomColour::Blue, 0, side);
    let error = cdpr
        .encode_goal(&picture, &right, &device())
        .unwrap_err()
        .to_string();
    assert!(error.contains("goal picture"), "{error}");
    assert!(error.contains(&format!("{0}x{0}", side + 4)), "{error}");
    assert!(error.contains(&format!("{side}x{side}")), "{error}");
    let context_error = cdpr.encode_goal(&right, &picture, &device()).unwrap_err();
    assert!(context_error.to_string().contains("context picture"));
    let encoded = cdpr.encode_goal(&right, &right, &device()).unwrap();
    assert_eq!(encoded.dims(), [1, 100]);
}

#[test]
fn bad_configurations_are_errors_naming_the_setting() {
    let zero_steps = CdprConfig {
        steps: 0,
        ..CdprConfig::default()
    };
    assert!(
        zero_steps
            .validate()
            .unwrap_err()
            .to_string()
            .contains("steps")
    );
    let momentum = CdprConfig {
        momentum: 1.5,
        ..CdprConfig::default()
    };
    assert!(
        momentum
            .validate()
            .unwrap_err()
            .to_string()
            .contains("momentum")
    );
    let bad_rooms = CdprConfig {
        rooms: RoomsConfig {
            size: 4,
            ..RoomsConfig::default()
        },
        ..CdprConfig::default()
    };
    assert!(bad_rooms.validate().is_err());
}

#[test]
fn the_dqn_plug_in_rewards_each_transition_by_the_state_it_arrives_in() {
    let rooms = RoomsConfig::default();
    let mut env = GoalMaze::new(
        RoomsConfig {
            split: MazeSplit::Validation,
            ..rooms.clone()
        },
        0,
        &RoomColour::ALL,
        RoomColour::Green,
        Start::Anywhere,
    )
    .unwrap();
    let oracle = handshape_oracle(env.maze(), &rooms);
    let bank = &oracle.bank;
    let context = env.context_picture();
    let goal = bank.picture(RoomColour::Green, 0);
    let mut source = GoalRewardSource::new(&oracle, goal, &context, &device()).unwrap();
    let mut buffer = ReplayBuffer::new(env.spec().observation, 64).unwrap();
    let mut expected = Vec::new();
    let mut observation = env.reset(3);
    for step in 0..40 {
        let result = env.step(step % 4);
        let in_goal_room = env.maze().room_of(env.agent()) == Some(RoomColour::Green);
        expected.push(if in_goal_room { 1.0 } else { -1.0 });
        buffer
            .push(Transition {
                observation: &observation,
                action: step % 4,
                reward: 0.0,
                next_observation: &result.observation,
                terminated: false,
                truncated: false,
            })
            .unwrap();
        observation = result.observation;
    }
    let batch = buffer.batch(&(0..40).collect::<Vec<_>>(), &device());
    let rewards: Vec<f32> = source.rewards(&batch).into_data().iter().collect();
    assert_eq!(rewards, expected);

    // Standardised on a random walk: the walk's raw rewards give the shift and the scale.
    let side = rooms.image_side();
    let walk = random_walk_pictures(&mut env, 1000, 1, &device()).unwrap();
    assert_eq!(walk.dims(), [1000, 3, side, side]);
    let encoded = oracle.encode_goal(goal, &context, &device()).unwrap();
    let raw: Vec<f32> = oracle
        .rewards(walk.clone(), &encoded)
        .into_data()
        .iter()
        .collect();
    let mean = raw.iter().sum::<f32>() / raw.len() as f32;
    let spread = (raw.iter().map(|r| (r - mean).powi(2)).sum::<f32>() / raw.len() as f32).sqrt();
    assert!(
        spread > 0.1,
        "the walk visits the goal room and other cells"
    );
    let mut standardised = GoalRewardSource::new(&oracle, goal, &context, &device())
        .unwrap()
        .standardised(walk.clone())
        .unwrap();
    let rewards: Vec<f32> = standardised.rewards(&batch).into_data().iter().collect();
    for (got, raw) in rewards.iter().zip(&expected) {
        assert!((got - (raw - mean) / spread).abs() < 1e-4, "{got} vs {raw}");
    }

    // Rectified at one standard deviation: 0 up to it, the excess above it.
    let mut rectified = GoalRewardSource::new(&oracle, goal, &context, &device())
        .unwrap()
        .standardised(walk.clone())
        .unwrap()
        .rectified(1.0)
        .unwrap();
    let rewards: Vec<f32> = rectified.rewards(&batch).into_data().iter().collect();
    for (got, raw) in rewards.iter().zip(&expected) {
        let excess = ((raw - mean) / spread - 1.0).max(0.0);
        assert!((got - excess).abs() < 1e-4, "{got} vs {excess}");
    }
    assert!(rewards.contains(&0.0), "{rewards:?}");
    let err = GoalRewardSource::new(&oracle, goal, &context, &device())
        .unwrap()
        .rectified(f32::NAN)
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("threshold"), "{err}");

    // One state has no spread to standardise by.
    let err = GoalRewardSource::new(&oracle, goal, &context, &device())
        .unwrap()
        .standardised(walk.narrow(0, 0, 1))
        .err()
        .unwrap()
        .to_string();
    assert!(err.contains("cannot be standardised"), "{err}");
}

#[test]
fn states_drawn_one_pixel_a_cell_are_scored_as_the_rewards_pictures() {
    let rooms = RoomsConfig {
        split: MazeSplit::Validation,
        ..RoomsConfig::default()
    };
    let small = RoomsConfig {
        cell_pixels: 1,
        ..rooms.clone()
    };
    let maze = |config: &RoomsConfig| {
        GoalMaze::new(
            config.clone(),
            0,
            &RoomColour::ALL,
            RoomColour::Green,
            Start::Anywhere,
        )
        .unwrap()
    };
    let (mut env, large) = (maze(&small), maze(&rooms));

    // Repeating each pixel of the one-pixel maze gives exactly the maze at the reward's size.
    let cell = env.maze().evaluation_start(RoomColour::Green);
    let one_pixel = rgb_batch([&env.maze().render(cell, 1)], &device()).unwrap();
    let full = rgb_batch([&env.maze().render(cell, rooms.cell_pixels)], &device()).unwrap();
    let enlarged = enlarge(one_pixel, rooms.cell_pixels);
    assert_eq!(enlarged.dims(), full.dims());
    let difference = (enlarged - full).abs().max().into_scalar::<f32>();
    assert_eq!(difference, 0.0);

    // So the plug-in scores the learner's small states as the oracle scores full pictures.
    let oracle = handshape_oracle(env.maze(), &rooms);
    let bank = &oracle.bank;
    let goal = bank.picture(RoomColour::Green, 0);
    let side = small.image_side();
    let mut source = GoalRewardSource::new(&oracle, goal, &large.context_picture(), &device())
        .unwrap()
        .for_states(side, side)
        .unwrap();
    let mut buffer = ReplayBuffer::new(env.spec().observation, 64).unwrap();
    let mut expected = Vec::new();
    for seed in 0..40 {
        // A fresh episode per step: random starts reach the goal's room and the rest.
        let observation = env.reset(seed);
        let result = env.step(seed as usize % 4);
        let in_goal_room = env.maze().room_of(env.agent()) == Some(RoomColour::Green);
        expected.push(if in_goal_room { 1.0 } else { -1.0 });
        buffer
            .push(Transition {
                observation: &observation,
                action: seed as usize % 4,
                reward: 0.0,
                next_observation: &result.observation,
                terminated: false,
                truncated: false,
            })
            .unwrap();
    }
    assert!(expected.contains(&1.0) && expected.contains(&-1.0));
    let batch = buffer.batch(&(0..40).collect::<Vec<_>>(), &device());
    let rewards: Vec<f32> = source.rewards(&batch).into_data().iter().collect();
    assert_eq!(rewards, expected);

    // States that do not enlarge by a whole factor are refused, naming both sizes.
    let err = GoalRewardSource::new(&oracle, goal, &large.context_picture(), &device())
        .unwrap()
        .for_states(side + 1, side + 1)
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("whole factor") && err.contains("16x16"),
        "{err}"
    );
}

#[test]
fn the_rooms_dqn_learns_to_walk_into_the_goal_room_of_a_small_maze() {
    let config = RoomsConfig {
        size: 11,
        cell_pixels: 1,
        split: MazeSplit::Validation,
        ..RoomsConfig::default()
    };
    let maze = |start| {
        GoalMaze::new(
            config.clone(),
            0,
            &[RoomColour::Blue],
            RoomColour::Blue,
            start,
        )
    };
    let mut env = maze(Start::Anywhere).unwrap();
    let make_eval_env = || -> Box<dyn Env> { Box::new(maze(Start::Evaluation).unwrap()) };
    let dqn = rooms_dqn(30_000);
    let mut trainer = DqnTrainer::new(dqn.clone(), env.spec(), 0, &device()).unwrap();
    let before = trainer.evaluate(&make_eval_env).mean();
    let outcome = trainer
        .run(
            &mut env,
            &make_eval_env,
            &mut EnvReward,
            dqn.bootstrap_target(),
            &mut (),
        )
        .unwrap();
    let returns: Vec<f64> = outcome
        .evaluations
        .iter()
        .map(|p| p.eval_return_mean)
        .collect();
    assert_eq!(before, 0.0, "the untrained policy stays out of the room");
    // The return counts steps in the room: the last three greedy episodes spend most of theirs there.
    let held = returns[returns.len() - 3..].iter().all(|&r| r > 25.0);
    assert!(held, "greedy returns {returns:?}");
}
