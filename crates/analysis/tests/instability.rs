//! The instability speed of period-1 hunting for the criterion parameters (new wheels).

use huntmap_analysis::{instability, InstabilitySettings};
use huntmap_model::Params;

#[test]
fn criterion_new_wheels() {
    let t0 = std::time::Instant::now();
    let r = instability(&Params::criterion(), &InstabilitySettings::default()).unwrap();
    eprintln!("{:?} in {:?}", r, t0.elapsed());
    for (name, b) in &r.branches {
        eprintln!(
            "{name}: {} points, end {}, specials {:?}",
            b.points.len(),
            b.end,
            b.special
                .iter()
                .map(|s| (s.kind, s.param))
                .collect::<Vec<_>>()
        );
    }
}
