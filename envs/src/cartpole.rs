//! CartPole-v1: a port of Gymnasium 1.x `classic_control/cartpole.py`, operation for operation,
//! so trajectories match Gymnasium's to float rounding.

use crate::raster::{self, Point};
use crate::{Env, EnvSpec, Observation, ObservationSpace, RgbImage, Step};
use image::Rgb;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

const GRAVITY: f64 = 9.8;
const MASS_CART: f64 = 1.0;
const MASS_POLE: f64 = 0.1;
const TOTAL_MASS: f64 = MASS_POLE + MASS_CART;
/// Half the pole's length (Gymnasium's `length`).
const LENGTH: f64 = 0.5;
const POLE_MASS_LENGTH: f64 = MASS_POLE * LENGTH;
const FORCE_MAG: f64 = 10.0;
/// Seconds per step.
const TAU: f64 = 0.02;
/// The pole angle (12 degrees) past which the episode terminates.
const THETA_THRESHOLD: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
/// The cart position past which the episode terminates.
const X_THRESHOLD: f64 = 2.4;
/// Reset draws every state variable uniformly from `[-RESET_BOUND, RESET_BOUND)`.
const RESET_BOUND: f64 = 0.05;

const SCREEN_WIDTH: u32 = 600;
const SCREEN_HEIGHT: u32 = 400;
const CART_WIDTH: f64 = 50.0;
const CART_HEIGHT: f64 = 30.0;
/// Height of the cart's centre (and of the track) above the picture's bottom edge.
const CART_Y: f64 = 100.0;
const POLE_WIDTH: f64 = 10.0;
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const POLE_COLOR: Rgb<u8> = Rgb([202, 152, 101]);
const AXLE_COLOR: Rgb<u8> = Rgb([129, 132, 203]);

/// The physical state: cart position and velocity, pole angle (radians, 0 = upright, positive
/// leans right) and angular velocity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CartPoleState {
    pub x: f64,
    pub x_dot: f64,
    pub theta: f64,
    pub theta_dot: f64,
}

/// A pole balanced on a cart that is pushed left or right; +1 reward per step while upright.
#[derive(Debug, Clone, Default)]
pub struct CartPole {
    state: CartPoleState,
    /// Gymnasium's `steps_beyond_terminated is not None`: a terminal step was already rewarded,
    /// so stepping on past it earns 0.
    terminated_before: bool,
}

impl CartPole {
    /// A cart at rest in the centre with the pole upright; call [`Env::reset`] to start an episode.
    pub fn new() -> Self {
        Self::default()
    }

    pub fn state(&self) -> CartPoleState {
        self.state
    }

    /// Replaces the physical state (as assigning `env.unwrapped.state` does in Gymnasium); the
    /// episode's termination bookkeeping is left as it is.
    pub fn set_state(&mut self, state: CartPoleState) {
        self.state = state;
    }

    fn observation(&self) -> Observation {
        let s = self.state;
        Observation::Vector(vec![
            s.x as f32,
            s.x_dot as f32,
            s.theta as f32,
            s.theta_dot as f32,
        ])
    }
}

impl Env for CartPole {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: "cartpole".to_string(),
            observation: ObservationSpace::Vector { dim: 4 },
            action_names: vec!["push left".to_string(), "push right".to_string()],
            max_episode_steps: None,
            reward_threshold: Some(475.0),
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut draw = || rng.random_range(-RESET_BOUND..RESET_BOUND);
        self.state = CartPoleState {
            x: draw(),
            x_dot: draw(),
            theta: draw(),
            theta_dot: draw(),
        };
        self.terminated_before = false;
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let force = match action {
            0 => -FORCE_MAG,
            1 => FORCE_MAG,
            _ => panic!("CartPole has actions 0 and 1, got {action}"),
        };
        let CartPoleState {
            mut x,
            mut x_dot,
            mut theta,
            mut theta_dot,
        } = self.state;
        let costheta = theta.cos();
        let sintheta = theta.sin();

        let temp = (force + POLE_MASS_LENGTH * (theta_dot * theta_dot) * sintheta) / TOTAL_MASS;
        let thetaacc = (GRAVITY * sintheta - costheta * temp)
            / (LENGTH * (4.0 / 3.0 - MASS_POLE * (costheta * costheta) / TOTAL_MASS));
        let xacc = temp - POLE_MASS_LENGTH * thetaacc * costheta / TOTAL_MASS;

        // Explicit Euler: positions move with the old velocities.
        x += TAU * x_dot;
        x_dot += TAU * xacc;
        theta += TAU * theta_dot;
        theta_dot += TAU * thetaacc;
        self.state = CartPoleState {
            x,
            x_dot,
            theta,
            theta_dot,
        };

        let terminated = !(-X_THRESHOLD..=X_THRESHOLD).contains(&x)
            || !(-THETA_THRESHOLD..=THETA_THRESHOLD).contains(&theta);
        let reward = if !terminated {
            1.0
        } else if !self.terminated_before {
            self.terminated_before = true;
            1.0
        } else {
            0.0
        };
        Step {
            observation: self.observation(),
            reward,
            terminated,
            truncated: false,
        }
    }

    /// Gymnasium's 600x400 `rgb_array` picture: the cart on its track, the pole from the axle.
    fn render(&self) -> RgbImage {
        let scale = f64::from(SCREEN_WIDTH) / (2.0 * X_THRESHOLD);
        let pole_len = scale * (2.0 * LENGTH);
        let cart_x = self.state.x * scale + f64::from(SCREEN_WIDTH) / 2.0;
        let axle = (cart_x, CART_Y + CART_HEIGHT / 4.0);
        // Gymnasium rotates the pole by -theta, so positive theta leans it to the right.
        let (lean_x, lean_y) = (self.state.theta.sin(), self.state.theta.cos());
        let pole_base = (
            axle.0 - lean_x * POLE_WIDTH / 2.0,
            axle.1 - lean_y * POLE_WIDTH / 2.0,
        );
        let pole_tip = (
            axle.0 + lean_x * (pole_len - POLE_WIDTH / 2.0),
            axle.1 + lean_y * (pole_len - POLE_WIDTH / 2.0),
        );

        let mut image = RgbImage::from_pixel(SCREEN_WIDTH, SCREEN_HEIGHT, WHITE);
        raster::fill_rect(
            &mut image,
            flip((cart_x - CART_WIDTH / 2.0, CART_Y - CART_HEIGHT / 2.0)),
            flip((cart_x + CART_WIDTH / 2.0, CART_Y + CART_HEIGHT / 2.0)),
            BLACK,
        );
        raster::thick_line(
            &mut image,
            flip(pole_base),
            flip(pole_tip),
            POLE_WIDTH,
            POLE_COLOR,
        );
        raster::fill_circle(&mut image, flip(axle), POLE_WIDTH / 2.0, AXLE_COLOR);
        raster::fill_rect(
            &mut image,
            flip((0.0, CART_Y)),
            flip((f64::from(SCREEN_WIDTH), CART_Y + 1.0)),
            BLACK,
        );
        image
    }
}

/// Gymnasium draws y-up and flips the surface at the end; this maps a y-up point to the image.
fn flip((x, y): Point) -> Point {
    (x, f64::from(SCREEN_HEIGHT) - y)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vector(observation: &Observation) -> Vec<f32> {
        observation
            .as_vector()
            .expect("a vector observation")
            .to_vec()
    }

    fn rollout(env: &mut CartPole, seed: u64, actions: &[usize]) -> Vec<Step> {
        env.reset(seed);
        actions.iter().map(|&a| env.step(a)).collect()
    }

    #[test]
    fn same_seed_gives_same_episode_and_different_seeds_differ() {
        let actions = [1, 0, 0, 1, 1, 0, 1, 1, 0, 0];
        let (mut a, mut b) = (CartPole::new(), CartPole::new());
        assert_eq!(a.reset(7), b.reset(7));
        assert_eq!(rollout(&mut a, 7, &actions), rollout(&mut b, 7, &actions));
        assert_ne!(a.reset(7), b.reset(8));
    }

    #[test]
    fn reset_state_lies_in_the_reset_box() {
        let mut env = CartPole::new();
        for seed in 0..200 {
            let obs = vector(&env.reset(seed));
            assert_eq!(obs.len(), 4);
            assert!(
                obs.iter().all(|v| (-0.05..0.05).contains(v)),
                "seed {seed}: {obs:?}"
            );
        }
    }

    #[test]
    fn one_step_from_rest_matches_the_equations_by_hand() {
        let mut env = CartPole::new();
        env.reset(0);
        env.set_state(CartPoleState::default());
        let step = env.step(1);

        // theta = theta_dot = 0, so sin = 0, cos = 1 and only the push acts.
        let temp = 10.0 / 1.1;
        let thetaacc = (0.0 - 1.0 * temp) / (0.5 * (4.0 / 3.0 - 0.1 / 1.1));
        let xacc = temp - 0.05 * thetaacc / 1.1;
        let expected = CartPoleState {
            x: 0.0,
            x_dot: 0.02 * xacc,
            theta: 0.0,
            theta_dot: 0.02 * thetaacc,
        };
        let got = env.state();
        for (g, e) in [
            (got.x, expected.x),
            (got.x_dot, expected.x_dot),
            (got.theta, expected.theta),
            (got.theta_dot, expected.theta_dot),
        ] {
            assert!((g - e).abs() < 1e-12, "{got:?} vs {expected:?}");
        }
        // Pushing right accelerates the cart right and swings the pole left.
        assert!(got.x_dot > 0.0 && got.theta_dot < 0.0);
        assert_eq!(
            vector(&step.observation),
            [0.0, expected.x_dot as f32, 0.0, expected.theta_dot as f32]
        );
        assert_eq!(step.reward, 1.0);
        assert!(!step.terminated && !step.truncated);
    }

    #[test]
    fn pushes_are_mirror_images() {
        let mut env = CartPole::new();
        env.set_state(CartPoleState::default());
        env.step(0);
        let left = env.state();
        env.set_state(CartPoleState::default());
        env.step(1);
        let right = env.state();
        assert_eq!(left.x_dot, -right.x_dot);
        assert_eq!(left.theta_dot, -right.theta_dot);
    }

    #[test]
    fn falling_pole_terminates_with_reward_then_earns_nothing() {
        let mut env = CartPole::new();
        env.reset(0);
        env.set_state(CartPoleState {
            theta: 0.25,
            ..CartPoleState::default()
        });
        let fell = env.step(1);
        assert!(fell.terminated && !fell.truncated);
        assert_eq!(fell.reward, 1.0);
        let after = env.step(1);
        assert!(after.terminated);
        assert_eq!(after.reward, 0.0);

        // A new episode rewards its terminal step again.
        env.reset(0);
        env.set_state(CartPoleState {
            x: 2.45,
            ..CartPoleState::default()
        });
        assert_eq!(env.step(0).reward, 1.0);
    }

    #[test]
    fn cart_leaving_the_track_terminates() {
        let mut env = CartPole::new();
        env.set_state(CartPoleState {
            x: -2.39,
            x_dot: -1.0,
            ..CartPoleState::default()
        });
        assert!(env.step(0).terminated);
    }

    #[test]
    #[should_panic(expected = "actions 0 and 1")]
    fn out_of_range_action_panics() {
        CartPole::new().step(2);
    }

    fn pole_pixels(image: &RgbImage) -> Vec<(u32, u32)> {
        image
            .enumerate_pixels()
            .filter(|(_, _, p)| **p == POLE_COLOR)
            .map(|(x, y, _)| (x, y))
            .collect()
    }

    #[test]
    fn render_draws_an_upright_pole_that_follows_theta() {
        let mut env = CartPole::new();
        let upright = env.render();
        assert_eq!(upright.dimensions(), (600, 400));
        let pixels = pole_pixels(&upright);
        assert!(!pixels.is_empty());
        // Upright, the pole rises from the cart (y = 100 from the bottom) to its tip.
        let top = pixels.iter().map(|&(_, y)| y).min().unwrap();
        let tip_height = CART_Y + CART_HEIGHT / 4.0 + 125.0 - POLE_WIDTH / 2.0;
        assert!((f64::from(top) + 0.5 - (400.0 - tip_height)).abs() <= 1.0);
        assert_eq!(*upright.get_pixel(300, 400 - 90), BLACK);

        env.set_state(CartPoleState {
            theta: 0.2,
            ..CartPoleState::default()
        });
        let leaning = env.render();
        let moved = pole_pixels(&leaning);
        assert_ne!(pixels, moved);
        // Positive theta leans the pole to the right of the axle.
        let mean_x = moved.iter().map(|&(x, _)| f64::from(x)).sum::<f64>() / moved.len() as f64;
        assert!(mean_x > 305.0, "mean pole x {mean_x}");
    }
}
