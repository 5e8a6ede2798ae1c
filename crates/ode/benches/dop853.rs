//! Van der Pol (μ = 1) over 100 s at rtol 1e-8: the plain integration, with the dense output
//! switched off and on, and with the variational equations (monodromy-style, m = n). And the
//! variational equations of a 6-dim linear chain with a dead band (two switching surfaces, 88
//! switches in 100 s), with the switch tests interpolating the whole state (42 components) or
//! only the base state (`switch_dim` = 6).

#[path = "../tests/common/mod.rs"]
mod common;

use common::{DeadBandChain, VanDerPol};
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use huntmap_ode::{Direction, Dop853, Section, Settings, Tangent};

fn settings(dense: bool) -> Settings {
    Settings {
        rtol: 1e-8,
        atol: 1e-10,
        dense_output: dense,
        ..Settings::default()
    }
}

fn bench(c: &mut Criterion) {
    let f = VanDerPol { mu: 1.0 };
    c.bench_function("vdp_100s_rtol1e-8", |b| {
        b.iter(|| {
            let mut ode =
                Dop853::new(f, 0.0, black_box(&[2.0, 0.0]), 100.0, settings(false)).unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
    c.bench_function("vdp_100s_rtol1e-8_dense", |b| {
        b.iter(|| {
            let mut ode =
                Dop853::new(f, 0.0, black_box(&[2.0, 0.0]), 100.0, settings(true)).unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
    c.bench_function("vdp_100s_rtol1e-8_section", |b| {
        b.iter(|| {
            let mut ode = Dop853::new(f, 0.0, black_box(&[2.0, 0.0]), 100.0, settings(true))
                .unwrap()
                .with_sections(vec![Section::new(1, 0.0, Direction::Falling)])
                .unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
    c.bench_function("vdp_100s_rtol1e-8_tangent", |b| {
        let tan = Tangent::full(f);
        let z0 = tan.initial_state(&[2.0, 0.0]).unwrap();
        b.iter(|| {
            let mut ode =
                Dop853::new(tan.clone(), 0.0, black_box(&z0), 100.0, settings(false)).unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
    // Variational equations of a 6-dim linear chain with a dead band (n + n² = 42 components),
    // two switching surfaces.
    let chain = Tangent::full(DeadBandChain::bench());
    let z0 = chain
        .initial_state(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0])
        .unwrap();
    let chain_settings = Settings {
        blowup_dim: 6,
        ..settings(false)
    };
    c.bench_function("chain6_tangent_100s_switches", |b| {
        b.iter(|| {
            let mut ode =
                Dop853::new(chain.clone(), 0.0, black_box(&z0), 100.0, chain_settings).unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
    // The same with the switch tests interpolating only the base state.
    let chain_settings = Settings {
        switch_dim: 6,
        ..chain_settings
    };
    c.bench_function("chain6_tangent_100s_switches_switch_dim6", |b| {
        b.iter(|| {
            let mut ode =
                Dop853::new(chain.clone(), 0.0, black_box(&z0), 100.0, chain_settings).unwrap();
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
