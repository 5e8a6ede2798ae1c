//! The top-level keys of a scan file: its name, the preset with the `[params]` overrides, and
//! the mapped wheelsets.

use super::error::{key_err, SpecError};
use super::table::Table;
use huntmap_model::error::{cut, toml_value};
use huntmap_model::{Params, Preset};

/// `name`: letters, digits, - and _ (it names the results directory).
pub(super) fn name(t: &mut Table) -> Result<String, SpecError> {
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
    Ok(name)
}

/// `preset` and the `[params]` overrides, inside their physical ranges unless
/// `allow_unphysical`.
pub(super) fn params(t: &mut Table, allow_unphysical: bool) -> Result<(Preset, Params), SpecError> {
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
    Ok((preset, params))
}

/// `wheelsets`: the mapped wheelsets (1, 2, 3, each once), 0-based and sorted; default the
/// leading one.
pub(super) fn wheelsets(t: &mut Table) -> Result<Vec<usize>, SpecError> {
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
    Ok(wheelsets)
}
