//! The grid axes: the tables `[x]` and `[y]`, each a parameter with evenly spaced values
//! (`from`, `to`, `points`) or a list of increasing `values`.

use super::error::{key_err, SpecError, MIN_RELATIVE_RANGE, MIN_RELATIVE_SPACING};
use super::spec::Axis;
use super::table::Table;
use huntmap_model::error::short;
use huntmap_model::Param;

/// The two axes of the plane, two parameters, inside their physical ranges unless
/// `allow_unphysical`.
pub(super) fn plane(t: &mut Table, allow_unphysical: bool) -> Result<(Axis, Axis), SpecError> {
    let x = axis(t, "x")?;
    let y = axis(t, "y")?;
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
    Ok((x, y))
}

/// The axis `[x]` or `[y]` (`which`).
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
