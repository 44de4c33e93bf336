//! rkhs-mrac: a quadcopter flight-control simulator with robust MRAC and an RKHS adaptive term.
//!
//! [`sim`] is the headless core (usable as a library on its own).

pub mod sim;
#[cfg(not(target_arch = "wasm32"))]
pub mod batch;
#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(feature = "app")]
pub mod render;
