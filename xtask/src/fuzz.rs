//! `cargo xtask fuzz --minutes N [--target NAME]`: libFuzzer (cargo-fuzz, on nightly) on each
//! target in `fuzz/`, for an equal share of the minutes. Nightly and cargo-fuzz are installed
//! here when missing, never by the test command (which replays the corpus on stable).

use crate::command::{self, describe};
use crate::setup;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

/// The targets, as named in `fuzz/Cargo.toml`.
pub const TARGETS: [&str; 5] = [
    "scene_json",
    "scene_structured",
    "soft_body_soup",
    "replay",
    "gltf",
];
const CARGO_FUZZ_VERSION: &str = "0.13.2";

fn nightly() -> Command {
    let mut cmd = Command::new("rustup");
    cmd.current_dir(crate::repo_root()).args(["run", "nightly"]);
    cmd
}

fn ensure_tools() -> Result<(), String> {
    if command::output(nightly().args(["rustc", "--version"])).is_none() {
        command::run(Command::new("rustup").args([
            "toolchain",
            "install",
            "nightly",
            "--profile",
            "minimal",
        ]))?;
    }
    let fuzz = command::output(Command::new("cargo-fuzz").arg("--version"));
    if !fuzz.is_some_and(|v| v.contains(CARGO_FUZZ_VERSION)) {
        setup::cargo_install("cargo-fuzz", CARGO_FUZZ_VERSION)?;
    }
    Ok(())
}

/// What one target's run reported.
struct Run {
    target: &'static str,
    executions: u64,
    corpus: usize,
    outcome: Result<(), String>,
}

fn fuzz_one(root: &Path, target: &'static str, seconds: u64) -> Result<Run, String> {
    let work = root.join("target/fuzz-corpus").join(target);
    let artifacts = root.join("target/fuzz-artifacts").join(target);
    for dir in [&work, &artifacts] {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let mut cmd = nightly();
    cmd.args(["cargo", "fuzz", "run", "--sanitizer", "none", "--release"])
        .args(["--features", "libfuzzer", target])
        .arg(&work)
        .arg(root.join("fuzz/corpus").join(target))
        .arg("--")
        .arg(format!("-max_total_time={seconds}"))
        // An input that takes over a second is a hang.
        .arg("-timeout=1")
        .arg("-rss_limit_mb=4096")
        .arg("-print_final_stats=1")
        .arg(format!("-artifact_prefix={}/", artifacts.display()))
        .stderr(Stdio::piped());
    let shown = describe(&cmd);
    println!("xtask: {shown}");
    let mut child = cmd
        .spawn()
        .map_err(|e| format!("cannot start `{shown}`: {e}"))?;
    let mut executions = 0;
    if let Some(stderr) = child.stderr.take() {
        for line in BufReader::new(stderr).lines().map_while(Result::ok) {
            eprintln!("{line}");
            if let Some(n) = line.strip_prefix("stat::number_of_executed_units:") {
                executions = n.trim().parse().unwrap_or(executions);
            }
        }
    }
    let status = child.wait().map_err(|e| format!("`{shown}`: {e}"))?;
    let corpus = std::fs::read_dir(&work).map_or(0, |d| d.count());
    let outcome = match status.success() {
        true => Ok(()),
        false => Err(format!(
            "{target} failed ({status}); the input is in {}",
            artifacts.display()
        )),
    };
    Ok(Run {
        target,
        executions,
        corpus,
        outcome,
    })
}

/// Fuzzes every target (or `only`) for `minutes` in all; fails if any target found a problem.
pub fn run(minutes: f64, only: Option<&str>) -> Result<(), String> {
    if !(minutes.is_finite() && minutes > 0.0 && minutes <= 24.0 * 60.0) {
        return Err(format!("--minutes {minutes} must be in (0, 1440]"));
    }
    let targets: Vec<&'static str> = match only {
        None => TARGETS.to_vec(),
        Some(name) => match TARGETS.iter().find(|t| **t == name) {
            Some(t) => vec![*t],
            None => {
                return Err(format!(
                    "unknown fuzz target `{name}`; targets: {TARGETS:?}"
                ))
            }
        },
    };
    ensure_tools()?;
    let root = crate::repo_root();
    let seconds = ((minutes * 60.0) / targets.len() as f64).ceil().max(1.0) as u64;
    let mut runs = Vec::new();
    for target in targets {
        runs.push(fuzz_one(&root, target, seconds)?);
    }
    println!("\n| target | seconds | executions | corpus (seeds + found) | result |");
    println!("|---|---:|---:|---:|---|");
    for r in &runs {
        let result = r
            .outcome
            .as_ref()
            .map_or_else(|e| e.clone(), |()| "ok".into());
        println!(
            "| {} | {seconds} | {} | {} | {result} |",
            r.target, r.executions, r.corpus
        );
    }
    let failed: Vec<String> = runs.into_iter().filter_map(|r| r.outcome.err()).collect();
    match failed.is_empty() {
        true => Ok(()),
        false => Err(failed.join("\n")),
    }
}
