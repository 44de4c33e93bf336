//! Keyboard shortcuts, as in simulation tools (issue 8, item 10): space plays or pauses, `.`
//! steps, `R` resets, `F` fits the 3D views, `?` shows the list.
//!
//! Keys are read at the start of a frame, before any widget, and consumed, so a focused button
//! does not also take the space. Nothing is read while a text field has the keyboard
//! (`wants_keyboard_input`): a space typed into a number is a space. Shortcuts take no
//! modifier (Ctrl+R stays the browser's reload); `?` is whatever key types it (Shift+/ on most
//! layouts).

use crate::egui::{self, Key, Modifiers};
use crate::workbench::{Command, RunControl, Workbench};

/// Simulated time of one `.` step [s] (the Step button's).
pub const STEP_S: f64 = 0.01;

/// Each shortcut: the key as shown, and what it does.
pub const SHORTCUTS: [(&str, &str); 5] = [
    ("Space", "Play / pause"),
    (".", "Step every run by 10 ms"),
    ("R", "Reset every run"),
    ("F", "Fit the 3D views (home cameras)"),
    ("?", "Show / hide this list"),
];

/// What the keys of this frame asked for.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct KeyActions {
    /// Commands for the workbench.
    pub commands: Vec<Command>,
    /// Put both 3D cameras back to their home views.
    pub fit_views: bool,
    /// Show or hide the shortcut list.
    pub toggle_overlay: bool,
}

/// Reads (and consumes) this frame's shortcut keys, unless a text field has the keyboard.
pub fn read_keys(ctx: &egui::Context, wb: &Workbench) -> KeyActions {
    let mut out = KeyActions::default();
    if ctx.egui_wants_keyboard_input() {
        return out;
    }
    ctx.input_mut(|i| {
        if i.consume_key(Modifiers::NONE, Key::Space) {
            out.commands
                .push(RunControl::SetPlaying(!wb.settings().playing).into());
        }
        if i.consume_key(Modifiers::NONE, Key::Period) {
            out.commands.push(RunControl::Step(STEP_S).into());
        }
        if i.consume_key(Modifiers::NONE, Key::R) {
            out.commands.push(RunControl::Reset.into());
        }
        out.fit_views = i.consume_key(Modifiers::NONE, Key::F);
        out.toggle_overlay = i.consume_key(Modifiers::SHIFT, Key::Questionmark)
            || i.consume_key(Modifiers::NONE, Key::Questionmark);
    });
    out
}

/// The shortcut list, as a window in the middle of the screen; `open` is cleared by its close
/// button.
pub fn overlay_ui(ctx: &egui::Context, open: &mut bool) {
    egui::Window::new("Keyboard shortcuts")
        .open(open)
        .collapsible(false)
        .resizable(false)
        .anchor(egui::Align2::CENTER_CENTER, egui::Vec2::ZERO)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (key, what) in SHORTCUTS {
                    ui.monospace(key);
                    ui.label(what);
                    ui.end_row();
                }
            });
            ui.label(
                egui::RichText::new("Not while a text field has the keyboard.")
                    .small()
                    .weak(),
            );
        });
}
