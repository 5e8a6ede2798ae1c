//! Diagram spec files (TOML, `scans/diagrams/*.toml`): the ramp of one of the paper's
//! bifurcation diagrams, parsed beside the scan files. The ramp itself is `diagram.rs`.
//!
//! ```toml
//! name = "fig13b"          # the output folder results/<name>
//! preset = "new"           # optional
//! axis = "v"
//! from = 30.0
//! to = 170.0
//! step = 0.5
//! directions = "both"      # up, down or both (default both)
//! # optional: first_transient, transient, record, rtol, keep, description, [params]
//! ```

use serde::Deserialize;

/// Which ways a diagram ramps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Directions {
    Up,
    Down,
    Both,
}

/// A parsed diagram spec. Settings it leaves out are `None` (the command's defaults apply).
#[derive(Debug, Clone)]
pub struct DiagramSpec {
    pub name: String,
    pub description: Option<String>,
    pub preset: Option<String>,
    /// `[params]`: parameter overrides, applied over the preset.
    pub params: Option<toml::Table>,
    pub axis: String,
    pub from: f64,
    pub to: f64,
    pub step: f64,
    pub directions: Directions,
    pub first_transient: Option<f64>,
    pub transient: Option<f64>,
    pub record: Option<f64>,
    pub rtol: Option<f64>,
    pub keep: Option<usize>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Raw {
    name: String,
    description: Option<String>,
    preset: Option<String>,
    params: Option<toml::Table>,
    axis: String,
    from: f64,
    to: f64,
    step: f64,
    directions: Option<String>,
    first_transient: Option<f64>,
    transient: Option<f64>,
    record: Option<f64>,
    rtol: Option<f64>,
    keep: Option<usize>,
}

/// Parses a diagram spec; the error is one line naming the key (the ramp's values are checked
/// by the command, against the axis' physical range).
pub fn parse_diagram_spec(text: &str) -> Result<DiagramSpec, String> {
    let raw: Raw = toml::from_str(text).map_err(|e| {
        e.message()
            .lines()
            .next()
            .unwrap_or("invalid TOML")
            .to_string()
    })?;
    if raw.name.is_empty()
        || !raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(format!(
            "name = {:?}: letters, digits, - and _ only",
            raw.name
        ));
    }
    let directions = match raw.directions.as_deref().unwrap_or("both") {
        "up" => Directions::Up,
        "down" => Directions::Down,
        "both" => Directions::Both,
        d => return Err(format!("directions = {d:?}: expected up, down or both")),
    };
    Ok(DiagramSpec {
        name: raw.name,
        description: raw.description,
        preset: raw.preset,
        params: raw.params,
        axis: raw.axis,
        from: raw.from,
        to: raw.to,
        step: raw.step,
        directions,
        first_transient: raw.first_transient,
        transient: raw.transient,
        record: raw.record,
        rtol: raw.rtol,
        keep: raw.keep,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = "name = \"fig13b\"\naxis = \"v\"\nfrom = 30.0\nto = 170.0\nstep = 0.5\n";

    #[test]
    fn a_minimal_spec_ramps_both_ways_with_the_command_defaults() {
        let s = parse_diagram_spec(SPEC).unwrap();
        assert_eq!((s.name.as_str(), s.axis.as_str()), ("fig13b", "v"));
        assert_eq!((s.from, s.to, s.step), (30.0, 170.0, 0.5));
        assert_eq!(s.directions, Directions::Both);
        assert!(s.transient.is_none() && s.keep.is_none() && s.params.is_none());
    }

    #[test]
    fn bad_specs_are_refused_naming_the_key() {
        let e = parse_diagram_spec(&format!("{SPEC}directions = \"sideways\"\n")).unwrap_err();
        assert!(e.contains("directions = \"sideways\""), "{e}");
        let e = parse_diagram_spec(&SPEC.replace("fig13b", "fig 13")).unwrap_err();
        assert!(e.contains("name = \"fig 13\""), "{e}");
        let e = parse_diagram_spec(&format!("{SPEC}speed = 3\n")).unwrap_err();
        assert!(e.contains("speed"), "{e}");
        let e = parse_diagram_spec("name = \"x\"\n").unwrap_err();
        assert!(e.contains("axis"), "{e}");
    }
}
