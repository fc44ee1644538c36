//! The fuzz checks on stable, inside `cargo test`: every committed corpus and regression input,
//! then a fixed-seed random budget per target (mutated corpus files for the two text formats,
//! raw bytes for the structure-aware targets). `cargo xtask fuzz --minutes N` runs libFuzzer.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use wobble_fuzz::Outcome;

type Check = fn(&[u8]) -> Outcome;

fn inputs(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["corpus", "regressions"] {
        let Ok(entries) = std::fs::read_dir(root.join(dir).join(target)) else {
            continue;
        };
        for entry in entries.flatten() {
            let path = entry.path();
            let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            files.push((path, bytes));
        }
    }
    files.sort();
    files
}

/// Runs `check` on every stored input of `target`, naming each one that fails.
fn replay_stored(target: &str, check: Check) -> Vec<Vec<u8>> {
    let files = inputs(target);
    assert!(
        files.len() >= 4,
        "{target}: the corpus has {} files",
        files.len()
    );
    let failed: Vec<String> = files
        .iter()
        .filter(|(_, bytes)| std::panic::catch_unwind(|| check(bytes)).is_err())
        .map(|(path, _)| path.display().to_string())
        .collect();
    assert!(failed.is_empty(), "{target}: these inputs fail: {failed:?}");
    files.into_iter().map(|(_, bytes)| bytes).collect()
}

fn runner(cases: u32, seed: u8) -> TestRunner {
    let config = Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

/// Bytes a JSON number or literal is made of, so many mutations keep the file parseable.
const NUMERIC: &[u8] = b"0123456789-.e+";

/// Byte-level mutations of corpus files: overwrite, insert, delete, mostly with number bytes.
fn mutated(corpus: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    let byte = prop_oneof![3 => prop::sample::select(NUMERIC), 1 => any::<u8>()];
    let edits = prop::collection::vec((any::<u32>(), byte, 0u8..3), 1..3);
    (0..corpus.len(), edits).prop_map(move |(pick, edits)| {
        let mut bytes = corpus[pick].clone();
        for (at, byte, op) in edits {
            let at = at as usize % (bytes.len() + 1);
            match op {
                0 if at < bytes.len() => bytes[at] = byte,
                1 => bytes.insert(at, byte),
                _ if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ => {}
            }
        }
        bytes
    })
}

/// Runs the budget; returns how many inputs were accepted and how many rejected.
fn run(
    mut runner: TestRunner,
    strategy: impl Strategy<Value = Vec<u8>>,
    check: Check,
) -> (u32, u32) {
    let (accepted, rejected) = (Cell::new(0), Cell::new(0));
    if let Err(e) = runner.run(&strategy, |bytes| {
        match check(&bytes) {
            Outcome::Accepted => accepted.set(accepted.get() + 1),
            Outcome::Rejected => rejected.set(rejected.get() + 1),
            Outcome::Skipped => {}
        }
        Ok(())
    }) {
        panic!("{e}");
    }
    (accepted.get(), rejected.get())
}

/// Both kinds of outcome must be common, or the budget tests only one side.
fn both_sides(target: &str, (accepted, rejected): (u32, u32), cases: u32) {
    println!("{target}: {accepted} accepted, {rejected} rejected of {cases}");
    assert!(
        accepted * 20 >= cases && rejected * 20 >= cases,
        "{target}: {accepted} accepted, {rejected} rejected of {cases}"
    );
}

#[test]
fn scene_json() {
    let corpus = replay_stored("scene_json", wobble_fuzz::scene_json);
    let counts = run(runner(400, 1), mutated(corpus), wobble_fuzz::scene_json);
    both_sides("scene_json", counts, 400);
}

#[test]
fn scene_structured() {
    replay_stored("scene_structured", wobble_fuzz::scene_structured);
    let bytes = prop::collection::vec(any::<u8>(), 0..512);
    let counts = run(runner(400, 2), bytes, wobble_fuzz::scene_structured);
    both_sides("scene_structured", counts, 400);
}

#[test]
fn soft_body_soup() {
    replay_stored("soft_body_soup", wobble_fuzz::soft_body_soup);
    let bytes = prop::collection::vec(any::<u8>(), 0..2048);
    let counts = run(runner(600, 3), bytes, wobble_fuzz::soft_body_soup);
    both_sides("soft_body_soup", counts, 600);
}

#[test]
fn replay() {
    let corpus = replay_stored("replay", wobble_fuzz::replay);
    let counts = run(runner(200, 4), mutated(corpus), wobble_fuzz::replay);
    both_sides("replay", counts, 200);
}

#[test]
fn gltf() {
    let corpus = replay_stored("gltf", wobble_fuzz::gltf);
    let counts = run(runner(300, 5), mutated(corpus), wobble_fuzz::gltf);
    both_sides("gltf", counts, 300);
}
