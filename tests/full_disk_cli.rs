//! `huntmap scan` on a full disk: the write that finds no space fails the scan with one clear
//! line, every file written before stays as it was (never half a file in place of a good one,
//! no temporary left behind), and once there is space again the same command resumes and ends
//! with the bytes of a scan that never met a full disk.
//!
//! The disk is a real one where we can have it: a 4 MiB tmpfs, mounted when the tests run as
//! root (as in CI) and filled up by a filler file (skipped, with the reason printed, where
//! `mount` is refused). Everywhere, the same checks also run with the temporary file of the
//! write redirected to /dev/full (a symbolic link at its name), whose writes fail with ENOSPC.

mod common;
use common::{huntmap, quick, stderr};

use huntmap_scan::store;
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scan(out: &Path, extra: &[&str]) -> Output {
    let file = quick();
    let mut args = vec![
        "scan",
        file.as_str(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ];
    args.extend_from_slice(extra);
    huntmap(&args)
}

fn scan_ok(out: &Path, extra: &[&str]) -> String {
    let o = scan(out, extra);
    let e = stderr(&o);
    assert!(
        o.status.success(),
        "scan into {} failed: {e}",
        out.display()
    );
    e
}

/// A scan that must fail on the full disk: exit status 2 and one error line naming the file
/// and the cause (after the scan's usual `scan: ...` notices, e.g. that it resumed).
fn scan_fails_for_space(out: &Path, extra: &[&str], names: &str) -> String {
    let o = scan(out, extra);
    let all = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "scan on a full disk: {all}");
    let lines: Vec<&str> = all.trim_end().lines().collect();
    let (e, notices) = lines.split_last().expect("an error message");
    assert!(
        e.starts_with("error: ") && notices.iter().all(|l| l.starts_with("scan: ")),
        "one error line expected, last: {all}"
    );
    let e = e.to_string();
    assert!(
        e.contains("No space left on device") && e.contains(names),
        "the error should name the file ({names}) and the cause: {e}"
    );
    assert!(e.contains("run the same command again"), "{e}");
    e
}

fn tmpdir(name: &str) -> PathBuf {
    common::scratch("full", name, true)
}

/// Every file of a results directory with its bytes (sorted by name), but the checkpoint's
/// journal: a line finished before the disk filled up is appended there (whole, see
/// [`journal_is_whole`]) rather than lost, and the rerun resumes from it.
fn snapshot(dir: &Path) -> Vec<(String, Vec<u8>)> {
    journal_is_whole(dir);
    let mut v: Vec<(String, Vec<u8>)> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_none_or(|x| x != "journal"))
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().to_string(),
                fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

/// The journal of `dir`'s map.bin, if there is one, holds whole frames only.
fn journal_is_whole(dir: &Path) {
    let mut lines = vec![None; 64];
    let r = store::replay(&dir.join("map.bin"), 0, &mut lines).unwrap();
    assert!(r.damaged.is_none(), "{:?}", r.damaged);
}

fn names(s: &[(String, Vec<u8>)]) -> Vec<&str> {
    s.iter().map(|(n, _)| n.as_str()).collect()
}

/// Nothing temporary is left: no `*.tmp` file, no staging folder.
fn no_leftovers(dir: &Path) {
    let left: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(
        left.is_empty(),
        "{} holds temporaries: {left:?}",
        dir.display()
    );
}

/// The files a finished scan is compared by (as in scan_cli.rs and kill_cli.rs), plus the
/// pictures.
const RESULTS: [&str; 7] = [
    "map.bin",
    "cells.csv",
    "boundaries.csv",
    "regions_w1.png",
    "regions_w1.svg",
    "regions_w2.png",
    "regions_w2.svg",
];

fn same_results(a: &Path, b: &Path) {
    common::same_files(a, b, &RESULTS);
}

/// The reference: the same scan on a disk with room.
fn reference(root: &Path) -> PathBuf {
    let r = root.join("reference");
    scan_ok(&r, &[]);
    r
}

/// A mounted tmpfs, unmounted (and its mount point removed) on drop.
struct TinyFs {
    dir: PathBuf,
}

impl TinyFs {
    /// Mounts a tmpfs of `size` bytes at `dir`, or says why not.
    fn mount(dir: &Path, size: usize) -> Result<TinyFs, String> {
        let uid = Command::new("id")
            .arg("-u")
            .output()
            .map_err(|e| format!("id -u: {e}"))?;
        let uid = String::from_utf8_lossy(&uid.stdout).trim().to_string();
        if uid != "0" {
            return Err(format!("not root (uid {uid}): cannot mount a tmpfs"));
        }
        fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        let o = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size},mode=0755")])
            .arg("tmpfs")
            .arg(dir)
            .output()
            .map_err(|e| format!("mount: {e}"))?;
        if !o.status.success() {
            let _ = fs::remove_dir(dir);
            return Err(format!(
                "mount -t tmpfs refused: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            ));
        }
        Ok(TinyFs {
            dir: dir.to_path_buf(),
        })
    }

    /// Fills the filesystem with a filler file, leaving `leave` bytes (rounded down to pages)
    /// free; returns the filler's path.
    fn fill(&self, leave: u64) -> PathBuf {
        let path = self.dir.join("filler");
        let mut f = fs::File::create(&path).unwrap();
        let chunk = vec![0u8; 64 << 10];
        loop {
            match f.write(&chunk) {
                Ok(0) => break,
                Ok(_) => {}
                Err(e) if e.raw_os_error() == Some(28) => break,
                Err(e) => panic!("filling {}: {e}", path.display()),
            }
        }
        let len = f.metadata().unwrap().len();
        f.set_len(len.saturating_sub(leave)).unwrap();
        // The disk is full now: one more page does not fit.
        let probe = self.dir.join("probe");
        let r = fs::write(&probe, vec![0u8; leave as usize + 8192]);
        let _ = fs::remove_file(&probe);
        assert!(r.is_err(), "the filesystem did not fill up");
        path
    }
}

impl Drop for TinyFs {
    fn drop(&mut self) {
        let ok = Command::new("umount")
            .arg(&self.dir)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if !ok {
            let _ = Command::new("umount").arg("-l").arg(&self.dir).status();
        }
        let _ = fs::remove_dir(&self.dir);
    }
}

/// A checkpoint write that finds the disk full: the scan stops with one line, the checkpoint
/// holds exactly the lines saved before (its old bytes), and the rerun resumes from it. A
/// rerun over finished results on a full disk leaves every result file as it was; so does a
/// disk that fills up while the pictures are drawn.
#[test]
fn full_tmpfs_keeps_results_and_resumes() {
    let root = tmpdir("tmpfs");
    let fs_dir = root.join("mnt");
    let tiny = match TinyFs::mount(&fs_dir, 4 << 20) {
        Ok(t) => t,
        Err(why) => {
            println!("skipping the tmpfs test: {why} (the /dev/full test still runs)");
            let _ = fs::remove_dir_all(&root);
            return;
        }
    };
    let reference = reference(&root);

    // 1. One line checkpointed, then the disk fills up: one page is left, less than the
    //    two-line checkpoint, so its temporary is cut short by ENOSPC.
    let d = fs_dir.join("a");
    let msg = scan_ok(&d, &["--max-lines", "1"]);
    assert!(msg.contains("stopped with 1 of 2 lines"), "{msg}");
    let before = snapshot(&d);
    // Beside the checkpoint: the folder's owner and lock files (empty or one word).
    assert_eq!(names(&before), [".huntmap-owner", ".lock", "map.bin"]);
    let filler = tiny.fill(4096);
    let e = scan_fails_for_space(&d, &[], "map.bin");
    assert!(e.contains("keeps the lines saved before"), "{e}");
    assert!(
        snapshot(&d) == before,
        "the checkpoint changed on a full disk"
    );
    let kept = store::load(&d.join("map.bin")).unwrap().unwrap();
    assert_eq!(kept.lines.iter().filter(|l| l.is_some()).count(), 1);
    no_leftovers(&d);
    fs::remove_file(&filler).unwrap();
    let msg = scan_ok(&d, &[]);
    assert!(
        msg.contains("resuming") && msg.contains("1 of 2 lines done"),
        "{msg}"
    );
    same_results(&reference, &d);
    no_leftovers(&d);

    // 2. Finished results, then a full disk: rerunning the same command fails and leaves
    //    every result file byte for byte.
    let done = snapshot(&d);
    let filler = tiny.fill(0);
    scan_fails_for_space(&d, &[], "map.bin");
    assert!(snapshot(&d) == done, "results changed on a full disk");
    no_leftovers(&d);
    fs::remove_file(&filler).unwrap();

    // 3. Room for the map and the tables but not for the pictures: the outputs that were
    //    there before stay whole (the finished map is saved), and the rerun writes them.
    let filler = tiny.fill(16 << 10);
    let e = scan_fails_for_space(&d, &[], "regions_w");
    assert!(e.contains("the finished map is saved"), "{e}");
    let after = snapshot(&d);
    assert_eq!(names(&after), names(&done), "files appeared or vanished");
    for ((n, a), (_, b)) in after.iter().zip(&done) {
        assert!(a == b, "{n} was replaced on a full disk");
    }
    no_leftovers(&d);
    fs::remove_file(&filler).unwrap();
    scan_ok(&d, &[]);
    same_results(&reference, &d);

    // 4. A fresh scan whose pictures do not fit: no half picture is left; the rerun resumes
    //    from the saved map and writes them.
    let f = fs_dir.join("b");
    fs::create_dir_all(&f).unwrap();
    // Room for the checkpoints of both ramps (map.bin, its temporary and the journal) and the
    // tables, not for the first picture.
    let filler = tiny.fill(48 << 10);
    scan_fails_for_space(&f, &[], "regions_w");
    let partial = snapshot(&f);
    assert!(
        !names(&partial).iter().any(|n| n.starts_with("regions_")),
        "half pictures left: {:?}",
        names(&partial)
    );
    no_leftovers(&f);
    let map = store::load(&f.join("map.bin")).unwrap().unwrap();
    assert!(map.complete());
    fs::remove_file(&filler).unwrap();
    let msg = scan_ok(&f, &[]);
    assert!(msg.contains("2 of 2 lines done"), "{msg}");
    same_results(&reference, &f);

    drop(tiny);
    let _ = fs::remove_dir_all(&root);
}

/// The same without root: the write's temporary file is a symbolic link to /dev/full.
#[test]
fn dev_full_write_keeps_results_and_resumes() {
    if !Path::new("/dev/full").exists() {
        println!("skipping: no /dev/full on this system");
        return;
    }
    let root = tmpdir("devfull");
    let reference = reference(&root);
    let d = root.join("a");
    scan_ok(&d, &["--max-lines", "1"]);
    let before = snapshot(&d);

    // The checkpoint.
    std::os::unix::fs::symlink("/dev/full", d.join("map.bin.tmp")).unwrap();
    scan_fails_for_space(&d, &[], "map.bin");
    assert!(snapshot(&d) == before, "the checkpoint changed");
    no_leftovers(&d);
    let msg = scan_ok(&d, &[]);
    assert!(msg.contains("1 of 2 lines done"), "{msg}");
    same_results(&reference, &d);

    // An output table of finished results.
    let done = snapshot(&d);
    std::os::unix::fs::symlink("/dev/full", d.join("cells.csv.tmp")).unwrap();
    let e = scan_fails_for_space(&d, &[], "cells.csv");
    assert!(e.contains("the finished map is saved"), "{e}");
    assert!(snapshot(&d) == done, "results changed");
    no_leftovers(&d);
    scan_ok(&d, &[]);
    same_results(&reference, &d);
    let _ = fs::remove_dir_all(&root);
}
