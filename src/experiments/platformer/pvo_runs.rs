//! Section 6.4.0.4 (Fig. 23) on the platformer: a PVO value network learned from the planning
//! expert's frames on training levels, then DQN on unseen levels with the sparse coin reward
//! against DQN with PVO value or PVO shaping.

use crate::Result;
use crate::data::{Demonstrations, record_platformer_demonstrations};
use crate::dqn::{DqnConfig, NetworkConfig};
use crate::experiments::estimates;
use crate::experiments::full_run::train_in_slices;
use crate::experiments::plan::PlannedUnit;
use crate::experiments::pvo::maze_rl::maze_dqn;
use crate::experiments::split::EvalSplit;
use crate::experiments::units::UnitStore;
use crate::experiments::{
    Report, ReturnFigures, RunContext, mean_curve, parallel_map, resumable_plan,
};
use crate::figures::plot::{Curve, learning_curves};
use crate::pvo::{
    PvoConfig, PvoRlMethod, PvoRlSetup, load_value_network, pvo_dqn_lockstep, pvo_dqn_run,
    save_value_network, train_value_network_until, videos_values,
};
use crate::rl::evaluation::CurvePoint;
use crate::stats::rank_correlation::mean_rho;
use burn::prelude::*;
use perceptual_goals_envs::platformer::{COIN_REWARD, LevelSplit, PlatformerExpertOptions};
use perceptual_goals_envs::{Env, FixedReset, Platformer, PlatformerConfig};
use perceptual_goals_models::ValueNetwork;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// What the PVO comparison runs.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformerPvoExperiment {
    /// Easy training levels the expert plays once each for the value network's frames.
    pub demo_levels: usize,
    pub value: PvoConfig,
    pub methods: Vec<PvoRlMethod>,
    /// Runs per method, seed `i` on unseen easy level `i` (of the experiment's split).
    pub seeds: usize,
    pub dqn: DqnConfig,
    /// A method's seeds train as one computation ([`crate::dqn::LockstepDqn`]) where the
    /// Q-network has an ensemble (not the Nature CNN), instead of one by one. Off by default: on two CPU cores it costs
    /// more than one by one (docs/benchmarks.md, "Lockstep DQN").
    #[serde(default)]
    pub lockstep: bool,
}

impl PlatformerPvoExperiment {
    /// 500 expert levels, appendix A.3's value network (with Adam 1e-3, as on the mazes), and
    /// DQN with the Nature CNN on 64x64 pictures, 5 seeds of 100,000 environment steps.
    pub fn full() -> Self {
        Self {
            demo_levels: 500,
            value: PvoConfig {
                learning_rate: 1e-3,
                ..PvoConfig::default()
            },
            methods: PvoRlMethod::ALL.to_vec(),
            seeds: 5,
            dqn: platformer_dqn(100_000, NetworkConfig::NatureCnn),
            lockstep: false,
        }
    }

    /// 100 expert levels, the narrowed value network of the quick maze runs for 4,000 steps,
    /// and a fully connected Q-network on the 32x32 pictures: sparse against shaping, 5 seeds
    /// of 30,000 environment steps.
    pub fn quick() -> Self {
        Self {
            demo_levels: 100,
            value: PvoConfig {
                steps: 4_000,
                learning_rate: 1e-3,
                filters: [16, 32, 32, 32, 32],
                kernels: [5, 3, 3, 2, 1],
                ..PvoConfig::default()
            },
            methods: vec![PvoRlMethod::Sparse, PvoRlMethod::Shaping],
            seeds: 5,
            dqn: platformer_dqn(30_000, NetworkConfig::Mlp { hidden: vec![256] }),
            lockstep: false,
        }
    }

    /// Whether a method's seeds train in lockstep: asked for, and on a Q-network with an
    /// ensemble.
    pub fn trains_in_lockstep(&self) -> bool {
        self.lockstep && crate::dqn::trains_in_lockstep(&self.dqn.network)
    }
}

/// The maze runs' DQN with `network`, a longer warm-up and an evaluation every 1,000 steps.
/// Each evaluation plays 10 episodes, as Fig. 23's do, with the DQN paper's 5% random actions:
/// on a fixed level a greedy policy plays one episode over and over, which scores a policy that
/// reaches the coin by a hair as one that always does.
///
/// A gradient step every 4 environment steps, as in the DQN paper, whose DQN A.3 names. With a
/// step every environment step a quick run of 15,000 steps took 96-115 s, two side by side on
/// two cores; every 4 steps over 30,000, 61-87 s, and shaping still ended above sparse
/// (examples/diagnostics/platformer_pvo_probe.rs).
fn platformer_dqn(total_env_steps: usize, network: NetworkConfig) -> DqnConfig {
    DqnConfig {
        network,
        learning_starts: 1_000,
        train_freq: 4,
        eval_every: 1_000,
        eval_episodes: 10,
        eval_exploration: 0.05,
        ..maze_dqn(total_env_steps)
    }
}

/// What every DQN run of the comparison shares: the value network, learned before them, and
/// how well it follows time on the unseen levels they play.
pub struct PvoPreparation {
    value: ValueNetwork,
    /// Episodes the value network learned from (those that reached the coin).
    demo_episodes: usize,
    /// The unseen levels: seed `i` plays level `i`.
    unseen: PlatformerConfig,
    along_expert: Vec<Option<f64>>,
}

impl PvoPreparation {
    /// Unseen level `level`, as a DQN run plays it.
    fn level(&self, level: u64) -> Result<FixedReset<Platformer>> {
        Ok(FixedReset::new(
            Platformer::new(self.unseen.clone())?,
            level,
        ))
    }

    /// Unseen level `level` for an evaluation, once [`PvoPreparation::level`] has built it.
    fn evaluation_level(&self, level: u64) -> Box<dyn Env> {
        let game = Platformer::new(self.unseen.clone()).expect("built for the run");
        Box::new(FixedReset::new(game, level))
    }

    /// What `method` needs: the value network, unless it is sparse DQN, and the coin's reward.
    fn setup(&self, method: PvoRlMethod) -> PvoRlSetup<'_> {
        PvoRlSetup {
            method,
            value: (method != PvoRlMethod::Sparse).then_some(&self.value),
            goal_reward: COIN_REWARD,
        }
    }
}

/// Trains the value network (with `split`'s seed) on `game`'s kind of level (its pictures and
/// step limit) and scores it along the expert's path on the unseen levels of `split` the DQN
/// runs will play.
pub fn prepare(
    experiment: &PlatformerPvoExperiment,
    game: &PlatformerConfig,
    split: EvalSplit,
    out: &Path,
    units: &UnitStore,
    device: &Device,
) -> Result<PvoPreparation> {
    let demos = successful_demonstrations(experiment.demo_levels, game)?;
    let value_dir = out.join(VALUE_DIR);
    units.once(VALUE_UNIT, || {
        let value = train_in_slices(
            units.slices(VALUE_UNIT).as_ref(),
            &resumable_plan(&value_dir, units.reuses()),
            |plan, stop| {
                let seed = split.seed(0);
                train_value_network_until(&demos, &experiment.value, plan, stop, seed, device)
            },
        )?;
        save_value_network(&value, &value_dir)
    })?;
    // The network as the training saved it, whether it trained now or before.
    let value = load_value_network(&value_dir, device)?;
    // Seed i plays unseen level i: `FixedReset` replays reset seed i, level i of the set.
    let unseen = PlatformerConfig {
        split: split.levels(),
        levels: experiment.seeds as u64,
        ..game.clone()
    };
    let along_expert = values_along_expert(&value, &unseen, experiment.seeds, device)?;
    Ok(PvoPreparation {
        value,
        demo_episodes: demos.episodes.len(),
        unseen,
        along_expert,
    })
}

/// The value network's unit, and its folder (the Learner's too) under the output directory.
const VALUE_UNIT: &str = "pvo_value";
const VALUE_DIR: &str = "platformer/pvo_value";

/// The value network's unit, on pictures of `side` pixels, in slices of checkpointed epochs.
pub fn planned_value_unit(experiment: &PlatformerPvoExperiment, side: usize) -> PlannedUnit {
    let value = &experiment.value;
    let seconds = estimates::pvo_value(value.steps, value.batch_size, side);
    PlannedUnit::new(VALUE_UNIT, "PVO value network (A.3)", Vec::new(), seconds).in_epochs(
        VALUE_DIR.into(),
        value.steps.div_ceil(value.steps_per_epoch),
    )
}

/// The unit of the DQN run of `method` on unseen level `level`.
pub fn dqn_unit(method: PvoRlMethod, level: u64) -> String {
    format!("pvo_{}_level{level}", method.name())
}

/// The DQN runs' units, in the order of [`runs`]; all but sparse DQN need the value network.
pub fn planned_dqn_units(experiment: &PlatformerPvoExperiment) -> Vec<PlannedUnit> {
    let seconds = estimates::platformer_dqn(experiment.dqn.total_env_steps);
    runs(experiment)
        .into_iter()
        .map(|(method, level)| {
            let needs = match method {
                PvoRlMethod::Sparse => Vec::new(),
                _ => vec![VALUE_UNIT.to_string()],
            };
            PlannedUnit::new(
                dqn_unit(method, level),
                "DQN on a platformer level",
                needs,
                seconds,
            )
        })
        .collect()
}

/// Every (method, unseen level) DQN run of the comparison, in the order [`summarize`] takes them.
pub fn runs(experiment: &PlatformerPvoExperiment) -> Vec<(PvoRlMethod, u64)> {
    experiment
        .methods
        .iter()
        .flat_map(|&m| (0..experiment.seeds as u64).map(move |s| (m, s)))
        .collect()
}

/// One DQN run of `method` on unseen level `level` with `seed`: its evaluation return curve.
pub fn dqn_run(
    experiment: &PlatformerPvoExperiment,
    prepared: &PvoPreparation,
    method: PvoRlMethod,
    level: u64,
    seed: u64,
    device: &Device,
) -> Result<Vec<CurvePoint>> {
    let started = std::time::Instant::now();
    let mut env = prepared.level(level)?;
    let outcome = pvo_dqn_run(
        &mut env,
        &|| prepared.evaluation_level(level),
        &experiment.dqn,
        prepared.setup(method),
        seed,
        device,
        &mut (),
    )?;
    let curve: Vec<CurvePoint> = outcome.curve();
    println!(
        "  platformer PVO: {} on unseen level {level} (seed {seed}) ends at return {:.1} ({:.0} s)",
        method.name(),
        curve.last().map_or(0.0, |p| p.eval_return_mean),
        started.elapsed().as_secs_f64()
    );
    Ok(curve)
}

/// The DQN runs of `method` on unseen `levels` in lockstep, the run on `levels[i]` with
/// `seeds[i]`: their evaluation return curves, each the one [`dqn_run`] gives alone but for
/// float rounding.
pub fn dqn_lockstep(
    experiment: &PlatformerPvoExperiment,
    prepared: &PvoPreparation,
    method: PvoRlMethod,
    levels: &[u64],
    seeds: &[u64],
    device: &Device,
) -> Result<Vec<Vec<CurvePoint>>> {
    let started = std::time::Instant::now();
    let mut envs = levels
        .iter()
        .map(|&level| -> Result<Box<dyn Env>> { Ok(Box::new(prepared.level(level)?)) })
        .collect::<Result<Vec<_>>>()?;
    let outcomes = pvo_dqn_lockstep(
        &mut envs,
        &|s| prepared.evaluation_level(levels[s]),
        &experiment.dqn,
        prepared.setup(method),
        seeds,
        device,
    )?;
    let curves: Vec<Vec<CurvePoint>> = outcomes.iter().map(|o| o.curve()).collect();
    println!(
        "  platformer PVO: {} on unseen levels {levels:?} in lockstep ends at returns {:?} ({:.0} s)",
        method.name(),
        curves
            .iter()
            .map(|c| c.last().map_or(0.0, |p| p.eval_return_mean))
            .collect::<Vec<_>>(),
        started.elapsed().as_secs_f64()
    );
    Ok(curves)
}

/// How well the values follow time along the expert's path on the unseen levels.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct AlongExpert {
    /// The mean Spearman correlation, an undefined one counted as 0.
    pub mean: f64,
    pub per_level: Vec<Option<f64>>,
}

/// The platformer's PVO figures: `summary.json`'s `platformer.pvo` object.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct PlatformerPvoFigures {
    pub value_spearman: AlongExpert,
    /// Per method (`sparse`, `shaping`, ...), its return figures.
    #[serde(flatten)]
    pub methods: BTreeMap<String, ReturnFigures>,
}

/// Trains the value network, runs every method on every unseen level of `game`'s kind in
/// `split` (level `i` with `split`'s seed `i`), draws the return curves into
/// `out/platformer/pvo_return.png` and returns the figures.
pub fn run(
    experiment: &PlatformerPvoExperiment,
    game: &PlatformerConfig,
    split: EvalSplit,
    workers: usize,
    ctx: &mut RunContext,
) -> Result<PlatformerPvoFigures> {
    let units = UnitStore::open(ctx.out.join("platformer/units"), ctx, experiment)?;
    let (out, device, report) = ctx.parts();
    let prepared = prepare(experiment, game, split, out, &units, device)?;
    let finished = parallel_map(&runs(experiment), workers, |&(method, level)| {
        dqn_run(
            experiment,
            &prepared,
            method,
            level,
            split.seed(level),
            device,
        )
    })?;
    summarize(experiment, &prepared, &finished, out, report)
}

/// The figures, the report's section and `out/platformer/pvo_return.png`, from
/// the curves of [`runs`] in their order.
pub fn summarize(
    experiment: &PlatformerPvoExperiment,
    prepared: &PvoPreparation,
    finished: &[Vec<CurvePoint>],
    out: &Path,
    report: &mut Report,
) -> Result<PlatformerPvoFigures> {
    let along_expert = &prepared.along_expert;
    let mut methods = BTreeMap::new();
    let value_spearman = mean_rho(along_expert.iter().copied());
    let (mut curves, mut rows) = (Vec::new(), Vec::new());
    let made = runs(experiment);
    for &method in &experiment.methods {
        let runs: Vec<Vec<CurvePoint>> = made
            .iter()
            .zip(finished)
            .filter(|((m, _), _)| *m == method)
            .map(|(_, run)| run.clone())
            .collect();
        let figures = ReturnFigures::of(&runs);
        rows.push(vec![
            method.name().to_string(),
            crate::experiments::report::cell(figures.final_return),
            format!("{:.2}", figures.mean_return),
        ]);
        curves.push(Curve {
            label: method.name().into(),
            points: mean_curve(&runs),
        });
        methods.insert(method.name().to_string(), figures);
    }
    let figure = "platformer/pvo_return.png";
    learning_curves(
        &out.join(figure),
        "DQN on unseen easy platformer levels",
        "environment steps",
        "evaluation return (10 for the coin)",
        &curves,
        &[],
    )?;
    report.heading(3, "PVO on unseen platformer levels (Fig. 23)");
    report.paragraph(&format!(
        "The value network learned from {} expert episodes on as many training levels (those \
         that reached the coin); {} seeds per method, each on its own unseen easy level, {} \
         environment steps, evaluated every {} steps on {} episodes with {:.0}% random actions. \
         Along the optimal expert's path on those unseen levels the values follow time with a \
         Spearman correlation of {value_spearman:.3} (per level {}).",
        prepared.demo_episodes,
        experiment.seeds,
        experiment.dqn.total_env_steps,
        experiment.dqn.eval_every,
        experiment.dqn.eval_episodes,
        100.0 * experiment.dqn.eval_exploration,
        along_expert
            .iter()
            .map(|r| r.map_or("undefined".into(), |r| format!("{r:.2}")))
            .collect::<Vec<_>>()
            .join(" / ")
    ));
    report.table(&["DQN", "final return", "mean return over the run"], &rows);
    report.figure("Evaluation return on unseen levels (Fig. 23)", figure);
    Ok(PlatformerPvoFigures {
        value_spearman: AlongExpert {
            mean: value_spearman,
            per_level: along_expert.clone(),
        },
        methods,
    })
}

/// How well `value` follows time along the optimal expert's path on each of the first `levels`
/// levels of `unseen` (reset seed `i` plays level `i`, as the DQN runs do): Spearman's rho of
/// each path's values against the frame index. It tells a shaping signal from noise.
fn values_along_expert(
    value: &ValueNetwork,
    unseen: &PlatformerConfig,
    levels: usize,
    device: &Device,
) -> Result<Vec<Option<f64>>> {
    let mut env = Platformer::new(unseen.clone())?;
    let paths =
        record_platformer_demonstrations(&mut env, levels, PlatformerExpertOptions::OPTIMAL, 0)?;
    let scored = videos_values(value, &paths, device)?;
    Ok(scored.iter().map(|path| path.spearman).collect())
}

/// The optimal expert once on each of `levels` easy training levels, keeping the episodes that
/// reached the coin (a value's targets count the steps left to the goal).
fn successful_demonstrations(levels: usize, game: &PlatformerConfig) -> Result<Demonstrations> {
    let mut env = Platformer::new(PlatformerConfig {
        split: LevelSplit::Train,
        levels: levels as u64,
        ..game.clone()
    })?;
    let mut demos =
        record_platformer_demonstrations(&mut env, levels, PlatformerExpertOptions::OPTIMAL, 0)?;
    demos
        .episodes
        .retain(|e| e.episode_return == Some(COIN_REWARD));
    if demos.episodes.is_empty() {
        return Err(crate::Error::Config(
            "the expert reached the coin on none of the value network's levels".into(),
        ));
    }
    Ok(demos)
}
