//! Errors from reading a model.

use std::fmt;

/// Why a model could not be used: the file, the place in it, and what is wrong there.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelError {
    /// The file or URL.
    pub source_name: String,
    /// Where in it (`meshes[0].primitives[1] POSITION`, `skins[0]`, `the file`).
    pub place: String,
    /// What is wrong.
    pub problem: String,
}

impl ModelError {
    /// An error in `source_name` at `place`.
    pub fn new(source_name: &str, place: impl Into<String>, problem: impl Into<String>) -> Self {
        Self {
            source_name: source_name.to_owned(),
            place: place.into(),
            problem: problem.into(),
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.source_name, self.place, self.problem)
    }
}

impl std::error::Error for ModelError {}
