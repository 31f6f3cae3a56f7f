//! The batch's patch matrix laid out column by column, built (im2col) and folded back onto the
//! pictures (col2im) on the host, for [`super::conv_gemm`].
//!
//! Row `(channel, i, j)` of the matrix holds kernel tap `(i, j)` of `channel` for every output
//! pixel of every picture, `batch * out_h * out_w` values, picture after picture. Laid out this
//! way each row is filled by contiguous (for stride 1) or strided runs of one picture row, and
//! one matrix product with the kernel as `[filters, channels * k_h * k_w]` convolves the whole
//! batch. Rows fill in parallel; folding back runs one channel per task, so no two tasks add
//! into the same value.

use super::patch_index::PatchGeometry;
use rayon::prelude::*;
use std::ops::Range;

impl PatchGeometry {
    /// The small-grid positions along `axis` whose tap `tap` reads the large grid (not the
    /// padding), and the large-grid position the first of them reads.
    fn reading_span(&self, axis: usize, tap: usize) -> (Range<usize>, usize) {
        let offset = tap * self.dilation[axis];
        let pad = self.padding_begin[axis];
        let stride = self.stride[axis];
        // Position p reads p * stride + offset - pad, which must lie in 0..large.
        let first = pad.saturating_sub(offset).div_ceil(stride);
        let end = (self.large[axis] + pad)
            .checked_sub(offset + 1)
            .map_or(0, |last| last / stride + 1)
            .min(self.small[axis]);
        let first = first.min(end);
        // Saturates only for an empty span, whose start is never read.
        (first..end, (first * stride + offset).saturating_sub(pad))
    }

    /// burn's options for the convolution from the large grid to the small one: the padding
    /// after each axis is what the last output's taps reach past the grid.
    pub fn conv_options(&self) -> burn::backend::ops::ConvOptions<2> {
        let padding = [0, 1].map(|axis| {
            let reach = (self.small[axis] - 1) * self.stride[axis]
                + self.dilation[axis] * (self.kernel[axis] - 1)
                + 1;
            let begin = self.padding_begin[axis];
            (begin, reach.saturating_sub(self.large[axis] + begin))
        });
        burn::backend::ops::ConvOptions::new_with_padding(self.stride, padding, self.dilation, 1)
    }

    /// The patch matrix of `pictures` (`[batch, channels, large_h, large_w]`, flat) as
    /// `[channels * k_h * k_w, batch * small_h * small_w]`, flat; taps on the padding read 0.
    pub fn columns(&self, pictures: &[f32], batch: usize) -> Vec<f32> {
        let [k_h, k_w] = self.kernel;
        let [small_h, small_w] = self.small;
        let [large_h, large_w] = self.large;
        let per_picture = small_h * small_w;
        let width = batch * per_picture;
        assert_eq!(pictures.len(), batch * self.large_len(), "{self:?}");
        let mut columns = vec![0.0f32; self.patch_len() * width];
        if width == 0 {
            return columns;
        }
        columns
            .par_chunks_mut(width)
            .enumerate()
            .for_each(|(row, out)| {
                let (channel, i, j) = (row / (k_h * k_w), row / k_w % k_h, row % k_w);
                let (ys, first_row) = self.reading_span(0, i);
                let (xs, first_column) = self.reading_span(1, j);
                if xs.is_empty() {
                    return; // every tap of this row falls on the padding
                }
                let stride = self.stride[1];
                for picture in 0..batch {
                    let grid = &pictures[(picture * self.channels + channel) * large_h * large_w..]
                        [..large_h * large_w];
                    for (step, y) in ys.clone().enumerate() {
                        let source_row = first_row + step * self.stride[0];
                        let line = &grid[source_row * large_w..][..large_w];
                        let start = picture * per_picture + y * small_w;
                        let target = &mut out[start + xs.start..start + xs.end];
                        if stride == 1 {
                            target.copy_from_slice(&line[first_column..][..xs.len()]);
                        } else {
                            for (value, source) in target
                                .iter_mut()
                                .zip(line[first_column..].iter().step_by(stride))
                            {
                                *value = *source;
                            }
                        }
                    }
                }
            });
        columns
    }

    /// `columns` (laid out as [`Self::columns`] returns them) added back onto the pixels they
    /// were read from, the adjoint of [`Self::columns`]: `[channels, batch, large_h, large_w]`,
    /// flat, channel first so that each channel folds on its own.
    pub fn fold_columns(&self, columns: &[f32], batch: usize) -> Vec<f32> {
        let [k_h, k_w] = self.kernel;
        let [small_h, small_w] = self.small;
        let [large_h, large_w] = self.large;
        let per_picture = small_h * small_w;
        let width = batch * per_picture;
        assert_eq!(columns.len(), self.patch_len() * width, "{self:?}");
        let grid_len = large_h * large_w;
        let mut folded = vec![0.0f32; self.channels * batch * grid_len];
        if folded.is_empty() {
            return folded;
        }
        folded
            .par_chunks_mut(batch * grid_len)
            .enumerate()
            .for_each(|(channel, out)| {
                for i in 0..k_h {
                    let (ys, first_row) = self.reading_span(0, i);
                    for j in 0..k_w {
                        let (xs, first_column) = self.reading_span(1, j);
                        if xs.is_empty() {
                            continue;
                        }
                        let row = &columns[((channel * k_h + i) * k_w + j) * width..][..width];
                        for picture in 0..batch {
                            let grid = &mut out[picture * grid_len..][..grid_len];
                            for (step, y) in ys.clone().enumerate() {
                                let target_row = first_row + step * self.stride[0];
                                let line = &mut grid[target_row * large_w..][..large_w];
                                let start = picture * per_picture + y * small_w;
                                let source = &row[start + xs.start..start + xs.end];
                                for (value, target) in source
                                    .iter()
                                    .zip(line[first_column..].iter_mut().step_by(self.stride[1]))
                                {
                                    *target += *value;
                                }
                            }
                        }
                    }
                }
            });
        folded
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The patch matrix straight from its definition, one value at a time.
    fn columns_by_definition(geometry: &PatchGeometry, pictures: &[f32], batch: usize) -> Vec<f32> {
        let [k_h, k_w] = geometry.kernel;
        let [small_h, small_w] = geometry.small;
        let [large_h, large_w] = geometry.large;
        let mut columns = Vec::new();
        for channel in 0..geometry.channels {
            for i in 0..k_h {
                for j in 0..k_w {
                    for picture in 0..batch {
                        for y in 0..small_h {
                            for x in 0..small_w {
                                let row = (y * geometry.stride[0] + i * geometry.dilation[0])
                                    .checked_sub(geometry.padding_begin[0])
                                    .filter(|&row| row < large_h);
                                let column = (x * geometry.stride[1] + j * geometry.dilation[1])
                                    .checked_sub(geometry.padding_begin[1])
                                    .filter(|&column| column < large_w);
                                columns.push(match (row, column) {
                                    (Some(row), Some(column)) => {
                                        pictures[((picture * geometry.channels + channel)
                                            * large_h
                                            + row)
                                            * large_w
                                            + column]
                                    }
                                    _ => 0.0,
                                });
                            }
                        }
                    }
                }
            }
        }
        columns
    }

    /// Geometries over kernels, strides, dilations and paddings, both axes differing, with
    /// large grids a little larger or smaller than the small grid covers; and a batch size.
    fn geometries() -> Vec<(PatchGeometry, usize)> {
        let mut cases = Vec::new();
        for kernel in [1, 2, 3, 5] {
            for stride in [1, 2, 3] {
                for dilation in [1, 2] {
                    for padding in [0, 1, 3] {
                        for small in [1, 4] {
                            for slack in [0, 2] {
                                let axis = |k: usize, s: usize| {
                                    ((small - 1) * s + dilation * (k - 1) + 1 + slack)
                                        .saturating_sub(padding)
                                        .max(1)
                                };
                                // The second axis takes the next kernel and stride round.
                                let (k2, s2) = (kernel % 5 + 1, stride % 3 + 1);
                                let geometry = PatchGeometry {
                                    channels: 1 + (kernel + stride) % 3,
                                    large: [axis(kernel, stride), axis(k2, s2)],
                                    small: [small, small + 1],
                                    kernel: [kernel, k2],
                                    stride: [stride, s2],
                                    dilation: [dilation, 3 - dilation],
                                    padding_begin: [padding, (padding + 1) % 4],
                                };
                                cases.push((geometry, 1 + slack / 2));
                            }
                        }
                    }
                }
            }
        }
        cases
    }

    #[test]
    fn columns_are_the_patch_matrix_by_definition() {
        for (geometry, batch) in geometries() {
            let pictures: Vec<f32> = (0..batch * geometry.large_len())
                .map(|v| v as f32 + 1.0)
                .collect();
            assert_eq!(
                geometry.columns(&pictures, batch),
                columns_by_definition(&geometry, &pictures, batch),
                "{geometry:?}"
            );
        }
    }

    /// `<columns(p), c> = <p, fold(c)>` for every p and c: folding is im2col's adjoint, which
    /// is what makes it the input gradient. Small integers keep every sum exact in f32.
    #[test]
    fn folding_is_the_adjoint_of_building_columns() {
        for (geometry, batch) in geometries() {
            let pictures: Vec<f32> = (0..batch * geometry.large_len())
                .map(|v| ((v * 7919) % 13) as f32 - 6.0)
                .collect();
            let width = batch * geometry.small_pixels();
            let columns: Vec<f32> = (0..geometry.patch_len() * width)
                .map(|v| ((v * 104_729) % 11) as f32 - 5.0)
                .collect();
            let left: f32 = geometry
                .columns(&pictures, batch)
                .iter()
                .zip(&columns)
                .map(|(a, b)| a * b)
                .sum();
            let folded = geometry.fold_columns(&columns, batch);
            let grid = geometry.large[0] * geometry.large[1];
            let mut right = 0.0f32;
            for picture in 0..batch {
                for channel in 0..geometry.channels {
                    for pixel in 0..grid {
                        right += pictures[(picture * geometry.channels + channel) * grid + pixel]
                            * folded[(channel * batch + picture) * grid + pixel];
                    }
                }
            }
            assert_eq!(left, right, "{geometry:?}");
        }
    }
}
