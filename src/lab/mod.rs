//! The integrator lab: work-precision, stability and soak measurements written as CSV, SVG and a
//! markdown report (`cargo run --release -- lab --out docs/lab`).

mod problems;
mod report;
mod soak;
mod stability;
mod svg;
mod work_precision;

use std::fmt;
use std::path::{Path, PathBuf};

use crate::physics::PhysicsError;

/// What to run and where to write it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LabOptions {
    /// Fewer sweep points, fewer bisection steps and a 10^4-step soak (under 30 s).
    pub quick: bool,
    /// Folder for `report.md`, the CSV files and the SVG plots (created if missing).
    pub out_dir: PathBuf,
}

/// Why the lab could not finish.
#[derive(Debug)]
pub enum LabError {
    /// A file or folder could not be written.
    Io {
        /// The path involved.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A lab scenario could not be built (a bug in the lab's own parameters).
    Physics(PhysicsError),
}

impl fmt::Display for LabError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => {
                write!(
                    f,
                    "could not write {}: {source} (check the folder exists and is writable)",
                    path.display()
                )
            }
            Self::Physics(e) => write!(f, "lab scenario is invalid: {e}"),
        }
    }
}

impl std::error::Error for LabError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Physics(e) => Some(e),
        }
    }
}

impl From<PhysicsError> for LabError {
    fn from(e: PhysicsError) -> Self {
        Self::Physics(e)
    }
}

/// One row of the headline table: cost to reach 1 % position error on the hanging cloth.
#[derive(Debug, Clone, PartialEq)]
pub struct HeadlineRow {
    /// Integrator variant label, e.g. `xpbd` or `implicit_euler_cg25`.
    pub label: String,
    /// Nanoseconds per particle per 1/60 s frame at 1 % error, `None` when never reached.
    pub ns_per_particle_frame: Option<f64>,
    /// Wall time in milliseconds for the whole cloth run at 1 % error, `None` when never reached.
    pub total_ms: Option<f64>,
}

/// What the lab found, in brief (the full story is in `report.md`).
#[derive(Debug, Clone, PartialEq)]
pub struct LabReport {
    /// The markdown report's path.
    pub report_path: PathBuf,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Cost to 1 % error on the cloth per integrator variant.
    pub headline: Vec<HeadlineRow>,
    /// The recommended game default, as one sentence.
    pub recommendation: String,
}

impl fmt::Display for LabReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "lab report: {}", self.report_path.display())?;
        for row in &self.headline {
            match (row.ns_per_particle_frame, row.total_ms) {
                (Some(ns), Some(ms)) => writeln!(
                    f,
                    "  {:<22} {ns:>10.1} ns/particle-frame {ms:>9.3} ms",
                    row.label
                )?,
                _ => writeln!(f, "  {:<22} not reached", row.label)?,
            }
        }
        write!(f, "{}", self.recommendation)
    }
}

/// Writes `contents` to `dir/name`, recording the path.
pub(crate) fn write_file(
    dir: &Path,
    name: &str,
    contents: &str,
    files: &mut Vec<PathBuf>,
) -> Result<(), LabError> {
    let path = dir.join(name);
    std::fs::write(&path, contents).map_err(|source| LabError::Io {
        path: path.clone(),
        source,
    })?;
    files.push(path);
    Ok(())
}

/// Runs every experiment and writes the report. Deterministic except for the timings.
pub fn run(options: &LabOptions) -> Result<LabReport, LabError> {
    let dir = &options.out_dir;
    std::fs::create_dir_all(dir).map_err(|source| LabError::Io {
        path: dir.clone(),
        source,
    })?;
    let mut files = Vec::new();
    let wp = work_precision::run(options.quick)?;
    work_precision::write(&wp, dir, &mut files)?;
    let st = stability::run(options.quick)?;
    stability::write(&st, dir, &mut files)?;
    let soak = soak::run(options.quick)?;
    let (markdown, headline, recommendation) = report::build(options, &wp, &st, &soak);
    write_file(dir, "report.md", &markdown, &mut files)?;
    Ok(LabReport {
        report_path: dir.join("report.md"),
        files,
        headline,
        recommendation,
    })
}
