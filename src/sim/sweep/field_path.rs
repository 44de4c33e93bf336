//! Dotted field paths into a scenario's JSON (SPEC §12): `horizon_s`, `rkhs.cube.n_per_axis`,
//! `outer_loop.q_diag[2]`, `rkhs.cube` — the same spelling as the paths of
//! [`ScenarioError`](crate::ScenarioError).
//!
//! A path is checked against a *template* (the default scenario with every field spelled out), so a
//! misspelt field is reported before anything runs, and written into a *document* (a complete
//! scenario) by [`FieldPath::set`]. An object value is merged into the block it names: fields it
//! does not mention keep the document's values.

use crate::json;
use serde_json::Value;
use std::fmt;

/// One step of a path: an object field or an array element.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Segment {
    /// `name` in `a.name.b`.
    Key(String),
    /// `k` in `a.q_diag[k]`.
    Index(usize),
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath {
    text: String,
    segments: Vec<Segment>,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl FieldPath {
    /// Parses `key(.key)*` where each key may carry indices `[k]`; the error says what is wrong.
    pub fn parse(text: &str) -> Result<Self, String> {
        if text.is_empty() {
            return Err("must name a scenario field, got an empty path".to_owned());
        }
        let mut segments = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            if key.is_empty() || key.contains(']') {
                return Err(format!(
                    "`{text}` is not a dotted field path (bad segment `{part}`)"
                ));
            }
            segments.push(Segment::Key(key.to_owned()));
            while !rest.is_empty() {
                let index = rest
                    .strip_prefix('[')
                    .and_then(|r| r.split_once(']'))
                    .and_then(|(digits, tail)| digits.parse::<usize>().ok().map(|i| (i, tail)));
                let Some((i, tail)) = index else {
                    return Err(format!("`{text}` has a malformed index in `{part}`"));
                };
                segments.push(Segment::Index(i));
                rest = tail;
            }
        }
        Ok(Self {
            text: text.to_owned(),
            segments,
        })
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The steps of the path.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Whether one path names the other or a block containing it (`rkhs.cube` and
    /// `rkhs.cube.spacing` overlap; `rkhs.cube` and `rkhs.torus` do not).
    pub fn overlaps(&self, other: &FieldPath) -> bool {
        self.segments
            .iter()
            .zip(&other.segments)
            .all(|(a, b)| a == b)
    }

    /// Checks that every key exists in `template` and every index lands on an array. Indices are
    /// bounds-checked only where the template's array is non-empty (a list such as
    /// `rkhs.custom.centers` is empty by default; [`FieldPath::set`] checks it in the document).
    pub fn check_against(&self, template: &Value) -> Result<(), String> {
        let mut node = template;
        for (depth, segment) in self.segments.iter().enumerate() {
            match (segment, node) {
                (Segment::Key(key), Value::Object(map)) => match map.get(key) {
                    Some(child) => node = child,
                    None => return Err(format!("unknown scenario field {}", self.text)),
                },
                (Segment::Index(i), Value::Array(items)) => match items.get(*i) {
                    Some(child) => node = child,
                    None if items.is_empty() => return Ok(()),
                    None => {
                        return Err(format!(
                            "{} is out of range: {} has {} elements",
                            self.text,
                            self.prefix_text(depth),
                            items.len()
                        ));
                    }
                },
                (Segment::Key(_), _) => {
                    return Err(format!(
                        "unknown scenario field {}: {} is not a block",
                        self.text,
                        self.prefix_text(depth)
                    ));
                }
                (Segment::Index(_), _) => {
                    return Err(format!(
                        "{} indexes {}, which is not a list",
                        self.text,
                        self.prefix_text(depth)
                    ));
                }
            }
        }
        Ok(())
    }

    /// Writes `value` at the path of `doc`. The path must exist (see [`FieldPath::check_against`]);
    /// an object value is merged into an object field recursively, anything else replaces it.
    pub fn set(&self, doc: &mut Value, value: Value) -> Result<(), String> {
        let mut node = doc;
        for (depth, segment) in self.segments.iter().enumerate() {
            let prefix = self.prefix_text(depth);
            node = match (segment, node) {
                (Segment::Key(key), Value::Object(map)) => map
                    .get_mut(key)
                    .ok_or_else(|| format!("unknown scenario field {}", self.text))?,
                (Segment::Index(i), Value::Array(items)) => {
                    let len = items.len();
                    items.get_mut(*i).ok_or_else(|| {
                        format!("{} is out of range: {prefix} has {len} elements", self.text)
                    })?
                }
                _ => {
                    return Err(format!(
                        "{} does not lead to a field: {prefix} is a value",
                        self.text
                    ));
                }
            };
        }
        json::merge(node, value);
        Ok(())
    }

    /// The text of the first `depth` segments (the whole path for `depth ≥ len`).
    fn prefix_text(&self, depth: usize) -> String {
        let mut out = String::new();
        for segment in self.segments.iter().take(depth) {
            match segment {
                Segment::Key(k) if out.is_empty() => out.push_str(k),
                Segment::Key(k) => {
                    out.push('.');
                    out.push_str(k);
                }
                Segment::Index(i) => out.push_str(&format!("[{i}]")),
            }
        }
        if out.is_empty() { ".".to_owned() } else { out }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn path(s: &str) -> FieldPath {
        FieldPath::parse(s).unwrap_or_else(|e| panic!("{s}: {e}"))
    }

    #[test]
    fn parses_keys_and_indices() {
        assert_eq!(
            path("outer_loop.q_diag[2]").segments(),
            &[
                Segment::Key("outer_loop".into()),
                Segment::Key("q_diag".into()),
                Segment::Index(2)
            ]
        );
        for bad in ["", "a..b", ".a", "a.", "a[x]", "a[1", "a]", "[0]"] {
            assert!(FieldPath::parse(bad).is_err(), "{bad:?} should not parse");
        }
    }

    #[test]
    fn overlap_is_the_prefix_relation() {
        assert!(path("rkhs.cube").overlaps(&path("rkhs.cube.spacing")));
        assert!(path("rkhs.cube.spacing").overlaps(&path("rkhs.cube")));
        assert!(!path("rkhs.cube").overlaps(&path("rkhs.torus")));
        assert!(!path("a.q[0]").overlaps(&path("a.q[1]")));
    }

    #[test]
    fn checks_against_a_template() {
        let t = json!({"rkhs": {"cube": {"n_per_axis": 3}}, "q": [1, 2], "c": []});
        assert!(path("rkhs.cube.n_per_axis").check_against(&t).is_ok());
        assert!(path("c[4]").check_against(&t).is_ok());
        let err = path("rkhs.cube.n_per_ax").check_against(&t).unwrap_err();
        assert_eq!(err, "unknown scenario field rkhs.cube.n_per_ax");
        assert!(
            path("q[2]")
                .check_against(&t)
                .unwrap_err()
                .contains("out of range")
        );
        assert!(path("q.x").check_against(&t).is_err());
        assert!(path("rkhs[0]").check_against(&t).is_err());
    }

    #[test]
    fn set_replaces_values_and_merges_blocks() {
        let mut d = json!({"rkhs": {"cube": {"n_per_axis": 3, "spacing": 0.4}}, "q": [1, 2]});
        path("rkhs.cube")
            .set(&mut d, json!({"n_per_axis": 5}))
            .unwrap();
        path("q[1]").set(&mut d, json!(7)).unwrap();
        assert_eq!(
            d,
            json!({"rkhs": {"cube": {"n_per_axis": 5, "spacing": 0.4}}, "q": [1, 7]})
        );
        assert!(path("q[2]").set(&mut d, json!(0)).is_err());
    }
}
