//! The robot's face as the agent sees it: a grey, Kobian-like head whose parts move with the
//! internal variables.

use super::FaceState;
use super::canvas::{Canvas, Framing};
use super::geometry::{Eye, Features};
use image::{GrayImage, Luma, Rgb, RgbImage};

const BACKGROUND: u8 = 70;
const HEAD: u8 = 225;
/// The helmet-like cover over the top of the head, where a person has hair.
const CAP: u8 = 85;
const EAR: u8 = 185;
const CHEEK: u8 = 206;
const SOCKET: u8 = 55;
const EYEBALL: u8 = 250;
const LID: u8 = 165;
const IRIS: u8 = 35;
const GLINT: u8 = 255;
const LASH: u8 = 25;
const BROW: u8 = 30;
const NOSE: u8 = 200;
const NOSTRIL: u8 = 90;
const WRINKLE: u8 = 140;
const LIPS: u8 = 105;
const MOUTH: u8 = 20;
const TEETH: u8 = 240;
const CHIN_CREASE: u8 = 160;

const HEAD_CENTRE: (f64, f64) = (0.5, 0.46);
const HEAD_RADII: (f64, f64) = (0.38, 0.42);
const EYEBALL_RADII: (f64, f64) = (0.085, 0.065);
const BROW_WIDTH: f64 = 0.035;

/// The robot's face for `state` (clamped to its bounds) as a `size x size` grayscale picture:
/// the observation of [`super::RobotFace`], drawn without randomness or anti-aliasing, so a
/// state always gives the same pixels.
pub fn render_robot_face(state: &FaceState, size: usize) -> GrayImage {
    let picture = robot_picture(state, size);
    GrayImage::from_fn(picture.width(), picture.height(), |x, y| {
        Luma([picture.get_pixel(x, y)[0]])
    })
}

/// The same picture with its grey replicated into RGB.
pub(super) fn robot_picture(state: &FaceState, size: usize) -> RgbImage {
    let features = Features::of(&state.clamped());
    let mut canvas = Canvas::new(size, Framing::CENTRED, grey(BACKGROUND));
    for side in [-1.0, 1.0] {
        canvas.ellipse((0.5 + side * 0.385, 0.44), (0.04, 0.08), grey(EAR));
    }
    canvas.ellipse(HEAD_CENTRE, HEAD_RADII, grey(HEAD));
    // The jaw: a lower ellipse that the chin pulls down below the head when the jaw drops.
    canvas.ellipse((0.5, features.chin - 0.13), (0.25, 0.15), grey(HEAD));
    canvas.ellipse_band(
        HEAD_CENTRE,
        HEAD_RADII,
        (f64::NEG_INFINITY, 0.16),
        grey(CAP),
    );
    for cheek in features.cheeks {
        canvas.ellipse(cheek, (0.06, 0.03), grey(CHEEK));
    }
    for eye in &features.eyes {
        draw_eye(&mut canvas, eye);
    }
    for brow in &features.brows {
        canvas.line(&[brow.inner, brow.outer], BROW_WIDTH, grey(BROW));
    }
    draw_nose(&mut canvas, &features);
    draw_mouth(&mut canvas, &features);
    canvas.into_image()
}

/// A socket, the eyeball showing between the lids, the iris with a glint, and a lash line.
fn draw_eye(canvas: &mut Canvas, eye: &Eye) {
    let (rx, ry) = EYEBALL_RADII;
    let (x, y) = eye.centre;
    let (top, bottom) = (y + eye.upper_lid * ry, y + eye.lower_lid * ry);
    canvas.ellipse(eye.centre, (rx + 0.01, ry + 0.01), grey(SOCKET));
    canvas.ellipse(eye.centre, EYEBALL_RADII, grey(LID));
    canvas.ellipse_band(eye.centre, EYEBALL_RADII, (top, bottom), grey(EYEBALL));
    let iris = (x + eye.gaze * rx, y);
    canvas.ellipse_band(iris, (0.032, 0.032), (top, bottom), grey(IRIS));
    let glint = (iris.0 - 0.01, iris.1 - 0.01);
    canvas.ellipse_band(glint, (0.008, 0.008), (top, bottom), grey(GLINT));
    canvas.ellipse_band(eye.centre, EYEBALL_RADII, (top - 0.012, top), grey(LASH));
}

fn draw_nose(canvas: &mut Canvas, features: &Features) {
    let bottom = 0.585 - features.nostril_lift;
    canvas.polygon(&[(0.5, 0.47), (0.535, bottom), (0.465, bottom)], grey(NOSE));
    for side in [-1.0, 1.0] {
        canvas.ellipse((0.5 + side * 0.02, bottom), (0.013, 0.009), grey(NOSTRIL));
    }
    // Wrinkles across the bridge grow with the wrinkle.
    let half = 0.045 * features.wrinkle;
    if half > 0.0 {
        for y in [0.485, 0.51] {
            canvas.line(&[(0.5 - half, y), (0.5 + half, y)], 0.01, grey(WRINKLE));
        }
    }
}

fn draw_mouth(canvas: &mut Canvas, features: &Features) {
    let mouth = &features.mouth;
    canvas.strip(&mouth.upper_inner, &mouth.lower_inner, grey(MOUTH));
    canvas.strip(&mouth.upper_inner, &mouth.teeth(0.025), grey(TEETH));
    canvas.strip(&mouth.upper_outer, &mouth.upper_inner, grey(LIPS));
    canvas.strip(&mouth.lower_inner, &mouth.lower_outer, grey(LIPS));
    canvas.line(&mouth.upper_inner, 0.01, grey(MOUTH));
    let crease = features.chin - 0.075;
    canvas.line(
        &[(0.44, crease), (0.5, crease + 0.012), (0.56, crease)],
        0.012,
        grey(CHIN_CREASE),
    );
}

fn grey(level: u8) -> Rgb<u8> {
    Rgb([level; 3])
}
