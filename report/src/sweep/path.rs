//! Dotted configuration paths (`controller.beta`, `plant.disturbance.amplitude`, `controller.c.0`) on the
//! TOML tree of a [`ReproduceConfig`](crate::ReproduceConfig): look-up, typed replacement, and the text
//! of a value in a CSV cell.

use fosmc::error::{Error, Result};
use toml::{Table, Value};

/// Paths that a sweep sets itself or that do not change the tracking experiment.
const RESERVED: [(&str, &str); 4] = [
    ("methods", "the top-level `methods` list of the sweep"),
    ("controller.method", "the top-level `methods` list of the sweep"),
    ("controller.reference", "nothing: a sweep runs the sine tracking experiment"),
    ("step", "nothing: a sweep runs the tracking experiment only, not the step test"),
];

/// The keys (or the index range) directly below `node`, for an error message.
fn children(node: &Value) -> String {
    match node {
        Value::Table(t) => t.keys().map(String::as_str).collect::<Vec<_>>().join(", "),
        Value::Array(a) => format!("an index 0..{}", a.len()),
        _ => "nothing (a value, not a section)".to_string(),
    }
}

/// The value at `path` in `root`, mutable. An unknown segment is an error naming the path and what
/// exists at that level.
pub fn lookup<'a>(root: &'a mut Table, path: &str) -> Result<&'a mut Value> {
    if let Some((_, why)) = RESERVED.iter().find(|(p, _)| path == *p || path.starts_with(&format!("{p}."))) {
        return Err(Error::invalid("axis path", path, format!("a configuration field; `{path}` is set by {why}")));
    }
    let mut segments = path.split('.');
    let first = segments.next().unwrap_or_default();
    if !root.contains_key(first) {
        let known = root.keys().map(String::as_str).collect::<Vec<_>>().join(", ");
        return Err(Error::invalid("axis path", path, format!("a field of reproduce's configuration: one of {known}")));
    }
    let mut node = root.get_mut(first).expect("checked above");
    let mut walked = first.to_string();
    for seg in segments {
        let known = children(node);
        let next = match node {
            Value::Table(t) => t.get_mut(seg),
            Value::Array(a) => seg.parse::<usize>().ok().and_then(|i| a.get_mut(i)),
            _ => None,
        };
        node = next.ok_or_else(|| Error::invalid("axis path", path, format!("below `{walked}`: {known}")))?;
        walked = format!("{walked}.{seg}");
    }
    Ok(node)
}

/// `value` converted to the type of the field it replaces: an integer for a float field becomes a
/// float; a float with an integral value for an integer field becomes an integer. Any other mismatch
/// (a string for a number, a fraction for an integer) is an error naming the path and the value.
pub fn coerce(path: &str, current: &Value, value: &Value) -> Result<Value> {
    match (current, value) {
        (Value::Float(_), Value::Integer(i)) => Ok(Value::Float(*i as f64)),
        (Value::Integer(_), Value::Float(f)) if f.fract() == 0.0 && f.abs() < 9.0e15 => Ok(Value::Integer(*f as i64)),
        (Value::Integer(_), Value::Float(f)) => Err(Error::invalid(path, f, "an integer")),
        (a, b) if a.same_type(b) => Ok(value.clone()),
        (a, b) => Err(Error::invalid(path, cell(b), format!("a {} like the field it replaces", a.type_str()))),
    }
}

/// Set `path` in `root` to `value` (coerced to the field's type); returns the value stored.
pub fn set(root: &mut Table, path: &str, value: &Value) -> Result<Value> {
    let slot = lookup(root, path)?;
    let coerced = coerce(path, slot, value)?;
    *slot = coerced.clone();
    Ok(coerced)
}

/// The text of `value` in a CSV cell: floats in shortest round-trip form, integers, booleans and strings
/// as they are, anything else as inline TOML; quoted when it holds a comma, a quote or a line break.
pub fn cell(value: &Value) -> String {
    let raw = match value {
        Value::Float(f) => zmij::Buffer::new().format(*f).to_string(),
        Value::Integer(i) => i.to_string(),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    if raw.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", raw.replace('"', "\"\""))
    } else {
        raw
    }
}
