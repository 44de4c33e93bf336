//! Where exported bytes go and imported text comes from: native file dialogs (rfd) or, in the
//! browser, downloads, a file input and the page address. The one place of the export code that
//! knows which of the two it runs on; both sides offer the same API.

use crate::egui;

/// What kind of file is saved or opened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FileKind {
    /// Name of the filter in a file dialog (`CSV table`).
    pub label: &'static str,
    /// Extension without the dot (`csv`).
    pub extension: &'static str,
    /// MIME type of a browser download (`text/csv`).
    pub mime: &'static str,
}

/// How a save ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Written.
    Done {
        /// Where, in full (`wrote /home/me/a.csv`, `downloaded a.csv`).
        full: String,
        /// Where, in a few words for the top bar (`wrote a.csv`).
        brief: String,
    },
    /// The user closed the dialog without choosing.
    #[cfg_attr(
        target_arch = "wasm32",
        expect(dead_code, reason = "a browser download has no dialog to cancel")
    )]
    Cancelled,
}

/// A file the user picked: where it came from and its text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Picked {
    /// Path or file name, for the status line.
    pub source: String,
    /// Contents.
    pub text: String,
}

/// How an open request ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Opened {
    /// Picked and read already (native).
    #[cfg_attr(
        target_arch = "wasm32",
        expect(dead_code, reason = "the browser reads files asynchronously")
    )]
    Now(Picked),
    /// The browser's picker is open; the result arrives through [`Platform::poll_opened`].
    #[cfg_attr(
        not(target_arch = "wasm32"),
        expect(dead_code, reason = "only the browser answers later")
    )]
    Later,
    /// The user closed the dialog without choosing.
    #[cfg_attr(
        target_arch = "wasm32",
        expect(dead_code, reason = "the browser does not report a cancelled picker")
    )]
    Cancelled,
}

pub use imp::{HAS_PAGE_ADDRESS, Platform, clear_fragment, startup_fragment};

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use super::{FileKind, Opened, Outcome, Picked, egui};
    use std::path::{Path, PathBuf};
    use std::time::{Duration, Instant};

    /// Whether links can point at this app (a native window has no address).
    pub const HAS_PAGE_ADDRESS: bool = false;

    /// A dialog that returns nothing faster than a person can press Escape was never shown: rfd
    /// answers "nothing chosen" both on cancel and when neither the desktop portal nor zenity is
    /// there (headless sessions, minimal containers).
    const NO_DIALOG_BELOW: Duration = Duration::from_millis(250);

    /// Native side: stateless, the dialogs block until the user has chosen.
    #[derive(Debug, Default)]
    pub struct Platform;

    impl Platform {
        /// Asks where to save `bytes` (suggesting `file_name`) and writes them. Without a file
        /// dialog the file goes into the current directory, under a name not yet taken.
        pub fn save(
            &mut self,
            kind: FileKind,
            file_name: &str,
            bytes: &[u8],
        ) -> Result<Outcome, String> {
            let started = Instant::now();
            let chosen = rfd::FileDialog::new()
                .set_file_name(file_name)
                .add_filter(kind.label, &[kind.extension])
                .save_file();
            match chosen {
                Some(path) => {
                    write(&path, bytes)?;
                    Ok(Outcome::Done {
                        full: format!("wrote {}", path.display()),
                        brief: format!("wrote {}", base_name(&path)),
                    })
                }
                None if started.elapsed() < NO_DIALOG_BELOW => {
                    let path = free_path_in_current_dir(file_name)?;
                    write(&path, bytes)?;
                    Ok(Outcome::Done {
                        full: format!("no file dialog available; wrote {}", path.display()),
                        brief: format!("wrote ./{} (no file dialog)", base_name(&path)),
                    })
                }
                None => Ok(Outcome::Cancelled),
            }
        }

        /// Asks for a file of `kind` and reads it as text.
        pub fn open(&mut self, kind: FileKind, _ctx: &egui::Context) -> Result<Opened, String> {
            let started = Instant::now();
            let chosen = rfd::FileDialog::new()
                .add_filter(kind.label, &[kind.extension])
                .pick_file();
            match chosen {
                Some(path) => {
                    // Bounded: a huge file is refused before it is held in memory.
                    let text = crate::input::read_document(&path)?;
                    Ok(Opened::Now(Picked {
                        source: path.display().to_string(),
                        text,
                    }))
                }
                None if started.elapsed() < NO_DIALOG_BELOW => Err(
                    "no file dialog available on this system (needs the xdg desktop portal or zenity)"
                        .to_owned(),
                ),
                None => Ok(Opened::Cancelled),
            }
        }

        /// A file picked since the last call (never natively: [`Self::open`] answers at once).
        pub fn poll_opened(&mut self) -> Option<Result<Picked, String>> {
            None
        }

        /// Makes `fragment` (`#s1=…`) the address of the page and returns that address; natively
        /// there is no page, so `None`.
        pub fn publish_fragment(&mut self, _fragment: &str) -> Result<Option<String>, String> {
            Ok(None)
        }
    }

    /// The fragment of the address the app was opened with (never natively).
    pub fn startup_fragment() -> Option<String> {
        None
    }

    /// Removes the fragment from the page address (natively there is none).
    pub fn clear_fragment() -> Result<(), String> {
        Ok(())
    }

    fn base_name(path: &Path) -> String {
        path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        )
    }

    fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
        std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))
    }

    /// `file_name` in the current directory, or `stem-2.ext`, `stem-3.ext`, … if it exists.
    fn free_path_in_current_dir(file_name: &str) -> Result<PathBuf, String> {
        let dir = std::env::current_dir()
            .map_err(|e| format!("no file dialog and no current directory: {e}"))?;
        let first = dir.join(file_name);
        if !first.exists() {
            return Ok(first);
        }
        let (stem, ext) = match file_name.rsplit_once('.') {
            Some((s, e)) => (s, format!(".{e}")),
            None => (file_name, String::new()),
        };
        (2..10_000)
            .map(|i| dir.join(format!("{stem}-{i}{ext}")))
            .find(|p| !p.exists())
            .ok_or_else(|| format!("no free file name like {} in {}", file_name, dir.display()))
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use super::{FileKind, Opened, Outcome, Picked, egui};
    use std::cell::RefCell;
    use std::rc::Rc;
    use wasm_bindgen::closure::Closure;
    use wasm_bindgen::{JsCast as _, JsValue};
    use web_sys::js_sys;

    /// Whether links can point at this app (the page has an address).
    pub const HAS_PAGE_ADDRESS: bool = true;

    /// How long a download's object URL stays valid [ms]: long enough for the browser to start
    /// reading it after the click.
    const REVOKE_AFTER_MS: i32 = 60_000;

    type Slot = Rc<RefCell<Option<Result<Picked, String>>>>;

    /// Browser side: an upload's result lands in a shared slot that the app polls each frame.
    #[derive(Debug, Default)]
    pub struct Platform {
        upload: Slot,
    }

    fn js_error(what: &str, e: &JsValue) -> String {
        match e.as_string() {
            Some(s) => format!("{what}: {s}"),
            None => format!("{what}: {e:?}"),
        }
    }

    fn window() -> Result<web_sys::Window, String> {
        web_sys::window().ok_or_else(|| "no browser window".to_owned())
    }

    fn document() -> Result<web_sys::Document, String> {
        window()?
            .document()
            .ok_or_else(|| "no document in the window".to_owned())
    }

    impl Platform {
        /// Offers `bytes` as a download named `file_name` (Blob, object URL, `<a download>`).
        pub fn save(
            &mut self,
            kind: FileKind,
            file_name: &str,
            bytes: &[u8],
        ) -> Result<Outcome, String> {
            let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
            let options = web_sys::BlobPropertyBag::new();
            options.set_type(kind.mime);
            let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)
                .map_err(|e| js_error("cannot create the download", &e))?;
            let url = web_sys::Url::create_object_url_with_blob(&blob)
                .map_err(|e| js_error("cannot create the download", &e))?;
            let anchor: web_sys::HtmlAnchorElement = document()?
                .create_element("a")
                .map_err(|e| js_error("cannot create a link", &e))?
                .dyn_into()
                .map_err(|_| "the created link is not an anchor".to_owned())?;
            anchor.set_href(&url);
            anchor.set_download(file_name);
            anchor.click();
            let revoke = Closure::once_into_js(move || {
                let _ = web_sys::Url::revoke_object_url(&url);
            });
            // If the timer cannot be set the object URL lives until the page closes: harmless.
            let _ = window()?.set_timeout_with_callback_and_timeout_and_arguments_0(
                revoke.unchecked_ref(),
                REVOKE_AFTER_MS,
            );
            Ok(Outcome::Done {
                full: format!("downloaded {file_name}"),
                brief: format!("downloaded {file_name}"),
            })
        }

        /// Opens the browser's file picker (a temporary `<input type=file>`); the text arrives
        /// later through [`Self::poll_opened`], with a repaint of `ctx`.
        pub fn open(&mut self, kind: FileKind, ctx: &egui::Context) -> Result<Opened, String> {
            let input: web_sys::HtmlInputElement = document()?
                .create_element("input")
                .map_err(|e| js_error("cannot create a file input", &e))?
                .dyn_into()
                .map_err(|_| "the created input is not an input element".to_owned())?;
            input.set_type("file");
            input.set_accept(&format!(".{},{}", kind.extension, kind.mime));
            let slot = Rc::clone(&self.upload);
            let ctx = ctx.clone();
            let source = input.clone();
            let on_change = Closure::once_into_js(move |_event: web_sys::Event| {
                let Some(file) = source.files().and_then(|files| files.get(0)) else {
                    return;
                };
                let name = file.name();
                let max = crate::sim::limits::DOCUMENT_BYTES;
                if file.size() > max.max as f64 {
                    let why = max.refusal(file.size() as u64);
                    *slot.borrow_mut() = Some(Err(format!("{name}: {why}")));
                    ctx.request_repaint();
                    return;
                }
                wasm_bindgen_futures::spawn_local(async move {
                    let text = wasm_bindgen_futures::JsFuture::from(file.text()).await;
                    let picked = match text {
                        Ok(v) => v
                            .as_string()
                            .map(|text| Picked {
                                source: name.clone(),
                                text,
                            })
                            .ok_or_else(|| format!("{name} is not text")),
                        Err(e) => Err(js_error(&format!("cannot read {name}"), &e)),
                    };
                    *slot.borrow_mut() = Some(picked);
                    ctx.request_repaint();
                });
            });
            input.set_onchange(Some(on_change.unchecked_ref()));
            input.click();
            Ok(Opened::Later)
        }

        /// The file picked since the last call, if any.
        pub fn poll_opened(&mut self) -> Option<Result<Picked, String>> {
            self.upload.borrow_mut().take()
        }

        /// Replaces the page address's fragment by `fragment` (`#s1=…`) without reloading, and
        /// returns the full address.
        pub fn publish_fragment(&mut self, fragment: &str) -> Result<Option<String>, String> {
            let window = window()?;
            let href = window
                .location()
                .href()
                .map_err(|e| js_error("cannot read the page address", &e))?;
            let base = href.split('#').next().unwrap_or(&href);
            let url = format!("{base}{fragment}");
            window
                .history()
                .map_err(|e| js_error("no page history", &e))?
                .replace_state_with_url(&JsValue::NULL, "", Some(&url))
                .map_err(|e| js_error("cannot set the page address", &e))?;
            Ok(Some(url))
        }
    }

    /// The fragment of the address the page was opened with (`#s1=…`), if it has one.
    pub fn startup_fragment() -> Option<String> {
        let hash = web_sys::window()?.location().hash().ok()?;
        (hash.len() > 1).then_some(hash)
    }

    /// Removes the fragment from the page address without reloading (`history.replaceState`,
    /// so the back button does not bring the link back): once a shared link has been applied,
    /// a reload shows the user's state, not the link's.
    pub fn clear_fragment() -> Result<(), String> {
        let window = window()?;
        let location = window.location();
        let path = location
            .pathname()
            .map_err(|e| js_error("cannot read the page address", &e))?;
        let search = location.search().unwrap_or_default();
        window
            .history()
            .map_err(|e| js_error("no page history", &e))?
            .replace_state_with_url(&JsValue::NULL, "", Some(&format!("{path}{search}")))
            .map_err(|e| js_error("cannot set the page address", &e))
    }
}
