//! `cargo xtask`: the project's commands. `play` builds the page and serves it; `test` runs
//! every check CI runs. Both install what they need when it is missing.

mod command;
mod serve;
mod setup;
mod test;
mod wasm;

use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <command>
  play [--port N] [--no-build]   build the wasm (release) and serve the page on 127.0.0.1
  test [--update-references]     install what is missing, then fmt, clippy (native + wasm32),
                                 cargo test, the wasm build and the browser tests
  serve [--port N]               serve the repository root without building
  lab [--quick]                  run the physics accuracy lab into docs/lab
  bench                          run the criterion benchmarks";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| args.iter().any(|a| a == name);
    let port = match option_value(&args, "--port").map(|p| p.parse::<u16>()) {
        None => Ok(8000),
        Some(Ok(p)) => Ok(p),
        Some(Err(_)) => Err("--port must be a number in 0..=65535".to_owned()),
    };
    let result = match (args.first().map(String::as_str), port) {
        (_, Err(e)) => Err(e),
        (Some("play"), Ok(port)) => play(port, flag("--no-build")),
        (Some("serve"), Ok(port)) => serve::serve_forever(&repo_root(), port),
        (Some("test"), _) => test::run(flag("--update-references")),
        (Some("lab"), _) => lab(flag("--quick")),
        (Some("bench"), _) => command::run(command::cargo().args(["bench", "-p", "wobble"])),
        (Some("help" | "--help" | "-h") | None, _) => {
            println!("{USAGE}");
            Ok(())
        }
        (Some(other), _) => Err(format!("unknown command `{other}`\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

fn option_value<'a>(args: &'a [String], name: &str) -> Option<&'a str> {
    let at = args.iter().position(|a| a == name)?;
    args.get(at + 1).map(String::as_str)
}

/// The workspace root (xtask lives one level below it).
pub fn repo_root() -> PathBuf {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    manifest.parent().map(PathBuf::from).unwrap_or(manifest)
}

fn play(port: u16, no_build: bool) -> Result<(), String> {
    let root = repo_root();
    if !no_build {
        setup::ensure_wasm_tools(&root)?;
        wasm::build(&root)?;
    }
    serve::serve_forever(&root, port)
}

fn lab(quick: bool) -> Result<(), String> {
    let mut cmd = command::cargo();
    cmd.args([
        "run",
        "--release",
        "-p",
        "wobble",
        "--",
        "lab",
        "--out",
        "docs/lab",
    ]);
    if quick {
        cmd.arg("--quick");
    }
    command::run(&mut cmd)
}
