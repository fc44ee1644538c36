//! Code shared by the test targets. It lives in a folder so cargo's test discovery does not
//! take it for a test of its own.

#![allow(dead_code, reason = "each test target uses a different subset")]

pub mod reference;
pub mod world;

/// What the package's own `wobble ARGS` prints, trimmed (another process: another address
/// layout and hasher seed, so equal results are down to the inputs alone).
pub fn wobble_output(args: &[&str]) -> String {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_wobble"))
        .args(args)
        .output()
        .expect("runs wobble");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).trim().to_owned()
}
