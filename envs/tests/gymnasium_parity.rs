//! Replays trajectories recorded from Gymnasium 1.4.0 (`tests/data`) and checks every step:
//! observation to 1e-5, and reward, termination and truncation exactly.

use perceptual_goals_envs::{Acrobot, AcrobotState, CartPole, CartPoleState, Env, TimeLimit};
use serde::Deserialize;

/// Gymnasium's own episode limit for both v1 tasks.
const MAX_EPISODE_STEPS: usize = 500;
const OBS_TOLERANCE: f64 = 1e-5;

#[derive(Deserialize)]
struct Recording {
    source: String,
    episodes: Vec<Episode>,
}

#[derive(Deserialize)]
struct Episode {
    /// The physical state right after Gymnasium's reset, in the env's state order.
    initial_state: [f64; 4],
    actions: Vec<usize>,
    steps: Vec<RecordedStep>,
}

#[derive(Deserialize)]
struct RecordedStep {
    obs: Vec<f64>,
    reward: f64,
    terminated: bool,
    truncated: bool,
}

fn load(file: &str) -> Recording {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let recording: Recording =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert!(recording.source.starts_with("gymnasium"), "{path}");
    assert!(!recording.episodes.is_empty(), "{path}");
    recording
}

/// Steps `env` through the episode's actions, comparing each step with Gymnasium's.
fn replay(env: &mut impl Env, episode: &Episode, label: &str) {
    assert_eq!(episode.actions.len(), episode.steps.len(), "{label}");
    for (t, (&action, expected)) in episode.actions.iter().zip(&episode.steps).enumerate() {
        let step = env.step(action);
        let obs = step.observation.as_vector().expect("a vector observation");
        assert_eq!(obs.len(), expected.obs.len(), "{label} step {t}");
        for (i, (&got, &want)) in obs.iter().zip(&expected.obs).enumerate() {
            assert!(
                (f64::from(got) - want).abs() <= OBS_TOLERANCE,
                "{label} step {t} obs[{i}]: {got} vs Gymnasium's {want}"
            );
        }
        assert_eq!(step.reward, expected.reward, "{label} step {t} reward");
        assert_eq!(
            step.terminated, expected.terminated,
            "{label} step {t} terminated"
        );
        assert_eq!(
            step.truncated, expected.truncated,
            "{label} step {t} truncated"
        );
    }
}

#[test]
fn cartpole_matches_gymnasium() {
    let recording = load("cartpole-v1.json");
    for (n, episode) in recording.episodes.iter().enumerate() {
        let mut env = TimeLimit::new(CartPole::new(), MAX_EPISODE_STEPS);
        env.reset(n as u64);
        let [x, x_dot, theta, theta_dot] = episode.initial_state;
        env.inner_mut().set_state(CartPoleState {
            x,
            x_dot,
            theta,
            theta_dot,
        });
        replay(&mut env, episode, &format!("CartPole episode {n}"));
    }
}

#[test]
fn acrobot_matches_gymnasium() {
    let recording = load("acrobot-v1.json");
    // The Acrobot recordings run to the time limit, so they also check the truncation step.
    assert!(
        recording
            .episodes
            .iter()
            .any(|e| e.steps.last().is_some_and(|s| s.truncated))
    );
    for (n, episode) in recording.episodes.iter().enumerate() {
        let mut env = TimeLimit::new(Acrobot::new(), MAX_EPISODE_STEPS);
        env.reset(n as u64);
        let [theta1, theta2, dtheta1, dtheta2] = episode.initial_state;
        env.inner_mut().set_state(AcrobotState {
            theta1,
            theta2,
            dtheta1,
            dtheta2,
        });
        replay(&mut env, episode, &format!("Acrobot episode {n}"));
    }
}
