//! Saves pictures of the robot face and the human goal faces, to check how they look:
//! `cargo run -p perceptual-goals-envs --example face_gallery -- DIR [SIZE]`.
//!
//! Writes, 4x enlarged (nearest neighbour, so pixels stay as the agent sees them): the neutral
//! robot face, each action unit applied 3 times, both expressions' goal states, and the first
//! and last frames of a few people's videos of each expression (person 0 is the default goal
//! person); `robot_sheet.png` and `human_sheet.png` put each set side by side.

use image::imageops::{self, FilterType};
use image::{DynamicImage, RgbImage};
use perceptual_goals_envs::{
    ActionUnit, Expression, FaceState, HumanStyle, human_expression_video, render_robot_face,
};
use std::path::{Path, PathBuf};

const ENLARGE: u32 = 4;
const VIDEO_FRAMES: usize = 10;
const PEOPLE: u64 = 6;
const SHEET_COLUMNS: usize = 6;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let dir = PathBuf::from(args.next().ok_or("usage: face_gallery DIR [SIZE]")?);
    let size: usize = args.next().map_or(Ok(64), |s| s.parse())?;
    std::fs::create_dir_all(&dir)?;

    let robot = |state: &FaceState| DynamicImage::from(render_robot_face(state, size)).to_rgb8();
    let mut robot_faces = vec![("robot_neutral".to_string(), robot(&FaceState::NEUTRAL))];
    for unit in ActionUnit::ALL {
        let mut state = FaceState::NEUTRAL;
        for _ in 0..3 {
            state.apply(unit);
        }
        let name = format!("robot_au{:02}_{}", unit.facs(), unit.name());
        robot_faces.push((name, robot(&state)));
    }
    for expression in Expression::ALL {
        let name = format!("robot_goal_{}", expression.name());
        robot_faces.push((name, robot(&expression.goal_state())));
    }

    let mut human_faces = Vec::new();
    for seed in 0..PEOPLE {
        for expression in Expression::ALL {
            let style = HumanStyle::from_seed(seed);
            let video = human_expression_video(&style, expression, VIDEO_FRAMES, size)?;
            let name = format!("human{seed}_{}", expression.name());
            human_faces.push((format!("{name}_first"), video[0].clone()));
            human_faces.push((format!("{name}_last"), video[VIDEO_FRAMES - 1].clone()));
        }
    }

    for (sheet, faces, columns) in [
        ("robot_sheet", &robot_faces, SHEET_COLUMNS),
        ("human_sheet", &human_faces, 4),
    ] {
        for (name, face) in faces {
            save(&dir, name, face)?;
        }
        save(&dir, sheet, &contact_sheet(faces, columns))?;
    }
    println!("wrote the gallery to {}", dir.display());
    Ok(())
}

/// The pictures in rows of `columns`, in order.
fn contact_sheet(faces: &[(String, RgbImage)], columns: usize) -> RgbImage {
    let (w, h) = faces[0].1.dimensions();
    let rows = faces.len().div_ceil(columns);
    let mut sheet = RgbImage::new(w * columns as u32, h * rows as u32);
    for (i, (_, face)) in faces.iter().enumerate() {
        let (x, y) = ((i % columns) as u32 * w, (i / columns) as u32 * h);
        imageops::replace(&mut sheet, face, i64::from(x), i64::from(y));
    }
    sheet
}

fn save(dir: &Path, name: &str, image: &RgbImage) -> image::ImageResult<()> {
    let (w, h) = (image.width() * ENLARGE, image.height() * ENLARGE);
    imageops::resize(image, w, h, FilterType::Nearest).save(dir.join(format!("{name}.png")))
}
