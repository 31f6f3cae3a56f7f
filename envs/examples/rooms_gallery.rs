//! Saves pictures of the rooms mazes and their cross-domain goals, to check how they look:
//! `cargo run -p perceptual-goals-envs --example rooms_gallery -- DIR`.
//!
//! Writes, 4x enlarged (nearest neighbour, so pixels stay as the agent sees them): a few
//! training and validation mazes with the agent at its training start (`mazes.png`), each
//! training maze's goal image for every room it has (`goal_images.png`), handshape samples per letter
//! (`handshapes.png`, one row per letter: G, B, Y) and speech spectrogram samples per colour
//! (`spectrograms.png`, one row per colour), plus each picture on its own.

use image::RgbImage;
use image::imageops::{self, FilterType};
use perceptual_goals_envs::goals::{SpeechCommands, handshape_image};
use perceptual_goals_envs::maze::MazeSplit;
use perceptual_goals_envs::{Env, RoomColour, Rooms, RoomsConfig};
use std::path::{Path, PathBuf};

const ENLARGE: u32 = 4;
const LEVELS: u64 = 6;
const SAMPLES: u64 = 8;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).ok_or("usage: rooms_gallery DIR")?);
    std::fs::create_dir_all(&dir)?;
    let config = RoomsConfig::default();
    let side = config.image_side();

    let mut mazes = Vec::new();
    let mut goal_images = Vec::new();
    for split in [MazeSplit::Train, MazeSplit::Validation] {
        let mut env = Rooms::new(
            RoomsConfig {
                split,
                goal_in_every_maze: false,
                ..config.clone()
            },
            RoomColour::Green,
        )?;
        for level in 0..LEVELS {
            env.reset(level);
            mazes.push((format!("maze_{split:?}_{level}"), env.render()));
            if split == MazeSplit::Train {
                for colour in env.maze().rooms_present() {
                    let goal = env.maze().goal_image(colour, config.cell_pixels);
                    let name = format!("goal_{level}_{colour}");
                    goal_images.push((name, goal.expect("the room is present")));
                }
            }
        }
    }

    let speech = SpeechCommands::embedded();
    let mut handshapes = Vec::new();
    let mut spectrograms = Vec::new();
    for colour in RoomColour::ALL {
        for sample in 0..SAMPLES {
            let seed = MazeSplit::Train.level_seed(sample);
            let letter = colour.letter();
            handshapes.push((
                format!("hand_{letter}_{sample}"),
                handshape_image(colour, seed, side),
            ));
            spectrograms.push((
                format!("speech_{colour}_{sample}"),
                speech.spectrogram(colour, seed, side),
            ));
        }
    }

    for (sheet, pictures, columns) in [
        ("mazes", &mazes, LEVELS as usize),
        ("goal_images", &goal_images, 6),
        ("handshapes", &handshapes, SAMPLES as usize),
        ("spectrograms", &spectrograms, SAMPLES as usize),
    ] {
        for (name, picture) in pictures {
            save(&dir, name, picture)?;
        }
        save(&dir, sheet, &contact_sheet(pictures, columns))?;
    }
    println!("wrote the gallery to {}", dir.display());
    Ok(())
}

/// The pictures in rows of `columns`, in order, with a 2-pixel white gap between them.
fn contact_sheet(pictures: &[(String, RgbImage)], columns: usize) -> RgbImage {
    const GAP: u32 = 2;
    let (w, h) = pictures[0].1.dimensions();
    let rows = pictures.len().div_ceil(columns) as u32;
    let columns = columns as u32;
    let mut sheet = RgbImage::from_pixel(
        (w + GAP) * columns - GAP,
        (h + GAP) * rows - GAP,
        image::Rgb([255, 255, 255]),
    );
    for (i, (_, picture)) in pictures.iter().enumerate() {
        let (column, row) = (i as u32 % columns, i as u32 / columns);
        let (x, y) = (column * (w + GAP), row * (h + GAP));
        imageops::replace(&mut sheet, picture, i64::from(x), i64::from(y));
    }
    sheet
}

fn save(dir: &Path, name: &str, image: &RgbImage) -> image::ImageResult<()> {
    let (w, h) = (image.width() * ENLARGE, image.height() * ENLARGE);
    imageops::resize(image, w, h, FilterType::Nearest).save(dir.join(format!("{name}.png")))
}
