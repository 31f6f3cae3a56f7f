//! Pictures one at a time, as RGB, from a folder of PNG files or a `.npy` array: what goal and
//! state pictures load from, and PNG episodes too.

use super::npy::read_observations;
use super::sorted_entries;
use crate::{Error, Result};
use image::{GrayImage, RgbImage};
use perceptual_goals_envs::Observation;
use std::path::{Path, PathBuf};

/// Every `.png` file of `dir`, in name order, with its path, as RGB (grey and alpha pictures
/// are converted); an error naming a file that does not decode. The sizes are the caller's to
/// check.
pub fn read_png_pictures(dir: &Path) -> Result<Vec<(PathBuf, RgbImage)>> {
    sorted_entries(dir)?
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")))
        .map(|file| {
            let image = image::open(&file)
                .map_err(|e| Error::data(&file, format!("unreadable image: {e}")))?
                .to_rgb8();
            Ok((file, image))
        })
        .collect()
}

/// The pictures of a `.npy` array `[N, H, W, C]` of uint8, `C` 3 (RGB) or 1 (grey, converted to
/// RGB); an error naming the file for any other array.
pub fn read_npy_pictures(path: &Path) -> Result<Vec<RgbImage>> {
    let not_pictures = || {
        Error::data(
            path,
            "expected pictures: an array [N, H, W, C] of uint8 with C = 1 or 3",
        )
    };
    read_observations(path)?
        .into_iter()
        .map(|observation| {
            let Observation::Image(frame) = observation else {
                return Err(not_pictures());
            };
            let (width, height) = (frame.width as u32, frame.height as u32);
            match frame.channels {
                3 => RgbImage::from_raw(width, height, frame.pixels),
                1 => GrayImage::from_raw(width, height, frame.pixels)
                    .map(|grey| image::DynamicImage::ImageLuma8(grey).to_rgb8()),
                _ => None,
            }
            .ok_or_else(not_pictures)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::npy::write_observations;
    use image::{Luma, Rgb};
    use perceptual_goals_envs::Frame;

    #[test]
    fn png_folders_read_in_name_order_and_grey_becomes_rgb() {
        let dir = tempfile::tempdir().unwrap();
        RgbImage::from_pixel(3, 2, Rgb([1, 2, 3]))
            .save(dir.path().join("b.png"))
            .unwrap();
        GrayImage::from_pixel(3, 2, Luma([7]))
            .save(dir.path().join("a.png"))
            .unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a picture").unwrap();
        let pictures = read_png_pictures(dir.path()).unwrap();
        assert_eq!(pictures.len(), 2);
        assert!(pictures[0].0.ends_with("a.png"));
        assert_eq!(pictures[0].1.get_pixel(0, 0), &Rgb([7, 7, 7]));
        assert_eq!(pictures[1].1.get_pixel(2, 1), &Rgb([1, 2, 3]));

        std::fs::write(dir.path().join("c.png"), b"not a png").unwrap();
        let err = read_png_pictures(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains("c.png") && err.contains("unreadable image"),
            "{err}"
        );
    }

    #[test]
    fn npy_pictures_are_rgb_or_grey_arrays() {
        let dir = tempfile::tempdir().unwrap();
        let frames = |channels| {
            (0..2)
                .map(|i| {
                    Observation::Image(Frame::new(2, 2, channels, vec![i; 4 * channels]).unwrap())
                })
                .collect::<Vec<_>>()
        };
        let path = dir.path().join("grey.npy");
        write_observations(&path, &frames(1)).unwrap();
        let pictures = read_npy_pictures(&path).unwrap();
        assert_eq!(pictures[1].get_pixel(1, 1), &Rgb([1, 1, 1]));
        write_observations(&path, &frames(3)).unwrap();
        assert_eq!(read_npy_pictures(&path).unwrap().len(), 2);

        write_observations(&path, &frames(4)).unwrap();
        let err = read_npy_pictures(&path).unwrap_err().to_string();
        assert!(
            err.contains("grey.npy") && err.contains("C = 1 or 3"),
            "{err}"
        );
        let vectors = [Observation::Vector(vec![0.5])];
        write_observations(&path, &vectors).unwrap();
        assert!(read_npy_pictures(&path).is_err());
    }
}
