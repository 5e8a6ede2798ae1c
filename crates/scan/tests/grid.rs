//! The grid scanner: results independent of the thread count and of a stop and resume (bytes of
//! the stored map), the early-stop shortcut leaves every class as it is, boundaries are located
//! to the tolerance between cells of different class.

use huntmap_scan::grid::{evaluations, run_scan, Control, LineResult};
use huntmap_scan::scanfile::parse;
use huntmap_scan::store::{encode, StoredMap};
use huntmap_scan::{region_label, ScanSpec};

/// Speeds across the 1-1-1 / 1-2-2 / symmetry-breaking range of the criterion bogie, two K_py
/// lines, short transients: 2 x 6 cells.
const QUICK: &str = r#"
name = "grid-test"
wheelsets = [1, 2]
[x]
param = "v"
from = 100
to = 125
points = 6
[y]
param = "K_py"
from = 5.2e6
to = 7e6
points = 2
[simulation]
first_transient = 20
transient = 5
record = 5
[refine]
tolerance = 1.0
"#;

fn spec(text: &str) -> ScanSpec {
    parse(text).unwrap()
}

fn run(
    spec: &ScanSpec,
    threads: usize,
    control: &Control,
    done: Vec<Option<LineResult>>,
) -> Vec<Option<LineResult>> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| run_scan(spec, done, control, &|| {}, &|_| Ok(())).unwrap())
}

fn bytes(spec: &ScanSpec, lines: Vec<Option<LineResult>>) -> Vec<u8> {
    encode(&StoredMap {
        spec_text: String::new(),
        fingerprint: spec.fingerprint(),
        lines,
    })
}

#[test]
fn threads_and_resume_give_identical_bytes_and_early_stop_keeps_classes() {
    let s = spec(QUICK);
    let t0 = std::time::Instant::now();
    let one = run(&s, 1, &Control::default(), vec![]);
    let t_one = t0.elapsed();
    assert!(one.iter().all(Option::is_some));
    let two = run(&s, 2, &Control::default(), vec![]);
    assert_eq!(
        bytes(&s, one.clone()),
        bytes(&s, two),
        "thread count changed the results"
    );

    // Stop after one line, then resume.
    let part = run(&s, 2, &Control::with_budget(1), vec![]);
    assert_eq!(part.iter().filter(|l| l.is_some()).count(), 1);
    let resumed = run(&s, 2, &Control::default(), part);
    assert_eq!(
        bytes(&s, one.clone()),
        bytes(&s, resumed),
        "resume changed the results"
    );

    // The early stop is a shortcut only: the same labels without it.
    let full = spec(&QUICK.replace("record = 5", "record = 5\nearly_stop = 0"));
    assert!(full.sim.early_stop.is_none());
    let t0 = std::time::Instant::now();
    let slow = run(&full, 1, &Control::default(), vec![]);
    let t_slow = t0.elapsed();
    let mut labels = Vec::new();
    for (a, b) in one.iter().flatten().zip(slow.iter().flatten()) {
        for (ca, cb) in a.all_cells().zip(b.all_cells()) {
            for w in 0..3 {
                let (la, lb) = (
                    region_label(&ca.attractor, w),
                    region_label(&cb.attractor, w),
                );
                assert_eq!(
                    la, lb,
                    "v = {} K_py = {}: early stop changed the class",
                    ca.value, a.value
                );
                labels.push(la);
            }
        }
    }
    eprintln!("labels {labels:?}; 1 thread: {t_one:?} with early stop, {t_slow:?} without");
    // Something to refine: not all one class.
    labels.sort();
    labels.dedup();
    assert!(labels.len() >= 2, "{labels:?}");

    // Boundaries: inside a pair of neighbouring cells of different label, to the tolerance.
    let e = evaluations(&s, &one);
    // Both ramps (the default): 12 cells up, 12 down.
    assert_eq!(e.grid_cells, 24);
    let mut n = 0;
    for l in one.iter().flatten() {
        assert_eq!(l.down.len(), l.cells.len());
        let up = l.boundaries.iter().map(|b| (b, &l.cells));
        for (b, cells) in up.chain(l.down_boundaries.iter().map(|b| (b, &l.down))) {
            n += 1;
            assert!((b.to - b.from).abs() <= s.refine_tol + 1e-12, "{b:?}");
            assert_ne!(b.before, b.after);
            let k = cells.iter().position(|c| c.value > b.at()).unwrap();
            let (lo, hi) = (&cells[k - 1], &cells[k]);
            assert_ne!(
                region_label(&lo.attractor, b.wheelset),
                region_label(&hi.attractor, b.wheelset),
                "{b:?}"
            );
        }
    }
    assert!(n > 0);
    assert!(e.refine_evals > 0 && e.refine_evals < e.uniform_equivalent);
}
