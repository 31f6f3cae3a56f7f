//! Does a baseline of chapter 7 train long enough? BCO's default gives the inverse model and the
//! policy 300 gradient steps per iteration where appendix A.4.1.3 and the dissertation's code
//! give 10,000, and BC trains 20 epochs where A.4.1.2 says 1000. This probe runs BCO on
//! observation-only demonstrations for each `--gradient-steps` value and seed, with the ILPO
//! experiment's BCO settings otherwise (`IlpoExperiment::quick().bco`), and prints per budget
//! the greedy return at the last env step (1000) of every seed, their mean with its 95%
//! bootstrap interval, and the wall time per run. With `--bc-epochs` it trains BC on the same
//! demonstrations with their actions and prints, per epoch count, the validation loss (the
//! experiment's 10% of episodes held out), the training loss and the greedy return over the
//! experiment's 50 reference episodes.
//!
//! ```text
//! pgs reproduce ilpo --quick --out runs/ilpo-base
//! cargo run --release --example bco_budget -- --demos runs/ilpo-base/ilpo/cartpole/noisy/demos \
//!     --gradient-steps 300,1000 --seeds 0,1,2,3,4
//! cargo run --release --example bco_budget -- --demos runs/ilpo-base/ilpo/cartpole/noisy/demos \
//!     --bc-epochs 20,100,300,1000 --bc-seeds 0
//! ```
//! `--demos` is any layout `perceptual_goals::data::load` reads; BC needs a dataset directory
//! with actions (as `pgs demos` or `pgs reproduce` write). The BC epoch counts are one training
//! per seed read at each count: each count resumes from the checkpoint of the count before it
//! (burn-train's resumption), so 20,100,300,1000 costs 1000 epochs, not 1420; with `--bc-dir`
//! the training also resumes across invocations (`--bc-epochs 20,100,300` then `--bc-epochs
//! 1000` continues from epoch 300).

use clap::Parser;
use perceptual_goals::data::{self, dataset_dir};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::{Env, make};
use perceptual_goals::experiments::ilpo::IlpoExperiment;
use perceptual_goals::imitation::bc::{BcConfig, train_bc};
use perceptual_goals::imitation::bco::train_bco;
use perceptual_goals::rl::evaluation::evaluate;
use perceptual_goals::rl::policy::Greedy;
use perceptual_goals::stats::statistics::mean_interval;
use perceptual_goals::train::learner::{
    Dashboard, StepProgress, TrainingPlan, last_checkpoint_epoch,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Measures BCO's return per gradient-step budget and BC's per epoch count.
#[derive(Parser)]
struct Args {
    /// Demonstrations (any layout `data::load` reads); BC needs a dataset directory with actions.
    #[arg(long, value_name = "DIR")]
    demos: PathBuf,
    /// Environment the demonstrations come from (default: the one their manifest names).
    #[arg(long)]
    env: Option<String>,
    /// BCO's gradient steps per iteration, for the inverse model and the policy each; one
    /// budget per value.
    #[arg(long, value_delimiter = ',')]
    gradient_steps: Vec<usize>,
    /// Seeds of the BCO runs, each run at every budget.
    #[arg(long, value_delimiter = ',', default_value = "0,1,2,3,4")]
    seeds: Vec<u64>,
    /// BC's epoch counts, read from one training per seed.
    #[arg(long, value_delimiter = ',')]
    bc_epochs: Vec<usize>,
    /// Seeds of the BC trainings (the experiment's reference line takes seed 0).
    #[arg(long, value_delimiter = ',', default_value = "0")]
    bc_seeds: Vec<u64>,
    /// Keep BC's Learner directory (checkpoints, metric logs) under `DIR/seed<N>` and resume from
    /// it, so that a long training can be split over invocations; without it, a fresh temporary
    /// directory per seed, removed at the end.
    #[arg(long, value_name = "DIR")]
    bc_dir: Option<PathBuf>,
    /// Print BC's training and validation loss after every epoch, not only at the counts.
    #[arg(long)]
    bc_every_epoch: bool,
    /// Append every BCO run to this CSV (`demos,gradient_steps,seed,return,seconds`) and
    /// summarise each budget over all the file's runs of these demonstrations, so that a budget's
    /// seeds can be split over several invocations.
    #[arg(long, value_name = "FILE")]
    results: Option<PathBuf>,
    /// Compute device.
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
}

/// The epoch's aggregate of one metric from burn-train's log under `dir` (the line `value,final`
/// of `<split>/epoch-<epoch>/<metric>.log`).
fn epoch_metric(dir: &Path, split: &str, epoch: usize, metric: &str) -> anyhow::Result<f64> {
    let file = dir
        .join(split)
        .join(format!("epoch-{epoch}"))
        .join(format!("{metric}.log"));
    let text =
        std::fs::read_to_string(&file).map_err(|e| anyhow::anyhow!("{}: {e}", file.display()))?;
    let line = text
        .lines()
        .find_map(|l| l.strip_suffix(",final"))
        .ok_or_else(|| anyhow::anyhow!("{}: no epoch aggregate", file.display()))?;
    Ok(line.parse()?)
}

/// `mean [low, high]` of the values with the experiment's 95% interval.
fn shown(values: &[f64]) -> String {
    mean_interval(values).map_or("-".into(), |interval| interval.shown(1))
}

/// One BCO run's return at its last env step and its wall time.
struct BcoRun {
    seed: u64,
    final_return: f64,
    seconds: f64,
}

fn append_run(
    file: &Path,
    demos: &Path,
    gradient_steps: usize,
    run: &BcoRun,
) -> anyhow::Result<()> {
    use std::io::Write;
    let fresh = !file.exists();
    let mut out = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(file)?;
    if fresh {
        writeln!(out, "demos,gradient_steps,seed,return,seconds")?;
    }
    writeln!(
        out,
        "{},{gradient_steps},{},{},{}",
        demos.display(),
        run.seed,
        run.final_return,
        run.seconds
    )?;
    Ok(())
}

/// The runs of `demos` at `gradient_steps` in the results file, one per seed (the latest).
fn read_runs(file: &Path, demos: &Path, gradient_steps: usize) -> anyhow::Result<Vec<BcoRun>> {
    let text = std::fs::read_to_string(file)?;
    let mut runs: std::collections::BTreeMap<u64, BcoRun> = Default::default();
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.rsplitn(5, ',').collect();
        let [seconds, final_return, seed, steps, path] = fields[..] else {
            anyhow::bail!("{}: a malformed row: {line}", file.display());
        };
        if Path::new(path) != demos || steps.parse::<usize>()? != gradient_steps {
            continue;
        }
        let seed = seed.parse()?;
        runs.insert(
            seed,
            BcoRun {
                seed,
                final_return: final_return.parse()?,
                seconds: seconds.parse()?,
            },
        );
    }
    Ok(runs.into_values().collect())
}

fn run_bco(args: &Args, env_name: &str, device: &burn::prelude::Device) -> anyhow::Result<()> {
    let demos = data::load(&args.demos)?.without_actions();
    let base = IlpoExperiment::quick().bco;
    println!(
        "BCO on {} transitions in {} episodes of {env_name} (mean return {:.1}); env_steps {}, \
         steps_per_iteration {}, batch {}, learning rate {}, {} evaluation episodes",
        demos.transitions(),
        demos.episodes.len(),
        demos.mean_return().unwrap_or(f64::NAN),
        base.env_steps,
        base.steps_per_iteration,
        base.batch_size,
        base.learning_rate,
        base.eval_episodes,
    );
    let make_env = || -> Box<dyn Env> { make(env_name).expect("made once already") };
    for &gradient_steps in &args.gradient_steps {
        let config = perceptual_goals::imitation::bco::BcoConfig {
            gradient_steps,
            ..base.clone()
        };
        let mut runs = Vec::new();
        for &seed in &args.seeds {
            let mut env = make_env();
            let began = Instant::now();
            let outcome = train_bco(
                &demos,
                env.as_mut(),
                &make_env,
                &config,
                seed,
                device,
                &mut StepProgress::silent(),
            )?;
            let elapsed = began.elapsed().as_secs_f64();
            let last = outcome
                .curve
                .last()
                .expect("BCO evaluates after its last step");
            println!(
                "  gradient_steps {gradient_steps:>6}  seed {seed:>3}  return at {} env steps \
                 {:8.1}  ({elapsed:.1} s)",
                last.env_steps, last.eval_return_mean
            );
            let run = BcoRun {
                seed,
                final_return: last.eval_return_mean,
                seconds: elapsed,
            };
            if let Some(file) = &args.results {
                append_run(file, &args.demos, gradient_steps, &run)?;
            }
            runs.push(run);
        }
        if let Some(file) = &args.results {
            runs = read_runs(file, &args.demos, gradient_steps)?;
        }
        let returns: Vec<f64> = runs.iter().map(|r| r.final_return).collect();
        let seconds: Vec<f64> = runs.iter().map(|r| r.seconds).collect();
        let per_seed: Vec<String> = runs
            .iter()
            .map(|r| format!("{}: {:.1}", r.seed, r.final_return))
            .collect();
        println!(
            "gradient_steps {gradient_steps:>6}: return at {} env steps {} over seeds [{}]; \
             wall time per run {:.1} s (min {:.1}, max {:.1})",
            config.env_steps,
            shown(&returns),
            per_seed.join(", "),
            seconds.iter().sum::<f64>() / seconds.len().max(1) as f64,
            seconds.iter().copied().fold(f64::INFINITY, f64::min),
            seconds.iter().copied().fold(0.0, f64::max),
        );
    }
    Ok(())
}

fn run_bc(args: &Args, env_name: &str, device: &burn::prelude::Device) -> anyhow::Result<()> {
    let demos = dataset_dir::load_with_actions(&args.demos)?;
    let experiment = IlpoExperiment::quick();
    let base = experiment.bc;
    let make_env = || -> Box<dyn Env> { make(env_name).expect("made once already") };
    let spec = make_env().spec();
    let mut counts = args.bc_epochs.clone();
    counts.sort_unstable();
    counts.dedup();
    println!(
        "BC on {} transitions in {} episodes of {env_name}; batch {}, learning rate {}, \
         validation share {}, greedy return over {} episodes",
        demos.transitions(),
        demos.episodes.len(),
        base.batch_size,
        base.learning_rate,
        base.validation_share,
        experiment.reference_episodes,
    );
    for &seed in &args.bc_seeds {
        let dir = match &args.bc_dir {
            Some(root) => root.join(format!("seed{seed}")),
            None => {
                let dir = std::env::temp_dir()
                    .join(format!("bco-budget-bc-{}-{seed}", std::process::id()));
                let _ = std::fs::remove_dir_all(&dir);
                dir
            }
        };
        let mut done = last_checkpoint_epoch(&dir).unwrap_or(0);
        if done > 0 {
            println!(
                "BC seed {seed:>3}: resuming from epoch {done} in {}",
                dir.display()
            );
        }
        let start = done;
        for &epochs in counts.iter().filter(|&&e| e > start) {
            let config = BcConfig {
                epochs,
                ..base.clone()
            };
            let plan = TrainingPlan {
                dir: dir.clone(),
                epochs,
                dashboard: Dashboard::Silent,
                checkpoints: true,
                resume: true,
            };
            let began = Instant::now();
            let policy = train_bc(&demos, spec.num_actions(), &config, &plan, seed, device)?;
            let per_epoch = began.elapsed().as_secs_f64() / (epochs - done) as f64;
            if args.bc_every_epoch {
                for epoch in done + 1..=epochs {
                    println!(
                        "    seed {seed:>3}  epoch {epoch:>5}  train loss {:.4}  valid loss {:.4}",
                        epoch_metric(&dir, "train", epoch, "Loss")?,
                        epoch_metric(&dir, "valid", epoch, "Loss")?,
                    );
                }
            }
            done = epochs;
            let valid: Vec<f64> = (1..=epochs)
                .map(|epoch| epoch_metric(&dir, "valid", epoch, "Loss"))
                .collect::<anyhow::Result<_>>()?;
            let (best_epoch, best) = valid
                .iter()
                .enumerate()
                .min_by(|a, b| a.1.total_cmp(b.1))
                .map(|(i, &v)| (i + 1, v))
                .expect("at least one epoch");
            let greedy = evaluate(
                &make_env,
                &mut Greedy::new(&policy, spec.observation, device),
                experiment.reference_episodes,
                0,
            )
            .mean();
            println!(
                "BC seed {seed:>3}  epochs {epochs:>5}  valid loss {:.4} (lowest {best:.4} at \
                 epoch {best_epoch})  valid accuracy {:.1}  train loss {:.4}  greedy return \
                 {greedy:8.1}  ({per_epoch:.2} s per epoch)",
                valid[epochs - 1],
                epoch_metric(&dir, "valid", epochs, "Accuracy")?,
                epoch_metric(&dir, "train", epochs, "Loss")?,
            );
        }
        if args.bc_dir.is_none() {
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
    Ok(())
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    if args.gradient_steps.is_empty() && args.bc_epochs.is_empty() {
        anyhow::bail!("nothing to measure: give --gradient-steps, --bc-epochs or both");
    }
    let env_name = match &args.env {
        Some(env) => env.clone(),
        None => data::load(&args.demos)?.env.ok_or_else(|| {
            anyhow::anyhow!("the demonstrations do not name their environment: give --env")
        })?,
    };
    let device = args.device.device()?;
    if !args.gradient_steps.is_empty() {
        run_bco(&args, &env_name, &device)?;
    }
    if !args.bc_epochs.is_empty() {
        run_bc(&args, &env_name, &device)?;
    }
    Ok(())
}
