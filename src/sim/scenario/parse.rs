//! The one way scenario-shaped JSON is read (scenario files, imports, share links, sweep files and
//! sweep points): serde, with the field path of any error recorded by `serde_path_to_error` and the
//! text position kept as numbers in the [`ScenarioError`].

use super::ScenarioError;
use super::error::TextPosition;
use crate::limits;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Parses JSON text; an error carries the field path and its line and column in `text`. A text
/// longer than [`limits::DOCUMENT_BYTES`] is refused before parsing.
pub fn from_text<T: DeserializeOwned>(text: &str) -> Result<T, ScenarioError> {
    limits::DOCUMENT_BYTES
        .check(".", text.len() as u64)
        .map_err(|e| ScenarioError::new(".", format!("the document {}", e.message)))?;
    // serde would read a struct from an array of its fields in order (`[1, "name", 40.0]`); a
    // document of the format is an object (SPEC §12).
    let first = text.trim_start().chars().next();
    if first.is_some_and(|c| c != '{') {
        return Err(ScenarioError::new(
            ".",
            format!(
                "must be a JSON object `{{…}}`, the text starts with `{}`",
                first.unwrap_or(' ')
            ),
        ));
    }
    deserialize_text(text)
}

/// The one deserializer of the format: serde over `text`, the field path tracked.
fn deserialize_text<T: DeserializeOwned>(text: &str) -> Result<T, ScenarioError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let parsed = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = path_text(e.path());
        error(path, e.inner())
    })?;
    de.end().map_err(|e| error(".".to_owned(), &e))?;
    Ok(parsed)
}

/// Reads a document built in memory (a sweep point, a merged share link); an error carries the
/// field path and no text position (there is no text the user could look at).
///
/// The value is written out and read back through the text reader rather than deserialized from
/// the [`Value`] directly: every `Deserialize` of the format is then compiled for one deserializer
/// only (a second backend doubled that code — about 10 % of the web bundle's wasm). Nothing is
/// lost on the way: numbers are written shortest round-trip and read back exactly
/// (`float_roundtrip`), integers stay integers.
pub fn from_value<T: DeserializeOwned>(value: Value) -> Result<T, ScenarioError> {
    let text = serde_json::to_string(&value)
        .map_err(|e| ScenarioError::new(".", format!("cannot write the document: {e}")))?;
    deserialize_text(&text).map_err(ScenarioError::without_position)
}

/// Every block of the format is a JSON object: `doc` may not give an array where `template` (the
/// complete default document) has an object — serde would read it as the block's fields in
/// order (`"rkhs": [100000, 0.8]`). `at` is the path of `doc` (empty for the whole document).
pub fn blocks_are_objects(doc: &Value, template: &Value, at: &str) -> Result<(), ScenarioError> {
    let (Value::Object(fields), Value::Object(blocks)) = (doc, template) else {
        return Ok(());
    };
    for (key, value) in fields {
        let Some(block @ Value::Object(_)) = blocks.get(key) else {
            continue;
        };
        let path = if at.is_empty() {
            key.clone()
        } else {
            format!("{at}.{key}")
        };
        if value.is_array() {
            return Err(ScenarioError::new(
                path,
                "must be an object of fields `{…}`, got an array",
            ));
        }
        blocks_are_objects(value, block, &path)?;
    }
    Ok(())
}

/// The dotted path of the segments serde_path_to_error recorded, with `[k]` for list elements. It
/// stops before a segment it could not name (a syntax error inside a key, the end of a truncated
/// text: `rkhs.cube` for `{"rkhs": {"cube": {"spac`); a path of nothing known is the whole
/// document, `.`. A key that is not a plain word (only an unknown key can be: `{"": 1}`,
/// `{"a.b[1]": 1}`) is written as a JSON string (`""`, `"a.b[1]"`), so a path reads one way.
fn path_text(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for segment in path.iter() {
        let key = match segment {
            Segment::Seq { index } => {
                out.push_str(&format!("[{index}]"));
                continue;
            }
            Segment::Map { key } => key.as_str(),
            Segment::Enum { variant } => variant.as_str(),
            Segment::Unknown => break,
        };
        if !out.is_empty() {
            out.push('.');
        }
        let plain = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
        if plain {
            out.push_str(key);
        } else {
            out.push_str(&Value::String(key.to_owned()).to_string());
        }
    }
    if out.is_empty() { ".".to_owned() } else { out }
}

fn error(path: String, e: &serde_json::Error) -> ScenarioError {
    // serde_json's message is the cause followed by " at line L column C" (when it has a line);
    // the cause alone goes into the message, the numbers into the position.
    let text = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let (cause, position) = match text.strip_suffix(&suffix) {
        Some(cause) if e.line() > 0 => (
            cause.to_owned(),
            Some(TextPosition {
                line: e.line(),
                column: e.column(),
            }),
        ),
        _ => (text, None),
    };
    // A fixed-length array given too many elements surfaces as "trailing characters".
    let cause = if path != "." && cause.starts_with("trailing characters") {
        cause.replacen(
            "trailing characters",
            "invalid length: too many elements for a fixed-length array",
            1,
        )
    } else {
        cause
    };
    let error = ScenarioError::new(path, cause);
    match position {
        Some(p) => error.at_text(p),
        None => error,
    }
}

#[cfg(test)]
mod tests {
    use crate::Scenario;

    #[test]
    fn a_text_error_keeps_its_position_as_numbers() {
        let e = Scenario::from_json("{\n  \"rkhs\": {\"length_scale\": \"wide\"}\n}").unwrap_err();
        assert_eq!(e.path, "rkhs.length_scale");
        assert!(
            e.message.starts_with("invalid type: string \"wide\""),
            "{e}"
        );
        assert!(
            !e.message.contains("line"),
            "no position in the message: {e}"
        );
        let p = e.position.expect("a text position");
        assert_eq!(
            (p.line, p.column),
            (2, 33),
            "the end of the offending token"
        );
        assert!(e.to_string().ends_with(" (line 2, column 33)"), "{e}");
    }

    #[test]
    fn a_document_in_memory_has_no_position() {
        let value = serde_json::json!({"rkhs": {"length_scale": "wide"}});
        let e = Scenario::from_value(value).unwrap_err();
        assert_eq!(e.path, "rkhs.length_scale");
        assert_eq!(e.position, None);
        assert!(
            e.message.starts_with("invalid type: string \"wide\""),
            "{e}"
        );
    }

    #[test]
    fn a_truncated_text_names_the_last_field_it_reached() {
        let e = Scenario::from_json(r#"{"rkhs": {"cube": {"n_per_axis": 3, "spac"#).unwrap_err();
        assert_eq!(e.path, "rkhs.cube");
        let e = Scenario::from_json("{").unwrap_err();
        assert_eq!(e.path, ".");
        let e = Scenario::from_json(r#"{"": 1}"#).unwrap_err();
        assert_eq!(e.path, r#""""#);
        let e = Scenario::from_json(r#"{"rkhs": {"": 1}}"#).unwrap_err();
        assert_eq!(e.path, r#"rkhs."""#);
        let e = Scenario::from_json(r#"{"inner_loop": {"[ead.zone": 1}}"#).unwrap_err();
        assert_eq!(e.path, r#"inner_loop."[ead.zone""#);
    }

    #[test]
    fn blocks_and_documents_are_objects_not_arrays_of_their_fields() {
        let e = Scenario::from_json(r#"[1, "name", 40.0]"#).unwrap_err();
        assert_eq!(e.path, ".");
        assert!(e.message.starts_with("must be a JSON object"), "{e}");
        let e = Scenario::from_json(r#"{"rkhs": [100000, 0.8]}"#).unwrap_err();
        assert_eq!(
            e.to_string(),
            "rkhs: must be an object of fields `{…}`, got an array"
        );
        let value = serde_json::json!({"rkhs": {"cube": [3, 0.4]}});
        let e = Scenario::from_value(value).unwrap_err();
        assert_eq!(e.path, "rkhs.cube");
        // Arrays where the format has arrays are fine.
        assert!(Scenario::from_json(r#"{"inner_loop": {"q_diag": [1, 2, 3]}}"#).is_ok());
    }

    #[test]
    fn too_many_array_elements_are_named_as_such() {
        let e = Scenario::from_json(r#"{"inner_loop": {"q_diag": [1, 1, 1, 1]}}"#).unwrap_err();
        assert_eq!(e.path, "inner_loop.q_diag");
        assert!(
            e.message.starts_with("invalid length: too many elements"),
            "{e}"
        );
    }
}
