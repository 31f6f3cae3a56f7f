//! A replay buffer on disk, for checkpoints whose resumed run must draw the same batches as the
//! run that never stopped: frames stay u8 as they are stored, vectors f32, one `.npy` array per
//! column plus `buffer.json` for the ring's position. Each file is written atomically; a
//! checkpoint names the directory only once every file is in it.

use super::{ReplayBuffer, Storage};
use crate::io::atomic::{write_atomic, write_json};
use crate::{Error, Result};
use npyz::{AutoSerialize, Deserialize as NpyDeserialize, WriterBuilder};
use perceptual_goals_envs::ObservationSpace;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Where the ring stands: what `buffer.json` holds beside the arrays.
#[derive(Serialize, Deserialize)]
struct Ring {
    space: ObservationSpace,
    capacity: usize,
    next: usize,
    len: usize,
    pending: usize,
}

fn write_array<T: AutoSerialize + Copy>(
    dir: &Path,
    name: &str,
    rows: usize,
    values: &[T],
) -> Result<()> {
    let path = dir.join(format!("{name}.npy"));
    let io = |e: std::io::Error| Error::io(&path, e);
    let width = values.len().checked_div(rows).unwrap_or(0);
    let mut bytes = Vec::new();
    let mut writer = npyz::WriteOptions::new()
        .default_dtype()
        .shape(&[rows as u64, width as u64])
        .writer(&mut bytes)
        .begin_nd()
        .map_err(io)?;
    writer.extend(values.iter().copied()).map_err(io)?;
    writer.finish().map_err(io)?;
    write_atomic(&path, &bytes)
}

/// The array `name` of `dir`, which must hold `rows x width` values.
fn read_array<T: NpyDeserialize>(
    dir: &Path,
    name: &str,
    rows: usize,
    width: usize,
) -> Result<Vec<T>> {
    let path = dir.join(format!("{name}.npy"));
    let bytes = std::fs::read(&path).map_err(|e| Error::io(&path, e))?;
    let npy = npyz::NpyFile::new(&bytes[..])
        .map_err(|e| Error::data(&path, format!("not a .npy file: {e}")))?;
    let shape = npy.shape().to_vec();
    if shape != [rows as u64, width as u64] {
        return Err(Error::data(
            &path,
            format!("expected {rows}x{width} values, the file holds {shape:?}"),
        ));
    }
    npy.into_vec()
        .map_err(|e| Error::data(&path, format!("unreadable array: {e}")))
}

fn write_storage(dir: &Path, name: &str, rows: usize, storage: &Storage) -> Result<()> {
    match storage {
        Storage::Vectors(values) => write_array(dir, name, rows, values),
        Storage::Images(pixels) => write_array(dir, name, rows, pixels),
    }
}

fn read_storage(dir: &Path, name: &str, rows: usize, space: ObservationSpace) -> Result<Storage> {
    Ok(match space {
        ObservationSpace::Vector { .. } => {
            Storage::Vectors(read_array(dir, name, rows, space.len())?)
        }
        ObservationSpace::Image { .. } => {
            Storage::Images(read_array(dir, name, rows, space.len())?)
        }
    })
}

impl ReplayBuffer {
    /// Writes every stored transition and the ring's position into `dir`.
    pub fn save(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
        let rows = self.actions.len();
        write_storage(dir, "observations", rows, &self.observations)?;
        write_storage(dir, "next_observations", rows, &self.next_observations)?;
        write_array(dir, "actions", rows, &self.actions)?;
        write_array(dir, "rewards", rows, &self.rewards)?;
        let flags = |flags: &[bool]| flags.iter().map(|&f| u8::from(f)).collect::<Vec<_>>();
        write_array(dir, "terminated", rows, &flags(&self.terminated))?;
        write_array(dir, "truncated", rows, &flags(&self.truncated))?;
        write_json(
            &dir.join("buffer.json"),
            &Ring {
                space: self.space,
                capacity: self.capacity,
                next: self.next,
                len: self.len,
                pending: self.pending,
            },
        )
    }

    /// The buffer [`ReplayBuffer::save`] wrote into `dir`, checked for consistency.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join("buffer.json");
        let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
        let ring: Ring = serde_json::from_str(&text)
            .map_err(|e| Error::data(&path, format!("corrupt replay buffer state: {e}")))?;
        // Slots fill in order until the ring wraps, so `len` rows are stored.
        let rows = ring.len;
        if ring.capacity == 0
            || rows > ring.capacity
            || ring.next >= ring.capacity.max(1)
            || ring.pending > rows
        {
            return Err(Error::data(&path, "inconsistent replay buffer state"));
        }
        let flags = |name: &str| -> Result<Vec<bool>> {
            Ok(read_array::<u8>(dir, name, rows, 1)?
                .into_iter()
                .map(|f| f != 0)
                .collect())
        };
        Ok(Self {
            space: ring.space,
            capacity: ring.capacity,
            next: ring.next,
            len: ring.len,
            observations: read_storage(dir, "observations", rows, ring.space)?,
            next_observations: read_storage(dir, "next_observations", rows, ring.space)?,
            actions: read_array(dir, "actions", rows, 1)?,
            rewards: read_array(dir, "rewards", rows, 1)?,
            terminated: flags("terminated")?,
            truncated: flags("truncated")?,
            pending: ring.pending,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rl::replay::Transition;
    use perceptual_goals_envs::{Frame, Observation};
    use rand::SeedableRng;
    use rand::rngs::StdRng;

    fn filled(space: ObservationSpace, observation: impl Fn(usize) -> Observation) -> ReplayBuffer {
        let mut buffer = ReplayBuffer::new(space, 7).unwrap();
        for i in 0..10 {
            buffer
                .push(Transition {
                    observation: &observation(i),
                    action: i % 3,
                    reward: i as f32 * 0.5,
                    next_observation: &observation(i + 1),
                    terminated: i == 4,
                    truncated: i == 8,
                })
                .unwrap();
        }
        buffer
    }

    /// Two buffers hold the same transitions at the same ring positions.
    fn same(a: &ReplayBuffer, b: &ReplayBuffer) -> bool {
        (a.space, a.capacity, a.next, a.len, a.pending)
            == (b.space, b.capacity, b.next, b.len, b.pending)
            && a.observations == b.observations
            && a.next_observations == b.next_observations
            && a.actions == b.actions
            && a.rewards == b.rewards
            && a.terminated == b.terminated
            && a.truncated == b.truncated
    }

    #[test]
    fn a_saved_wrapped_buffer_loads_with_every_transition_and_its_ring_position() {
        let dir = tempfile::tempdir().unwrap();
        let vectors = filled(ObservationSpace::Vector { dim: 3 }, |i| {
            Observation::Vector(vec![i as f32, -(i as f32), 0.25])
        });
        let space = ObservationSpace::Image {
            height: 2,
            width: 3,
            channels: 1,
        };
        let frames = filled(space, |i| {
            Observation::Image(Frame {
                height: 2,
                width: 3,
                channels: 1,
                pixels: vec![i as u8; 6],
            })
        });
        for (name, buffer) in [("vectors", &vectors), ("frames", &frames)] {
            let path = dir.path().join(name);
            buffer.save(&path).unwrap();
            let loaded = ReplayBuffer::load(&path).unwrap();
            assert!(same(buffer, &loaded), "{name}");
            // The same draws sample the same batch.
            let mut rng = StdRng::seed_from_u64(1);
            let drawn = buffer.draw_slots(5, &mut rng);
            let mut rng = StdRng::seed_from_u64(1);
            assert_eq!(drawn, loaded.draw_slots(5, &mut rng));
        }
        // Frames stay one byte a pixel on disk.
        let bytes = std::fs::metadata(dir.path().join("frames/observations.npy"))
            .unwrap()
            .len();
        assert!(bytes < 7 * 6 + 200, "{bytes} bytes");
    }

    #[test]
    fn a_damaged_buffer_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let buffer = filled(ObservationSpace::Vector { dim: 2 }, |i| {
            Observation::Vector(vec![i as f32; 2])
        });
        buffer.save(dir.path()).unwrap();
        std::fs::write(dir.path().join("rewards.npy"), b"not numpy").unwrap();
        let err = ReplayBuffer::load(dir.path()).unwrap_err().to_string();
        assert!(err.contains("rewards.npy"), "{err}");
    }
}
