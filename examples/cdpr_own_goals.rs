//! CDPR (chapter 5) on goals and states of one's own, away from the rooms mazes.
//!
//! The states are rendered scenes: a red marker on a 6x6 grid, in one of four quadrants, among
//! random distractor shapes. The goals come from another domain: a symbol drawn by hand for each
//! quadrant (a plus, a ring, a triangle, a cross), jittered, tilted and noisy, on paper, in
//! pictures of another size. The twin towers learn which symbol goes with which scenes from
//! pairs alone, and are scored on symbols and scenes held out from training. Then the reward of a
//! held-out symbol is the only reward DQN gets in a small environment of the example's own, where
//! the agent moves the marker and should end its episode in the symbol's quadrant.
//!
//! ```text
//! cargo run --release --example cdpr_own_goals                 # about 2 min on two cores
//! cargo run --release --example cdpr_own_goals -- --write DIR  # the data as PNG folders, for
//!     pgs cdpr train --goals DIR/goals --states DIR/states --satisfies DIR/satisfies.csv --out OUT
//! ```

use burn::prelude::Device;
use image::Rgb;
use perceptual_goals::cdpr::{
    Cdpr, GoalAccuracy, GoalRewardSource, UserCdprConfig, UserGoalData, goal_accuracy,
    random_walk_pictures, train_user_cdpr,
};
use perceptual_goals::dqn::{DqnConfig, DqnTrainer, NetworkConfig, TargetUpdate};
use perceptual_goals::envs::{Env, EnvSpec, Frame, Observation, ObservationSpace, RgbImage, Step};
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::RandomPolicy;
use perceptual_goals::rl::schedule::LinearSchedule;
use perceptual_goals::train::learner::{Dashboard, TrainingPlan};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use std::collections::BTreeSet;
use std::path::Path;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// The goal ids: the quadrants, in the order of [`quadrant`].
pub const GOALS: [&str; 4] = ["north-west", "north-east", "south-west", "south-east"];
/// The scene's grid, its cells' pixels and its side; the symbols' side.
const CELLS: usize = 6;
const CELL: usize = 4;
pub const SCENE: usize = CELLS * CELL;
pub const SYMBOL: usize = 20;
/// Steps of an episode of [`MarkerEnv`]: the farthest start is 6 moves from its quadrant.
const EPISODE_STEPS: usize = 12;

/// The quadrant of a cell: 0 north-west, 1 north-east, 2 south-west, 3 south-east.
pub fn quadrant((row, col): (usize, usize)) -> usize {
    (row / (CELLS / 2)) * 2 + col / (CELLS / 2)
}

/// A distractor: a filled square or a ring of one colour, anywhere on the scene.
#[derive(Debug, Clone)]
struct Distractor {
    centre: (f32, f32),
    radius: f32,
    ring: bool,
    colour: Rgb<u8>,
}

fn distractors(rng: &mut StdRng) -> Vec<Distractor> {
    const COLOURS: [Rgb<u8>; 5] = [
        Rgb([60, 110, 230]),
        Rgb([70, 200, 90]),
        Rgb([230, 210, 60]),
        Rgb([80, 210, 220]),
        Rgb([230, 230, 230]),
    ];
    (0..rng.random_range(2..=4))
        .map(|_| Distractor {
            centre: (
                rng.random_range(0.0..SCENE as f32),
                rng.random_range(0.0..SCENE as f32),
            ),
            radius: rng.random_range(1.5..4.0),
            ring: rng.random_bool(0.5),
            colour: COLOURS[rng.random_range(0..COLOURS.len())],
        })
        .collect()
}

/// The scene: the distractors on a dark ground, then the marker, 3x3 pixels in its cell.
fn scene(marker: (usize, usize), distractors: &[Distractor]) -> RgbImage {
    let mut picture = RgbImage::from_pixel(SCENE as u32, SCENE as u32, Rgb([30, 30, 40]));
    for (x, y, pixel) in picture.enumerate_pixels_mut() {
        let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
        for d in distractors {
            let (dx, dy) = (px - d.centre.0, py - d.centre.1);
            let inside = if d.ring {
                ((dx * dx + dy * dy).sqrt() - d.radius).abs() < 0.7
            } else {
                dx.abs() < d.radius && dy.abs() < d.radius
            };
            if inside {
                *pixel = d.colour;
            }
        }
    }
    let (top, left) = (marker.0 * CELL, marker.1 * CELL);
    for y in top..top + CELL - 1 {
        for x in left..left + CELL - 1 {
            picture.put_pixel(x as u32, y as u32, Rgb([220, 40, 40]));
        }
    }
    picture
}

/// Distance from `p` to the segment `a`-`b`.
fn to_segment(p: (f32, f32), a: (f32, f32), b: (f32, f32)) -> f32 {
    let (abx, aby) = (b.0 - a.0, b.1 - a.1);
    let t = (((p.0 - a.0) * abx + (p.1 - a.1) * aby) / (abx * abx + aby * aby)).clamp(0.0, 1.0);
    let (dx, dy) = (p.0 - a.0 - t * abx, p.1 - a.1 - t * aby);
    (dx * dx + dy * dy).sqrt()
}

/// Goal `goal`'s symbol as a hand might draw it: placed, sized, tilted and inked at random, on
/// noisy paper.
fn symbol(goal: usize, rng: &mut StdRng) -> RgbImage {
    let half = SYMBOL as f32 / 2.0;
    let centre = (
        half + rng.random_range(-2.0..2.0),
        half + rng.random_range(-2.0..2.0),
    );
    let size = rng.random_range(5.0..7.5);
    let tilt: f32 = rng.random_range(-0.3..0.3);
    let width = rng.random_range(0.7..1.3);
    let ink = Rgb([
        rng.random_range(10..70),
        rng.random_range(10..70),
        rng.random_range(60..140),
    ]);
    // A point of the unit shape, tilted, scaled and placed.
    let place = |(x, y): (f32, f32)| {
        let (s, c) = tilt.sin_cos();
        (
            centre.0 + size * (c * x - s * y),
            centre.1 + size * (s * x + c * y),
        )
    };
    let segments: Vec<((f32, f32), (f32, f32))> = match goal {
        0 => vec![((-1.0, 0.0), (1.0, 0.0)), ((0.0, -1.0), (0.0, 1.0))],
        2 => vec![
            ((0.0, -1.0), (0.9, 0.8)),
            ((0.9, 0.8), (-0.9, 0.8)),
            ((-0.9, 0.8), (0.0, -1.0)),
        ],
        3 => vec![((-0.8, -0.8), (0.8, 0.8)), ((-0.8, 0.8), (0.8, -0.8))],
        _ => vec![],
    };
    let segments: Vec<_> = segments
        .into_iter()
        .map(|(a, b)| (place(a), place(b)))
        .collect();
    let mut picture = RgbImage::new(SYMBOL as u32, SYMBOL as u32);
    for (x, y, pixel) in picture.enumerate_pixels_mut() {
        let p = (x as f32 + 0.5, y as f32 + 0.5);
        let distance = if goal == 1 {
            let (dx, dy) = (p.0 - centre.0, p.1 - centre.1);
            ((dx * dx + dy * dy).sqrt() - 0.8 * size).abs()
        } else {
            segments
                .iter()
                .map(|&(a, b)| to_segment(p, a, b))
                .fold(f32::MAX, f32::min)
        };
        let paper: i32 = 225 + rng.random_range(-15..=15);
        *pixel = if distance < width {
            ink
        } else {
            Rgb([paper, paper - 5, paper - 20].map(|v| v.clamp(0, 255) as u8))
        };
    }
    picture
}

/// `scenes` scenes with the marker on a uniformly random cell (each satisfies its quadrant's
/// goal) and `symbols` symbols of every goal, drawn from `seed`.
pub fn make_data(
    scenes: usize,
    symbols: usize,
    seed: u64,
) -> perceptual_goals::Result<UserGoalData> {
    let mut rng = StdRng::seed_from_u64(seed);
    let goals = (0..symbols)
        .flat_map(|_| 0..GOALS.len())
        .map(|g| (GOALS[g].to_string(), symbol(g, &mut rng)))
        .collect();
    let states = (0..scenes)
        .map(|_| {
            let marker = (rng.random_range(0..CELLS), rng.random_range(0..CELLS));
            let picture = scene(marker, &distractors(&mut rng));
            (
                picture,
                BTreeSet::from([GOALS[quadrant(marker)].to_string()]),
            )
        })
        .collect();
    UserGoalData::new(goals, states)
}

/// Writes `data` in the layout `pgs cdpr train --satisfies` reads: `goals/<goal id>/NNNN.png`,
/// `states/NNNN.png` and `satisfies.csv`.
pub fn write_folders(data: &UserGoalData, dir: &Path) -> std::io::Result<()> {
    let png = |picture: &RgbImage, path: &Path| picture.save(path).map_err(std::io::Error::other);
    for (g, id) in data.goal_ids().iter().enumerate() {
        let folder = dir.join("goals").join(id);
        std::fs::create_dir_all(&folder)?;
        for (k, picture) in data.goal_pictures(g).iter().enumerate() {
            png(picture, &folder.join(format!("{k:04}.png")))?;
        }
    }
    let states = dir.join("states");
    std::fs::create_dir_all(&states)?;
    let mut csv = String::from("state,goals\n");
    for (k, picture) in data.states().iter().enumerate() {
        let name = format!("{k:04}.png");
        png(picture, &states.join(&name))?;
        let goals: Vec<&str> = data
            .goals_of(k)
            .iter()
            .map(|&g| data.goal_ids()[g].as_str())
            .collect();
        csv.push_str(&format!("{name},{}\n", goals.join(";")));
    }
    std::fs::write(dir.join("satisfies.csv"), csv)
}

/// The marker on the scene's grid, among distractors redrawn every episode; it starts outside
/// the goal's quadrant and moves a cell per step. Its own reward, 1 when an episode ends with the
/// marker in the goal's quadrant, is what evaluations count; learners get a CDPR's instead.
pub struct MarkerEnv {
    goal: usize,
    marker: (usize, usize),
    distractors: Vec<Distractor>,
    elapsed: usize,
}

impl MarkerEnv {
    pub fn new(goal: usize) -> Self {
        Self {
            goal,
            marker: (0, 0),
            distractors: Vec::new(),
            elapsed: 0,
        }
    }

    fn observation(&self) -> Observation {
        Observation::Image(Frame::from_rgb(&self.render()))
    }
}

impl Env for MarkerEnv {
    fn spec(&self) -> EnvSpec {
        EnvSpec {
            name: format!("marker-{}", GOALS[self.goal]),
            observation: ObservationSpace::Image {
                height: SCENE,
                width: SCENE,
                channels: 3,
            },
            action_names: ["up", "down", "left", "right"].map(String::from).to_vec(),
            max_episode_steps: Some(EPISODE_STEPS),
            reward_threshold: None,
        }
    }

    fn reset(&mut self, seed: u64) -> Observation {
        let mut rng = StdRng::seed_from_u64(seed);
        self.distractors = distractors(&mut rng);
        self.marker = loop {
            let cell = (rng.random_range(0..CELLS), rng.random_range(0..CELLS));
            if quadrant(cell) != self.goal {
                break cell;
            }
        };
        self.elapsed = 0;
        self.observation()
    }

    fn step(&mut self, action: usize) -> Step {
        let (row, col) = self.marker;
        self.marker = match action {
            0 => (row.saturating_sub(1), col),
            1 => ((row + 1).min(CELLS - 1), col),
            2 => (row, col.saturating_sub(1)),
            3 => (row, (col + 1).min(CELLS - 1)),
            _ => panic!("MarkerEnv has 4 actions, got {action}"),
        };
        self.elapsed += 1;
        let truncated = self.elapsed == EPISODE_STEPS;
        let arrived = truncated && quadrant(self.marker) == self.goal;
        Step {
            observation: self.observation(),
            reward: f64::from(u8::from(arrived)),
            terminated: false,
            truncated,
        }
    }

    fn render(&self) -> RgbImage {
        scene(self.marker, &self.distractors)
    }
}

/// How much the example does.
pub struct Scale {
    pub scenes: usize,
    pub symbols: usize,
    pub cdpr_steps: usize,
    pub dqn_steps: usize,
    pub eval_episodes: usize,
}

impl Scale {
    pub const FULL: Scale = Scale {
        scenes: 1200,
        symbols: 60,
        cdpr_steps: 1500,
        dqn_steps: 4000,
        eval_episodes: 50,
    };
}

/// Trains the towers on the training part of `data`'s split and scores them on its test part.
pub fn train_and_score(
    data: &UserGoalData,
    scale: &Scale,
    seed: u64,
    device: &Device,
) -> perceptual_goals::Result<(Cdpr, GoalAccuracy, UserGoalData)> {
    let config = UserCdprConfig {
        steps: scale.cdpr_steps,
        ..UserCdprConfig::default()
    };
    let splits = data.split(config.validation_share, config.test_share, seed)?;
    let plan = TrainingPlan {
        dir: std::env::temp_dir().join(format!("cdpr-own-goals-{}", std::process::id())),
        epochs: 1,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let towers = train_user_cdpr(
        &splits.train,
        &splits.validation,
        &config,
        &plan,
        seed,
        device,
    );
    let _ = std::fs::remove_dir_all(&plan.dir);
    let cdpr = Cdpr::new(&towers?);
    let score = goal_accuracy(&cdpr, &splits.test, device)?;
    Ok((cdpr, score, splits.test))
}

/// DQN in [`MarkerEnv`] for `goal`, rewarded only by `cdpr` for the held-out `symbol`: the final
/// greedy success rate, and that of random moves.
pub fn dqn_success(
    cdpr: &Cdpr,
    goal: usize,
    symbol: &RgbImage,
    scale: &Scale,
    seed: u64,
    device: &Device,
) -> perceptual_goals::Result<(f64, f64)> {
    let mut env = MarkerEnv::new(goal);
    let chance_states = random_walk_pictures(&mut env, 1000, seed, device)?;
    // Standardised on chance states, rewarded only a standard deviation above them, as the
    // rooms experiment does.
    let mut reward = GoalRewardSource::for_env(cdpr, symbol, &mut env, seed, device)?
        .standardised(chance_states)?
        .rectified(1.0)?;
    let config = DqnConfig {
        total_env_steps: scale.dqn_steps,
        network: NetworkConfig::CentredMlp { hidden: vec![128] },
        learning_rate: 1e-3,
        buffer_capacity: scale.dqn_steps,
        learning_starts: 500,
        gamma: 0.9,
        train_freq: 1,
        target_update: TargetUpdate::Hard { every: 100 },
        double_dqn: true,
        exploration: LinearSchedule {
            start: 1.0,
            end: 0.05,
            fraction: 0.5,
        },
        eval_every: scale.dqn_steps,
        eval_episodes: scale.eval_episodes,
        ..DqnConfig::generic()
    };
    let make_env = move || -> Box<dyn Env> { Box::new(MarkerEnv::new(goal)) };
    let mut trainer = DqnTrainer::new(config.clone(), env.spec(), seed, device)?;
    let outcome = trainer.run(
        &mut env,
        &make_env,
        &mut reward,
        config.bootstrap_target(),
        &mut (),
    )?;
    let success = outcome
        .evaluations
        .last()
        .map_or(0.0, |p| p.eval_return_mean);
    let mut random = RandomPolicy {
        num_actions: 4,
        rng: StdRng::seed_from_u64(seed),
    };
    let chance = evaluate(&make_env, &mut random, scale.eval_episodes, seed).mean();
    Ok((success, chance))
}

fn main() -> perceptual_goals::Result<()> {
    let started = std::time::Instant::now();
    let device = Device::flex();
    let scale = Scale::FULL;
    let data = make_data(scale.scenes, scale.symbols, 0)?;
    let args: Vec<String> = std::env::args().collect();
    if let [_, flag, dir] = args.as_slice()
        && flag == "--write"
    {
        write_folders(&data, Path::new(dir)).map_err(|e| perceptual_goals::Error::io(dir, e))?;
        println!("wrote {dir}/goals, {dir}/states and {dir}/satisfies.csv");
        return Ok(());
    }
    println!(
        "{} scenes ({SCENE}x{SCENE}) and {} symbols ({SYMBOL}x{SYMBOL}) of {} goals",
        data.states().len(),
        data.goal_picture_count(),
        GOALS.len()
    );
    let (cdpr, score, test) = train_and_score(&data, &scale, 0, &device)?;
    println!(
        "held out: {} symbols, {} scenes. goal_accuracy {:.3} (chance {:.3}), ranking_accuracy \
         {:.3} (chance 0.5); {:.0} s",
        score.goal_pictures,
        score.states,
        score.goal_accuracy,
        score.chance,
        score.ranking_accuracy,
        started.elapsed().as_secs_f64()
    );
    for goal in [1, 2] {
        // The data lists goals by name, not in quadrant order.
        let index = test.goal_ids().iter().position(|id| id == GOALS[goal]);
        let symbol = &test.goal_pictures(index.expect("every goal is held out"))[0];
        let (success, chance) = dqn_success(&cdpr, goal, symbol, &scale, 0, &device)?;
        println!(
            "DQN with the CDPR reward of a held-out {} symbol, {} steps: greedy success {success:.2} \
             (random moves {chance:.2}); {:.0} s",
            GOALS[goal],
            scale.dqn_steps,
            started.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
