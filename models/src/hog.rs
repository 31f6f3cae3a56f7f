//! Histograms of oriented gradients (Dalal & Triggs 2005; dissertation §2.5.2): the hand-defined
//! descriptor `H(T)` that a perceptual reward function compares (eq. 25).
//!
//! The computation follows `imageproc::hog` step by step, so the two agree to float rounding
//! (a test checks it): 3x3 Sobel gradients with edges padded by continuity; each pixel votes its
//! gradient magnitude into the two nearest orientation bins and, by linear weights on
//! `position / cell_side`, into the two nearest cells along each axis; cell histograms are
//! divided by the cell area; overlapping blocks of cells are scaled to unit L2 norm. It is all
//! tensor ops, so it runs batched on any device.

use burn::prelude::*;
use std::f64::consts::PI;

/// Configuration of [`Hog`]; the block defaults are Dalal & Triggs' (2x2 cells, stride 1).
#[derive(Config, Debug)]
pub struct HogConfig {
    /// Image height in pixels.
    pub height: usize,
    /// Image width in pixels.
    pub width: usize,
    /// Cell side in pixels (appendix A.1: 0.05 h, see [`HogConfig::with_cell_fraction`]).
    pub cell_side: usize,
    /// Orientation bins per cell.
    #[config(default = 9)]
    pub orientations: usize,
    /// Tell opposite gradient directions apart (bins over 2 pi instead of pi).
    #[config(default = false)]
    pub signed: bool,
    /// Block side in cells.
    #[config(default = 2)]
    pub block_side: usize,
    /// Offset between neighbouring blocks in cells.
    #[config(default = 1)]
    pub block_stride: usize,
}

/// The HOG descriptor of `[batch, 1, height, width]` grey images, as `[batch, features]`. It has
/// no parameters: it is a fixed function, written as a Module so it lives on a device beside the
/// networks.
#[derive(Module, Debug)]
pub struct Hog {
    #[module(skip)]
    config: HogConfig,
}

impl HogConfig {
    /// A cell side of `fraction * height` pixels, rounded, at least 1 (the dissertation's cell
    /// size is "a fraction of the height h of the template", 0.05 h).
    pub fn with_cell_fraction(height: usize, width: usize, fraction: f64) -> Self {
        let cell_side = ((fraction * height as f64).round() as usize).max(1);
        Self::new(height, width, cell_side)
    }

    /// Cells across the width; pixels beyond the last whole cell vote into it only partly, as in
    /// `imageproc` (which requires the cells to tile the image exactly).
    pub fn cells_wide(&self) -> usize {
        self.width / self.cell_side
    }

    pub fn cells_high(&self) -> usize {
        self.height / self.cell_side
    }

    pub fn blocks_wide(&self) -> usize {
        (self.cells_wide() - self.block_side) / self.block_stride + 1
    }

    pub fn blocks_high(&self) -> usize {
        (self.cells_high() - self.block_side) / self.block_stride + 1
    }

    /// Length of the descriptor.
    pub fn features(&self) -> usize {
        self.blocks(self.block_side * self.block_side * self.orientations)
    }

    /// Number of blocks, times `per_block`.
    fn blocks(&self, per_block: usize) -> usize {
        self.blocks_wide() * self.blocks_high() * per_block
    }

    /// The encoder, or what is wrong with the configuration.
    pub fn try_init(&self) -> Result<Hog, String> {
        if self.cell_side == 0 || self.orientations == 0 || self.block_side == 0 {
            return Err("HOG cell side, orientations and block side must be at least 1".into());
        }
        if self.block_stride == 0 {
            return Err("HOG block stride must be at least 1".into());
        }
        if self.cells_wide() < self.block_side || self.cells_high() < self.block_side {
            return Err(format!(
                "a {}x{} image holds {}x{} cells of {} pixels, fewer than one block of {} cells a side",
                self.height,
                self.width,
                self.cells_high(),
                self.cells_wide(),
                self.cell_side,
                self.block_side
            ));
        }
        Ok(Hog {
            config: self.clone(),
        })
    }
}

impl Hog {
    pub fn config(&self) -> &HogConfig {
        &self.config
    }

    /// `[batch, features]` descriptors of `[batch, 1, height, width]` images (any value range:
    /// the block normalisation removes the scale). Features are ordered as `imageproc`'s:
    /// orientation fastest, then the cell's column and row within its block, then the block's
    /// column and row.
    pub fn forward(&self, images: Tensor<4>) -> Result<Tensor<2>, String> {
        let c = &self.config;
        let [batch, channels, height, width] = images.dims();
        if channels != 1 || height != c.height || width != c.width {
            return Err(format!(
                "HOG expects [batch, 1, {}, {}] grey images, got [{batch}, {channels}, {height}, {width}]",
                c.height, c.width
            ));
        }
        let (gx, gy) = sobel_gradients(images);
        let magnitude = (gx.clone().powi_scalar(2) + gy.clone().powi_scalar(2)).sqrt();
        let votes = self.orientation_votes(gx, gy) * magnitude.unsqueeze_dim::<5>(4);
        let per_bin: Tensor<4> = votes.squeeze_dim::<4>(1).permute([0, 3, 1, 2]);
        let cells = self.cell_histograms(per_bin);
        Ok(self.normalised_blocks(cells).reshape([batch, c.features()]))
    }

    /// `[batch, 1, h, w, bins]` weights splitting each pixel's vote between the two orientation
    /// bins around its gradient direction (the last bin wraps onto the first).
    fn orientation_votes(&self, gx: Tensor<4>, gy: Tensor<4>) -> Tensor<5> {
        let bins = self.config.orientations;
        let range = if self.config.signed { 2.0 * PI } else { PI };
        let direction = gy.atan2(gx).remainder_scalar(range);
        let position = direction.mul_scalar(bins as f64 / range);
        let lower = position.clone().floor().clamp(0.0, (bins - 1) as f64);
        let upper_weight = position - lower.clone();
        let lower_bin = lower.clone().int();
        let upper_bin = lower.add_scalar(1.0).remainder_scalar(bins as f64).int();
        let lower_votes = lower_bin.one_hot::<5>(bins).float()
            * upper_weight
                .clone()
                .neg()
                .add_scalar(1.0)
                .unsqueeze_dim::<5>(4);
        let upper_votes = upper_bin.one_hot::<5>(bins).float() * upper_weight.unsqueeze_dim::<5>(4);
        lower_votes + upper_votes
    }

    /// `[batch, bins, cells_wide, cells_high]` histograms: each pixel's vote shared linearly
    /// between the two cells nearest to `position / cell_side` on each axis, over the cell area.
    fn cell_histograms(&self, per_bin: Tensor<4>) -> Tensor<4> {
        let c = &self.config;
        let [batch, bins, height, width] = per_bin.dims();
        let device = per_bin.device();
        let to_columns = cell_weights(width, c.cells_wide(), c.cell_side, &device);
        let to_rows = cell_weights(height, c.cells_high(), c.cell_side, &device);
        let by_column = per_bin
            .reshape([batch * bins * height, width])
            .matmul(to_columns)
            .reshape([batch * bins, height, c.cells_wide()])
            .swap_dims(1, 2)
            .reshape([batch * bins * c.cells_wide(), height]);
        by_column
            .matmul(to_rows)
            .reshape([batch, bins, c.cells_wide(), c.cells_high()])
            .div_scalar((c.cell_side * c.cell_side) as f64)
    }

    /// `[batch, blocks, block_features]`: every block's cell histograms, scaled to unit L2 norm
    /// (an all-zero block stays zero).
    fn normalised_blocks(&self, cells: Tensor<4>) -> Tensor<3> {
        let c = &self.config;
        let [batch, bins, _, _] = cells.dims();
        let stride = c.block_stride as isize;
        let (wide, high) = (c.blocks_wide(), c.blocks_high());
        let mut members = Vec::with_capacity(c.block_side * c.block_side);
        for row in 0..c.block_side {
            for column in 0..c.block_side {
                let columns = column..column + (wide - 1) * c.block_stride + 1;
                let rows = row..row + (high - 1) * c.block_stride + 1;
                members.push(cells.clone().slice(s![.., .., columns;stride, rows;stride]));
            }
        }
        // [batch, bins, blocks_wide, blocks_high, member] -> [batch, high, wide, member, bins]
        let blocks = Tensor::stack::<5>(members, 4)
            .permute([0, 3, 2, 4, 1])
            .reshape([batch, high * wide, c.block_side * c.block_side * bins]);
        let norms = blocks.clone().powi_scalar(2).sum_dim(2).sqrt();
        blocks / norms.clamp_min(f32::MIN_POSITIVE as f64)
    }
}

/// Horizontal and vertical 3x3 Sobel responses of `[batch, 1, h, w]` images, with the border
/// replicated (as `imageproc`'s "padding by continuity").
fn sobel_gradients(images: Tensor<4>) -> (Tensor<4>, Tensor<4>) {
    let [_, _, h, w] = images.dims();
    let padded = replicate_border(images);
    let across =
        padded.clone().slice(s![.., .., .., 2..w + 2]) - padded.clone().slice(s![.., .., .., 0..w]);
    let gx = across.clone().slice(s![.., .., 0..h, ..])
        + across
            .clone()
            .slice(s![.., .., 1..h + 1, ..])
            .mul_scalar(2.0)
        + across.slice(s![.., .., 2..h + 2, ..]);
    let down = padded.clone().slice(s![.., .., 2..h + 2, ..]) - padded.slice(s![.., .., 0..h, ..]);
    let gy = down.clone().slice(s![.., .., .., 0..w])
        + down.clone().slice(s![.., .., .., 1..w + 1]).mul_scalar(2.0)
        + down.slice(s![.., .., .., 2..w + 2]);
    (gx, gy)
}

/// The images with a one-pixel border copied from their edge pixels.
fn replicate_border(images: Tensor<4>) -> Tensor<4> {
    let [_, _, h, w] = images.dims();
    let wide = Tensor::cat(
        vec![
            images.clone().slice(s![.., .., .., 0..1]),
            images.clone(),
            images.slice(s![.., .., .., w - 1..w]),
        ],
        3,
    );
    Tensor::cat(
        vec![
            wide.clone().slice(s![.., .., 0..1, ..]),
            wide.clone(),
            wide.slice(s![.., .., h - 1..h, ..]),
        ],
        2,
    )
}

/// `[pixels, cells]` weights: pixel `p` at `p / cell_side = i + f` gives `1 - f` to cell `i`
/// and `f` to cell `i + 1`, dropping cells past the last.
fn cell_weights(pixels: usize, cells: usize, cell_side: usize, device: &Device) -> Tensor<2> {
    let mut weights = vec![0.0f32; pixels * cells];
    for p in 0..pixels {
        let position = p as f32 / cell_side as f32;
        let cell = position.floor() as usize;
        let fraction = position - position.floor();
        for (target, weight) in [(cell, 1.0 - fraction), (cell + 1, fraction)] {
            if target < cells {
                weights[p * cells + target] += weight;
            }
        }
    }
    Tensor::from_data(TensorData::new(weights, [pixels, cells]), device)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    fn image(values: Vec<f32>, h: usize, w: usize) -> Tensor<4> {
        Tensor::from_data(TensorData::new(values, [1, 1, h, w]), &device())
    }

    #[test]
    fn descriptor_length_follows_the_block_grid() {
        let config = HogConfig::new(40, 40, 5);
        assert_eq!(config.features(), 7 * 7 * 4 * 9);
        let hog = config.try_init().unwrap();
        let out = hog.forward(image(vec![0.0; 1600], 40, 40)).unwrap();
        assert_eq!(out.dims(), [1, config.features()]);
    }

    #[test]
    fn a_flat_image_has_no_gradients() {
        let hog = HogConfig::new(16, 16, 4).try_init().unwrap();
        let out = hog.forward(image(vec![7.0; 256], 16, 16)).unwrap();
        assert!(out.abs().max().into_scalar::<f32>() == 0.0);
    }

    #[test]
    fn every_block_of_an_edge_image_has_unit_norm() {
        let (h, w) = (16, 16);
        let values = (0..h * w).map(|i| ((i % w) * 16) as f32).collect();
        let config = HogConfig::new(h, w, 4);
        let out = config
            .try_init()
            .unwrap()
            .forward(image(values, h, w))
            .unwrap();
        let blocks = out.reshape([config.blocks(1), 4 * 9]);
        let norms: Vec<f32> = blocks
            .powi_scalar(2)
            .sum_dim(1)
            .sqrt()
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        assert!(norms.iter().all(|n| (n - 1.0).abs() < 1e-5), "{norms:?}");
    }

    #[test]
    fn a_vertical_edge_votes_into_the_horizontal_gradient_bin() {
        // Brightness grows to the right: gradient direction 0, so bin 0 only.
        let (h, w) = (8, 8);
        let values = (0..h * w).map(|i| (i % w) as f32).collect();
        let config = HogConfig::new(h, w, 4).with_block_side(1);
        let out: Vec<f32> = config
            .try_init()
            .unwrap()
            .forward(image(values, h, w))
            .unwrap()
            .into_data()
            .try_to_vec::<f32>()
            .unwrap();
        for cell in out.chunks(9) {
            assert!(
                (cell[0] - 1.0).abs() < 1e-6 && cell[1..].iter().all(|v| v.abs() < 1e-6),
                "{cell:?}"
            );
        }
    }

    #[test]
    fn bad_shapes_and_configs_are_errors() {
        let hog = HogConfig::new(16, 16, 4).try_init().unwrap();
        let err = hog.forward(image(vec![0.0; 64], 8, 8)).unwrap_err();
        assert!(err.contains("[batch, 1, 16, 16]"), "{err}");
        assert!(HogConfig::new(16, 16, 0).try_init().is_err());
        assert!(
            HogConfig::new(6, 6, 4)
                .try_init()
                .unwrap_err()
                .contains("fewer than one block")
        );
        assert_eq!(HogConfig::with_cell_fraction(64, 64, 0.05).cell_side, 3);
    }
}
