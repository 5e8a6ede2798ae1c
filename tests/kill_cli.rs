//! SIGKILL at 10 moments spread over a scan's run (and over a shard's): after each kill the
//! checkpoint on disk is either absent or intact (never half a file), and the rerun ends with
//! the bytes of an uninterrupted scan.

mod common;

use huntmap_scan::{shard, store};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("kill", name, true)
}

fn cmd(out: &Path, extra: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_huntmap"));
    let file = common::scan_file("quick-shard.toml");
    c.args([
        "scan",
        &file,
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ])
    .args(extra)
    .stdout(Stdio::null())
    .stderr(Stdio::null());
    c
}

#[test]
fn killed_at_ten_moments_scans_rerun_to_identical_bytes() {
    let root = tmpdir("kill");
    let full = root.join("full");
    let t0 = Instant::now();
    assert!(cmd(&full, &[]).status().unwrap().success());
    let run_time = t0.elapsed();
    let sharded = root.join("shard-full");
    assert!(cmd(&sharded, &["--shard", "1/2"])
        .status()
        .unwrap()
        .success());
    // Moments spread over the run, with a fixed pseudo-random jitter.
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    for k in 0..10u32 {
        seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
        let jitter = (seed >> 33) as f64 / (1u64 << 31) as f64;
        let at = run_time.mul_f64((f64::from(k) + jitter) / 10.0);
        let as_shard = k % 3 == 2;
        let d = root.join(format!("k{k}"));
        let extra: &[&str] = if as_shard { &["--shard", "1/2"] } else { &[] };
        let mut child = cmd(&d, extra).spawn().unwrap();
        std::thread::sleep(at);
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        // Whatever is on disk is whole: absent or passing its checksum.
        if as_shard {
            let p = d.join("shard-1-of-2.bin");
            assert!(
                shard::load(&p).is_ok(),
                "kill {k} at {at:?}: damaged {}",
                p.display()
            );
        } else {
            let p = d.join("map.bin");
            assert!(
                store::load(&p).is_ok(),
                "kill {k} at {at:?}: damaged {}",
                p.display()
            );
        }
        assert!(
            cmd(&d, extra).status().unwrap().success(),
            "rerun after kill {k}"
        );
        if as_shard {
            common::same_files(&sharded, &d, &["shard-1-of-2.bin"]);
        } else {
            common::same_files(&full, &d, &["map.bin", "cells.csv", "boundaries.csv"]);
        }
    }
    let _ = std::fs::remove_dir_all(&root);
}
