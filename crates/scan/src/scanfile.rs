//! Scan files: one TOML file per parameter plane (DESIGN.md, "Results"). A scan names two axes
//! (any model parameter), which of them is ramped with warm starts and in which direction, the
//! simulation and classification tolerances, the initial state, the wheelsets mapped and the
//! boundary-refinement tolerance. Unknown keys, empty or reversed ranges and non-physical values
//! are refused with one line naming the key.
//!
//! ```toml
//! name = "quick-vkpy"
//! preset = "new"              # or "worn"
//! wheelsets = [1, 2, 3]       # which wheelsets get a map
//! [params]                    # overrides, the paper's symbols
//! K_px = 4.113e7
//! [x]
//! param = "v"
//! from = 90.0
//! to = 130.0
//! points = 9
//! [y]
//! param = "K_py"
//! from = 4e6
//! to = 8e6
//! points = 3                  # or: values = [4e6, 5.2e6, 8e6] (increasing)
//! [sweep]
//! axis = "x"                  # the ramped axis: "x" or "y"
//! direction = "both"          # "up", "down", or "both" (default): each line up, then down
//!                             # from the hunting state found at its top
//! [simulation]
//! first_transient = 40.0      # at the first cell of a line [s]
//! transient = 10.0            # at each following cell [s]
//! record = 10.0               # [s]
//! rtol = 1e-8
//! atol = 1e-10
//! early_stop = 1e-6           # stop on section points repeating to this (0: off)
//! lyapunov = false            # true: at every cell; false: only where not periodic
//! extend_cap = 30.0           # extra simulated time for a cell whose period is not found [s]
//! centre_cap = 300.0          # time allowed to leave an unstable centred equilibrium [s]
//! [classify]
//! n_max = 16
//! period_tol = 1e-4
//! stationary_amplitude = 1e-6
//! chaos_threshold = 0.1
//! [refine]
//! tolerance = 0.05            # boundaries located to this along the ramped axis (0: off)
//! [init]                      # initial state (Eq.(13) names), default y_w1 = 5 mm
//! y_w1 = 0.005
//! [[starts]]                  # extra initial states tried at every cell (cold, first_transient)
//! y_w1 = 0.009
//! ```

use crate::classify::ClassifySettings;
use crate::objective::{DisturbanceObjective, InstabilityObjective, Objective, FAMILIES};
use crate::simulate::{EarlyStop, SimSettings, MAX_SIMULATED};
use huntmap_model::error::{cut, short, toml_value};
use huntmap_model::state::{self, DIM};
use huntmap_model::{Param, Params, Preset};
use serde::Serialize;
use thiserror::Error;

/// A scan file that cannot be used; the message names the key.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SpecError {
    #[error("{key}: {reason}")]
    Key { key: String, reason: String },
    #[error("{0}")]
    Syntax(String),
}

fn key_err(key: &str, reason: impl Into<String>) -> SpecError {
    SpecError::Key {
        key: key.to_string(),
        reason: reason.into(),
    }
}

/// One axis of the plane: `points` values evenly spaced from `from` to `to`, both included, or
/// the increasing list `list` (a scan file's `values = [..]`; then `from`, `to` and `points`
/// are its first, last and count).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Axis {
    pub param: Param,
    pub from: f64,
    pub to: f64,
    pub points: usize,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub list: Vec<f64>,
}

impl Axis {
    /// An evenly spaced axis.
    pub fn uniform(param: Param, from: f64, to: f64, points: usize) -> Axis {
        Axis {
            param,
            from,
            to,
            points,
            list: vec![],
        }
    }
    pub fn values(&self) -> Vec<f64> {
        if !self.list.is_empty() {
            return self.list.clone();
        }
        let n = self.points;
        (0..n)
            .map(|k| {
                if k + 1 == n {
                    self.to
                } else {
                    self.from + (self.to - self.from) * k as f64 / (n - 1) as f64
                }
            })
            .collect()
    }
    /// Distance between neighbouring values (the smallest, for a list).
    pub fn spacing(&self) -> f64 {
        if !self.list.is_empty() {
            return self
                .list
                .windows(2)
                .map(|w| w[1] - w[0])
                .fold(f64::INFINITY, f64::min);
        }
        (self.to - self.from) / (self.points - 1) as f64
    }
}

/// Which axis is ramped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Which {
    X,
    Y,
}

/// A parsed, checked scan.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ScanSpec {
    pub name: String,
    pub description: String,
    pub preset: Preset,
    /// The base parameters: the preset with the `[params]` overrides.
    pub params: Params,
    pub x: Axis,
    pub y: Axis,
    /// The ramped axis; the other one numbers the lines.
    pub ramp: Which,
    /// Ramp from `from` to `to` (true) or back (false): the primary ramp, whose attractors
    /// make the map of the paper's convention.
    pub up: bool,
    /// Each line is also ramped back down, from the hunting state found at its top (only with
    /// `up`).
    pub both: bool,
    /// Extra initial states tried cold at every cell (`[[starts]]`).
    pub starts: Vec<[f64; DIM]>,
    /// Extra simulated time, in chunks of `sim.transient` (or 10 s), for a cell whose period
    /// detector has not converged [s].
    pub extend_cap: f64,
    /// Simulated time allowed for leaving an unstable centred equilibrium [s].
    pub centre_cap: f64,
    /// Transient at the first cell of a line (and after a diverged cell) [s].
    pub first_transient: f64,
    pub sim: SimSettings,
    pub cls: ClassifySettings,
    pub init: [f64; DIM],
    /// Mapped wheelsets, 0-based.
    pub wheelsets: Vec<usize>,
    /// Boundary tolerance along the ramped axis, in its units (0: no refinement).
    pub refine_tol: f64,
    /// Parameters outside their physical ranges allowed (`allow_unphysical = true`; not in the
    /// fingerprint when false, so older checkpoints stay valid).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub allow_unphysical: bool,
    /// What each cell computes (`objective`; not in the fingerprint for the default
    /// `classes`, so older checkpoints stay valid).
    #[serde(skip_serializing_if = "Objective::is_classes")]
    pub objective: Objective,
}

impl ScanSpec {
    /// The ramped axis and the line axis.
    pub fn axes(&self) -> (&Axis, &Axis) {
        match self.ramp {
            Which::X => (&self.x, &self.y),
            Which::Y => (&self.y, &self.x),
        }
    }

    /// A 64-bit fingerprint of everything that determines the results (not the name or the
    /// description): a checkpoint is resumed only under the same fingerprint.
    pub fn fingerprint(&self) -> u64 {
        let mut s = self.clone();
        s.name.clear();
        s.description.clear();
        let text = serde_json::to_string(&s).unwrap_or_default();
        crate::checksum::fnv1a64(text.as_bytes())
    }
}

/// Pulls keys out of one table; whatever is left at the end is an unknown key.
struct Table {
    prefix: String,
    t: toml::Table,
}

impl Table {
    fn new(prefix: &str, t: toml::Table) -> Self {
        Table {
            prefix: prefix.to_string(),
            t,
        }
    }
    fn key(&self, k: &str) -> String {
        if self.prefix.is_empty() {
            k.to_string()
        } else {
            format!("{}.{k}", self.prefix)
        }
    }
    fn take(&mut self, k: &str) -> Option<toml::Value> {
        self.t.remove(k)
    }
    fn number(&mut self, k: &str, default: Option<f64>) -> Result<f64, SpecError> {
        match self.take(k) {
            None => default.ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::Float(f)) => Ok(f),
            Some(toml::Value::Integer(i)) => Ok(i as f64),
            Some(toml::Value::Datetime(d)) => Err(key_err(
                &self.key(k),
                format!("{d} is a date, not a number"),
            )),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a number", toml_value(&v)),
            )),
        }
    }
    fn positive(&mut self, k: &str, default: f64) -> Result<f64, SpecError> {
        let v = self.number(k, Some(default))?;
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(key_err(
                &self.key(k),
                format!("{} must be a positive number", short(v)),
            ))
        }
    }
    fn nonneg(&mut self, k: &str, default: f64) -> Result<f64, SpecError> {
        let v = self.number(k, Some(default))?;
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(key_err(
                &self.key(k),
                format!("{} must be a number >= 0", short(v)),
            ))
        }
    }
    fn count(&mut self, k: &str, default: Option<usize>) -> Result<usize, SpecError> {
        match self.take(k) {
            None => default.ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::Integer(i)) if i >= 0 => Ok(i as usize),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a whole number >= 0", toml_value(&v)),
            )),
        }
    }
    fn string(&mut self, k: &str, default: Option<&str>) -> Result<String, SpecError> {
        match self.take(k) {
            None => default
                .map(str::to_string)
                .ok_or_else(|| key_err(&self.key(k), "missing")),
            Some(toml::Value::String(s)) => Ok(s),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not a string", toml_value(&v)),
            )),
        }
    }
    fn boolean(&mut self, k: &str, default: bool) -> Result<bool, SpecError> {
        match self.take(k) {
            None => Ok(default),
            Some(toml::Value::Boolean(b)) => Ok(b),
            Some(v) => Err(key_err(
                &self.key(k),
                format!("{} is not true or false", toml_value(&v)),
            )),
        }
    }
    fn table(&mut self, k: &str, required: bool) -> Result<Table, SpecError> {
        let key = self.key(k);
        match self.take(k) {
            None if required => Err(key_err(&key, "missing table")),
            None => Ok(Table::new(&key, toml::Table::new())),
            Some(toml::Value::Table(t)) => Ok(Table::new(&key, t)),
            Some(v) => Err(key_err(&key, format!("{} is not a table", toml_value(&v)))),
        }
    }
    /// Refuses whatever keys were not taken.
    fn done(self) -> Result<(), SpecError> {
        match self.t.keys().next() {
            Some(k) => Err(key_err(&cut(&self.key(k)), "unknown key")),
            None => Ok(()),
        }
    }
}

fn axis(t: &mut Table, which: &str) -> Result<Axis, SpecError> {
    let mut a = t.table(which, true)?;
    let name = a.string("param", None)?;
    let param = Param::from_name(&name).map_err(|e| key_err(&a.key("param"), e.to_string()))?;
    if let Some(v) = a.take("values") {
        let key = a.key("values");
        let toml::Value::Array(items) = v else {
            return Err(key_err(&key, "is not a list of numbers"));
        };
        let mut list = Vec::with_capacity(items.len());
        for it in &items {
            let x = match it {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                other => return Err(key_err(&key, format!("{other} is not a number"))),
            };
            param.check(x).map_err(|e| key_err(&key, e.to_string()))?;
            list.push(x);
        }
        if !(2..=100_000).contains(&list.len()) {
            return Err(key_err(
                &key,
                format!("{} values: must be between 2 and 100000", list.len()),
            ));
        }
        if let Some(w) = list.windows(2).find(|w| w[1] <= w[0]) {
            return Err(key_err(
                &key,
                format!("{} after {} (values must increase)", w[1], w[0]),
            ));
        }
        for k in ["from", "to", "points"] {
            if a.take(k).is_some() {
                return Err(key_err(&a.key(k), "give either values or from/to/points"));
            }
        }
        a.done()?;
        return Ok(Axis {
            param,
            from: list[0],
            to: list[list.len() - 1],
            points: list.len(),
            list,
        });
    }
    let from = a.number("from", None)?;
    let to = a.number("to", None)?;
    let points = a.count("points", None)?;
    for (k, v) in [("from", from), ("to", to)] {
        param
            .check(v)
            .map_err(|e| key_err(&a.key(k), e.to_string()))?;
    }
    if from >= to {
        return Err(key_err(
            &a.key("to"),
            format!(
                "{} must be above from = {} (empty or reversed range)",
                short(to),
                short(from)
            ),
        ));
    }
    if !(2..=100_000).contains(&points) {
        return Err(key_err(
            &a.key("points"),
            format!("{points} must be between 2 and 100000"),
        ));
    }
    // A range at the float spacing of its values computes nothing new: neighbouring values
    // would round onto each other.
    let scale = from.abs().max(to.abs());
    if to - from <= MIN_RELATIVE_RANGE * scale
        || (to - from) / (points - 1) as f64 <= MIN_RELATIVE_SPACING * scale
    {
        return Err(key_err(
            &a.key("to"),
            format!(
                "{} is too close to from = {} for {points} points (the range must exceed {} of the values, and the spacing {})",
                short(to),
                short(from),
                short(MIN_RELATIVE_RANGE),
                short(MIN_RELATIVE_SPACING)
            ),
        ));
    }
    a.done()?;
    Ok(Axis::uniform(param, from, to, points))
}

/// A state given by Eq.(13) names (`y_w1 = 0.005`, ...), the others zero.
fn state_table(v: toml::Value, key: &str) -> Result<[f64; DIM], SpecError> {
    let toml::Value::Table(tab) = v else {
        return Err(key_err(key, "is not a table"));
    };
    let mut x = [0.0; DIM];
    for (k, v) in tab {
        let key = format!("{key}.{}", cut(&k));
        let i = state::index_of(&k).ok_or_else(|| {
            key_err(
                &key,
                format!(
                    "unknown state component (one of {})",
                    state::NAMES.join(", ")
                ),
            )
        })?;
        x[i] = match v {
            toml::Value::Float(f) if f.is_finite() && f.abs() <= 1.0 => f,
            toml::Value::Integer(n) if n.abs() <= 1 => n as f64,
            other => {
                return Err(key_err(
                    &key,
                    format!(
                        "{} is not a finite number of magnitude at most 1",
                        toml_value(&other)
                    ),
                ))
            }
        };
    }
    Ok(x)
}

/// The narrowest axis range, relative to its largest value.
pub const MIN_RELATIVE_RANGE: f64 = 1e-9;
/// The finest spacing of axis values and the finest refinement tolerance, relative to the
/// axis' largest value (about 4500 float spacings).
pub const MIN_RELATIVE_SPACING: f64 = 1e-12;

/// Parses and checks a scan file's text.
pub fn parse(text: &str) -> Result<ScanSpec, SpecError> {
    let table =
        huntmap_model::params::parse_toml(text).map_err(|e| SpecError::Syntax(e.to_string()))?;
    let mut t = Table::new("", table);
    let name = t.string("name", None)?;
    if name.is_empty()
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(key_err(
            "name",
            format!(
                "{:?} must be non-empty letters, digits, - and _",
                cut(&name)
            ),
        ));
    }
    let allow_unphysical = t.boolean("allow_unphysical", false)?;
    let objective_name = t.string("objective", Some("classes"))?;
    let description = t.string("description", Some(""))?;
    let preset_name = t.string("preset", Some("new"))?;
    let preset = Preset::from_name(&preset_name).map_err(|e| key_err("preset", e.to_string()))?;
    let mut params = Params::preset(preset);
    if let Some(v) = t.take("params") {
        let toml::Value::Table(p) = v else {
            return Err(key_err("params", "is not a table"));
        };
        if p.contains_key("preset") {
            return Err(key_err("params.preset", "give the preset at the top level"));
        }
        params
            .apply_table(&p)
            .map_err(|e| SpecError::Syntax(format!("params: {e}")))?;
        if !allow_unphysical {
            params
                .check_physical()
                .map_err(|e| SpecError::Syntax(format!("params: {e}")))?;
        }
    }
    let wheelsets = match t.take("wheelsets") {
        None => vec![0],
        Some(toml::Value::Array(a)) => {
            let mut w = Vec::new();
            for v in &a {
                match v.as_integer() {
                    Some(i @ 1..=3) if !w.contains(&((i - 1) as usize)) => w.push((i - 1) as usize),
                    _ => {
                        return Err(key_err(
                            "wheelsets",
                            format!("{} must be 1, 2 or 3, each once", toml_value(v)),
                        ))
                    }
                }
            }
            if w.is_empty() {
                return Err(key_err("wheelsets", "must name at least one wheelset"));
            }
            w.sort_unstable();
            w
        }
        Some(v) => {
            return Err(key_err(
                "wheelsets",
                format!("{} is not a list", toml_value(&v)),
            ))
        }
    };
    let x = axis(&mut t, "x")?;
    let y = axis(&mut t, "y")?;
    if x.param == y.param {
        return Err(key_err(
            "y.param",
            format!("{} is the x axis too", y.param.name()),
        ));
    }
    if !allow_unphysical {
        for (name, a) in [("x", &x), ("y", &y)] {
            for (k, v) in [("from", a.from), ("to", a.to)] {
                a.param
                    .check_physical(v)
                    .map_err(|e| key_err(&format!("{name}.{k}"), e.to_string()))?;
            }
        }
    }
    let mut sw = t.table("sweep", false)?;
    let ramp = match sw.string("axis", Some("x"))?.as_str() {
        "x" => Which::X,
        "y" => Which::Y,
        other => {
            return Err(key_err(
                "sweep.axis",
                format!("{:?} must be \"x\" or \"y\"", cut(other)),
            ))
        }
    };
    let (up, both) = match sw.string("direction", Some("both"))?.as_str() {
        "up" => (true, false),
        "down" => (false, false),
        "both" => (true, true),
        other => {
            return Err(key_err(
                "sweep.direction",
                format!("{:?} must be \"up\", \"down\" or \"both\"", cut(other)),
            ))
        }
    };
    sw.done()?;

    let mut s = t.table("simulation", false)?;
    let d = SimSettings::default();
    let first_transient = s.nonneg("first_transient", 40.0)?;
    if first_transient > MAX_SIMULATED {
        return Err(key_err(
            "simulation.first_transient",
            format!(
                "{} must be at most 1e5 s of simulated time",
                short(first_transient)
            ),
        ));
    }
    let early = s.nonneg("early_stop", 1e-6)?;
    let cls_d = ClassifySettings::default();
    let sim = SimSettings {
        transient: s.nonneg("transient", 10.0)?,
        record: s.positive("record", 10.0)?,
        rtol: s.positive("rtol", d.rtol)?,
        atol: s.positive("atol", d.atol)?,
        lyapunov: s.boolean("lyapunov", false)?,
        lyapunov_renorm: s.positive("lyapunov_renorm", d.lyapunov_renorm)?,
        derail: s.positive("derail", d.derail)?,
        sample_dt: 0.0,
        early_stop: None,
    };
    let extend_cap = s.nonneg("extend_cap", 30.0)?;
    let centre_cap = s.nonneg("centre_cap", 300.0)?;
    for (k, v) in [("extend_cap", extend_cap), ("centre_cap", centre_cap)] {
        if v > 1e4 {
            return Err(key_err(
                &format!("simulation.{k}"),
                format!("{v} s must be at most 1e4 s"),
            ));
        }
    }
    s.done()?;
    let mut c = t.table("classify", false)?;
    let cls = ClassifySettings {
        n_max: c.count("n_max", Some(cls_d.n_max))?,
        period_tol: c.positive("period_tol", cls_d.period_tol)?,
        stationary_amplitude: c.positive("stationary_amplitude", cls_d.stationary_amplitude)?,
        chaos_threshold: c.nonneg("chaos_threshold", cls_d.chaos_threshold)?,
    };
    c.done()?;
    let sim = SimSettings {
        early_stop: (early > 0.0).then_some(EarlyStop {
            tol: early,
            n_max: cls.n_max,
        }),
        ..sim
    };
    let named = |e: crate::ScanError, table: &str| match e {
        crate::ScanError::InvalidSetting {
            field,
            value,
            reason,
        } => key_err(
            &format!("{table}.{field}"),
            format!("{} {reason}", short(value)),
        ),
        other => SpecError::Syntax(other.to_string()),
    };
    // The classification first: early_stop.n_max is a copy of classify.n_max.
    cls.validate().map_err(|e| named(e, "classify"))?;
    sim.validate().map_err(|e| named(e, "simulation"))?;
    if early >= cls.period_tol {
        return Err(key_err(
            "simulation.early_stop",
            format!(
                "{} must be below classify.period_tol = {} (or 0 for off)",
                short(early),
                short(cls.period_tol)
            ),
        ));
    }

    let mut r = t.table("refine", false)?;
    let refine_tol = r.nonneg("tolerance", 0.0)?;
    r.done()?;
    let ramp_axis = if ramp == Which::X { &x } else { &y };
    if refine_tol > 0.0 && refine_tol >= ramp_axis.spacing() {
        return Err(key_err(
            "refine.tolerance",
            format!(
                "{} must be below the ramped axis' spacing {} (or 0 for off)",
                short(refine_tol),
                short(ramp_axis.spacing())
            ),
        ));
    }
    let finest = MIN_RELATIVE_SPACING * ramp_axis.from.abs().max(ramp_axis.to.abs());
    if refine_tol > 0.0 && refine_tol < finest {
        return Err(key_err(
            "refine.tolerance",
            format!(
                "{} is below what the ramped axis can resolve (at least {}, or 0 for off)",
                short(refine_tol),
                short(finest)
            ),
        ));
    }

    let mut init = state::hunting_start();
    if let Some(v) = t.take("init") {
        init = state_table(v, "init")?;
    }
    let starts = match t.take("starts") {
        None => vec![],
        Some(toml::Value::Array(a)) => {
            if a.len() > 16 {
                return Err(key_err("starts", format!("{} starts: at most 16", a.len())));
            }
            a.into_iter()
                .enumerate()
                .map(|(k, v)| state_table(v, &format!("starts[{k}]")))
                .collect::<Result<_, _>>()?
        }
        Some(v) => {
            return Err(key_err(
                "starts",
                format!("{v} is not a list of tables ([[starts]])"),
            ))
        }
    };
    let objective = match objective_name.as_str() {
        "classes" => {
            for k in ["disturbance", "instability"] {
                if t.take(k).is_some() {
                    return Err(key_err(k, format!("is for objective = {k:?}")));
                }
            }
            Objective::Classes
        }
        "disturbance" | "instability" => {
            if refine_tol > 0.0 {
                return Err(key_err(
                    "refine.tolerance",
                    format!("refines class boundaries: not for objective = {objective_name:?} (give 0 or leave it out)"),
                ));
            }
            if !starts.is_empty() {
                return Err(key_err(
                    "starts",
                    format!(
                        "are starts of the class objective: not for objective = {objective_name:?}"
                    ),
                ));
            }
            if objective_name == "disturbance" {
                if t.take("instability").is_some() {
                    return Err(key_err("instability", "is for objective = \"instability\""));
                }
                Objective::Disturbance(disturbance_table(&mut t)?)
            } else {
                if t.take("disturbance").is_some() {
                    return Err(key_err("disturbance", "is for objective = \"disturbance\""));
                }
                Objective::Instability(instability_table(&mut t)?)
            }
        }
        other => {
            return Err(key_err(
                "objective",
                format!(
                    "{:?} must be \"classes\", \"disturbance\" or \"instability\"",
                    cut(other)
                ),
            ))
        }
    };
    // A scalar objective has no ramps: each cell is computed on its own.
    let (up, both) = if objective.is_classes() {
        (up, both)
    } else {
        (true, false)
    };
    t.done()?;
    Ok(ScanSpec {
        name,
        description,
        preset,
        params,
        x,
        y,
        ramp,
        up,
        both,
        starts,
        extend_cap,
        centre_cap,
        first_transient,
        sim,
        cls,
        init,
        wheelsets,
        refine_tol,
        allow_unphysical,
        objective,
    })
}

/// The `[instability]` table of objective = "instability".
fn instability_table(t: &mut Table) -> Result<InstabilityObjective, SpecError> {
    let mut d = t.table("instability", false)?;
    let v_min = d.positive("v_min", 10.0)?;
    let v_max = d.positive("v_max", 400.0)?;
    d.done()?;
    for (k, v) in [("v_min", v_min), ("v_max", v_max)] {
        Param::v
            .check_physical(v)
            .map_err(|e| key_err(&format!("instability.{k}"), e.to_string()))?;
    }
    if v_max <= v_min {
        return Err(key_err(
            "instability.v_max",
            format!("{} must exceed v_min = {}", short(v_max), short(v_min)),
        ));
    }
    Ok(InstabilityObjective { v_min, v_max })
}

/// The `[disturbance]` table of objective = "disturbance".
fn disturbance_table(t: &mut Table) -> Result<DisturbanceObjective, SpecError> {
    let mut d = t.table("disturbance", false)?;
    let family = d.string("family", Some("leading"))?;
    if !FAMILIES.contains(&family.as_str()) {
        return Err(key_err(
            "disturbance.family",
            format!("{:?} must be one of {}", cut(&family), FAMILIES.join(", ")),
        ));
    }
    let direction = match d.take("direction") {
        None => None,
        Some(toml::Value::String(s)) => Some(s),
        Some(v) => {
            return Err(key_err(
                "disturbance.direction",
                format!(
                    "{} is not a string like \"y_w1=1,psi_w1=0.002\"",
                    toml_value(&v)
                ),
            ))
        }
    };
    if (family == "direction") != direction.is_some() {
        return Err(key_err(
            "disturbance.direction",
            "is given exactly when family = \"direction\"",
        ));
    }
    let rel_tol = d.positive("rel_tol", 0.01)?;
    let ratio = d.positive("ratio", 1.05)?;
    let max_simulations = d.count("max_simulations", Some(40))?;
    let max_amplitude = match d.take("max_amplitude") {
        None => None,
        Some(v) => match v.as_float().or(v.as_integer().map(|i| i as f64)) {
            Some(a) if a.is_finite() && a > 0.0 => Some(a),
            _ => {
                return Err(key_err(
                    "disturbance.max_amplitude",
                    format!("{} must be a positive number", toml_value(&v)),
                ))
            }
        },
    };
    let cap = d.positive("cap", 300.0)?;
    d.done()?;
    let checks: [(&str, f64, f64, f64); 4] = [
        ("rel_tol", rel_tol, 1e-6, 1.0),
        ("ratio", ratio, 1.011, 10.0),
        ("max_simulations", max_simulations as f64, 2.0, 100.0),
        ("cap", cap, 10.0, 1e4),
    ];
    for (k, v, lo, hi) in checks {
        if !(v >= lo && v <= hi) {
            return Err(key_err(
                &format!("disturbance.{k}"),
                format!("{} must lie in [{}, {}]", short(v), short(lo), short(hi)),
            ));
        }
    }
    Ok(DisturbanceObjective {
        family,
        direction,
        rel_tol,
        ratio,
        max_simulations,
        max_amplitude,
        cap,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const OK: &str = r#"
name = "t"
[x]
param = "v"
from = 90
to = 130
points = 5
[y]
param = "K_py"
from = 4e6
to = 8e6
points = 3
[refine]
tolerance = 0.5
"#;

    fn err(extra: &str) -> String {
        parse(&format!("{OK}{extra}")).unwrap_err().to_string()
    }
    /// Top-level keys go before the first table.
    fn top(extra: &str) -> String {
        parse(&format!("{extra}{OK}")).unwrap_err().to_string()
    }

    #[test]
    fn parses_and_defaults() {
        let s = parse(OK).unwrap();
        assert_eq!(s.x.values(), vec![90.0, 100.0, 110.0, 120.0, 130.0]);
        assert_eq!(s.y.values(), vec![4e6, 6e6, 8e6]);
        assert_eq!(s.ramp, Which::X);
        assert!(s.up);
        assert_eq!(s.wheelsets, vec![0]);
        assert!(s.sim.early_stop.is_some());
        assert_eq!(s.refine_tol, 0.5);
    }

    #[test]
    fn refuses_by_key() {
        assert!(err("[sweep]\nfoo = 1\n").contains("sweep.foo: unknown key"));
        assert!(
            top("bar = 1\n").starts_with("bar: unknown key"),
            "{}",
            top("bar = 1\n")
        );
        assert!(err("[simulation]\nrtol = -1\n").contains("simulation.rtol"));
        assert!(err("[simulation]\nrecord = 0\n").contains("simulation.record"));
        assert!(err("[sweep]\ndirection = \"sideways\"\n").contains("sweep.direction"));
        let rev = OK.replace("from = 90", "from = 140");
        assert!(parse(&rev).unwrap_err().to_string().contains("x.to"));
        let neg = OK.replace("from = 4e6", "from = -4e6");
        assert!(parse(&neg).unwrap_err().to_string().contains("y.from"));
        let one = OK.replace("points = 5", "points = 1");
        assert!(parse(&one).unwrap_err().to_string().contains("x.points"));
        let unknown = OK.replace("param = \"v\"", "param = \"speed\"");
        assert!(parse(&unknown).unwrap_err().to_string().contains("x.param"));
        let params = format!("{OK}[params]\nmu = 0\n");
        assert!(parse(&params).unwrap_err().to_string().contains("mu"));
        assert!(err("[init]\nzz = 1\n").contains("init.zz"));
        assert!(top("wheelsets = [4]\n").contains("wheelsets"));
        let coarse = OK.replace("tolerance = 0.5", "tolerance = 20");
        assert!(parse(&coarse)
            .unwrap_err()
            .to_string()
            .contains("refine.tolerance"));
        // one line each
        assert!(!err("[sweep]\nfoo = 1\n").contains('\n'));
    }

    #[test]
    fn refuses_what_cannot_be_computed() {
        // Refinement below the float spacing of the ramped axis (it would bisect forever).
        for tol in ["1e-15", "1e-300", "5e-324"] {
            let e = parse(&OK.replace("tolerance = 0.5", &format!("tolerance = {tol}")))
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("refine.tolerance: ") && e.contains(tol),
                "{e}"
            );
        }
        // Ranges at the float spacing of their values, by range and by spacing.
        for (to, points) in [("90.00000000000001", "5"), ("90.0000000001", "100000")] {
            let text = OK
                .replace("to = 130", &format!("to = {to}"))
                .replace("points = 5", &format!("points = {points}"));
            let e = parse(&text).unwrap_err().to_string();
            assert!(e.starts_with("x.to: ") && e.contains("too close"), "{e}");
        }
        // Durations beyond 1e5 s of simulated time.
        for key in ["first_transient", "transient", "record"] {
            let e = err(&format!("[simulation]\n{key} = 1e308\n"));
            assert!(e.starts_with(&format!("simulation.{key}: 1e308")), "{e}");
        }
        // A parameter or an axis outside its physical range, unless allowed.
        let e = err("[params]\nm_w = 5e-324\n");
        assert!(
            e.contains("m_w = 5e-324") && e.contains("physical range"),
            "{e}"
        );
        let big = OK.replace("to = 8e6", "to = 1e300");
        let e = parse(&big).unwrap_err().to_string();
        assert!(e.starts_with("y.to: ") && e.contains("1e300"), "{e}");
        let allowed = format!("allow_unphysical = true\n{big}[params]\nm_w = 1e7\n");
        let spec = parse(&allowed).unwrap();
        assert!(spec.allow_unphysical && spec.params.m_w == 1e7);
        // The flag stays out of the fingerprint when off.
        assert!(!serde_json::to_string(&parse(OK).unwrap())
            .unwrap()
            .contains("allow_unphysical"));
        // The key that is wrong, a date called a date, values cut short.
        let e = err("[classify]\nn_max = 0\n");
        assert!(e.starts_with("classify.n_max: 0 "), "{e}");
        let e = err("[params]\nK_py = 1979-05-27\n");
        assert!(
            e.contains("is a date") && !e.contains("toml_private"),
            "{e}"
        );
        let long = format!("name = \"{}\"\n", "x y".repeat(100_000));
        let e = parse(&format!("{long}{}", OK.replace("name = \"t\"", "")))
            .unwrap_err()
            .to_string();
        assert!(e.len() < 200, "{}", e.len());
        let e = err("[simulation]\nrecord = 1e300\n");
        assert!(e.contains("1e300") && e.len() < 200, "{e}");
    }
}
