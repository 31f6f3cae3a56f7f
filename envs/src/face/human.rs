//! A person making an expression: the goal domain the robot's face is compared with. It looks
//! nothing like the robot (colour, skin, hair, jewellery, light, framing), but its features sit
//! where the robot's do, so the motion of an expression happens in the same regions.

use super::canvas::{Canvas, Framing};
use super::config::validate_side;
use super::geometry::{Eye, Features, MOUTH_POINTS, Mouth};
use super::{Expression, FaceState, FaceVariable, HairStyle, HumanStyle};
use crate::EnvError;
use crate::colour::mix;
use image::{Rgb, RgbImage};

const BLACK: Rgb<u8> = Rgb([0, 0, 0]);
const WHITE: Rgb<u8> = Rgb([255, 255, 255]);
const SCLERA: Rgb<u8> = Rgb([244, 242, 236]);
const LASH: Rgb<u8> = Rgb([32, 22, 22]);
const MOUTH: Rgb<u8> = Rgb([62, 18, 24]);
const TEETH: Rgb<u8> = Rgb([238, 234, 222]);
const BLUSH: Rgb<u8> = Rgb([222, 92, 92]);
const FACE_CENTRE: (f64, f64) = (0.5, 0.46);
const EYE_RADII: (f64, f64) = (0.062, 0.042);

/// The person's face at `intensity` of `expression` (0 neutral, 1 full; clamped), as a
/// `size x size` RGB picture. Drawing is deterministic; below 36 pixels features merge.
pub fn render_human_face(
    style: &HumanStyle,
    expression: Expression,
    intensity: f32,
    size: usize,
) -> RgbImage {
    let state = human_state(expression, intensity);
    let features = Features::of(&state);
    let framing = Framing {
        scale: style.scale,
        shift: style.shift,
    };
    let mut canvas = Canvas::new(size, framing, style.background);
    draw_head(&mut canvas, style, &features);
    for eye in &features.eyes {
        draw_eye(&mut canvas, style, eye);
    }
    draw_brows(&mut canvas, style, &features);
    draw_nose(&mut canvas, style, &features);
    // The folds deepen as the cheeks lift.
    let lift = f64::from(state.get(FaceVariable::CheekLeft).max(0.0));
    draw_folds(&mut canvas, style, &features.mouth, lift);
    draw_mouth(&mut canvas, style, &features);
    let mut picture = canvas.into_image();
    light(&mut picture, style.light);
    picture
}

/// `frames` pictures of the person going from neutral to the full expression, easing in and
/// out as a real face does; an error for fewer than 2 frames or a size out of range.
pub fn human_expression_video(
    style: &HumanStyle,
    expression: Expression,
    frames: usize,
    size: usize,
) -> Result<Vec<RgbImage>, EnvError> {
    validate_side("human expression video", size)?;
    if frames < 2 {
        return Err(EnvError::InvalidConfig {
            what: "human expression video",
            reason: format!("frames must be at least 2 (neutral and full), got {frames}"),
        });
    }
    Ok((0..frames)
        .map(|frame| {
            let t = frame as f32 / (frames - 1) as f32;
            let eased = t * t * (3.0 - 2.0 * t);
            render_human_face(style, expression, eased, size)
        })
        .collect())
}

/// The person's muscles at `intensity`: the robot's goal scaled, so the person makes the
/// expression's action units and nothing else (a closed-lip smile; a smile that parted the lips
/// would move the mouth's middle, which no happiness unit of the robot does).
fn human_state(expression: Expression, intensity: f32) -> FaceState {
    let intensity = intensity.clamp(0.0, 1.0);
    FaceState {
        values: expression.goal_state().values.map(|v| v * intensity),
    }
}

/// Hair behind the head, shoulders, neck, jewellery, ears, the face and jaw, hair on top and
/// the cheeks.
fn draw_head(canvas: &mut Canvas, style: &HumanStyle, features: &Features) {
    let (rx, ry) = style.face_radii;
    let shade = mix(style.skin, BLACK, 0.18);
    if style.hair_style == HairStyle::Long {
        canvas.ellipse(FACE_CENTRE, (rx + 0.07, ry + 0.04), style.hair);
        canvas.polygon(
            &[
                (0.5 - rx - 0.07, 0.46),
                (0.5 + rx + 0.07, 0.46),
                (0.5 + rx + 0.1, 0.98),
                (0.5 - rx - 0.1, 0.98),
            ],
            style.hair,
        );
    }
    canvas.ellipse((0.5, 1.1), (0.47, 0.22), style.clothing);
    canvas.polygon(
        &[(0.39, 0.68), (0.61, 0.68), (0.62, 0.93), (0.38, 0.93)],
        shade,
    );
    if let Some(necklace) = style.necklace {
        // Beads hanging in an arc round the bottom of the neck.
        for k in 0..11 {
            let angle = (k as f64 / 10.0 - 0.5) * 2.2;
            let bead = (0.5 + 0.13 * angle.sin(), 0.87 + 0.07 * angle.cos());
            canvas.ellipse(bead, (0.012, 0.012), necklace);
        }
    }
    for side in [-1.0, 1.0] {
        canvas.ellipse((0.5 + side * rx, 0.44), (0.035, 0.065), shade);
    }
    canvas.ellipse(FACE_CENTRE, (rx, ry), style.skin);
    // The jaw: a lower ellipse that the chin pulls below the face's oval when the jaw drops.
    canvas.ellipse((0.5, features.chin - 0.12), (0.72 * rx, 0.14), style.skin);
    draw_hair(canvas, style);
    if let Some(metal) = style.earrings {
        for side in [-1.0, 1.0] {
            let lobe = (0.5 + side * (rx + 0.01), 0.5);
            canvas.line(&[lobe, (lobe.0, lobe.1 + 0.025)], 0.008, metal);
            canvas.ellipse((lobe.0, lobe.1 + 0.04), (0.016, 0.016), metal);
        }
    }
    let blush = mix(style.skin, BLUSH, 0.2);
    for cheek in features.cheeks {
        canvas.ellipse(
            (cheek.0 + (0.5 - cheek.0) * 0.12, cheek.1),
            (0.055, 0.032),
            blush,
        );
    }
}

fn draw_hair(canvas: &mut Canvas, style: &HumanStyle) {
    let (rx, ry) = style.face_radii;
    let cap = (rx + 0.015, ry + 0.02);
    match style.hair_style {
        HairStyle::Bald => {
            let highlight = mix(style.skin, WHITE, 0.25);
            canvas.ellipse((0.5, 0.12), (0.1, 0.035), highlight);
        }
        HairStyle::Fringe => {
            canvas.ellipse_band(FACE_CENTRE, cap, (f64::NEG_INFINITY, 0.15), style.hair);
            // Strands of the fringe, stopping above the brows however high they rise.
            for k in 0..7 {
                let x = 0.5 + (k as f64 - 3.0) * 0.075;
                let tip = 0.17 + 0.01 * (k % 2) as f64;
                canvas.polygon(
                    &[(x - 0.045, 0.14), (x + 0.045, 0.14), (x, tip)],
                    style.hair,
                );
            }
        }
        HairStyle::Long => {
            canvas.ellipse_band(FACE_CENTRE, cap, (f64::NEG_INFINITY, 0.14), style.hair);
            for side in [-1.0, 1.0] {
                let (outer, inner) = (0.5 + side * (rx + 0.02), 0.5 + side * (rx - 0.045));
                canvas.polygon(
                    &[
                        (outer, 0.12),
                        (inner, 0.2),
                        (inner + side * 0.02, 0.62),
                        (outer, 0.66),
                    ],
                    style.hair,
                );
            }
        }
    }
}

/// The eyeball between the lids, a coloured iris with a pupil and glint, lashes and the crease
/// above the upper lid, which follows it.
fn draw_eye(canvas: &mut Canvas, style: &HumanStyle, eye: &Eye) {
    let (rx, ry) = EYE_RADII;
    let (x, y) = eye.centre;
    let (top, bottom) = (y + eye.upper_lid * ry, y + eye.lower_lid * ry);
    let lid = mix(style.skin, BLACK, 0.1);
    canvas.ellipse(eye.centre, (rx + 0.006, ry + 0.006), lid);
    canvas.ellipse_band(eye.centre, EYE_RADII, (top, bottom), SCLERA);
    let iris = (x + eye.gaze * rx, y);
    canvas.ellipse_band(iris, (0.025, 0.025), (top, bottom), style.iris);
    canvas.ellipse_band(iris, (0.011, 0.011), (top, bottom), BLACK);
    canvas.ellipse_band(
        (iris.0 - 0.008, iris.1 - 0.008),
        (0.005, 0.005),
        (top, bottom),
        WHITE,
    );
    canvas.ellipse_band(
        eye.centre,
        (rx + 0.004, ry + 0.004),
        (top - 0.008, top),
        LASH,
    );
    let crease = top - 0.022;
    let crease_colour = mix(style.skin, BLACK, 0.25);
    canvas.line(
        &[
            (x - 0.05, crease + 0.01),
            (x, crease),
            (x + 0.05, crease + 0.01),
        ],
        0.006,
        crease_colour,
    );
}

/// Brows arched a little higher in the middle, shorter than the robot's, and darker than the
/// skin even for fair hair, so they show.
fn draw_brows(canvas: &mut Canvas, style: &HumanStyle, features: &Features) {
    let colour = mix(
        mix(style.hair, BLACK, 0.3),
        mix(style.skin, BLACK, 0.6),
        0.6,
    );
    for brow in &features.brows {
        let along = |t: f64| {
            (
                brow.inner.0 + (brow.outer.0 - brow.inner.0) * t,
                brow.inner.1 + (brow.outer.1 - brow.inner.1) * t,
            )
        };
        let arch = along(0.45);
        canvas.line(
            &[brow.inner, (arch.0, arch.1 - 0.014), along(0.88)],
            0.022,
            colour,
        );
    }
}

/// The nose's shadowed side, its nostrils and the bridge's wrinkles.
fn draw_nose(canvas: &mut Canvas, style: &HumanStyle, features: &Features) {
    let shadow = mix(style.skin, BLACK, 0.22);
    let side = if style.light > 0.0 { -1.0 } else { 1.0 };
    let bottom = 0.575 - features.nostril_lift;
    canvas.line(
        &[
            (0.5 + side * 0.015, 0.45),
            (0.5 + side * 0.03, bottom - 0.02),
        ],
        0.009,
        shadow,
    );
    canvas.line(
        &[(0.47, bottom), (0.5, bottom + 0.01), (0.53, bottom)],
        0.008,
        shadow,
    );
    for side in [-1.0, 1.0] {
        canvas.ellipse(
            (0.5 + side * 0.02, bottom),
            (0.011, 0.006),
            mix(style.skin, BLACK, 0.5),
        );
    }
    let half = 0.04 * features.wrinkle;
    if half > 0.0 {
        for y in [0.47, 0.49] {
            canvas.line(&[(0.5 - half, y), (0.5 + half, y)], 0.006, shadow);
        }
    }
}

/// The folds from the nose's wings to the mouth corners, faint at rest and darker by `depth`
/// (0 to 1), following the corners as they are pulled.
fn draw_folds(canvas: &mut Canvas, style: &HumanStyle, mouth: &Mouth, depth: f64) {
    let fold = mix(style.skin, BLACK, 0.05 + 0.12 * depth);
    let corners = [mouth.upper_inner[0], mouth.upper_inner[MOUTH_POINTS - 1]];
    for (side, corner) in [-1.0, 1.0].into_iter().zip(corners) {
        let wing = (0.5 + side * 0.05, 0.57);
        let end = (corner.0 + side * 0.025, corner.1 + 0.01);
        let middle = (
            (wing.0 + end.0) / 2.0 + side * 0.025,
            (wing.1 + end.1) / 2.0,
        );
        canvas.line(&[wing, middle, end], 0.007, fold);
    }
}

fn draw_mouth(canvas: &mut Canvas, style: &HumanStyle, features: &Features) {
    let mouth = &features.mouth;
    canvas.strip(&mouth.upper_inner, &mouth.lower_inner, MOUTH);
    canvas.strip(&mouth.upper_inner, &mouth.teeth(0.022), TEETH);
    canvas.strip(
        &mouth.upper_outer,
        &mouth.upper_inner,
        mix(style.lips, BLACK, 0.12),
    );
    canvas.strip(&mouth.lower_inner, &mouth.lower_outer, style.lips);
    canvas.line(&mouth.upper_inner, 0.006, mix(style.lips, BLACK, 0.45));
}

/// Brightens the picture towards one side by `strength` across its width, about its middle.
fn light(picture: &mut RgbImage, strength: f64) {
    let width = f64::from(picture.width());
    for (x, _, pixel) in picture.enumerate_pixels_mut() {
        let gain = 1.0 + strength * ((f64::from(x) + 0.5) / width - 0.5);
        pixel.0 = pixel
            .0
            .map(|c| (f64::from(c) * gain).round().clamp(0.0, 255.0) as u8);
    }
}
