//! `pgs reproduce <experiment|all> [--quick]`: regenerate the dissertation's figures.

use clap::{Args, ValueEnum};
use perceptual_goals::atomic::write_json;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::experiments::{Report, cdpr, ilpo, platformer, prf, pvo};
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
    /// to 30 (the platformer) minutes an experiment: the README lists each one's time.
    #[arg(long)]
    quick: bool,
    #[arg(long, default_value = "runs/reproduce")]
    out: PathBuf,
    #[arg(long, value_enum, default_value_t = DeviceChoice::Flex)]
    device: DeviceChoice,
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let device = super::common::device(args.device)?;
    std::fs::create_dir_all(&args.out)?;
    let mut report = Report::default();
    report.heading(
        1,
        &format!(
            "perceptual-goals: reproduction{}",
            if args.quick { " (--quick)" } else { "" }
        ),
    );
    let mut summary = serde_json::Map::new();
    let mut config = serde_json::Map::new();
    if matches!(args.experiment, Experiment::Ilpo | Experiment::All) {
        let experiment = if args.quick {
            ilpo::IlpoExperiment::quick()
        } else {
            ilpo::IlpoExperiment::full()
        };
        config.insert("ilpo".into(), json!(experiment));
        write_json(&args.out.join("config.json"), &config)?;
        let summary_path = args.out.join("summary.json");
        let mut partial = |so_far: &serde_json::Value| {
            write_json(&summary_path, &json!({ "ilpo": so_far, "complete": false }))
        };
        let result = ilpo::run(&experiment, &args.out, &device, &mut report, &mut partial)?;
        summary.insert("ilpo".into(), result);
    }
    let mut chapters = Chapters {
        out: &args.out,
        config: &mut config,
        summary: &mut summary,
    };
    if matches!(args.experiment, Experiment::Pvo | Experiment::All) {
        let experiment = if args.quick {
            pvo::PvoExperiment::quick()
        } else {
            pvo::PvoExperiment::full()
        };
        chapters.run("pvo", &experiment, |e| {
            pvo::run(e, &args.out, &device, &mut report)
        })?;
    }
    if matches!(args.experiment, Experiment::Prf | Experiment::All) {
        let experiment = if args.quick {
            prf::PrfExperiment::quick()
        } else {
            prf::PrfExperiment::full()
        };
        chapters.run("prf", &experiment, |e| {
            prf::run(e, &args.out, &device, &mut report)
        })?;
    }
    if matches!(args.experiment, Experiment::Cdpr | Experiment::All) {
        let experiment = if args.quick {
            cdpr::CdprExperiment::quick()
        } else {
            cdpr::CdprExperiment::full()
        };
        chapters.run("cdpr", &experiment, |e| {
            cdpr::run(e, &args.out, &device, &mut report)
        })?;
    }
    if matches!(args.experiment, Experiment::Platformer | Experiment::All) {
        let experiment = if args.quick {
            platformer::PlatformerExperiment::quick()
        } else {
            platformer::PlatformerExperiment::full()
        };
        chapters.run("platformer", &experiment, |e| {
            platformer::run(e, &args.out, &device, &mut report)
        })?;
    }
    let report_path = args.out.join("report.md");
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
    report.write(&report_path)?;
    println!(
        "wrote {} and {}",
        report_path.display(),
        args.out.join("summary.json").display()
    );
    Ok(())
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
        let result = run(experiment)?;
        self.summary.insert(name.into(), result);
        let mut partial = self.summary.clone();
        partial.insert("complete".into(), json!(false));
        write_json(&self.out.join("summary.json"), &partial)?;
        Ok(())
    }
}
