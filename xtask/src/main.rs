//! `cargo xtask`: the project's commands. `play` builds the page and serves it; `test` runs
//! every check CI runs. Both install what they need when it is missing.

mod command;
mod fuzz;
mod serve;
mod setup;
mod test;
mod wasm;

use std::net::{IpAddr, Ipv4Addr};
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <command>
  play [--port N] [--host IP] [--no-build]
                                 build the wasm (release) and serve the page on 127.0.0.1
  test [--update-references]     install what is missing, then fmt, clippy (native + wasm32),
                                 cargo test, the wasm build and the browser tests
  serve [--port N] [--host IP]   serve the page (index.html, web/, pkg/, assets/, examples/)
                                 without building
  fuzz [--minutes N] [--target T]
                                 libFuzzer on the fuzz/ targets (installs nightly and
                                 cargo-fuzz when missing; default 10 minutes in all)
  soak [--seconds S]             every built-in scene for S simulated seconds (default one
                                 hour) headless, physics only, into docs/soak.md
  lab [--quick]                  run the physics accuracy lab into docs/lab
  bench [--springs-only] [--pile-only]
                                 the criterion benchmarks, then spring evaluations per second
                                 native and in node's wasm with and without SIMD (docs/springs.md)
                                 and the jelly pens native and in node's wasm (docs/pile.md);
                                 a flag runs that part alone
  peers [--sizes 32,64,128]      Wobble next to Bullet (ammo.js) in node, Chromium and native
                                 into docs/peers.md (about 10 minutes)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| args.iter().any(|a| a == name);
    let checked = args
        .first()
        .map_or(Ok(()), |command| check_flags(command, &args[1..]));
    let result = match (args.first().map(String::as_str), listen_address(&args)) {
        _ if checked.is_err() => checked,
        (_, Err(e)) => Err(e),
        (Some("play"), Ok((host, port))) => play(host, port, flag("--no-build")),
        (Some("serve"), Ok((host, port))) => serve::serve_forever(&repo_root(), host, port),
        (Some("test"), _) => test::run(flag("--update-references")),
        (Some("lab"), _) => lab(flag("--quick")),
        (Some("peers"), _) => peers(option_value(&args, "--sizes").unwrap_or("32,64,128")),
        (Some("bench"), _) => bench(flag("--springs-only"), flag("--pile-only")),
        (Some("soak"), _) => soak(option_value(&args, "--seconds").unwrap_or("3600")),
        (Some("fuzz"), _) => match option_value(&args, "--minutes").map(str::parse::<f64>) {
            None => fuzz::run(10.0, option_value(&args, "--target")),
            Some(Ok(m)) => fuzz::run(m, option_value(&args, "--target")),
            Some(Err(_)) => Err("--minutes must be a number".into()),
        },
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

/// The cargo profile the test command builds natively: release without LTO (Cargo.toml).
const TEST_PROFILE: &str = "ci";

/// The `wobble` binary of `profile` (`release`, or the test command's), in `CARGO_TARGET_DIR`
/// when that is set.
fn native_binary(root: &std::path::Path, profile: &str) -> String {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    target.join(profile).join("wobble").display().to_string()
}

/// Criterion, then the spring-rate bench of `web/bench/springs.mjs` over native and both wasm
/// builds, then the pens of `web/bench/pile.mjs`; `--springs-only` or `--pile-only` runs one.
fn bench(springs_only: bool, pile_only: bool) -> Result<(), String> {
    let root = repo_root();
    if !(springs_only || pile_only) {
        command::run(command::cargo().args(["bench", "-p", "wobble"]))?;
    }
    setup::ensure_wasm_tools(&root)?;
    setup::ensure_npm(&root)?;
    wasm::build(&root)?;
    if !pile_only {
        wasm::build_scalar(&root)?;
    }
    command::run(command::cargo().args(["build", "--release", "-p", "wobble", "--bin", "wobble"]))?;
    let native = native_binary(&root, "release");
    let scripts = [
        ("web/bench/springs.mjs", "docs/springs.md", !pile_only),
        ("web/bench/pile.mjs", "docs/pile.md", !springs_only),
    ];
    for (script, out, wanted) in scripts {
        if wanted {
            let mut node = std::process::Command::new("node");
            node.current_dir(&root)
                .args([script, "--native", &native, "--out", out]);
            command::run(&mut node)?;
        }
    }
    Ok(())
}

/// Builds the release wasm and native binary, serves the repository and runs the node harness.
fn peers(sizes: &str) -> Result<(), String> {
    let root = repo_root();
    setup::ensure_system_packages()?;
    setup::ensure_wasm_tools(&root)?;
    setup::ensure_npm(&root)?;
    wasm::build(&root)?;
    command::run(command::cargo().args(["build", "--release", "-p", "wobble", "--bin", "wobble"]))?;
    let server = serve::start(&root, IpAddr::V4(Ipv4Addr::LOCALHOST), 0)?;
    let mut node = std::process::Command::new("node");
    node.current_dir(&root).args([
        "web/bench/run.mjs",
        "--native",
        &native_binary(&root, "release"),
        "--url",
        &format!("http://127.0.0.1:{}/", server.port),
        "--out",
        "docs/peers.md",
        "--sizes",
        sizes,
    ]);
    command::run(&mut node)
}

/// Each command's flags that take a value, then its switches.
const COMMAND_FLAGS: &[(&str, &[&str], &[&str])] = &[
    ("play", &["--port", "--host"], &["--no-build"]),
    ("serve", &["--port", "--host"], &[]),
    ("test", &[], &["--update-references"]),
    ("lab", &[], &["--quick"]),
    ("bench", &[], &["--springs-only", "--pile-only"]),
    ("peers", &["--sizes"], &[]),
    ("fuzz", &["--minutes", "--target"], &[]),
    ("soak", &["--seconds"], &[]),
];

/// An unknown, repeated or valueless flag is an error (a typo must not start a server).
fn check_flags(command: &str, args: &[String]) -> Result<(), String> {
    let Some((_, valued, switches)) = COMMAND_FLAGS.iter().find(|(c, _, _)| *c == command) else {
        return Ok(()); // help and unknown commands are answered below
    };
    let mut seen: Vec<&str> = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        if seen.contains(&arg.as_str()) {
            return Err(format!("{command}: {arg} is given twice"));
        }
        seen.push(arg);
        if valued.contains(&arg.as_str()) {
            match rest.next() {
                Some(v) if !v.starts_with("--") => {}
                _ => return Err(format!("{command}: {arg} needs a value")),
            }
        } else if !switches.contains(&arg.as_str()) {
            let known: Vec<&str> = valued.iter().chain(switches.iter()).copied().collect();
            return Err(format!(
                "{command}: unknown argument `{arg}` (its flags: {})\n{USAGE}",
                known.join(" ")
            ));
        }
    }
    Ok(())
}

/// `--host` (default 127.0.0.1) and `--port` (default 8000).
fn listen_address(args: &[String]) -> Result<(IpAddr, u16), String> {
    let host = match option_value(args, "--host").map(str::parse::<IpAddr>) {
        None => IpAddr::V4(Ipv4Addr::LOCALHOST),
        Some(Ok(h)) => h,
        Some(Err(_)) => {
            return Err("--host must be an IP address, e.g. 127.0.0.1 or 0.0.0.0".into())
        }
    };
    let port = match option_value(args, "--port").map(str::parse::<u16>) {
        None => 8000,
        Some(Ok(p)) => p,
        Some(Err(_)) => return Err("--port must be a number in 0..=65535".into()),
    };
    Ok((host, port))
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

fn play(host: IpAddr, port: u16, no_build: bool) -> Result<(), String> {
    let root = repo_root();
    if !no_build {
        setup::ensure_wasm_tools(&root)?;
        wasm::build(&root)?;
    }
    serve::serve_forever(&root, host, port)
}

/// `wobble soak` on every built-in scene; the table goes to docs/soak.md as well.
fn soak(seconds: &str) -> Result<(), String> {
    let root = repo_root();
    command::run(command::cargo().args(["build", "--release", "-p", "wobble", "--bin", "wobble"]))?;
    let mut cmd = std::process::Command::new(native_binary(&root, "release"));
    cmd.args(["soak", "--scene", "all", "--seconds", seconds]);
    let out = cmd
        .output()
        .map_err(|e| format!("cannot start `{}`: {e}", command::describe(&cmd)))?;
    let table = String::from_utf8_lossy(&out.stdout);
    print!("{table}");
    eprint!("{}", String::from_utf8_lossy(&out.stderr));
    let doc = format!(
        "# Soak\n\nEvery built-in scene run headless for {seconds} simulated seconds without input \
         (`cargo xtask soak --seconds {seconds}`; `cargo test --test soak` runs one minute each). \
         Energy is the bodies' kinetic, spring and gravitational energy; its bound is the start \
         plus 1 % of its size plus 1 J. Live bytes are what the scene's thread holds.\n\n{table}"
    );
    std::fs::write(root.join("docs/soak.md"), doc).map_err(|e| format!("docs/soak.md: {e}"))?;
    match out.status.success() {
        true => Ok(()),
        false => Err(format!("the soak failed ({})", out.status)),
    }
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

#[cfg(test)]
mod flag_tests {
    use super::check_flags;

    fn check(command: &str, args: &[&str]) -> Result<(), String> {
        let args: Vec<String> = args.iter().map(|a| a.to_string()).collect();
        check_flags(command, &args)
    }

    #[test]
    fn typos_and_missing_values_do_not_start_a_server() {
        assert!(check("serve", &["--port", "9000", "--host", "0.0.0.0"]).is_ok());
        assert!(check("play", &["--no-build"]).is_ok());
        for (command, args, expected) in [
            ("serve", &["--bogus"][..], "unknown argument `--bogus`"),
            ("serve", &["--help"][..], "unknown argument `--help`"),
            ("serve", &["--port"][..], "--port needs a value"),
            (
                "serve",
                &["--host", "--port", "1"][..],
                "--host needs a value",
            ),
            (
                "serve",
                &["--port", "1", "--port", "2"][..],
                "--port is given twice",
            ),
            ("play", &["--no-build", "--bogus"][..], "unknown argument"),
        ] {
            let err = check(command, args).expect_err(expected);
            assert!(err.contains(expected), "{err}");
        }
    }
}
