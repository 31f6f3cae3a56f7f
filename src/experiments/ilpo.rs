//! Chapter 7's experiments: ILPO against BCO, BC, the demonstrations and a random policy on
//! CartPole-v1 and Acrobot-v1, from a noisy (25% random actions) and a near-optimal expert
//! (Fig. 26), and the |Z| sweep (Fig. 27).

use super::estimates;
use super::plan::PlannedUnit;
use super::report::cell;
use super::split::EvalSplit;
use super::units::UnitStore;
use super::{Report, RunContext, final_mean, final_returns, mean_curve, parallel_map};
use crate::data::{Demonstrations, dataset_dir, record_demonstrations};
use crate::dqn::{DqnConfig, DqnTrainer, EnvReward, MaxTargetQ, build_network};
use crate::figures::plot::{Curve, Reference, bars, learning_curves};
use crate::imitation::bc::{BcConfig, train_bc};
use crate::imitation::bco::{BcoConfig, train_bco};
use crate::imitation::bco_lockstep::train_bco_lockstep;
use crate::imitation::ilpo::{
    IlpoConfig, LatentUsage, latent_network, latent_usage, remap_actions, remap_actions_lockstep,
    train_latent_policy,
};
use crate::io::csv_table::write_csv;
use crate::rl::evaluation::{CurvePoint, evaluate};
use crate::rl::policy::{Greedy, RandomPolicy};
use crate::stats::named_seed_figures;
use crate::train::learner::{Dashboard, StepProgress, TrainingPlan, last_checkpoint_epoch};
use crate::{Error, Result};
use burn::prelude::*;
use perceptual_goals_envs::{Env, make};
use perceptual_goals_models::{LatentPolicyNetwork, QNetwork};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The scale of a run.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IlpoExperiment {
    pub envs: Vec<String>,
    /// `(name, share of random actions)` of each demonstration regime.
    pub regimes: Vec<(String, f64)>,
    /// Seeds of ILPO and BCO per environment and regime.
    pub seeds: usize,
    /// |Z| values of the sweep (noisy regime) and seeds per value.
    pub sweep_latents: Vec<usize>,
    pub sweep_seeds: usize,
    /// Step-1 epochs of the sweep's networks (`None`: `ilpo.epochs`). |Z| = |A| reuses the main
    /// runs, trained `ilpo.epochs`.
    #[serde(default)]
    pub sweep_epochs: Option<usize>,
    /// Step-1 epochs of an environment's main runs where they differ from `ilpo.epochs`.
    #[serde(default)]
    pub env_epochs: BTreeMap<String, usize>,
    /// Demonstration transitions recorded per regime.
    pub demo_transitions: usize,
    /// Episodes behind the BC and random reference lines.
    pub reference_episodes: usize,
    pub ilpo: IlpoConfig,
    pub bco: BcoConfig,
    pub bc: BcConfig,
    /// Threads running seeds side by side.
    pub workers: usize,
    /// Training budget of the DQN experts (`None`: each environment's default).
    pub expert_env_steps: Option<usize>,
    /// One step-1 latent policy network per environment, regime and |Z|, shared by every
    /// seed's remapping, as the dissertation's code ran it (one network trained 1000 epochs,
    /// then 100 remapping runs); otherwise each seed trains its own.
    pub shared_latent_policy: bool,
    /// The first seed of the ILPO and BCO runs: run `i` of a setting takes `seed + i` (the
    /// experts and demonstrations stay the same).
    pub seed: u64,
    /// The split the figures are reported on. The tasks are fixed, so the split is in the
    /// seeds: on the test split every seed (the experts', the demonstrations', BC's, the
    /// reference lines' and every run's) is its validation value plus
    /// [`super::split::TEST_SEED_OFFSET`].
    #[serde(default)]
    pub split: EvalSplit,
    /// The seeds of each setting's BCO runs, and of each setting's and |Z|'s remappings, train
    /// in lockstep, as one batched computation ([`train_bco_lockstep`],
    /// [`remap_actions_lockstep`]); each seed's run is the one it has alone.
    #[serde(default)]
    pub lockstep: bool,
}

impl IlpoExperiment {
    /// `--quick`: the full run's protocol at a smaller scale: 5 seeds (1 per |Z| of the sweep),
    /// each training its own latent policy network 100 epochs (the reference code's later
    /// scripts) before its remapping; BCO 3000 gradient steps per iteration, BC 100 epochs.
    /// One network shared by the 5 seeds let a single step-1 draw decide a whole setting: at
    /// 25 epochs networks' means over t = 100..1000 spread from -90 to -107 on noisy Acrobot,
    /// and 100 epochs lifted five networks from -99.3 to -97.0 (noisy) and from -99.3 to -98.1
    /// (near-optimal) (docs/notes/ilpo-reference.md, "A network per seed, 100 epochs").
    pub fn quick() -> Self {
        Self {
            seeds: 5,
            sweep_seeds: 1,
            ilpo: IlpoConfig {
                epochs: 100,
                ..Self::full().ilpo
            },
            bco: BcoConfig::default(),
            bc: BcConfig::default(),
            shared_latent_policy: false,
            ..Self::full()
        }
    }

    /// The dissertation's scale and protocol: one latent policy network per setting trained
    /// 1000 epochs, 50 remapping seeds (5 per |Z|), 50,000 demonstration transitions; BCO
    /// 10,000 gradient steps per iteration and BC 1000 epochs (A.4.1.2-3).
    pub fn full() -> Self {
        Self {
            envs: vec!["cartpole".into(), "acrobot".into()],
            regimes: vec![("noisy".into(), 0.25), ("optimal".into(), 0.0)],
            seeds: 50,
            sweep_latents: vec![1, 2, 3, 4, 6],
            sweep_seeds: 5,
            sweep_epochs: None,
            env_epochs: BTreeMap::new(),
            demo_transitions: 50_000,
            reference_episodes: 50,
            ilpo: IlpoConfig {
                epochs: 1000,
                // Fresh start states at every evaluation point, as the dissertation's code
                // evaluated: the same ten starts at every point correlate a run's whole curve
                // (docs/notes/ilpo-reference.md, row 30).
                eval_fresh_starts: true,
                // Every transition trains step 1, as in the dissertation's code: holding out the
                // last 10% of episodes cost 25-epoch networks 4 on noisy Acrobot and 8 on
                // near-optimal (10 and 5 networks, docs/notes/ilpo-reference.md, row 15).
                validation_share: 0.0,
                ..IlpoConfig::default()
            },
            bco: BcoConfig {
                gradient_steps: 10_000,
                ..BcoConfig::default()
            },
            bc: BcConfig {
                epochs: 1000,
                ..BcConfig::default()
            },
            workers: std::thread::available_parallelism().map_or(1, |n| n.get()),
            expert_env_steps: None,
            shared_latent_policy: true,
            seed: 0,
            split: EvalSplit::default(),
            lockstep: false,
        }
    }

    /// The seed of run 0 of every setting, on the reported split.
    fn first_seed(&self) -> u64 {
        self.split.seed(self.seed)
    }
}

/// One ILPO run: the curve over remapping steps, how the latents were used, and the wall time
/// per epoch of the step-1 training it used.
struct IlpoRun {
    curve: Vec<CurvePoint>,
    usage: LatentUsage,
    step1_seconds_per_epoch: f64,
}

fn silent_plan(dir: &Path, epochs: usize) -> TrainingPlan {
    TrainingPlan {
        dir: dir.to_path_buf(),
        epochs,
        dashboard: Dashboard::Silent,
        checkpoints: false,
        resume: false,
    }
}

fn env_factory(name: &str) -> impl Fn() -> Box<dyn Env> + Sync + '_ {
    move || make(name).expect("the environment was made once already")
}

/// A DQN expert's network with the environment's default configuration, trained with `seed`
/// to its solved return (CartPole: to its maximum).
fn train_expert(
    env_name: &str,
    env_steps: Option<usize>,
    seed: u64,
    device: &Device,
) -> Result<QNetwork> {
    let make_env = env_factory(env_name);
    let mut env = make_env();
    let spec = env.spec();
    let mut config = DqnConfig::for_env(env_name)?;
    // CartPole's solved line (475 over 20 episodes) admits experts that fall over as soon as
    // random actions push them off their path: 77 against 487 for noisy demonstrations of an
    // expert trained on to the maximum, 500, which costs about 50% more env steps.
    if env_name == "cartpole" {
        config.stop_at_return = Some(500.0);
    }
    if let Some(steps) = env_steps {
        config.total_env_steps = steps;
        config.eval_every = config.eval_every.min(steps);
    }
    let mut trainer = DqnTrainer::new(config, spec.clone(), seed, device)?;
    let outcome = trainer.run(
        env.as_mut(),
        &make_env,
        &mut EnvReward,
        &MaxTargetQ,
        &mut (),
    )?;
    let (point, network) = outcome
        .best
        .ok_or_else(|| Error::Model("the expert was never evaluated".into()))?;
    println!(
        "  expert for {env_name}: greedy return {:.1} after {} env steps",
        point.eval_return_mean, point.env_steps
    );
    Ok(network)
}

/// An untrained network of the expert's configuration, to load a kept expert into.
fn fresh_expert(env_name: &str, device: &Device) -> Result<QNetwork> {
    let spec = make(env_name)?.spec();
    build_network(&DqnConfig::for_env(env_name)?.network, &spec, device)
}

/// A regime's demonstrations: `demo_transitions` or more from `expert` with `share` random
/// actions, saved into `dir/demos`. The same expert gives the same demonstrations.
fn record_regime(
    experiment: &IlpoExperiment,
    env_name: &str,
    expert: &QNetwork,
    share: f64,
    dir: &Path,
    device: &Device,
) -> Result<Demonstrations> {
    let mut env = make(env_name)?;
    let mut policy = Greedy::new(expert, env.spec().observation, device);
    let demos = record_demonstrations(
        env.as_mut(),
        &mut policy,
        1,
        experiment.demo_transitions,
        share,
        experiment.split.seed(1),
    )?;
    dataset_dir::save(
        &demos,
        &dir.join("demos"),
        json!({"policy": "dqn expert", "random_action_share": share}),
    )?;
    Ok(demos)
}

/// A trained step-1 network, how it uses its latents on the demonstrations, and its training's
/// wall time per epoch.
struct LatentModel {
    network: LatentPolicyNetwork,
    usage: LatentUsage,
    seconds_per_epoch: f64,
}

/// Trains step 1 on `setting`'s demonstrations without their actions; the actions only score
/// the latents afterwards. The Learner checkpoints every epoch in `scratch`, and with `resume`
/// continues from the last checkpoint there (a training a run before left unfinished).
fn train_latent_model(
    setting: &Setting,
    config: &IlpoConfig,
    seed: u64,
    scratch: &Path,
    resume: bool,
    device: &Device,
) -> Result<LatentModel> {
    let actions = make(&setting.env_name)?.spec().num_actions();
    // Epochs a run before finished, which this one does not time.
    let done = if resume {
        last_checkpoint_epoch(scratch).unwrap_or(0)
    } else {
        0
    };
    let began = std::time::Instant::now();
    let plan = TrainingPlan {
        checkpoints: true,
        resume,
        ..silent_plan(scratch, config.epochs)
    };
    let network = train_latent_policy(&setting.observed, actions, config, &plan, seed, device)?;
    let seconds_per_epoch =
        began.elapsed().as_secs_f64() / config.epochs.saturating_sub(done).max(1) as f64;
    let usage = latent_usage(&network, &setting.recorded, device);
    Ok(LatentModel {
        network,
        usage,
        seconds_per_epoch,
    })
}

/// Step 2 of ILPO runs of one setting on their trained latent policy networks: each run's
/// curve (several runs: in lockstep).
fn remap_runs(
    models: &[LatentModel],
    runs: &[(IlpoRunKey, usize)],
    env_name: &str,
    config: &IlpoConfig,
    device: &Device,
) -> Result<Vec<Vec<CurvePoint>>> {
    let make_env = env_factory(env_name);
    let mut envs: Vec<Box<dyn Env>> = runs.iter().map(|_| make_env()).collect();
    let progress = &mut StepProgress::silent();
    let outcomes = if let [(run, model)] = runs[..] {
        vec![remap_actions(
            &models[model].network,
            envs[0].as_mut(),
            &make_env,
            config,
            run.seed,
            device,
            progress,
        )?]
    } else {
        let latents: Vec<&LatentPolicyNetwork> =
            runs.iter().map(|&(_, m)| &models[m].network).collect();
        let seeds: Vec<u64> = runs.iter().map(|(run, _)| run.seed).collect();
        remap_actions_lockstep(
            &latents, &mut envs, &make_env, config, &seeds, device, progress,
        )?
    };
    Ok(outcomes.into_iter().map(|outcome| outcome.curve).collect())
}

/// Every run's curve as CSV rows `method,seed,env_steps,eval_return_mean,eval_return_std`.
fn write_curves(path: &Path, methods: &[(&str, &[Vec<CurvePoint>])]) -> Result<()> {
    let rows = methods.iter().flat_map(|(method, runs)| {
        runs.iter().enumerate().flat_map(move |(seed, run)| {
            run.iter().map(move |p| {
                [
                    method.to_string(),
                    seed.to_string(),
                    p.env_steps.to_string(),
                    p.eval_return_mean.to_string(),
                    p.eval_return_std.to_string(),
                ]
            })
        })
    });
    let header = [
        "method",
        "seed",
        "env_steps",
        "eval_return_mean",
        "eval_return_std",
    ];
    write_csv(path, &header, rows)
}

fn curve_of(label: &str, runs: &[Vec<CurvePoint>]) -> Curve {
    Curve {
        label: label.into(),
        points: mean_curve(runs),
    }
}

/// One environment and demonstration regime, ready for the ILPO and BCO runs.
struct Setting {
    env_name: String,
    regime: String,
    dir: PathBuf,
    /// The demonstrations without their actions (what ILPO and BCO see).
    observed: Demonstrations,
    /// The demonstrations with their actions, which score how ILPO's latents match them.
    recorded: Demonstrations,
    /// The expert's own greedy return (the demonstrations add random actions to it).
    expert: f64,
    demo: f64,
    bc: f64,
    random: f64,
}

/// A regime's reference lines, recorded with its demonstrations as one unit.
#[derive(Serialize, Deserialize)]
struct References {
    regime: String,
    expert: f64,
    demo: f64,
    bc: f64,
    random: f64,
}

/// The unit of `env_name`'s expert, demonstrations and reference lines.
fn references_unit(env_name: &str) -> String {
    format!("{env_name}_references")
}

/// [`prepare`], or what it recorded for `env_name` before: the expert, the reference lines and
/// the demonstrations, recorded again from the expert where they are not on disk (a full run
/// commits the expert, not its demonstrations).
fn prepare_once(
    experiment: &IlpoExperiment,
    env_name: &str,
    root: &Path,
    units: &UnitStore,
    device: &Device,
) -> Result<Vec<Setting>> {
    let id = references_unit(env_name);
    let fresh = fresh_expert(env_name, device)?;
    if let Some((recorded, expert)) =
        units.finished_with_network::<Vec<References>, _>(&id, fresh)?
    {
        return recorded
            .into_iter()
            .map(|r| {
                let dir = root.join("ilpo").join(env_name).join(&r.regime);
                let demos = kept_demonstrations(experiment, env_name, &r, &dir, &expert, device)?;
                Ok(Setting {
                    env_name: env_name.to_string(),
                    regime: r.regime,
                    dir,
                    observed: demos.without_actions(),
                    recorded: demos,
                    expert: r.expert,
                    demo: r.demo,
                    bc: r.bc,
                    random: r.random,
                })
            })
            .collect();
    }
    let started = units.begin(&id)?;
    let (settings, expert) = prepare(experiment, env_name, root, device)?;
    let references: Vec<References> = settings
        .iter()
        .map(|s| References {
            regime: s.regime.clone(),
            expert: s.expert,
            demo: s.demo,
            bc: s.bc,
            random: s.random,
        })
        .collect();
    units.record_with_network(started, &references, &expert)?;
    Ok(settings)
}

/// A kept regime's demonstrations: those in `dir/demos`, or else the ones `expert` records
/// again, which must have the mean return the unit recorded.
fn kept_demonstrations(
    experiment: &IlpoExperiment,
    env_name: &str,
    references: &References,
    dir: &Path,
    expert: &QNetwork,
    device: &Device,
) -> Result<Demonstrations> {
    if dir.join("demos").exists() {
        return dataset_dir::load_with_actions(&dir.join("demos"));
    }
    let share = experiment
        .regimes
        .iter()
        .find(|(regime, _)| *regime == references.regime)
        .map(|(_, share)| *share)
        .ok_or_else(|| {
            Error::Config(format!(
                "{env_name}'s references name regime {}, which the settings do not",
                references.regime
            ))
        })?;
    let demos = record_regime(experiment, env_name, expert, share, dir, device)?;
    let demo = demos.mean_return();
    if demo != Some(references.demo) {
        return Err(Error::data(
            dir.join("demos"),
            format!(
                "recorded again from the kept expert, the demonstrations' mean return is {demo:?}, \
                 not the {} recorded with them: the expert or the environment changed",
                references.demo
            ),
        ));
    }
    println!(
        "  {env_name} {}: demonstrations recorded again from the kept expert",
        references.regime
    );
    Ok(demos)
}

/// Trains the environment's expert, records each regime's demonstrations and measures the
/// demonstration, BC and random reference lines; returns them with the expert.
fn prepare(
    experiment: &IlpoExperiment,
    env_name: &str,
    root: &Path,
    device: &Device,
) -> Result<(Vec<Setting>, QNetwork)> {
    // The fixed seeds of the validation split, moved with it.
    let seed = |validation_seed| experiment.split.seed(validation_seed);
    let network = train_expert(env_name, experiment.expert_env_steps, seed(0), device)?;
    let make_env = env_factory(env_name);
    let mut expert = Greedy::new(&network, make_env().spec().observation, device);
    let expert_return = evaluate(
        &make_env,
        &mut expert,
        experiment.reference_episodes,
        seed(0),
    )
    .mean();
    let spec = make_env().spec();
    let mut settings = Vec::new();
    for (regime, share) in &experiment.regimes {
        let dir = root.join("ilpo").join(env_name).join(regime);
        let demos = record_regime(experiment, env_name, &network, *share, &dir, device)?;
        let demo = demos
            .mean_return()
            .expect("recorded episodes carry returns");
        let bc_policy = train_bc(
            &demos,
            spec.num_actions(),
            &experiment.bc,
            &silent_plan(&dir.join("bc"), experiment.bc.epochs),
            seed(0),
            device,
        )?;
        let bc = evaluate(
            &make_env,
            &mut Greedy::new(&bc_policy, spec.observation, device),
            experiment.reference_episodes,
            seed(0),
        )
        .mean();
        let mut random_policy = RandomPolicy {
            num_actions: spec.num_actions(),
            rng: rand::rngs::StdRng::seed_from_u64(seed(0)),
        };
        let random = evaluate(
            &make_env,
            &mut random_policy,
            experiment.reference_episodes,
            seed(0),
        )
        .mean();
        settings.push(Setting {
            env_name: env_name.to_string(),
            regime: regime.clone(),
            dir,
            observed: demos.without_actions(),
            recorded: demos,
            expert: expert_return,
            demo,
            bc,
            random,
        });
    }
    Ok((settings, network))
}

/// One ILPO run, and the step-1 training it uses: `latents: None` is the main configuration's
/// |Z|, `Some(z)` a sweep value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct IlpoRunKey {
    setting: usize,
    latents: Option<usize>,
    seed: u64,
}

impl IlpoRunKey {
    /// The unit id of this run's step-1 network (`step1`) or its remapping (`ilpo`).
    fn unit(&self, what: &str, env_name: &str) -> String {
        let latents = self.latents.map_or("main".to_string(), |z| format!("z{z}"));
        format!(
            "{env_name}_{what}_setting{}_{latents}_seed{}",
            self.setting, self.seed
        )
    }
}

/// What a step-1 unit records beside its network.
#[derive(Serialize, Deserialize)]
struct LatentModelRecord {
    usage: LatentUsage,
    seconds_per_epoch: f64,
}

/// A run of the second stage of an environment's pool.
enum Job {
    /// Step 2 of ILPO runs of one setting and |Z|, each with its latent model (an index into
    /// the first stage's results): one run, or the setting's seeds in lockstep.
    Ilpo { runs: Vec<(IlpoRunKey, usize)> },
    /// BCO runs of one setting: one seed, or every seed of the setting in lockstep.
    Bco { setting: usize, seeds: Vec<u64> },
}

enum JobResult {
    /// A run per run of the job.
    Ilpo(Vec<IlpoRun>),
    /// A curve per seed of the job.
    Bco(Vec<Vec<CurvePoint>>),
}

/// Every ILPO run of an environment's settings as `(setting, latents, seed)`: the main
/// configuration on each regime, and the |Z| sweep on the first one (|Z| = |A| reuses the main
/// runs where it can).
fn ilpo_runs(experiment: &IlpoExperiment, num_actions: usize, settings: usize) -> Vec<IlpoRunKey> {
    let mut runs: Vec<IlpoRunKey> = (0..settings)
        .flat_map(|setting| {
            (0..experiment.seeds as u64).map(move |i| IlpoRunKey {
                setting,
                latents: None,
                seed: experiment.first_seed() + i,
            })
        })
        .collect();
    let default_latents = experiment.ilpo.num_latents.unwrap_or(num_actions);
    for &z in &experiment.sweep_latents {
        if z != default_latents || experiment.sweep_seeds > experiment.seeds {
            runs.extend((0..experiment.sweep_seeds as u64).map(|i| IlpoRunKey {
                setting: 0,
                latents: Some(z),
                seed: experiment.first_seed() + i,
            }));
        }
    }
    runs
}

/// The step-1 training a run uses: its own, or its setting's shared one (the first seed's).
fn latent_job_of(experiment: &IlpoExperiment, run: IlpoRunKey) -> IlpoRunKey {
    if experiment.shared_latent_policy {
        IlpoRunKey {
            seed: experiment.first_seed(),
            ..run
        }
    } else {
        run
    }
}

impl IlpoExperiment {
    /// Step-1 epochs of `env_name`'s main runs.
    fn main_epochs(&self, env_name: &str) -> usize {
        self.env_epochs
            .get(env_name)
            .copied()
            .unwrap_or(self.ilpo.epochs)
    }
}

fn ilpo_config(experiment: &IlpoExperiment, env_name: &str, latents: Option<usize>) -> IlpoConfig {
    let epochs = match latents {
        Some(_) => experiment.sweep_epochs.unwrap_or(experiment.ilpo.epochs),
        None => experiment.main_epochs(env_name),
    };
    IlpoConfig {
        num_latents: latents.or(experiment.ilpo.num_latents),
        epochs,
        ..experiment.ilpo.clone()
    }
}

/// Runs an environment's ILPO and BCO runs on `experiment.workers` threads in two stages: every
/// step-1 training, then every remapping and BCO run, each stage longest jobs first.
fn run_pool(
    experiment: &IlpoExperiment,
    settings: &[Setting],
    num_actions: usize,
    units: &UnitStore,
    device: &Device,
) -> Result<(Vec<Job>, Vec<JobResult>)> {
    let runs = ilpo_runs(experiment, num_actions, settings.len());
    let mut latent_jobs: Vec<IlpoRunKey> = Vec::new();
    for run in &runs {
        let job = latent_job_of(experiment, *run);
        if !latent_jobs.contains(&job) {
            latent_jobs.push(job);
        }
    }
    let models = parallel_map(&latent_jobs, experiment.workers, |job| {
        let s = &settings[job.setting];
        // Each training clears and uses its own scratch directory for the Learner's logs.
        let scratch = match job.latents {
            None => format!("scratch/ilpo_{}", job.seed),
            Some(z) => format!("scratch/sweep_{z}_{}", job.seed),
        };
        let config = ilpo_config(experiment, &s.env_name, job.latents);
        let id = job.unit("step1", &s.env_name);
        let fresh = latent_network(s.observed.space, num_actions, &config)?.init(device);
        if let Some((record, network)) =
            units.finished_with_network::<LatentModelRecord, _>(&id, fresh)?
        {
            return Ok(LatentModel {
                network,
                usage: record.usage,
                seconds_per_epoch: record.seconds_per_epoch,
            });
        }
        let started = units.begin(&id)?;
        let model = train_latent_model(
            s,
            &config,
            job.seed,
            &s.dir.join(scratch),
            units.reuses(),
            device,
        )?;
        let record = LatentModelRecord {
            usage: model.usage.clone(),
            seconds_per_epoch: model.seconds_per_epoch,
        };
        units.record_with_network(started, &record, &model.network)?;
        Ok(model)
    })?;
    let with_model = |run: &IlpoRunKey| {
        let model = latent_jobs
            .iter()
            .position(|j| *j == latent_job_of(experiment, *run))
            .expect("every run's step-1 job was listed");
        (*run, model)
    };
    let mut jobs: Vec<Job> = Vec::new();
    if experiment.lockstep {
        // One job per setting and |Z|: its seeds in lockstep.
        for run in &runs {
            let group = jobs.iter_mut().find_map(|job| match job {
                Job::Ilpo { runs }
                    if runs[0].0.setting == run.setting && runs[0].0.latents == run.latents =>
                {
                    Some(runs)
                }
                _ => None,
            });
            match group {
                Some(group) => group.push(with_model(run)),
                None => jobs.push(Job::Ilpo {
                    runs: vec![with_model(run)],
                }),
            }
        }
    } else {
        jobs.extend(runs.iter().map(|run| Job::Ilpo {
            runs: vec![with_model(run)],
        }));
    }
    for setting in 0..settings.len() {
        let seeds = (0..experiment.seeds as u64).map(|i| experiment.first_seed() + i);
        if experiment.lockstep {
            jobs.push(Job::Bco {
                setting,
                seeds: seeds.collect(),
            });
        } else {
            jobs.extend(seeds.map(|seed| Job::Bco {
                setting,
                seeds: vec![seed],
            }));
        }
    }
    // BCO first: each BCO run is longer than one remapping.
    jobs.sort_by_key(|job| matches!(job, Job::Ilpo { .. }));
    let results = parallel_map(&jobs, experiment.workers, |job| match job {
        Job::Ilpo { runs } => {
            let (first, _) = runs[0];
            let s = &settings[first.setting];
            let config = ilpo_config(experiment, &s.env_name, first.latents);
            let ids: Vec<String> = runs
                .iter()
                .map(|(run, _)| run.unit("ilpo", &s.env_name))
                .collect();
            let curves = units.once_together(&ids, |missing| {
                let group: Vec<(IlpoRunKey, usize)> = missing.iter().map(|&i| runs[i]).collect();
                remap_runs(&models, &group, &s.env_name, &config, device)
            })?;
            Ok(JobResult::Ilpo(
                runs.iter()
                    .zip(curves)
                    .map(|(&(_, model), curve)| IlpoRun {
                        curve,
                        usage: models[model].usage.clone(),
                        step1_seconds_per_epoch: models[model].seconds_per_epoch,
                    })
                    .collect(),
            ))
        }
        Job::Bco { setting, seeds } => {
            let s = &settings[*setting];
            let ids: Vec<String> = seeds
                .iter()
                .map(|&seed| bco_unit(&s.env_name, *setting, seed))
                .collect();
            let curves = units.once_together(&ids, |missing| {
                let make_env = env_factory(&s.env_name);
                let seeds: Vec<u64> = missing.iter().map(|&i| seeds[i]).collect();
                let mut envs: Vec<Box<dyn Env>> = seeds.iter().map(|_| make_env()).collect();
                let outcomes = if let [seed] = seeds[..] {
                    vec![train_bco(
                        &s.observed,
                        envs[0].as_mut(),
                        &make_env,
                        &experiment.bco,
                        seed,
                        device,
                        &mut StepProgress::silent(),
                    )?]
                } else {
                    train_bco_lockstep(
                        &s.observed,
                        &mut envs,
                        &make_env,
                        &experiment.bco,
                        &seeds,
                        device,
                        &mut StepProgress::silent(),
                    )?
                };
                Ok(outcomes.into_iter().map(|outcome| outcome.curve).collect())
            })?;
            Ok(JobResult::Bco(curves))
        }
    })?;
    Ok((jobs, results))
}

/// The unit of a BCO run.
fn bco_unit(env_name: &str, setting: usize, seed: u64) -> String {
    format!("{env_name}_bco_setting{setting}_seed{seed}")
}

/// The units of a run, in the order it runs them: each environment's expert, demonstrations
/// and reference lines (side by side), then environment by environment its step-1 networks,
/// its BCO runs and its remappings.
pub fn planned_units(experiment: &IlpoExperiment) -> Result<Vec<PlannedUnit>> {
    let regimes = experiment.regimes.len();
    let mut units: Vec<PlannedUnit> = experiment
        .envs
        .iter()
        .map(|env| {
            let bc = estimates::bc(experiment.bc.epochs, experiment.demo_transitions);
            PlannedUnit::new(
                references_unit(env),
                "ILPO expert, demonstrations, BC and reference lines",
                Vec::new(),
                estimates::dqn_expert(env) + regimes as f64 * bc,
            )
        })
        .collect();
    let bco_iterations = experiment.bco.env_steps / experiment.bco.steps_per_iteration.max(1);
    for env in &experiment.envs {
        let runs = ilpo_runs(experiment, make(env)?.spec().num_actions(), regimes);
        let references = vec![references_unit(env)];
        let mut latent_jobs: Vec<IlpoRunKey> = Vec::new();
        for run in &runs {
            let job = latent_job_of(experiment, *run);
            if !latent_jobs.contains(&job) {
                latent_jobs.push(job);
                let epochs = ilpo_config(experiment, env, job.latents).epochs;
                let seconds = estimates::ilpo_step1(epochs, experiment.demo_transitions);
                units.push(
                    PlannedUnit::new(job.unit("step1", env), "ILPO step 1, vector", references.clone(), seconds)
                        .whole("a cut training continues from its last epoch's checkpoint, but stops at no slice's end"),
                );
            }
        }
        for setting in 0..regimes {
            for i in 0..experiment.seeds as u64 {
                let seconds = estimates::bco(experiment.bco.gradient_steps, bco_iterations);
                let id = bco_unit(env, setting, experiment.first_seed() + i);
                units.push(PlannedUnit::new(
                    id,
                    "BCO run, vector",
                    references.clone(),
                    seconds,
                ));
            }
        }
        for run in &runs {
            let step1 = latent_job_of(experiment, *run).unit("step1", env);
            let seconds = estimates::ilpo_remap(experiment.ilpo.remap_env_steps);
            units.push(PlannedUnit::new(
                run.unit("ilpo", env),
                "ILPO remapping, vector",
                vec![step1],
                seconds,
            ));
        }
    }
    Ok(units)
}

/// One regime's latent-usage histograms, curves (`curves.csv`) and return figure.
fn plot_setting(
    root: &Path,
    setting: &Setting,
    ilpo_runs: &[&IlpoRun],
    ilpo_curves: &[Vec<CurvePoint>],
    bco_runs: &[Vec<CurvePoint>],
    report: &mut Report,
) -> Result<()> {
    let (env_name, regime, dir) = (&setting.env_name, &setting.regime, &setting.dir);
    for (seed, run) in ilpo_runs.iter().enumerate() {
        bars(
            &dir.join(format!("latent_usage_seed{seed}.png")),
            &format!("ILPO latent usage, {env_name} {regime}, seed {seed}"),
            "latent z",
            "share of demonstration transitions",
            &run.usage.closest,
        )?;
    }
    write_curves(
        &dir.join("curves.csv"),
        &[("ilpo", ilpo_curves), ("bco", bco_runs)],
    )?;
    let figure = format!("ilpo/{env_name}/{regime}/returns.png");
    let reference = |label: &str, value: f64| Reference {
        label: label.into(),
        value,
    };
    learning_curves(
        &root.join(&figure),
        &format!("{env_name}, {regime} demonstrations"),
        "environment steps",
        "greedy return",
        &[curve_of("ILPO", ilpo_curves), curve_of("BCO", bco_runs)],
        &[
            reference("expert", setting.expert),
            reference("demonstrations", setting.demo),
            reference("BC", setting.bc),
            reference("random", setting.random),
        ],
    )?;
    report.figure(
        &format!("{env_name}, {regime} demonstrations: greedy return over env steps (Fig. 26)"),
        &figure,
    );
    Ok(())
}

/// One regime's figures (`summary.json`'s `ilpo.<env>.<regime>`): ILPO's and BCO's final
/// greedy returns (means over seeds, `None` without evaluations) against the reference lines,
/// and the settings they were measured with.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RegimeFigures {
    pub ilpo: Option<f64>,
    /// ILPO's mean curve averaged over t = 100..1000: the remapping's level, not one point.
    pub ilpo_mean_100_1000: Option<f64>,
    /// The highest point of ILPO's mean curve.
    pub ilpo_best_mean: Option<f64>,
    pub bco: Option<f64>,
    pub bc: f64,
    /// The expert's greedy return, its demonstrations' mean return, a random policy's.
    pub expert: f64,
    pub demo: f64,
    pub random: f64,
    /// Environment steps at which ILPO's mean curve first reaches the demonstrations.
    pub steps_to_demo: Option<usize>,
    pub remap_env_steps: usize,
    pub bco_gradient_steps_per_iteration: usize,
    pub step1_epochs: usize,
    pub step1_seconds_per_epoch: Option<f64>,
    /// Each seed's latent usage on the demonstrations.
    pub latent_usage: Vec<LatentUsage>,
    /// Seed by seed, with their intervals.
    #[serde(flatten)]
    pub seeds: RegimeSeeds,
}

named_seed_figures!(
    /// One regime's figures seed by seed.
    RegimeSeeds {
        /// Each method's final greedy return.
        ilpo,
        bco,
        /// ILPO's curve averaged over t = 100..1000.
        ilpo_mean_100_1000,
        /// Each method's curve averaged over its points from t = 0 to 1000: the area under it.
        ilpo_auc_0_1000,
        bco_auc_0_1000,
    }
);

/// One environment's figures (`summary.json`'s `ilpo.<env>`): each regime's, by name, and the
/// |Z| sweep's final mean return per number of latents.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnvFigures {
    #[serde(flatten)]
    pub regimes: BTreeMap<String, RegimeFigures>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub latent_sweep: Option<BTreeMap<String, Option<f64>>>,
}

/// The chapter's figures (`summary.json`'s `ilpo`): the split they come from, and each
/// environment's by name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IlpoSummary {
    pub split: EvalSplit,
    #[serde(flatten)]
    pub envs: BTreeMap<String, EnvFigures>,
}

/// Writes one regime's curves, figures and latent-usage histograms; returns its report row
/// and figures.
fn write_setting(
    experiment: &IlpoExperiment,
    root: &Path,
    setting: &Setting,
    ilpo_runs: &[&IlpoRun],
    bco_runs: &[Vec<CurvePoint>],
    report: &mut Report,
) -> Result<(Vec<String>, RegimeFigures)> {
    let ilpo_curves: Vec<Vec<CurvePoint>> = ilpo_runs.iter().map(|r| r.curve.clone()).collect();
    plot_setting(root, setting, ilpo_runs, &ilpo_curves, bco_runs, report)?;
    let ilpo_mean = mean_curve(&ilpo_curves);
    let steps_to_demo = ilpo_mean
        .iter()
        .find(|p| p.1 >= setting.demo)
        .map(|p| p.0 as usize);
    let best_mean = ilpo_mean.iter().map(|p| p.1).reduce(f64::max);
    // The whole remapping's level, not one noisy point: the mean curve over t = 100..1000.
    let mean_100_1000 = mean_over_100_1000(ilpo_mean.iter().map(|p| (p.0, p.1)));
    let (ilpo, bco) = (final_mean(&ilpo_curves), final_mean(bco_runs));
    // Runs sharing a step-1 network count its training once.
    let mut step1_times: Vec<f64> = ilpo_runs
        .iter()
        .map(|r| r.step1_seconds_per_epoch)
        .collect();
    step1_times.dedup();
    let step1_seconds_per_epoch = (!step1_times.is_empty())
        .then(|| step1_times.iter().sum::<f64>() / step1_times.len() as f64);
    let row = vec![
        format!("{} {}", setting.env_name, setting.regime),
        cell(ilpo),
        cell(mean_100_1000),
        cell(best_mean),
        cell(bco),
        cell(Some(setting.bc)),
        cell(Some(setting.expert)),
        cell(Some(setting.demo)),
        cell(Some(setting.random)),
        steps_to_demo.map_or("not reached".into(), |s| s.to_string()),
        step1_seconds_per_epoch.map_or("-".into(), |s| format!("{s:.2}")),
    ];
    // Each seed's own level over t = 100..1000, for the claims' intervals.
    let mean_100_1000_per_seed: Vec<f64> = ilpo_curves
        .iter()
        .filter_map(|run| mean_over_100_1000(points_of(run)))
        .collect();
    // Each seed's whole curve from t = 0 to 1000 (the area under it, Fig. 26's comparison).
    let auc_0_1000 = |runs: &[Vec<CurvePoint>]| -> Vec<f64> {
        runs.iter()
            .filter_map(|run| mean_over(points_of(run), 0.0..=1000.0))
            .collect()
    };
    let figures = RegimeFigures {
        ilpo,
        ilpo_mean_100_1000: mean_100_1000,
        ilpo_best_mean: best_mean,
        bco,
        bc: setting.bc,
        expert: setting.expert,
        demo: setting.demo,
        random: setting.random,
        steps_to_demo,
        remap_env_steps: experiment.ilpo.remap_env_steps,
        bco_gradient_steps_per_iteration: experiment.bco.gradient_steps,
        step1_epochs: experiment.main_epochs(&setting.env_name),
        step1_seconds_per_epoch,
        latent_usage: ilpo_runs.iter().map(|r| r.usage.clone()).collect(),
        seeds: RegimeSeeds {
            ilpo: final_returns(&ilpo_curves),
            bco: final_returns(bco_runs),
            ilpo_mean_100_1000: mean_100_1000_per_seed,
            ilpo_auc_0_1000: auc_0_1000(&ilpo_curves),
            bco_auc_0_1000: auc_0_1000(bco_runs),
        },
    };
    Ok((row, figures))
}

/// A run's curve as `(env_steps, return)` points.
fn points_of(run: &[CurvePoint]) -> impl Iterator<Item = (f64, f64)> + '_ {
    run.iter().map(|p| (p.env_steps as f64, p.eval_return_mean))
}

/// The mean return of a curve's `(env_steps, return)` points from t = 100 to 1000 (`None`
/// without any).
fn mean_over_100_1000(points: impl Iterator<Item = (f64, f64)>) -> Option<f64> {
    mean_over(points, 100.0..=1000.0)
}

/// The mean return of a curve's `(env_steps, return)` points with env steps in `steps`
/// (`None` without any).
fn mean_over(
    points: impl Iterator<Item = (f64, f64)>,
    steps: std::ops::RangeInclusive<f64>,
) -> Option<f64> {
    let inside: Vec<f64> = points
        .filter(|(at, _)| steps.contains(at))
        .map(|(_, value)| value)
        .collect();
    (!inside.is_empty()).then(|| inside.iter().sum::<f64>() / inside.len() as f64)
}

/// The |Z| sweep's figure and summary (final mean return per |Z|).
fn write_sweep(
    experiment: &IlpoExperiment,
    root: &Path,
    setting: &Setting,
    sweep_runs: &[(usize, &IlpoRun)],
    main_runs: &[&IlpoRun],
    report: &mut Report,
) -> Result<BTreeMap<String, Option<f64>>> {
    let mut curves = Vec::new();
    let mut sweep = BTreeMap::new();
    for &z in &experiment.sweep_latents {
        let mut runs: Vec<Vec<CurvePoint>> = sweep_runs
            .iter()
            .filter(|(jz, _)| *jz == z)
            .map(|(_, r)| r.curve.clone())
            .collect();
        if runs.is_empty() {
            runs = main_runs
                .iter()
                .take(experiment.sweep_seeds)
                .map(|r| r.curve.clone())
                .collect();
        }
        sweep.insert(z.to_string(), final_mean(&runs));
        curves.push(curve_of(&format!("|Z| = {z}"), &runs));
    }
    let env_name = &setting.env_name;
    let figure = format!("ilpo/{env_name}/latent_sweep.png");
    learning_curves(
        &root.join(&figure),
        &format!("{env_name}: number of latent actions"),
        "environment steps",
        "greedy return",
        &curves,
        &[Reference {
            label: "demonstrations".into(),
            value: setting.demo,
        }],
    )?;
    report.figure(
        &format!("{env_name}: greedy return for each number of latents |Z| (Fig. 27)"),
        &figure,
    );
    Ok(sweep)
}

/// Runs every part of the experiment under `root/ilpo` (figures linked from a report at
/// `root`); returns the chapter's figures.
/// `finished` receives the summary so far after each environment, so a crash or Ctrl-C loses
/// no finished environment.
pub fn run(
    experiment: &IlpoExperiment,
    ctx: &mut RunContext,
    finished: &mut dyn FnMut(&IlpoSummary) -> Result<()>,
) -> Result<IlpoSummary> {
    let units = UnitStore::open(ctx.out.join("ilpo").join("units"), ctx, experiment)?;
    let (root, device, report) = ctx.parts();
    let mut summary = IlpoSummary {
        split: experiment.split,
        envs: BTreeMap::new(),
    };
    report.heading(
        2,
        "ILPO: imitating latent policies from observation (chapter 7)",
    );
    report.paragraph(&format!(
        "ILPO and BCO over {} seeds, {} env steps of interaction each; demonstrations of {} transitions per regime; \
         BC, demonstration and random lines over {} episodes. Bands are 95% confidence intervals of the mean. \
         \"ILPO best\" is the highest point of ILPO's mean curve within the {} steps. ILPO's step 1: {}, {} epochs{} ({} for the |Z| sweep).",
        experiment.seeds, experiment.ilpo.remap_env_steps, experiment.demo_transitions, experiment.reference_episodes,
        experiment.ilpo.remap_env_steps,
        if experiment.shared_latent_policy {
            "one latent policy network per setting, shared by every seed's remapping (the dissertation's protocol)"
        } else {
            "each seed trains its own latent policy network"
        },
        experiment.ilpo.epochs,
        experiment
            .env_epochs
            .iter()
            .map(|(env, epochs)| format!(", {epochs} on {env}"))
            .collect::<String>(),
        experiment.sweep_epochs.unwrap_or(experiment.ilpo.epochs),
    ));
    // The experts train side by side, one environment per thread.
    let prepared = parallel_map(&experiment.envs, experiment.workers, |env_name| {
        println!("ILPO experiment on {env_name}: expert, demonstrations, BC");
        prepare_once(experiment, env_name, root, &units, device)
    })?;
    for (env_name, settings) in experiment.envs.iter().zip(prepared) {
        println!("ILPO experiment on {env_name}: ILPO and BCO runs");
        let num_actions = make(env_name)?.spec().num_actions();
        let (jobs, results) = run_pool(experiment, &settings, num_actions, &units, device)?;
        let mut env_summary = EnvFigures {
            regimes: BTreeMap::new(),
            latent_sweep: None,
        };
        let mut rows = Vec::new();
        for (index, setting) in settings.iter().enumerate() {
            let (mut main, mut sweep, mut bco) = (Vec::new(), Vec::new(), Vec::new());
            for (job, result) in jobs.iter().zip(&results) {
                match (job, result) {
                    (Job::Ilpo { runs: keys }, JobResult::Ilpo(runs))
                        if keys[0].0.setting == index =>
                    {
                        for ((key, _), run) in keys.iter().zip(runs) {
                            match key.latents {
                                None => main.push(run),
                                Some(z) => sweep.push((z, run)),
                            }
                        }
                    }
                    (Job::Bco { setting, .. }, JobResult::Bco(curves)) if *setting == index => {
                        bco.extend(curves.iter().cloned())
                    }
                    _ => {}
                }
            }
            let (row, regime_summary) =
                write_setting(experiment, root, setting, &main, &bco, report)?;
            rows.push(row);
            env_summary
                .regimes
                .insert(setting.regime.clone(), regime_summary);
            if index == 0 {
                let sweep = write_sweep(experiment, root, setting, &sweep, &main, report)?;
                env_summary.latent_sweep = Some(sweep);
            }
            let _ = std::fs::remove_dir_all(setting.dir.join("scratch"));
        }
        report.table(
            &[
                "setting",
                "ILPO",
                "ILPO, mean over t = 100..1000",
                "ILPO best",
                "BCO",
                "BC",
                "expert",
                "demonstrations",
                "random",
                "ILPO steps to demonstrations",
                "step 1 s/epoch",
            ],
            &rows,
        );
        summary.envs.insert(env_name.clone(), env_summary);
        finished(&summary)?;
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_share_a_step_1_network_per_setting_and_latents_only_when_asked() {
        let mut experiment = IlpoExperiment::quick();
        let distinct = |experiment: &IlpoExperiment| {
            let mut jobs: Vec<IlpoRunKey> = ilpo_runs(experiment, 3, 2)
                .into_iter()
                .map(|run| latent_job_of(experiment, run))
                .collect();
            jobs.dedup();
            jobs.len()
        };
        // 2 regimes x 5 seeds, and 1 seed for each of |Z| = 1, 2, 4, 6 (|Z| = 3 is the main run).
        assert_eq!(ilpo_runs(&experiment, 3, 2).len(), 14);
        assert!(
            !experiment.shared_latent_policy,
            "the quick run: a network per seed"
        );
        assert_eq!(distinct(&experiment), 14);
        experiment.shared_latent_policy = true;
        assert_eq!(distinct(&experiment), 2 + 4);
        let full = IlpoExperiment::full();
        assert!(full.shared_latent_policy, "the dissertation's protocol");
        assert_eq!(full.ilpo.epochs, 1000, "the dissertation's step-1 epochs");
        assert_eq!(
            full.bco.gradient_steps, 10_000,
            "A.4.1.3's steps per iteration"
        );
        assert_eq!(full.bc.epochs, 1000, "A.4.1.2's epochs");
        assert_eq!(ilpo_runs(&full, 3, 2).len(), 2 * 50 + 4 * 5);
    }

    #[test]
    fn test_split_runs_take_seeds_disjoint_from_the_validation_ones() {
        let on = |split| IlpoExperiment {
            split,
            ..IlpoExperiment::quick()
        };
        let seeds = |experiment: &IlpoExperiment| -> std::collections::BTreeSet<u64> {
            ilpo_runs(experiment, 3, 2).iter().map(|r| r.seed).collect()
        };
        let (validation, test) = (on(EvalSplit::Validation), on(EvalSplit::Test));
        assert_eq!(seeds(&validation), (0..5).collect(), "the tuned seeds");
        assert!(seeds(&validation).is_disjoint(&seeds(&test)));
        assert_eq!(
            test.first_seed(),
            crate::experiments::split::TEST_SEED_OFFSET
        );
    }

    /// A run small enough for a test: CartPole's noisy regime, 2 seeds, |Z| 1 and 2.
    fn tiny() -> IlpoExperiment {
        IlpoExperiment {
            envs: vec!["cartpole".into()],
            regimes: vec![("noisy".into(), 0.25)],
            seeds: 2,
            sweep_latents: vec![1, 2],
            sweep_seeds: 1,
            sweep_epochs: Some(1),
            env_epochs: BTreeMap::from([("cartpole".into(), 2)]),
            demo_transitions: 1_000,
            reference_episodes: 2,
            ilpo: IlpoConfig {
                epochs: 1,
                remap_env_steps: 100,
                eval_episodes: 2,
                ..IlpoConfig::default()
            },
            bco: BcoConfig {
                env_steps: 100,
                gradient_steps: 10,
                eval_episodes: 2,
                ..BcoConfig::default()
            },
            bc: BcConfig {
                epochs: 1,
                eval_episodes: 2,
                ..BcConfig::default()
            },
            workers: 2,
            expert_env_steps: Some(1_500),
            shared_latent_policy: false,
            seed: 0,
            split: EvalSplit::Validation,
            lockstep: false,
        }
    }

    #[test]
    fn seeds_in_lockstep_give_the_curves_of_seeds_one_by_one() {
        let device = crate::device::ndarray();
        let curves = |lockstep| {
            let experiment = IlpoExperiment { lockstep, ..tiny() };
            let root = tempfile::tempdir().unwrap();
            let mut ctx = RunContext::new(root.path(), &device);
            run(&experiment, &mut ctx, &mut |_| Ok(())).unwrap();
            let path = root.path().join("ilpo/cartpole/noisy/curves.csv");
            let curves = std::fs::read_to_string(path).unwrap();
            curves.lines().map(str::to_owned).collect::<Vec<_>>()
        };
        let one_by_one = curves(false);
        let rows = |method: &str| one_by_one.iter().filter(|l| l.starts_with(method)).count();
        assert_eq!(rows("bco,"), 2 * 2, "two seeds' evaluations at 50 and 100");
        assert_eq!(
            rows("ilpo,"),
            2 * 3,
            "two seeds' evaluations at 0, 50 and 100"
        );
        assert_eq!(curves(true), one_by_one);
    }

    #[test]
    fn a_tiny_run_writes_every_summary_key_and_figure() {
        let device = crate::device::ndarray();
        let experiment = tiny();
        let root = tempfile::tempdir().unwrap();
        let mut ctx = RunContext::new(root.path(), &device);
        let mut partial_calls = 0;
        // The figures as summary.json holds them.
        let summary = serde_json::to_value(
            run(&experiment, &mut ctx, &mut |_| {
                partial_calls += 1;
                Ok(())
            })
            .unwrap(),
        )
        .unwrap();
        assert_eq!(partial_calls, 1);
        let noisy = &summary["cartpole"]["noisy"];
        for key in [
            "ilpo",
            "ilpo_mean_100_1000",
            "ilpo_best_mean",
            "bco",
            "bc",
            "expert",
            "demo",
            "random",
            "remap_env_steps",
            "bco_gradient_steps_per_iteration",
            "step1_epochs",
            "step1_seconds_per_epoch",
            "latent_usage",
            "ilpo_ci",
            "bco_ci",
            "ilpo_mean_100_1000_ci",
        ] {
            assert!(
                !noisy[key].is_null(),
                "summary lacks cartpole.noisy.{key}: {noisy}"
            );
        }
        for key in [
            "ilpo_per_seed",
            "bco_per_seed",
            "ilpo_mean_100_1000_per_seed",
        ] {
            assert_eq!(
                noisy[key].as_array().map(Vec::len),
                Some(2),
                "one {key} value per seed: {noisy}"
            );
        }
        // `null` when ILPO's mean curve never reaches the demonstrations' return.
        assert!(noisy.get("steps_to_demo").is_some());
        assert_eq!(
            noisy["latent_usage"].as_array().unwrap().len(),
            2,
            "one usage per seed"
        );
        assert!(summary["cartpole"]["latent_sweep"]["1"].is_number());
        assert_eq!(
            summary["cartpole"]["noisy"]["step1_epochs"], 2,
            "the environment's own step-1 epochs"
        );
        for file in [
            "noisy/returns.png",
            "noisy/curves.csv",
            "noisy/latent_usage_seed1.png",
            "latent_sweep.png",
            "noisy/demos/demos.json",
        ] {
            assert!(
                root.path().join("ilpo/cartpole").join(file).is_file(),
                "missing {file}"
            );
        }
        crate::experiments::plan::assert_recorded_units_are_planned(
            &root.path().join("ilpo/units"),
            &planned_units(&experiment).unwrap(),
        );
        let curves =
            std::fs::read_to_string(root.path().join("ilpo/cartpole/noisy/curves.csv")).unwrap();
        assert_eq!(
            curves.lines().filter(|l| l.starts_with("ilpo,1,")).count(),
            3,
            "evaluations at 0, 50, 100"
        );
    }
}
