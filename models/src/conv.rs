//! Convolutions as matrix products over the batch on the CPU devices, and the switch to them.

mod conv_gemm;
pub(crate) mod matmul_conv;
mod matmul_conv2d;
mod matmul_conv_transpose2d;
mod patch_columns;
mod patch_index;
