//! Integration cost on a hunting attractor (new wheels, v = 114 m/s, rtol 1e-8) per simulated
//! second, and one full `simulate` classification (40 s transient + 20 s record).
use criterion::{criterion_group, criterion_main, Criterion};
use huntmap_model::state::*;
use huntmap_model::{Bogie, Params, Preset};
use huntmap_ode::{Dop853, Settings};
use huntmap_scan::diagram::attractor_at;
use huntmap_scan::{simulate, ClassifySettings, Outcome, SimSettings};

fn on_attractor(b: &Bogie) -> [f64; DIM] {
    let x0 = hunting_start();
    let s = SimSettings {
        transient: 60.0,
        record: 1.0,
        lyapunov: false,
        ..SimSettings::default()
    };
    match simulate(b, &x0, &s).unwrap() {
        Outcome::Finished(r) => r.final_state,
        Outcome::Diverged { .. } => panic!("diverged"),
    }
}

fn bench(c: &mut Criterion) {
    let mut p = Params::preset(Preset::New);
    p.v = 114.0;
    let b = Bogie::new(p);
    let x = on_attractor(&b);
    let mut g = c.benchmark_group("bogie");
    g.sample_size(20);
    g.bench_function("integrate_1s_v114_rtol1e-8", |bch| {
        bch.iter(|| {
            let mut st =
                Dop853::new(b.clone(), 0.0, &x, 1.0, Settings::with_tol(1e-8, 1e-10)).unwrap();
            st.run_to_end().unwrap();
            st.stats().accepted
        })
    });
    let x0 = hunting_start();
    let sim = SimSettings::default();
    let cls = ClassifySettings::default();
    g.sample_size(10);
    g.bench_function("simulate_classify_v114", |bch| {
        bch.iter(|| attractor_at(&b, &x0, &sim, &cls).unwrap().0.n)
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
