//! The robot face environment and the human goal videos, through the public interface.

use perceptual_goals_envs::face::{
    FACE_BOUND, FaceAction, FaceVariable, MAX_FRAMING_SHIFT, MIN_FACE_SIDE,
};
use perceptual_goals_envs::{
    ActionUnit, Env, EnvError, Expression, FaceConfig, FaceState, HumanStyle, ObservationSpace,
    RgbImage, RobotFace, human_expression_video, make, render_human_face, render_robot_face,
};

fn face(expression: Expression) -> RobotFace {
    RobotFace::new(FaceConfig::default(), expression).unwrap()
}

fn applied(unit: ActionUnit, times: usize) -> FaceState {
    let mut state = FaceState::NEUTRAL;
    for _ in 0..times {
        state.apply(unit);
    }
    state
}

fn pixels(state: &FaceState, size: usize) -> Vec<u8> {
    render_robot_face(state, size).into_raw()
}

#[test]
fn the_spec_names_no_op_then_the_fourteen_units_and_a_grey_picture() {
    let spec = face(Expression::Surprise).spec();
    assert_eq!(spec.name, "face-surprise");
    assert_eq!(spec.num_actions(), 15);
    assert_eq!(spec.action_names[0], "NoOp");
    for (name, unit) in spec.action_names[1..].iter().zip(ActionUnit::ALL) {
        assert_eq!(name, unit.name());
    }
    assert_eq!(spec.action_names[6], "LipCornerPuller");
    assert_eq!(
        spec.observation,
        ObservationSpace::Image {
            height: 64,
            width: 64,
            channels: 1
        }
    );
    assert_eq!(spec.max_episode_steps, Some(10));
    for (name, expression) in [
        ("face-happiness", Expression::Happiness),
        ("face-surprise", Expression::Surprise),
    ] {
        let mut env = make(name).unwrap();
        assert_eq!(env.spec(), face(expression).spec());
        assert_eq!(env.reset(0).space(), env.spec().observation);
    }
}

#[test]
fn every_unit_changes_the_state_and_the_picture() {
    for size in [MIN_FACE_SIDE, 64] {
        let neutral = pixels(&FaceState::NEUTRAL, size);
        for unit in ActionUnit::ALL {
            let once = applied(unit, 1);
            assert_ne!(once, FaceState::NEUTRAL, "{unit:?}");
            assert_ne!(pixels(&once, size), neutral, "{unit:?} at {size}");
        }
    }
}

#[test]
fn every_variable_shows_in_the_picture_both_ways() {
    let neutral = pixels(&FaceState::NEUTRAL, 64);
    for variable in FaceVariable::ALL {
        for value in [-0.5, 0.5] {
            let mut state = FaceState::NEUTRAL;
            state.set(variable, value);
            assert_ne!(pixels(&state, 64), neutral, "{variable:?} = {value}");
        }
    }
}

#[test]
fn repeated_units_stop_at_the_bounds() {
    for unit in ActionUnit::ALL {
        let mut state = FaceState::NEUTRAL;
        for _ in 0..10 {
            state.apply(unit);
            assert!(
                state.values.iter().all(|v| v.abs() <= FACE_BOUND),
                "{unit:?}"
            );
        }
        let at_bound = applied(unit, unit.applications_to_bound());
        assert!(at_bound.values.contains(&FACE_BOUND) || at_bound.values.contains(&-FACE_BOUND));
        // All units together, many times over, stay within bounds too.
        for other in ActionUnit::ALL {
            state.apply(other);
        }
        assert!(state.values.iter().all(|v| v.abs() <= FACE_BOUND));
    }
}

#[test]
fn no_op_changes_nothing_and_reset_returns_to_neutral() {
    let mut env = face(Expression::Happiness);
    let start = env.reset(3);
    assert_eq!(*env.state(), FaceState::NEUTRAL);
    let step = env.step(FaceAction::NoOp.index());
    assert_eq!(*env.state(), FaceState::NEUTRAL);
    assert_eq!(step.observation, start);
    env.step(FaceAction::Unit(ActionUnit::JawDrop).index());
    let moved = env.step(FaceAction::Unit(ActionUnit::BrowLowerer).index());
    assert_ne!(moved.observation, start);
    let state = *env.state();
    assert_eq!(env.step(0).observation, moved.observation);
    assert_eq!(*env.state(), state);
    // Any seed gives the same neutral start.
    assert_eq!(env.reset(99), start);
    assert_eq!(*env.state(), FaceState::NEUTRAL);
    assert_eq!(env.steps(), 0);
}

#[test]
fn episodes_terminate_after_their_steps() {
    for episode_steps in [1, 3, 10] {
        let config = FaceConfig {
            episode_steps,
            ..FaceConfig::default()
        };
        let mut env = RobotFace::new(config, Expression::Surprise).unwrap();
        for round in 0..2 {
            env.reset(round);
            for step in 1..=episode_steps {
                let result = env.step(step % 15);
                assert!(!result.truncated);
                assert_eq!(result.terminated, step == episode_steps, "{step}");
            }
        }
    }
}

#[test]
fn the_expressions_units_reach_the_goal_within_an_episode_with_reward_one() {
    for expression in Expression::ALL {
        let mut env = face(expression);
        env.reset(0);
        assert_eq!(*env.goal(), expression.goal_state());
        assert!(expression.applications() <= 10);
        let mut previous = FaceState::NEUTRAL.standard_reward(env.goal());
        let mut last = None;
        for &unit in expression.action_units() {
            for _ in 0..unit.applications_to_bound() {
                let step = env.step(FaceAction::Unit(unit).index());
                assert!(step.reward > previous, "{expression:?} {unit:?}");
                previous = step.reward;
                last = Some(step);
            }
        }
        let last = last.unwrap();
        assert_eq!(*env.state(), expression.goal_state());
        assert_eq!(last.reward, 1.0);
        assert_eq!(env.steps(), expression.applications());
        // Moving on from the goal lowers the reward, and further moves lower it more.
        let away = env.step(FaceAction::Unit(ActionUnit::LipCornerDepressor).index());
        let further = env.step(FaceAction::Unit(ActionUnit::LipCornerDepressor).index());
        assert!(away.reward < 1.0 && further.reward < away.reward);
    }
}

#[test]
fn set_state_clamps_and_render_is_the_observation_in_rgb() {
    let mut env = face(Expression::Happiness);
    let mut state = FaceState::NEUTRAL;
    state.values[FaceVariable::JawDrop as usize] = 4.0;
    env.set_state(state);
    assert_eq!(env.state().get(FaceVariable::JawDrop), 1.0);
    let observation = env.observation();
    let frame = observation.as_image().unwrap();
    assert_eq!(frame.channels, 1);
    let rgb = env.render();
    assert_eq!(rgb.dimensions(), (64, 64));
    for (grey, pixel) in frame.pixels.iter().zip(rgb.pixels()) {
        assert_eq!(pixel.0, [*grey; 3]);
    }
    assert_eq!(pixels(env.state(), 64), frame.pixels);
}

#[test]
fn bad_configs_are_errors() {
    for config in [
        FaceConfig {
            size: MIN_FACE_SIDE - 1,
            ..FaceConfig::default()
        },
        FaceConfig {
            episode_steps: 0,
            ..FaceConfig::default()
        },
    ] {
        let result = RobotFace::new(config, Expression::Happiness);
        assert!(matches!(result, Err(EnvError::InvalidConfig { .. })));
    }
}

/// Mean absolute change of the pixels in a box given as shares of the side.
fn change_in(a: &RgbImage, b: &RgbImage, xs: (f64, f64), ys: (f64, f64)) -> f64 {
    let side = f64::from(a.width());
    let (mut total, mut count) = (0.0, 0usize);
    for (x, y, pixel) in a.enumerate_pixels() {
        let (u, v) = ((f64::from(x) + 0.5) / side, (f64::from(y) + 0.5) / side);
        if (xs.0..xs.1).contains(&u) && (ys.0..ys.1).contains(&v) {
            let other = b.get_pixel(x, y);
            total += pixel
                .0
                .iter()
                .zip(other.0)
                .map(|(&p, q)| f64::from(p.abs_diff(q)))
                .sum::<f64>();
            count += 1;
        }
    }
    total / count as f64
}

/// Centre of the pixels that differ between two pictures, as shares of the side.
fn centre_of_change(a: &RgbImage, b: &RgbImage) -> (f64, f64) {
    let side = f64::from(a.width());
    let changed: Vec<(f64, f64)> = a
        .enumerate_pixels()
        .filter(|&(x, y, pixel)| pixel != b.get_pixel(x, y))
        .map(|(x, y, _)| ((f64::from(x) + 0.5) / side, (f64::from(y) + 0.5) / side))
        .collect();
    let n = changed.len() as f64;
    let sum = changed
        .iter()
        .fold((0.0, 0.0), |acc, p| (acc.0 + p.0, acc.1 + p.1));
    (sum.0 / n, sum.1 / n)
}

#[test]
fn human_videos_go_from_neutral_to_the_expression_at_the_requested_size() {
    let style = HumanStyle::default();
    for expression in Expression::ALL {
        for (frames, size) in [(2, 36), (10, 64), (5, 100)] {
            let video = human_expression_video(&style, expression, frames, size).unwrap();
            assert_eq!(video.len(), frames);
            assert!(
                video
                    .iter()
                    .all(|f| f.dimensions() == (size as u32, size as u32))
            );
            assert_ne!(video[0], video[frames - 1]);
            assert_eq!(video[0], render_human_face(&style, expression, 0.0, size));
            assert_eq!(
                video[frames - 1],
                render_human_face(&style, expression, 1.0, size)
            );
        }
        // Easing in: the first step moves less than a step in the middle.
        let video = human_expression_video(&style, expression, 10, 64).unwrap();
        let step = |i: usize| change_in(&video[i], &video[i + 1], (0.0, 1.0), (0.0, 1.0));
        assert!(step(0) < step(4), "{} {}", step(0), step(4));
    }
    for (frames, size) in [(1, 64), (0, 64), (10, MIN_FACE_SIDE - 1)] {
        let result = human_expression_video(&style, Expression::Happiness, frames, size);
        assert!(matches!(result, Err(EnvError::InvalidConfig { .. })));
    }
}

#[test]
fn different_people_look_different_and_each_is_drawn_the_same_every_time() {
    let a = render_human_face(&HumanStyle::from_seed(1), Expression::Surprise, 0.5, 64);
    let b = render_human_face(&HumanStyle::from_seed(2), Expression::Surprise, 0.5, 64);
    assert_ne!(a, b);
    let again = render_human_face(&HumanStyle::from_seed(1), Expression::Surprise, 0.5, 64);
    assert_eq!(a, again);
}

#[test]
fn the_mouth_moves_more_than_the_hair() {
    for seed in 0..10 {
        let style = HumanStyle::from_seed(seed);
        for expression in Expression::ALL {
            let video = human_expression_video(&style, expression, 10, 64).unwrap();
            let (first, last) = (&video[0], &video[9]);
            let mouth = change_in(first, last, (0.3, 0.7), (0.6, 0.85));
            let hair = change_in(first, last, (0.0, 1.0), (0.0, 0.1));
            assert!(
                mouth > 5.0 && mouth > 10.0 * hair,
                "{seed} {expression:?}: {mouth} {hair}"
            );
        }
    }
}

#[test]
fn the_human_moves_where_the_robot_does() {
    for expression in Expression::ALL {
        let robot_neutral = render_robot_face(&FaceState::NEUTRAL, 64);
        let robot_goal = render_robot_face(&expression.goal_state(), 64);
        let gray_to_rgb = |image: &image::GrayImage| {
            RgbImage::from_fn(64, 64, |x, y| image::Rgb([image.get_pixel(x, y)[0]; 3]))
        };
        let robot = centre_of_change(&gray_to_rgb(&robot_neutral), &gray_to_rgb(&robot_goal));
        for seed in 0..10 {
            let style = HumanStyle::from_seed(seed);
            let video = human_expression_video(&style, expression, 2, 64).unwrap();
            let human = centre_of_change(&video[0], &video[1]);
            // Within the framing's shift and scale, plus a margin for the different looks.
            let tolerance = MAX_FRAMING_SHIFT + 0.06;
            assert!(
                (human.0 - robot.0).abs() < tolerance && (human.1 - robot.1).abs() < tolerance,
                "{expression:?} seed {seed}: human {human:?}, robot {robot:?}"
            );
        }
    }
}
