//! The library on an environment of one's own: a point mass that must reach a target, defined
//! here and nowhere in the library, with settings no built-in environment has (3 observations,
//! 5 actions, a return between -100 and 10). A DQN expert learns it from the environment's
//! reward; its observation-only demonstrations then teach ILPO and BCO, and the same
//! demonstrations with their actions teach BC. Every method runs on its generic defaults (but
//! for one DQN setting, see [`Scale::full`]). Runs in about two minutes on two cores:
//!
//! ```text
//! cargo run --release --example own_env
//! ```

use burn::prelude::Device;
use image::Rgb;
use perceptual_goals::data::record_demonstrations;
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, EnvReward, MaxTargetQ, TargetUpdate};
use perceptual_goals::envs::{
    Env, EnvSpec, Observation, ObservationSpace, RgbImage, Step, TimeLimit,
};
use perceptual_goals::imitation::bc::{BcConfig, train_bc};
use perceptual_goals::imitation::bco::{BcoConfig, train_bco};
use perceptual_goals::imitation::ilpo::{IlpoConfig, remap_actions, train_latent_policy};
use perceptual_goals::rl::evaluation::{EvalStats, evaluate};
use perceptual_goals::rl::policy::{Greedy, Policy, RandomPolicy};
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Seconds per step.
const DT: f32 = 0.1;
/// The share of its velocity the mass keeps over a step; friction takes the rest.
const DAMPING: f32 = 0.8;
/// The five actions: accelerations in units per second squared.
const ACCELERATIONS: [f32; 5] = [-4.0, -2.0, 0.0, 2.0, 4.0];
/// Closer than this to the target counts as reaching it.
const TOLERANCE: f32 = 0.1;
/// What reaching the target pays; every other step costs the distance to it (at most 2).
pub const GOAL_REWARD: f64 = 10.0;
/// Episodes are cut after this many steps.
const MAX_STEPS: usize = 50;
/// The lowest return: the track's whole length, 2, paid at every step.
pub const LOWEST_RETURN: f64 = -2.0 * MAX_STEPS as f64;

/// A point mass on the track [-1, 1]: it observes its position, its velocity and the target's
/// position, accelerates one of five ways, pays its distance to the target every step and ends
/// the episode on reaching it.
#[derive(Debug, Default)]
pub struct PointReach {
    position: f32,
    velocity: f32,
    target: f32,
}

impl PointReach {
    fn observation(&self) -> Observation {
        Observation::Vector(vec![self.position, self.velocity, self.target])
    }
}

impl Env for PointReach {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: "point-reach".to_string(),
            observation: ObservationSpace::Vector { dim: 3 },
            action_names: ACCELERATIONS
                .iter()
                .map(|a| format!("accelerate {a}"))
                .collect(),
            max_episode_steps: None,
            reward_threshold: None,
        }
    }

    /// The mass at rest and the target at least half the track away, both drawn from `seed`.
    fn reset(&mut self, seed: u64) -> Observation {
        let mut rng = StdRng::seed_from_u64(seed);
        self.position = rng.random_range(-1.0..1.0);
        self.velocity = 0.0;
        self.target = loop {
            let target = rng.random_range(-1.0..1.0);
            if (target - self.position).abs() > 0.5 {
                break target;
            }
        };
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let acceleration = ACCELERATIONS
            .get(action)
            .unwrap_or_else(|| panic!("PointReach has actions 0 to 4, got {action}"));
        self.velocity = DAMPING * self.velocity + acceleration * DT;
        self.position += self.velocity * DT;
        // The track's ends stop the mass.
        if self.position.abs() > 1.0 {
            self.position = self.position.clamp(-1.0, 1.0);
            self.velocity = 0.0;
        }
        let distance = (self.position - self.target).abs();
        let reached = distance < TOLERANCE;
        Step {
            observation: self.observation(),
            reward: if reached {
                GOAL_REWARD
            } else {
                -f64::from(distance)
            },
            terminated: reached,
            truncated: false,
        }
    }

    /// The track as a grey line, the target as a red bar, the mass as a black square.
    fn render(&self) -> RgbImage {
        let (width, height) = (200, 40);
        let column = |x: f32| ((x + 1.0) / 2.0 * (width - 1) as f32).round() as u32;
        let mut image = RgbImage::from_pixel(width, height, Rgb([255, 255, 255]));
        for x in 0..width {
            image.put_pixel(x, height / 2, Rgb([160, 160, 160]));
        }
        let target = column(self.target);
        for y in 5..height - 5 {
            image.put_pixel(target, y, Rgb([200, 30, 30]));
        }
        let mass = column(self.position);
        for x in mass.saturating_sub(3)..(mass + 4).min(width) {
            for y in height / 2 - 3..height / 2 + 4 {
                image.put_pixel(x, y, Rgb([0, 0, 0]));
            }
        }
        image
    }
}

/// A fresh environment, as every trainer and evaluation builds its own.
pub fn make_env() -> Box<dyn Env> {
    Box::new(TimeLimit::new(PointReach::default(), MAX_STEPS))
}

/// How long every stage trains.
pub struct Scale {
    pub dqn: DqnConfig,
    /// Expert episodes recorded as demonstrations.
    pub demo_episodes: usize,
    pub ilpo: IlpoConfig,
    pub bc: BcConfig,
    pub bco: BcoConfig,
    /// Episodes each final evaluation plays.
    pub eval_episodes: usize,
}

impl Scale {
    /// The generic defaults of every method, but for one: the DQN target network is copied
    /// every 2,500 gradient steps, not 10,000. Stable-Baselines3, whose defaults
    /// [`DqnConfig::generic`] takes, counts its 10,000 in env steps, and at one gradient step
    /// per 4 env steps that is 2,500 of ours; copied every 10,000, the target moves twice in
    /// the run and the greedy expert stalls in rare states (at rest against a wall).
    pub fn full() -> Self {
        Self {
            dqn: DqnConfig {
                target_update: TargetUpdate::Hard { every: 2_500 },
                ..DqnConfig::generic()
            },
            demo_episodes: 50,
            ilpo: IlpoConfig::default(),
            bc: BcConfig::default(),
            bco: BcoConfig::default(),
            eval_episodes: 50,
        }
    }

    /// Every stage for a few seconds, which shows that the pipeline runs, not how well.
    pub fn shortened() -> Self {
        Self {
            dqn: DqnConfig {
                total_env_steps: 30_000,
                eval_every: 10_000,
                eval_episodes: 5,
                ..Self::full().dqn
            },
            demo_episodes: 20,
            ilpo: IlpoConfig {
                epochs: 2,
                remap_env_steps: 100,
                eval_episodes: 3,
                ..IlpoConfig::default()
            },
            bc: BcConfig {
                epochs: 3,
                ..BcConfig::default()
            },
            bco: BcoConfig {
                env_steps: 100,
                gradient_steps: 100,
                eval_episodes: 3,
                ..BcoConfig::default()
            },
            eval_episodes: 10,
        }
    }
}

/// The greedy returns of each policy on the same fresh episodes.
pub struct Returns {
    pub random: EvalStats,
    pub expert: EvalStats,
    pub ilpo: EvalStats,
    /// ILPO's greedy return before its remapping step took any env step.
    pub ilpo_before_remap: f64,
    pub bc: EvalStats,
    pub bco: EvalStats,
    /// The demonstrations' transitions.
    pub demo_transitions: usize,
}

/// Trains the expert, records its demonstrations, imitates them three ways and evaluates
/// every policy greedily on `scale.eval_episodes` episodes none of them trained on.
pub fn pipeline(scale: &Scale, device: &Device) -> perceptual_goals::Result<Returns> {
    let seed = 0;
    let spec = make_env().spec();
    let evaluate_on =
        |policy: &mut dyn Policy| evaluate(&make_env, policy, scale.eval_episodes, seed + 1);

    // The expert: DQN on the environment's own reward, its best evaluated network.
    let mut env = make_env();
    let mut trainer = DqnTrainer::new(scale.dqn.clone(), spec.clone(), seed, device)?;
    let outcome = trainer.run(&mut env, &make_env, &mut EnvReward, &MaxTargetQ, &mut ())?;
    let (_, network) = outcome.best.expect("at least one evaluation");
    let mut expert = Greedy::new(&network, spec.observation, device);

    // Its demonstrations, with the actions it took; only BC may read those.
    let recorded =
        record_demonstrations(env.as_mut(), &mut expert, scale.demo_episodes, 0, 0.0, seed)?;
    let observations_only = recorded.without_actions();

    let plan = |epochs| TrainingPlan {
        dir: std::env::temp_dir().join(format!("own-env-{}", std::process::id())),
        epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let actions = spec.num_actions();
    let latent = train_latent_policy(
        &observations_only,
        actions,
        &scale.ilpo,
        &plan(scale.ilpo.epochs),
        seed,
        device,
    )?;
    let mut ilpo = remap_actions(
        &latent,
        env.as_mut(),
        &make_env,
        &scale.ilpo,
        seed,
        device,
        &mut StepProgress::silent(),
    )?;
    let bc = train_bc(
        &recorded,
        actions,
        &scale.bc,
        &plan(scale.bc.epochs),
        seed,
        device,
    )?;
    let _ = std::fs::remove_dir_all(plan(0).dir);
    let mut bco = train_bco(
        &observations_only,
        env.as_mut(),
        &make_env,
        &scale.bco,
        seed,
        device,
        &mut StepProgress::silent(),
    )?;

    let mut random = RandomPolicy {
        num_actions: actions,
        rng: StdRng::seed_from_u64(seed),
    };
    Ok(Returns {
        random: evaluate_on(&mut random),
        expert: evaluate_on(&mut expert),
        ilpo: evaluate_on(&mut ilpo.policy),
        ilpo_before_remap: ilpo.curve[0].eval_return_mean,
        bc: evaluate_on(&mut Greedy::new(&bc, spec.observation, device)),
        bco: evaluate_on(&mut bco.agent),
        demo_transitions: observations_only.transitions(),
    })
}

fn main() -> perceptual_goals::Result<()> {
    let started = std::time::Instant::now();
    let scale = Scale::full();
    let returns = pipeline(&scale, &Device::flex())?;
    println!(
        "point-reach: {} demonstration transitions; greedy returns over {} new episodes \
         (each between {LOWEST_RETURN} and {GOAL_REWARD}):",
        returns.demo_transitions, scale.eval_episodes
    );
    let rows = [
        ("random", &returns.random),
        ("DQN expert", &returns.expert),
        ("ILPO", &returns.ilpo),
        ("BC", &returns.bc),
        ("BCO", &returns.bco),
    ];
    for (name, stats) in rows {
        println!("  {name:<10} {:7.2} ± {:5.2}", stats.mean(), stats.std());
    }
    println!(
        "  (ILPO before its remapping step: {:.2})",
        returns.ilpo_before_remap
    );
    println!("{:.0} s in all", started.elapsed().as_secs_f64());
    Ok(())
}
