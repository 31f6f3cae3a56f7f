//! Keeps the memory that CPU tensors free inside the process instead of handing it back to the
//! kernel (glibc only).
//!
//! glibc maps each block above its mmap threshold (128 KiB at first, 32 MiB at most) fresh from
//! the kernel and unmaps it when freed, trims the freed top of its heap back to it, and gives
//! each thread its own arena, whose heaps it unmaps once empty. A training step that allocates
//! and frees tens to hundreds of megabytes of patches, gradients and optimizer moments then
//! spends much of its time in page faults, zeroing pages that the next step frees again. So
//! every block comes from one heap (no mmap, one arena) that is never trimmed:
//!
//! - the threshold at 32 MiB and trimming off took the Nature CNN's train step on Flex (batch
//!   32) from 77 ms to 40, and from 74 to 47 with burn's own convolutions;
//! - no mmap and one arena took the platformer's image ILPO step 1 at batch 100, both levels
//!   side by side, from 4.0 s a batch to 2.2 (`docs/benchmarks.md`), where half the time
//!   had gone to the kernel.
//!
//! The price: the process keeps its peak heap until it ends, and its threads share one
//! allocator lock.

use std::sync::Once;

/// glibc's largest mmap threshold on 64-bit targets (`HEAP_MAX_SIZE / 2`): blocks below it
/// come from the heap even if mmap stays on.
#[cfg(all(target_os = "linux", target_env = "gnu"))]
const LARGEST_MMAP_THRESHOLD: libc::c_int = 32 << 20;

/// Sets the policy once per process; later calls do nothing. Threads that allocated before
/// keep the arenas glibc gave them, so a program calls this first thing in `main`; the CPU
/// convolutions call it too, which is enough for the rest of the policy.
pub fn keep_freed_memory() {
    static SET: Once = Once::new();
    SET.call_once(|| {
        #[cfg(all(target_os = "linux", target_env = "gnu"))]
        // SAFETY: mallopt only changes malloc's tuning parameters; every value is in range.
        unsafe {
            libc::mallopt(libc::M_MMAP_THRESHOLD, LARGEST_MMAP_THRESHOLD);
            libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
            libc::mallopt(libc::M_MMAP_MAX, 0);
            libc::mallopt(libc::M_ARENA_MAX, 1);
        }
    });
}
