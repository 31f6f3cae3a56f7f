//! Acrobot-v1: a port of Gymnasium 1.x `classic_control/acrobot.py` ("book" dynamics, one RK4
//! step per action, no torque noise), operation for operation, so trajectories match
//! Gymnasium's to float rounding.

use crate::raster::{self, Point};
use crate::{Env, EnvSpec, Observation, ObservationSpace, RgbImage, Step};
use image::Rgb;
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::f64::consts::PI;

/// Seconds per step.
const DT: f64 = 0.2;
const LINK_LENGTH_1: f64 = 1.0;
const LINK_LENGTH_2: f64 = 1.0;
const LINK_MASS_1: f64 = 1.0;
const LINK_MASS_2: f64 = 1.0;
/// Distance from each link's joint to its centre of mass.
const LINK_COM_POS_1: f64 = 0.5;
const LINK_COM_POS_2: f64 = 0.5;
/// Moment of inertia of either link.
const LINK_MOI: f64 = 1.0;
const GRAVITY: f64 = 9.8;
const MAX_VEL_1: f64 = 4.0 * PI;
const MAX_VEL_2: f64 = 9.0 * PI;
/// The torque on the elbow joint for each action.
const AVAIL_TORQUE: [f64; 3] = [-1.0, 0.0, 1.0];
/// Reset draws every state variable uniformly from `[-RESET_BOUND, RESET_BOUND)`.
const RESET_BOUND: f64 = 0.1;

const SCREEN_DIM: u32 = 500;
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const LINK_COLOR: Rgb<u8> = Rgb([0, 204, 204]);
const JOINT_COLOR: Rgb<u8> = Rgb([204, 204, 0]);

/// The physical state: link angles (radians; 0 = hanging straight down, `theta2` relative to
/// the first link) and their angular velocities.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AcrobotState {
    pub theta1: f64,
    pub theta2: f64,
    pub dtheta1: f64,
    pub dtheta2: f64,
}

/// Two links hanging from a pivot, actuated at the elbow; -1 reward per step until the tip
/// swings above the goal line one link length over the pivot.
#[derive(Debug, Clone, Default)]
pub struct Acrobot {
    state: AcrobotState,
}

impl Acrobot {
    /// An acrobot hanging at rest; call [`Env::reset`] to start an episode.
    pub fn new() -> Self {
        Self::default()
    }

    pub fn state(&self) -> AcrobotState {
        self.state
    }

    /// Replaces the physical state (as assigning `env.unwrapped.state` does in Gymnasium).
    pub fn set_state(&mut self, state: AcrobotState) {
        self.state = state;
    }

    /// The tip is above the goal line.
    fn terminal(&self) -> bool {
        let s = self.state;
        -s.theta1.cos() - (s.theta2 + s.theta1).cos() > 1.0
    }

    fn observation(&self) -> Observation {
        let s = self.state;
        Observation::Vector(
            [
                s.theta1.cos(),
                s.theta1.sin(),
                s.theta2.cos(),
                s.theta2.sin(),
                s.dtheta1,
                s.dtheta2,
            ]
            .map(|v| v as f32)
            .to_vec(),
        )
    }
}

impl Env for Acrobot {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: "acrobot".to_string(),
            observation: ObservationSpace::Vector { dim: 6 },
            action_names: ["torque -1", "torque 0", "torque +1"]
                .map(String::from)
                .to_vec(),
            max_episode_steps: None,
            reward_threshold: Some(-100.0),
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let mut rng = StdRng::seed_from_u64(seed);
        let mut draw = || rng.random_range(-RESET_BOUND..RESET_BOUND);
        self.state = AcrobotState {
            theta1: draw(),
            theta2: draw(),
            dtheta1: draw(),
            dtheta2: draw(),
        };
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let Some(&torque) = AVAIL_TORQUE.get(action) else {
            panic!("Acrobot has actions 0, 1 and 2, got {action}");
        };
        let s = self.state;
        let [theta1, theta2, dtheta1, dtheta2, _] =
            rk4([s.theta1, s.theta2, s.dtheta1, s.dtheta2, torque]);
        self.state = AcrobotState {
            theta1: wrap(theta1, -PI, PI),
            theta2: wrap(theta2, -PI, PI),
            dtheta1: dtheta1.clamp(-MAX_VEL_1, MAX_VEL_1),
            dtheta2: dtheta2.clamp(-MAX_VEL_2, MAX_VEL_2),
        };
        let terminated = self.terminal();
        Step {
            observation: self.observation(),
            reward: if terminated { 0.0 } else { -1.0 },
            terminated,
            truncated: false,
        }
    }

    /// Gymnasium's 500x500 `rgb_array` picture: the goal line, both links and their joints.
    fn render(&self) -> RgbImage {
        let s = self.state;
        let bound = LINK_LENGTH_1 + LINK_LENGTH_2 + 0.2;
        let scale = f64::from(SCREEN_DIM) / (bound * 2.0);
        let offset = f64::from(SCREEN_DIM) / 2.0;
        // Each link points along (sin, -cos) of its absolute angle: straight down at angle 0.
        let pivot = (offset, offset);
        let link_1 = (s.theta1, LINK_LENGTH_1 * scale);
        let link_2 = (s.theta1 + s.theta2, LINK_LENGTH_2 * scale);
        let end = |(x, y): Point, (angle, length): (f64, f64)| {
            (x + length * angle.sin(), y - length * angle.cos())
        };
        let elbow = end(pivot, link_1);

        let mut image = RgbImage::from_pixel(SCREEN_DIM, SCREEN_DIM, WHITE);
        let goal_y = LINK_LENGTH_1 * scale + offset;
        raster::fill_rect(
            &mut image,
            flip((-bound * scale + offset, goal_y)),
            flip((bound * scale + offset, goal_y + 1.0)),
            BLACK,
        );
        for (joint, link) in [(pivot, link_1), (elbow, link_2)] {
            raster::thick_line(
                &mut image,
                flip(joint),
                flip(end(joint, link)),
                0.2 * scale,
                LINK_COLOR,
            );
            raster::fill_circle(&mut image, flip(joint), 0.1 * scale, JOINT_COLOR);
        }
        image
    }
}

/// Gymnasium's `_dsdt` ("book" variant): the time derivative of `[theta1, theta2, dtheta1,
/// dtheta2, torque]`, the torque held constant.
fn dsdt(s: [f64; 5]) -> [f64; 5] {
    let (m1, m2) = (LINK_MASS_1, LINK_MASS_2);
    let l1 = LINK_LENGTH_1;
    let (lc1, lc2) = (LINK_COM_POS_1, LINK_COM_POS_2);
    let (i1, i2) = (LINK_MOI, LINK_MOI);
    let g = GRAVITY;
    let [theta1, theta2, dtheta1, dtheta2, a] = s;

    let d1 =
        m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * theta2.cos()) + i1 + i2;
    let d2 = m2 * (lc2 * lc2 + l1 * lc2 * theta2.cos()) + i2;
    let phi2 = m2 * lc2 * g * (theta1 + theta2 - PI / 2.0).cos();
    let phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * theta2.sin()
        - 2.0 * m2 * l1 * lc2 * dtheta2 * dtheta1 * theta2.sin()
        + (m1 * lc1 + m2 * l1) * g * (theta1 - PI / 2.0).cos()
        + phi2;
    let ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * theta2.sin() - phi2)
        / (m2 * (lc2 * lc2) + i2 - (d2 * d2) / d1);
    let ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
    [dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0]
}

/// Gymnasium's `rk4` over the single interval `[0, DT]`.
fn rk4(y0: [f64; 5]) -> [f64; 5] {
    let dt2 = DT / 2.0;
    let along = |k: [f64; 5], h: f64| std::array::from_fn(|i| y0[i] + h * k[i]);
    let k1 = dsdt(y0);
    let k2 = dsdt(along(k1, dt2));
    let k3 = dsdt(along(k2, dt2));
    let k4 = dsdt(along(k3, DT));
    std::array::from_fn(|i| y0[i] + DT / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// Gymnasium's `wrap`: shifts `x` by whole periods `max - min` into `[min, max]`.
fn wrap(mut x: f64, min: f64, max: f64) -> f64 {
    let period = max - min;
    while x > max {
        x -= period;
    }
    while x < min {
        x += period;
    }
    x
}

/// Gymnasium draws y-up and flips the surface at the end; this maps a y-up point to the image.
fn flip((x, y): Point) -> Point {
    (x, f64::from(SCREEN_DIM) - y)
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

    fn rollout(env: &mut Acrobot, seed: u64, actions: &[usize]) -> Vec<Step> {
        env.reset(seed);
        actions.iter().map(|&a| env.step(a)).collect()
    }

    #[test]
    fn same_seed_gives_same_episode_and_different_seeds_differ() {
        let actions = [2, 0, 1, 2, 2, 0, 0, 1, 2, 0];
        let (mut a, mut b) = (Acrobot::new(), Acrobot::new());
        assert_eq!(a.reset(3), b.reset(3));
        assert_eq!(rollout(&mut a, 3, &actions), rollout(&mut b, 3, &actions));
        assert_ne!(a.reset(3), b.reset(4));
    }

    #[test]
    fn reset_state_lies_in_the_reset_box() {
        let mut env = Acrobot::new();
        for seed in 0..200 {
            let obs = vector(&env.reset(seed));
            assert_eq!(obs.len(), 6);
            let s = env.state();
            for v in [s.theta1, s.theta2, s.dtheta1, s.dtheta2] {
                assert!((-0.1..0.1).contains(&v), "seed {seed}: {s:?}");
            }
            assert_eq!(obs[0], s.theta1.cos() as f32);
            assert_eq!(obs[3], s.theta2.sin() as f32);
        }
    }

    #[test]
    fn hanging_at_rest_without_torque_stays_at_rest() {
        let mut env = Acrobot::new();
        env.reset(0);
        env.set_state(AcrobotState::default());
        for _ in 0..100 {
            let step = env.step(1);
            // Not exactly zero: like Gymnasium, gravity enters as cos(theta - pi/2), and
            // cos(-pi/2) is 6e-17 in floating point; the hanging equilibrium is stable.
            let obs = vector(&step.observation);
            let rest = [1.0, 0.0, 1.0, 0.0, 0.0, 0.0];
            assert!(
                obs.iter().zip(rest).all(|(o, r)| (o - r).abs() < 1e-12),
                "{obs:?}"
            );
            assert_eq!(step.reward, -1.0);
            assert!(!step.terminated && !step.truncated);
        }
    }

    /// The equations of motion written out from Sutton & Barto's acrobot with every constant
    /// substituted, independent of the port's structure.
    fn reference_derivative([t1, t2, w1, w2]: [f64; 4], torque: f64) -> [f64; 4] {
        let d1 = 0.25 + (1.0 + 0.25 + t2.cos()) + 2.0;
        let d2 = (0.25 + 0.5 * t2.cos()) + 1.0;
        let phi2 = 0.5 * 9.8 * (t1 + t2).sin();
        let phi1 = -0.5 * w2 * w2 * t2.sin() - w2 * w1 * t2.sin() + 1.5 * 9.8 * t1.sin() + phi2;
        let a2 =
            (torque + d2 / d1 * phi1 - 0.5 * w1 * w1 * t2.sin() - phi2) / (1.25 - d2 * d2 / d1);
        let a1 = -(d2 * a2 + phi1) / d1;
        [w1, w2, a1, a2]
    }

    fn reference_step(s: [f64; 4], torque: f64) -> [f64; 4] {
        let shifted = |k: [f64; 4], h: f64| std::array::from_fn(|i| s[i] + h * k[i]);
        let k1 = reference_derivative(s, torque);
        let k2 = reference_derivative(shifted(k1, 0.1), torque);
        let k3 = reference_derivative(shifted(k2, 0.1), torque);
        let k4 = reference_derivative(shifted(k3, 0.2), torque);
        std::array::from_fn(|i| s[i] + 0.2 / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
    }

    #[test]
    fn one_step_from_an_asymmetric_state_matches_a_reference_implementation() {
        let start = [0.3, -0.7, 0.5, -1.2];
        let mut env = Acrobot::new();
        env.set_state(AcrobotState {
            theta1: start[0],
            theta2: start[1],
            dtheta1: start[2],
            dtheta2: start[3],
        });
        env.step(2);
        let got = env.state();
        let expected = reference_step(start, 1.0);
        for (g, e) in [got.theta1, got.theta2, got.dtheta1, got.dtheta2]
            .into_iter()
            .zip(expected)
        {
            assert!((g - e).abs() < 1e-9, "{got:?} vs {expected:?}");
        }
    }

    #[test]
    fn angles_wrap_and_velocities_are_bounded() {
        let mut env = Acrobot::new();
        env.set_state(AcrobotState {
            theta1: PI - 0.01,
            theta2: -PI + 0.01,
            dtheta1: 100.0,
            dtheta2: -100.0,
        });
        env.step(1);
        let s = env.state();
        assert!((-PI..=PI).contains(&s.theta1) && (-PI..=PI).contains(&s.theta2));
        assert!(s.dtheta1.abs() <= MAX_VEL_1 && s.dtheta2.abs() <= MAX_VEL_2);
        assert!((wrap(3.0 * PI + 0.5, -PI, PI) - (0.5 - PI)).abs() < 1e-12);
        assert!((wrap(-PI - 0.5, -PI, PI) - (PI - 0.5)).abs() < 1e-12);
    }

    #[test]
    fn reaching_above_the_goal_line_terminates_with_zero_reward() {
        let mut env = Acrobot::new();
        env.reset(0);
        // The first link straight up: the tip is two link lengths above the pivot.
        env.set_state(AcrobotState {
            theta1: PI,
            ..AcrobotState::default()
        });
        let step = env.step(1);
        assert!(step.terminated && !step.truncated);
        assert_eq!(step.reward, 0.0);
    }

    #[test]
    #[should_panic(expected = "actions 0, 1 and 2")]
    fn out_of_range_action_panics() {
        Acrobot::new().step(3);
    }

    fn link_pixels(image: &RgbImage) -> Vec<(u32, u32)> {
        image
            .enumerate_pixels()
            .filter(|(_, _, p)| **p == LINK_COLOR)
            .map(|(x, y, _)| (x, y))
            .collect()
    }

    #[test]
    fn render_draws_hanging_links_that_follow_the_angles() {
        let mut env = Acrobot::new();
        let hanging = env.render();
        assert_eq!(hanging.dimensions(), (500, 500));
        let pixels = link_pixels(&hanging);
        assert!(!pixels.is_empty());
        // Hanging, the links lie below the pivot (image centre) and the goal line above it.
        assert!(pixels.iter().all(|&(_, y)| y >= 250));
        // The goal line, one link length (500 / 4.4 px) above the pivot.
        assert_eq!(*hanging.get_pixel(250, 135), BLACK);
        assert_eq!(*hanging.get_pixel(250, 250), JOINT_COLOR);

        env.set_state(AcrobotState {
            theta1: 1.0,
            theta2: 0.5,
            ..AcrobotState::default()
        });
        let swung = env.render();
        let moved = link_pixels(&swung);
        assert_ne!(pixels, moved);
        // Positive theta1 swings the links to the right of the pivot, as in Gymnasium's picture.
        assert!(moved.iter().all(|&(x, _)| x >= 240));
    }
}
