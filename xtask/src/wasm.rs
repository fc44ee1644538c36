//! The release wasm build of the page.

use crate::command;
use crate::setup;
use std::path::Path;
use std::process::Command;

/// Builds the page's two wasm packages with wasm-pack in release, wasm-opt from npm's binaryen,
/// SIMD on (`.cargo/config.toml`): `pkg/` (WebGPU) and `pkg-gl/` (the WebGL2 fallback, feature
/// `webgl`, its own target folder so neither build invalidates the other's cache).
pub fn build(root: &Path) -> Result<(), String> {
    build_into(root, "pkg", Flavour::WebGpu)?;
    build_into(root, "pkg-gl", Flavour::WebGl)
}

/// The same build without SIMD into `pkg-scalar/` (own target folder, so neither build
/// invalidates the other's cache), for `cargo xtask bench`.
pub fn build_scalar(root: &Path) -> Result<(), String> {
    build_into(root, "pkg-scalar", Flavour::Scalar)
}

#[derive(Clone, Copy, PartialEq)]
enum Flavour {
    WebGpu,
    WebGl,
    Scalar,
}

fn build_into(root: &Path, out_dir: &str, flavour: Flavour) -> Result<(), String> {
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
    match flavour {
        Flavour::WebGpu => {}
        Flavour::WebGl => {
            cmd.env("CARGO_TARGET_DIR", root.join("target/wasm-gl"))
                .args(["--", "--features", "webgl"]);
        }
        Flavour::Scalar => {
            cmd.env("RUSTFLAGS", "-C target-feature=-simd128")
                .env("CARGO_TARGET_DIR", root.join("target/wasm-scalar"));
        }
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
