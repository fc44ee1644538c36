//! The release wasm build of the page.

use crate::command;
use crate::setup;
use std::path::Path;
use std::process::Command;

/// Builds `pkg/` (wasm + JS glue) with wasm-pack in release, wasm-opt from npm's binaryen.
pub fn build(root: &Path) -> Result<(), String> {
    let mut cmd = Command::new("wasm-pack");
    cmd.current_dir(root)
        .env("PATH", setup::tool_path(root))
        .args([
            "build",
            "--release",
            "--target",
            "web",
            "--out-dir",
            "pkg",
            "--no-typescript",
        ])
        .arg("--no-pack");
    command::run(&mut cmd)?;
    let wasm = root.join("pkg/wobble_bg.wasm");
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
