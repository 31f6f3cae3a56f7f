//! `pgs reproduce <experiment|all> [--quick]`: regenerate the dissertation's figures.

use clap::{Args, ValueEnum};
use perceptual_goals::atomic::write_json;
use perceptual_goals::config_file;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::experiments::{
    Claim, Report, cdpr, check_claims, ilpo, platformer, prf, pvo, write_claims,
};
use perceptual_goals::learner::{Dashboard, StepProgress};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Experiment {
    /// Chapter 7: ILPO vs BCO, BC and random on CartPole and Acrobot, and the |Z| sweep.
    Ilpo,
    /// Chapter 4: a robot face learns expressions from the standard reward and the PRFs.
    Prf,
    /// Chapter 6: PVO values on unseen mazes and pouring videos.
    Pvo,
    /// Chapter 5: CDPRs from handshapes and speech on unseen rooms mazes, and DQN with them.
    Cdpr,
    /// Chapter 7.3.5: image ILPO vs BCO, the expert and random on platformer levels.
    Platformer,
    /// Every experiment implemented so far, in one report.
    All,
}

#[derive(Args)]
pub struct ReproduceArgs {
    #[arg(value_enum)]
    experiment: Experiment,
    /// Fewer seeds and shorter runs; the results still hold. On two cores this takes 10 (PRF)
    /// to 16 (the platformer) minutes an experiment: docs/benchmarks.md lists each one's time.
    #[arg(long)]
    quick: bool,
    /// First seed: the runs of each experiment take this seed and the ones after it (without
    /// it, each experiment's own, which gave the figures in docs/results).
    #[arg(long)]
    seed: Option<u64>,
    /// Compute device.
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
    /// Output directory (report.md, summary.json, config.json, figures, every run's files).
    #[arg(long, default_value = "runs/reproduce")]
    out: PathBuf,
    /// TOML file with a table per experiment (`[ilpo]`, `[pvo]`, `[prf]`, `[cdpr]`,
    /// `[platformer]`) whose keys override its settings at the chosen scale; config.json in
    /// --out shows every key.
    #[arg(long)]
    config: Option<PathBuf>,
    /// A text line per experiment even on a terminal, instead of an overall bar.
    #[arg(long)]
    no_tui: bool,
}

/// The tables a `--config` file may hold, one per experiment.
const SECTIONS: [&str; 5] = ["ilpo", "pvo", "prf", "cdpr", "platformer"];

impl ReproduceArgs {
    /// `name`'s settings: the quick or full scale, `--config`'s table laid over it.
    fn settings<E: Serialize + DeserializeOwned>(
        &self,
        name: &str,
        quick: fn() -> E,
        full: fn() -> E,
    ) -> perceptual_goals::Result<E> {
        let scale = if self.quick { quick() } else { full() };
        match &self.config {
            None => Ok(scale),
            Some(path) => config_file::with_section_overrides(&scale, path, name, &SECTIONS),
        }
    }

    fn runs(&self, experiment: Experiment) -> bool {
        self.experiment == experiment || self.experiment == Experiment::All
    }
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.device)?;
    // Every experiment's settings first, so that a bad --config fails before hours of work.
    let ilpo_settings = args
        .runs(Experiment::Ilpo)
        .then(|| {
            args.settings(
                "ilpo",
                ilpo::IlpoExperiment::quick,
                ilpo::IlpoExperiment::full,
            )
        })
        .transpose()?
        .map(|mut e| {
            e.seed = args.seed.unwrap_or(e.seed);
            e
        });
    let pvo_settings = args
        .runs(Experiment::Pvo)
        .then(|| args.settings("pvo", pvo::PvoExperiment::quick, pvo::PvoExperiment::full))
        .transpose()?
        .map(|mut e| {
            e.seed = args.seed.unwrap_or(e.seed);
            e
        });
    let prf_settings = args
        .runs(Experiment::Prf)
        .then(|| args.settings("prf", prf::PrfExperiment::quick, prf::PrfExperiment::full))
        .transpose()?
        .map(|mut e| {
            e.seed = args.seed.unwrap_or(e.seed);
            e
        });
    let cdpr_settings = args
        .runs(Experiment::Cdpr)
        .then(|| {
            args.settings(
                "cdpr",
                cdpr::CdprExperiment::quick,
                cdpr::CdprExperiment::full,
            )
        })
        .transpose()?
        .map(|mut e| {
            e.seed = args.seed.unwrap_or(e.seed);
            e
        });
    let platformer_settings = args
        .runs(Experiment::Platformer)
        .then(|| {
            args.settings(
                "platformer",
                platformer::PlatformerExperiment::quick,
                platformer::PlatformerExperiment::full,
            )
        })
        .transpose()?
        .map(|mut e| {
            e.seed = args.seed.unwrap_or(e.seed);
            e
        });

    std::fs::create_dir_all(&args.out)?;
    let mut report = Report::default();
    let mut summary = serde_json::Map::new();
    let mut config = serde_json::Map::new();
    let experiments = SECTIONS
        .iter()
        .zip([
            ilpo_settings.is_some(),
            pvo_settings.is_some(),
            prf_settings.is_some(),
            cdpr_settings.is_some(),
            platformer_settings.is_some(),
        ])
        .filter(|(_, runs)| *runs)
        .count();
    let mut overall = Overall {
        progress: StepProgress::new(
            "reproduce",
            experiments as u64,
            0,
            Dashboard::detect(args.no_tui),
        ),
        done: 0,
        total: experiments,
        started,
    };
    if let Some(experiment) = &ilpo_settings {
        overall.begin("ilpo");
        config.insert("ilpo".into(), json!(experiment));
        write_json(&args.out.join("config.json"), &config)?;
        let summary_path = args.out.join("summary.json");
        let mut partial = |so_far: &serde_json::Value| {
            write_json(&summary_path, &json!({ "ilpo": so_far, "complete": false }))
        };
        let began = Instant::now();
        let result = ilpo::run(experiment, &args.out, &device, &mut report, &mut partial)?;
        summary.insert("ilpo".into(), with_wall_seconds(result, began));
        overall.end();
    }
    let mut chapters = Chapters {
        out: &args.out,
        config: &mut config,
        summary: &mut summary,
    };
    if let Some(experiment) = &pvo_settings {
        overall.begin("pvo");
        chapters.run("pvo", experiment, |e| {
            pvo::run(e, &args.out, &device, &mut report)
        })?;
        overall.end();
    }
    if let Some(experiment) = &prf_settings {
        overall.begin("prf");
        chapters.run("prf", experiment, |e| {
            prf::run(e, &args.out, &device, &mut report)
        })?;
        overall.end();
    }
    if let Some(experiment) = &cdpr_settings {
        overall.begin("cdpr");
        chapters.run("cdpr", experiment, |e| {
            cdpr::run(e, &args.out, &device, &mut report)
        })?;
        overall.end();
    }
    if let Some(experiment) = &platformer_settings {
        overall.begin("platformer");
        chapters.run("platformer", experiment, |e| {
            platformer::run(e, &args.out, &device, &mut report)
        })?;
        overall.end();
    }
    overall.progress.finish();
    let report_path = args.out.join("report.md");
    let claims = check_claims(&json!(summary));
    summary.insert("claims".into(), json!(claims));
    summary.insert(
        "wall_seconds".into(),
        json!(started.elapsed().as_secs_f64()),
    );
    summary.insert("complete".into(), json!(true));
    write_json(&args.out.join("summary.json"), &summary)?;
    report.paragraph(&format!(
        "Wall time: {:.0} s.",
        started.elapsed().as_secs_f64()
    ));
    document(args.quick, &claims, report).write(&report_path)?;
    println!(
        "wrote {} and {}",
        report_path.display(),
        args.out.join("summary.json").display()
    );
    Ok(())
}

/// An experiment's summary with its own run time, `wall_seconds`, beside its figures.
fn with_wall_seconds(mut result: serde_json::Value, began: Instant) -> serde_json::Value {
    if let Some(object) = result.as_object_mut() {
        object.insert("wall_seconds".into(), json!(began.elapsed().as_secs_f64()));
    }
    result
}

/// The report: a title, the table of the dissertation's claims against ours, then every
/// experiment's section with its figures.
fn document(quick: bool, claims: &[Claim], sections: Report) -> Report {
    let mut document = Report::default();
    let scale = if quick {
        "the quick scale (`--quick`)"
    } else {
        "the dissertation's scale"
    };
    document.heading(
        1,
        "perceptual-goals: a reproduction of the dissertation's experiments",
    );
    document.paragraph(&format!(
        "Experiments of *Emulation and Imitation via Perceptual Goal Specifications*, at {scale}. \
         Each claim below is checked against this run's figures (`summary.json`); the sections \
         after it give each experiment's protocol, tables and figures, with the dissertation's \
         figure numbers in the captions."
    ));
    document.heading(2, "Claims");
    write_claims(claims, &mut document);
    document.append(sections);
    document
}

/// Progress over the experiments of a reproduction: a line as each one starts.
struct Overall {
    progress: StepProgress,
    done: usize,
    total: usize,
    started: Instant,
}

impl Overall {
    fn begin(&mut self, name: &str) {
        self.progress.report(format!(
            "experiment {}/{}: {name} ({:.0} s so far)",
            self.done + 1,
            self.total,
            self.started.elapsed().as_secs_f64()
        ));
    }

    fn end(&mut self) {
        self.done += 1;
        self.progress.set(self.done as u64);
    }
}

/// The configuration and summary of the chapters run so far, each written as soon as it changes.
struct Chapters<'a> {
    out: &'a Path,
    config: &'a mut serde_json::Map<String, serde_json::Value>,
    summary: &'a mut serde_json::Map<String, serde_json::Value>,
}

impl Chapters<'_> {
    /// Records `experiment`'s configuration, runs it, and records its figures in a summary
    /// marked incomplete, so a crash or Ctrl-C keeps the chapters already finished.
    fn run<E: serde::Serialize>(
        &mut self,
        name: &str,
        experiment: &E,
        run: impl FnOnce(&E) -> perceptual_goals::Result<serde_json::Value>,
    ) -> anyhow::Result<()> {
        self.config.insert(name.into(), json!(experiment));
        write_json(&self.out.join("config.json"), &*self.config)?;
        let began = Instant::now();
        let result = run(experiment)?;
        self.summary
            .insert(name.into(), with_wall_seconds(result, began));
        let mut partial = self.summary.clone();
        partial.insert("complete".into(), json!(false));
        write_json(&self.out.join("summary.json"), &partial)?;
        Ok(())
    }
}
