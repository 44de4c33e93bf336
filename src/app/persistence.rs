//! How the app's [`Persisted`] state is saved between runs: JSON (serde_json, the format of the
//! scenario export) under [`SETTINGS_KEY`] in eframe's storage (a file natively, `localStorage`
//! in the browser).
//!
//! Why not `eframe::set_value`: that writes RON, and RON (de)serialisation of the app's types is
//! ~150 kB of the web bundle (docs/web.md), which already has serde_json for scenarios. Settings
//! saved by earlier versions are RON under `eframe::APP_KEY`; they are read natively (ron is a
//! native-only dependency) and left untouched in the browser, where a notice says they were not
//! read. The old entry is never overwritten, so nothing the user saved is destroyed.

use super::Persisted;

/// The storage key of the JSON settings (a new key, so a RON value of an older version is
/// never misread as JSON and stays where it was).
pub const SETTINGS_KEY: &str = "rkhs-mrac.settings.json";

/// The saved state, if any: `Some(Err(why))` when a save exists but cannot be read — `why`
/// names the field (`settings.scenario.dt_s: invalid type …`); the caller reports it in a notice
/// and starts from the defaults.
pub fn load(storage: &dyn eframe::Storage) -> Option<Result<Persisted, String>> {
    if let Some(text) = storage.get_string(SETTINGS_KEY) {
        let de = &mut serde_json::Deserializer::from_str(&text);
        return Some(
            serde_path_to_error::deserialize(de)
                .map_err(|e| format!("{}: {}", e.path(), e.inner())),
        );
    }
    storage
        .get_string(eframe::APP_KEY)
        .map(|text| load_legacy(&text))
}

/// Saves `persisted` as JSON under [`SETTINGS_KEY`].
pub fn store(storage: &mut dyn eframe::Storage, persisted: &Persisted) {
    match serde_json::to_string(persisted) {
        Ok(text) => storage.set_string(SETTINGS_KEY, text),
        // Only a non-string map key or a failing `Serialize` impl could get here; neither exists
        // in these types, and a save must never take the app down.
        Err(e) => log::error!("the settings could not be saved: {e}"),
    }
}

/// Settings saved by a version before JSON persistence (RON, as `eframe::set_value` wrote it).
#[cfg(not(target_arch = "wasm32"))]
fn load_legacy(text: &str) -> Result<Persisted, String> {
    ron::from_str(text).map_err(|e| format!("settings of an earlier version: {e}"))
}

/// Settings saved by a version before JSON persistence: not read by the web build (no RON
/// decoder in the bundle); the entry stays in `localStorage` untouched.
#[cfg(target_arch = "wasm32")]
fn load_legacy(_text: &str) -> Result<Persisted, String> {
    Err("they were saved by an earlier version in a format this page no longer reads".to_owned())
}
