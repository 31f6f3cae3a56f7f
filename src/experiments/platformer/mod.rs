//! Sections 7.3.5 and A.4.2 on the CoinRun-like platformer: ILPO against BCO, the expert and
//! a random policy on one easy and one hard level (Fig. 28-29), ILPO's predicted next frames
//! per latent (Fig. 30), the environment's speed and the expert's success on unseen levels.

pub mod pvo_runs;

use super::estimates;
use super::plan::PlannedUnit;
use super::split::EvalSplit;
use super::units::UnitStore;
use super::{
    Report, RunContext, SuccessSeeds, final_returns, mean_curve, parallel_map, success_curve,
};
use crate::data::{Demonstrations, record_platformer_demonstrations};
use crate::figures::plot::{Curve, Reference, learning_curves};
use crate::imitation::bco::{BcoConfig, train_bco};
use crate::imitation::ilpo::{
    IlpoConfig, LatentDistance, latent_network, remap_actions, train_latent_policy,
};
use crate::pvo::PvoRlMethod;
use crate::rl::evaluation::{CurvePoint, evaluate};
use crate::rl::observations::stack;
use crate::rl::policy::RandomPolicy;
use crate::train::learner::{Dashboard, StepProgress, TrainingPlan};
use crate::{Error, Result};
use burn::prelude::*;
use image::{Rgb, RgbImage};
use perceptual_goals_envs::platformer::{
    COIN_REWARD, LevelSplit, PlatformerExpertOptions, record_demonstration,
};
use perceptual_goals_envs::{Difficulty, Env, Observation, Platformer, PlatformerConfig};
use perceptual_goals_models::{LatentPolicyNetwork, ObservationBatch};
use pvo_runs::{PlatformerPvoExperiment, PvoPreparation};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;
use std::time::Instant;

/// The scale of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformerExperiment {
    /// Side of the observation pictures in pixels (CoinRun's 64).
    pub image_side: usize,
    /// Steps after which an episode is cut (CoinRun's 1000).
    pub max_steps: usize,
    /// Side of the velocity patches in sixteenths of the picture (see
    /// [`PlatformerConfig::velocity_patch`]).
    pub velocity_patch: usize,
    /// The level each difficulty's imitation runs play on the validation split: its index
    /// among the training levels (chosen by looking at runs on them). The test split plays,
    /// for each difficulty, the first test level on which the planning expert (without random
    /// actions) collects the coin, a rule that looks at no imitation run.
    pub easy_level: u64,
    pub hard_level: u64,
    /// ILPO and BCO seeds per level.
    pub seeds: usize,
    /// Expert demonstration episodes per level (observations only reach ILPO and BCO).
    pub demo_episodes: usize,
    /// Share of random actions in the demonstrations: without it every episode on one level
    /// is the same.
    pub demo_random_share: f64,
    /// Unseen easy levels (of the experiment's split) the expert is scored on.
    pub expert_levels: usize,
    /// Random-action steps timed for the environment's speed (64x64 pictures, one core).
    pub speed_steps: usize,
    /// Episodes behind the expert and random reference lines.
    pub reference_episodes: usize,
    pub ilpo: IlpoConfig,
    pub bco: BcoConfig,
    pub pvo: PlatformerPvoExperiment,
    /// Threads running trainings side by side.
    pub workers: usize,
    /// The first seed of the ILPO, BCO and DQN runs: run `i` takes `seed + i` (levels and
    /// demonstrations stay the same).
    pub seed: u64,
    /// The split the figures are reported on: the imitation levels (see `easy_level`), the
    /// expert's and the DQN runs' unseen levels, and the seeds ([`EvalSplit::seed`]: the runs',
    /// the demonstrations', step 1's, the value network's and the reference lines').
    #[serde(default)]
    pub split: EvalSplit,
}

/// Levels searched, per difficulty, for a test level on which the planning expert collects the
/// coin.
const LEVELS_SEARCHED: u64 = 100;

impl PlatformerExperiment {
    /// A.4.2's protocol: 64x64 pictures, 1000 demonstrations, ILPO step 1 for 10 epochs with
    /// batches of 100, 2200 environment steps for the remapping and for BCO (200 per iteration,
    /// 500 gradient steps each for the inverse model and the policy), 10 seeds.
    pub fn full() -> Self {
        Self {
            image_side: 64,
            max_steps: 1000,
            // With CoinRun's small patches, ILPO's latents did not tell the expert's actions
            // apart (examples/diagnostics/ilpo_platformer_diagnosis.rs); with these they do.
            velocity_patch: 4,
            easy_level: 0,
            // Under the evaluations' 10% random actions the expert reaches the coin on this
            // level 19 and 16 times in 20, against 10 and 11 on level 0, in two surveys with
            // different random actions (examples/diagnostics/platformer_level_survey.rs, levels
            // 0-39 and 0-3): a success rate there measures the imitation more than how often a
            // random action throws the level away.
            hard_level: 3,
            seeds: 10,
            demo_episodes: 1000,
            demo_random_share: 0.1,
            expert_levels: 100,
            speed_steps: 200_000,
            reference_episodes: 50,
            ilpo: IlpoConfig {
                num_latents: Some(5),
                epochs: 10,
                batch_size: 100,
                learning_rate: 2e-4,
                remap_env_steps: 2200,
                remap_batch_size: 100,
                remap_learning_rate: 1e-3,
                exploration: 0.2,
                // With step 1's latents separating the expert's actions (a remapping playing
                // each latent's most frequent demonstrated action scored 0.85), the unweighted
                // remapping ended at 0.00 (examples/diagnostics/ilpo_platformer_diagnosis.rs).
                remap_importance_weights: true,
                eval_exploration: 0.1,
                // Eq. 43, in pixels: with eq. 44 the closest latent in E_p's embedding did not
                // tell the expert's actions apart on the probe's levels, while in pixels it did
                // (examples/diagnostics/ilpo_platformer_diagnosis.rs).
                latent_distance: LatentDistance::State,
                eval_every: 200,
                eval_episodes: 10,
                ..IlpoConfig::default()
            },
            bco: BcoConfig {
                env_steps: 2200,
                steps_per_iteration: 200,
                gradient_steps: 500,
                batch_size: 100,
                learning_rate: 1e-4,
                eval_episodes: 10,
                eval_every: None,
                exploration: 0.2,
                eval_exploration: 0.1,
            },
            pvo: PlatformerPvoExperiment::full(),
            workers: 2,
            seed: 0,
            split: EvalSplit::default(),
        }
    }

    /// `--quick`: 32x32 pictures (a quarter of the convolutions' work), 5 seeds, 30
    /// demonstrations, 3 step-1 epochs, batches of 32, BCO's gradient steps 200 a network and
    /// iteration, and evaluations every 1000-1100 steps; the same 2200 environment steps.
    pub fn quick() -> Self {
        let full = Self::full();
        Self {
            image_side: 32,
            seeds: 5,
            demo_episodes: 30,
            expert_levels: 50,
            speed_steps: 50_000,
            reference_episodes: 20,
            ilpo: IlpoConfig {
                epochs: 3,
                batch_size: 32,
                remap_batch_size: 32,
                eval_every: 1100,
                ..full.ilpo
            },
            bco: BcoConfig {
                gradient_steps: 200,
                batch_size: 32,
                eval_every: Some(1000),
                ..full.bco
            },
            pvo: PlatformerPvoExperiment::quick(),
            ..full
        }
    }

    /// The game's pictures and step limit, on the default (easy, training) levels.
    fn game(&self) -> PlatformerConfig {
        PlatformerConfig {
            image_side: self.image_side,
            max_steps: self.max_steps,
            velocity_patch: self.velocity_patch,
            ..PlatformerConfig::default()
        }
    }

    /// The seed of the first ILPO, BCO and DQN runs, on the reported split.
    fn first_seed(&self) -> u64 {
        self.split.seed(self.seed)
    }

    /// The single level of `difficulty` the imitation runs play: on the validation split the
    /// training level `easy_level` or `hard_level`, on the test split the first test level on
    /// which the planning expert collects the coin.
    fn level(&self, difficulty: Difficulty) -> Result<PlatformerConfig> {
        match self.split {
            EvalSplit::Validation => {
                let index = match difficulty {
                    Difficulty::Easy => self.easy_level,
                    Difficulty::Hard => self.hard_level,
                };
                Ok(self.one_level(difficulty, LevelSplit::Train, index))
            }
            EvalSplit::Test => self.first_level_won(difficulty, LevelSplit::Test),
        }
    }

    /// Level `index` of `split` alone, in this experiment's game.
    fn one_level(&self, difficulty: Difficulty, split: LevelSplit, index: u64) -> PlatformerConfig {
        PlatformerConfig {
            difficulty,
            split,
            levels: 1,
            first_level: index,
            ..self.game()
        }
    }

    /// The first level of `difficulty` in `split` on which the planning expert, without random
    /// actions, collects the coin.
    fn first_level_won(
        &self,
        difficulty: Difficulty,
        split: LevelSplit,
    ) -> Result<PlatformerConfig> {
        for index in 0..LEVELS_SEARCHED {
            let level = self.one_level(difficulty, split, index);
            let mut env = Platformer::new(level.clone())?;
            if record_demonstration(&mut env, 0, PlatformerExpertOptions::OPTIMAL)?.collected_coin {
                return Ok(level);
            }
        }
        Err(Error::Config(format!(
            "the planning expert collects the coin on none of the first {LEVELS_SEARCHED} {} \
             levels of the {} split",
            difficulty.name(),
            split.name()
        )))
    }
}

/// One level's imitation setting: its demonstrations and ILPO's step-1 network.
struct LevelSetting {
    difficulty: Difficulty,
    config: PlatformerConfig,
    demos: Demonstrations,
    latent: LatentPolicyNetwork,
}

/// A piece of stage 1. They run side by side: the PVO value network and the reference lines
/// fill the core the shorter step-1 training leaves idle.
enum Preparation {
    Level(Difficulty),
    Pvo,
    References(Difficulty),
}

enum Prepared {
    Level(Box<LevelSetting>),
    Pvo(Box<PvoPreparation>),
    /// The expert's and a random policy's success on the level.
    References(Difficulty, (f64, f64)),
}

/// One training of stage 2. Imitation and DQN runs share one queue, so that neither kind's
/// last run leaves a core idle while the other kind waits.
#[derive(Clone, Copy)]
enum Training {
    /// ILPO's remapping (`is_ilpo`) or BCO on `settings[level]`.
    Imitation {
        level: usize,
        is_ilpo: bool,
        seed: u64,
    },
    Pvo(PvoRlMethod, u64),
}

impl Training {
    /// The run's unit id: `ilpo_easy_seed0`, `pvo_shaping_level1`.
    fn unit(&self, settings: &[LevelSetting]) -> String {
        match *self {
            Training::Imitation {
                level,
                is_ilpo,
                seed,
            } => imitation_unit(is_ilpo, settings[level].difficulty, seed),
            Training::Pvo(method, level) => pvo_runs::dqn_unit(method, level),
        }
    }
}

/// The units of a run, in the order it runs them: the environment's figures; each level's
/// step-1 network and PVO's value network (side by side); then every remapping, BCO and DQN
/// run.
pub fn planned_units(experiment: &PlatformerExperiment) -> Vec<PlannedUnit> {
    let side = experiment.image_side;
    let mut units = vec![PlannedUnit::new(
        "environment",
        "platformer speed and expert",
        Vec::new(),
        estimates::platformer_environment(experiment.speed_steps, experiment.expert_levels),
    )];
    for difficulty in [Difficulty::Hard, Difficulty::Easy] {
        let transitions = experiment.demo_episodes
            * estimates::platformer_episode(difficulty == Difficulty::Hard);
        let seconds = estimates::platformer_step1(experiment.ilpo.epochs, transitions, side);
        units.push(
            PlannedUnit::new(
                step1_unit(difficulty),
                "ILPO step 1, pictures",
                Vec::new(),
                seconds,
            )
            .whole("its Learner keeps no checkpoints, so a cut training starts again"),
        );
    }
    units.push(pvo_runs::planned_value_unit(&experiment.pvo, side));
    let first = experiment.first_seed();
    for difficulty in [Difficulty::Easy, Difficulty::Hard] {
        for i in 0..experiment.seeds as u64 {
            for is_ilpo in [true, false] {
                let (needs, kind, steps) = if is_ilpo {
                    let needs = vec![step1_unit(difficulty)];
                    (
                        needs,
                        "ILPO remapping, pictures",
                        experiment.ilpo.remap_env_steps,
                    )
                } else {
                    (Vec::new(), "BCO run, pictures", experiment.bco.env_steps)
                };
                let seconds = estimates::platformer_imitation(steps, side);
                let id = imitation_unit(is_ilpo, difficulty, first + i);
                units.push(PlannedUnit::new(id, kind, needs, seconds));
            }
        }
    }
    units.extend(pvo_runs::planned_dqn_units(&experiment.pvo));
    units
}

/// The unit of a level's step-1 network.
fn step1_unit(difficulty: Difficulty) -> String {
    format!("step1_{}", difficulty.name())
}

/// The unit of an ILPO remapping (`is_ilpo`) or a BCO run: `ilpo_easy_seed0`.
fn imitation_unit(is_ilpo: bool, difficulty: Difficulty, seed: u64) -> String {
    let method = if is_ilpo { "ilpo" } else { "bco" };
    format!("{method}_{}_seed{seed}", difficulty.name())
}

/// One method's success on one level (`summary.json`'s `platformer.<method>.<level>`): the
/// mean curve's last point, and each seed's with their interval.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct SuccessFigures {
    pub success: Option<f64>,
    #[serde(flatten)]
    pub seeds: SuccessSeeds,
}

/// The platformer's figures: `summary.json`'s `platformer` object.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PlatformerSummary {
    /// The split every figure comes from: its levels and seeds.
    pub split: EvalSplit,
    /// The environment's speed with rendering, random actions, one core.
    pub env_steps_per_second: f64,
    /// The planning expert's success on unseen easy levels.
    pub expert_success_easy: f64,
    /// Per level (`easy`, `hard`).
    pub ilpo: BTreeMap<String, SuccessFigures>,
    pub bco: BTreeMap<String, SuccessFigures>,
    pub pvo: pvo_runs::PlatformerPvoFigures,
}

/// Runs everything, writes figures under `out/platformer/` and returns the figures.
pub fn run(experiment: &PlatformerExperiment, ctx: &mut RunContext) -> Result<PlatformerSummary> {
    // Each step-1 network, the PVO value network and each run of stage 2 is a unit: a resumed
    // reproduction keeps those that finished.
    let units = UnitStore::open(ctx.out.join("platformer").join("units"), ctx, experiment)?;
    let (out, device, report) = ctx.parts();
    let (steps_per_second, expert_success_easy) = units.once("environment", || {
        Ok((
            environment_speed(experiment.speed_steps)?,
            expert_success(experiment)?,
        ))
    })?;
    report.heading(2, "Platformer: ILPO and BCO from observation (ch. 7.3.5)");
    report.paragraph(&format!(
        "Environment speed with rendering (64x64, random actions, one core): {steps_per_second:.0} \
         steps/s. The planning expert collects the coin on {:.0}% of {} unseen easy levels.",
        100.0 * expert_success_easy,
        experiment.expert_levels
    ));

    let Stage1 {
        settings,
        references,
        pvo,
    } = stage1(experiment, out, &units, device)?;

    // Stage 2: every remapping, BCO and DQN run, side by side; a PVO method's seeds as one
    // job where they train in lockstep.
    let imitation = (0..settings.len()).flat_map(|level| {
        (0..experiment.seeds as u64).flat_map(move |i| {
            [true, false].map(|is_ilpo| {
                vec![Training::Imitation {
                    level,
                    is_ilpo,
                    seed: experiment.first_seed() + i,
                }]
            })
        })
    });
    let pvo_runs = pvo_runs::runs(&experiment.pvo);
    let pvo_jobs: Vec<Vec<Training>> = if experiment.pvo.trains_in_lockstep() {
        experiment
            .pvo
            .methods
            .iter()
            .map(|&method| {
                pvo_runs
                    .iter()
                    .filter(|(m, _)| *m == method)
                    .map(|&(m, level)| Training::Pvo(m, level))
                    .collect()
            })
            .collect()
    } else {
        pvo_runs
            .iter()
            .map(|&(method, level)| vec![Training::Pvo(method, level)])
            .collect()
    };
    let jobs: Vec<Vec<Training>> = imitation.chain(pvo_jobs).collect();
    let finished = parallel_map(&jobs, experiment.workers, |job| match job.as_slice() {
        [training] => Ok(vec![units.once(
            &training.unit(&settings),
            || match *training {
                Training::Imitation {
                    level,
                    is_ilpo,
                    seed,
                } => imitation_run(experiment, &settings[level], is_ilpo, seed, device),
                Training::Pvo(method, level) => pvo_runs::dqn_run(
                    &experiment.pvo,
                    &pvo,
                    method,
                    level,
                    experiment.first_seed() + level,
                    device,
                ),
            },
        )?]),
        group => {
            let ids: Vec<String> = group.iter().map(|t| t.unit(&settings)).collect();
            units.once_together(&ids, |missing| {
                let (method, levels): (Vec<PvoRlMethod>, Vec<u64>) = missing
                    .iter()
                    .map(|&i| match group[i] {
                        Training::Pvo(method, level) => (method, level),
                        Training::Imitation { .. } => unreachable!("only DQN runs are grouped"),
                    })
                    .unzip();
                let seeds: Vec<u64> = levels
                    .iter()
                    .map(|level| experiment.first_seed() + level)
                    .collect();
                pvo_runs::dqn_lockstep(&experiment.pvo, &pvo, method[0], &levels, &seeds, device)
            })
        }
    })?;
    let trainings: Vec<Training> = jobs.into_iter().flatten().collect();
    let curves: Vec<Vec<CurvePoint>> = finished.into_iter().flatten().collect();

    let (mut ilpo, mut bco, mut rows) = (BTreeMap::new(), BTreeMap::new(), Vec::new());
    for (index, setting) in settings.iter().enumerate() {
        let runs_of = |want_ilpo: bool| -> Vec<Vec<CurvePoint>> {
            trainings
                .iter()
                .zip(&curves)
                .filter(|(training, _)| {
                    matches!(training, Training::Imitation { level, is_ilpo, .. }
                        if *level == index && *is_ilpo == want_ilpo)
                })
                .map(|(_, curve)| curve.clone())
                .collect()
        };
        let lines = references
            .iter()
            .find(|(difficulty, _)| *difficulty == setting.difficulty)
            .map(|(_, lines)| *lines)
            .expect("stage 1 scores every level");
        let level = level_figures(setting, &runs_of(true), &runs_of(false), lines, ctx)?;
        ilpo.insert(setting.difficulty.name().to_string(), level.ilpo);
        bco.insert(setting.difficulty.name().to_string(), level.bco);
        rows.push(level.row);
    }
    write_level_table(experiment, &settings, rows, &mut ctx.report);
    let pvo_curves: Vec<Vec<CurvePoint>> = trainings
        .iter()
        .zip(curves)
        .filter(|(training, _)| matches!(training, Training::Pvo(..)))
        .map(|(_, curve)| curve)
        .collect();
    let pvo = pvo_runs::summarize(&experiment.pvo, &pvo, &pvo_curves, ctx.out, &mut ctx.report)?;
    Ok(PlatformerSummary {
        split: experiment.split,
        env_steps_per_second: steps_per_second,
        expert_success_easy,
        ilpo,
        bco,
        pvo,
    })
}

/// One level's figures for ILPO and BCO, and its row of the report's table.
struct LevelFigures {
    ilpo: SuccessFigures,
    bco: SuccessFigures,
    row: Vec<String>,
}

/// The success curves of one level's ILPO and BCO runs against the expert's and a random
/// policy's success (`lines`), and ILPO's predicted next frames, into the report.
fn level_figures(
    setting: &LevelSetting,
    ilpo_runs: &[Vec<CurvePoint>],
    bco_runs: &[Vec<CurvePoint>],
    (expert, random): (f64, f64),
    ctx: &mut RunContext,
) -> Result<LevelFigures> {
    let (out, device, report) = ctx.parts();
    let name = setting.difficulty.name();
    let (ilpo_curve, bco_curve) = (mean_curve(ilpo_runs), mean_curve(bco_runs));
    let final_of = |curve: &[(f64, f64, f64)]| curve.last().map(|p| p.1);
    // Two decimals, like the reference columns: with two seeds a share can be 0.15.
    let share = |curve: &[(f64, f64, f64)]| {
        final_of(curve).map_or("no evaluation".into(), |v| format!("{v:.2}"))
    };
    let figures = |curve: &[(f64, f64, f64)], runs: &[Vec<CurvePoint>]| SuccessFigures {
        success: final_of(curve),
        seeds: SuccessSeeds {
            success: final_returns(runs),
        },
    };
    let (ilpo, bco) = (
        figures(&ilpo_curve, ilpo_runs),
        figures(&bco_curve, bco_runs),
    );
    let row = vec![
        name.to_string(),
        share(&ilpo_curve),
        share(&bco_curve),
        format!("{expert:.2}"),
        format!("{random:.2}"),
        format!(
            "{:.2}",
            setting.demos.mean_return().unwrap_or(0.0) / COIN_REWARD
        ),
    ];
    let figure = format!("platformer/{name}_success.png");
    learning_curves(
        &out.join(&figure),
        &format!("Platformer, one {name} level: success from observation"),
        "environment steps",
        "success rate (10% random actions)",
        &[
            Curve {
                label: "ILPO".into(),
                points: ilpo_curve,
            },
            Curve {
                label: "BCO".into(),
                points: bco_curve,
            },
        ],
        &[
            Reference {
                label: "expert".into(),
                value: expert,
            },
            Reference {
                label: "random".into(),
                value: random,
            },
        ],
    )?;
    let grid = format!("platformer/{name}_ilpo_predictions.png");
    crate::io::atomic::write_png(&out.join(&grid), &prediction_grid(setting, device))?;
    report.figure(
        &format!("Success on the {name} level (Fig. 28-29)"),
        &figure,
    );
    report.figure(
        &format!(
            "ILPO's next frames on the {name} level (Fig. 30): each row shows a \
             demonstrated frame, the frame that followed, then the prediction for every \
             latent; the one the latent policy picks is framed in yellow"
        ),
        &grid,
    );
    Ok(LevelFigures { ilpo, bco, row })
}

/// The report's table of both levels, with the settings that produced it.
fn write_level_table(
    experiment: &PlatformerExperiment,
    settings: &[LevelSetting],
    rows: Vec<Vec<String>>,
    report: &mut Report,
) {
    let levels: Vec<String> = settings
        .iter()
        .map(|s| {
            let (split, index) = (s.config.split.name(), s.config.first_level);
            format!("{} level: {split} level {index}", s.difficulty.name())
        })
        .collect();
    report.paragraph(&format!(
        "{} seeds per method and level ({}), {} environment steps each, evaluated with {:.0}% \
         random actions on the level they trained on; the demonstrations are {} expert \
         episodes with {:.0}% random actions, observations only.",
        experiment.seeds,
        levels.join(", "),
        experiment.ilpo.remap_env_steps,
        100.0 * experiment.ilpo.eval_exploration,
        experiment.demo_episodes,
        100.0 * experiment.demo_random_share
    ));
    report.table(
        &[
            "level",
            "ILPO success",
            "BCO success",
            "expert",
            "random",
            "demonstrations",
        ],
        &rows,
    );
}

/// What stage 1 leaves for stage 2: each level's demonstrations and step-1 network (easy
/// first), the reference lines per level, and PVO's value network.
struct Stage1 {
    settings: Vec<LevelSetting>,
    references: Vec<(Difficulty, (f64, f64))>,
    pvo: PvoPreparation,
}

/// Stage 1: demonstrations and one step-1 latent network per level, shared by its seeds (as
/// the dissertation's code loads one step-1 checkpoint for every remapping run), PVO's value
/// network and the reference lines, side by side, the longest first.
fn stage1(
    experiment: &PlatformerExperiment,
    out: &Path,
    units: &UnitStore,
    device: &Device,
) -> Result<Stage1> {
    let preparations = [
        Preparation::Level(Difficulty::Hard),
        Preparation::Level(Difficulty::Easy),
        Preparation::Pvo,
        Preparation::References(Difficulty::Easy),
        Preparation::References(Difficulty::Hard),
    ];
    let prepared = parallel_map(&preparations, experiment.workers, |preparation| {
        prepare(experiment, preparation, out, units, device)
    })?;
    let (mut settings, mut references, mut pvo) = (Vec::new(), Vec::new(), None);
    for outcome in prepared {
        match outcome {
            Prepared::Level(setting) => settings.push(*setting),
            Prepared::Pvo(prepared) => pvo = Some(*prepared),
            Prepared::References(difficulty, lines) => references.push((difficulty, lines)),
        }
    }
    // The report and summary take the easy level first.
    settings.sort_by_key(|s| s.difficulty != Difficulty::Easy);
    Ok(Stage1 {
        settings,
        references,
        pvo: pvo.expect("stage 1 prepares PVO"),
    })
}

/// Runs one piece of stage 1.
fn prepare(
    experiment: &PlatformerExperiment,
    preparation: &Preparation,
    out: &Path,
    units: &UnitStore,
    device: &Device,
) -> Result<Prepared> {
    Ok(match *preparation {
        Preparation::Level(difficulty) => Prepared::Level(Box::new(level_setting(
            experiment, difficulty, out, units, device,
        )?)),
        Preparation::Pvo => Prepared::Pvo(Box::new(pvo_runs::prepare(
            &experiment.pvo,
            &experiment.game(),
            experiment.split,
            out,
            units,
            device,
        )?)),
        Preparation::References(difficulty) => Prepared::References(
            difficulty,
            references(experiment, &experiment.level(difficulty)?)?,
        ),
    })
}

/// A level's demonstrations and ILPO's step-1 network trained on them.
fn level_setting(
    experiment: &PlatformerExperiment,
    difficulty: Difficulty,
    out: &Path,
    units: &UnitStore,
    device: &Device,
) -> Result<LevelSetting> {
    let started = Instant::now();
    let config = experiment.level(difficulty)?;
    let mut env = Platformer::new(config.clone())?;
    let seed = experiment.split.seed(0);
    let demos = record_platformer_demonstrations(
        &mut env,
        experiment.demo_episodes,
        PlatformerExpertOptions {
            random_action_share: experiment.demo_random_share,
        },
        seed,
    )?;
    let plan = TrainingPlan {
        dir: out.join(format!("platformer/{}_step1", difficulty.name())),
        epochs: experiment.ilpo.epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    };
    let actions = env.spec().num_actions();
    let latent = units.network_once(
        &step1_unit(difficulty),
        || Ok(latent_network(demos.space, actions, &experiment.ilpo)?.init(device)),
        || train_latent_policy(&demos, actions, &experiment.ilpo, &plan, seed, device),
    )?;
    println!(
        "  platformer, {} level: {} demonstrated transitions, ILPO step 1 in {:.0} s",
        difficulty.name(),
        demos.transitions(),
        started.elapsed().as_secs_f64()
    );
    Ok(LevelSetting {
        difficulty,
        config,
        demos,
        latent,
    })
}

/// One ILPO remapping (`is_ilpo`) or BCO run on `setting`'s level: its success curve.
fn imitation_run(
    experiment: &PlatformerExperiment,
    setting: &LevelSetting,
    is_ilpo: bool,
    seed: u64,
    device: &Device,
) -> Result<Vec<CurvePoint>> {
    let started = Instant::now();
    let mut env = Platformer::new(setting.config.clone())?;
    let make_eval = || -> Box<dyn Env> {
        Box::new(Platformer::new(setting.config.clone()).expect("validated above"))
    };
    let curve = if is_ilpo {
        remap_actions(
            &setting.latent,
            &mut env,
            &make_eval,
            &experiment.ilpo,
            seed,
            device,
            &mut StepProgress::silent(),
        )?
        .curve
    } else {
        train_bco(
            &setting.demos,
            &mut env,
            &make_eval,
            &experiment.bco,
            seed,
            device,
            &mut StepProgress::silent(),
        )?
        .curve
    };
    // The coin is the only reward, so a return over the coin's reward is a success.
    let curve = success_curve(&curve, |r| r / COIN_REWARD);
    println!(
        "  platformer, {} level: {} seed {seed} ends at success {:.2} ({:.0} s)",
        setting.difficulty.name(),
        if is_ilpo { "ILPO" } else { "BCO" },
        curve.last().map_or(0.0, |p| p.eval_return_mean),
        started.elapsed().as_secs_f64()
    );
    Ok(curve)
}

/// Steps per second of the default (64x64, easy) platformer under random actions, rendering
/// every frame, on this thread.
fn environment_speed(steps: usize) -> Result<f64> {
    let mut env = Platformer::new(PlatformerConfig::default())?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(0);
    let actions = env.spec().num_actions();
    env.reset(0);
    let started = Instant::now();
    for i in 0..steps {
        let step = env.step(rand::RngExt::random_range(&mut rng, 0..actions));
        if step.done() {
            env.reset(i as u64);
        }
    }
    Ok(steps as f64 / started.elapsed().as_secs_f64().max(1e-9))
}

/// The optimal expert's share of unseen easy levels on which it collects the coin.
fn expert_success(experiment: &PlatformerExperiment) -> Result<f64> {
    let config = PlatformerConfig {
        split: experiment.split.levels(),
        levels: experiment.expert_levels as u64,
        ..PlatformerConfig::default()
    };
    let levels: Vec<u64> = (0..experiment.expert_levels as u64).collect();
    let won = parallel_map(&levels, experiment.workers, |&level| {
        let mut env = Platformer::new(config.clone())?;
        Ok(record_demonstration(&mut env, level, PlatformerExpertOptions::OPTIMAL)?.collected_coin)
    })?;
    Ok(won.iter().filter(|&&w| w).count() as f64 / levels.len().max(1) as f64)
}

/// The expert's and a random policy's success on `level`, with the evaluations' share of random
/// actions for the expert.
fn references(experiment: &PlatformerExperiment, level: &PlatformerConfig) -> Result<(f64, f64)> {
    let seed = |validation_seed| experiment.split.seed(validation_seed);
    let mut env = Platformer::new(level.clone())?;
    let expert = record_platformer_demonstrations(
        &mut env,
        experiment.reference_episodes,
        PlatformerExpertOptions {
            random_action_share: experiment.ilpo.eval_exploration,
        },
        seed(1_000_000),
    )?
    .mean_return()
    .unwrap_or(0.0)
        / COIN_REWARD;
    let make =
        || -> Box<dyn Env> { Box::new(Platformer::new(level.clone()).expect("validated above")) };
    let mut random = RandomPolicy {
        num_actions: env.spec().num_actions(),
        rng: rand::rngs::StdRng::seed_from_u64(seed(7)),
    };
    let random =
        evaluate(&make, &mut random, experiment.reference_episodes, seed(7)).mean() / COIN_REWARD;
    Ok((expert, random))
}

/// Fig. 30: rows of (frame, next frame, `s + G(s, z)` for every latent) at four points of the
/// first demonstration, the latent policy's choice framed in yellow.
fn prediction_grid(setting: &LevelSetting, device: &Device) -> RgbImage {
    let device = device.clone().inner();
    let latent = setting.latent.valid();
    let episode = &setting.demos.episodes[0].observations;
    let space = setting.demos.space;
    let rows = (1..=4)
        .map(|k| {
            let t = (episode.len() - 2) * k / 5;
            let flat = |o: &Observation| {
                stack([o], space, &device)
                    .map(ObservationBatch::flatten)
                    .expect("the demonstrations' own space")
            };
            let state = flat(&episode[t]);
            let predicted = latent.forward(state.clone()).deltas + state.clone().unsqueeze_dim(1);
            let chosen = latent.greedy_latent(state).into_data().iter::<i64>().next();
            let [_, latents, _] = predicted.dims();
            let mut row = vec![to_picture(&episode[t]), to_picture(&episode[t + 1])];
            for z in 0..latents {
                let values: Vec<f32> = predicted
                    .clone()
                    .slice([0..1, z..z + 1])
                    .into_data()
                    .iter::<f32>()
                    .collect();
                let mut picture = planar_to_picture(&values, space);
                if chosen == Some(z as i64) {
                    frame_in_yellow(&mut picture);
                }
                row.push(picture);
            }
            row
        })
        .collect::<Vec<_>>();
    crate::figures::image_grid::image_grid(&rows, 3, 4)
}

/// An image observation as a picture.
fn to_picture(observation: &Observation) -> RgbImage {
    let frame = observation
        .as_image()
        .expect("platformer observations are pictures");
    RgbImage::from_raw(
        frame.width as u32,
        frame.height as u32,
        frame.pixels.clone(),
    )
    .expect("an RGB frame")
}

/// Channel-major values in [0, 1] (clamped) as a picture.
fn planar_to_picture(values: &[f32], space: perceptual_goals_envs::ObservationSpace) -> RgbImage {
    let perceptual_goals_envs::ObservationSpace::Image { height, width, .. } = space else {
        unreachable!("platformer observations are pictures")
    };
    let plane = height * width;
    RgbImage::from_fn(width as u32, height as u32, |x, y| {
        let i = y as usize * width + x as usize;
        let channel = |c: usize| (values[c * plane + i].clamp(0.0, 1.0) * 255.0).round() as u8;
        Rgb([channel(0), channel(1), channel(2)])
    })
}

/// Paints a one-pixel yellow border around `picture`.
fn frame_in_yellow(picture: &mut RgbImage) {
    let (w, h) = picture.dimensions();
    for x in 0..w {
        picture.put_pixel(x, 0, Rgb([255, 220, 0]));
        picture.put_pixel(x, h - 1, Rgb([255, 220, 0]));
    }
    for y in 0..h {
        picture.put_pixel(0, y, Rgb([255, 220, 0]));
        picture.put_pixel(w - 1, y, Rgb([255, 220, 0]));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::units::assert_a_resume_redoes_only_a_dropped_unit;

    /// The protocol at a size that runs in seconds on NdArray.
    fn tiny() -> PlatformerExperiment {
        let full = PlatformerExperiment::full();
        PlatformerExperiment {
            image_side: 16,
            // Long enough for the expert to reach the coin (the value network learns from those).
            max_steps: 200,
            velocity_patch: 4,
            easy_level: 0,
            hard_level: 3,
            seeds: 1,
            demo_episodes: 2,
            demo_random_share: 0.1,
            expert_levels: 2,
            speed_steps: 1_000,
            reference_episodes: 2,
            ilpo: IlpoConfig {
                epochs: 1,
                batch_size: 8,
                remap_env_steps: 20,
                remap_batch_size: 8,
                eval_every: 10,
                eval_episodes: 1,
                ..full.ilpo
            },
            bco: BcoConfig {
                env_steps: 20,
                steps_per_iteration: 10,
                gradient_steps: 2,
                batch_size: 8,
                eval_episodes: 1,
                ..full.bco
            },
            pvo: PlatformerPvoExperiment {
                demo_levels: 2,
                value: crate::pvo::PvoConfig {
                    steps: 5,
                    filters: [4, 4, 4, 4, 4],
                    kernels: [3, 3, 2, 2, 1],
                    validation_share: 0.0,
                    ..crate::pvo::PvoConfig::default()
                },
                methods: vec![
                    crate::pvo::PvoRlMethod::Sparse,
                    crate::pvo::PvoRlMethod::Shaping,
                ],
                seeds: 1,
                dqn: crate::dqn::DqnConfig {
                    total_env_steps: 60,
                    learning_starts: 20,
                    eval_every: 30,
                    ..PlatformerPvoExperiment::quick().dqn
                },
                lockstep: true,
            },
            workers: 2,
            seed: 0,
            split: EvalSplit::Validation,
        }
    }

    #[test]
    fn validation_keeps_the_tuned_levels_and_seeds_and_test_moves_both() {
        let on = |split| PlatformerExperiment {
            split,
            ..PlatformerExperiment::quick()
        };
        let (validation, test) = (on(EvalSplit::Validation), on(EvalSplit::Test));
        let hard = validation.level(Difficulty::Hard).unwrap();
        assert_eq!(
            (hard.split, hard.levels, hard.first_level),
            (LevelSplit::Train, 1, 3),
            "the training level chosen by looking"
        );
        assert_eq!(validation.first_seed(), 0, "the tuned seeds");
        assert!(test.first_seed() >= validation.seeds as u64);
    }

    #[test]
    fn the_test_levels_rule_takes_the_first_level_the_expert_wins() {
        // Shown on validation levels: the test split's are played only for the report.
        let experiment = PlatformerExperiment::quick();
        let won = |level: &PlatformerConfig| {
            let mut env = Platformer::new(level.clone()).unwrap();
            let expert = record_demonstration(&mut env, 0, PlatformerExpertOptions::OPTIMAL);
            expert.unwrap().collected_coin
        };
        for difficulty in [Difficulty::Easy, Difficulty::Hard] {
            let first = experiment
                .first_level_won(difficulty, LevelSplit::Validation)
                .unwrap();
            assert_eq!((first.split, first.levels), (LevelSplit::Validation, 1));
            assert!(won(&first));
            for index in 0..first.first_level {
                let earlier = experiment.one_level(difficulty, LevelSplit::Validation, index);
                assert!(!won(&earlier), "validation level {index}");
            }
        }
    }

    #[test]
    fn a_tiny_run_writes_every_summary_key_and_figure() {
        let device = crate::device::ndarray();
        let experiment = tiny();
        let root = tempfile::tempdir().unwrap();
        let mut ctx = RunContext::new(root.path(), &device);
        // The figures as summary.json holds them.
        let summary = serde_json::to_value(run(&experiment, &mut ctx).unwrap()).unwrap();
        assert!(summary["env_steps_per_second"].as_f64().unwrap() > 0.0);
        assert_eq!(summary["expert_success_easy"].as_f64(), Some(1.0));
        for method in ["ilpo", "bco"] {
            for level in ["easy", "hard"] {
                let success = summary[method][level]["success"].as_f64().unwrap();
                assert!(
                    (0.0..=1.0).contains(&success),
                    "{method}.{level}: {success}"
                );
            }
        }
        for method in ["sparse", "shaping"] {
            assert!(
                summary["pvo"][method]["final_return"].is_number(),
                "{summary}"
            );
        }
        // One value-against-time figure per unseen level the DQN runs play.
        let per_level = summary["pvo"]["value_spearman"]["per_level"].as_array();
        assert_eq!(per_level.map(Vec::len), Some(1), "{summary}");
        assert!(summary["pvo"]["value_spearman"]["mean"].is_number());
        for file in [
            "easy_success.png",
            "hard_success.png",
            "easy_ilpo_predictions.png",
            "hard_ilpo_predictions.png",
            "pvo_return.png",
        ] {
            assert!(
                root.path().join("platformer").join(file).is_file(),
                "missing {file}"
            );
        }
    }

    #[test]
    fn a_resumed_run_keeps_its_finished_units_and_gives_the_same_figures() {
        let experiment = tiny();
        // A step-1 network is recomputed alone; the runs of stage 2 that used it are kept.
        let recorded = assert_a_resume_redoes_only_a_dropped_unit(
            "platformer/units",
            "step1_hard",
            &planned_units(&experiment),
            |ctx| run(&experiment, ctx),
        );
        // The environment's figures, two step-1 networks (a record and a network each), the
        // value network, 2 levels x (ILPO, BCO) and 2 DQN runs.
        assert_eq!(recorded, 1 + 2 * 2 + 1 + 4 + 2);
    }
}
