//! `wobble assets` (writes the project's generated models) and `wobble model` (loads one and
//! says what is in it).

use crate::model::{load_model_file, GENERATED_MODELS};
use std::path::Path;

/// Writes every generated model into `dir` (the repository's `assets/models` by default).
pub fn write_assets(dir: &Path) -> Result<(), String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (repo_path, generate) in GENERATED_MODELS {
        let name = Path::new(repo_path)
            .file_name()
            .ok_or_else(|| format!("{repo_path} has no file name"))?;
        let path = dir.join(name);
        let bytes = generate();
        std::fs::write(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        println!("wrote {} ({} bytes)", path.display(), bytes.len());
    }
    Ok(())
}

/// Loads `path` and prints its meshes, skins and clips, and how long loading took.
pub fn describe(path: &Path) -> Result<(), String> {
    let start = std::time::Instant::now();
    let model = load_model_file(path).map_err(|e| e.to_string())?;
    let ms = start.elapsed().as_secs_f64() * 1000.0;
    println!(
        "{}: {}; loaded in {ms:.2} ms",
        model.source,
        model.summary()
    );
    Ok(())
}
