//! What the app writes and reads, decided without a window: the time series CSV of the runs, the
//! scenario file and its name, the plots picture as PNG. Where the bytes go — a file dialog, a
//! download, the page address — is the UI's business (`crate::ui::file_menu`).

pub mod png;
pub mod series_csv;
pub mod summary_csv;

pub use series_csv::{series_columns, series_csv};

use crate::sim::Scenario;
use crate::workbench::Workbench;

/// Suggested name of the time series file.
pub const SERIES_FILE_NAME: &str = "rkhs-mrac-series.csv";

/// Suggested name of the plots picture.
pub const PLOTS_FILE_NAME: &str = "rkhs-mrac-plots.png";

/// The edited scenario as a complete, pretty scenario file.
pub fn scenario_json(wb: &Workbench) -> String {
    let mut text = wb.settings().scenario.to_json_pretty();
    text.push('\n');
    text
}

/// A file name for a scenario: its `name` with characters that file systems dislike replaced by
/// `_`, and `.json`.
pub fn scenario_file_name(scenario: &Scenario) -> String {
    let stem: String = scenario
        .name
        .trim()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || matches!(c, '-' | '_' | '.' | ' ') {
                c
            } else {
                '_'
            }
        })
        .take(100)
        .collect();
    let stem = stem.trim_matches(|c: char| c == '.' || c == ' ');
    if stem.is_empty() {
        "scenario.json".to_owned()
    } else {
        format!("{stem}.json")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scenario_file_names_are_safe() {
        let mut s = Scenario::default();
        assert_eq!(scenario_file_name(&s), "default.json");
        s.name = "sine__rkhs_cube".to_owned();
        assert_eq!(scenario_file_name(&s), "sine__rkhs_cube.json");
        s.name = "../../etc/passwd".to_owned();
        assert_eq!(scenario_file_name(&s), "_.._etc_passwd.json");
        s.name = " .. ".to_owned();
        assert_eq!(scenario_file_name(&s), "scenario.json");
        s.name = "a\0b:c".to_owned();
        assert_eq!(scenario_file_name(&s), "a_b_c.json");
    }
}
