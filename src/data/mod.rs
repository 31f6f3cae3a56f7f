//! Demonstrations: episodes of observations without actions (actions optional, for BC only),
//! the formats they load from, and the datasets trainers draw from them.
//!
//! Formats:
//! - the dataset directory `pgs demos` writes ([`dataset_dir`]): `demos.json`, one `.npy` array
//!   of observations per episode, and actions in a separate folder that only BC reads;
//! - a folder of per-episode `.npy` arrays of vector states ([`npy`]);
//! - a folder of episodes, each a folder of PNG frames in name order ([`frames`]); any real video
//!   split into frames works.
//!
//! [`pictures`] reads single pictures (PNG folders, `.npy` arrays), for data that is not episodes.

pub mod dataset_dir;
mod demonstrations;
pub mod frames;
mod maze_expert;
pub mod npy;
pub mod pictures;
mod platformer_expert;
mod record;

pub use demonstrations::{Demonstrations, Episode};
pub use maze_expert::record_maze_episode;
pub use platformer_expert::record_platformer_demonstrations;
pub use record::record_demonstrations;

use crate::{Error, Result};
use std::path::Path;

/// The layouts demonstrations load from.
enum Layout {
    DatasetDir,
    Npy,
    Frames,
}

/// Which layout `path` holds, or an error naming what it should hold.
fn layout(path: &Path) -> Result<Layout> {
    if !std::fs::metadata(path)
        .map_err(|e| Error::io(path, e))?
        .is_dir()
    {
        return Err(Error::data(path, "not a directory of demonstrations"));
    }
    if path.join(dataset_dir::MANIFEST).is_file() {
        return Ok(Layout::DatasetDir);
    }
    let entries = sorted_entries(path)?;
    if entries
        .iter()
        .any(|p| p.extension().is_some_and(|e| e == "npy"))
    {
        Ok(Layout::Npy)
    } else if entries.iter().any(|p| p.is_dir()) {
        Ok(Layout::Frames)
    } else {
        Err(Error::data(
            path,
            format!(
                "no demonstrations found: expected {}, .npy episodes or folders of PNG frames",
                dataset_dir::MANIFEST
            ),
        ))
    }
}

/// Loads demonstrations from any supported layout, detected from what `path` holds.
pub fn load(path: &Path) -> Result<Demonstrations> {
    match layout(path)? {
        Layout::DatasetDir => dataset_dir::load(path),
        Layout::Npy => npy::load_episodes(path),
        Layout::Frames => frames::load_episodes(path),
    }
}

/// Loads demonstrations with their actions, for behavioural cloning. Only the dataset
/// directories `pgs demos` writes record actions, so the other layouts are an error that says
/// so rather than one about a missing manifest.
pub fn load_with_actions(path: &Path) -> Result<Demonstrations> {
    match layout(path)? {
        Layout::DatasetDir => dataset_dir::load_with_actions(path),
        Layout::Npy | Layout::Frames => Err(Error::data(
            path,
            "BC needs actions; these demonstrations have none (they hold observations only; \
             pgs demos records the actions beside them)",
        )),
    }
}

/// The entries of a directory in name order (frames and episodes are ordered by name).
pub(crate) fn sorted_entries(dir: &Path) -> Result<Vec<std::path::PathBuf>> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| Error::io(dir, e))?
        .map(|e| e.map(|e| e.path()).map_err(|e| Error::io(dir, e)))
        .collect::<Result<_>>()?;
    entries.sort();
    Ok(entries)
}
