//! Right-hand side and Jacobian cost of the bogie (ns per evaluation).
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use huntmap_model::{Bogie, Params, DIM};
use huntmap_system::{Linearize, VectorField};

fn bench(c: &mut Criterion) {
    let mut p = Params::criterion();
    p.v = 114.0;
    let b = Bogie::new(p);
    let x: [f64; DIM] = [
        0.05, -0.02, 0.03, 0.01, -0.01, 0.02, 0.01, 0.001, 0.0005, 0.006, -0.004, 0.0095, 0.002,
        -0.001, 0.0015, 0.003, 0.0002, 0.0001,
    ];
    let mut out = [0.0; DIM];
    c.bench_function("rhs", |bch| {
        bch.iter(|| b.rhs(0.0, black_box(&x), 0b101010, &mut out))
    });
    let mut eye = [0.0; DIM * DIM];
    for i in 0..DIM {
        eye[i * DIM + i] = 1.0;
    }
    let mut jv = [0.0; DIM * DIM];
    c.bench_function("rhs_and_jv_18", |bch| {
        bch.iter(|| b.rhs_and_jv(0.0, black_box(&x), 0b101010, &eye, DIM, &mut out, &mut jv))
    });
    let t = [1.0; DIM];
    let mut jt = [0.0; DIM];
    c.bench_function("rhs_and_jv_1", |bch| {
        bch.iter(|| b.rhs_and_jv(0.0, black_box(&x), 0b101010, &t, 1, &mut out, &mut jt))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
