//! Axis-aligned boxes in level coordinates, for contact between the agent and what it meets.

/// A box in tiles, x to the right and y up; touching edges do not overlap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub left: f64,
    pub bottom: f64,
    pub right: f64,
    pub top: f64,
}

impl Rect {
    /// The box of `width` and `height` with its bottom-left corner at `(x, y)`.
    pub fn from_corner(x: f64, y: f64, width: f64, height: f64) -> Self {
        Self {
            left: x,
            bottom: y,
            right: x + width,
            top: y + height,
        }
    }

    /// The square of half-side `half` around `(x, y)`.
    pub fn around(x: f64, y: f64, half: f64) -> Self {
        Self {
            left: x - half,
            bottom: y - half,
            right: x + half,
            top: y + half,
        }
    }

    /// The box moved in by `margin` on every side, so grazing a hazard's corner is survived.
    pub fn shrunk(self, margin: f64) -> Self {
        Self {
            left: self.left + margin,
            bottom: self.bottom + margin,
            right: self.right - margin,
            top: self.top - margin,
        }
    }

    pub fn overlaps(&self, other: &Rect) -> bool {
        self.left < other.right
            && other.left < self.right
            && self.bottom < other.top
            && other.bottom < self.top
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_overlap_only_past_touching() {
        let a = Rect::from_corner(0.0, 0.0, 1.0, 1.0);
        assert!(a.overlaps(&Rect::from_corner(0.5, 0.5, 1.0, 1.0)));
        assert!(!a.overlaps(&Rect::from_corner(1.0, 0.0, 1.0, 1.0)));
        assert!(!a.overlaps(&Rect::from_corner(0.0, 1.0, 1.0, 1.0)));
        assert!(!a.shrunk(0.1).overlaps(&Rect::around(1.05, 0.5, 0.1)));
    }
}
