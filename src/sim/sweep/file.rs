//! The sweep-file format (`schema_version` 1; documented in [`super`]): reading a sweep file into
//! a [`SweepSpec`] and writing a spec back as a self-contained file.

use super::spec::scenario_value;
use super::{SCHEMA_VERSION, SweepAxis, SweepBase, SweepSpec, quoted};
use crate::scenario::{Scenario, ScenarioError, parse};
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;
use std::collections::BTreeSet;
use std::fmt;

impl SweepSpec {
    /// Parses a sweep whose `base` is an inline scenario object. A `base` that is a file path is
    /// an error here: use [`SweepSpec::from_json_with`] (natively, `rkhs_mrac::batch::load_sweep_file`).
    pub fn from_json(text: &str) -> Result<Self, ScenarioError> {
        Self::from_json_with(text, |path| {
            Err(format!(
                "is the file path {}, but no file loader was given (this sweep needs its base scenario text)",
                quoted(path)
            ))
        })
    }

    /// Parses a sweep; a `base` file path is handed to `load_base`, which returns the scenario
    /// text (the web app looks it up among its embedded scenarios, the native batch runner reads
    /// it relative to the sweep file) or says why it cannot.
    pub fn from_json_with(
        text: &str,
        load_base: impl FnOnce(&str) -> Result<String, String>,
    ) -> Result<Self, ScenarioError> {
        let file: SweepFile = parse::from_text(text)?;
        if file.schema_version != SCHEMA_VERSION {
            return Err(ScenarioError::new(
                "schema_version",
                format!("must be {SCHEMA_VERSION}, got {}", file.schema_version),
            ));
        }
        let (base, source) = match file.base {
            Value::String(path) => {
                let text = load_base(&path).map_err(|m| ScenarioError::new("base", m))?;
                // The base file's own line and column stay in the message, after its name.
                let base = Scenario::from_json(&text)
                    .map_err(|e| ScenarioError::new("base", format!("{path}: {e}")))?;
                (base, SweepBase::File(path))
            }
            inline @ Value::Object(_) => {
                let base = Scenario::from_value(inline).map_err(|e| e.within("base"))?;
                (base, SweepBase::Inline)
            }
            other => {
                return Err(ScenarioError::new(
                    "base",
                    format!(
                        "must be a scenario file path (string) or an inline scenario object, got {other}"
                    ),
                ));
            }
        };
        let mut spec = Self::from_parts(
            &file.name,
            &file.description,
            base,
            file.overrides.0,
            file.axes,
        )?;
        spec.base_source = source;
        Ok(spec)
    }

    /// The sweep as a self-contained file: the base scenario inline (complete), the overrides and
    /// axes as given. Re-parsing it yields the same points.
    pub fn to_json_pretty(&self) -> String {
        let base = scenario_value(&self.base).unwrap_or(Value::Null);
        let file = SweepFile {
            schema_version: SCHEMA_VERSION,
            name: self.name.clone(),
            description: self.description.clone(),
            base,
            overrides: Overrides(self.overrides.clone()),
            axes: self.axes.clone(),
        };
        serde_json::to_string_pretty(&file).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }
}

/// The `sweep.json` object, for serde.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SweepFile {
    schema_version: u32,
    name: String,
    #[serde(default, skip_serializing_if = "String::is_empty")]
    description: String,
    base: Value,
    #[serde(default, skip_serializing_if = "Overrides::is_empty")]
    overrides: Overrides,
    axes: Vec<SweepAxis>,
}

/// `overrides` in the order written (a JSON object; a repeated path is an error).
#[derive(Default)]
struct Overrides(Vec<(String, Value)>);

impl Overrides {
    fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl Serialize for Overrides {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Overrides {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct OrderedVisitor;
        impl<'de> Visitor<'de> for OrderedVisitor {
            type Value = Overrides;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object mapping scenario field paths to values")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Overrides, A::Error> {
                let mut out: Vec<(String, Value)> = Vec::new();
                // A set beside the ordered list: a document of a million overrides must not
                // take a million² comparisons.
                let mut seen = BTreeSet::new();
                while let Some((key, value)) = map.next_entry::<String, Value>()? {
                    if !seen.insert(key.clone()) {
                        return Err(serde::de::Error::custom(format!(
                            "path {key} is given twice"
                        )));
                    }
                    out.push((key, value));
                }
                Ok(Overrides(out))
            }
        }
        deserializer.deserialize_map(OrderedVisitor)
    }
}
