//! `huntmap slurm X.toml --tasks N`: a scan as a Slurm job array. Writes, in
//! `<out>/slurm/`, `scan.sbatch` (`--array=0-(N-1)`, task i runs `huntmap scan X.toml --shard
//! i/N`), `merge.sbatch` (`huntmap merge <out>`) and `submit.sh` (submits the array, then the
//! merge with `--dependency=afterok:<array>`); with `--submit` it submits them itself. A task that
//! fails or is pre-empted and rerun by Slurm (`--requeue`) resumes from its shard's checkpoint.

use crate::output::{ensure_dir, write_atomic};
use crate::scan::ScanFile;
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Args, Debug)]
pub struct SlurmArgs {
    /// Array tasks (shards), at least 1.
    #[arg(long, value_name = "N")]
    pub tasks: usize,
    /// Slurm partition (sbatch --partition).
    #[arg(long, value_name = "P")]
    pub partition: Option<String>,
    /// Time limit of each task (sbatch --time, e.g. 2:00:00).
    #[arg(long, value_name = "T")]
    pub time: Option<String>,
    /// Cores per task (sbatch --cpus-per-task; the scan's --threads).
    #[arg(long, default_value_t = 1)]
    pub cpus_per_task: usize,
    #[command(flatten)]
    pub scan: ScanFile,
    /// The huntmap binary the jobs run (default: this one); it must be reachable from the nodes.
    #[arg(long)]
    pub huntmap: Option<PathBuf>,
    /// Submit the array and the merge job with sbatch.
    #[arg(long)]
    pub submit: bool,
}

/// Single-quotes a word for sh.
fn q(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

fn abs(p: &Path) -> Result<PathBuf, String> {
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
    Ok(cwd.join(p))
}

fn sbatch_value(flag: &str, v: &str) -> Result<(), String> {
    if v.is_empty()
        || v.chars()
            .any(|c| c.is_whitespace() || c == '\'' || c == '"')
    {
        return Err(format!("--{flag} {v:?}: must be one word"));
    }
    Ok(())
}

/// Whether `t` is one of sbatch's time formats: `M`, `M:S`, `H:M:S`, `D-H`, `D-H:M`,
/// `D-H:M:S` (whole numbers; sbatch also takes "infinite"/"unlimited").
fn slurm_time(t: &str) -> bool {
    if matches!(t, "infinite" | "unlimited" | "UNLIMITED") {
        return true;
    }
    let num = |x: &str| !x.is_empty() && x.len() <= 9 && x.bytes().all(|b| b.is_ascii_digit());
    let (days, rest) = match t.split_once('-') {
        Some((d, r)) => (Some(d), r),
        None => (None, t),
    };
    let parts: Vec<&str> = rest.split(':').collect();
    parts.len() <= 3 && parts.iter().all(|p| num(p)) && days.map_or(true, num)
}

pub fn run(a: &SlurmArgs) -> Result<(), String> {
    if a.tasks == 0 {
        return Err("--tasks 0: must be at least 1".into());
    }
    if a.cpus_per_task == 0 {
        return Err("--cpus-per-task 0: must be at least 1".into());
    }
    for (flag, v) in [("partition", &a.partition), ("time", &a.time)] {
        if let Some(v) = v {
            sbatch_value(flag, v)?;
        }
    }
    if let Some(t) = &a.time {
        if !slurm_time(t) {
            return Err(format!(
                "--time {:?}: not a Slurm time (minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS)",
                huntmap_model::error::cut(t)
            ));
        }
    }
    let (_, spec) = a.scan.read()?;
    let lines = spec.axes().1.points;
    if a.tasks > lines {
        return Err(format!(
            "--tasks {}: more than the scan's {lines} lines (a task would have no line to compute)",
            a.tasks
        ));
    }
    let out = abs(&a.scan.out_dir(&spec))?;
    let dir = out.join("slurm");
    ensure_dir(&dir)?;
    let file = abs(&a.scan.file)?;
    let exe = match &a.huntmap {
        Some(p) => abs(p)?,
        None => std::env::current_exe().map_err(|e| format!("path of huntmap: {e}"))?,
    };
    let cwd = std::env::current_dir().map_err(|e| format!("current directory: {e}"))?;
    let (exe_s, file_s, out_s, dir_s, cwd_s) = (
        exe.display().to_string(),
        file.display().to_string(),
        out.display().to_string(),
        dir.display().to_string(),
        cwd.display().to_string(),
    );
    for s in [&out_s, &dir_s, &cwd_s] {
        if s.chars().any(char::is_whitespace) {
            return Err(format!(
                "{s}: Slurm's #SBATCH lines take no paths with spaces"
            ));
        }
    }
    let n = a.tasks;
    let mut head = format!("#!/bin/bash\n#SBATCH --job-name=huntmap-{}\n", spec.name);
    if let Some(p) = &a.partition {
        head += &format!("#SBATCH --partition={p}\n");
    }
    head += &format!("#SBATCH --chdir={cwd_s}\n");
    let mut scan = head.clone();
    scan += &format!("#SBATCH --array=0-{}\n", n - 1);
    scan += &format!("#SBATCH --cpus-per-task={}\n", a.cpus_per_task);
    if let Some(t) = &a.time {
        scan += &format!("#SBATCH --time={t}\n");
    }
    scan += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
    scan += &format!("#SBATCH --output={dir_s}/scan-%A_%a.out\n");
    scan += &format!(
        "# Task i computes shard i/{n} of {file_s}; a rerun task resumes from its checkpoint.\nset -eu\nexec {} scan {} --out {} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
        q(&exe_s),
        q(&file_s),
        q(&out_s),
        a.cpus_per_task
    );
    let mut merge = head;
    merge += "#SBATCH --cpus-per-task=1\n";
    merge += &format!("#SBATCH --output={dir_s}/merge-%j.out\n");
    merge += &format!(
        "# Runs after every task of the array succeeded (submit.sh: --dependency=afterok).\nset -eu\nexec {} merge {}\n",
        q(&exe_s),
        q(&out_s)
    );
    let submit = format!(
        "#!/bin/sh\n# Submits the scan array, then the merge job that waits for it.\nset -eu\narray=$(sbatch --parsable {})\narray=${{array%%;*}}\nmerge=$(sbatch --parsable --dependency=afterok:$array --kill-on-invalid-dep=yes {})\necho \"array job $array, merge job ${{merge%%;*}}\"\n",
        q(&format!("{dir_s}/scan.sbatch")),
        q(&format!("{dir_s}/merge.sbatch"))
    );
    let paths = [
        (dir.join("scan.sbatch"), scan),
        (dir.join("merge.sbatch"), merge),
        (dir.join("submit.sh"), submit),
    ];
    for (p, body) in &paths {
        write_atomic(p, body.as_bytes())?;
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(p, std::fs::Permissions::from_mode(0o755));
        }
    }
    if !a.submit {
        eprintln!(
            "slurm: wrote {}/scan.sbatch ({n} tasks), merge.sbatch and submit.sh; submit with sh {}/submit.sh",
            dir_s, dir_s
        );
        return Ok(());
    }
    let sbatch = |args: &[&str]| -> Result<String, String> {
        let o = Command::new("sbatch")
            .args(args)
            .output()
            .map_err(|e| format!("cannot run sbatch: {e}"))?;
        if !o.status.success() {
            let err = String::from_utf8_lossy(&o.stderr);
            return Err(format!(
                "sbatch {}: {}",
                args.join(" "),
                err.lines().next().unwrap_or("failed")
            ));
        }
        let id = String::from_utf8_lossy(&o.stdout).trim().to_string();
        let id = id.split(';').next().unwrap_or("").to_string();
        if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
            return Err(format!(
                "sbatch {}: unexpected answer {id:?}",
                args.join(" ")
            ));
        }
        Ok(id)
    };
    let scan_script = format!("{dir_s}/scan.sbatch");
    let merge_script = format!("{dir_s}/merge.sbatch");
    let array = sbatch(&["--parsable", &scan_script])?;
    let dep = format!("--dependency=afterok:{array}");
    let merge_id = sbatch(&[
        "--parsable",
        &dep,
        "--kill-on-invalid-dep=yes",
        &merge_script,
    ])?;
    crate::say!("array job {array}, merge job {merge_id}");
    eprintln!(
        "slurm: submitted {n} tasks as job {array} and the merge as job {merge_id}; results in {out_s}"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::slurm_time;

    #[test]
    fn slurm_time_formats() {
        for t in [
            "30",
            "30:00",
            "4:00:00",
            "1-0",
            "1-12",
            "1-12:30",
            "1-12:30:00",
            "infinite",
        ] {
            assert!(slurm_time(t), "{t}");
        }
        for t in [
            "abc",
            "",
            "1 h",
            "1:2:3:4",
            "-1",
            "1-",
            "1-2:3:4:5",
            "1.5",
            ":30",
            "2h",
            "1--2",
        ] {
            assert!(!slurm_time(t), "{t}");
        }
    }
}
