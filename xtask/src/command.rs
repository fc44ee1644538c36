//! Running child processes with readable failures.

use std::process::Command;

/// `cargo`, the same one that runs xtask.
pub fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(crate::repo_root());
    cmd
}

/// Describes a command for messages.
pub fn describe(cmd: &Command) -> String {
    let args: Vec<String> = cmd
        .get_args()
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    format!("{} {}", cmd.get_program().to_string_lossy(), args.join(" "))
}

/// Runs `cmd` with inherited output; a non-zero exit is an error naming it.
pub fn run(cmd: &mut Command) -> Result<(), String> {
    let status = cmd
        .status()
        .map_err(|e| format!("cannot start `{}`: {e}", describe(cmd)))?;
    match status.success() {
        true => Ok(()),
        false => Err(format!("`{}` failed ({status})", describe(cmd))),
    }
}

/// Runs `cmd` and returns its stdout, or None when it cannot start or fails.
pub fn output(cmd: &mut Command) -> Option<String> {
    let out = cmd.output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Whether `program` runs at all (found on PATH).
pub fn exists(program: &str) -> bool {
    Command::new(program).arg("--version").output().is_ok()
}
