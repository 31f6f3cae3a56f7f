//! The allocator workloads on mimalloc as the global allocator, as the programs `pgs`, the
//! examples and the benches use it. Compared with `allocator_system` and
//! `allocator_tuned_glibc`.

#[path = "allocator/workloads.rs"]
mod workloads;

#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn benches(c: &mut criterion::Criterion) {
    workloads::all(c, "mimalloc");
}

criterion::criterion_group!(allocator, benches);
criterion::criterion_main!(allocator);
