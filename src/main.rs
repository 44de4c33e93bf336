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
    let args: Vec<String> = std::env::args().skip(1).collect();
    let wants_app = args.is_empty() || args[0] == "app";
    #[cfg(feature = "app")]
    if wants_app {
        std::process::exit(launch_native::run(&args[args.len().min(1)..]));
    }
    #[cfg(not(feature = "app"))]
    if wants_app {
        eprintln!("this build has no visualiser (feature `app` is off); see `rkhs-mrac --help`");
        std::process::exit(2);
    }
    std::process::exit(rkhs_mrac::cli::main(args));
}

#[cfg(all(target_arch = "wasm32", target_os = "unknown"))]
fn main() {
    launch_web::start();
}
