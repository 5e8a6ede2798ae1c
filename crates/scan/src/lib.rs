//! Simulation and classification of the bogie's attractors, one-parameter ramps (brute-force
//! bifurcation diagrams) and parameter-plane scans.
//!
//! - `cell`: one cell from one start, made true to the centred equilibrium's stability
//!   (no SHM where it is unstable) and extended where the period has not settled;
//! - `starts`: the distinct attractors several starts reach (mirror pairs folded);
//! - `label`: region-map labels and their order;
//! - `recording`: what a simulation records (section points, impacts, extrema) and how it ended;
//! - `period`: period detection on the sigma_t section (the classification's and the early stop's);
//! - `simulate`: event-exact integration with the Poincaré sections of Eqs.(14)-(15);
//! - `classify`: the paper's n-p-q symbol per wheelset, SHM, S/AS, quasi-periodic vs chaotic;
//! - `diagram`: the paper's ramp, the attractor at one parameter value starting the next;
//! - `diagram_spec`: diagram spec files (TOML), the ramps of the paper's figures;
//! - `scanfile`: scan files (TOML): two axes, the sweep, tolerances, the initial state;
//! - `grid`: a plane as warm-started lines swept in parallel;
//! - `objective`: what a cell computes (classes, or a scalar such as the critical disturbance);
//! - `refine`: bisection of class changes along the ramped axis;
//! - `checksum`: FNV-1a, the map files' checksum and the scan files' fingerprint;
//! - `store`: the map and checkpoint file (bincode with a checksum);
//! - `shard`: slices of a scan for clusters (`--shard I/N`) and their merge;
//! - `critical`: the critical curves beside a scan, as stored (`critical.bin`, and in shards);
//! - `request`: a scan as a command runs it: its checks, resumption, checkpoints and the
//!   critical curves computed once at its end, and the merge of its shards.
//!
//! Data and leaf algorithms sit below those that use them (error, checksum, recording, period,
//! classify, simulate, ...): no module imports one that imports it back.

pub mod cell;
pub mod checksum;
pub mod classify;
pub mod critical;
pub mod diagram;
pub mod diagram_spec;
pub mod error;
pub mod grid;
pub mod label;
pub mod objective;
pub mod period;
pub mod recording;
pub mod refine;
pub mod request;
pub mod scanfile;
pub mod shard;
pub mod simulate;
pub mod starts;
pub mod store;

pub use classify::{classify, Attractor, ClassifySettings, Kind, WheelsetClass};
pub use error::ScanError;
pub use grid::{run_line, run_scan, Cell, Control, LineResult};
pub use label::{label_key, region_label, set_label, RegionLabel};
pub use refine::Boundary;
pub use scanfile::{ScanSpec, SpecError};
pub use simulate::{
    simulate, EarlyStop, Impact, Outcome, Recording, SectionPoint, Side, SimSettings,
};
pub use starts::{Found, Start};
pub use store::StoredMap;
