//! Wall time of the instability search for the criterion parameters (new wheels): the
//! `huntmap instability` computation (start by simulation, the symmetric and asymmetric
//! branches up to the period doubling, the branch down to the fold), on one thread.
use criterion::{criterion_group, criterion_main, Criterion};
use huntmap_analysis::{instability, InstabilitySettings};
use huntmap_model::Params;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let p = Params::criterion();
    let s = InstabilitySettings::default();
    let mut g = c.benchmark_group("instability");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("criterion new wheels", |b| {
        b.iter(|| instability(&p, &s).unwrap().v_instability)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
