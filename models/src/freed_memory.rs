//! Keeps the memory that CPU tensors free inside the process instead of handing it back to the
//! kernel (glibc only).
//!
//! glibc maps each block above its mmap threshold (128 KiB at first) fresh from the kernel and
//! trims the freed top of its heap back to it. A training step that allocates and frees tens of
//! megabytes of patches, gradients and optimizer moments then spends much of its time in page
//! faults, zeroing pages that the next step frees again. With the threshold at glibc's largest
//! (32 MiB) and trimming off, the Nature CNN's train step on Flex (batch 32) took 40 ms instead
//! of 77, and 47 instead of 74 with burn's own convolutions (`docs/notes/conv-gemm.md`). The
//! price: the process keeps its peak heap until it ends.

use std::sync::Once;

/// glibc's largest mmap threshold on 64-bit targets (`HEAP_MAX_SIZE / 2`).
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const LARGEST_MMAP_THRESHOLD: libc::c_int = 32 << 20;

/// Sets the policy once per process; later calls do nothing.
pub(crate) fn keep_freed_memory() {
    static SET: Once = Once::new();
    SET.call_once(|| {
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        // SAFETY: mallopt only changes malloc's tuning parameters; both values are in range.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, LARGEST_MMAP_THRESHOLD);
            libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
        }
    });
}
