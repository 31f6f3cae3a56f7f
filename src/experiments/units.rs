//! Units of an experiment's work (an expert and its demonstrations, a step-1 network, one seed's
//! run) kept in its output directory as they finish, so that a resumed reproduction skips what
//! was done instead of starting the experiment again. Each unit's files are written atomically,
//! its record last: a unit is finished exactly when its record exists. A record says how the
//! unit ran ([`UnitRun`]): one with other settings, or a stale one in a full run, runs again.

use super::RunContext;
use super::full_run::{FullRun, UnitSlices};
use super::unit_record::{UnitFile, UnitRun, read_unit_file, settings_hash};
use crate::io::atomic::write_json;
use crate::io::module_file::{load_module, save_module};
use crate::io::provenance::{Provenance, utc_now};
use crate::{Error, Result};
use burn::module::Module;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

/// `name` for an experiment's first seed `first`, `<name>_seed<N>` for another seed: the unit ids
/// and folders of a training repeated over seeds, the first keeping the name it had alone.
pub fn seeded_name(name: &str, seed: u64, first: u64) -> String {
    if seed == first {
        name.to_string()
    } else {
        format!("{name}_seed{seed}")
    }
}

/// The finished units under one directory.
pub struct UnitStore {
    dir: PathBuf,
    reuse: bool,
    /// [`settings_hash`] of the experiment's settings, which every record carries.
    settings: String,
    /// The code and machine this process runs on.
    provenance: Provenance,
    full: Option<Arc<FullRun>>,
}

/// A unit that was let start: the start of its wall time.
pub struct Started {
    id: String,
    at: Instant,
}

impl UnitStore {
    /// The units under `dir` of an experiment run with `settings` in `ctx`. When `ctx`
    /// resumes, units recorded there before are taken as finished; otherwise the directory is
    /// emptied first, so that no unit of an earlier run with other settings can be mistaken for
    /// one of this run when it is resumed. In a full run (`ctx.full`) units start only as its
    /// budget lets them.
    pub fn open(dir: PathBuf, ctx: &RunContext, settings: &impl Serialize) -> Result<Self> {
        let reuse = ctx.resume;
        if !reuse && dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        let settings = serde_json::to_value(settings).map_err(|e| Error::Config(e.to_string()))?;
        Ok(Self {
            dir,
            reuse,
            settings: settings_hash(&settings),
            provenance: Provenance::of_this_build(),
            full: ctx.full.clone(),
        })
    }

    fn record_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.json"))
    }

    /// Where unit `id` keeps its network.
    fn network_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.bpk"))
    }

    /// Unit `id`'s record, if it finished before with these settings (and, in a full run, is
    /// not stale) and this run reuses finished units.
    pub fn finished<T: DeserializeOwned>(&self, id: &str) -> Result<Option<T>> {
        if !self.reuse {
            return Ok(None);
        }
        let Some(file) = read_unit_file::<T>(&self.record_path(id))? else {
            return Ok(None);
        };
        if file.run.settings != self.settings {
            println!("unit {id}: recorded with other settings, runs again");
            return Ok(None);
        }
        if let Some(stale) = self
            .full
            .as_ref()
            .and_then(|full| full.rerun_because(&file.run.provenance))
        {
            println!("unit {id}: stale ({stale}), runs again");
            return Ok(None);
        }
        println!("unit {id}: finished before, kept");
        Ok(Some(file.record))
    }

    /// Lets unit `id` start: in a full run with a budget, only if its estimate ends within it
    /// ([`Error::OutOfBudget`] otherwise).
    pub fn begin(&self, id: &str) -> Result<Started> {
        if let Some(full) = &self.full {
            full.admit(id)?;
        }
        Ok(Started {
            id: id.to_string(),
            at: Instant::now(),
        })
    }

    /// Unit `id`'s slices, for a training the budget of a full run may cut
    /// ([`super::full_run::train_in_slices`]).
    pub fn slices(&self, id: &str) -> Option<UnitSlices> {
        self.full.as_ref()?.slices(id)
    }

    /// Unit `id`'s record: the one a run before left, or else `run`'s, recorded.
    pub fn once<T: Serialize + DeserializeOwned>(
        &self,
        id: &str,
        run: impl FnOnce() -> Result<T>,
    ) -> Result<T> {
        if let Some(done) = self.finished(id)? {
            return Ok(done);
        }
        let started = self.begin(id)?;
        let record = run()?;
        self.record(started, &record)?;
        Ok(record)
    }

    /// The records of units `ids` that run as one computation (seeds trained in lockstep):
    /// those finished before are kept, and `run` gets the positions in `ids` of the others and
    /// returns their records in that order. Each is recorded with the group's wall time.
    pub fn once_together<T: Serialize + DeserializeOwned>(
        &self,
        ids: &[String],
        run: impl FnOnce(&[usize]) -> Result<Vec<T>>,
    ) -> Result<Vec<T>> {
        let mut records = ids
            .iter()
            .map(|id| self.finished(id))
            .collect::<Result<Vec<Option<T>>>>()?;
        let missing: Vec<usize> = (0..ids.len()).filter(|&i| records[i].is_none()).collect();
        if !missing.is_empty() {
            let started = missing
                .iter()
                .map(|&i| self.begin(&ids[i]))
                .collect::<Result<Vec<_>>>()?;
            let fresh = run(&missing)?;
            if fresh.len() != missing.len() {
                return Err(Error::Model(format!(
                    "{} units ran together but {} records came back",
                    missing.len(),
                    fresh.len()
                )));
            }
            for ((&i, started), record) in missing.iter().zip(started).zip(fresh) {
                self.record(started, &record)?;
                records[i] = Some(record);
            }
        }
        Ok(records.into_iter().flatten().collect())
    }

    /// Unit `id`'s record and its network (loaded into `fresh`, built with the same config).
    pub fn finished_with_network<T: DeserializeOwned, M: Module>(
        &self,
        id: &str,
        fresh: M,
    ) -> Result<Option<(T, M)>> {
        match self.finished(id)? {
            Some(record) => Ok(Some((record, load_module(fresh, &self.network_path(id))?))),
            None => Ok(None),
        }
    }

    /// Unit `id`'s network: the one a run before left, loaded into `fresh()`, or else
    /// `train`'s, recorded.
    pub fn network_once<M: Module>(
        &self,
        id: &str,
        fresh: impl FnOnce() -> Result<M>,
        train: impl FnOnce() -> Result<M>,
    ) -> Result<M> {
        if self.finished::<()>(id)?.is_some() {
            return load_module(fresh()?, &self.network_path(id));
        }
        let started = self.begin(id)?;
        let network = train()?;
        self.record_with_network(started, &(), &network)?;
        Ok(network)
    }

    /// Records the unit `started` as finished with `record`, its wall time and how it ran.
    pub fn record<T: Serialize>(&self, started: Started, record: &T) -> Result<()> {
        let Started { id, at } = started;
        let run = UnitRun {
            provenance: Provenance {
                date: utc_now(),
                ..self.provenance.clone()
            },
            settings: self.settings.clone(),
            pin: self.full.as_ref().map(|full| full.pin_commit().to_string()),
            wall_seconds: at.elapsed().as_secs_f64(),
        };
        write_json(&self.record_path(&id), &UnitFile { run, record })?;
        if let Some(full) = &self.full {
            full.finished(&id);
        }
        println!("unit {id}: finished");
        Ok(())
    }

    /// Records the unit `started` as finished with `record` and `network`, the network first.
    pub fn record_with_network<T: Serialize, M: Module>(
        &self,
        started: Started,
        record: &T,
        network: &M,
    ) -> Result<()> {
        save_module(network, &self.network_path(&started.id))?;
        self.record(started, record)
    }

    /// Whether this run keeps the units finished before (and continues partly done ones).
    pub fn reuses(&self) -> bool {
        self.reuse
    }

    /// The directory the units are kept in.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

/// Runs an experiment into a fresh directory, drops unit `dropped`'s record and resumes: the
/// resumed run must compute that unit again, leave every other unit's files as they were, and
/// give the same summary and report. The units the first run recorded must be `planned`'s.
/// Returns how many files the first run recorded.
#[cfg(test)]
pub(crate) fn assert_a_resume_redoes_only_a_dropped_unit<S: Serialize>(
    units_under: &str,
    dropped: &str,
    planned: &[super::plan::PlannedUnit],
    run: impl Fn(&mut super::RunContext) -> Result<S>,
) -> usize {
    let device = crate::device::ndarray();
    let out = tempfile::tempdir().unwrap();
    let mut first = super::RunContext::new(out.path(), &device);
    let summary = serde_json::to_value(run(&mut first).unwrap()).unwrap();
    // The claims read the summary back as this version's (`summary.json` keys it by experiment).
    let experiment = units_under.split('/').next().unwrap();
    let read = super::Summaries::from_json(&serde_json::json!({ experiment: summary.clone() }));
    let claims = super::check_claims(&read);
    assert!(
        !claims.is_empty()
            && claims
                .iter()
                .all(|c| c.claim != "every claim of the chapter"),
        "{claims:?}"
    );
    let units = out.path().join(units_under);
    super::plan::assert_recorded_units_are_planned(&units, planned);
    let written = |name: &std::ffi::OsStr| {
        std::fs::metadata(units.join(name))
            .unwrap()
            .modified()
            .unwrap()
    };
    let names: Vec<_> = std::fs::read_dir(&units)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    let record = units.join(format!("{dropped}.json"));
    assert!(record.exists(), "{dropped} is a unit: {names:?}");
    // The dropped unit's files (its record, and its network if it has one) are written again.
    let of_dropped = |name: &std::ffi::OsStr| Path::new(name).file_stem() == Some(dropped.as_ref());
    let kept: Vec<_> = names
        .iter()
        .filter(|name| !of_dropped(name))
        .map(|name| (written(name), name.clone()))
        .collect();

    std::fs::remove_file(&record).unwrap();
    let mut resumed = super::RunContext::new(out.path(), &device);
    resumed.resume = true;
    let again = serde_json::to_value(run(&mut resumed).unwrap()).unwrap();
    assert!(
        record.exists(),
        "the dropped unit ran again and was recorded"
    );
    for (when, name) in &kept {
        assert_eq!(written(name), *when, "{name:?} was kept, not written again");
    }
    assert_eq!(again, summary);
    assert_eq!(resumed.report.text(), first.report.text());
    names.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The units under `dir/units` of a run with settings `settings`, reusing finished ones
    /// with `reuse`.
    fn store(dir: &Path, reuse: bool, settings: &str) -> UnitStore {
        let device = crate::device::ndarray();
        let mut ctx = RunContext::new(dir, &device);
        ctx.resume = reuse;
        UnitStore::open(dir.join("units"), &ctx, &settings).unwrap()
    }

    #[test]
    fn a_recorded_unit_is_finished_only_for_a_run_that_reuses_units() {
        let dir = tempfile::tempdir().unwrap();
        let units = store(dir.path(), false, "s");
        assert_eq!(units.finished::<Vec<f64>>("a").unwrap(), None);
        units
            .record(units.begin("a").unwrap(), &vec![1.5, 2.0])
            .unwrap();
        assert_eq!(units.finished::<Vec<f64>>("a").unwrap(), None, "not reused");

        let resumed = store(dir.path(), true, "s");
        assert_eq!(
            resumed.finished::<Vec<f64>>("a").unwrap(),
            Some(vec![1.5, 2.0])
        );
        assert_eq!(resumed.finished::<Vec<f64>>("b").unwrap(), None);

        // A run that does not resume starts from no finished units at all.
        let fresh = store(dir.path(), false, "s");
        assert!(!fresh.dir().join("a.json").exists());
    }

    #[test]
    fn once_runs_a_unit_only_when_no_run_before_finished_it() {
        let dir = tempfile::tempdir().unwrap();
        let units = store(dir.path(), true, "s");
        assert_eq!(units.once("a", || Ok(1.5)).unwrap(), 1.5);
        let rerun = units.once("a", || -> Result<f64> { panic!("ran again") });
        assert_eq!(rerun.unwrap(), 1.5);
    }

    #[test]
    fn units_run_together_run_only_those_not_finished_and_keep_their_order() {
        let dir = tempfile::tempdir().unwrap();
        let units = store(dir.path(), true, "s");
        units.once("b", || Ok(20.0)).unwrap();
        let ids: Vec<String> = ["a", "b", "c"].map(String::from).to_vec();
        let records = units
            .once_together(&ids, |missing| {
                assert_eq!(missing, [0, 2], "b finished before");
                Ok(missing.iter().map(|&i| i as f64).collect())
            })
            .unwrap();
        assert_eq!(records, vec![0.0, 20.0, 2.0]);
        let again = units.once_together(&ids, |_| -> Result<Vec<f64>> { panic!("ran again") });
        assert_eq!(again.unwrap(), records);
        let short = units.once_together(&["d".to_string(), "e".to_string()], |_| Ok(vec![1.0]));
        assert!(
            short
                .unwrap_err()
                .to_string()
                .contains("2 units ran together but 1")
        );
        assert!(
            !dir.path().join("units/d.json").exists(),
            "nothing recorded"
        );
    }

    #[test]
    fn a_record_says_how_its_unit_ran_and_other_settings_run_it_again() {
        let dir = tempfile::tempdir().unwrap();
        let units = store(dir.path(), true, "s");
        units.once("a", || Ok(1.5)).unwrap();
        let run = crate::experiments::unit_record::read_unit_run(&dir.path().join("units/a.json"))
            .unwrap()
            .unwrap();
        assert_eq!(run.provenance.commit, Provenance::of_this_build().commit);
        assert_eq!(run.settings, settings_hash(&serde_json::json!("s")));
        assert_eq!(run.pin, None, "no full run");
        assert!(run.wall_seconds >= 0.0);
        let other = store(dir.path(), true, "t");
        assert_eq!(other.once("a", || Ok(2.5)).unwrap(), 2.5, "ran again");
    }

    #[test]
    fn a_corrupt_record_is_an_error_naming_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let units = store(dir.path(), true, "s");
        std::fs::write(dir.path().join("units/a.json"), "{ not json").unwrap();
        let error = units.finished::<Vec<f64>>("a").unwrap_err().to_string();
        assert!(error.contains("a.json"), "{error}");
    }
}
