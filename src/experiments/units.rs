//! Units of an experiment's work (an expert and its demonstrations, a step-1 network, one seed's
//! run) kept in its output directory as they finish, so that a resumed reproduction skips what
//! was done instead of starting the experiment again. Each unit's files are written atomically,
//! its record last: a unit is finished exactly when its record exists.

use crate::io::atomic::write_json;
use crate::io::module_file::{load_module, save_module};
use crate::{Error, Result};
use burn::module::Module;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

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
}

impl UnitStore {
    /// The units under `dir`. With `reuse`, units recorded there before are taken as finished;
    /// without it the directory is emptied first, so that no unit of an earlier run with other
    /// settings can be mistaken for one of this run when it is resumed.
    pub fn open(dir: PathBuf, reuse: bool) -> Result<Self> {
        if !reuse && dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
        Ok(Self { dir, reuse })
    }

    fn record_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.json"))
    }

    /// Where unit `id` keeps its network.
    fn network_path(&self, id: &str) -> PathBuf {
        self.dir.join(format!("{id}.bpk"))
    }

    /// Unit `id`'s record, if it finished before and this run reuses finished units.
    pub fn finished<T: DeserializeOwned>(&self, id: &str) -> Result<Option<T>> {
        if !self.reuse {
            return Ok(None);
        }
        let path = self.record_path(id);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return Ok(None);
        };
        let record = serde_json::from_str(&text)
            .map_err(|e| Error::data(&path, format!("not a finished unit's record: {e}")))?;
        println!("unit {id}: finished before, kept");
        Ok(Some(record))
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
        let record = run()?;
        self.record(id, &record)?;
        Ok(record)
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
        let network = train()?;
        self.record_with_network(id, &(), &network)?;
        Ok(network)
    }

    /// Records unit `id` as finished with `record`.
    pub fn record<T: Serialize>(&self, id: &str, record: &T) -> Result<()> {
        write_json(&self.record_path(id), record)?;
        println!("unit {id}: finished");
        Ok(())
    }

    /// Records unit `id` as finished with `record` and `network`, the network first.
    pub fn record_with_network<T: Serialize, M: Module>(
        &self,
        id: &str,
        record: &T,
        network: &M,
    ) -> Result<()> {
        save_module(network, &self.network_path(id))?;
        self.record(id, record)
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
/// give the same summary and report. Returns how many files the first run recorded.
#[cfg(test)]
pub(crate) fn assert_a_resume_redoes_only_a_dropped_unit<S: Serialize>(
    units_under: &str,
    dropped: &str,
    run: impl Fn(&mut super::RunContext) -> Result<S>,
) -> usize {
    let device = crate::device::ndarray();
    let out = tempfile::tempdir().unwrap();
    let mut first = super::RunContext::new(out.path(), &device);
    let summary = serde_json::to_value(run(&mut first).unwrap()).unwrap();
    let units = out.path().join(units_under);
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

    #[test]
    fn a_recorded_unit_is_finished_only_for_a_run_that_reuses_units() {
        let dir = tempfile::tempdir().unwrap();
        let units = UnitStore::open(dir.path().join("units"), false).unwrap();
        assert_eq!(units.finished::<Vec<f64>>("a").unwrap(), None);
        units.record("a", &vec![1.5, 2.0]).unwrap();
        assert_eq!(units.finished::<Vec<f64>>("a").unwrap(), None, "not reused");

        let resumed = UnitStore::open(dir.path().join("units"), true).unwrap();
        assert_eq!(
            resumed.finished::<Vec<f64>>("a").unwrap(),
            Some(vec![1.5, 2.0])
        );
        assert_eq!(resumed.finished::<Vec<f64>>("b").unwrap(), None);

        // A run that does not resume starts from no finished units at all.
        let fresh = UnitStore::open(dir.path().join("units"), false).unwrap();
        assert!(!fresh.dir().join("a.json").exists());
    }

    #[test]
    fn once_runs_a_unit_only_when_no_run_before_finished_it() {
        let dir = tempfile::tempdir().unwrap();
        let units = UnitStore::open(dir.path().join("units"), true).unwrap();
        assert_eq!(units.once("a", || Ok(1.5)).unwrap(), 1.5);
        let rerun = units.once("a", || -> Result<f64> { panic!("ran again") });
        assert_eq!(rerun.unwrap(), 1.5);
    }

    #[test]
    fn a_corrupt_record_is_an_error_naming_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let units = UnitStore::open(dir.path().to_path_buf(), true).unwrap();
        std::fs::write(dir.path().join("a.json"), "{ not json").unwrap();
        let error = units.finished::<Vec<f64>>("a").unwrap_err().to_string();
        assert!(error.contains("a.json"), "{error}");
    }
}
