//! The Analysis tab's import of a sweep's results: `summary.csv` of a run or of a merge of shards
//! (docs/cluster.md), picked with the native file dialog or the browser's file input (as File ▸
//! Import does), parsed by [`SummaryTable::parse`] (bounded, total) and plotted — any numeric
//! column against any other, one series per value of a grouping column.
//!
//! Defaults a control engineer expects: x is the first swept column that holds numbers (else
//! `index`), y is `steady_state_error_si`, and the series are the values of the first swept
//! column that is not plotted and has at most [`MAX_SERIES`] distinct values.

use super::file_menu::platform::{FileKind, Opened, Platform};
use crate::egui;
use crate::files::summary_csv::SummaryTable;
use egui_plot::{Legend, MarkerShape, Plot, Points};

/// A sweep summary table.
pub const SUMMARY_CSV: FileKind = FileKind {
    label: "Sweep summary (summary.csv)",
    extension: "csv",
    mime: "text/csv",
};

/// Most series a grouping column may make (more values are one series).
pub const MAX_SERIES: usize = 12;

/// The preferred y column.
const DEFAULT_Y: &str = "steady_state_error_si";

/// An imported table and what is plotted of it.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedSummary {
    /// Where it came from (path or file name).
    pub source: String,
    /// The table.
    pub table: SummaryTable,
    /// Columns holding numbers.
    pub numeric: Vec<usize>,
    /// The x column.
    pub x: usize,
    /// The y column.
    pub y: usize,
    /// The grouping column, if any.
    pub series: Option<usize>,
}

impl ImportedSummary {
    /// Parses `text` and chooses the default columns (module documentation).
    pub fn new(source: &str, text: &str) -> Result<Self, String> {
        let table = SummaryTable::parse(text)?;
        let numeric = table.numeric_columns();
        if numeric.is_empty() {
            return Err("no column holds numbers".to_owned());
        }
        // The swept columns sit between `label` and the first metric, `finite`.
        let swept_end = table.column("finite").unwrap_or(table.header.len());
        let swept: Vec<usize> = (table.column("label").map_or(0, |l| l + 1)..swept_end).collect();
        let x = swept
            .iter()
            .copied()
            .find(|c| numeric.contains(c))
            .unwrap_or(numeric[0]);
        let y = table
            .column(DEFAULT_Y)
            .filter(|c| numeric.contains(c))
            .unwrap_or_else(|| *numeric.last().unwrap_or(&x));
        let mut out = Self {
            source: source.to_owned(),
            table,
            numeric,
            x,
            y,
            series: None,
        };
        out.series = swept
            .into_iter()
            .find(|&c| c != x && out.distinct(c) <= MAX_SERIES);
        Ok(out)
    }

    fn distinct(&self, column: usize) -> usize {
        let mut values: Vec<&str> = self.table.rows.iter().map(|r| r[column].as_str()).collect();
        values.sort_unstable();
        values.dedup();
        values.len()
    }

    /// The plotted series: `(name, points)`, points sorted by x; rows without both numbers left
    /// out.
    pub fn series_points(&self) -> Vec<(String, Vec<[f64; 2]>)> {
        let mut out: Vec<(String, Vec<[f64; 2]>)> = Vec::new();
        let group = |row: usize| match self.series {
            Some(c) if self.distinct(c) <= MAX_SERIES => {
                format!("{} = {}", self.table.header[c], self.table.rows[row][c])
            }
            _ => self.table.header[self.y].clone(),
        };
        for (row, p) in self.table.xy(self.x, self.y) {
            let name = group(row);
            match out.iter_mut().find(|(n, _)| *n == name) {
                Some((_, pts)) => pts.push(p),
                None => out.push((name, vec![p])),
            }
        }
        for (_, pts) in &mut out {
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]));
        }
        out
    }
}

/// The import's state: the file picker (native dialog or browser input) and the table.
#[derive(Debug, Default)]
pub struct SummaryImport {
    platform: Platform,
    /// The imported table.
    pub imported: Option<ImportedSummary>,
    /// Why the last import failed, or that the picker is open.
    pub status: Option<(String, bool)>,
}

impl SummaryImport {
    /// Takes the text of a picked file (also what a test calls directly).
    pub fn receive(&mut self, source: &str, text: &str) {
        match ImportedSummary::new(source, text) {
            Ok(t) => {
                self.status = None;
                self.imported = Some(t);
            }
            Err(e) => self.status = Some((format!("{source}: {e}"), true)),
        }
    }

    fn open(&mut self, ctx: &egui::Context) {
        match self.platform.open(SUMMARY_CSV, ctx) {
            Ok(Opened::Now(picked)) => self.receive(&picked.source, &picked.text),
            Ok(Opened::Later) => self.status = Some(("choose a summary.csv…".to_owned(), false)),
            Ok(Opened::Cancelled) => self.status = None,
            Err(e) => self.status = Some((format!("import failed: {e}"), true)),
        }
    }

    fn poll(&mut self) {
        match self.platform.poll_opened() {
            Some(Ok(picked)) => self.receive(&picked.source, &picked.text),
            Some(Err(e)) => self.status = Some((format!("import failed: {e}"), true)),
            None => {}
        }
    }
}

/// The import section of the Analysis tab: the button, the column choices and the plot.
pub fn summary_import_ui(ui: &mut egui::Ui, state: &mut SummaryImport) {
    state.poll();
    egui::CollapsingHeader::new("Imported sweep results (summary.csv)")
        .default_open(state.imported.is_some())
        .show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                if ui
                    .button("Import summary.csv…")
                    .on_hover_text(
                        "The summary.csv of `rkhs-mrac sweep` or `rkhs-mrac sweep merge` (docs/cluster.md)",
                    )
                    .clicked()
                {
                    state.open(ui.ctx());
                }
                if let Some((text, error)) = &state.status {
                    let rich = egui::RichText::new(text.as_str()).small();
                    ui.label(if *error { rich.color(super::theme::WARNING) } else { rich });
                }
            });
            if let Some(imported) = state.imported.as_mut() {
                columns_ui(ui, imported);
                plot_ui(ui, imported);
            }
        });
}

fn columns_ui(ui: &mut egui::Ui, t: &mut ImportedSummary) {
    ui.label(
        egui::RichText::new(format!("{}: {} rows", t.source, t.table.rows.len()))
            .small()
            .weak(),
    );
    ui.horizontal_wrapped(|ui| {
        let names = t.table.header.clone();
        let numeric = t.numeric.clone();
        for (label, value) in [("x", &mut t.x), ("y", &mut t.y)] {
            egui::ComboBox::from_label(label)
                .selected_text(names[*value].as_str())
                .show_ui(ui, |ui| {
                    for &c in &numeric {
                        ui.selectable_value(value, c, names[c].as_str());
                    }
                });
        }
        let current = t.series.map_or("none", |c| names[c].as_str());
        egui::ComboBox::from_label("series")
            .selected_text(current)
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut t.series, None, "none");
                for (c, name) in names.iter().enumerate() {
                    ui.selectable_value(&mut t.series, Some(c), name.as_str());
                }
            });
    });
}

fn plot_ui(ui: &mut egui::Ui, t: &ImportedSummary) {
    Plot::new("imported_summary_plot")
        .height((ui.available_height() * 0.5).max(200.0))
        .legend(Legend::default().text_style(egui::TextStyle::Small))
        .x_axis_label(t.table.header[t.x].as_str())
        .y_axis_label(t.table.header[t.y].as_str())
        .show(ui, |plot| {
            for (name, pts) in t.series_points() {
                plot.points(
                    Points::new(name, pts)
                        .radius(3.0)
                        .shape(MarkerShape::Circle),
                );
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "index,label,controller.kind,outer_loop.mass_estimate_kg,finite,steady_state_error_si\n\
        0,\"kind=mrac,draw=0\",mrac,1.02,true,0.05\n\
        1,\"kind=mrac,draw=1\",mrac,0.91,false,\n\
        2,\"kind=rkhs_cube,draw=0\",rkhs_cube,1.02,true,0.03\n\
        3,\"kind=rkhs_cube,draw=1\",rkhs_cube,0.91,true,0.04\n";

    #[test]
    fn defaults_plot_the_error_against_the_first_numeric_swept_column() {
        let t = ImportedSummary::new("s.csv", TEXT).unwrap();
        assert_eq!(t.table.header[t.x], "outer_loop.mass_estimate_kg");
        assert_eq!(t.table.header[t.y], "steady_state_error_si");
        assert_eq!(t.series, Some(2));
        assert_eq!(
            t.series_points(),
            [
                ("controller.kind = mrac".to_owned(), vec![[1.02, 0.05]]),
                (
                    "controller.kind = rkhs_cube".to_owned(),
                    vec![[0.91, 0.04], [1.02, 0.03]]
                ),
            ]
        );
    }

    #[test]
    fn a_bad_file_is_a_status_not_a_table() {
        let mut s = SummaryImport::default();
        s.receive("x.csv", "a,b\n1\n");
        assert!(s.imported.is_none());
        assert_eq!(
            s.status,
            Some((
                "x.csv: line 2: 1 cells, but the header has 2".to_owned(),
                true
            ))
        );
        s.receive("s.csv", TEXT);
        assert!(s.imported.is_some() && s.status.is_none());
    }
}
