//! The models a scene names: built-in ones by name (or repository path), and files loaded with
//! the scene (natively from beside the scene file, in the page fetched next to its URL).

use super::{JellyDesc, SceneDesc};
use crate::model::{builtin_index, builtin_model, Model, ModelError};
use glam::{Mat4, Vec3};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Model files a scene names, by the name it uses, loaded with the scene.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneModels(pub BTreeMap<String, Arc<Model>>);

/// Loads a model file a scene names (the name as the scene writes it).
pub type ModelLoader<'a> = &'a mut dyn FnMut(&str) -> Result<Model, ModelError>;

impl SceneDesc {
    /// The model `name`: built in, or loaded with the scene.
    pub fn model(&self, name: &str) -> Option<Arc<Model>> {
        builtin_model(name).or_else(|| self.models.0.get(name).cloned())
    }

    /// Every model the scene names, with the field that names it.
    pub fn model_refs(&self) -> Vec<(String, &str)> {
        let mut refs = Vec::new();
        if let Some(m) = self.player.as_ref().and_then(|p| p.model.as_deref()) {
            refs.push(("player.model".to_owned(), m));
        }
        for (i, c) in self.characters.iter().enumerate() {
            refs.push((format!("characters[{i}].model"), c.model.as_str()));
        }
        for (i, j) in self.jellies.iter().enumerate() {
            if let Some(m) = j.mesh.as_deref() {
                refs.push((format!("jellies[{i}].mesh"), m));
            }
        }
        refs
    }
}

/// Loads every model the scene names that is not built in (once per name); an error names the
/// field and the file.
pub(super) fn load_models(
    scene: &mut SceneDesc,
    load: ModelLoader,
) -> Result<(), (String, String)> {
    let mut loaded = BTreeMap::new();
    for (field, name) in scene.model_refs() {
        if builtin_index(name).is_some() || loaded.contains_key(name) {
            continue;
        }
        let lower = name.to_ascii_lowercase();
        if !(lower.ends_with(".glb") || lower.ends_with(".gltf")) {
            let known: Vec<&str> = crate::model::BUILTIN_MODELS
                .iter()
                .map(|(n, _)| *n)
                .collect();
            return Err((
                field,
                format!(
                    "is `{name}`, neither a built-in model ({}) nor a .glb or .gltf file",
                    known.join(", ")
                ),
            ));
        }
        if loaded.len() == super::limits::MAX_MODEL_FILES {
            return Err((
                field,
                format!(
                    "is one model file too many: a scene may name at most {}",
                    super::limits::MAX_MODEL_FILES
                ),
            ));
        }
        let model = load(name).map_err(|e| {
            let problem = match e.place.is_empty() {
                // No files to read: the problem is the name itself.
                true => format!("is `{name}`, {}", e.problem),
                false => format!("is `{name}`, which did not load: {e}"),
            };
            (field, problem)
        })?;
        loaded.insert(name.to_owned(), Arc::new(model));
    }
    scene.models = SceneModels(loaded);
    Ok(())
}

/// A loader for scenes that come without files (JSON text, the built-in scenes): only the
/// built-in models exist.
pub(super) fn no_files(name: &str) -> Result<Model, ModelError> {
    let known: Vec<&str> = crate::model::BUILTIN_MODELS
        .iter()
        .map(|(n, _)| *n)
        .collect();
    Err(ModelError::new(
        name,
        "",
        format!(
            "not a built-in model ({}); model files load with a scene file (`--scene FILE.json`, or a scene URL in the page), relative to it",
            known.join(", ")
        ),
    ))
}

/// The triangles a jelly is built from: the model's meshes named `node` (a mesh's or a node's
/// name; by default the first mesh; a mesh name several nodes draw takes every copy), in the
/// model's space (each placed by its node's rest transform). None when no mesh matches.
pub fn jelly_mesh(model: &Model, node: Option<&str>) -> Option<(Vec<Vec3>, Vec<u32>)> {
    let first = model.meshes.first()?;
    let chosen = |m: &&crate::model::ModelMesh| match node {
        Some(n) => mesh_name(m) == n || model.nodes.get(m.node).is_some_and(|x| x.name == n),
        None => mesh_name(m) == mesh_name(first) && m.node == first.node,
    };
    let mut globals = Vec::new();
    model.globals(&model.rest_pose(), &mut globals);
    let (mut positions, mut indices) = (Vec::new(), Vec::new());
    for m in model.meshes.iter().filter(chosen) {
        // A skinned mesh is in its bind space already; a plain one in its node's space.
        let place = match m.skinning {
            Some(_) => Mat4::IDENTITY,
            None => globals.get(m.node).copied().unwrap_or(Mat4::IDENTITY),
        };
        let base = positions.len() as u32;
        positions.extend(m.positions.iter().map(|&p| place.transform_point3(p)));
        // A mirroring transform (negative determinant) reverses the winding, as glTF says:
        // flip each triangle back so the faces still point out.
        let mirrored = place.determinant() < 0.0;
        for t in m.indices.chunks_exact(3) {
            let [a, b, c] = [t[0], t[1], t[2]].map(|i| base + i);
            indices.extend(if mirrored { [a, c, b] } else { [a, b, c] });
        }
    }
    (!indices.is_empty()).then_some((positions, indices))
}

/// The glTF mesh's name (the loader adds ` #primitive`): all its primitives go together.
fn mesh_name(m: &crate::model::ModelMesh) -> &str {
    m.name
        .rsplit_once(" #")
        .map_or(m.name.as_str(), |(name, _)| name)
}

/// Names a jelly's `node` may take in `model`, for an error message.
pub(super) fn mesh_names(model: &Model) -> Vec<String> {
    let mut names: Vec<String> = model
        .meshes
        .iter()
        .map(|m| mesh_name(m).to_owned())
        .collect();
    names.dedup();
    names
}

/// A mesh jelly's vertices and triangles, when it names a mesh the scene has.
pub(super) fn jelly_mesh_size(scene: &SceneDesc, j: &JellyDesc) -> Option<(usize, usize)> {
    let model = scene.model(j.mesh.as_deref()?)?;
    let (p, i) = jelly_mesh(&model, j.node.as_deref())?;
    Some((p.len(), i.len() / 3))
}
