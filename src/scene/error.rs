//! Errors from reading a scene.

use std::fmt;

/// Why a scene could not be used. Every variant names the source (a file or a built-in name).
#[derive(Debug, Clone, PartialEq)]
pub enum SceneError {
    /// The file could not be read.
    Io {
        /// Path that was read.
        source_name: String,
        /// The OS error, as text.
        message: String,
    },
    /// The JSON did not parse or did not match the format.
    Parse {
        /// File or built-in name.
        source_name: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// What serde found wrong.
        message: String,
    },
    /// A value parsed but makes no sense (NaN, negative radius, ...).
    Invalid {
        /// File or built-in name.
        source_name: String,
        /// Field path, e.g. `spheres[2].radius`.
        field: String,
        /// What is wrong with it.
        problem: String,
    },
    /// `--scene NAME` named neither a built-in scene nor a readable `.json` file.
    Unknown {
        /// The name given.
        name: String,
        /// The built-in names, for the message.
        known: Vec<String>,
    },
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io {
                source_name,
                message,
            } => write!(f, "{source_name}: cannot read: {message}"),
            Self::Parse {
                source_name,
                line,
                column,
                message,
            } => {
                write!(f, "{source_name}:{line}:{column}: {message}")
            }
            Self::Invalid {
                source_name,
                field,
                problem,
            } => {
                write!(f, "{source_name}: `{field}` {problem}")
            }
            Self::Unknown { name, known } => write!(
                f,
                "unknown scene `{name}`: give a built-in name ({}) or a path to a .json file",
                known.join(", ")
            ),
        }
    }
}

impl std::error::Error for SceneError {}
