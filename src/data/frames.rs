//! Episodes as folders of PNG frames (one folder per episode, frames in name order), the way a
//! real video split into frames arrives.

use super::pictures::read_png_pictures;
use super::{Demonstrations, Episode, sorted_entries};
use crate::{Error, Result};
use perceptual_goals_envs::{Frame, Observation};
use std::path::{Path, PathBuf};

/// Reads one episode folder: every `.png` in name order, all of one size, as RGB frames.
pub fn read_episode(dir: &Path) -> Result<Vec<Observation>> {
    let pictures = read_png_pictures(dir)?;
    let mut frames = Vec::with_capacity(pictures.len());
    for (file, image) in &pictures {
        let frame = Frame::from_rgb(image);
        if let Some(Observation::Image(first)) = frames.first()
            && (first.height, first.width) != (frame.height, frame.width)
        {
            return Err(Error::data(
                file,
                format!(
                    "frame is {}x{} but the episode's first frame is {}x{}",
                    frame.width, frame.height, first.width, first.height
                ),
            ));
        }
        frames.push(Observation::Image(frame));
    }
    Ok(frames)
}

/// Every sub-folder of `dir`, in name order, as one episode.
pub fn load_episodes(dir: &Path) -> Result<Demonstrations> {
    let folders: Vec<PathBuf> = sorted_entries(dir)?
        .into_iter()
        .filter(|p| p.is_dir())
        .collect();
    if folders.is_empty() {
        return Err(Error::data(dir, "no episode folders of PNG frames here"));
    }
    let episodes = folders
        .iter()
        .map(|f| {
            Ok(Episode {
                observations: read_episode(f)?,
                actions: None,
                episode_return: None,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Demonstrations::new(episodes, None, &|i| folders[i].clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::{Rgb, RgbImage};

    fn write_frames(dir: &Path, sizes: &[(u32, u32)]) {
        std::fs::create_dir_all(dir).unwrap();
        for (i, &(w, h)) in sizes.iter().enumerate() {
            RgbImage::from_pixel(w, h, Rgb([i as u8 * 10, 0, 0]))
                .save(dir.join(format!("frame_{i:03}.png")))
                .unwrap();
        }
    }

    #[test]
    fn reads_frames_in_name_order() {
        let dir = tempfile::tempdir().unwrap();
        write_frames(&dir.path().join("ep_b"), &[(4, 3), (4, 3)]);
        write_frames(&dir.path().join("ep_a"), &[(4, 3), (4, 3), (4, 3)]);
        let demos = load_episodes(dir.path()).unwrap();
        assert_eq!(demos.episodes.len(), 2);
        assert_eq!(demos.episodes[0].observations.len(), 3, "ep_a comes first");
        let Observation::Image(f) = &demos.episodes[0].observations[2] else {
            panic!()
        };
        assert_eq!((f.height, f.width, f.pixels[0]), (3, 4, 20));
    }

    #[test]
    fn names_bad_frames_and_empty_episodes() {
        let dir = tempfile::tempdir().unwrap();
        write_frames(&dir.path().join("ep"), &[(4, 3), (5, 3)]);
        let err = load_episodes(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("frame_001.png") && err.contains("5x3"),
            "{err}"
        );

        let dir = tempfile::tempdir().unwrap();
        write_frames(&dir.path().join("ep"), &[(4, 3)]);
        std::fs::write(dir.path().join("ep/frame_009.png"), b"not a png").unwrap();
        let err = load_episodes(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("frame_009.png") && err.contains("unreadable image"),
            "{err}"
        );

        let dir = tempfile::tempdir().unwrap();
        write_frames(&dir.path().join("ep"), &[(4, 3)]);
        let err = load_episodes(dir.path()).unwrap_err().to_string();
        assert!(err.contains("ep") && err.contains("at least 2"), "{err}");
    }
}
