//! Installs what the commands need when it is missing: apt packages, the wasm target,
//! cargo tools pinned to the versions the build needs, and npm packages from the lock file.

use crate::command::{self, describe};
use std::path::Path;
use std::process::Command;

/// wasm-pack is pinned so every machine builds the page the same way.
const WASM_PACK_VERSION: &str = "0.15.1";

/// Debian packages: lavapipe (Vulkan on the CPU) and EGL for native wgpu; Chromium for the
/// browser tests. No -dev packages: wgpu loads Vulkan and EGL at run time.
const APT_PACKAGES: &[&str] = &[
    "mesa-vulkan-drivers",
    "libegl1",
    "libegl-mesa0",
    "libgles2",
    "libgl1-mesa-dri",
    "chromium",
];

/// PATH with the project's npm tools first, so wasm-pack finds npm's wasm-opt (binaryen 132)
/// and never Debian's binaryen 108, whose output breaks at start-up.
pub fn tool_path(root: &Path) -> String {
    let npm_bin = root.join("web/node_modules/.bin");
    let cargo_bin = std::env::var("CARGO_HOME")
        .map(|h| Path::new(&h).join("bin"))
        .unwrap_or_else(|_| {
            Path::new(&std::env::var("HOME").unwrap_or_default()).join(".cargo/bin")
        });
    let rest = std::env::var("PATH").unwrap_or_default();
    format!("{}:{}:{rest}", npm_bin.display(), cargo_bin.display())
}

fn apt_missing() -> Vec<&'static str> {
    APT_PACKAGES
        .iter()
        .copied()
        .filter(|pkg| {
            let status =
                command::output(Command::new("dpkg-query").args(["-W", "-f=${Status}", pkg]));
            !status.is_some_and(|s| s.contains("install ok installed"))
        })
        .collect()
}

fn privileged(program: &str) -> Command {
    let is_root = command::output(Command::new("id").arg("-u")).is_some_and(|u| u.trim() == "0");
    match is_root {
        true => Command::new(program),
        false => {
            let mut cmd = Command::new("sudo");
            cmd.arg(program);
            cmd
        }
    }
}

/// Debian packages for native rendering and the browser tests, and Node.js when absent.
pub fn ensure_system_packages() -> Result<(), String> {
    let mut missing = apt_missing();
    if !command::exists("npm") {
        missing.extend(["nodejs", "npm"]);
    }
    if missing.is_empty() {
        return Ok(());
    }
    println!("xtask: installing apt packages: {}", missing.join(" "));
    command::run(privileged("apt-get").args(["update", "-qq"]))?;
    command::run(
        privileged("apt-get")
            .env("DEBIAN_FRONTEND", "noninteractive")
            .args(["install", "-y", "-qq", "--no-install-recommends"])
            .args(&missing),
    )
}

/// The version of `package` recorded in Cargo.lock.
fn locked_version(root: &Path, package: &str) -> Result<String, String> {
    let lock_path = root.join("Cargo.lock");
    let lock =
        std::fs::read_to_string(&lock_path).map_err(|e| format!("{}: {e}", lock_path.display()))?;
    let header = format!("name = \"{package}\"\nversion = \"");
    let start = lock
        .find(&header)
        .ok_or_else(|| format!("Cargo.lock has no package {package}"))?;
    let rest = &lock[start + header.len()..];
    rest.split('"')
        .next()
        .map(str::to_owned)
        .ok_or_else(|| "Cargo.lock is malformed".into())
}

fn installed_version(root: &Path, program: &str) -> Option<String> {
    let out = command::output(
        Command::new(program)
            .env("PATH", tool_path(root))
            .arg("--version"),
    )?;
    out.split_whitespace().nth(1).map(str::to_owned)
}

pub(crate) fn cargo_install(crate_name: &str, version: &str) -> Result<(), String> {
    println!("xtask: installing {crate_name} {version} from crates.io");
    // No --locked: one of wasm-bindgen-cli's locked dependencies is not served here.
    let mut cmd = command::cargo();
    cmd.args(["install", crate_name, "--version", version, "--force"]);
    command::run(&mut cmd).map_err(|e| format!("{e} (while running {})", describe(&cmd)))
}

/// Everything the wasm build needs: the target, wasm-bindgen at the locked version (so
/// wasm-pack never downloads one), wasm-pack, and the npm packages (wasm-opt).
pub fn ensure_wasm_tools(root: &Path) -> Result<(), String> {
    let targets = command::output(Command::new("rustup").args(["target", "list", "--installed"]));
    if !targets.is_some_and(|t| t.lines().any(|l| l.trim() == "wasm32-unknown-unknown")) {
        command::run(Command::new("rustup").args(["target", "add", "wasm32-unknown-unknown"]))?;
    }
    let bindgen = locked_version(root, "wasm-bindgen")?;
    if installed_version(root, "wasm-bindgen").as_deref() != Some(bindgen.as_str()) {
        cargo_install("wasm-bindgen-cli", &bindgen)?;
    }
    if installed_version(root, "wasm-pack").as_deref() != Some(WASM_PACK_VERSION) {
        cargo_install("wasm-pack", WASM_PACK_VERSION)?;
    }
    ensure_npm(root)
}

/// `npm ci` in web/ when node_modules is missing or older than the lock file.
pub fn ensure_npm(root: &Path) -> Result<(), String> {
    let web = root.join("web");
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let lock = modified(&web.join("package-lock.json"));
    let installed = modified(&web.join("node_modules/.package-lock.json"));
    if installed.is_some() && installed >= lock {
        return Ok(());
    }
    if !command::exists("npm") {
        ensure_system_packages()?;
    }
    command::run(
        Command::new("npm")
            .current_dir(&web)
            .args(["ci", "--no-audit", "--no-fund"]),
    )
}
