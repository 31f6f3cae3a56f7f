//! Chapter 5's experiments (`pgs reproduce cdpr`): a CDPR per goal domain learned on training
//! mazes and goal samples, scored on unseen ones (`room_accuracy`, Fig. 16's heat maps), then
//! DQN on two unseen mazes with the learned rewards against the standard one (Fig. 17).

use super::estimates;
use super::plan::PlannedUnit;
use super::split::EvalSplit;
use super::units::{UnitStore, seeded_name};
use super::{
    RunContext, SuccessSeeds, final_mean, final_returns, mean_curve, one_epoch_plan, parallel_map,
    success_curve,
};
use crate::cdpr::{
    Cdpr, CdprConfig, GoalBank, GoalDomain, GoalMaze, GoalReward, GoalRewardSource, Ifo, Start,
    cdpr_towers, ifo_translator, level_mazes, random_walk_pictures, reward_map, room_accuracy,
    train_cdpr, train_ifo,
};
use crate::dqn::{
    DqnConfig, DqnMonitor, DqnOutcome, DqnTrainer, EnvReward, LockstepDqn, NetworkConfig,
    RewardSource, TargetUpdate, trains_in_lockstep,
};
use crate::figures::heat_map::heat_map;
use crate::figures::plot::{Curve, learning_curves};
use crate::io::atomic::write_png;
use crate::io::module_file::save_module;
use crate::rl::evaluation::CurvePoint;
use crate::rl::schedule::LinearSchedule;
use crate::stats::named_seed_figures;
use crate::stats::statistics::{mean, mean_interval};
use crate::{Error, Result};
use burn::prelude::*;
use image::Rgb;
use perceptual_goals_envs::Env;
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_envs::rooms::{RoomColour, RoomsConfig, RoomsMaze};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One reward's DQN figures (`summary.json`'s `cdpr.rl.<reward>`): the final greedy success
/// rate over seeds and goals, per goal, and per seed over the goals (`success_per_seed`,
/// `success_ci`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RlSuccess {
    pub success: f64,
    pub success_per_goal: Vec<f64>,
    #[serde(flatten)]
    pub seeds: SuccessSeeds,
}

/// The name of the environment's own reward in [`CdprSummary::rl`].
pub const STANDARD_REWARD: &str = "standard";

/// The chapter's figures: `summary.json`'s `cdpr` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CdprSummary {
    /// The split every figure comes from: its unseen mazes, goal samples and seeds.
    pub split: EvalSplit,
    /// Per goal domain, the learned reward's `room_accuracy` on unseen mazes and goals: the
    /// mean over [`CdprExperiment::reward_seeds`] trainings.
    pub room_accuracy: BTreeMap<String, f64>,
    /// The same for the IFO translator's reward.
    pub ifo_room_accuracy: BTreeMap<String, f64>,
    /// Per goal domain, each training's `room_accuracy` and their mean with its 95% interval:
    /// `cdpr_per_seed`, `cdpr_ci`, `ifo_per_seed`, `ifo_ci`.
    pub room_accuracy_seeds: BTreeMap<String, RoomAccuracySeeds>,
    /// Per reward (`standard`, each domain's, each domain's IFO).
    pub rl: BTreeMap<String, RlSuccess>,
}

named_seed_figures!(
    /// Each training's `room_accuracy` for one goal domain: the CDPR's and the IFO translator's.
    RoomAccuracySeeds { cdpr, ifo }
);

/// The two evaluation goals of Fig. 15: a goal colour on an unseen maze with all three rooms.
#[derive(Debug, Clone, Copy, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EvaluationGoal {
    /// A level index in the experiment's split.
    pub level: u64,
    pub colour: RoomColour,
}

/// The scale of a reproduction.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CdprExperiment {
    pub cdpr: CdprConfig,
    /// Unseen levels `room_accuracy` is measured on (those with two rooms or more count).
    pub accuracy_mazes: usize,
    /// Unseen goal samples per colour for `room_accuracy`.
    pub accuracy_samples: usize,
    /// The RL goals (section 5.5.2: the green room of one maze, the yellow room of another).
    pub goals: [EvaluationGoal; 2],
    pub dqn: DqnConfig,
    /// DQN runs per (goal, reward).
    pub seeds: usize,
    /// Trainings of each domain's CDPR and IFO translator, with seeds `seed, seed + 1, ...`:
    /// `room_accuracy` is their mean, and its claim rests on their spread. The DQN runs use the
    /// first seed's rewards.
    #[serde(default = "one_training")]
    pub reward_seeds: usize,
    /// Runs trained side by side.
    pub workers: usize,
    /// Seed of the towers and translators, and the first seed of the RL runs (run `i`:
    /// `seed + i`).
    pub seed: u64,
    /// The split the figures are reported on: the unseen mazes and goal samples of
    /// `room_accuracy`, the RL goals' mazes and goal pictures, and the seeds
    /// ([`EvalSplit::seed`]). The validation loss of the trainings is always measured on
    /// the validation split.
    #[serde(default)]
    pub split: EvalSplit,
    /// The seeds of a (goal, reward) train as one computation ([`LockstepDqn`]) instead of one
    /// by one. Off by default: on two CPU cores it costs more than one by one
    /// (docs/benchmarks.md, "Lockstep DQN").
    #[serde(default)]
    pub lockstep: bool,
}

fn one_training() -> usize {
    1
}

impl CdprExperiment {
    /// The dissertation's settings, five RL seeds of 100,000 steps. Mazes are drawn 3 pixels a
    /// cell (45x45 pictures: handshapes lose their fingers below about 32).
    /// SGD's step is 1e-3, not appendix A.2's 1e-4: on 30x30 handshape pictures, 1000 steps
    /// reached a `room_accuracy` of 0.66 at 1e-4 and 0.77 at 1e-3, and 3000 steps at 1e-3 reached
    /// 1.00 on 45x45 ones.
    pub fn full() -> Self {
        let rooms = RoomsConfig {
            cell_pixels: 3,
            ..RoomsConfig::default()
        };
        Self {
            cdpr: CdprConfig {
                learning_rate: 1e-3,
                steps: 3000,
                goal_samples: 300,
                rooms: rooms.clone(),
                ..CdprConfig::default()
            },
            accuracy_mazes: 50,
            accuracy_samples: 10,
            goals: [
                EvaluationGoal {
                    level: 0,
                    colour: RoomColour::Green,
                },
                EvaluationGoal {
                    level: 1,
                    colour: RoomColour::Yellow,
                },
            ],
            dqn: rooms_dqn(RL_STEPS),
            seeds: 5,
            reward_seeds: 5,
            workers: 2,
            seed: 0,
            split: EvalSplit::default(),
            lockstep: false,
        }
    }

    /// The seed of the first towers and translators and of the first RL run, on the reported
    /// split.
    pub fn first_seed(&self) -> u64 {
        self.split.seed(self.seed)
    }

    /// Fewer unseen mazes, half the CDPR steps (1500 reached a `room_accuracy` of 1.000 in both
    /// domains; handshapes scored 0.654 at 1000), 5 RL seeds per goal and reward (the fewest
    /// an interval over seeds can decide a claim on).
    pub fn quick() -> Self {
        let full = Self::full();
        Self {
            cdpr: CdprConfig {
                steps: 1500,
                ..full.cdpr.clone()
            },
            accuracy_mazes: 20,
            accuracy_samples: 5,
            seeds: 5,
            ..full
        }
    }
}

/// Environment steps of each DQN run, quick or not: with the standard reward, goal 1's room
/// was first reached at 42,000-64,000 steps.
const RL_STEPS: usize = 100_000;

/// DQN on a rooms maze drawn one pixel per cell (15x15; the learned rewards see it enlarged to
/// their pictures, see [`GoalRewardSource::for_states`]): Adam and batch 32 as in section 5.5,
/// with [`NetworkConfig::CentredMlp`], lr 1e-3, gamma 0.95 and a target copied every 25 gradient
/// steps. A run of 100,000 steps takes about a minute. With the standard reward (3 seeds of goal
/// 1, 2 of goal 2) every run ended in the goal's room; goal 1's, 27 steps from its start, was
/// first reached at 42,000-64,000 steps and goal 2's at 12,000-16,000 (`pgs cdpr rl`). The Nature
/// CNN with a 6x6 stride-3 first convolution on the 45x45 pictures took 4-6 minutes for 30,000
/// steps and had not solved goal 1 by then, and a plain MLP learned the same value on every cell
/// (`examples/diagnostics/rooms_dqn_probe.rs`). Gamma 0.9 learned the standard reward sooner,
/// but with a handshape CDPR it stopped short of goal 2's room, where gamma 0.95 reached it.
pub fn rooms_dqn(total_env_steps: usize) -> DqnConfig {
    DqnConfig {
        total_env_steps,
        network: NetworkConfig::CentredMlp { hidden: vec![128] },
        learning_rate: 1e-3,
        max_grad_norm: Some(10.0),
        batch_size: 32,
        buffer_capacity: 50_000,
        learning_starts: 1_000,
        gamma: 0.95,
        n_step: 1,
        train_freq: 4,
        gradient_steps: 1,
        target_update: TargetUpdate::Hard { every: 25 },
        double_dqn: true,
        huber_delta: 1.0,
        exploration: LinearSchedule {
            start: 1.0,
            end: 0.05,
            fraction: 0.3,
        },
        eval_every: 2_000,
        eval_episodes: 1,
        eval_exploration: 0.0,
        stop_at_return: None,
    }
}

/// A domain's trained CDPR and IFO, and what each scored on unseen mazes and goal samples.
pub struct DomainResult {
    pub domain: GoalDomain,
    pub cdpr: Cdpr,
    pub ifo: Ifo,
    pub room_accuracy: f64,
    pub ifo_room_accuracy: f64,
}

/// Trains the CDPR and the IFO translator of `domain` with `seed` (each a unit of `units`:
/// kept when a run before finished it), saves them under `out/cdpr/<domain>` (`_seed<N>` added
/// for a seed other than the experiment's), and measures each one's `room_accuracy`; for the
/// experiment's own seed also draws their heat maps of the evaluation goals (Fig. 16) into the
/// report.
pub fn domain_reward(
    experiment: &CdprExperiment,
    domain: GoalDomain,
    seed: u64,
    units: &UnitStore,
    ctx: &mut RunContext,
) -> Result<DomainResult> {
    let (out, device, report) = ctx.parts();
    let seeded = |name: String| seeded_name(&name, seed, experiment.first_seed());
    let dir = out.join("cdpr").join(seeded(domain.name().to_string()));
    let config = &experiment.cdpr;
    let towers = units.network_once(
        &seeded(format!("towers_{domain}")),
        || cdpr_towers(config, device),
        || {
            train_cdpr(
                domain,
                config,
                &one_epoch_plan(&dir.join("learner")),
                seed,
                device,
            )
        },
    )?;
    save_module(&towers, &dir.join("towers.bpk"))?;
    let translator = units.network_once(
        &seeded(format!("ifo_translator_{domain}")),
        || ifo_translator(config, device),
        || {
            train_ifo(
                domain,
                config,
                &one_epoch_plan(&dir.join("ifo_learner")),
                seed,
                device,
            )
        },
    )?;
    save_module(&translator, &dir.join("ifo_translator.bpk"))?;
    let (cdpr, ifo) = (Cdpr::new(&towers), Ifo::new(&translator));
    report.heading(3, &format!("{domain} goals"));
    let unseen = Unseen::of(experiment, domain)?;
    let heat_maps = seed == experiment.first_seed();
    let room_accuracy = score_reward("CDPR", &cdpr, &unseen, experiment, domain, heat_maps, ctx)?;
    let ifo_room_accuracy = score_reward("IFO", &ifo, &unseen, experiment, domain, heat_maps, ctx)?;
    Ok(DomainResult {
        domain,
        cdpr,
        ifo,
        room_accuracy,
        ifo_room_accuracy,
    })
}

/// `room_accuracy` of `domain`'s CDPR and IFO trained with a seed other than the experiment's
/// first: each training is a unit that records its accuracy and keeps no network, since only
/// the first seed's rewards serve the DQN runs (and a full run commits only their networks).
fn further_seed_accuracies(
    experiment: &CdprExperiment,
    domain: GoalDomain,
    seed: u64,
    units: &UnitStore,
    ctx: &mut RunContext,
) -> Result<(f64, f64)> {
    let (out, device, _) = ctx.parts();
    let seeded = |name: String| seeded_name(&name, seed, experiment.first_seed());
    let dir = out.join("cdpr").join(seeded(domain.name().to_string()));
    let config = &experiment.cdpr;
    let unseen = Unseen::of(experiment, domain)?;
    let cdpr = units.once(&seeded(format!("towers_{domain}")), || {
        let plan = one_epoch_plan(&dir.join("learner"));
        let towers = train_cdpr(domain, config, &plan, seed, device)?;
        score_reward(
            "CDPR",
            &Cdpr::new(&towers),
            &unseen,
            experiment,
            domain,
            false,
            ctx,
        )
    })?;
    let ifo = units.once(&seeded(format!("ifo_translator_{domain}")), || {
        let plan = one_epoch_plan(&dir.join("ifo_learner"));
        let translator = train_ifo(domain, config, &plan, seed, device)?;
        score_reward(
            "IFO",
            &Ifo::new(&translator),
            &unseen,
            experiment,
            domain,
            false,
            ctx,
        )
    })?;
    Ok((cdpr, ifo))
}

/// The unseen mazes and goal samples both rewards of a domain are scored on.
struct Unseen {
    goals: GoalBank,
    mazes: Vec<RoomsMaze>,
}

impl Unseen {
    /// Those of `domain` in the experiment's split.
    fn of(experiment: &CdprExperiment, domain: GoalDomain) -> Result<Self> {
        let (rooms, split) = (&experiment.cdpr.rooms, experiment.split.levels());
        Ok(Self {
            goals: GoalBank::new(
                domain,
                split,
                experiment.accuracy_samples,
                rooms.image_side(),
            ),
            mazes: level_mazes(rooms, split, experiment.accuracy_mazes)?,
        })
    }
}

/// `room_accuracy` of `reward`, and with `heat_maps` its heat maps of the evaluation goals,
/// into the report.
fn score_reward(
    name: &str,
    reward: &dyn GoalReward,
    unseen: &Unseen,
    experiment: &CdprExperiment,
    domain: GoalDomain,
    heat_maps: bool,
    ctx: &mut RunContext,
) -> Result<f64> {
    let (out, device, report) = ctx.parts();
    let config = &experiment.cdpr;
    let accuracy = room_accuracy(
        reward,
        &unseen.mazes,
        &unseen.goals,
        experiment.accuracy_samples,
        config.rooms.cell_pixels,
        device,
    )?;
    report.paragraph(&format!(
        "{name}: `room_accuracy` {accuracy:.3}, the share of (unseen maze with two or more \
         rooms, goal colour, unseen goal sample) whose room of highest mean reward is the goal's."
    ));
    if !heat_maps {
        return Ok(accuracy);
    }
    for (i, goal) in experiment.goals.iter().enumerate() {
        let picture = goal_heat_map(reward, domain, goal, experiment, device)?;
        let file = format!(
            "{}_heat_map_{domain}_goal{}.png",
            name.to_lowercase(),
            i + 1
        );
        write_png(&out.join(&file), &picture)?;
        report.figure(
            &format!(
                "{name} reward for goal {} (the {} room outlined), {domain} goal (Fig. 16)",
                i + 1,
                goal.colour
            ),
            &file,
        );
    }
    Ok(accuracy)
}

/// The maze of an evaluation goal in `split`, with all three rooms.
fn goal_maze(
    goal: &EvaluationGoal,
    rooms: &RoomsConfig,
    split: MazeSplit,
    start: Start,
) -> Result<GoalMaze> {
    let config = RoomsConfig {
        split,
        ..rooms.clone()
    };
    GoalMaze::new(config, goal.level, &RoomColour::ALL, goal.colour, start)
}

/// The unseen goal picture RL and the heat maps use: sample 0 of `split` in the goal's colour.
fn goal_picture(
    domain: GoalDomain,
    goal: &EvaluationGoal,
    rooms: &RoomsConfig,
    split: MazeSplit,
) -> image::RgbImage {
    domain.picture(goal.colour, split.level_seed(0), rooms.image_side())
}

/// Fig. 16: the reward of every agent position for the goal, the goal's room outlined in white.
fn goal_heat_map(
    reward: &dyn GoalReward,
    domain: GoalDomain,
    goal: &EvaluationGoal,
    experiment: &CdprExperiment,
    device: &Device,
) -> Result<image::RgbImage> {
    let (config, split) = (&experiment.cdpr, experiment.split.levels());
    let env = goal_maze(goal, &config.rooms, split, Start::Evaluation)?;
    let maze = env.maze();
    let encoded = reward.encode_goal(
        &goal_picture(domain, goal, &config.rooms, split),
        &env.context_picture(),
        device,
    )?;
    let map = reward_map(reward, maze, &encoded, config.rooms.cell_pixels, device);
    let room = *maze.room(goal.colour).expect("the maze has every room");
    let inside = move |row, col| room.contains(perceptual_goals_envs::maze::Cell::new(row, col));
    Ok(heat_map(
        map.size,
        &map.rewards,
        &inside,
        Rgb([255, 255, 255]),
    ))
}

/// One DQN run to make.
struct RlJob {
    goal: usize,
    reward: RewardChoice,
    seed: u64,
}

/// Which reward a DQN run learns from.
#[derive(Clone, Copy, PartialEq, Eq)]
enum RewardChoice {
    Standard,
    Learned(usize),
}

/// One DQN run on `goal`'s maze, drawn one pixel per cell: the standard reward, or a learned
/// `reward` for the goal's unseen picture from its domain, which sees the agent's states enlarged
/// to its pictures. Evaluation always counts the standard reward.
pub fn rl_run(
    experiment: &CdprExperiment,
    goal: &EvaluationGoal,
    reward: Option<(&dyn GoalReward, GoalDomain)>,
    seed: u64,
    device: &Device,
    monitor: &mut dyn DqnMonitor,
) -> Result<DqnOutcome> {
    let mazes = RlMazes::of(experiment, goal)?;
    let mut env = mazes.training()?;
    let mut source = reward_source(experiment, &mazes, reward, &mut env, seed, device)?;
    let make_eval_env = || mazes.evaluation();
    let mut trainer = DqnTrainer::new(experiment.dqn.clone(), env.spec(), seed, device)?;
    trainer.run(
        &mut env,
        &make_eval_env,
        source.as_mut(),
        experiment.dqn.bootstrap_target(),
        monitor,
    )
}

/// The DQN runs of [`rl_run`] for each of `seeds` in lockstep ([`LockstepDqn`]), each seed
/// with its own maze episodes and its own calibration of the learned reward: each outcome is
/// the one [`rl_run`] gives alone, but for float rounding.
pub fn rl_lockstep(
    experiment: &CdprExperiment,
    goal: &EvaluationGoal,
    reward: Option<(&dyn GoalReward, GoalDomain)>,
    seeds: &[u64],
    device: &Device,
) -> Result<Vec<DqnOutcome>> {
    let mazes = RlMazes::of(experiment, goal)?;
    let mut envs: Vec<Box<dyn Env>> = Vec::with_capacity(seeds.len());
    let mut sources = Vec::with_capacity(seeds.len());
    for &seed in seeds {
        let mut env = mazes.training()?;
        sources.push(reward_source(
            experiment, &mazes, reward, &mut env, seed, device,
        )?);
        envs.push(Box::new(env));
    }
    let spec = mazes.training()?.spec();
    LockstepDqn::new(experiment.dqn.clone(), spec, seeds, device)?.run(
        &mut envs,
        &|_| mazes.evaluation(),
        &mut sources,
        experiment.dqn.bootstrap_target(),
    )
}

/// Where a goal's DQN runs play: its maze drawn one pixel per cell, as they learn on it and
/// as they are evaluated on it, in the experiment's split.
struct RlMazes<'a> {
    goal: &'a EvaluationGoal,
    small: RoomsConfig,
    split: MazeSplit,
}

impl<'a> RlMazes<'a> {
    /// Builds the evaluation maze once, so that a bad configuration is an error here, not a
    /// panic in [`RlMazes::evaluation`].
    fn of(experiment: &CdprExperiment, goal: &'a EvaluationGoal) -> Result<Self> {
        let small = RoomsConfig {
            cell_pixels: 1,
            ..experiment.cdpr.rooms.clone()
        };
        let mazes = Self {
            goal,
            small,
            split: experiment.split.levels(),
        };
        goal_maze(goal, &mazes.small, mazes.split, Start::Evaluation)?;
        Ok(mazes)
    }

    /// The maze a run learns on: every episode from anywhere.
    fn training(&self) -> Result<GoalMaze> {
        goal_maze(self.goal, &self.small, self.split, Start::Anywhere)
    }

    fn evaluation(&self) -> Box<dyn Env> {
        Box::new(
            goal_maze(self.goal, &self.small, self.split, Start::Evaluation)
                .expect("built in RlMazes::of"),
        )
    }
}

/// What a run on `mazes` learns from: the environment's standard reward, or the learned
/// `reward` of the goal's picture, standardised on `seed`'s random walk in `env` and rectified.
fn reward_source<'r>(
    experiment: &CdprExperiment,
    mazes: &RlMazes,
    reward: Option<(&'r dyn GoalReward, GoalDomain)>,
    env: &mut GoalMaze,
    seed: u64,
    device: &Device,
) -> Result<Box<dyn RewardSource + 'r>> {
    let Some((learned, domain)) = reward else {
        return Ok(Box::new(EnvReward));
    };
    let rooms = &experiment.cdpr.rooms;
    let chance_states = random_walk_pictures(env, CALIBRATION_STEPS, seed, device)?;
    let context = goal_maze(mazes.goal, rooms, mazes.split, Start::Evaluation)?.context_picture();
    Ok(Box::new(
        GoalRewardSource::new(
            learned,
            &goal_picture(domain, mazes.goal, rooms, mazes.split),
            &context,
            device,
        )?
        .for_states(mazes.small.image_side(), mazes.small.image_side())?
        .standardised(chance_states)?
        .rectified(REWARD_THRESHOLD)?,
    ))
}

/// DQN gets a learned reward only where it is more than this many standard deviations above
/// the chance states' (see [`GoalRewardSource::rectified`]). Unrectified, the speech CDPR's
/// goal 1 scored its room about 1.5 above the maze's mean, a few cells by the start 0.3 to 0.6,
/// and the way between down to -2: at gamma 0.95 (and 0.97 or 0.99, 100,000 steps) DQN stayed
/// by the start. Rectified at 1 it reached the room, and at 0.5 too, less steadily.
const REWARD_THRESHOLD: f32 = 1.0;

/// Random moves whose pictures standardise a learned reward before RL (see
/// [`GoalRewardSource::standardised`]): 20 episodes' worth.
const CALIBRATION_STEPS: usize = 1_000;

/// Greedy success on a goal: the evaluation episode spent a step in the goal's room (the standard
/// reward's return is the number of such steps).
pub fn success(eval_return: f64) -> f64 {
    f64::from(u8::from(eval_return > 0.0))
}

/// DQN on both evaluation goals with the standard reward and each learned reward; success rate
/// curves (Fig. 17) and a table into the report, and `rl.<name>.success`, the final greedy
/// success rate over seeds and goals, with `rl.<name>.success_per_goal`, into the returned
/// summary.
pub fn rl_experiment(
    experiment: &CdprExperiment,
    rewards: &[(String, &(dyn GoalReward + Sync), GoalDomain)],
    units: &UnitStore,
    ctx: &mut RunContext,
) -> Result<BTreeMap<String, RlSuccess>> {
    let (out, device, report) = ctx.parts();
    let choices: Vec<RewardChoice> = std::iter::once(RewardChoice::Standard)
        .chain((0..rewards.len()).map(RewardChoice::Learned))
        .collect();
    let name = |choice: RewardChoice| match choice {
        RewardChoice::Standard => STANDARD_REWARD.to_string(),
        RewardChoice::Learned(i) => rewards[i].0.clone(),
    };
    let (jobs, runs) = rl_runs(experiment, rewards, &choices, &name, units, device)?;
    let mut summary = BTreeMap::new();
    let (mut curves, mut rows) = (Vec::new(), Vec::new());
    for &choice in &choices {
        // This reward's success curves, of the runs `keep` picks.
        let runs_where = |keep: &dyn Fn(&RlJob) -> bool| -> Vec<Vec<CurvePoint>> {
            jobs.iter()
                .zip(&runs)
                .filter(|(job, _)| job.reward == choice && keep(job))
                .map(|(_, run)| success_curve(run, success))
                .collect()
        };
        let final_success = |runs: &[Vec<CurvePoint>]| final_mean(runs).unwrap_or(0.0);
        let successes = runs_where(&|_| true);
        let per_goal: Vec<f64> = (0..experiment.goals.len())
            .map(|goal| final_success(&runs_where(&|job| job.goal == goal)))
            .collect();
        let overall = final_success(&successes);
        // Seed `i` of every goal together: its share of the goals whose room it ends in.
        let per_seed: Vec<f64> = (0..experiment.seeds as u64)
            .map(|i| {
                mean(&final_returns(&runs_where(&|job| {
                    job.seed == experiment.first_seed() + i
                })))
            })
            .collect();
        summary.insert(
            name(choice),
            RlSuccess {
                success: overall,
                success_per_goal: per_goal.clone(),
                seeds: SuccessSeeds { success: per_seed },
            },
        );
        rows.push(
            std::iter::once(name(choice))
                .chain(per_goal.iter().chain([&overall]).map(|s| format!("{s:.2}")))
                .collect(),
        );
        curves.push(Curve {
            label: name(choice),
            points: mean_curve(&successes),
        });
    }
    learning_curves(
        &out.join("cdpr_rl_success.png"),
        "DQN on two unseen mazes (Fig. 17)",
        "environment steps",
        "greedy success rate",
        &curves,
        &[],
    )?;
    report.heading(3, "DQN with the learned rewards");
    report.paragraph(&format!(
        "{} seeds per goal and reward, {} environment steps each; success: the greedy episode \
         from section 5.5.1's start reaches the goal's room. Final greedy success rates:",
        experiment.seeds, experiment.dqn.total_env_steps
    ));
    report.table(&["reward", "goal 1", "goal 2", "both goals"], &rows);
    report.figure(
        "Greedy success rate over both goals (Fig. 17)",
        "cdpr_rl_success.png",
    );
    Ok(summary)
}

/// Every (goal, reward, seed) DQN run, side by side: the jobs and their success curves.
fn rl_runs(
    experiment: &CdprExperiment,
    rewards: &[(String, &(dyn GoalReward + Sync), GoalDomain)],
    choices: &[RewardChoice],
    name: &(dyn Fn(RewardChoice) -> String + Sync),
    units: &UnitStore,
    device: &Device,
) -> Result<(Vec<RlJob>, Vec<Vec<CurvePoint>>)> {
    let jobs: Vec<RlJob> = (0..experiment.goals.len())
        .flat_map(|goal| {
            choices.iter().flat_map(move |&reward| {
                (0..experiment.seeds as u64).map(move |i| RlJob {
                    goal,
                    reward,
                    seed: experiment.first_seed() + i,
                })
            })
        })
        .collect();
    let learned = |choice: RewardChoice| match choice {
        RewardChoice::Standard => None,
        RewardChoice::Learned(i) => Some((rewards[i].1 as &dyn GoalReward, rewards[i].2)),
    };
    let id = |job: &RlJob| rl_unit(&name(job.reward), job.goal, job.seed);
    // A (goal, reward)'s seeds as one group where they train in lockstep, else one by one.
    let groups: Vec<&[RlJob]> =
        if experiment.lockstep && trains_in_lockstep(&experiment.dqn.network) {
            jobs.chunks(experiment.seeds.max(1)).collect()
        } else {
            jobs.chunks(1).collect()
        };
    let runs = parallel_map(&groups, experiment.workers, |group| match group {
        [job] => Ok(vec![units.once(&id(job), || {
            let goal = &experiment.goals[job.goal];
            let outcome = rl_run(
                experiment,
                goal,
                learned(job.reward),
                job.seed,
                device,
                &mut (),
            )?;
            Ok(outcome.curve())
        })?]),
        group => {
            let ids: Vec<String> = group.iter().map(id).collect();
            units.once_together(&ids, |missing| {
                let (goal, reward) = (group[0].goal, group[0].reward);
                let seeds: Vec<u64> = missing.iter().map(|&i| group[i].seed).collect();
                let outcomes = rl_lockstep(
                    experiment,
                    &experiment.goals[goal],
                    learned(reward),
                    &seeds,
                    device,
                )?;
                Ok(outcomes.iter().map(DqnOutcome::curve).collect())
            })
        }
    })?;
    let runs: Vec<Vec<CurvePoint>> = runs.into_iter().flatten().collect();
    Ok((jobs, runs))
}

/// Every (domain, seed) the rewards train with, the first seed's first.
fn reward_jobs(experiment: &CdprExperiment) -> Vec<(GoalDomain, u64)> {
    let first = experiment.first_seed();
    (first..first + experiment.reward_seeds as u64)
        .flat_map(|seed| GoalDomain::ALL.map(|domain| (domain, seed)))
        .collect()
}

/// The unit of a DQN run with the reward named `reward` on goal `goal` (counted from 0).
fn rl_unit(reward: &str, goal: usize, seed: u64) -> String {
    format!("rl_{reward}_goal{}_seed{seed}", goal + 1)
}

/// The units of a run, in the order it runs them: each (seed, domain)'s towers then IFO
/// translator, then the DQN runs goal by goal, reward by reward, with the first seed's rewards.
pub fn planned_units(experiment: &CdprExperiment) -> Vec<PlannedUnit> {
    let seconds = estimates::cdpr_training(experiment.cdpr.steps);
    let mut units = Vec::new();
    for (domain, seed) in reward_jobs(experiment) {
        let seeded = |name: String| seeded_name(&name, seed, experiment.first_seed());
        units.push(PlannedUnit::new(
            seeded(format!("towers_{domain}")),
            "CDPR towers",
            Vec::new(),
            seconds,
        ));
        units.push(PlannedUnit::new(
            seeded(format!("ifo_translator_{domain}")),
            "IFO translator",
            Vec::new(),
            seconds,
        ));
    }
    let mut rewards = vec![("standard".to_string(), Vec::new())];
    for domain in GoalDomain::ALL {
        rewards.push((domain.name().to_string(), vec![format!("towers_{domain}")]));
        rewards.push((
            format!("ifo_{domain}"),
            vec![format!("ifo_translator_{domain}")],
        ));
    }
    let seconds = estimates::rooms_dqn(experiment.dqn.total_env_steps);
    for goal in 0..experiment.goals.len() {
        for (reward, needs) in &rewards {
            for i in 0..experiment.seeds as u64 {
                let id = rl_unit(reward, goal, experiment.first_seed() + i);
                units.push(PlannedUnit::new(
                    id,
                    "DQN on a rooms maze",
                    needs.clone(),
                    seconds,
                ));
            }
        }
    }
    units
}

/// The whole chapter: both domains' rewards, then RL with them; `summary.json`'s `cdpr` object.
pub fn run(experiment: &CdprExperiment, ctx: &mut RunContext) -> Result<CdprSummary> {
    if experiment.reward_seeds == 0 {
        return Err(Error::Config("CDPR needs reward_seeds >= 1".into()));
    }
    // Each training and each DQN run is a unit: a resumed reproduction keeps those that finished.
    let units = UnitStore::open(ctx.out.join("cdpr").join("units"), ctx, experiment)?;
    let (out, device, report) = ctx.parts();
    report.heading(2, "CDPR: cross-domain perceptual rewards (chapter 5)");
    // The trainings share nothing, so they run side by side: one CDPR's steps keep only about
    // 1.2 of the two cores busy. The first seed's come first: the report shows them.
    let first = experiment.first_seed();
    let jobs = reward_jobs(experiment);
    let domains = parallel_map(&jobs, experiment.workers, |&(domain, seed)| {
        let mut worker = RunContext::new(out, device);
        if seed != first {
            let accuracies =
                further_seed_accuracies(experiment, domain, seed, &units, &mut worker)?;
            return Ok((accuracies, None));
        }
        let result = domain_reward(experiment, domain, seed, &units, &mut worker)?;
        let accuracies = (result.room_accuracy, result.ifo_room_accuracy);
        Ok((accuracies, Some((result, worker.report))))
    })?;
    let mut per_seed: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut trained = Vec::new();
    for ((domain, _), ((cdpr_accuracy, ifo_accuracy), first_seed)) in jobs.iter().zip(domains) {
        let (cdpr, ifo) = per_seed.entry(domain.name().to_string()).or_default();
        cdpr.push(cdpr_accuracy);
        ifo.push(ifo_accuracy);
        if let Some((result, section)) = first_seed {
            report.append(section);
            trained.push(result);
        }
    }
    report.paragraph(&format!(
        "`room_accuracy` over {} trainings of each reward (seeds {first} to {}):",
        experiment.reward_seeds,
        first + experiment.reward_seeds as u64 - 1
    ));
    let shown = |values: &[f64]| mean_interval(values).map_or("none".into(), |i| i.shown(3));
    let rows: Vec<Vec<String>> = per_seed
        .iter()
        .map(|(domain, (cdpr, ifo))| vec![domain.clone(), shown(cdpr), shown(ifo)])
        .collect();
    report.table(&["goal domain", "CDPR", "IFO"], &rows);
    let mut rewards: Vec<(String, &(dyn GoalReward + Sync), GoalDomain)> = Vec::new();
    for result in &trained {
        let name = result.domain.name();
        rewards.push((name.to_string(), &result.cdpr, result.domain));
        rewards.push((format!("ifo_{name}"), &result.ifo, result.domain));
    }
    let rl = rl_experiment(experiment, &rewards, &units, ctx)?;
    Ok(CdprSummary {
        split: experiment.split,
        room_accuracy: per_seed
            .iter()
            .map(|(domain, (cdpr, _))| (domain.clone(), mean(cdpr)))
            .collect(),
        ifo_room_accuracy: per_seed
            .iter()
            .map(|(domain, (_, ifo))| (domain.clone(), mean(ifo)))
            .collect(),
        room_accuracy_seeds: per_seed
            .into_iter()
            .map(|(domain, (cdpr, ifo))| {
                let figures = RoomAccuracySeeds { cdpr, ifo };
                (domain, figures)
            })
            .collect(),
        rl,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::units::assert_a_resume_redoes_only_a_dropped_unit;

    /// The quick run's protocol at a size that trains in seconds on NdArray.
    fn tiny() -> CdprExperiment {
        let quick = CdprExperiment::quick();
        CdprExperiment {
            cdpr: CdprConfig {
                steps: 3,
                batch_size: 4,
                training_mazes: 4,
                goal_samples: 3,
                validation_mazes: 2,
                validation_goal_samples: 2,
                validation_pairs: 8,
                ..quick.cdpr.clone()
            },
            accuracy_mazes: 2,
            accuracy_samples: 1,
            dqn: DqnConfig {
                learning_starts: 20,
                eval_every: 30,
                ..rooms_dqn(60)
            },
            seeds: 1,
            reward_seeds: 2,
            split: EvalSplit::Validation,
            ..quick
        }
    }

    #[test]
    fn the_test_split_plays_other_mazes_and_goals_with_other_seeds() {
        let on = |split| CdprExperiment {
            split,
            ..CdprExperiment::quick()
        };
        let (validation, test) = (on(EvalSplit::Validation), on(EvalSplit::Test));
        assert_eq!(validation.first_seed(), 0, "the tuned seeds");
        assert!(test.first_seed() >= validation.first_seed() + validation.seeds as u64);
        let goal = &validation.goals[0];
        let level_of = |experiment: &CdprExperiment| {
            let rooms = &experiment.cdpr.rooms;
            let maze = goal_maze(goal, rooms, experiment.split.levels(), Start::Evaluation);
            maze.unwrap().maze().clone()
        };
        assert_ne!(level_of(&validation), level_of(&test));
        let picture_of = |experiment: &CdprExperiment| {
            let rooms = &experiment.cdpr.rooms;
            goal_picture(
                GoalDomain::Handshape,
                goal,
                rooms,
                experiment.split.levels(),
            )
        };
        assert_ne!(picture_of(&validation), picture_of(&test));
    }

    #[test]
    fn a_resumed_run_keeps_its_finished_units_and_gives_the_same_figures() {
        let experiment = tiny();
        // A trained reward is recomputed alone; the DQN runs that used it are kept.
        let recorded = assert_a_resume_redoes_only_a_dropped_unit(
            "cdpr/units",
            "towers_speech",
            &planned_units(&experiment),
            |ctx| run(&experiment, ctx),
        );
        // Per domain the first seed's towers and IFO translator (a record and a network each)
        // and the second seed's (a record each, their accuracy); a DQN run per goal and reward
        // (standard, 2 CDPRs, 2 IFOs).
        assert_eq!(recorded, 2 * (2 * 2 + 2) + 2 * 5);
    }
}
