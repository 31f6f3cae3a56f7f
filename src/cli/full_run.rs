//! `pgs reproduce EXP --full ...`: one chapter at the dissertation's scale, unit by unit, in an
//! output directory committed with the repository (`results/full/EXP`): its plan, its status,
//! its pin, the checks before a stretch of units runs and before its report is assembled, and
//! the message a stretch that ran out of time ends with (docs/long-runs.md, "Dissertation
//! scale, unit by unit").

use anyhow::bail;
use perceptual_goals::experiments::budget::Budget;
use perceptual_goals::experiments::full_run::FullRun;
use perceptual_goals::experiments::pin::{PIN_FILE, Pin, PinnedCode, Stale};
use perceptual_goals::experiments::plan::PlannedUnit;
use perceptual_goals::experiments::unit_record::{UnitRun, read_unit_run, settings_hash};
use perceptual_goals::io::provenance::{Cpu, Provenance, utc_now};
use perceptual_goals::io::same_code::code_differs;
use perceptual_goals::train::learner::last_checkpoint_epoch;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One chapter of a full run: its experiment's name, settings and planned units.
pub struct Chapter {
    pub name: &'static str,
    pub settings: serde_json::Value,
    pub units: Vec<PlannedUnit>,
}

impl Chapter {
    fn record_path(&self, out: &Path, id: &str) -> PathBuf {
        out.join(self.name).join("units").join(format!("{id}.json"))
    }

    /// Trainings the experiment runs at once, which its estimates assume.
    fn workers(&self) -> f64 {
        self.settings["workers"].as_u64().unwrap_or(1).max(1) as f64
    }
}

/// What `--full` was asked for.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// List the units (`--plan`).
    Plan,
    /// Say which are done (`--status`).
    Status,
    /// Pin the chapter to this checkout's commit (`--pin`).
    Pin,
    /// Run the units (with `resume`, keeping those finished), within a budget if one is given.
    Run {
        resume: bool,
        budget_minutes: Option<f64>,
    },
    /// Assemble the report from the finished units.
    Merge { allow_mixed: bool },
}

/// What is left after a step's checks.
pub enum Next {
    Done,
    /// Run the experiment as this full run.
    Run(Arc<FullRun>),
}

/// Takes `step` for `chapter` in `out`: plans, statuses and pins are done here; a run or a
/// merge is checked and handed back as the [`FullRun`] the experiment runs in.
pub fn prepare(step: Step, out: &Path, chapter: &Chapter) -> anyhow::Result<Next> {
    match step {
        Step::Plan => print_plan(chapter)?,
        Step::Status => print_status(out, chapter)?,
        Step::Pin => pin(out, chapter)?,
        Step::Run {
            resume,
            budget_minutes,
        } => return run_checks(out, chapter, resume, budget_minutes),
        Step::Merge { allow_mixed } => return merge_checks(out, chapter, allow_mixed),
    }
    Ok(Next::Done)
}

/// Seconds as a person reads them: `45 s`, `17 min`, `2.7 h`.
fn shown(seconds: f64) -> String {
    if seconds < 90.0 {
        format!("{seconds:.0} s")
    } else if seconds < 90.0 * 60.0 {
        format!("{:.0} min", seconds / 60.0)
    } else {
        format!("{:.1} h", seconds / 3600.0)
    }
}

fn print_plan(chapter: &Chapter) -> anyhow::Result<()> {
    let total: f64 = chapter.units.iter().map(|u| u.estimate_seconds).sum();
    let plan = json!({
        "experiment": chapter.name,
        "workers": chapter.workers(),
        "estimated_hours": total / chapter.workers() / 3600.0,
        "estimates": "wall seconds on two cores beside the trainings the experiment runs at \
                      once; docs/long-runs.md says where each comes from",
        "units": chapter.units,
    });
    println!("{}", serde_json::to_string_pretty(&plan)?);
    Ok(())
}

/// Where a unit stands against the chapter's pin.
enum State {
    ToDo,
    Done(UnitRun),
    Stale(UnitRun, Stale),
    OtherSettings,
}

/// Every planned unit's state, and the epochs a sliced training has checkpointed.
fn judge<'a>(
    out: &Path,
    chapter: &'a Chapter,
    pin: Option<&Pin>,
) -> anyhow::Result<Vec<(&'a PlannedUnit, State, usize)>> {
    let here = Provenance::of_this_build();
    let settings = pin.map_or_else(
        || settings_hash(&chapter.settings),
        |p| p.settings_hash.clone(),
    );
    let commit = pin
        .map(|p| p.commit.clone())
        .or(here.commit)
        .unwrap_or_default();
    let pinned = PinnedCode::of_this_build(&commit);
    let mut judged = Vec::new();
    for unit in &chapter.units {
        let state = match read_unit_run(&chapter.record_path(out, &unit.id))? {
            None => State::ToDo,
            Some(run) if run.settings != settings => State::OtherSettings,
            Some(run) => match pinned.stale(&run.provenance) {
                Some(stale) => State::Stale(run, stale),
                None => State::Done(run),
            },
        };
        let epochs = unit.slices.as_ref().map_or(0, |slices| {
            last_checkpoint_epoch(&out.join(&slices.learner_dir)).unwrap_or(0)
        });
        judged.push((unit, state, epochs));
    }
    Ok(judged)
}

fn print_status(out: &Path, chapter: &Chapter) -> anyhow::Result<()> {
    let pin = Pin::read(out)?;
    match &pin {
        Some(pin) => println!(
            "{} at the dissertation's scale in {}: pinned at commit {} ({PIN_FILE})",
            chapter.name,
            out.display(),
            pin.commit
        ),
        None => println!(
            "{} at the dissertation's scale in {}: not pinned yet (`--pin`, or the first unit \
             pins it); units judged against this checkout",
            chapter.name,
            out.display()
        ),
    }
    let (mut counts, mut left) = ([0usize; 4], 0.0);
    for (unit, state, epochs) in judge(out, chapter, pin.as_ref())? {
        let (label, detail) = match &state {
            State::Done(run) => {
                counts[0] += 1;
                let mut detail = format!("took {}", shown(run.wall_seconds));
                if let (Some(pin), Some(ran_under)) = (&pin, &run.pin)
                    && *ran_under != pin.commit
                {
                    detail += &format!(", ran under pin {ran_under}");
                }
                ("done", detail)
            }
            State::ToDo => {
                counts[1] += 1;
                left += unit.seconds_left(epochs);
                let detail = match (&unit.slices, &unit.note) {
                    (Some(slices), _) if epochs > 0 => {
                        format!("{epochs} of {} epochs checkpointed", slices.epochs)
                    }
                    (Some(slices), _) => format!(
                        "in slices ending after epochs {}",
                        slices
                            .ends
                            .iter()
                            .map(|end| end.to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                    (None, Some(note)) => note.clone(),
                    (None, None) => String::new(),
                };
                ("to do", detail)
            }
            State::Stale(_, stale) => {
                counts[2] += 1;
                left += unit.estimate_seconds;
                ("stale", stale.to_string())
            }
            State::OtherSettings => {
                counts[3] += 1;
                left += unit.estimate_seconds;
                (
                    "other settings",
                    "recorded with other settings than the pin's".into(),
                )
            }
        };
        let detail = if detail.is_empty() {
            detail
        } else {
            format!(": {detail}")
        };
        println!(
            "  {label:<14} {:>8}  {}{detail}",
            shown(unit.estimate_seconds),
            unit.id
        );
    }
    let total: f64 = chapter.units.iter().map(|u| u.estimate_seconds).sum();
    println!(
        "done {} of {}, to do {}, stale {}, other settings {}; estimated time left {} ({} for \
         every unit, {} at a time)",
        counts[0],
        chapter.units.len(),
        counts[1],
        counts[2],
        counts[3],
        shown(left / chapter.workers()),
        shown(total / chapter.workers()),
        chapter.workers()
    );
    Ok(())
}

/// This checkout's commit, which must be known to pin or judge a full run.
fn this_commit() -> anyhow::Result<(String, bool)> {
    let here = Provenance::of_this_build();
    match here.commit {
        Some(commit) => Ok((commit, here.dirty != Some(false))),
        None => bail!("a full run needs a git checkout: its units record the commit they ran from"),
    }
}

/// The pin of this checkout's commit and the chapter's settings.
fn pin_here(chapter: &Chapter, commit: String) -> Pin {
    Pin {
        experiment: chapter.name.to_string(),
        commit,
        settings_hash: settings_hash(&chapter.settings),
        settings: chapter.settings.clone(),
    }
}

/// Refuses settings other than the pin's, naming the keys that differ.
fn check_settings(out: &Path, chapter: &Chapter, pin: &Pin) -> anyhow::Result<()> {
    if pin.settings_hash == settings_hash(&chapter.settings) {
        return Ok(());
    }
    let mut differing = Vec::new();
    super::reproduce::differing_keys(
        chapter.name,
        &pin.settings,
        &chapter.settings,
        &mut differing,
    );
    bail!(
        "the settings differ from those {} is pinned with, at {}; run with the pin's \
         (its `settings`), or start the chapter again in another directory",
        out.join(PIN_FILE).display(),
        differing.join(", ")
    )
}

fn pin(out: &Path, chapter: &Chapter) -> anyhow::Result<()> {
    let (commit, dirty) = this_commit()?;
    if dirty {
        bail!(
            "this checkout has uncommitted changes to the code: commit them, then pin its commit"
        );
    }
    let wanted = pin_here(chapter, commit);
    if let Some(pinned) = Pin::read(out)? {
        if pinned == wanted {
            println!(
                "{} is pinned at commit {} already",
                chapter.name, pinned.commit
            );
            return Ok(());
        }
        check_settings(out, chapter, &pinned)?;
        bail!(
            "{} is pinned at commit {}; its units ran under that pin, so another would mix \
             them: remove {} (and the units) to start the chapter again",
            chapter.name,
            pinned.commit,
            out.join(PIN_FILE).display()
        );
    }
    std::fs::create_dir_all(out)?;
    wanted.write(out)?;
    println!(
        "pinned {} at commit {} in {}; commit it with the units",
        chapter.name,
        wanted.commit,
        out.join(PIN_FILE).display()
    );
    Ok(())
}

/// Refuses to run units from a checkout whose code differs from the pin's: every one would be
/// stale. Returns whether this checkout has uncommitted changes (its units will be stale).
fn check_this_code(pin: &Pin, allow_other: bool) -> anyhow::Result<bool> {
    let (commit, dirty) = this_commit()?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if !allow_other && code_differs(root, &commit, &pin.commit)? {
        bail!(
            "this checkout (commit {commit}) differs from the pin (commit {}) in the \
             experiments' code: what it ran would be stale. Run from a worktree at the pin \
             (`git worktree add ../pgs-pin {}`, docs/long-runs.md)",
            pin.commit,
            pin.commit
        );
    }
    if dirty {
        println!(
            "warning: this checkout has uncommitted changes: what it records stands for no \
             commit (its units are stale; stale units are kept as they are)"
        );
    }
    Ok(dirty)
}

fn run_checks(
    out: &Path,
    chapter: &Chapter,
    resume: bool,
    budget_minutes: Option<f64>,
) -> anyhow::Result<Next> {
    let recorded = chapter
        .units
        .iter()
        .filter(|unit| chapter.record_path(out, &unit.id).exists())
        .count();
    if !resume && recorded > 0 {
        bail!(
            "{} holds {recorded} finished units of {}: continue them with --resume, or remove \
             the directory to start the chapter again",
            out.display(),
            chapter.name
        );
    }
    if !resume && out.join(PIN_FILE).exists() {
        std::fs::remove_file(out.join(PIN_FILE))?;
    }
    let pin = match Pin::read(out)? {
        Some(pin) => pin,
        None => {
            let pin = pin_here(chapter, this_commit()?.0);
            std::fs::create_dir_all(out)?;
            pin.write(out)?;
            println!("pinned {} at commit {}", chapter.name, pin.commit);
            pin
        }
    };
    check_settings(out, chapter, &pin)?;
    let dirty = check_this_code(&pin, false)?;
    let budget = budget_minutes.map(Budget::minutes);
    let full = FullRun::new(&pin, chapter.units.clone(), budget, dirty);
    Ok(Next::Run(Arc::new(full)))
}

fn merge_checks(out: &Path, chapter: &Chapter, allow_mixed: bool) -> anyhow::Result<Next> {
    let Some(pin) = Pin::read(out)? else {
        bail!(
            "{} holds no pinned chapter ({PIN_FILE}) to assemble",
            out.display()
        );
    };
    check_settings(out, chapter, &pin)?;
    let (mut missing, mut other_settings, mut stale, mut mixed) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (unit, state, _) in judge(out, chapter, Some(&pin))? {
        let id = unit.id.clone();
        let run = match state {
            State::ToDo => {
                missing.push(id);
                continue;
            }
            State::OtherSettings => {
                other_settings.push(id);
                continue;
            }
            State::Stale(run, why) => {
                stale.push(format!("{id} ({why})"));
                run
            }
            State::Done(run) => run,
        };
        if let Some(ran_under) = run.pin.filter(|ran_under| *ran_under != pin.commit) {
            mixed.push(format!("{} (pin {ran_under})", unit.id));
        }
    }
    let mut problems = Vec::new();
    if !missing.is_empty() {
        problems.push(format!("not finished: {}", missing.join(", ")));
    }
    if !other_settings.is_empty() {
        problems.push(format!(
            "recorded with other settings than the pin's: {}",
            other_settings.join(", ")
        ));
    }
    if !allow_mixed && !stale.is_empty() {
        problems.push(format!("stale: {}", stale.join(", ")));
    }
    if !allow_mixed && !mixed.is_empty() {
        problems.push(format!(
            "mixed pins, the chapter is pinned at {}: {}",
            pin.commit,
            mixed.join(", ")
        ));
    }
    if !problems.is_empty() {
        bail!(
            "--merge: {} cannot be assembled from {}: {}{}",
            chapter.name,
            out.display(),
            problems.join("; "),
            if allow_mixed {
                ""
            } else {
                " (--allow-mixed takes stale units and mixed pins anyway)"
            }
        );
    }
    check_this_code(&pin, allow_mixed)?;
    // Every unit is finished: none may start, whatever the experiment asks for.
    let full = FullRun::new(
        &pin,
        chapter.units.clone(),
        Some(Budget::minutes(0.0)),
        allow_mixed,
    );
    Ok(Next::Run(Arc::new(full)))
}

/// The code, machine and day of a chapter assembled from its units, and their wall time:
/// the pinned commit (with uncommitted changes where a unit was stale), this machine, now, and
/// the sum of the units' times.
pub fn chapter_record(
    out: &Path,
    chapter: &Chapter,
    full: &FullRun,
) -> anyhow::Result<(Provenance, f64)> {
    let (mut wall_seconds, mut stale) = (0.0, false);
    for unit in &chapter.units {
        if let Some(run) = read_unit_run(&chapter.record_path(out, &unit.id))? {
            wall_seconds += run.wall_seconds;
            stale |= full.stale(&run.provenance).is_some();
        }
    }
    let provenance = Provenance {
        commit: Some(full.pin_commit().to_string()),
        dirty: Some(stale),
        cpu: Cpu::detect(),
        date: utc_now(),
    };
    Ok((provenance, wall_seconds))
}

/// The end of a stretch that ran out of time: which unit it stopped before, which units it
/// finished and which are left.
pub fn stopped(out: &Path, chapter: &Chapter, full: &FullRun) -> anyhow::Result<()> {
    let Some(budget) = full.budget() else {
        bail!("a run without a time budget stopped for its budget");
    };
    let finished = budget.finished_units();
    let pin = Pin::read(out)?;
    // Stale units are left too, unless this run keeps them.
    let left: Vec<String> = judge(out, chapter, pin.as_ref())?
        .into_iter()
        .filter(|(_, state, _)| match state {
            State::Done(_) => false,
            State::Stale(run, _) => full.rerun_because(&run.provenance).is_some(),
            State::ToDo | State::OtherSettings => true,
        })
        .map(|(unit, _, _)| unit.id.clone())
        .collect();
    let (unit, seconds) = budget.refused().unwrap_or_default();
    println!(
        "stopped before unit {unit} (estimated {}; {:.0} min of the budget left)",
        shown(seconds),
        budget.minutes_left()
    );
    println!(
        "finished in this stretch, {}: {}",
        finished.len(),
        if finished.is_empty() {
            "none".into()
        } else {
            finished.join(", ")
        }
    );
    println!("left, {}: {}", left.len(), left.join(", "));
    println!(
        "commit the finished units ({}), then continue with the same command",
        out.join(chapter.name).join("units").display()
    );
    Ok(())
}
