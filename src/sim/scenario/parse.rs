//! The one way scenario-shaped JSON is read (scenario files, imports, share links, sweep files and
//! sweep points): serde, with the field path of any error recorded by `serde_path_to_error` and the
//! text position kept as numbers in the [`ScenarioError`].

use super::ScenarioError;
use super::error::TextPosition;
use serde::de::DeserializeOwned;
use serde_json::Value;

/// Parses JSON text; an error carries the field path and its line and column in `text`.
pub fn from_text<T: DeserializeOwned>(text: &str) -> Result<T, ScenarioError> {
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
pub fn from_value<T: DeserializeOwned>(value: Value) -> Result<T, ScenarioError> {
    serde_path_to_error::deserialize(value)
        .map_err(|e| error(path_text(e.path()), e.inner()).without_position())
}

/// The dotted path; serde_path_to_error writes `?` where no field is known (syntax errors).
fn path_text(path: &serde_path_to_error::Path) -> String {
    match path.to_string() {
        p if p == "?" => ".".to_owned(),
        p => p,
    }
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
    fn too_many_array_elements_are_named_as_such() {
        let e = Scenario::from_json(r#"{"inner_loop": {"q_diag": [1, 1, 1, 1]}}"#).unwrap_err();
        assert_eq!(e.path, "inner_loop.q_diag");
        assert!(
            e.message.starts_with("invalid length: too many elements"),
            "{e}"
        );
    }
}
