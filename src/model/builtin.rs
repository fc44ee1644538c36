//! Models compiled into the binary and the wasm, loaded once on first use.

use super::{load_model, Model, NO_RESOURCES};
use std::sync::{Arc, OnceLock};

/// Built-in models by name: the generated files under `assets/models/`.
pub const BUILTIN_MODELS: &[(&str, &[u8])] = &[
    (
        "character",
        include_bytes!("../../assets/models/character.glb"),
    ),
    ("jelly", include_bytes!("../../assets/models/jelly.glb")),
];

static LOADED: [OnceLock<Option<Arc<Model>>>; 2] = [OnceLock::new(), OnceLock::new()];

/// Whether `name` is a built-in model's name (`jelly`) or its repository path
/// (`assets/models/jelly.glb`): the index in [`BUILTIN_MODELS`].
pub fn builtin_index(name: &str) -> Option<usize> {
    let name = name
        .strip_prefix("assets/models/")
        .and_then(|n| n.strip_suffix(".glb"))
        .unwrap_or(name);
    BUILTIN_MODELS.iter().position(|(n, _)| *n == name)
}

/// The built-in model `name` (or path, see [`builtin_index`]), loaded on first use and shared
/// after; None for an unknown name (or a built-in file that fails to load, which its test
/// catches).
pub fn builtin_model(name: &str) -> Option<Arc<Model>> {
    let index = builtin_index(name)?;
    LOADED[index]
        .get_or_init(|| {
            let (name, bytes) = BUILTIN_MODELS[index];
            match load_model(&format!("{name}.glb"), bytes, NO_RESOURCES) {
                Ok(model) => Some(Arc::new(model)),
                Err(e) => {
                    log::error!("built-in model: {e}");
                    None
                }
            }
        })
        .clone()
}
