//! Wall time of the instability search for the criterion parameters (new wheels): the
//! library default (the onset, the symmetric and asymmetric branches up to the period
//! doubling, the branch down to the fold) and `huntmap instability`'s default, which also
//! finds and follows the other period-1 families of the window; on the global thread pool
//! (all cores).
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
    let with_families = InstabilitySettings {
        families: true,
        ..InstabilitySettings::default()
    };
    g.bench_function(
        "criterion new wheels, other families (the CLI default)",
        |b| b.iter(|| instability(&p, &with_families).unwrap().v_instability),
    );
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
