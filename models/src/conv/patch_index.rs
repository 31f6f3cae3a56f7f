//! Where each entry of a convolution's patch matrix lives in the picture: the index that turns
//! im2col into one `select` (and col2im into one `select_assign` with `Add`).
//!
//! A convolution reads, for output pixel `(y, x)`, channel `c` and kernel tap `(i, j)`, the
//! input pixel `(y * stride + i * dilation - pad_top, x * stride + j * dilation - pad_left)`
//! of channel `c`. Listing those positions output pixel by output pixel (channel, then kernel
//! row, then kernel column inside each) gives the rows of the patch matrix one after another,
//! so `flat_picture.select(1, index)` of a `[batch, channels * height * width]` picture is the
//! batch's patch matrix, `[batch * out_h * out_w, channels * k_h * k_w]` after a reshape.
//! Taps that fall on the padding read one extra slot past the picture, kept at zero.
//!
//! A transposed convolution is the same map read backwards: its input pixels are the small
//! grid, its output the large one, and `index` says where each product of input pixel and
//! kernel tap lands.

use burn::prelude::*;

/// The grids a convolution maps between; the large one is a plain convolution's input (a
/// transposed convolution's output).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PatchGeometry {
    /// Channels of the large grid (a patch reads every one).
    pub channels: usize,
    /// `[height, width]` of the large grid.
    pub large: [usize; 2],
    /// `[height, width]` of the small grid.
    pub small: [usize; 2],
    pub kernel: [usize; 2],
    pub stride: [usize; 2],
    pub dilation: [usize; 2],
    /// Padding before the first row and column of the large grid.
    pub padding_begin: [usize; 2],
}

impl PatchGeometry {
    /// Values in one patch row: `channels * k_h * k_w`.
    pub fn patch_len(&self) -> usize {
        self.channels * self.kernel[0] * self.kernel[1]
    }

    /// Pixels of the small grid: the patch matrix's rows per picture.
    pub fn small_pixels(&self) -> usize {
        self.small[0] * self.small[1]
    }

    /// Values of one picture on the large grid; also the zero slot's position.
    pub fn large_len(&self) -> usize {
        self.channels * self.large[0] * self.large[1]
    }

    /// The large-grid row (or column, for `axis` 1) that tap `tap` of small-grid position
    /// `position` reads, or `None` on the padding.
    fn source(&self, axis: usize, position: usize, tap: usize) -> Option<usize> {
        let at = position * self.stride[axis] + tap * self.dilation[axis];
        at.checked_sub(self.padding_begin[axis])
            .filter(|&row| row < self.large[axis])
    }

    /// Whether some tap falls on the padding, so the picture needs its zero slot.
    pub fn reads_padding(&self) -> bool {
        (0..2).any(|axis| {
            (0..self.small[axis]).any(|position| {
                (0..self.kernel[axis]).any(|tap| self.source(axis, position, tap).is_none())
            })
        })
    }

    /// The flat large-grid position of every patch entry, row after row, on `device`.
    pub fn index(&self, device: &Device) -> Tensor<1, Int> {
        let [height, width] = self.large;
        let zero_slot = self.large_len() as i64;
        let rows: Vec<Vec<Option<usize>>> = (0..self.small[0])
            .map(|y| (0..self.kernel[0]).map(|i| self.source(0, y, i)).collect())
            .collect();
        let columns: Vec<Vec<Option<usize>>> = (0..self.small[1])
            .map(|x| (0..self.kernel[1]).map(|j| self.source(1, x, j)).collect())
            .collect();
        let mut index = Vec::with_capacity(self.small_pixels() * self.patch_len());
        for row_taps in &rows {
            for column_taps in &columns {
                for channel in 0..self.channels {
                    for row in row_taps {
                        for column in column_taps {
                            index.push(match (row, column) {
                                (Some(row), Some(column)) => {
                                    ((channel * height + row) * width + column) as i64
                                }
                                _ => zero_slot,
                            });
                        }
                    }
                }
            }
        }
        let len = index.len();
        Tensor::from_data(TensorData::new(index, [len]), device)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(deprecated)]
    fn device() -> Device {
        Device::ndarray()
    }

    #[test]
    fn lists_each_output_pixel_s_patch_with_padding_in_the_zero_slot() {
        // One channel of 3x3, a 2x2 kernel at stride 2, one pixel of padding before: the
        // outputs (0,0), (0,1), (1,0), (1,1) read rows/columns {-1, 0} and {1, 2}.
        let geometry = PatchGeometry {
            channels: 1,
            large: [3, 3],
            small: [2, 2],
            kernel: [2, 2],
            stride: [2, 2],
            dilation: [1, 1],
            padding_begin: [1, 1],
        };
        assert!(geometry.reads_padding());
        let index: Vec<i64> = geometry.index(&device()).into_data().iter().collect();
        let pad = 9;
        #[rustfmt::skip]
        let expected = vec![
            pad, pad, pad, 0,
            pad, pad, 1, 2,
            pad, 3, pad, 6,
            4, 5, 7, 8,
        ];
        assert_eq!(index, expected);
    }

    #[test]
    fn dilation_spreads_the_taps_and_channels_follow_each_other() {
        let geometry = PatchGeometry {
            channels: 2,
            large: [1, 5],
            small: [1, 1],
            kernel: [1, 3],
            stride: [1, 1],
            dilation: [1, 2],
            padding_begin: [0, 0],
        };
        assert!(!geometry.reads_padding());
        let index: Vec<i64> = geometry.index(&device()).into_data().iter().collect();
        assert_eq!(index, vec![0, 2, 4, 5, 7, 9]);
    }
}
