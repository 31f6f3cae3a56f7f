//! How close is our ILPO to the dissertation's code on a set of demonstrations? Trains step 1
//! with the given settings for each step-1 seed, runs the remapping for each remap seed, and
//! prints, per run and overall, the measures `docs/notes/ilpo-reference.md` compares: the mean
//! greedy return over remapping steps t = 100..1000, the return at the last step, the prior's
//! argmax shares, the mean of `max_z p(z|s)`, and how well the closest latent agrees with the
//! demonstrated action. For each step-1 network it also prints the ceiling of step 2 for a
//! remapping that ignores the state: the greedy return (100 episodes) of the prior's latent
//! played as the action demonstrated most often with that latent as the closest one.
//!
//! ```text
//! pgs reproduce ilpo --quick --out runs/ilpo-base
//! cargo run --release --example ilpo_fidelity -- --demos runs/ilpo-base/ilpo/acrobot/noisy/demos \
//!     --epochs 100 --validation-share 0 --step1-seeds 0,1,2,3,4 --step1-dir runs/fidelity-step1
//! ```
//! `--demos` is a dataset directory with actions (as `pgs demos` or `pgs reproduce` write); the
//! actions are only read to score the latents, never to train on. Without `--remap-seeds`, the
//! network of step-1 seed `s` is remapped with seed `s` (one draw of the whole method per seed);
//! with it, every network is remapped with every listed seed.

use burn::module::Module;
use clap::Parser;
use perceptual_goals::data::{Demonstrations, dataset_dir};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::envs::make;
use perceptual_goals::experiments::parallel_map;
use perceptual_goals::imitation::ilpo::{
    IlpoConfig, LatentUsage, latent_usage, remap_actions, train_latent_policy,
};
use perceptual_goals::io::module_file::{load_module, save_module};
use perceptual_goals::models::{LatentDistance, LatentPolicyNetwork, ObservationBatch};
use perceptual_goals::rl::evaluation::{CurvePoint, evaluate};
use perceptual_goals::rl::observations::stack;
use perceptual_goals::rl::policy::Policy;
use perceptual_goals::train::learner::{Dashboard, StepProgress, TrainingPlan};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The allocator of the crate's programs (docs/benchmarks.md, "Allocator").
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Scores ILPO step 1 and step 2 settings on recorded demonstrations, over several seeds.
#[derive(Parser)]
struct Args {
    /// Dataset directory of demonstrations with actions.
    #[arg(long, value_name = "DIR")]
    demos: PathBuf,
    /// Environment the demonstrations come from.
    #[arg(long, default_value = "acrobot")]
    env: String,
    /// Epochs of step 1.
    #[arg(long, default_value_t = 25)]
    epochs: usize,
    /// Share of the demonstration episodes step 1 holds out for its validation loss.
    #[arg(long, default_value_t = 0.1)]
    validation_share: f64,
    /// Seeds of the step-1 networks.
    #[arg(long, value_delimiter = ',', default_value = "0")]
    step1_seeds: Vec<u64>,
    /// Seeds of the remapping, each run on every step-1 network (default: the network's own).
    #[arg(long, value_delimiter = ',')]
    remap_seeds: Option<Vec<u64>>,
    /// Keep step-1 networks here, named by their settings and seed, and load them from here
    /// instead of training them when they exist.
    #[arg(long, value_name = "DIR")]
    step1_dir: Option<PathBuf>,
    /// Start a new training episode after every evaluation of the remapping.
    #[arg(long)]
    reset_after_eval: bool,
    /// Evaluate each point of the remapping from start states of its own.
    #[arg(long)]
    eval_fresh_starts: bool,
    /// The remapping network's leaky ReLU after its second hidden layer.
    #[arg(long)]
    remap_second_hidden_activation: bool,
    /// Greedy episodes per evaluation point.
    #[arg(long, default_value_t = 10)]
    eval_episodes: usize,
    /// Trainings and remappings run side by side.
    #[arg(long, default_value_t = 2)]
    workers: usize,
    /// Compute device.
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
    /// Step-1 networks trained by TensorFlow instead of ours: directories that
    /// `benches/peers/ilpo_step1_tf.py --demos D --export DIR` wrote, one network each (its
    /// position in the list is its seed).
    #[arg(long, value_delimiter = ',', value_name = "DIR")]
    tf_step1: Vec<PathBuf>,
    /// Take the steps `ilpo_step1_tf.py --demos D --export DIR --steps K` took, from its
    /// initial parameters (`DIR/init`) on its batches (`DIR/rows.npy`), with step 1's gradients
    /// and optimizer, and compare the losses and parameters reached with TensorFlow's; then exit.
    #[arg(long, value_name = "DIR")]
    replay_tf: Option<PathBuf>,
}

/// The path of the parameter a module visitor or mapper is at, as `ilpo_step1_tf.py --export`
/// names files: the field names without enum variants (`embedding.fc1.weight`).
#[derive(Default)]
struct ParameterPath(Vec<String>);

impl ParameterPath {
    /// An enum's variant is entered with the enum as its container: its name is left out.
    fn enter(&mut self, name: &str, container_type: &str) {
        self.0.push(if container_type.starts_with("Enum:") {
            String::new()
        } else {
            name.to_string()
        });
    }

    fn exit(&mut self) {
        self.0.pop();
    }

    /// The file the parameter at this path is exported to, under `dir`.
    fn file(&self, dir: &Path) -> (String, PathBuf) {
        let names: Vec<&str> = self
            .0
            .iter()
            .filter(|n| !n.is_empty())
            .map(String::as_str)
            .collect();
        let key = names.join(".");
        let file = dir.join(format!("{key}.npy"));
        (key, file)
    }
}

/// Replaces every float parameter by its file under `dir` ([`ParameterPath`]).
struct LoadExported {
    dir: PathBuf,
    path: ParameterPath,
    device: burn::prelude::Device,
    missing: Vec<String>,
}

impl burn::module::ModuleMapper for LoadExported {
    fn enter_module(&mut self, name: &str, container_type: &str) {
        self.path.enter(name, container_type);
    }

    fn exit_module(&mut self, _name: &str, _container_type: &str) {
        self.path.exit();
    }

    fn map_float<const D: usize>(
        &mut self,
        param: burn::module::Param<burn::prelude::Tensor<D>>,
    ) -> burn::module::Param<burn::prelude::Tensor<D>> {
        let (key, file) = self.path.file(&self.dir);
        let Ok(bytes) = std::fs::read(&file) else {
            self.missing.push(key);
            return param;
        };
        let npy = npyz::NpyFile::new(&bytes[..]).expect("a .npy file");
        let shape: Vec<usize> = npy.shape().iter().map(|&d| d as usize).collect();
        let values = npy.into_vec::<f32>().expect("f32 values");
        let wanted = param.val().dims().to_vec();
        let count: usize = shape.iter().product();
        assert_eq!(
            count,
            wanted.iter().product::<usize>(),
            "{key}: exported {shape:?}, the network has {wanted:?}"
        );
        let tensor = burn::prelude::Tensor::<D>::from_data(
            burn::prelude::TensorData::new(values, wanted),
            &self.device,
        );
        let tracked = param.val().is_require_grad();
        burn::module::Param::initialized(param.id, tensor).set_require_grad(tracked)
    }
}

/// `L_min` and `L_exp` of `network` on the demonstrations' first 1,000 transitions (what
/// `ilpo_step1_tf.py` prints after each epoch).
fn first_losses(
    network: &LatentPolicyNetwork,
    demos: &Demonstrations,
    device: &burn::prelude::Device,
) -> [f32; 2] {
    let (mut states, mut next) = (Vec::new(), Vec::new());
    'episodes: for episode in &demos.episodes {
        for pair in episode.observations.windows(2) {
            if states.len() == 1000 {
                break 'episodes;
            }
            states.push(&pair[0]);
            next.push(&pair[1]);
        }
    }
    let flat = |o: &[&perceptual_goals::envs::Observation]| {
        stack(o.iter().copied(), demos.space, device)
            .map(ObservationBatch::flatten)
            .expect("one space")
    };
    let losses = network.valid().losses(flat(&states), flat(&next));
    [
        losses.min.into_scalar::<f32>(),
        losses.expectation.into_scalar::<f32>(),
    ]
}

/// The largest difference between a parameter of `network` and the one exported to `dir`.
fn largest_difference(network: &LatentPolicyNetwork, dir: &Path) -> f32 {
    struct Compare<'a> {
        dir: &'a Path,
        path: ParameterPath,
        largest: f32,
    }
    impl burn::module::ModuleVisitor for Compare<'_> {
        fn enter_module(&mut self, name: &str, container_type: &str) {
            self.path.enter(name, container_type);
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.path.exit();
        }
        fn visit_float<const D: usize>(
            &mut self,
            param: &burn::module::Param<burn::prelude::Tensor<D>>,
        ) {
            let bytes = std::fs::read(self.path.file(self.dir).1).expect("an exported parameter");
            let theirs = npyz::NpyFile::new(&bytes[..])
                .expect("a .npy file")
                .into_vec::<f32>()
                .expect("f32 values");
            let ours = param
                .val()
                .inner()
                .try_into_vec_as::<f32>()
                .expect("floats");
            for (a, b) in ours.iter().zip(&theirs) {
                self.largest = self.largest.max((a - b).abs());
            }
        }
    }
    let mut compare = Compare {
        dir,
        path: ParameterPath::default(),
        largest: 0.0,
    };
    network.visit(&mut compare);
    compare.largest
}

/// [`Args::replay_tf`]: TensorFlow's steps taken again here, with the hand-written gradients and
/// [`HostAdam`] as step 1 takes them, and with autodiff and burn's Adam.
fn replay_tf(dir: &Path, demos: &Demonstrations, actions: usize) -> anyhow::Result<()> {
    use burn::optim::{AdamConfig, GradientsParams, ModuleOptimizer};
    use perceptual_goals::train::HostAdam;
    let device = burn::prelude::Device::flex().autodiff();
    let config = IlpoConfig::default();
    let bytes = std::fs::read(dir.join("rows.npy"))?;
    let rows: Vec<i64> = npyz::NpyFile::new(&bytes[..])?.into_vec()?;
    let (mut states, mut next) = (Vec::new(), Vec::new());
    for episode in &demos.episodes {
        for pair in episode.observations.windows(2) {
            states.push(&pair[0]);
            next.push(&pair[1]);
        }
    }
    let batch = |k: usize| {
        let picked = &rows[k * 32..(k + 1) * 32];
        let flat = |o: &[&perceptual_goals::envs::Observation]| {
            stack(picked.iter().map(|&r| o[r as usize]), demos.space, &device)
                .map(ObservationBatch::flatten)
                .expect("one space")
        };
        (flat(&states), flat(&next))
    };
    let expected: Vec<f32> = std::fs::read_to_string(dir.join("check.txt"))?
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    let start = exported_step1(&dir.join("init"), demos, actions, &config, &device)?;
    let steps = rows.len() / 32;
    let mut hand = start.clone();
    let mut host = ModuleOptimizer::from(HostAdam::new(0.5, 0.999, 1e-8));
    let mut auto = start;
    let mut burns = AdamConfig::new().with_beta_1(0.5).with_epsilon(1e-8).init();
    for k in 0..steps {
        let (s, s_next) = batch(k);
        let (_, grads) = hand
            .losses_and_gradients(s.clone(), s_next.clone())
            .expect("a vector network");
        hand = host.step(config.learning_rate, hand, grads);
        let losses = auto.losses(s, s_next);
        let grads =
            GradientsParams::from_grads((losses.min + losses.expectation).backward(), &auto);
        auto = burns.step(config.learning_rate, auto, grads);
    }
    println!("after {steps} steps from TensorFlow's start, on its batches:");
    println!(
        "  TensorFlow: L_min {:.6}, L_exp {:.6}",
        expected[0], expected[1]
    );
    for (name, network) in [
        ("hand-written + HostAdam", &hand),
        ("autodiff + burn's Adam", &auto),
    ] {
        let [min, exp] = first_losses(network, demos, &device);
        println!(
            "  {name}: L_min {min:.6}, L_exp {exp:.6}, largest parameter difference {:.2e}",
            largest_difference(network, dir)
        );
    }
    Ok(())
}

/// The network `ilpo_step1_tf.py --export` wrote to `dir`, checked against the losses it
/// recorded there on the demonstrations' first 1,000 transitions.
fn exported_step1(
    dir: &Path,
    demos: &Demonstrations,
    actions: usize,
    config: &IlpoConfig,
    device: &burn::prelude::Device,
) -> anyhow::Result<LatentPolicyNetwork> {
    let fresh = perceptual_goals::imitation::ilpo::latent_network(demos.space, actions, config)?
        .init(device);
    let mut loader = LoadExported {
        dir: dir.to_path_buf(),
        path: ParameterPath::default(),
        device: device.clone(),
        missing: Vec::new(),
    };
    let network = fresh.map(&mut loader);
    anyhow::ensure!(
        loader.missing.is_empty(),
        "{}: no file for {:?}",
        dir.display(),
        loader.missing
    );
    let check = std::fs::read_to_string(dir.join("check.txt"))?;
    let expected: Vec<f32> = check
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()?;
    let ours = first_losses(&network, demos, device);
    for (name, (a, b)) in ["L_min", "L_exp"].iter().zip(ours.iter().zip(&expected)) {
        anyhow::ensure!(
            (a - b).abs() <= 1e-4 * b.abs().max(1.0),
            "{}: {name} {a} here against TensorFlow's {b}: the parameters did not map",
            dir.display()
        );
    }
    Ok(network)
}

/// A step-1 network, how it uses its latents, and what its training cost.
struct Step1 {
    seed: u64,
    network: LatentPolicyNetwork,
    usage: LatentUsage,
    /// The greedy return of [`MajorityRemap`].
    majority_remap_return: f64,
    /// `None` when it was loaded rather than trained.
    seconds_per_epoch: Option<f64>,
    /// [`first_losses`].
    losses: [f32; 2],
}

/// The file a step-1 network of these settings and seed is kept in.
fn step1_file(dir: &Path, config: &IlpoConfig, seed: u64) -> PathBuf {
    dir.join(format!(
        "step1_epochs{}_validation{}_seed{seed}.bpk",
        config.epochs, config.validation_share
    ))
}

/// Where a step-1 network comes from.
enum Source<'a> {
    /// Trained here, kept in (and loaded from) the cache directory when there is one.
    Trained { cache: Option<&'a Path> },
    /// Exported by `ilpo_step1_tf.py` into this directory.
    TensorFlow(&'a Path),
}

fn step1(
    demos: &Demonstrations,
    env: &str,
    actions: usize,
    config: &IlpoConfig,
    seed: u64,
    source: Source,
    device: &burn::prelude::Device,
) -> anyhow::Result<Step1> {
    let file = match source {
        Source::Trained { cache } => cache.map(|dir| step1_file(dir, config, seed)),
        Source::TensorFlow(_) => None,
    };
    let fresh = perceptual_goals::imitation::ilpo::latent_network(demos.space, actions, config)?;
    let (network, seconds_per_epoch) = match (&source, &file) {
        (Source::TensorFlow(dir), _) => {
            (exported_step1(dir, demos, actions, config, device)?, None)
        }
        (_, Some(file)) if file.is_file() => (load_module(fresh.init(device), file)?, None),
        _ => {
            let scratch =
                std::env::temp_dir().join(format!("ilpo-fidelity-{}-{seed}", std::process::id()));
            let plan = TrainingPlan {
                dir: scratch.clone(),
                epochs: config.epochs,
                dashboard: Dashboard::Silent,
                checkpoints: false,
                resume: false,
            };
            let began = Instant::now();
            let network = train_latent_policy(
                &demos.without_actions(),
                actions,
                config,
                &plan,
                seed,
                device,
            )?;
            let seconds = began.elapsed().as_secs_f64() / config.epochs as f64;
            let _ = std::fs::remove_dir_all(scratch);
            if let Some(file) = &file {
                std::fs::create_dir_all(file.parent().expect("a file in a directory"))?;
                save_module(&network, file)?;
            }
            (network, Some(seconds))
        }
    };
    let usage = latent_usage(&network, demos, device);
    let mut majority = MajorityRemap {
        map: majority_actions(&network, demos, actions, device),
        latent: network.valid(),
        space: demos.space,
        device: device.clone(),
    };
    let make_env = || make(env).expect("made once already");
    let majority_remap_return = evaluate(&make_env, &mut majority, 100, seed).mean();
    Ok(Step1 {
        losses: first_losses(&network, demos, device),
        seed,
        network,
        usage,
        majority_remap_return,
        seconds_per_epoch,
    })
}

/// For each latent, the action demonstrated most often on the transitions it is closest to.
fn majority_actions(
    network: &LatentPolicyNetwork,
    demos: &Demonstrations,
    actions: usize,
    device: &burn::prelude::Device,
) -> Vec<usize> {
    let network = network.valid();
    let mut counts = vec![vec![0usize; actions]; network.num_latents()];
    for episode in &demos.episodes {
        let taken = episode.actions.as_ref().expect("loaded with actions");
        let flat = |observations: &[_]| {
            stack(observations, demos.space, device)
                .map(ObservationBatch::flatten)
                .expect("one space")
        };
        let n = episode.observations.len();
        let closest = network.closest_latent(
            flat(&episode.observations[..n - 1]),
            flat(&episode.observations[1..]),
            LatentDistance::State,
        );
        for (z, &a) in closest.into_data().iter::<i64>().zip(taken) {
            counts[z as usize][a] += 1;
        }
    }
    counts
        .iter()
        .map(|row| (0..actions).max_by_key(|&a| row[a]).unwrap_or(0))
        .collect()
}

/// The prior's latent, played as its majority action.
struct MajorityRemap {
    latent: LatentPolicyNetwork,
    map: Vec<usize>,
    space: perceptual_goals::envs::ObservationSpace,
    device: burn::prelude::Device,
}

impl Policy for MajorityRemap {
    fn act(&mut self, observations: &[&perceptual_goals::envs::Observation]) -> Vec<usize> {
        let states = stack(observations.iter().copied(), self.space, &self.device)
            .map(ObservationBatch::flatten)
            .expect("the environment's observations");
        self.latent
            .greedy_latent(states)
            .into_data()
            .iter::<i64>()
            .map(|z| self.map[z as usize])
            .collect()
    }
}

/// How often, on the demonstrations' states, the learned remapping plays the action the
/// majority map gives the prior's latent, for each latent the prior picks.
fn remap_agreement(
    step1: &Step1,
    mut policy: perceptual_goals::imitation::ilpo::IlpoPolicy,
    demos: &Demonstrations,
    actions: usize,
    device: &burn::prelude::Device,
) -> Vec<(usize, f64)> {
    let mut majority = MajorityRemap {
        map: majority_actions(&step1.network, demos, actions, device),
        latent: step1.network.valid(),
        space: demos.space,
        device: device.clone(),
    };
    let latents = step1.network.num_latents();
    let (mut seen, mut agreed) = (vec![0usize; latents], vec![0usize; latents]);
    for episode in &demos.episodes {
        let observations: Vec<_> = episode.observations.iter().collect();
        let states = stack(observations.iter().copied(), demos.space, device)
            .map(ObservationBatch::flatten)
            .expect("one space");
        let greedy = majority.latent.greedy_latent(states).into_data();
        let wanted = majority.act(&observations);
        let played = policy.act(&observations);
        for ((z, w), p) in greedy.iter::<i64>().zip(wanted).zip(played) {
            seen[z as usize] += 1;
            agreed[z as usize] += usize::from(w == p);
        }
    }
    seen.iter()
        .zip(&agreed)
        .map(|(&n, &a)| (n, a as f64 / n.max(1) as f64))
        .collect()
}

/// The mean of the curve's points at t = 100..1000.
fn mean_100_1000(curve: &[CurvePoint]) -> f64 {
    let late: Vec<f64> = curve
        .iter()
        .filter(|p| (100..=1000).contains(&p.env_steps))
        .map(|p| p.eval_return_mean)
        .collect();
    late.iter().sum::<f64>() / late.len().max(1) as f64
}

/// Mean and half-width of the normal 95% interval of the mean (1.96 sd / sqrt(n)).
fn mean_and_interval(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, f64::NAN);
    }
    let variance = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, 1.96 * (variance / n).sqrt())
}

fn main() -> anyhow::Result<()> {
    let args = Args::parse();
    let demos = dataset_dir::load_with_actions(&args.demos)?;
    let spec = make(&args.env)?.spec();
    demos.check_space(spec.observation, &args.env)?;
    let device = args.device.device()?;
    let config = IlpoConfig {
        epochs: args.epochs,
        validation_share: args.validation_share,
        reset_after_eval: args.reset_after_eval,
        eval_fresh_starts: args.eval_fresh_starts,
        remap_second_hidden_activation: args.remap_second_hidden_activation,
        eval_episodes: args.eval_episodes,
        ..IlpoConfig::default()
    };
    println!(
        "{} transitions in {} episodes (mean return {:.1}); step 1: {} epochs, validation share {}; \
         step 2: reset_after_eval {}, eval_fresh_starts {}, remap_second_hidden_activation {}, {} episodes a point",
        demos.transitions(),
        demos.episodes.len(),
        demos.mean_return().unwrap_or(f64::NAN),
        config.epochs,
        config.validation_share,
        config.reset_after_eval,
        config.eval_fresh_starts,
        config.remap_second_hidden_activation,
        config.eval_episodes,
    );
    let actions = spec.num_actions();
    if let Some(dir) = &args.replay_tf {
        return replay_tf(dir, &demos, actions);
    }
    let seeds: Vec<u64> = if args.tf_step1.is_empty() {
        args.step1_seeds.clone()
    } else {
        (0..args.tf_step1.len() as u64).collect()
    };
    let networks = parallel_map(&seeds, args.workers, |&seed| {
        step1(
            &demos,
            &args.env,
            actions,
            &config,
            seed,
            match args.tf_step1.get(seed as usize) {
                Some(dir) => Source::TensorFlow(dir),
                None => Source::Trained {
                    cache: args.step1_dir.as_deref(),
                },
            },
            &device,
        )
        .map_err(|e| perceptual_goals::Error::Model(e.to_string()))
    })?;
    let runs: Vec<(usize, u64)> = networks
        .iter()
        .enumerate()
        .flat_map(|(i, n)| {
            let seeds = args.remap_seeds.clone().unwrap_or_else(|| vec![n.seed]);
            seeds.into_iter().map(move |s| (i, s))
        })
        .collect();
    let make_env = || make(&args.env).expect("made once already");
    let curves = parallel_map(&runs, args.workers, |&(i, seed)| {
        let mut env = make_env();
        remap_actions(
            &networks[i].network,
            env.as_mut(),
            &make_env,
            &config,
            seed,
            &device,
            &mut StepProgress::silent(),
        )
        .map(|outcome| {
            let agreement = remap_agreement(&networks[i], outcome.policy, &demos, actions, &device);
            (outcome.curve, agreement)
        })
    })?;

    println!(
        "{:>6} {:>6} {:>10} {:>8} {:>20} {:>8} {:>9} {:>9} {:>8}",
        "step1",
        "remap",
        "t=100..1k",
        "t=last",
        "prior shares",
        "max p",
        "agreement",
        "majority",
        "s/epoch"
    );
    let (mut means, mut lasts) = (Vec::new(), Vec::new());
    for (&(i, seed), (curve, agreement)) in runs.iter().zip(&curves) {
        let network = &networks[i];
        let (mean, last) = (
            mean_100_1000(curve),
            curve.last().expect("at least one point").eval_return_mean,
        );
        means.push(mean);
        lasts.push(last);
        let shares: Vec<String> = network
            .usage
            .prior
            .iter()
            .map(|s| format!("{s:.2}"))
            .collect();
        println!(
            "{:>6} {:>6} {:>10.1} {:>8.1} {:>20} {:>8.3} {:>9.3} {:>9.1} {:>8}",
            network.seed,
            seed,
            mean,
            last,
            shares.join(" "),
            network.usage.mean_max_prior,
            network.usage.action_agreement.unwrap_or(f64::NAN),
            network.majority_remap_return,
            network
                .seconds_per_epoch
                .map_or("loaded".into(), |s| format!("{s:.2}")),
        );
        let per_latent: Vec<String> = agreement
            .iter()
            .map(|(n, share)| format!("{share:.3} of {n}"))
            .collect();
        println!(
            "       remap plays the majority action: {}; on the first 1000 transitions L_min {:.5}, L_exp {:.5}",
            per_latent.join(", "),
            network.losses[0],
            network.losses[1],
        );
    }
    let (mean, interval) = mean_and_interval(&means);
    let (last, last_interval) = mean_and_interval(&lasts);
    let average = |f: &dyn Fn(&Step1) -> f64| {
        networks.iter().map(f).sum::<f64>() / networks.len().max(1) as f64
    };
    let latents = networks.first().map_or(0, |n| n.usage.prior.len());
    let shares: Vec<String> = (0..latents)
        .map(|k| format!("{:.2}", average(&|n| n.usage.prior[k])))
        .collect();
    println!(
        "overall over {} runs: t=100..1000 {mean:.1} ± {interval:.1}, t={} {last:.1} ± {last_interval:.1}; \
         prior shares [{}], mean max p {:.3}, agreement {:.3}, majority remap {:.1}",
        runs.len(),
        config.remap_env_steps,
        shares.join(", "),
        average(&|n| n.usage.mean_max_prior),
        average(&|n| n.usage.action_agreement.unwrap_or(f64::NAN)),
        average(&|n| n.majority_remap_return),
    );
    Ok(())
}
