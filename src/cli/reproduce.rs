//! `pgs reproduce <experiment|all> [--quick]`: regenerate the dissertation's figures.

use clap::{Args, ValueEnum};
use perceptual_goals::atomic::write_json;
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::experiments::{Report, ilpo, prf, pvo};
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Experiment {
    /// Chapter 7: ILPO vs BCO, BC and random on CartPole and Acrobot, and the |Z| sweep.
    Ilpo,
    /// Chapter 4: a robot face learns expressions from the standard reward and the PRFs.
    Prf,
    /// Chapter 6: PVO values on unseen mazes and pouring videos.
    Pvo,
    /// Every experiment implemented so far, in one report.
    All,
}

#[derive(Args)]
pub struct ReproduceArgs {
    #[arg(value_enum)]
    experiment: Experiment,
    /// Fewer seeds (about 15 minutes on two cores); the results still hold.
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
    if matches!(args.experiment, Experiment::Pvo | Experiment::All) {
        let experiment = if args.quick {
            pvo::PvoExperiment::quick()
        } else {
            pvo::PvoExperiment::full()
        };
        config.insert("pvo".into(), json!(experiment));
        write_json(&args.out.join("config.json"), &config)?;
        let result = pvo::run(&experiment, &args.out, &device, &mut report)?;
        summary.insert("pvo".into(), result);
        let mut partial = summary.clone();
        partial.insert("complete".into(), json!(false));
        write_json(&args.out.join("summary.json"), &partial)?;
    }
    if matches!(args.experiment, Experiment::Prf | Experiment::All) {
        let experiment = if args.quick {
            prf::PrfExperiment::quick()
        } else {
            prf::PrfExperiment::full()
        };
        config.insert("prf".into(), json!(experiment));
        write_json(&args.out.join("config.json"), &config)?;
        let result = prf::run(&experiment, &args.out, &device, &mut report)?;
        summary.insert("prf".into(), result);
        let mut partial = summary.clone();
        partial.insert("complete".into(), json!(false));
        write_json(&args.out.join("summary.json"), &partial)?;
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
