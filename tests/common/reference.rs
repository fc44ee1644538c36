//! Comparing a capture with `tests/reference/NAME.png` by FLIP, shared by the screenshot tests.
//!
//! On a mismatch, `NAME.actual.png` and `NAME.diff.png` are written next to the reference.
//! `WOBBLE_UPDATE_REFERENCES=1` (or `cargo xtask test --update-references`) rewrites the
//! reference instead.

use image::RgbaImage;
use std::path::PathBuf;
use wobble::platform::headless::flip_compare;

/// Captures on the same driver match to within rounding: a mean FLIP above this, or a 99th
/// percentile above `STRICT_P99`, means the picture changed.
pub const STRICT_MEAN: f32 = 0.01;
/// See [`STRICT_MEAN`].
pub const STRICT_P99: f32 = 0.2;

fn reference_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference")
}

/// Compares with the strict thresholds.
#[allow(dead_code)]
pub fn check(name: &str, actual: &RgbaImage) {
    check_within(name, actual, STRICT_MEAN, STRICT_P99);
}

/// Compares `actual` with reference `name`; panics with both numbers above `mean` or `p99`.
pub fn check_within(name: &str, actual: &RgbaImage, mean: f32, p99: f32) {
    let dir = reference_dir();
    let reference_path = dir.join(format!("{name}.png"));
    if std::env::var_os("WOBBLE_UPDATE_REFERENCES").is_some() {
        actual
            .save(&reference_path)
            .unwrap_or_else(|e| panic!("{}: {e}", reference_path.display()));
        return;
    }
    let reference = image::open(&reference_path)
        .unwrap_or_else(|e| {
            panic!(
                "{}: {e} (WOBBLE_UPDATE_REFERENCES=1 creates it)",
                reference_path.display()
            )
        })
        .to_rgba8();
    let report = flip_compare(&reference, actual).unwrap_or_else(|e| panic!("{name}: {e}"));
    if report.mean > mean || report.p99 > p99 {
        let actual_path = dir.join(format!("{name}.actual.png"));
        let diff_path = dir.join(format!("{name}.diff.png"));
        let saved = actual
            .save(&actual_path)
            .and_then(|()| report.diff.save(&diff_path));
        panic!(
            "{name}: FLIP mean {:.4} (limit {mean}), p99 {:.4} (limit {p99}); wrote {} and {} ({saved:?})",
            report.mean,
            report.p99,
            actual_path.display(),
            diff_path.display()
        );
    }
}
