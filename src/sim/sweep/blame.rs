//! Error attribution: which axis value or override of a sweep made an invalid point.

use super::{FieldPath, SweepSpec, quoted, spacing_path};
use crate::scenario::ScenarioError;
use serde_json::Value;

impl SweepSpec {
    /// Names the axis value or override behind a point that failed scenario validation.
    pub(super) fn blame(
        &self,
        index: usize,
        choices: &[(usize, &Value)],
        label: &str,
        e: ScenarioError,
    ) -> ScenarioError {
        let context = format!("{e} (point {index}: {label})");
        if let Ok(at) = FieldPath::parse(&e.path) {
            let spacing = spacing_path().ok();
            let axes = self.axes.iter().zip(&self.axis_paths).zip(choices);
            for (a, ((axis, path), (j, _))) in axes.enumerate() {
                let derived =
                    axis.cube_extent.is_some() && spacing.as_ref().is_some_and(|s| s.overlaps(&at));
                if path.overlaps(&at) || derived {
                    let at = match ["uniform", "normal", "log_uniform"]
                        .iter()
                        .zip([axis.uniform, axis.normal, axis.log_uniform])
                        .find(|(_, d)| d.is_some())
                    {
                        Some((dist, _)) => format!("axes[{a}].{dist} (draw {j})"),
                        None => format!("axes[{a}].values[{j}]"),
                    };
                    return ScenarioError::new(at, context);
                }
            }
            for (path, _) in self.overrides.iter().rev() {
                if FieldPath::parse(path).is_ok_and(|p| p.overlaps(&at)) {
                    return ScenarioError::new(
                        format!("overrides[{}]", quoted(path)),
                        e.to_string(),
                    );
                }
            }
        }
        ScenarioError::new("axes", format!("the combination is invalid: {context}"))
    }
}
