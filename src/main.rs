//! `rkhs-mrac` entry point: the only place that knows about native vs. web.
//!
//! Native: with no arguments (or `app`) it opens the visualiser (`launch_native.rs`); otherwise it
//! is the command line (`rkhs-mrac --help`). WASI (`wasm32-wasip1`, `target_os = "wasi"`): the
//! command line, built with `--no-default-features` (scripts/bench-wasm.sh runs it under node).
//! Web (`wasm32-unknown-unknown`, `target_os = "unknown"`): `trunk` builds this binary and starts
//! the app in the page's canvas (`launch_web.rs`).

#![warn(clippy::unwrap_used, clippy::expect_used)]

#[cfg(all(not(target_arch = "wasm32"), feature = "app"))]
mod launch_native;
#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
mod launch_web;

#[cfg(not(all(target_arch = "wasm32", target_os = "unknown")))]
fn main() {
    std::process::exit(rkhs_mrac::cli::main(std::env::args_os(), launch_app));
}

/// Opens the native window with the options the command line parsed.
#[cfg(all(not(target_arch = "wasm32"), feature = "app"))]
fn launch_app(options: &rkhs_mrac::cli::AppArgs) -> i32 {
    launch_native::run(options)
}

/// The headless builds (without the `app` feature, and on WASI) have no window to open.
#[cfg(all(
    not(all(target_arch = "wasm32", target_os = "unknown")),
    any(target_arch = "wasm32", not(feature = "app"))
))]
fn launch_app(_options: &rkhs_mrac::cli::AppArgs) -> i32 {
    rkhs_mrac::cli::output::note(
        "error: this build has no visualiser (feature `app` is off); see 'rkhs-mrac --help'",
    );
    rkhs_mrac::cli::EXIT_USAGE
}

#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
fn main() {
    launch_web::start();
}
