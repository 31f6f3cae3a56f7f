//! The registry and the time limit: what `make` builds, and how episodes end.

use perceptual_goals_envs::{
    CartPole, CartPoleState, ENV_NAMES, Env, EnvError, ObservationSpace, TimeLimit, make,
};

#[test]
fn make_builds_every_known_env_with_its_gymnasium_spec() {
    let cartpole = make("cartpole").unwrap().spec();
    assert_eq!(cartpole.name, "cartpole");
    assert_eq!(cartpole.observation, ObservationSpace::Vector { dim: 4 });
    assert_eq!(cartpole.num_actions(), 2);
    assert_eq!(cartpole.max_episode_steps, Some(500));
    assert_eq!(cartpole.reward_threshold, Some(475.0));

    let acrobot = make("acrobot").unwrap().spec();
    assert_eq!(acrobot.name, "acrobot");
    assert_eq!(acrobot.observation, ObservationSpace::Vector { dim: 6 });
    assert_eq!(acrobot.num_actions(), 3);
    assert_eq!(acrobot.max_episode_steps, Some(500));
    assert_eq!(acrobot.reward_threshold, Some(-100.0));

    for name in ENV_NAMES {
        let mut env = make(name).unwrap();
        let obs = env.reset(0);
        assert_eq!(obs.space(), env.spec().observation, "{name}");
    }
    assert_eq!(make("CartPole-v1").unwrap().spec(), cartpole);
    assert_eq!(make("Acrobot-v1").unwrap().spec(), acrobot);
}

#[test]
fn make_builds_10x10_mazes_that_see_20_pixel_images() {
    for name in ["maze", "maze-obstacles"] {
        let spec = make(name).unwrap().spec();
        assert_eq!(spec.name, name);
        let image = ObservationSpace::Image {
            height: 20,
            width: 20,
            channels: 3,
        };
        assert_eq!(spec.observation, image);
        assert_eq!(spec.action_names, ["up", "down", "left", "right"]);
        assert_eq!(spec.max_episode_steps, Some(400));
    }
}

#[test]
fn the_raw_env_has_no_time_limit() {
    assert_eq!(CartPole::new().spec().max_episode_steps, None);
}

#[test]
fn unknown_name_is_an_error_listing_the_known_ones() {
    let Err(error) = make("nope") else {
        panic!("make(\"nope\") built an environment");
    };
    assert!(matches!(&error, EnvError::UnknownEnv { name, .. } if name == "nope"));
    let message = error.to_string();
    for name in ENV_NAMES {
        assert!(message.contains(name), "{message}");
    }
}

#[test]
fn balanced_cartpole_is_truncated_exactly_at_step_500() {
    let mut env = make("cartpole").unwrap();
    let mut obs = env.reset(0);
    for t in 1..=500 {
        // Push towards where the pole is falling; enough to keep it up for 500 steps.
        let s = obs.as_vector().unwrap();
        let step = env.step(usize::from(s[2] + 0.5 * s[3] > 0.0));
        assert!(!step.terminated, "fell at step {t}");
        assert_eq!(step.truncated, t == 500, "step {t}");
        assert_eq!(step.reward, 1.0);
        obs = step.observation;
    }
}

#[test]
fn idle_acrobot_is_truncated_exactly_at_step_500() {
    let mut env = make("acrobot").unwrap();
    env.reset(0);
    for t in 1..=500 {
        let step = env.step(1);
        assert!(!step.terminated, "reached the goal at step {t}");
        assert_eq!(step.truncated, t == 500, "step {t}");
        assert_eq!(step.reward, -1.0);
    }
}

#[test]
fn time_limit_truncates_at_its_limit_and_restarts_on_reset() {
    let mut env = TimeLimit::new(CartPole::new(), 3);
    assert_eq!(env.spec().max_episode_steps, Some(3));
    for _ in 0..2 {
        env.reset(1);
        let truncated: Vec<bool> = (0..3).map(|_| env.step(0).truncated).collect();
        assert_eq!(truncated, [false, false, true]);
    }
}

#[test]
fn termination_and_truncation_are_reported_apart() {
    let mut env = TimeLimit::new(CartPole::new(), 3);
    env.reset(0);
    env.inner_mut().set_state(CartPoleState {
        theta: 0.25,
        ..CartPoleState::default()
    });
    let fell = env.step(1);
    assert!(fell.terminated && !fell.truncated && fell.done());

    // A fall on the last allowed step is both.
    env.reset(0);
    env.step(1);
    env.step(1);
    env.inner_mut().set_state(CartPoleState {
        theta: 0.25,
        ..CartPoleState::default()
    });
    let last = env.step(1);
    assert!(last.terminated && last.truncated);
}

#[test]
fn renders_have_gymnasium_sizes() {
    for (name, size) in [("cartpole", (600, 400)), ("acrobot", (500, 500))] {
        let mut env = make(name).unwrap();
        env.reset(0);
        assert_eq!(env.render().dimensions(), size, "{name}");
    }
}
