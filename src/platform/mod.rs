//! Platform shells. All `cfg(target_arch = "wasm32")` code of the crate lives here.
//!
//! - `web` (wasm32): the wasm-bindgen API the page's JavaScript drives; `web_gpu` its device.
//! - `web_peers` (wasm32): the peer bench's problems for `web/bench/peers.mjs`.
//! - [`headless`] (native): offscreen capture, image comparison, and the command line.

#[cfg(not(target_arch = "wasm32"))]
pub mod cli;
#[cfg(not(target_arch = "wasm32"))]
pub mod headless;
#[cfg(not(target_arch = "wasm32"))]
pub mod live_bytes;
#[cfg(not(target_arch = "wasm32"))]
mod model_native;
#[cfg(not(target_arch = "wasm32"))]
mod peers_native;
#[cfg(not(target_arch = "wasm32"))]
mod pile_native;
#[cfg(not(target_arch = "wasm32"))]
pub mod replay_native;
#[cfg(not(target_arch = "wasm32"))]
mod soak_native;
#[cfg(target_arch = "wasm32")]
mod web;
#[cfg(target_arch = "wasm32")]
mod web_gpu;
#[cfg(target_arch = "wasm32")]
mod web_peers;

/// Entry point of the `wobble` binary; returns the process exit code.
#[cfg(not(target_arch = "wasm32"))]
pub fn run_cli() -> i32 {
    cli::main()
}

/// The binary does nothing on wasm32: the page starts the app through the wasm-bindgen API.
#[cfg(target_arch = "wasm32")]
pub fn run_cli() -> i32 {
    0
}
