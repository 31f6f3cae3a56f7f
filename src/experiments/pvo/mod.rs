//! Chapter 6's value experiments (`pgs reproduce pvo`): values learned from A* demonstrations
//! on mazes of sizes 4-20 and scored on unseen 25x25 mazes (Fig. 20, `value_spearman`), and
//! values learned from 10 pouring videos and scored on unseen ones (Fig. 21); then DQN with the
//! maze values on unseen mazes (as Fig. 23, in [`rl`]).

pub mod heat_map;
pub mod maze_rl;
pub mod maze_setting;
pub mod pouring;
pub mod rl;

use self::rl::{PvoRlExperiment, RlValues, Robustness};
use super::units::UnitStore;
use super::{Report, RunContext, one_epoch_plan, parallel_map};
use crate::Result;
use crate::data::Demonstrations;
use crate::figures::plot::{Curve, learning_curves};
use crate::io::atomic::write_png;
use crate::pvo::{
    PvoConfig, load_value_network, mean_spearman, save_value_network, train_value_network,
    videos_values,
};
use crate::stats::rank_correlation::mean_rho;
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VideoValueFigures {
    /// The mean Spearman correlation of the values with time over the unseen videos.
    pub value_spearman: f64,
    /// Each unseen video's (`None` where undefined).
    pub per_video: Vec<Option<f64>>,
}

/// The four maze value networks.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MazeSettings<T> {
    pub empty: T,
    pub obstacles: T,
    pub suboptimal: T,
    pub obstacles_convolutional: T,
}

/// The chapter's figures: `summary.json`'s `pvo` object.
#[derive(Debug, Clone, Serialize)]
pub struct PvoSummary {
    /// The headline correlations: `empty`, `obstacles` (the planner) and `pouring`.
    pub value_spearman: BTreeMap<&'static str, f64>,
    /// A.3's network on obstacle mazes, beside the planner: `obstacles`.
    pub value_spearman_convolutional: BTreeMap<&'static str, f64>,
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
    /// Trainings run at once: the four maze value networks, then the DQN runs.
    pub workers: usize,
    /// Seed of the value networks, and the first seed of the RL runs (run `i`: `seed + i`).
    pub seed: u64,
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
            },
            workers: 2,
            seed: 0,
        }
    }

    /// The obstacle planner for 2,000 steps; A.3's network narrowed (filters 16-32-32-32-32)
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
            },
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

/// Trains `network` on one maze family's demonstrations, saves it and four heat maps under
/// `out/pvo/<family>` (`_suboptimal` added for the sub-optimal expert, `_planner` for the
/// planner), and returns the family's figures with the network.
pub fn maze_values(
    experiment: &PvoExperiment,
    family: MazeFamily,
    expert: MazeExpert,
    network: MazeNetwork,
    ctx: &mut RunContext,
) -> Result<(MazeValueFigures, ValueNetwork)> {
    let (out, device, report) = ctx.parts();
    let name = maze_dir_name(family, expert, network);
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
    let value = train_value_network(
        &demos,
        config,
        &one_epoch_plan(&dir.join("learner")),
        experiment.seed,
        device,
    )?;
    save_value_network(&value, &dir)?;
    let maps = unseen_value_maps(
        &value,
        family,
        CANVAS_CELLS,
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

/// Trains on the pouring videos, scores the unseen ones, and plots their values (Fig. 21),
/// under `out/pvo/pouring`.
pub fn pouring_values(
    experiment: &PvoExperiment,
    ctx: &mut RunContext,
) -> Result<VideoValueFigures> {
    let demos = pouring_demonstrations(
        &experiment.pouring_video,
        0..experiment.pouring_videos as u64,
    )?;
    // Unseen videos come from seeds far past the training ones.
    let unseen = pouring_demonstrations(
        &experiment.pouring_video,
        1000..1000 + experiment.unseen_videos as u64,
    )?;
    video_experiment(
        "pouring",
        &demos,
        &unseen,
        &experiment.pouring,
        experiment.seed,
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
    let (out, device, report) = ctx.parts();
    let dir = out.join("pvo").join(name);
    let value = train_value_network(
        demos,
        config,
        &one_epoch_plan(&dir.join("learner")),
        seed,
        device,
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

/// The report's table of every value network's `value_spearman` against its target.
fn write_value_table(
    report: &mut Report,
    empty: &MazeValueFigures,
    obstacles: &MazeValueFigures,
    obstacles_convolutional: &MazeValueFigures,
    pouring: &VideoValueFigures,
) {
    let three = |r: f64| format!("{r:.3}");
    report.paragraph(
        "Obstacle-maze values come from a value-iteration planner: a per-pixel network reads \
         which cells are free, where the goal and the agent are, and backups along the four \
         moves spread the goal's value through the free cells. A.3's convolutional network, \
         trained on the same demonstrations, is scored beside it: its values follow the \
         Manhattan distance and miss the detours obstacles force. Empty mazes and the \
         sub-optimal expert's values use A.3's network.",
    );
    report.table(
        &["setting", "value_spearman", "target"],
        &[
            vec![
                "empty mazes, unseen 25x25".into(),
                three(empty.value_spearman),
                ">= 0.9".into(),
            ],
            vec![
                "obstacle mazes, unseen 25x25, planner".into(),
                three(obstacles.value_spearman),
                ">= 0.8".into(),
            ],
            vec![
                "obstacle mazes, unseen 25x25, A.3's network (comparison)".into(),
                three(obstacles_convolutional.value_spearman),
                String::new(),
            ],
            vec![
                "unseen pouring videos".into(),
                three(pouring.value_spearman),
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

/// Runs the value experiments and returns the `pvo` summary.
pub fn run(experiment: &PvoExperiment, ctx: &mut RunContext) -> Result<PvoSummary> {
    let units = UnitStore::open(ctx.out.join("pvo").join("units"), ctx.resume)?;
    let (out, device, report) = ctx.parts();
    report.heading(2, "PVO: values from observation (chapter 6)");
    let rl_family = experiment.rl.maze.family;
    use MazeNetwork::{Convolutional, Planner};
    let trainings = [
        (MazeFamily::Empty, MazeExpert::Optimal, Convolutional),
        (MazeFamily::Obstacles, MazeExpert::Optimal, Planner),
        (MazeFamily::Obstacles, MazeExpert::Optimal, Convolutional),
        (rl_family, MazeExpert::Suboptimal, Convolutional),
    ];
    let mut trained = parallel_map(
        &trainings,
        experiment.workers,
        |&(family, expert, network)| {
            let id = format!("{family:?}_{expert:?}_{network:?}").to_lowercase();
            let done = units.once(&id, || {
                let mut worker = RunContext::new(out, device);
                let (figures, _) = maze_values(experiment, family, expert, network, &mut worker)?;
                Ok(SectionOf {
                    figures,
                    report: worker.report.text().to_string(),
                })
            })?;
            // The network as the training saved it, whether it trained now or before.
            let dir = out.join("pvo").join(maze_dir_name(family, expert, network));
            let value = load_value_network(&dir, device)?;
            Ok((done.figures, value, Report::from_text(done.report)))
        },
    )?
    .into_iter();
    let mut next = || {
        let (summary, value, section) = trained.next().expect("one result per training");
        report.append(section);
        (summary, value)
    };
    let (empty, empty_value) = next();
    let (obstacles, obstacles_value) = next();
    let (obstacles_convolutional, _) = next();
    let (suboptimal, suboptimal_value) = next();
    let pouring = units.once("pouring", || {
        let mut worker = RunContext::new(out, device);
        let figures = pouring_values(experiment, &mut worker)?;
        Ok(SectionOf {
            figures,
            report: worker.report.text().to_string(),
        })
    })?;
    report.append(Report::from_text(pouring.report));
    let pouring = pouring.figures;
    let values = RlValues {
        optimal: match rl_family {
            MazeFamily::Empty => &empty_value,
            MazeFamily::Obstacles => &obstacles_value,
        },
        suboptimal: Some(&suboptimal_value),
    };
    let rl = rl::run(
        &experiment.rl,
        &values,
        experiment.seed,
        experiment.workers,
        &units,
        ctx,
    )?;
    write_value_table(
        &mut ctx.report,
        &empty,
        &obstacles,
        &obstacles_convolutional,
        &pouring,
    );
    Ok(PvoSummary {
        value_spearman: BTreeMap::from([
            ("empty", empty.value_spearman),
            ("obstacles", obstacles.value_spearman),
            ("pouring", pouring.value_spearman),
        ]),
        value_spearman_convolutional: BTreeMap::from([(
            "obstacles",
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
            },
            ..quick
        }
    }

    #[test]
    fn a_resumed_run_keeps_its_finished_trainings_and_gives_the_same_figures() {
        let experiment = tiny();
        // Drop one RL run's record: the resumed run computes only that one again.
        let recorded = assert_a_resume_redoes_only_a_dropped_unit(
            "pvo/units",
            "rl_value_level0_seed0",
            |ctx| run(&experiment, ctx),
        );
        assert_eq!(recorded, 4 + 1 + 4, "4 maze trainings, pouring, 4 RL runs");
    }
}
