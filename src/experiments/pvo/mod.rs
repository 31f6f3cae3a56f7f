//! Chapter 6's value experiments (`pgs reproduce pvo`): values learned from A* demonstrations
//! on mazes of sizes 4-20 and scored on unseen 25x25 mazes (Fig. 20, `value_spearman`), and
//! values learned from 10 pouring videos and scored on unseen ones (Fig. 21); then DQN with the
//! maze values on unseen mazes (as Fig. 23, in [`rl`]).

pub mod heat_map;
pub mod maze_rl;
pub mod maze_setting;
pub mod pouring;
pub mod rl;

use self::rl::{PvoRlExperiment, RlRuns, RlValues, Robustness};
use super::estimates;
use super::full_run::train_in_slices;
use super::plan::PlannedUnit;
use super::split::EvalSplit;
use super::units::{UnitStore, seeded_name};
use super::{Report, RunContext, parallel_map, resumable_plan};
use crate::data::Demonstrations;
use crate::figures::plot::{Curve, learning_curves};
use crate::io::atomic::write_png;
use crate::pvo::{
    PvoConfig, load_value_network, mean_spearman, save_value_network, train_value_network_until,
    videos_values,
};
use crate::stats::named_seed_figures;
use crate::stats::rank_correlation::mean_rho;
use crate::stats::statistics::{mean, mean_interval};
use crate::{Error, Result};
use heat_map::heat_map;
use maze_rl::{MazeRlConfig, maze_dqn};
use maze_setting::{CANVAS_CELLS, goal_reached_share, maze_demonstrations, unseen_value_maps};
use perceptual_goals_envs::maze::{ExpertOptions, MazeFamily};
use perceptual_goals_envs::pouring::PouringConfig;
use perceptual_goals_models::{ValueNetwork, ValuePlannerConfig};
use pouring::pouring_demonstrations;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// One maze value network's figures (`summary.json`'s `pvo.mazes.<setting>`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MazeValueFigures {
    /// The mean Spearman correlation of the values with the true distances over unseen mazes.
    pub value_spearman: f64,
    /// Each unseen maze's (`None` where undefined).
    pub per_maze: Vec<Option<f64>>,
    pub demo_transitions: usize,
    /// The share of demonstrations that end on their goal.
    pub demo_success: f64,
}

/// A video value network's figures (`summary.json`'s `pvo.pouring`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct VideoValueFigures {
    /// The mean Spearman correlation of the values with time over the unseen videos.
    pub value_spearman: f64,
    /// Each unseen video's (`None` where undefined).
    pub per_video: Vec<Option<f64>>,
}

/// The four maze value networks.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MazeSettings<T> {
    pub empty: T,
    pub obstacles: T,
    pub suboptimal: T,
    pub obstacles_convolutional: T,
}

named_seed_figures!(
    /// Each value network's Spearman correlation of its values with progress.
    ValueSpearmanSeeds { value_spearman }
);

/// The chapter's figures: `summary.json`'s `pvo` object.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PvoSummary {
    /// The split every figure comes from: its unseen mazes, videos and seeds.
    pub split: EvalSplit,
    /// The headline correlations: `empty`, `obstacles` (the planner) and `pouring`, each the
    /// mean over [`PvoExperiment::value_seeds`] networks.
    pub value_spearman: BTreeMap<String, f64>,
    /// The same per setting, each network's (`value_spearman_per_seed`) and their mean with its
    /// 95% interval (`value_spearman_ci`).
    pub value_spearman_seeds: BTreeMap<String, ValueSpearmanSeeds>,
    /// A.3's network on obstacle mazes, beside the planner: `obstacles`.
    pub value_spearman_convolutional: BTreeMap<String, f64>,
    pub rl: BTreeMap<String, rl::MethodFigures>,
    pub rl_suboptimal: Option<Robustness>,
    pub mazes: MazeSettings<MazeValueFigures>,
    pub pouring: VideoValueFigures,
    pub config: PvoExperiment,
}

/// What one reproduction trains and scores.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PvoExperiment {
    /// A* demonstrations per maze family (the dissertation: 1000).
    pub maze_episodes: usize,
    /// Unseen 25x25 mazes `value_spearman` averages over.
    pub unseen_mazes: usize,
    /// Appendix A.3's network on mazes: the empty-maze values, the sub-optimal expert's, and
    /// obstacle-maze values beside the planner's.
    pub maze: PvoConfig,
    /// The obstacle-maze values: a value-iteration planner (`ValuePlanner`).
    pub obstacle_planner: PvoConfig,
    /// Pouring videos trained on (the dissertation: 10), and unseen ones scored.
    pub pouring_videos: usize,
    pub unseen_videos: usize,
    pub pouring_video: PouringConfig,
    pub pouring: PvoConfig,
    /// DQN on unseen mazes with the maze values (Fig. 23's comparison).
    pub rl: PvoRlExperiment,
    /// Value networks trained, with seeds `seed, seed + 1, ...`, for each headline correlation
    /// (empty mazes, the obstacle planner, pouring): their claims rest on the spread of these.
    /// The DQN runs use the first seed's networks.
    #[serde(default = "one_network")]
    pub value_seeds: usize,
    /// Trainings run at once: the value networks, then the DQN runs.
    pub workers: usize,
    /// Seed of the first value networks, and the first seed of the RL runs (run `i`: `seed + i`).
    pub seed: u64,
    /// The split the figures are reported on: its unseen 25x25 mazes (the value maps' and the
    /// RL runs'), its unseen pouring videos ([`EvalSplit::video_seeds`]) and its seeds
    /// ([`EvalSplit::seed`]). The training mazes and videos are the same on both.
    #[serde(default)]
    pub split: EvalSplit,
}

fn one_network() -> usize {
    1
}

impl PvoExperiment {
    /// The dissertation's scale: 1000 demonstrations, appendix A.3's network and 100,000 steps;
    /// the obstacle planner for 10,000 steps (it has settled by 2,000); RL with 5 seeds of
    /// 20,000 env steps.
    ///
    /// On mazes both networks see the shift and symmetry augmentations (without the shift
    /// A.3's network memorises the demonstrated paths; in the quick run the symmetries raised
    /// its obstacle-maze values from 0.611 to 0.663). A.3's network takes Adam 1e-3 there (the
    /// appendix's 2e-5 is far below the 1e-3 the narrowed network needed to leave its
    /// plateau; not yet run at full width), the planner's few parameters 1e-2.
    ///
    /// One network per setting: A.3's full-width network takes hours on a CPU, so the value
    /// claims rest on the quick run's seeds.
    pub fn full() -> Self {
        let maze_augmentations = PvoConfig {
            shift_augmentation: true,
            symmetry_augmentation: true,
            ..PvoConfig::default()
        };
        Self {
            maze_episodes: 1000,
            unseen_mazes: 20,
            maze: PvoConfig {
                learning_rate: 1e-3,
                ..maze_augmentations.clone()
            },
            obstacle_planner: PvoConfig {
                steps: 10_000,
                learning_rate: 1e-2,
                planner: Some(ValuePlannerConfig::new()),
                ..maze_augmentations
            },
            pouring_videos: 10,
            unseen_videos: 5,
            pouring_video: PouringConfig::default(),
            pouring: PvoConfig {
                validation_share: 0.0,
                ..PvoConfig::default()
            },
            rl: PvoRlExperiment {
                maze: MazeRlConfig {
                    family: MazeFamily::Empty,
                    size: CANVAS_CELLS,
                    max_steps: 100,
                    dqn: maze_dqn(20_000),
                },
                seeds: 5,
                lockstep: false,
            },
            value_seeds: 1,
            workers: 2,
            seed: 0,
            split: EvalSplit::default(),
        }
    }

    /// The seed of the first value networks and of the first RL run, on the reported split.
    pub fn first_seed(&self) -> u64 {
        self.split.seed(self.seed)
    }

    /// Five value networks per headline setting; the obstacle planner for 2,000 steps; A.3's network narrowed (filters 16-32-32-32-32)
    /// with fewer steps, for two CPU cores; on the 25x25 maze pictures also smaller kernels
    /// (5-3-3-2-1), four times faster a step, and Adam 1e-3 (at 3e-4 the maze values had not
    /// left their plateau by 8,000 steps); RL with 5 seeds of 6,000 env steps.
    pub fn quick() -> Self {
        let full = Self::full();
        let narrow = PvoConfig {
            filters: [16, 32, 32, 32, 32],
            ..PvoConfig::default()
        };
        Self {
            maze: PvoConfig {
                steps: 15_000,
                kernels: [5, 3, 3, 2, 1],
                filters: narrow.filters,
                ..full.maze.clone()
            },
            obstacle_planner: PvoConfig {
                steps: 2_000,
                ..full.obstacle_planner.clone()
            },
            pouring: PvoConfig {
                steps: 500,
                learning_rate: 1e-3,
                validation_share: 0.0,
                ..narrow
            },
            rl: PvoRlExperiment {
                maze: MazeRlConfig {
                    dqn: maze_dqn(6_000),
                    ..full.rl.maze.clone()
                },
                seeds: 5,
                lockstep: false,
            },
            value_seeds: 5,
            ..full
        }
    }
}

fn family_name(family: MazeFamily) -> &'static str {
    match family {
        MazeFamily::Empty => "empty",
        MazeFamily::Obstacles => "obstacles",
    }
}

/// Which network learns a maze family's values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MazeNetwork {
    /// The value-iteration planner of [`PvoExperiment::obstacle_planner`].
    Planner,
    /// Appendix A.3's network, [`PvoExperiment::maze`].
    Convolutional,
}

/// Which demonstrations a maze value network learns from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MazeExpert {
    /// A*: every episode a shortest path to the goal.
    Optimal,
    /// A* with random actions and cut episodes, reaching the goal about two times in three.
    Suboptimal,
}

/// The folder under `out/pvo` of a maze training: the family, `_suboptimal` for the
/// sub-optimal expert, `_planner` for the planner.
fn maze_dir_name(family: MazeFamily, expert: MazeExpert, network: MazeNetwork) -> String {
    let mut name = family_name(family).to_string();
    if expert == MazeExpert::Suboptimal {
        name += "_suboptimal";
    }
    if let MazeNetwork::Planner = network {
        name += "_planner";
    }
    name
}

/// Trains `network` with `seed` on one maze family's demonstrations, saves it and four heat
/// maps under `out/pvo/<family>` (`_suboptimal` added for the sub-optimal expert, `_planner`
/// for the planner, `_seed<N>` for a seed other than the experiment's), and returns the
/// family's figures with the network.
pub fn maze_values(
    experiment: &PvoExperiment,
    family: MazeFamily,
    expert: MazeExpert,
    network: MazeNetwork,
    seed: u64,
    ctx: &mut RunContext,
) -> Result<(MazeValueFigures, ValueNetwork)> {
    let (resume, slices) = (ctx.resume, ctx.slices.clone());
    let (out, device, report) = ctx.parts();
    let name = seeded_name(
        &maze_dir_name(family, expert, network),
        seed,
        experiment.first_seed(),
    );
    let options = match expert {
        MazeExpert::Optimal => ExpertOptions::OPTIMAL,
        MazeExpert::Suboptimal => ExpertOptions::TWO_THIRDS_SUCCESS,
    };
    let config = match network {
        MazeNetwork::Planner => &experiment.obstacle_planner,
        MazeNetwork::Convolutional => &experiment.maze,
    };
    let dir = out.join("pvo").join(&name);
    let demos = maze_demonstrations(family, experiment.maze_episodes, options)?;
    let value = train_in_slices(
        slices.as_ref(),
        &resumable_plan(&dir.join(LEARNER), resume),
        |plan, stop| train_value_network_until(&demos, config, plan, stop, seed, device),
    )?;
    save_value_network(&value, &dir)?;
    let maps = unseen_value_maps(
        &value,
        family,
        CANVAS_CELLS,
        experiment.split.levels(),
        experiment.unseen_mazes,
        device,
    )?;
    for (level, map) in maps.iter().take(4).enumerate() {
        let file = format!("pvo/{name}/heat_map_{level}.png");
        write_png(&out.join(&file), &heat_map(map))?;
        report.figure(
            &format!(
                "{name} maze, unseen 25x25 level {level}: value_spearman {:.3} (Fig. 20)",
                map.spearman.unwrap_or(0.0)
            ),
            &file,
        );
    }
    let figures = MazeValueFigures {
        value_spearman: mean_spearman(&maps),
        per_maze: maps.iter().map(|m| m.spearman).collect(),
        demo_transitions: demos.transitions(),
        demo_success: goal_reached_share(&demos),
    };
    Ok((figures, value))
}

/// Trains with `seed` on the pouring videos, scores the unseen ones, and plots their values
/// (Fig. 21), under `out/pvo/pouring` (`_seed<N>` added for a seed other than the experiment's).
pub fn pouring_values(
    experiment: &PvoExperiment,
    seed: u64,
    ctx: &mut RunContext,
) -> Result<VideoValueFigures> {
    let demos = pouring_demonstrations(
        &experiment.pouring_video,
        0..experiment.pouring_videos as u64,
    )?;
    let unseen = pouring_demonstrations(
        &experiment.pouring_video,
        experiment.split.video_seeds(experiment.unseen_videos),
    )?;
    video_experiment(
        &seeded_name("pouring", seed, experiment.first_seed()),
        &demos,
        &unseen,
        &experiment.pouring,
        seed,
        ctx,
    )
}

/// Trains on the videos of `demos`, saves the network under `out/pvo/<name>`, plots the values
/// along each video of `unseen`, and returns the mean `value_spearman` against time.
pub fn video_experiment(
    name: &str,
    demos: &Demonstrations,
    unseen: &Demonstrations,
    config: &PvoConfig,
    seed: u64,
    ctx: &mut RunContext,
) -> Result<VideoValueFigures> {
    let (resume, slices) = (ctx.resume, ctx.slices.clone());
    let (out, device, report) = ctx.parts();
    let dir = out.join("pvo").join(name);
    let value = train_in_slices(
        slices.as_ref(),
        &resumable_plan(&dir.join(LEARNER), resume),
        |plan, stop| train_value_network_until(demos, config, plan, stop, seed, device),
    )?;
    save_value_network(&value, &dir)?;
    let scored = videos_values(&value, unseen, device)?;
    let curves: Vec<Curve> = scored
        .iter()
        .enumerate()
        .map(|(i, video)| Curve {
            label: format!("unseen video {i}"),
            points: video
                .values
                .iter()
                .enumerate()
                .map(|(t, &v)| (t as f64, f64::from(v), 0.0))
                .collect(),
        })
        .collect();
    let file = format!("pvo/{name}/values.png");
    learning_curves(
        &out.join(&file),
        &format!("PVO values along unseen {name} videos"),
        "frame",
        "value",
        &curves,
        &[],
    )?;
    report.figure(
        &format!("Values per frame of unseen {name} videos (Fig. 21)"),
        &file,
    );
    let rhos: Vec<Option<f64>> = scored.iter().map(|video| video.spearman).collect();
    Ok(VideoValueFigures {
        value_spearman: mean_rho(rhos.iter().copied()),
        per_video: rhos,
    })
}

/// The report's table of every value network's `value_spearman` against its target: the
/// headline settings over their seeds, A.3's network on obstacle mazes from the first seed.
fn write_value_table(
    report: &mut Report,
    per_seed: &BTreeMap<&'static str, Vec<f64>>,
    obstacles_convolutional: &MazeValueFigures,
) {
    let over_seeds = |setting: &str| {
        mean_interval(&per_seed[setting]).map_or("none".into(), |interval| interval.shown(3))
    };
    report.paragraph(
        "Obstacle-maze values come from a value-iteration planner: a per-pixel network reads \
         which cells are free, where the goal and the agent are, and backups along the four \
         moves spread the goal's value through the free cells. A.3's convolutional network, \
         trained on the same demonstrations, is scored beside it: its values follow the \
         Manhattan distance and miss the detours obstacles force. Empty mazes and the \
         sub-optimal expert's values use A.3's network. Each headline setting is trained with \
         every value seed: its mean over them, with the 95% interval.",
    );
    report.table(
        &["setting", "value_spearman", "target"],
        &[
            vec![
                "empty mazes, unseen 25x25".into(),
                over_seeds("empty"),
                ">= 0.9".into(),
            ],
            vec![
                "obstacle mazes, unseen 25x25, planner".into(),
                over_seeds("obstacles"),
                ">= 0.8".into(),
            ],
            vec![
                "obstacle mazes, unseen 25x25, A.3's network (comparison, first seed)".into(),
                format!("{:.3}", obstacles_convolutional.value_spearman),
                String::new(),
            ],
            vec![
                "unseen pouring videos".into(),
                over_seeds("pouring"),
                ">= 0.9".into(),
            ],
        ],
    );
}

/// A finished training's figures and report section: what a resumed run keeps of it (its
/// network stays where the training saved it).
#[derive(Serialize, Deserialize)]
struct SectionOf<F> {
    figures: F,
    report: String,
}

/// One value network the experiment trains.
#[derive(Debug, Clone, Copy, PartialEq)]
enum ValueTraining {
    Maze(MazeFamily, MazeExpert, MazeNetwork),
    Pouring,
}

impl ValueTraining {
    /// The headline correlation (`pvo.value_spearman.<setting>`) this training counts towards,
    /// if any: the ones [`value_trainings`] repeats over seeds.
    fn headline(&self) -> Option<&'static str> {
        use MazeNetwork::{Convolutional, Planner};
        match self {
            Self::Maze(MazeFamily::Empty, MazeExpert::Optimal, Convolutional) => Some("empty"),
            Self::Maze(MazeFamily::Obstacles, MazeExpert::Optimal, Planner) => Some("obstacles"),
            Self::Maze(..) => None,
            Self::Pouring => Some("pouring"),
        }
    }
}

/// A value training's figures; a maze network also loaded, for the DQN runs.
enum Trained {
    Maze(MazeValueFigures, Box<ValueNetwork>),
    Pouring(VideoValueFigures),
}

/// Every value training of a run with its seed, the first seed's first: with it the four maze
/// networks and pouring, with each further seed the headline ones (empty mazes, the obstacle
/// planner, pouring).
fn value_trainings(experiment: &PvoExperiment) -> Vec<(ValueTraining, u64)> {
    use MazeNetwork::{Convolutional, Planner};
    use ValueTraining::{Maze, Pouring};
    let empty = Maze(MazeFamily::Empty, MazeExpert::Optimal, Convolutional);
    let planner = Maze(MazeFamily::Obstacles, MazeExpert::Optimal, Planner);
    let first = experiment.first_seed();
    let mut trainings = vec![
        (empty, first),
        (planner, first),
        (
            Maze(MazeFamily::Obstacles, MazeExpert::Optimal, Convolutional),
            first,
        ),
        (
            Maze(
                experiment.rl.maze.family,
                MazeExpert::Suboptimal,
                Convolutional,
            ),
            first,
        ),
        (Pouring, first),
    ];
    for seed in first + 1..first + experiment.value_seeds as u64 {
        trainings.extend([(empty, seed), (planner, seed), (Pouring, seed)]);
    }
    trainings
}

/// The Learner's folder in a value training's directory.
const LEARNER: &str = "learner";

/// The unit of value training `training` with `seed`.
fn value_unit(experiment: &PvoExperiment, training: ValueTraining, seed: u64) -> String {
    let name = match training {
        ValueTraining::Maze(family, expert, network) => {
            format!("{family:?}_{expert:?}_{network:?}").to_lowercase()
        }
        ValueTraining::Pouring => "pouring".to_string(),
    };
    seeded_name(&name, seed, experiment.first_seed())
}

/// A value training's unit: its estimate, and as a network trained in checkpointed Learner
/// epochs, its slices (the planner stays whole: it may train again from another draw, in
/// folders of its own).
fn planned_value_training(
    experiment: &PvoExperiment,
    training: ValueTraining,
    seed: u64,
) -> PlannedUnit {
    let (config, folder, side) = match training {
        ValueTraining::Maze(family, expert, network) => {
            let config = match network {
                MazeNetwork::Planner => &experiment.obstacle_planner,
                MazeNetwork::Convolutional => &experiment.maze,
            };
            (config, maze_dir_name(family, expert, network), CANVAS_CELLS)
        }
        ValueTraining::Pouring => (
            &experiment.pouring,
            "pouring".to_string(),
            experiment
                .pouring_video
                .width
                .max(experiment.pouring_video.height),
        ),
    };
    let id = value_unit(experiment, training, seed);
    if config.planner.is_some() {
        let seconds = estimates::pvo_planner(config.steps);
        return PlannedUnit::new(id, "PVO value planner", Vec::new(), seconds)
            .whole("a planner that trains again from another draw does so in folders of its own");
    }
    let seconds = estimates::pvo_value(config.steps, config.batch_size, side);
    let learner = format!(
        "pvo/{}/{LEARNER}",
        seeded_name(&folder, seed, experiment.first_seed())
    );
    PlannedUnit::new(id, "PVO value network (A.3)", Vec::new(), seconds)
        .in_epochs(learner, config.steps.div_ceil(config.steps_per_epoch))
}

/// The units of a run, in the order it runs them: the value trainings (two at a time), then
/// the DQN runs on unseen mazes.
pub fn planned_units(experiment: &PvoExperiment) -> Vec<PlannedUnit> {
    use MazeNetwork::{Convolutional, Planner};
    let mut units: Vec<PlannedUnit> = value_trainings(experiment)
        .into_iter()
        .map(|(training, seed)| planned_value_training(experiment, training, seed))
        .collect();
    let first = experiment.first_seed();
    let family = experiment.rl.maze.family;
    let optimal = match family {
        MazeFamily::Empty => ValueTraining::Maze(family, MazeExpert::Optimal, Convolutional),
        MazeFamily::Obstacles => ValueTraining::Maze(family, MazeExpert::Optimal, Planner),
    };
    let suboptimal = ValueTraining::Maze(family, MazeExpert::Suboptimal, Convolutional);
    let needs = |method: &str| match method {
        "sparse" => Vec::new(),
        "shaping_suboptimal" => vec![value_unit(experiment, suboptimal, first)],
        _ => vec![value_unit(experiment, optimal, first)],
    };
    units.extend(rl::planned_units(&experiment.rl, first, &needs));
    units
}

/// Runs `training` with `seed` as a unit of `units`, or takes it as a run before finished it;
/// returns its figures and report section.
fn run_value_training(
    experiment: &PvoExperiment,
    (training, seed): (ValueTraining, u64),
    units: &UnitStore,
    out: &std::path::Path,
    device: &burn::prelude::Device,
) -> Result<(Trained, Report)> {
    let id = value_unit(experiment, training, seed);
    let mut worker = RunContext::new(out, device);
    worker.resume = units.reuses();
    worker.slices = units.slices(&id);
    match training {
        ValueTraining::Maze(family, expert, network) => {
            let done = units.once(&id, || {
                let (figures, _) =
                    maze_values(experiment, family, expert, network, seed, &mut worker)?;
                Ok(SectionOf {
                    figures,
                    report: worker.report.text().to_string(),
                })
            })?;
            // The network as the training saved it, whether it trained now or before.
            let name = seeded_name(
                &maze_dir_name(family, expert, network),
                seed,
                experiment.first_seed(),
            );
            let value = load_value_network(&out.join("pvo").join(name), device)?;
            let section = Report::from_text(done.report);
            Ok((Trained::Maze(done.figures, Box::new(value)), section))
        }
        ValueTraining::Pouring => {
            let done = units.once(&id, || {
                let figures = pouring_values(experiment, seed, &mut worker)?;
                Ok(SectionOf {
                    figures,
                    report: worker.report.text().to_string(),
                })
            })?;
            let section = Report::from_text(done.report);
            Ok((Trained::Pouring(done.figures), section))
        }
    }
}

/// Runs the value experiments and returns the `pvo` summary.
pub fn run(experiment: &PvoExperiment, ctx: &mut RunContext) -> Result<PvoSummary> {
    if experiment.value_seeds == 0 {
        return Err(Error::Config("PVO needs value_seeds >= 1".into()));
    }
    let units = UnitStore::open(ctx.out.join("pvo").join("units"), ctx, experiment)?;
    let (out, device, report) = ctx.parts();
    report.heading(2, "PVO: values from observation (chapter 6)");
    let trainings = value_trainings(experiment);
    let results = parallel_map(&trainings, experiment.workers, |&job| {
        run_value_training(experiment, job, &units, out, device)
    })?;
    let mut first = BTreeMap::new();
    let mut per_seed: BTreeMap<&'static str, Vec<f64>> = BTreeMap::new();
    let mut pouring = None;
    for (&(training, seed), (trained, section)) in trainings.iter().zip(results) {
        let is_first = seed == experiment.first_seed();
        // The report shows the first seed's heat maps and curves; the others only count.
        if is_first {
            report.append(section);
        }
        let rho = match &trained {
            Trained::Pouring(figures) => {
                if is_first {
                    pouring = Some(figures.clone());
                }
                figures.value_spearman
            }
            Trained::Maze(figures, _) => figures.value_spearman,
        };
        if let Some(setting) = training.headline() {
            per_seed.entry(setting).or_default().push(rho);
        }
        if is_first && let Trained::Maze(figures, value) = trained {
            first.insert(training_key(training), (figures, value));
        }
    }
    let mut take = |family, expert, network| {
        let (figures, value) = first
            .remove(&training_key(ValueTraining::Maze(family, expert, network)))
            .expect("the first seed trains every maze network");
        (figures, *value)
    };
    use MazeNetwork::{Convolutional, Planner};
    let rl_family = experiment.rl.maze.family;
    let (empty, empty_value) = take(MazeFamily::Empty, MazeExpert::Optimal, Convolutional);
    let (obstacles, obstacles_value) = take(MazeFamily::Obstacles, MazeExpert::Optimal, Planner);
    let (obstacles_convolutional, _) =
        take(MazeFamily::Obstacles, MazeExpert::Optimal, Convolutional);
    let (suboptimal, suboptimal_value) = take(rl_family, MazeExpert::Suboptimal, Convolutional);
    let pouring = pouring.expect("the first seed trains on the pouring videos");
    let values = RlValues {
        optimal: match rl_family {
            MazeFamily::Empty => &empty_value,
            MazeFamily::Obstacles => &obstacles_value,
        },
        suboptimal: Some(&suboptimal_value),
    };
    let plan = RlRuns {
        split: experiment.split.levels(),
        first_seed: experiment.first_seed(),
        workers: experiment.workers,
    };
    let rl = rl::run(&experiment.rl, &values, plan, &units, ctx)?;
    write_value_table(&mut ctx.report, &per_seed, &obstacles_convolutional);
    Ok(PvoSummary {
        split: experiment.split,
        value_spearman: per_seed
            .iter()
            .map(|(&k, v)| (k.to_string(), mean(v)))
            .collect(),
        value_spearman_seeds: per_seed
            .into_iter()
            .map(|(k, v)| {
                let figures = ValueSpearmanSeeds { value_spearman: v };
                (k.to_string(), figures)
            })
            .collect(),
        value_spearman_convolutional: BTreeMap::from([(
            "obstacles".to_string(),
            obstacles_convolutional.value_spearman,
        )]),
        rl: rl.rl,
        rl_suboptimal: rl.rl_suboptimal,
        mazes: MazeSettings {
            empty,
            obstacles,
            suboptimal,
            obstacles_convolutional,
        },
        pouring,
        config: experiment.clone(),
    })
}

/// A maze training's name, as a map key.
fn training_key(training: ValueTraining) -> String {
    format!("{training:?}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dqn::DqnConfig;
    use crate::experiments::units::assert_a_resume_redoes_only_a_dropped_unit;

    /// The quick run's protocol at a size that trains in seconds on NdArray.
    fn tiny() -> PvoExperiment {
        let quick = PvoExperiment::quick();
        let tiny = |config: &PvoConfig| PvoConfig {
            steps: 3,
            filters: [2, 2, 2, 2, 2],
            batch_size: 4,
            ..config.clone()
        };
        PvoExperiment {
            maze_episodes: 4,
            unseen_mazes: 1,
            maze: tiny(&quick.maze),
            obstacle_planner: tiny(&quick.obstacle_planner),
            pouring_videos: 2,
            unseen_videos: 1,
            pouring: tiny(&quick.pouring),
            rl: PvoRlExperiment {
                maze: MazeRlConfig {
                    dqn: DqnConfig {
                        learning_starts: 20,
                        eval_every: 50,
                        ..maze_dqn(100)
                    },
                    ..quick.rl.maze.clone()
                },
                seeds: 1,
                lockstep: true,
            },
            value_seeds: 2,
            split: EvalSplit::Validation,
            ..quick
        }
    }

    #[test]
    fn the_test_split_trains_with_seeds_disjoint_from_the_validation_ones() {
        let on = |split| PvoExperiment {
            split,
            ..PvoExperiment::quick()
        };
        let (validation, test) = (on(EvalSplit::Validation), on(EvalSplit::Test));
        let seeds = |experiment: &PvoExperiment| -> std::collections::BTreeSet<u64> {
            value_trainings(experiment)
                .into_iter()
                .map(|(_, seed)| seed)
                .collect()
        };
        assert_eq!(seeds(&validation), (0..5).collect(), "the tuned seeds");
        assert!(seeds(&validation).is_disjoint(&seeds(&test)));
    }

    #[test]
    fn a_resumed_run_keeps_its_finished_trainings_and_gives_the_same_figures() {
        let experiment = tiny();
        // Drop one RL run's record: the resumed run computes only that one again.
        let recorded = assert_a_resume_redoes_only_a_dropped_unit(
            "pvo/units",
            "rl_value_level0_seed0",
            &planned_units(&experiment),
            |ctx| run(&experiment, ctx),
        );
        assert_eq!(
            recorded,
            4 + 1 + 3 + 4,
            "4 maze trainings and pouring, a second seed's empty-maze, planner and pouring \
             trainings, 4 RL runs"
        );
    }
}
