//! Episodes as `.npy` arrays: vector states `[T + 1, dim]` (f32 or f64), images
//! `[T + 1, H, W, C]` (u8), and actions `[T]` (integers).

use super::{Demonstrations, Episode, sorted_entries};
use crate::io::atomic::write_atomic;
use crate::{Error, Result};
use npyz::WriterBuilder;
use perceptual_goals_envs::{Frame, Observation, ObservationSpace};
use std::path::Path;

/// Reads the observations of one episode.
pub fn read_observations(path: &Path) -> Result<Vec<Observation>> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let npy = npyz::NpyFile::new(&bytes[..])
        .map_err(|e| Error::data(path, format!("not a .npy file: {e}")))?;
    let shape: Vec<usize> = npy.shape().iter().map(|&d| d as usize).collect();
    let dtype = npy.dtype().descr().trim_matches('\'').to_string();
    let bad = |e: std::io::Error| Error::data(path, format!("unreadable array: {e}"));
    match (shape.as_slice(), dtype.as_str()) {
        ([steps, dim], "<f4" | "<f8") => {
            let values: Vec<f32> = if dtype == "<f4" {
                npy.into_vec::<f32>().map_err(bad)?
            } else {
                npy.into_vec::<f64>()
                    .map_err(bad)?
                    .into_iter()
                    .map(|v| v as f32)
                    .collect()
            };
            if *dim == 0 {
                return Err(Error::data(path, "states have 0 dimensions"));
            }
            debug_assert_eq!(values.len(), steps * dim);
            Ok(values
                .chunks(*dim)
                .map(|c| Observation::Vector(c.to_vec()))
                .collect())
        }
        ([_, height, width, channels], "|u1") => {
            let pixels = npy.into_vec::<u8>().map_err(bad)?;
            let size = height * width * channels;
            if size == 0 {
                return Err(Error::data(
                    path,
                    format!("images of shape {shape:?} are empty"),
                ));
            }
            Ok(pixels
                .chunks(size)
                .map(|c| {
                    Observation::Image(
                        Frame::new(*height, *width, *channels, c.to_vec())
                            .expect("chunk matches the shape"),
                    )
                })
                .collect())
        }
        _ => Err(Error::data(
            path,
            format!(
                "expected vector states [T+1, dim] of float32/float64 or images [T+1, H, W, C] of uint8, got shape {shape:?} of dtype {dtype}"
            ),
        )),
    }
}

/// Reads one episode's actions.
pub fn read_actions(path: &Path) -> Result<Vec<usize>> {
    let bytes = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let npy = npyz::NpyFile::new(&bytes[..])
        .map_err(|e| Error::data(path, format!("not a .npy file: {e}")))?;
    if npy.shape().len() != 1 {
        return Err(Error::data(
            path,
            format!("actions must be 1-D, got shape {:?}", npy.shape()),
        ));
    }
    let values = npy
        .into_vec::<i64>()
        .map_err(|e| Error::data(path, format!("actions must be int64: {e}")))?;
    values
        .into_iter()
        .map(|a| usize::try_from(a).map_err(|_| Error::data(path, format!("negative action {a}"))))
        .collect()
}

/// Writes one episode's observations (atomically).
pub fn write_observations(path: &Path, observations: &[Observation]) -> Result<()> {
    let Some(first) = observations.first() else {
        return Err(Error::data(path, "cannot write an empty episode"));
    };
    let mut bytes = Vec::new();
    let io = |e: std::io::Error| Error::io(path, e);
    match first.space() {
        ObservationSpace::Vector { dim } => {
            let mut w = npyz::WriteOptions::new()
                .default_dtype()
                .shape(&[observations.len() as u64, dim as u64])
                .writer(&mut bytes)
                .begin_nd()
                .map_err(io)?;
            for o in observations {
                w.extend(
                    o.as_vector()
                        .expect("one space per episode")
                        .iter()
                        .copied(),
                )
                .map_err(io)?;
            }
            w.finish().map_err(io)?;
        }
        ObservationSpace::Image {
            height,
            width,
            channels,
        } => {
            let shape = [observations.len(), height, width, channels].map(|d| d as u64);
            let mut w = npyz::WriteOptions::new()
                .default_dtype()
                .shape(&shape)
                .writer(&mut bytes)
                .begin_nd()
                .map_err(io)?;
            for o in observations {
                w.extend(
                    o.as_image()
                        .expect("one space per episode")
                        .pixels
                        .iter()
                        .copied(),
                )
                .map_err(io)?;
            }
            w.finish().map_err(io)?;
        }
    }
    write_atomic(path, &bytes)
}

/// Writes one episode's actions as int64 (atomically).
pub fn write_actions(path: &Path, actions: &[usize]) -> Result<()> {
    let mut bytes = Vec::new();
    let io = |e: std::io::Error| Error::io(path, e);
    let mut w = npyz::WriteOptions::new()
        .default_dtype()
        .shape(&[actions.len() as u64])
        .writer(&mut bytes)
        .begin_nd()
        .map_err(io)?;
    w.extend(actions.iter().map(|&a| a as i64)).map_err(io)?;
    w.finish().map_err(io)?;
    write_atomic(path, &bytes)
}

/// Every `*.npy` file of `dir`, in name order, as one episode each.
pub fn load_episodes(dir: &Path) -> Result<Demonstrations> {
    let files: Vec<_> = sorted_entries(dir)?
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "npy"))
        .collect();
    if files.is_empty() {
        return Err(Error::data(dir, "no .npy episodes in this folder"));
    }
    let episodes = files
        .iter()
        .map(|f| {
            Ok(Episode {
                observations: read_observations(f)?,
                actions: None,
                episode_return: None,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Demonstrations::new(episodes, None, &|i| files[i].clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vector_and_image_episodes_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let states: Vec<Observation> = (0..3)
            .map(|i| Observation::Vector(vec![i as f32, 0.5]))
            .collect();
        write_observations(&dir.path().join("a.npy"), &states).unwrap();
        assert_eq!(
            read_observations(&dir.path().join("a.npy")).unwrap(),
            states
        );

        let frames: Vec<Observation> = (0..2)
            .map(|i| Observation::Image(Frame::new(2, 3, 1, vec![i; 6]).unwrap()))
            .collect();
        write_observations(&dir.path().join("b.npy"), &frames).unwrap();
        assert_eq!(
            read_observations(&dir.path().join("b.npy")).unwrap(),
            frames
        );

        write_actions(&dir.path().join("c.npy"), &[2, 0, 1]).unwrap();
        assert_eq!(
            read_actions(&dir.path().join("c.npy")).unwrap(),
            vec![2, 0, 1]
        );
    }

    #[test]
    fn loads_a_folder_in_name_order_and_names_bad_files() {
        let dir = tempfile::tempdir().unwrap();
        let ep = |v: f32| {
            vec![
                Observation::Vector(vec![v]),
                Observation::Vector(vec![v + 1.0]),
            ]
        };
        write_observations(&dir.path().join("ep_1.npy"), &ep(10.0)).unwrap();
        write_observations(&dir.path().join("ep_0.npy"), &ep(0.0)).unwrap();
        let demos = load_episodes(dir.path()).unwrap();
        assert_eq!(
            demos.episodes[0].observations[0],
            Observation::Vector(vec![0.0])
        );
        assert_eq!(demos.transitions(), 2);

        std::fs::write(dir.path().join("ep_2.npy"), b"not numpy").unwrap();
        let err = load_episodes(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("ep_2.npy") && err.contains("not a .npy file"),
            "{err}"
        );

        std::fs::remove_file(dir.path().join("ep_2.npy")).unwrap();
        write_observations(
            &dir.path().join("ep_3.npy"),
            &[
                Observation::Vector(vec![1.0, 2.0]),
                Observation::Vector(vec![1.0, 2.0]),
            ],
        )
        .unwrap();
        let err = load_episodes(dir.path()).unwrap_err().to_string();
        assert!(err.contains("ep_3.npy"), "{err}");
    }

    #[test]
    fn rejects_arrays_of_the_wrong_rank() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flat.npy");
        npyz::to_file_1d(&path, vec![1.0f32, 2.0]).unwrap();
        let err = read_observations(&path).unwrap_err().to_string();
        assert!(
            err.contains("flat.npy") && err.contains("shape [2]"),
            "{err}"
        );
    }
}
