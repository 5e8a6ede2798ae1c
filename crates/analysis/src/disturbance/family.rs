//! The family of a disturbance: the direction d in state space (x0 = A·d) named by the user, its
//! unit and description, and why a name or a direction vector is refused ([`FamilyError`], its
//! words for the keys `family` and `direction` given by the caller).

use crate::error::AnalysisError;
use huntmap_model::state::*;
use huntmap_model::Params;
use serde::Serialize;

/// The disturbance directions a user can name.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Family {
    /// Lateral displacement of the leading wheelset, y_w1 = A [m].
    Leading,
    /// The same lateral displacement of the three wheelsets, y_wi = A [m].
    Wheelsets,
    /// The whole bogie shifted laterally, y_w1 = y_w2 = y_w3 = y_t = A [m].
    Bogie,
    /// A lateral velocity kick of the leading wheelset, ydot_w1 = A [m/s].
    Velocity,
    /// The least damped mode of the centred equilibrium at the speed (the linear hunting
    /// mode; its real part at the phase of its largest component), scaled to max |y_wi| = A [m].
    Mode,
    /// Any state vector d (scaled so that its largest component is 1; A multiplies it).
    Direction(Vec<f64>),
}

/// Why a family or its direction vector is refused. The text names the two inputs by their
/// keys, `family` and `direction`, which the caller words (`--family`, or a scan file's key).
#[derive(Clone, Debug, PartialEq)]
pub enum FamilyError {
    /// Not one of the names.
    Unknown(String),
    /// `direction` without its vector.
    NoDirection,
    /// A vector given with another family (its name).
    DirectionNotUsed(String),
    /// A part of the vector that is not NAME=VALUE.
    NotNameValue(String),
    /// A name that is no state component.
    NotAComponent(String),
    /// NAME=VALUE whose value is not a number.
    NotANumber { name: String, value: String },
    /// NAME=VALUE whose value is not finite.
    NotFinite { name: String, value: String },
    /// The whole vector is zero (the text given).
    Zero(String),
}

impl FamilyError {
    /// The one-line text, the keys `family` and `direction` worded by `key`.
    pub fn text(&self, key: impl Fn(&'static str) -> String) -> String {
        let (family, direction) = (key("family"), key("direction"));
        match self {
            FamilyError::Unknown(other) => format!(
                "{family} {other:?}: expected leading, wheelsets, bogie, velocity, mode or direction"
            ),
            FamilyError::NoDirection => format!(
                "{family} direction needs {direction}, e.g. {direction} y_w1=1,psi_w1=0.002"
            ),
            FamilyError::DirectionNotUsed(name) => {
                format!("{direction} is for {family} direction, not {family} {name}")
            }
            FamilyError::NotNameValue(part) => {
                format!("{direction} {part:?}: expected NAME=VALUE")
            }
            FamilyError::NotAComponent(name) => {
                format!("{direction} {name:?}: not a state component of Eq.(13)")
            }
            FamilyError::NotANumber { name, value } => {
                format!("{direction} {name}={value:?}: not a number")
            }
            FamilyError::NotFinite { name, value } => {
                format!("{direction} {name}={value}: must be finite")
            }
            FamilyError::Zero(text) => format!("{direction} {text:?}: the vector is zero"),
        }
    }
}

impl std::fmt::Display for FamilyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.text(|k| k.to_string()))
    }
}

impl std::error::Error for FamilyError {}

impl Family {
    /// Parses a family name (`leading`, `wheelsets`, `velocity`, or `direction` with the vector
    /// in `direction`, e.g. "y_w1=1,psi_w1=0.002").
    pub fn parse(name: &str, direction: Option<&str>) -> Result<Family, FamilyError> {
        let f = match name {
            "leading" => Family::Leading,
            "wheelsets" => Family::Wheelsets,
            "bogie" => Family::Bogie,
            "velocity" => Family::Velocity,
            "mode" => Family::Mode,
            "direction" => {
                Family::Direction(parse_vector(direction.ok_or(FamilyError::NoDirection)?)?)
            }
            other => return Err(FamilyError::Unknown(other.to_string())),
        };
        if direction.is_some() && !matches!(f, Family::Direction(_)) {
            return Err(FamilyError::DirectionNotUsed(name.to_string()));
        }
        Ok(f)
    }

    /// The short name (JSON, file names).
    pub fn name(&self) -> &'static str {
        match self {
            Family::Leading => "leading",
            Family::Wheelsets => "wheelsets",
            Family::Bogie => "bogie",
            Family::Velocity => "velocity",
            Family::Mode => "mode",
            Family::Direction(_) => "direction",
        }
    }

    /// The unit of the amplitude A.
    pub fn unit(&self) -> &'static str {
        match self {
            Family::Velocity => "m/s",
            Family::Direction(d) if d.iter().take(DOF).any(|v| *v != 0.0) => "",
            _ => "m",
        }
    }

    /// Whether A is a displacement (A_max defaults to 3 eta, the order of the flange height).
    pub fn displacement(&self) -> bool {
        match self {
            Family::Leading | Family::Wheelsets | Family::Bogie | Family::Mode => true,
            Family::Velocity => false,
            Family::Direction(d) => d.iter().take(DOF).all(|v| *v == 0.0),
        }
    }

    /// The direction d at the design `params` (the mode depends on it): x0 = A·d.
    pub fn vector(&self, params: &Params) -> Result<[f64; DIM], AnalysisError> {
        let mut d = [0.0; DIM];
        match self {
            Family::Leading => d[y_w(0)] = 1.0,
            Family::Wheelsets => (0..3).for_each(|i| d[y_w(i)] = 1.0),
            Family::Bogie => {
                (0..3).for_each(|i| d[y_w(i)] = 1.0);
                d[Y_T] = 1.0;
            }
            Family::Velocity => d[vy_w(0)] = 1.0,
            Family::Mode => d = huntmap_model::linear::least_stable_mode(params)?.direction,
            Family::Direction(v) => d.copy_from_slice(v),
        }
        Ok(d)
    }

    /// A one-line description.
    pub fn describe(&self) -> String {
        match self {
            Family::Leading => "lateral displacement of the leading wheelset y_w1".into(),
            Family::Wheelsets => "lateral displacement of all wheelsets y_w1 = y_w2 = y_w3".into(),
            Family::Bogie => "lateral shift of the whole bogie y_w1 = y_w2 = y_w3 = y_t".into(),
            Family::Velocity => "lateral velocity kick of the leading wheelset ydot_w1".into(),
            Family::Mode => "the least damped linear mode of the centred state, max |y_wi|".into(),
            Family::Direction(d) => {
                let parts: Vec<String> = d
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| **v != 0.0)
                    .map(|(k, v)| format!("{}={v}", NAMES[k]))
                    .collect();
                format!("the state direction {}", parts.join(","))
            }
        }
    }
}

/// "y_w1=1,psi_w1=0.002" as a state vector scaled to a largest |component| of 1.
fn parse_vector(text: &str) -> Result<Vec<f64>, FamilyError> {
    let mut d = vec![0.0; DIM];
    for part in text.split(',').filter(|p| !p.trim().is_empty()) {
        let (name, value) = part
            .split_once('=')
            .ok_or_else(|| FamilyError::NotNameValue(part.to_string()))?;
        let k =
            index_of(name.trim()).ok_or_else(|| FamilyError::NotAComponent(name.to_string()))?;
        let v: f64 = value.trim().parse().map_err(|_| FamilyError::NotANumber {
            name: name.to_string(),
            value: value.to_string(),
        })?;
        if !v.is_finite() {
            return Err(FamilyError::NotFinite {
                name: name.to_string(),
                value: value.to_string(),
            });
        }
        d[k] = v;
    }
    let top = d.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if top == 0.0 {
        return Err(FamilyError::Zero(text.to_string()));
    }
    Ok(d.iter().map(|v| v / top).collect())
}
