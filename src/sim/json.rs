//! Generic JSON helpers shared by the scenario-shaped formats (share links, sweep overrides).

use serde_json::Value;

/// Writes a partial document `delta` over `base`: objects merge field by field (recursively),
/// anything else replaces. A field `base` lacks is added, so that a later parse with
/// [`crate::Scenario::from_value`] reports it by path instead of dropping it silently.
pub fn merge(base: &mut Value, delta: Value) {
    match (base, delta) {
        (Value::Object(b), Value::Object(d)) => {
            for (k, v) in d {
                match b.get_mut(&k) {
                    Some(slot) => merge(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, d) => *slot = d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn objects_merge_and_everything_else_replaces() {
        let mut doc = json!({"a": {"b": 1, "c": [1, 2]}, "d": "x"});
        merge(&mut doc, json!({"a": {"c": [3], "e": true}, "d": {"f": 0}}));
        assert_eq!(
            doc,
            json!({"a": {"b": 1, "c": [3], "e": true}, "d": {"f": 0}})
        );
    }
}
