//! `pgs reproduce <experiment...|all> [--quick]`: regenerate the dissertation's figures, in one
//! process or as a plan of units for many (`--plan`, `--unit`, `--merge`).

use super::full_run;
use super::overall_progress::OverallProgress;
use burn::prelude::Device;
use clap::{Args, ValueEnum};
use perceptual_goals::device::DeviceChoice;
use perceptual_goals::experiments::full_run::FullRun;
use perceptual_goals::experiments::split::EvalSplit;
use perceptual_goals::experiments::{
    Claim, Report, RunContext, Summaries, cdpr, check_claims, ilpo, platformer, prf, pvo,
    write_claims,
};
use perceptual_goals::io::atomic::write_json;
use perceptual_goals::io::config_file;
use perceptual_goals::io::provenance::Provenance;
use perceptual_goals::train::learner::Dashboard;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::Arc;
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
    /// The experiments to run, one or several (`all`: every one).
    #[arg(value_enum, required = true, num_args = 1..)]
    experiments: Vec<Experiment>,
    /// Fewer seeds and shorter runs; the results still hold. On two cores this takes 5 (PRF)
    /// to 15 (CDPR, the platformer) minutes an experiment, and about 30 for ILPO (its BCO
    /// baseline at 3000 gradient steps an iteration): docs/benchmarks.md lists each one's time.
    #[arg(long)]
    quick: bool,
    /// First seed: the runs of each experiment take this seed and the ones after it (without
    /// it, each experiment's own, which gave the figures in docs/results), plus 1000 on the
    /// test split.
    #[arg(long)]
    seed: Option<u64>,
    /// The split every figure comes from: `test` for the report, `validation` to run the same
    /// protocol while choosing settings (docs/splits.md).
    #[arg(long, value_enum, default_value_t = EvalSplit::Test)]
    split: EvalSplit,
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
    /// Continue an interrupted reproduction in --out: experiments it finished are kept (their
    /// figures, summary and report section), the others run again. Refused when the settings
    /// differ from those the directory was started with.
    #[arg(long)]
    resume: bool,
    /// Prepare --out for a reproduction spread over many processes or machines: write its
    /// config.json and print its units as JSON (one per experiment; none needs another). Run
    /// each with `--unit ID` (same flags, same --out), then assemble them with `--merge`.
    /// With `--full`: print the chapter's own units (each expert, network and seed's run), what
    /// each needs and its estimated time, and write nothing.
    #[arg(long, conflicts_with_all = ["unit", "merge", "resume"])]
    plan: bool,
    /// Run one unit of the plan in --out (which `--plan` prepared, with the same settings); a
    /// unit finished there before is kept.
    #[arg(long, value_name = "ID", conflicts_with_all = ["merge", "resume"])]
    unit: Option<String>,
    /// Assemble summary.json and report.md from the units finished in --out; refused while
    /// any unit of the plan is unfinished.
    #[arg(long, conflicts_with = "resume")]
    merge: bool,
    /// With `--merge` or `--resume`: assemble experiments run from different commits (or from
    /// uncommitted code) instead of refusing; the report's first line then says so. With
    /// `--full --merge`: take stale units and units of another pin.
    #[arg(long)]
    allow_mixed: bool,
    /// One chapter at the dissertation's scale, unit by unit, in an output directory committed
    /// with the repository (`--out results/full/EXP`): `--plan`, `--status`, `--pin`, `--resume
    /// --budget-minutes M` for a stretch of work, `--merge` for the report (docs/long-runs.md,
    /// "Dissertation scale, unit by unit").
    #[arg(long, conflicts_with_all = ["quick", "unit"])]
    full: bool,
    /// With `--full`: each unit's state (done, to do, stale, other settings) and the estimated
    /// time left.
    #[arg(long, requires = "full", conflicts_with_all = ["plan", "merge", "resume", "pin"])]
    status: bool,
    /// With `--full`: pin the chapter to this checkout's commit and the settings
    /// (`OUT/pin.json`, committed with the units); its first unit pins it otherwise.
    #[arg(long, requires = "full", conflicts_with_all = ["plan", "merge", "resume"])]
    pin: bool,
    /// With `--full --resume`: run the units in order, keeping the finished ones, and stop
    /// cleanly before a unit (or a training's next slice) whose estimate would end more than M
    /// minutes after the start.
    #[arg(long, value_name = "M", requires_all = ["full", "resume"])]
    budget_minutes: Option<f64>,
}

/// What a reproduction does with its experiments.
#[derive(Debug, Clone, PartialEq)]
enum Mode {
    /// Run every one (keeping those finished before, with `--resume`) and assemble.
    Whole { resume: bool },
    /// Print the units.
    Plan,
    /// Run one.
    Unit(String),
    /// Assemble finished ones.
    Merge,
}

impl ReproduceArgs {
    fn mode(&self) -> Mode {
        match (&self.unit, self.plan, self.merge) {
            (Some(unit), _, _) => Mode::Unit(unit.clone()),
            (None, true, _) => Mode::Plan,
            (None, false, true) => Mode::Merge,
            (None, false, false) => Mode::Whole {
                resume: self.resume,
            },
        }
    }
}

impl ReproduceArgs {
    /// The step a `--full` reproduction was asked for.
    fn full_step(&self) -> Option<full_run::Step> {
        use full_run::Step;
        if !self.full {
            return None;
        }
        Some(if self.plan {
            Step::Plan
        } else if self.status {
            Step::Status
        } else if self.pin {
            Step::Pin
        } else if self.merge {
            Step::Merge {
                allow_mixed: self.allow_mixed,
            }
        } else {
            Step::Run {
                resume: self.resume,
                budget_minutes: self.budget_minutes,
            }
        })
    }
}

/// One unit of a plan: an experiment, and the units it needs first.
#[derive(Debug, Serialize, Deserialize)]
struct Unit {
    id: String,
    needs: Vec<String>,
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
        self.experiments
            .iter()
            .any(|&chosen| chosen == experiment || chosen == Experiment::All)
    }

    /// `experiment`'s settings if this reproduction runs it, with `--seed` as its first seed
    /// and `--split` as its split.
    fn chosen<E: Serialize + DeserializeOwned>(
        &self,
        experiment: Experiment,
        name: &str,
        quick: fn() -> E,
        full: fn() -> E,
        seed: fn(&mut E) -> &mut u64,
        split: fn(&mut E) -> &mut EvalSplit,
    ) -> perceptual_goals::Result<Option<E>> {
        if !self.runs(experiment) {
            return Ok(None);
        }
        let mut settings = self.settings(name, quick, full)?;
        if let Some(first) = self.seed {
            *seed(&mut settings) = first;
        }
        *split(&mut settings) = self.split;
        Ok(Some(settings))
    }
}

/// Every chosen experiment's settings, read before anything runs, so that a bad --config fails
/// before hours of work.
struct Chosen {
    ilpo: Option<ilpo::IlpoExperiment>,
    pvo: Option<pvo::PvoExperiment>,
    prf: Option<prf::PrfExperiment>,
    cdpr: Option<cdpr::CdprExperiment>,
    platformer: Option<platformer::PlatformerExperiment>,
}

impl Chosen {
    fn of(args: &ReproduceArgs) -> perceptual_goals::Result<Self> {
        use Experiment as E;
        Ok(Self {
            ilpo: args.chosen(
                E::Ilpo,
                "ilpo",
                ilpo::IlpoExperiment::quick,
                ilpo::IlpoExperiment::full,
                |e| &mut e.seed,
                |e| &mut e.split,
            )?,
            pvo: args.chosen(
                E::Pvo,
                "pvo",
                pvo::PvoExperiment::quick,
                pvo::PvoExperiment::full,
                |e| &mut e.seed,
                |e| &mut e.split,
            )?,
            prf: args.chosen(
                E::Prf,
                "prf",
                prf::PrfExperiment::quick,
                prf::PrfExperiment::full,
                |e| &mut e.seed,
                |e| &mut e.split,
            )?,
            cdpr: args.chosen(
                E::Cdpr,
                "cdpr",
                cdpr::CdprExperiment::quick,
                cdpr::CdprExperiment::full,
                |e| &mut e.seed,
                |e| &mut e.split,
            )?,
            platformer: args.chosen(
                E::Platformer,
                "platformer",
                platformer::PlatformerExperiment::quick,
                platformer::PlatformerExperiment::full,
                |e| &mut e.seed,
                |e| &mut e.split,
            )?,
        })
    }

    /// The settings by experiment name, in the order they run: config.json's content.
    fn settings(&self) -> serde_json::Map<String, serde_json::Value> {
        [
            ("ilpo", self.ilpo.as_ref().map(|e| json!(e))),
            ("pvo", self.pvo.as_ref().map(|e| json!(e))),
            ("prf", self.prf.as_ref().map(|e| json!(e))),
            ("cdpr", self.cdpr.as_ref().map(|e| json!(e))),
            ("platformer", self.platformer.as_ref().map(|e| json!(e))),
        ]
        .into_iter()
        .filter_map(|(name, settings)| Some((name.to_string(), settings?)))
        .collect()
    }

    /// The one chapter a `--full` reproduction runs: its settings and planned units.
    fn chapter(&self) -> anyhow::Result<full_run::Chapter> {
        let settings = self.settings();
        let names: Vec<&String> = settings.keys().collect();
        let [name] = names[..] else {
            anyhow::bail!(
                "--full runs one chapter at a time: name one of {}",
                SECTIONS.join(", ")
            );
        };
        let (name, units) = match name.as_str() {
            "ilpo" => (
                "ilpo",
                self.ilpo.as_ref().map(ilpo::planned_units).transpose()?,
            ),
            "pvo" => ("pvo", self.pvo.as_ref().map(pvo::planned_units)),
            "prf" => ("prf", self.prf.as_ref().map(prf::planned_units)),
            "cdpr" => ("cdpr", self.cdpr.as_ref().map(cdpr::planned_units)),
            _ => (
                "platformer",
                self.platformer.as_ref().map(platformer::planned_units),
            ),
        };
        Ok(full_run::Chapter {
            name,
            settings: settings[name].clone(),
            units: units.unwrap_or_default(),
        })
    }

    /// Runs (or, resuming or merging, takes) each experiment for which `runs(name)` holds.
    fn run(
        &self,
        chapters: &mut Chapters,
        runs: &dyn Fn(&str) -> bool,
        summary_path: &Path,
    ) -> anyhow::Result<()> {
        let partial_summaries = chapters.partial_summaries;
        if let Some(experiment) = self.ilpo.as_ref().filter(|_| runs("ilpo")) {
            chapters.run("ilpo", experiment, |e, ctx| {
                // ILPO is the first experiment, so its partial figures are the whole summary
                // so far.
                let mut partial = |so_far: &ilpo::IlpoSummary| {
                    if !partial_summaries {
                        return Ok(());
                    }
                    write_json(summary_path, &json!({ "ilpo": so_far, "complete": false }))
                };
                ilpo::run(e, ctx, &mut partial)
            })?;
        }
        if let Some(experiment) = self.pvo.as_ref().filter(|_| runs("pvo")) {
            chapters.run("pvo", experiment, pvo::run)?;
        }
        if let Some(experiment) = self.prf.as_ref().filter(|_| runs("prf")) {
            chapters.run("prf", experiment, prf::run)?;
        }
        if let Some(experiment) = self.cdpr.as_ref().filter(|_| runs("cdpr")) {
            chapters.run("cdpr", experiment, cdpr::run)?;
        }
        if let Some(experiment) = self.platformer.as_ref().filter(|_| runs("platformer")) {
            chapters.run("platformer", experiment, platformer::run)?;
        }
        Ok(())
    }
}

pub fn run(args: ReproduceArgs) -> anyhow::Result<()> {
    let started = Instant::now();
    let provenance = Provenance::of_this_build();
    let device = super::common::device(args.device)?;
    let chosen = Chosen::of(&args)?;
    let settings = chosen.settings();
    let chapter = args.full.then(|| chosen.chapter()).transpose()?;
    let full = match (args.full_step(), &chapter) {
        (Some(step), Some(chapter)) => match full_run::prepare(step, &args.out, chapter)? {
            full_run::Next::Done => return Ok(()),
            full_run::Next::Run(full) => Some((chapter, full)),
        },
        _ => None,
    };
    std::fs::create_dir_all(&args.out)?;
    // A full run runs its chapter, keeping the finished units (a merge finds them all), and
    // assembles its report from them each time, never from a whole experiment kept before.
    let mode = match full {
        Some(_) => Mode::Whole { resume: true },
        None => args.mode(),
    };
    if let Mode::Unit(id) = &mode
        && !settings.contains_key(id)
    {
        anyhow::bail!(
            "--unit {id}: not a unit of this reproduction; its units are {}",
            settings.keys().cloned().collect::<Vec<_>>().join(", ")
        );
    }
    let keep_finished = full.is_none() && mode != Mode::Whole { resume: false };
    let finished =
        FinishedExperiments::open(&args.out, keep_finished, mode == Mode::Plan, &settings)?;
    if matches!(mode, Mode::Whole { .. } | Mode::Plan) {
        write_json(&args.out.join("config.json"), &settings)?;
    }
    if mode == Mode::Plan {
        let units: Vec<Unit> = settings
            .keys()
            .map(|id| Unit {
                id: id.clone(),
                needs: Vec::new(),
            })
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "units": units }))?
        );
        return Ok(());
    }
    let runs = |name: &str| match &mode {
        Mode::Unit(id) => id == name,
        _ => true,
    };
    let mut report = Report::default();
    let mut summary = serde_json::Map::new();
    let total = settings.keys().filter(|name| runs(name)).count();
    let mut overall = OverallProgress::new(total, Dashboard::detect(args.no_tui));
    let mut chapters = Chapters {
        out: &args.out,
        device: &device,
        summary: &mut summary,
        report: &mut report,
        finished,
        overall: &mut overall,
        may_run: mode != Mode::Merge,
        // Units that run side by side must not write one summary.json; only a whole run's
        // chapters keep it up to date as each one ends.
        partial_summaries: matches!(mode, Mode::Whole { .. }),
        resume_units: keep_finished || full.is_some(),
        provenance: &provenance,
        full: full.clone(),
    };
    let ran = chosen.run(&mut chapters, &runs, &args.out.join("summary.json"));
    overall.finish();
    if let (Err(error), Some((chapter, full))) = (&ran, &full)
        && let Some(perceptual_goals::Error::OutOfBudget { unit }) = error.downcast_ref()
    {
        if args.merge {
            anyhow::bail!(
                "--merge: unit {unit} is not finished in {}",
                args.out.display()
            );
        }
        return full_run::stopped(&args.out, chapter, full);
    }
    ran?;
    if let Mode::Unit(id) = &mode {
        println!(
            "unit {id} finished in {}; `--merge` assembles the report once every unit is",
            args.out.display()
        );
        return Ok(());
    }
    // Assembled units ran elsewhere (a full run's in many stretches): their time is the sum of
    // theirs.
    let wall_seconds = if mode == Mode::Merge || full.is_some() {
        summary
            .values()
            .filter_map(|experiment| experiment["wall_seconds"].as_f64())
            .sum()
    } else {
        started.elapsed().as_secs_f64()
    };
    let code = CodeOrigin::of(&summary, args.allow_mixed)?;
    assemble(&args, summary, report, wall_seconds, &code)
}

/// The code an assembled report's experiments ran from: one commit, or (with `--allow-mixed`)
/// several.
enum CodeOrigin {
    /// Every experiment ran from this commit, all with uncommitted changes to the code or none
    /// (its `dirty` says which; the report then says so).
    One(Provenance),
    /// Experiments ran from these (commit or "uncommitted changes") origins.
    Mixed(Vec<String>),
}

impl CodeOrigin {
    /// The origin of `summary`'s experiments, each of which records its `provenance`; mixed
    /// origins are refused unless `allow_mixed`.
    fn of(
        summary: &serde_json::Map<String, serde_json::Value>,
        allow_mixed: bool,
    ) -> anyhow::Result<Self> {
        let mut origins = std::collections::BTreeMap::<String, Vec<&str>>::new();
        let mut first = None;
        for (name, experiment) in summary {
            let provenance: Option<Provenance> = experiment
                .get("provenance")
                .and_then(|p| serde_json::from_value(p.clone()).ok());
            let origin = match &provenance {
                Some(Provenance {
                    commit: Some(commit),
                    dirty: Some(false),
                    ..
                }) => format!("commit {commit}"),
                Some(Provenance {
                    commit: Some(commit),
                    ..
                }) => format!("commit {commit} with uncommitted changes"),
                _ => "an unrecorded commit".to_string(),
            };
            origins.entry(origin).or_default().push(name);
            first = first.or(provenance);
        }
        if origins.len() == 1
            && let Some(provenance) = first
        {
            return Ok(CodeOrigin::One(provenance));
        }
        let listed: Vec<String> = origins
            .iter()
            .map(|(origin, names)| format!("{} from {origin}", names.join(", ")))
            .collect();
        if !allow_mixed {
            anyhow::bail!(
                "the experiments did not all run from one committed tree: {}; rerun them from \
                 one commit, or pass --allow-mixed to assemble them anyway",
                listed.join("; ")
            );
        }
        Ok(CodeOrigin::Mixed(listed))
    }
}

/// Writes summary.json (the experiments' figures, the claims checked against them) and
/// report.md.
fn assemble(
    args: &ReproduceArgs,
    mut summary: serde_json::Map<String, serde_json::Value>,
    mut report: Report,
    wall_seconds: f64,
    code: &CodeOrigin,
) -> anyhow::Result<()> {
    let report_path = args.out.join("report.md");
    let claims = check_claims(&Summaries::from_json(&json!(summary)));
    summary.insert("claims".into(), json!(claims));
    summary.insert("wall_seconds".into(), json!(wall_seconds));
    match code {
        CodeOrigin::One(provenance) => {
            summary.insert("commit".into(), json!(provenance.commit));
            summary.insert("dirty".into(), json!(provenance.dirty));
            summary.insert("cpu".into(), json!(provenance.cpu));
            summary.insert("date".into(), json!(provenance.date));
        }
        CodeOrigin::Mixed(origins) => {
            summary.insert("commit".into(), serde_json::Value::Null);
            summary.insert("mixed_origins".into(), json!(origins));
        }
    }
    summary.insert("complete".into(), json!(true));
    write_json(&args.out.join("summary.json"), &summary)?;
    report.paragraph(&format!("Wall time: {wall_seconds:.0} s."));
    document(args.quick, code, &claims, report).write(&report_path)?;
    println!(
        "wrote {} and {}",
        report_path.display(),
        args.out.join("summary.json").display()
    );
    Ok(())
}

/// An experiment's summary with its own run time (`wall_seconds`), the code, machine and day
/// it ran on (`provenance`) and its full settings (`settings`) beside its figures.
fn with_run_record(
    mut result: serde_json::Value,
    wall_seconds: f64,
    provenance: &Provenance,
    settings: &serde_json::Value,
) -> serde_json::Value {
    if let Some(object) = result.as_object_mut() {
        object.insert("wall_seconds".into(), json!(wall_seconds));
        object.insert("provenance".into(), json!(provenance));
        object.insert("settings".into(), settings.clone());
    }
    result
}

/// The report: a title, the table of the dissertation's claims against ours, then every
/// experiment's section with its figures.
fn document(quick: bool, code: &CodeOrigin, claims: &[Claim], sections: Report) -> Report {
    let mut document = Report::default();
    if let CodeOrigin::Mixed(origins) = code {
        document.paragraph(&format!(
            "**Assembled from experiments of different code (`--allow-mixed`): {}.**",
            origins.join("; ")
        ));
    }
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
    if let CodeOrigin::One(provenance) = code {
        document.paragraph(&format!("Run from {}.", provenance.shown()));
    }
    document.heading(2, "Claims");
    write_claims(claims, &mut document);
    document.append(sections);
    document
}

/// The summary and report of the chapters run so far, the summary written as each one ends.
struct Chapters<'a> {
    out: &'a Path,
    device: &'a Device,
    summary: &'a mut serde_json::Map<String, serde_json::Value>,
    report: &'a mut Report,
    finished: FinishedExperiments,
    overall: &'a mut OverallProgress,
    /// Whether an experiment not finished before runs (false: `--merge`, which only
    /// assembles).
    may_run: bool,
    /// Whether summary.json is rewritten, marked incomplete, as each experiment ends.
    partial_summaries: bool,
    /// Whether experiments keep the units of work a run before finished in the directory
    /// (`--resume`, `--unit`), not only whole experiments.
    resume_units: bool,
    /// The code, machine and day of this process, recorded in each experiment it runs.
    provenance: &'a Provenance,
    /// The chapter a `--full` reproduction runs, unit by unit: it records the pinned commit
    /// and its units' wall time instead of this process's.
    full: Option<(&'a full_run::Chapter, Arc<FullRun>)>,
}

impl Chapters<'_> {
    /// Records `experiment`'s configuration, runs it (or, resuming, takes what a run before
    /// left), and records its figures in a summary marked incomplete, so a crash or Ctrl-C
    /// keeps the chapters already finished.
    fn run<E: Serialize, R: Serialize>(
        &mut self,
        name: &str,
        experiment: &E,
        run: impl FnOnce(&E, &mut RunContext) -> perceptual_goals::Result<R>,
    ) -> anyhow::Result<()> {
        self.overall.begin(name);
        let kept = self.finished.take(name);
        let ran = kept.is_none();
        let done = match kept {
            Some(done) => {
                self.overall.note(format!("{name}: finished before, kept"));
                done
            }
            None if !self.may_run => anyhow::bail!(
                "--merge: unit {name} is not finished in {}; run it with `--unit {name}`",
                self.out.display()
            ),
            None => {
                let began = Instant::now();
                let mut ctx = RunContext::new(self.out, self.device);
                ctx.resume = self.resume_units;
                ctx.full = self.full.as_ref().map(|(_, full)| full.clone());
                let result = serde_json::to_value(run(experiment, &mut ctx)?)?;
                let (provenance, wall_seconds) = match &self.full {
                    Some((chapter, full)) => full_run::chapter_record(self.out, chapter, full)?,
                    None => (self.provenance.clone(), began.elapsed().as_secs_f64()),
                };
                let config = json!(experiment);
                let done = FinishedExperiment {
                    summary: with_run_record(result, wall_seconds, &provenance, &config),
                    config,
                    report: ctx.report.text().to_string(),
                };
                self.finished.record(name, &done)?;
                done
            }
        };
        self.summary.insert(name.into(), done.summary);
        self.report.append(Report::from_text(done.report));
        if self.partial_summaries {
            let mut partial = self.summary.clone();
            partial.insert("complete".into(), json!(false));
            write_json(&self.out.join("summary.json"), &partial)?;
        }
        self.overall.end(ran);
        Ok(())
    }
}

/// What a finished experiment left for `--resume`: its settings, figures and report section.
#[derive(Serialize, Deserialize)]
struct FinishedExperiment {
    config: serde_json::Value,
    summary: serde_json::Value,
    report: String,
}

/// The experiments of an output directory that are finished (`finished/<name>.json`, each
/// written atomically once the experiment's files are).
struct FinishedExperiments {
    dir: PathBuf,
    kept: std::collections::BTreeMap<String, FinishedExperiment>,
}

impl FinishedExperiments {
    /// Without `keep`, forgets what the directory holds; with it, keeps the finished
    /// experiments, after checking that `settings` (one entry per experiment to run) are those
    /// the directory was started with. A `plan` may also start a directory afresh.
    fn open(
        out: &Path,
        keep: bool,
        plan: bool,
        settings: &serde_json::Map<String, serde_json::Value>,
    ) -> anyhow::Result<Self> {
        let dir = out.join("finished");
        let mut kept = std::collections::BTreeMap::new();
        if plan && !out.join("config.json").exists() {
            return Ok(Self { dir, kept });
        }
        if !keep {
            if dir.exists() {
                std::fs::remove_dir_all(&dir)?;
            }
            return Ok(Self { dir, kept });
        }
        let stored: serde_json::Map<String, serde_json::Value> =
            match std::fs::read_to_string(out.join("config.json")) {
                Ok(text) => serde_json::from_str(&text)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", out.join("config.json").display()))?,
                Err(_) => anyhow::bail!(
                    "{} holds no reproduction to continue (no config.json; `--plan` prepares \
                     one for `--unit`)",
                    out.display()
                ),
            };
        let mut differing = Vec::new();
        for (name, wanted) in settings {
            if let Some(started_with) = stored.get(name) {
                differing_keys(name, started_with, wanted, &mut differing);
            }
        }
        if !differing.is_empty() {
            anyhow::bail!(
                "the settings differ from those {} was started with, at {}; run without \
                 --resume (or plan in another directory) to start again",
                out.display(),
                differing.join(", ")
            );
        }
        for name in settings.keys() {
            let path = dir.join(format!("{name}.json"));
            if let Ok(text) = std::fs::read_to_string(&path) {
                let done: FinishedExperiment = serde_json::from_str(&text)
                    .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
                kept.insert(name.clone(), done);
            }
        }
        Ok(Self { dir, kept })
    }

    fn take(&mut self, name: &str) -> Option<FinishedExperiment> {
        self.kept.remove(name)
    }

    fn record(&self, name: &str, done: &FinishedExperiment) -> anyhow::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        write_json(&self.dir.join(format!("{name}.json")), done)?;
        Ok(())
    }
}

/// The dotted paths (`ilpo.seeds`, `pvo.rl.env_steps`) at which `a` and `b` differ.
pub(super) fn differing_keys(
    path: &str,
    a: &serde_json::Value,
    b: &serde_json::Value,
    out: &mut Vec<String>,
) {
    match (a, b) {
        (serde_json::Value::Object(a), serde_json::Value::Object(b)) => {
            let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
            for key in keys {
                let null = serde_json::Value::Null;
                let (x, y) = (a.get(key).unwrap_or(&null), b.get(key).unwrap_or(&null));
                differing_keys(&format!("{path}.{key}"), x, y, out);
            }
        }
        _ if a != b => out.push(path.to_string()),
        _ => {}
    }
}
