//! The allocator workloads on the system allocator as it comes (glibc's defaults). Run beside
//! `allocator_tuned_glibc` and `allocator_mimalloc` in one invocation:
//! `cargo bench --bench allocator_system --bench allocator_tuned_glibc --bench allocator_mimalloc`.

#[path = "allocator/workloads.rs"]
mod workloads;

fn benches(c: &mut criterion::Criterion) {
    workloads::all(c, "system");
}

criterion::criterion_group!(allocator, benches);
criterion::criterion_main!(allocator);
