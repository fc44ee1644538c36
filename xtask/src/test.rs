//! `cargo xtask test`: everything CI checks, in order, ending with one summary line.

use crate::command::{self, describe};
use crate::{serve, setup, wasm};
use std::io::{BufRead, BufReader};
use std::process::Command;
use std::time::Instant;

/// Test counts by kind.
#[derive(Default, Debug, PartialEq)]
struct Counts {
    unit: u32,
    integration: u32,
    screenshot: u32,
    doc: u32,
    browser: u32,
    failed: u32,
}

/// Which kind the test binary announced by a cargo `Running`/`Doc-tests` line is.
fn kind_of(line: &str) -> Option<&'static str> {
    let line = line.trim();
    if line.starts_with("Doc-tests") {
        return Some("doc");
    }
    let target = line.strip_prefix("Running ")?;
    Some(match target {
        t if t.starts_with("unittests") => "unit",
        t if t.starts_with("tests/screenshot") => "screenshot",
        _ => "integration",
    })
}

/// `(passed, failed)` from a libtest `test result:` line.
fn result_counts(line: &str) -> Option<(u32, u32)> {
    let rest = line.trim().strip_prefix("test result: ")?;
    let number_before = |word: &str| {
        rest.split(';').find_map(|part| {
            part.trim()
                .strip_suffix(word)
                .and_then(|n| n.trim().rsplit(' ').next()?.parse().ok())
        })
    };
    Some((number_before("passed")?, number_before("failed")?))
}

impl Counts {
    fn add_cargo_output(&mut self, kind: &str, passed: u32, failed: u32) {
        self.failed += failed;
        match kind {
            "unit" => self.unit += passed,
            "screenshot" => self.screenshot += passed,
            "doc" => self.doc += passed,
            _ => self.integration += passed,
        }
    }
}

/// Runs `cmd` with stdout and stderr merged into one pipe (so cargo's "Running" lines on
/// stderr stay in order with the results on stdout), echoing each line to `on_line`.
fn run_streaming(mut cmd: Command, mut on_line: impl FnMut(&str)) -> Result<(), String> {
    let shown = describe(&cmd);
    let (reader, writer) = std::io::pipe().map_err(|e| format!("cannot make a pipe: {e}"))?;
    let writer_for_stderr = writer
        .try_clone()
        .map_err(|e| format!("cannot make a pipe: {e}"))?;
    cmd.stdout(writer).stderr(writer_for_stderr);
    let mut child = cmd
        .spawn()
        .map_err(|e| format!("cannot start `{shown}`: {e}"))?;
    // The Command holds the pipe's write ends; dropping it lets the reader see end-of-file.
    drop(cmd);
    for line in BufReader::new(reader).lines().map_while(Result::ok) {
        println!("{line}");
        on_line(&line);
    }
    let status = child.wait().map_err(|e| format!("`{shown}`: {e}"))?;
    match status.success() {
        true => Ok(()),
        false => Err(format!("`{shown}` failed ({status})")),
    }
}

fn cargo_tests(counts: &mut Counts, update_references: bool) -> Result<(), String> {
    let mut cmd = command::cargo();
    // Every test binary runs even after one fails, so one run shows every failure.
    cmd.args([
        "test",
        "--profile",
        crate::TEST_PROFILE,
        "--workspace",
        "--no-fail-fast",
        "--color",
        "never",
    ]);
    if update_references {
        cmd.env("WOBBLE_UPDATE_REFERENCES", "1");
    }
    cmd.env("XDG_RUNTIME_DIR", runtime_dir()?);
    let mut kind = "unit";
    run_streaming(cmd, |line| {
        if let Some(k) = kind_of(line) {
            kind = k;
        } else if let Some((passed, failed)) = result_counts(line) {
            counts.add_cargo_output(kind, passed, failed);
        }
    })
}

fn runtime_dir() -> Result<String, String> {
    // wgpu's Vulkan loader warns without one; a private dir keeps the test output clean.
    let dir = std::env::temp_dir().join("wobble-xdg-runtime");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let _ = std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700));
    }
    Ok(dir.display().to_string())
}

fn browser_tests(counts: &mut Counts) -> Result<(), String> {
    let root = crate::repo_root();
    let server = serve::start(&root, std::net::Ipv4Addr::LOCALHOST.into(), 0)?;
    let mut cmd = Command::new("node");
    cmd.current_dir(root.join("web"))
        .args(["--test", "--test-reporter=tap", "tests/"])
        .env("WOBBLE_URL", format!("http://127.0.0.1:{}/", server.port))
        .env(
            "WOBBLE_BIN",
            crate::native_binary(&root, crate::TEST_PROFILE),
        )
        .env("WOBBLE_OUT", root.join("target/browser"))
        .env("WOBBLE_REFERENCE_DIR", root.join("tests/reference"))
        .env("XDG_RUNTIME_DIR", runtime_dir()?);
    let (mut pass, mut fail) = (0, 0);
    let result = run_streaming(cmd, |line| {
        if let Some(n) = line
            .strip_prefix("# pass ")
            .and_then(|n| n.trim().parse().ok())
        {
            pass = n;
        }
        if let Some(n) = line
            .strip_prefix("# fail ")
            .and_then(|n| n.trim().parse().ok())
        {
            fail = n;
        }
    });
    counts.browser += pass;
    counts.failed += fail;
    result
}

/// Runs every check; fails if any fails, after running all that can run.
pub fn run(update_references: bool) -> Result<(), String> {
    let started = Instant::now();
    let root = crate::repo_root();
    setup::ensure_system_packages()?;
    setup::ensure_wasm_tools(&root)?;

    let mut failures: Vec<String> = Vec::new();
    // Each step runs just before it is reported: the time since the last report is its own.
    let mut mark = Instant::now();
    let mut step = |name: &str, result: Result<(), String>| {
        println!(
            "xtask: {name}: {} ({:.0} s)",
            if result.is_ok() { "ok" } else { "FAILED" },
            mark.elapsed().as_secs_f64()
        );
        mark = Instant::now();
        if let Err(e) = result {
            failures.push(format!("{name}: {e}"));
        }
    };
    let cargo = |args: &[&str]| command::run(command::cargo().args(args));
    step("fmt", cargo(&["fmt", "--all", "--", "--check"]));
    step(
        "clippy native",
        cargo(&[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ]),
    );
    step(
        "clippy wasm32",
        cargo(&[
            "clippy",
            "-p",
            "wobble",
            "--lib",
            "--target",
            "wasm32-unknown-unknown",
            "--",
            "-D",
            "warnings",
        ]),
    );
    step(
        "clippy wasm32 webgl",
        cargo(&[
            "clippy",
            "-p",
            "wobble",
            "--lib",
            "--target",
            "wasm32-unknown-unknown",
            "--features",
            "webgl",
            "--",
            "-D",
            "warnings",
        ]),
    );
    let mut counts = Counts::default();
    step("cargo test", cargo_tests(&mut counts, update_references));
    step(
        "native binary",
        cargo(&["build", "--profile", crate::TEST_PROFILE, "-p", "wobble"]),
    );
    let wasm_result = wasm::build(&root);
    let wasm_ok = wasm_result.is_ok();
    step("wasm build", wasm_result);
    match wasm_ok {
        true => step("browser tests", browser_tests(&mut counts)),
        false => step(
            "browser tests",
            Err("not run: the wasm build failed".into()),
        ),
    }

    let c = &counts;
    let total = c.unit + c.integration + c.screenshot + c.doc + c.browser;
    let verdict = if failures.is_empty() && c.failed == 0 {
        "PASSED"
    } else {
        "FAILED"
    };
    println!(
        "wobble test {verdict}: {total} tests passed ({} unit, {} integration, {} screenshot, {} doc, {} browser), \
         {} failed, {} failed steps, {:.0} s",
        c.unit,
        c.integration,
        c.screenshot,
        c.doc,
        c.browser,
        c.failed,
        failures.len(),
        started.elapsed().as_secs_f64()
    );
    match failures.is_empty() {
        true => Ok(()),
        false => Err(failures.join("\n")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_lines_are_classified() {
        assert_eq!(
            kind_of("     Running unittests src/lib.rs (target/x)"),
            Some("unit")
        );
        assert_eq!(
            kind_of("     Running tests/screenshots.rs (target/x)"),
            Some("screenshot")
        );
        assert_eq!(
            kind_of("     Running tests/physics_cloth.rs (target/x)"),
            Some("integration")
        );
        assert_eq!(kind_of("   Doc-tests wobble"), Some("doc"));
        assert_eq!(kind_of("test foo ... ok"), None);
    }

    #[test]
    fn result_lines_give_passed_and_failed() {
        let line = "test result: ok. 12 passed; 1 failed; 0 ignored; 0 measured; 0 filtered out; finished in 0.01s";
        assert_eq!(result_counts(line), Some((12, 1)));
        assert_eq!(result_counts("running 3 tests"), None);
    }
}
