//! Input fields whose edits go where the user typed (issue 8, item 9).
//!
//! Two rules, for every numeric input of the app:
//!
//! - **A stable id.** egui derives a widget's id from a counter of the widgets before it in its
//!   `Ui`, so a label that appears above a field (a diagnostic being recomputed, a notice) shifts
//!   the id of every field below — and the keyboard focus, which egui keeps by id, lands in another
//!   field in the middle of typing. [`stable`] draws a field in a child `Ui` whose scope id is made
//!   from the field's name alone, so its widgets keep their ids whatever is drawn around them.
//! - **Typed values apply when committed.** A number typed into a slider's text box is applied on
//!   Enter or when the box loses focus, never per keystroke: typing `10` must not
//!   apply `1` on the way, and typing `0.05` must not fly a run with `d = 0` for a frame. Dragging
//!   a slider stays live for values the runs take live ([`slider`]); for values that restart a run
//!   (anything that changes the number of centres), [`restart_slider`] holds the dragged value in
//!   the UI's memory and applies it once, when the handle is released.

use crate::egui::{Id, Response, Slider, Ui, UiBuilder, emath::Numeric};

/// The id a field named `name` is drawn under (unique in the app: names are field paths such as
/// `"rkhs.cube.n_per_axis"`).
pub fn field_id(name: &str) -> Id {
    Id::unique(("rkhs-mrac field", name))
}

/// Draws `add` in a child `Ui` whose widget ids derive from `name` only, not from the widget's
/// position in the layout.
pub fn stable<R>(ui: &mut Ui, name: &str, add: impl FnOnce(&mut Ui) -> R) -> R {
    ui.scope_builder(UiBuilder::new().scope_id(field_id(name)), add)
        .inner
}

/// A slider for a value the runs take live: dragging applies at once, a typed value on Enter or
/// focus loss. Returns the slider's response (`changed()` when the value changed).
pub fn slider(ui: &mut Ui, name: &str, slider: Slider<'_>) -> Response {
    stable(ui, name, |ui| ui.add(slider.update_while_editing(false)))
}

/// What a [`restart_slider`] shows and what it commits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held<T> {
    /// The value to show next to the field (the dragged value while the handle is held).
    pub shown: T,
    /// The value to apply, once: on release of the handle, on Enter or focus loss of the typed
    /// text, or on a keyboard step. (egui applies a typed text on Escape too, a frame later.)
    pub committed: Option<T>,
}

/// A slider for a value whose change restarts a run (a number of centres): the value is held in
/// the UI's memory while the handle is dragged or the text is being typed, and committed once.
/// `make` builds the slider over the held value; `hover` is its tooltip.
pub fn restart_slider<T: Numeric>(
    ui: &mut Ui,
    name: &str,
    value: T,
    hover: &str,
    make: impl FnOnce(&mut T) -> Slider<'_>,
) -> Held<T> {
    let hold_id = field_id(name).with("held");
    let mut held = ui
        .data(|d| d.get_temp::<f64>(hold_id))
        .map_or(value, T::from_f64);
    let response = stable(ui, name, |ui| {
        ui.add(make(&mut held).update_while_editing(false))
            .on_hover_text(hover)
    });
    if response.is_pointer_button_down_on() {
        ui.data_mut(|d| d.insert_temp(hold_id, held.to_f64()));
        return Held {
            shown: held,
            committed: None,
        };
    }
    ui.data_mut(|d| d.remove::<f64>(hold_id));
    Held {
        shown: held,
        committed: (held != value).then_some(held),
    }
}
