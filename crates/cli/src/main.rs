//! `huntmap`: hunting of a three-axle locomotive bogie above its critical speed.
//!
//! Subcommands: `critical` (linear critical speed), `simulate` (one attractor, n-p-q per
//! wheelset), `diagram` (brute-force bifurcation diagram by ramping a parameter), `scan` (a
//! parameter plane into region maps, from a scan file), `plot` (redraw a scan's maps),
//! `continue` (periodic-orbit continuation), `instability` (instability speed of period-1 hunting),
//! `match` (suspension matching), `trace` (two-parameter curves), `disturbance` (the smallest
//! disturbance that starts hunting).

mod continue_cmd;
mod critical;
mod curves_out;
mod diagram;
mod disturbance;
mod instability;
mod match_cmd;
mod match_pictures;
mod output;
mod params;
mod plot_cmd;
mod scalar_out;
mod scan;
mod simulate;
mod slurm;
mod trace;
mod trace_scan;

use clap::{Parser, Subcommand};

/// Prints a line to stdout; a closed pipe (`huntmap ... | head`) ends the output quietly
/// instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write;
        if writeln!(std::io::stdout(), $($arg)*).is_err() {
            std::process::exit(0);
        }
    }};
}

#[derive(Parser, Debug)]
#[command(
    name = "huntmap",
    version,
    about = "Hunting patterns of a three-axle locomotive bogie with flange contact"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Linear critical speed v_L: Hopf of the centred equilibrium, by eigenvalues and bisection.
    Critical(critical::CriticalArgs),
    /// Simulate at one speed and classify the attractor (n-p-q per wheelset).
    Simulate(simulate::SimulateArgs),
    /// Brute-force bifurcation diagram: ramp a parameter, the attractor starting the next step.
    Diagram(diagram::DiagramArgs),
    /// Continue the period-1 hunting orbit in a parameter: branch, special points, plot.
    Continue(continue_cmd::ContinueArgs),
    /// Instability speed of period-1 hunting, symmetry-breaking and nonlinear critical speeds.
    Instability(instability::InstabilityArgs),
    /// Smallest disturbance that starts hunting (at one speed, or along v), beside the unstable orbit.
    Disturbance(disturbance::DisturbanceArgs),
    /// Suspension matching: the (K_px, K_py) that maximises the instability speed of period 1.
    Match(match_cmd::MatchArgs),
    /// Trace two-parameter curves of special points (Hopf, grazing, fold, pitchfork, period doubling, Neimark-Sacker), seeded by hand or from a scan's boundaries.
    Trace(trace::TraceArgs),
    /// Scan a parameter plane from a scan file into region maps (resumable).
    Scan(scan::ScanArgs),
    /// Redraw a scan's region maps from its stored map (results/<name>/map.bin).
    Plot(plot_cmd::PlotArgs),
    /// Combine the shards of a scan (scan --shard I/N) into its map and outputs.
    Merge(scan::MergeArgs),
    /// Write (and with --submit, submit) a Slurm job array running a scan as shards, and its merge.
    Slurm(slurm::SlurmArgs),
}

/// A binary built for x86-64-v3 (.cargo/config.toml) on a CPU without AVX2/FMA: one line and
/// exit 2, before any vector instruction of its own runs.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[inline(never)]
fn check_cpu() {
    if !(std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")) {
        eprintln!("error: this huntmap was built for x86-64-v3 (AVX2, FMA) and this CPU lacks them: rebuild with RUSTFLAGS=\"-C target-cpu=x86-64\"");
        std::process::exit(2);
    }
}

#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
fn check_cpu() {}

fn main() {
    check_cpu();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // One line, like every other error; --help has the rest.
            let msg = e.to_string();
            let first = msg
                .lines()
                .next()
                .unwrap_or("invalid arguments")
                .trim_start_matches("error: ");
            eprintln!("error: {first} (see huntmap --help)");
            std::process::exit(2);
        }
        Err(e) => e.exit(),
    };
    let result = match cli.command {
        Command::Critical(a) => critical::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Diagram(a) => diagram::run(&a),
        Command::Continue(a) => continue_cmd::run(&a),
        Command::Instability(a) => instability::run(&a),
        Command::Disturbance(a) => disturbance::run(&a),
        Command::Match(a) => match_cmd::run(&a),
        Command::Trace(a) => trace::run(&a),
        Command::Scan(a) => scan::run(&a),
        Command::Plot(a) => plot_cmd::run(&a),
        Command::Merge(a) => scan::merge(&a),
        Command::Slurm(a) => slurm::run(&a),
    };
    if let Err(e) = result {
        eprintln!("error: {}", one_line(&e));
        std::process::exit(2);
    }
}

/// The longest error line printed: the values in a message are cut where they are echoed;
/// this guards the line as a whole.
const ERROR_MAX: usize = 1000;

/// An error message as one line of at most `ERROR_MAX` characters.
fn one_line(e: &str) -> String {
    let flat = e.replace(['\n', '\r'], " ");
    if flat.chars().count() <= ERROR_MAX {
        flat
    } else {
        let head: String = flat.chars().take(ERROR_MAX).collect();
        format!("{head}... (cut)")
    }
}
