//! The right-hand side and the Jacobian products allocate nothing (scans call them millions of
//! times): a counting global allocator sees no allocation on this thread during the calls.

use huntmap_model::{Bogie, Params, DIM};
use huntmap_system::{Linearize, VectorField};

#[global_allocator]
static GLOBAL: huntmap_testkit::Counting = huntmap_testkit::Counting;

#[test]
fn rhs_and_jacobian_products_do_not_allocate() {
    let b = Bogie::new(Params::criterion());
    let x = [0.01; DIM];
    let mut out = [0.0; DIM];
    let v = [0.5; DIM * DIM];
    let mut jv = [0.0; DIM * DIM];
    let before = huntmap_testkit::allocations();
    for mode in [0u64, 0b101010, 0b111111] {
        b.rhs(0.0, &x, mode, &mut out);
        b.rhs_and_jv(0.0, &x, mode, &v, DIM, &mut out, &mut jv);
        b.rhs_and_jv(0.0, &x, mode, &v[..DIM], 1, &mut out, &mut jv[..DIM]);
    }
    let after = huntmap_testkit::allocations();
    assert_eq!(after - before, 0, "allocations in rhs / rhs_and_jv");
    assert!(out.iter().all(|v| v.is_finite()));
}
