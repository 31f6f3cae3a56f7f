//! A user's CDPR data on disk. Goals: a folder with one sub-folder of PNG pictures per goal,
//! named by the goal's id, or one `<goal id>.npy` array of pictures per goal. States: either a
//! folder with one sub-folder of PNG pictures per goal id (each picture satisfies its folder's
//! goal), or a folder of PNG pictures or one `.npy` array of pictures, together with a CSV file
//! whose header is `state,goals` and whose every row names a state (the PNG's file name, or the
//! array's row from 0) and the ids of the goals it satisfies, separated by `;` (none: empty).
//! Arrays are `[N, H, W, C]` of uint8, `C` 3 or 1; pictures become RGB.

use super::UserGoalData;
use crate::data::pictures::{read_npy_pictures, read_png_pictures};
use crate::data::sorted_entries;
use crate::{Error, Result};
use image::RgbImage;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A picture and where it came from, for errors.
type Sourced = (PathBuf, RgbImage);

/// Loads goals from `goals` and states from `states`, with the goals they satisfy from the CSV
/// file `satisfies` or, without it, from the states' sub-folders. Every problem is an error that
/// names the file or folder at fault.
pub fn load_user_goals(
    goals: &Path,
    states: &Path,
    satisfies: Option<&Path>,
) -> Result<UserGoalData> {
    let goal_pictures = read_goals(goals)?;
    same_size(goal_pictures.iter().map(|(_, p)| p), "goal")?;
    let ids: BTreeSet<&str> = goal_pictures.iter().map(|(id, _)| id.as_str()).collect();
    if ids.len() < 2 {
        return Err(Error::data(
            goals,
            format!(
                "CDPR needs at least two goals to rank one above another, found {}",
                ids.len()
            ),
        ));
    }
    let state_pictures = match satisfies {
        Some(csv) => states_with_csv(states, csv, &ids)?,
        None => states_in_goal_folders(states, &ids)?,
    };
    same_size(state_pictures.iter().map(|(p, _)| p), "state")?;
    let goal_pictures = goal_pictures
        .into_iter()
        .map(|(id, (_, picture))| (id, picture))
        .collect();
    let state_pictures = state_pictures
        .into_iter()
        .map(|((_, picture), names)| (picture, names))
        .collect();
    UserGoalData::new(goal_pictures, state_pictures).map_err(|e| Error::data(goals, e.to_string()))
}

/// An error naming the first picture whose size differs from the first one's.
fn same_size<'a>(pictures: impl Iterator<Item = &'a Sourced>, kind: &str) -> Result<()> {
    let mut first: Option<&Sourced> = None;
    for sourced @ (path, picture) in pictures {
        match first {
            None => first = Some(sourced),
            Some((first_path, first_picture)) => {
                if picture.dimensions() != first_picture.dimensions() {
                    let (w, h) = picture.dimensions();
                    let (fw, fh) = first_picture.dimensions();
                    return Err(Error::data(
                        path,
                        format!(
                            "this {kind} picture is {w}x{h} pixels but {} is {fw}x{fh}: all {kind} \
                             pictures must have one size",
                            first_path.display()
                        ),
                    ));
                }
            }
        }
    }
    Ok(())
}

/// The UTF-8 name of a file (its stem with `stem`) or folder, for an id.
fn name_of(path: &Path, stem: bool) -> Result<String> {
    let name = if stem {
        path.file_stem()
    } else {
        path.file_name()
    };
    name.and_then(|n| n.to_str())
        .map(str::to_string)
        .ok_or_else(|| Error::data(path, "the name is not UTF-8"))
}

/// Every picture of a PNG folder, or an error naming the folder when it holds none.
fn png_folder(dir: &Path) -> Result<Vec<Sourced>> {
    let pictures = read_png_pictures(dir)?;
    if pictures.is_empty() {
        return Err(Error::data(dir, "no PNG pictures in this folder"));
    }
    Ok(pictures)
}

/// The rows of a `.npy` array of pictures, each named `<file>[row]`, or an error when it has none.
fn npy_rows(path: &Path) -> Result<Vec<Sourced>> {
    let pictures = read_npy_pictures(path)?;
    if pictures.is_empty() {
        return Err(Error::data(path, "the array holds no pictures"));
    }
    Ok(pictures
        .into_iter()
        .enumerate()
        .map(|(row, picture)| (PathBuf::from(format!("{}[{row}]", path.display())), picture))
        .collect())
}

/// The sub-folders of `dir`, in name order, with their names.
fn sub_folders(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    sorted_entries(dir)?
        .into_iter()
        .filter(|p| p.is_dir())
        .map(|p| Ok((name_of(&p, false)?, p)))
        .collect()
}

/// `(goal id, picture)` of every goal picture under `dir`.
fn read_goals(dir: &Path) -> Result<Vec<(String, Sourced)>> {
    let arrays: Vec<PathBuf> = sorted_entries(dir)?
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "npy"))
        .collect();
    let mut goals = Vec::new();
    if !arrays.is_empty() {
        for array in &arrays {
            let id = name_of(array, true)?;
            goals.extend(npy_rows(array)?.into_iter().map(|p| (id.clone(), p)));
        }
        return Ok(goals);
    }
    let folders = sub_folders(dir)?;
    if folders.is_empty() {
        return Err(Error::data(
            dir,
            "no goals here: expected one sub-folder of PNG pictures or one <goal id>.npy per goal",
        ));
    }
    for (id, folder) in folders {
        goals.extend(png_folder(&folder)?.into_iter().map(|p| (id.clone(), p)));
    }
    Ok(goals)
}

/// States in sub-folders named by the goal each satisfies.
fn states_in_goal_folders(
    dir: &Path,
    ids: &BTreeSet<&str>,
) -> Result<Vec<(Sourced, BTreeSet<String>)>> {
    if !dir.is_dir() {
        return Err(Error::data(
            dir,
            "states without a --satisfies CSV file are a folder of one sub-folder per goal id",
        ));
    }
    let folders = sub_folders(dir)?;
    if folders.is_empty() {
        return Err(Error::data(
            dir,
            "no state sub-folders here: without a CSV of the goals each state satisfies, states \
             sit in one sub-folder per goal id",
        ));
    }
    let mut states = Vec::new();
    for (id, folder) in folders {
        if !ids.contains(id.as_str()) {
            return Err(Error::data(
                &folder,
                format!(
                    "no goal is named {id:?}; the goals are {}",
                    ids.iter().copied().collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        let satisfied = BTreeSet::from([id.clone()]);
        states.extend(
            png_folder(&folder)?
                .into_iter()
                .map(|p| (p, satisfied.clone())),
        );
    }
    Ok(states)
}

/// States from a PNG folder or a `.npy` array, with the goals the CSV file `csv` says each
/// satisfies.
fn states_with_csv(
    states: &Path,
    csv: &Path,
    ids: &BTreeSet<&str>,
) -> Result<Vec<(Sourced, BTreeSet<String>)>> {
    let pictures: Vec<(String, Sourced)> = if states.is_dir() {
        png_folder(states)?
            .into_iter()
            .map(|p| Ok((name_of(&p.0, false)?, p)))
            .collect::<Result<_>>()?
    } else if states.extension().is_some_and(|e| e == "npy") {
        npy_rows(states)?
            .into_iter()
            .enumerate()
            .map(|(row, p)| (row.to_string(), p))
            .collect()
    } else {
        return Err(Error::data(
            states,
            "states are a folder of PNG pictures or a .npy array of pictures",
        ));
    };
    let mut satisfied = read_satisfies(csv, ids)?;
    let mut named = Vec::with_capacity(pictures.len());
    for (name, picture) in pictures {
        let Some(goals) = satisfied.remove(&name) else {
            return Err(Error::data(
                csv,
                format!(
                    "no row for state {name:?} ({}): every state needs one, with the goals it \
                     satisfies (none: an empty goals cell)",
                    picture.0.display()
                ),
            ));
        };
        named.push((picture, goals));
    }
    if let Some(name) = satisfied.keys().next() {
        return Err(Error::data(
            csv,
            format!(
                "a row names state {name:?}, which is not in {}",
                states.display()
            ),
        ));
    }
    Ok(named)
}

/// The CSV file's `state -> goal ids`; an error naming the file and line for a bad header, a
/// repeated state or an unknown goal.
fn read_satisfies(csv: &Path, ids: &BTreeSet<&str>) -> Result<BTreeMap<String, BTreeSet<String>>> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(csv)
        .map_err(|e| Error::data(csv, format!("unreadable CSV: {e}")))?;
    let header = reader
        .headers()
        .map_err(|e| Error::data(csv, format!("unreadable CSV: {e}")))?;
    if header.iter().collect::<Vec<_>>() != ["state", "goals"] {
        return Err(Error::data(
            csv,
            format!(
                "the header must be `state,goals`, got `{}`",
                header.iter().collect::<Vec<_>>().join(",")
            ),
        ));
    }
    let mut satisfied = BTreeMap::new();
    for record in reader.records() {
        let record = record.map_err(|e| Error::data(csv, format!("unreadable CSV: {e}")))?;
        let line = record.position().map_or(0, |p| p.line());
        let (state, goals) = (&record[0], &record[1]);
        let goals: BTreeSet<String> = goals
            .split(';')
            .map(str::trim)
            .filter(|g| !g.is_empty())
            .map(str::to_string)
            .collect();
        if let Some(unknown) = goals.iter().find(|g| !ids.contains(g.as_str())) {
            return Err(Error::data(
                csv,
                format!(
                    "line {line}: state {state:?} satisfies goal {unknown:?}, which has no goal \
                     pictures; the goals are {}",
                    ids.iter().copied().collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        if satisfied.insert(state.to_string(), goals).is_some() {
            return Err(Error::data(
                csv,
                format!("line {line}: state {state:?} has a second row"),
            ));
        }
    }
    Ok(satisfied)
}
