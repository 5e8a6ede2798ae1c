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
use huntmap_system::VectorField;

fn settings(dense: bool) -> Settings {
    Settings {
        rtol: 1e-8,
        atol: 1e-10,
        dense_output: dense,
        ..Settings::default()
    }
}

/// Benchmark `name`: `field` from `x0` over 100 s with `s`, stopping on none of `sections`.
fn over_100s<F: VectorField + Clone>(
    c: &mut Criterion,
    name: &str,
    field: &F,
    x0: &[f64],
    s: Settings,
    sections: &[Section],
) {
    c.bench_function(name, |b| {
        b.iter(|| {
            let mut ode = Dop853::new(field.clone(), 0.0, black_box(x0), 100.0, s).unwrap();
            if !sections.is_empty() {
                ode = ode.with_sections(sections.to_vec()).unwrap();
            }
            ode.run_to_end().unwrap();
            black_box(ode.state()[0])
        })
    });
}

fn bench(c: &mut Criterion) {
    let f = VanDerPol { mu: 1.0 };
    let x0 = [2.0, 0.0];
    over_100s(c, "vdp_100s_rtol1e-8", &f, &x0, settings(false), &[]);
    over_100s(c, "vdp_100s_rtol1e-8_dense", &f, &x0, settings(true), &[]);
    let falling = [Section::new(1, 0.0, Direction::Falling)];
    over_100s(
        c,
        "vdp_100s_rtol1e-8_section",
        &f,
        &x0,
        settings(true),
        &falling,
    );
    let tan = Tangent::full(f);
    let z0 = tan.initial_state(&x0).unwrap();
    over_100s(
        c,
        "vdp_100s_rtol1e-8_tangent",
        &tan,
        &z0,
        settings(false),
        &[],
    );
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
    let name = "chain6_tangent_100s_switches";
    over_100s(c, name, &chain, &z0, chain_settings, &[]);
    // The same with the switch tests interpolating only the base state.
    let chain_settings = Settings {
        switch_dim: 6,
        ..chain_settings
    };
    let name = "chain6_tangent_100s_switches_switch_dim6";
    over_100s(c, name, &chain, &z0, chain_settings, &[]);
}

criterion_group!(benches, bench);
criterion_main!(benches);
