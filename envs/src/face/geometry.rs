//! Where a face's parts are for a state, in face coordinates shared by the robot and the human
//! pictures, so that the same action moves the same region of either.
//!
//! Face coordinates run from 0 to 1 across and down the picture of a centred face; the midline
//! is x = 0.5. Index 0 of a pair is the picture's left side, 1 its right.

use super::{FaceState, FaceVariable};
use crate::raster::Point;

/// Points along each lip curve, from the left mouth corner to the right.
pub(super) const MOUTH_POINTS: usize = 17;

/// Height of the eyes' centres.
pub(super) const EYE_Y: f64 = 0.40;
/// Distance of each eye's centre from the midline.
pub(super) const EYE_X: f64 = 0.17;
/// Height of the closed mouth's middle.
pub(super) const MOUTH_Y: f64 = 0.70;

const BROW_INNER_Y: f64 = 0.27;
const BROW_OUTER_Y: f64 = 0.28;
const BROW_INNER_X: f64 = 0.075;
const BROW_OUTER_X: f64 = 0.29;
/// How far a brow end moves between neutral and its bound.
const BROW_RISE: f64 = 0.055;
const FURROW_PULL: f64 = 0.05;
const MOUTH_HALF_WIDTH: f64 = 0.12;
const CORNER_SPREAD: f64 = 0.05;
const CORNER_RISE: f64 = 0.05;
const LIP: f64 = 0.028;
const LIP_SPREAD: f64 = 0.014;
/// Pressed lips never vanish: they stay at least this thick.
const THINNEST_LIP: f64 = 0.008;
const LIP_RISE: f64 = 0.03;
/// How far the lower lip drops with the jaw fully open.
const JAW_OPENING: f64 = 0.11;
const CHIN_Y: f64 = 0.85;
const CHIN_DROP: f64 = 0.09;
const CHIN_RISE: f64 = 0.03;

/// A brow as a segment from its end near the midline to its outer end.
#[derive(Debug, Clone, Copy)]
pub(super) struct Brow {
    pub(super) inner: Point,
    pub(super) outer: Point,
}

/// An eye. Lids and gaze are shares of the eye's own radii, so each picture can size its eyes.
#[derive(Debug, Clone, Copy)]
pub(super) struct Eye {
    pub(super) centre: Point,
    /// Height of the upper lid's edge below the centre, in vertical radii (negative: above).
    pub(super) upper_lid: f64,
    /// Height of the lower lid's edge below the centre, in vertical radii.
    pub(super) lower_lid: f64,
    /// The pupil's offset to the right, in horizontal radii.
    pub(super) gaze: f64,
}

/// The mouth as four curves over the same columns: each lip between its outer and inner edge,
/// the dark opening between the inner edges (none while they meet).
#[derive(Debug, Clone)]
pub(super) struct Mouth {
    pub(super) upper_outer: Vec<Point>,
    pub(super) upper_inner: Vec<Point>,
    pub(super) lower_inner: Vec<Point>,
    pub(super) lower_outer: Vec<Point>,
}

impl Mouth {
    /// The lower edge of the upper teeth, `depth` below the upper lip and never past the lower
    /// lip, so teeth show only where the lips part.
    pub(super) fn teeth(&self, depth: f64) -> Vec<Point> {
        self.upper_inner
            .iter()
            .zip(&self.lower_inner)
            .map(|(&(x, top), &(_, bottom))| (x, (top + depth).min(bottom)))
            .collect()
    }
}

/// Every part's place for one state.
#[derive(Debug, Clone)]
pub(super) struct Features {
    pub(super) brows: [Brow; 2],
    pub(super) eyes: [Eye; 2],
    /// Centres of the cheeks' roundest part.
    pub(super) cheeks: [Point; 2],
    /// How far the nostrils rise (negative: drop).
    pub(super) nostril_lift: f64,
    /// How wrinkled the nose bridge is, 0 (smooth) to 1.
    pub(super) wrinkle: f64,
    pub(super) mouth: Mouth,
    /// Height of the chin's bottom.
    pub(super) chin: f64,
}

/// -1 for the picture's left, +1 for its right.
const SIDES: [f64; 2] = [-1.0, 1.0];

impl Features {
    pub(super) fn of(state: &FaceState) -> Self {
        use FaceVariable::*;
        let v = |variable: FaceVariable| f64::from(state.get(variable));
        let pair = |left: FaceVariable, right: FaceVariable| [v(left), v(right)];
        let inner = pair(InnerBrowLeft, InnerBrowRight);
        let outer = pair(OuterBrowLeft, OuterBrowRight);
        let furrow = pair(BrowFurrowLeft, BrowFurrowRight);
        let upper = pair(UpperLidLeft, UpperLidRight);
        let lower = pair(LowerLidLeft, LowerLidRight);
        let gaze = pair(GazeLeft, GazeRight);
        let cheek = pair(CheekLeft, CheekRight);
        let jaw = v(JawDrop);
        let side = |i: usize, offset: f64| 0.5 + SIDES[i] * offset;
        Self {
            brows: std::array::from_fn(|i| Brow {
                // A furrowed brow's inner end is pulled in and a little down.
                inner: (
                    side(i, BROW_INNER_X - FURROW_PULL * furrow[i]),
                    BROW_INNER_Y - BROW_RISE * inner[i] + 0.3 * FURROW_PULL * furrow[i],
                ),
                outer: (side(i, BROW_OUTER_X), BROW_OUTER_Y - BROW_RISE * outer[i]),
            }),
            eyes: std::array::from_fn(|i| Eye {
                centre: (side(i, EYE_X), EYE_Y),
                upper_lid: -(0.5 + 0.45 * upper[i]),
                lower_lid: 0.6 - 0.35 * lower[i],
                gaze: 0.35 * gaze[i],
            }),
            cheeks: std::array::from_fn(|i| (side(i, 0.24), 0.58 - 0.05 * cheek[i])),
            nostril_lift: 0.03 * v(NoseWrinkle),
            wrinkle: v(NoseWrinkle).max(0.0),
            mouth: mouth(state),
            chin: CHIN_Y + CHIN_DROP * jaw - CHIN_RISE * v(ChinHeight),
        }
    }
}

fn mouth(state: &FaceState) -> Mouth {
    use FaceVariable::*;
    let v = |variable: FaceVariable| f64::from(state.get(variable));
    let jaw = v(JawDrop);
    let corner = |i: usize, width: FaceVariable, height: FaceVariable| {
        (
            0.5 + SIDES[i] * (MOUTH_HALF_WIDTH + CORNER_SPREAD * v(width)),
            // An open jaw pulls the corners down a little.
            MOUTH_Y - CORNER_RISE * v(height) + 0.2 * JAW_OPENING * jaw.max(0.0),
        )
    };
    let left = corner(0, LipCornerWidthLeft, LipCornerHeightLeft);
    let right = corner(1, LipCornerWidthRight, LipCornerHeightRight);
    let mut thickness = LIP + LIP_SPREAD * v(LipThickness);
    let mut upper = MOUTH_Y - LIP_RISE * v(UpperLip);
    let mut lower = MOUTH_Y - LIP_RISE * v(LowerLip) + JAW_OPENING * jaw;
    if lower < upper {
        // Lips pushed past each other are pressed together: they meet halfway and thin out.
        let overlap = upper - lower;
        upper -= overlap / 2.0;
        lower = upper;
        thickness -= overlap / 4.0;
    }
    let thickness = thickness.max(THINNEST_LIP);
    let opening = lower - upper;
    let corners_middle = (left.1 + right.1) / 2.0;
    let mut curves = [const { Vec::new() }; 4];
    for k in 0..MOUTH_POINTS {
        let s = 2.0 * k as f64 / (MOUTH_POINTS - 1) as f64 - 1.0;
        let t = (s + 1.0) / 2.0;
        let x = left.0 + (right.0 - left.0) * t;
        // The lips meet on a parabola through both corners and the upper lip's middle; the
        // opening is half an ellipse below it; lips are thickest in the middle.
        let meeting = left.1 + (right.1 - left.1) * t + (upper - corners_middle) * (1.0 - s * s);
        let round = (1.0 - s * s).max(0.0).sqrt();
        let lip = thickness * (0.3 + 0.7 * round);
        let inner_lower = meeting + opening * round;
        for (curve, y) in
            curves
                .iter_mut()
                .zip([meeting - lip, meeting, inner_lower, inner_lower + 1.2 * lip])
        {
            curve.push((x, y));
        }
    }
    let [upper_outer, upper_inner, lower_inner, lower_outer] = curves;
    Mouth {
        upper_outer,
        upper_inner,
        lower_inner,
        lower_outer,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::face::{ActionUnit, Expression};

    fn mouth_of(units: &[ActionUnit]) -> Mouth {
        let mut state = FaceState::NEUTRAL;
        for &unit in units {
            state.apply(unit);
        }
        Features::of(&state).mouth
    }

    fn gap(mouth: &Mouth) -> f64 {
        let middle = MOUTH_POINTS / 2;
        mouth.lower_inner[middle].1 - mouth.upper_inner[middle].1
    }

    #[test]
    fn the_neutral_mouth_is_closed_and_the_jaw_opens_it() {
        assert_eq!(gap(&mouth_of(&[])), 0.0);
        let open = mouth_of(&[ActionUnit::JawDrop, ActionUnit::JawDrop]);
        assert!(gap(&open) > 0.05, "{}", gap(&open));
    }

    #[test]
    fn a_smile_raises_and_widens_the_corners_above_the_middle() {
        let smile = Features::of(&Expression::Happiness.goal_state()).mouth;
        let neutral = mouth_of(&[]);
        let (corner, neutral_corner) = (smile.upper_inner[0], neutral.upper_inner[0]);
        assert!(corner.1 < neutral_corner.1 - 0.04);
        assert!(corner.0 < neutral_corner.0 - 0.01);
        assert!(corner.1 < smile.upper_inner[MOUTH_POINTS / 2].1);
    }

    #[test]
    fn pressed_lips_meet_and_thin() {
        let neutral = mouth_of(&[]);
        let pressed = mouth_of(&[ActionUnit::LipPressor; 3]);
        assert_eq!(gap(&pressed), 0.0);
        let middle = MOUTH_POINTS / 2;
        let thickness = |m: &Mouth| m.upper_inner[middle].1 - m.upper_outer[middle].1;
        assert!(thickness(&pressed) < thickness(&neutral) / 2.0);
        assert!(thickness(&pressed) >= THINNEST_LIP * 0.99);
    }
}
