//! The release wasm build of the page.

use crate::command;
use crate::setup;
use std::path::Path;
use std::process::Command;

/// Builds `pkg/` (wasm + JS glue) with wasm-pack in release, wasm-opt from npm's binaryen, with
/// SIMD on (`.cargo/config.toml`).
pub fn build(root: &Path) -> Result<(), String> {
    build_into(root, "pkg", false)
}

/// The same build without SIMD into `pkg-scalar/` (own target folder, so neither build
/// invalidates the other's cache), for `cargo xtask bench`.
pub fn build_scalar(root: &Path) -> Result<(), String> {
    build_into(root, "pkg-scalar", true)
}

fn build_into(root: &Path, out_dir: &str, scalar: bool) -> Result<(), String> {
    let mut cmd = Command::new("wasm-pack");
    cmd.current_dir(root)
        .env("PATH", setup::tool_path(root))
        .args([
            "build",
            "--release",
            "--target",
            "web",
            "--out-dir",
            out_dir,
            "--no-typescript",
        ])
        .arg("--no-pack");
    if scalar {
        cmd.env("RUSTFLAGS", "-C target-feature=-simd128")
            .env("CARGO_TARGET_DIR", root.join("target/wasm-scalar"));
    }
    command::run(&mut cmd)?;
    let wasm = root.join(out_dir).join("wobble_bg.wasm");
    let size = std::fs::metadata(&wasm)
        .map_err(|e| format!("{}: {e}", wasm.display()))?
        .len();
    println!(
        "xtask: built {} ({:.1} KiB)",
        wasm.display(),
        size as f64 / 1024.0
    );
    Ok(())
}
