//! The initial states: `[init]`, the start of every line's first cell, and `[[starts]]`, the
//! extra starts tried cold at every cell, each by Eq.(13) names.

use super::error::{key_err, SpecError};
use super::table::Table;
use huntmap_model::error::{cut, toml_value};
use huntmap_model::state::{self, DIM};

/// `[init]` (default: the hunting start, y_w1 = 5 mm).
pub(super) fn init(t: &mut Table) -> Result<[f64; DIM], SpecError> {
    let mut init = state::hunting_start();
    if let Some(v) = t.take("init") {
        init = state_table(v, "init")?;
    }
    Ok(init)
}

/// `[[starts]]`: at most 16.
pub(super) fn starts(t: &mut Table) -> Result<Vec<[f64; DIM]>, SpecError> {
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
    Ok(starts)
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
