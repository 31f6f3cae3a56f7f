//! The allocator workloads on glibc tuned to keep what it frees: every block from one heap
//! (no mmap, one arena) that is never trimmed, the policy the programs once set with
//! `mallopt`. Compared with `allocator_system` and `allocator_mimalloc`.

#[path = "allocator/workloads.rs"]
mod workloads;

/// glibc's largest mmap threshold on 64-bit targets.
const LARGEST_MMAP_THRESHOLD: libc::c_int = 32 << 20;

fn benches(c: &mut criterion::Criterion) {
    // SAFETY: mallopt only changes malloc's tuning parameters; every value is in range.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, LARGEST_MMAP_THRESHOLD);
        libc::mallopt(libc::M_TRIM_THRESHOLD, libc::c_int::MAX);
        libc::mallopt(libc::M_MMAP_MAX, 0);
        libc::mallopt(libc::M_ARENA_MAX, 1);
    }
    workloads::all(c, "tuned_glibc");
}

criterion::criterion_group!(allocator, benches);
criterion::criterion_main!(allocator);
