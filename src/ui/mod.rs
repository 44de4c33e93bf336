//! The app's widgets. Each `*_ui` function borrows what it shows and returns the commands the user
//! issued; [`crate::workbench::Workbench::apply`] is where they take effect.

pub mod analysis;
pub mod analysis_import;
pub mod build_progress;
pub mod controls;
pub mod extensions_panel;
pub mod field;
pub mod file_menu;
pub mod labels;
pub mod metrics_table;
pub mod notice;
pub mod plot_data;
pub mod plot_groups;
pub mod plots;
pub mod plots_learning;
pub mod power_map;
pub mod theme;
pub mod view3d;
