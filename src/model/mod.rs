//! Models from glTF 2.0: meshes, the node hierarchy, skins and animation clips, as plain data
//! (like [`crate::scene`]); the animation player and a CPU reference skinning work on them.
//!
//! One loader takes bytes ([`load_model`]): natively they come from disk, in the page from a
//! fetch. Supported: triangle meshes (positions, normals, indices; the first UV set and vertex
//! colour set where present), node TRS or matrix transforms, one skin per mesh with up to four
//! weights per vertex, and translation / rotation / scale channels with LINEAR, STEP and
//! CUBICSPLINE interpolation. Not supported, and ignored: cameras, lights, materials beyond what
//! a vertex colour says, textures, morph targets (their channels are skipped). Sparse
//! accessors, and meshes that are not triangle lists, are refused with an error.

mod anim;
mod builtin;
pub mod character;
mod error;
pub mod glb;
pub mod jelly;
mod load;
mod skin;

pub use anim::{Pose, Trs};
pub use builtin::{builtin_index, builtin_model, BUILTIN_MODELS};
pub use error::ModelError;

/// Writes one generated model's file bytes.
pub type Generator = fn() -> Vec<u8>;

/// The generated model files: their repository paths and generators (`wobble assets` writes
/// them; a test checks the committed files are byte-identical).
pub const GENERATED_MODELS: &[(&str, Generator)] = &[
    (character::CHARACTER_PATH, character::character_glb),
    (jelly::JELLY_PATH, jelly::jelly_glb),
];
pub use load::{load_model, load_model_file, MAX_MODEL_BYTES, NO_RESOURCES};
pub use skin::{skin_vertices, SkinScratch};

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};

/// The most joints one skin may have: the skinning shaders' uniform array holds this many
/// (8 KiB of matrices, half of WebGL2's 16 KiB uniform binding; rigs from common tools have
/// 20-100 deforming joints).
pub const MAX_JOINTS: usize = 128;

/// A loaded model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The file (or URL) it came from; errors and logs name it.
    pub source: String,
    /// Every triangle primitive of every mesh, each with the node that places it.
    pub meshes: Vec<ModelMesh>,
    /// The node hierarchy.
    pub nodes: Vec<ModelNode>,
    /// Node indices with every parent before its children.
    pub order: Vec<usize>,
    /// Skins.
    pub skins: Vec<Skin>,
    /// Animation clips.
    pub clips: Vec<Clip>,
}

/// One triangle primitive, in its node's space (a skinned one in its skin's bind space).
#[derive(Clone, Debug, PartialEq)]
pub struct ModelMesh {
    /// The glTF mesh's name and primitive index, for messages.
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (unit); computed from the faces where the file has none.
    pub normals: Vec<Vec3>,
    /// The first texture coordinate set, if any.
    pub uvs: Option<Vec<Vec2>>,
    /// The first vertex colour set (linear RGBA), if any.
    pub colors: Option<Vec<Vec4>>,
    /// Triangle list.
    pub indices: Vec<u32>,
    /// Per vertex: four joint slots (indices into the skin's joint list) and their weights,
    /// renormalised to sum to 1. None for a rigid mesh.
    pub skinning: Option<Skinning>,
    /// The node that instantiates it.
    pub node: usize,
}

/// Joint indices and weights of a skinned mesh.
#[derive(Clone, Debug, PartialEq)]
pub struct Skinning {
    /// The skin (index into [`Model::skins`]).
    pub skin: usize,
    /// Four joint slots per vertex.
    pub joints: Vec<[u16; 4]>,
    /// Their weights, summing to 1.
    pub weights: Vec<[f32; 4]>,
}

/// A node: its rest transform, parent and what it carries.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelNode {
    /// Its name (or `node N`).
    pub name: String,
    /// Parent node, None at a root.
    pub parent: Option<usize>,
    /// Rest transform relative to the parent.
    pub rest: Trs,
}

/// A skin: which nodes are its joints, and their inverse bind matrices.
#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    /// Its name, for messages.
    pub name: String,
    /// Joint slot -> node index.
    pub joints: Vec<usize>,
    /// Joint slot -> the inverse of the joint's global transform in the bind pose.
    pub inverse_bind: Vec<Mat4>,
}

/// An animation clip.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// Its name (`idle`, `walk`, ...).
    pub name: String,
    /// The last key time, seconds.
    pub duration: f32,
    /// The animated properties.
    pub channels: Vec<Channel>,
}

/// The property a channel animates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    /// Translation (x, y, z in `Vec4`'s first three lanes).
    Translation,
    /// Rotation (a quaternion, x y z w).
    Rotation,
    /// Scale.
    Scale,
}

/// How values between keys are found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// Straight lines (normalised slerp for rotations).
    Linear,
    /// Hold each key's value until the next key.
    Step,
    /// Hermite curves through the keys with the file's tangents.
    CubicSpline,
}

/// One animated property of one node.
#[derive(Clone, Debug, PartialEq)]
pub struct Channel {
    /// The node animated.
    pub node: usize,
    /// What of it.
    pub property: Property,
    /// How between keys.
    pub interpolation: Interpolation,
    /// Key times, increasing, seconds.
    pub times: Vec<f32>,
    /// One value per key, or three for CUBICSPLINE (in-tangent, value, out-tangent).
    pub values: Vec<Vec4>,
}

impl Model {
    /// What is in it, in one line: meshes, vertices, triangles, nodes, joints and clips (what
    /// `wobble model` and the page's `describeModel` print).
    pub fn summary(&self) -> String {
        let vertices: usize = self.meshes.iter().map(|m| m.positions.len()).sum();
        let triangles: usize = self.meshes.iter().map(|m| m.indices.len() / 3).sum();
        let clips: Vec<String> = self
            .clips
            .iter()
            .map(|c| format!("{} ({:.2} s)", c.name, c.duration))
            .collect();
        format!(
            "{} meshes ({vertices} vertices, {triangles} triangles), {} nodes, {} skins ({} joints), clips: {}",
            self.meshes.len(),
            self.nodes.len(),
            self.skins.len(),
            self.skins.iter().map(|s| s.joints.len()).sum::<usize>(),
            if clips.is_empty() {
                "none".to_owned()
            } else {
                clips.join(", ")
            },
        )
    }

    /// The primitives drawn by mesh `first`'s node with its skin, joined into one mesh (an
    /// exporter writes one primitive per material): what a character draws. Colours missing
    /// from some primitives are white; UVs are dropped (nothing skinned samples them).
    pub fn joined_skinned(&self, first: usize) -> Option<ModelMesh> {
        let head = self.meshes.get(first)?;
        let skin = head.skinning.as_ref()?.skin;
        let parts: Vec<&ModelMesh> = self
            .meshes
            .iter()
            .filter(|m| m.node == head.node && m.skinning.as_ref().is_some_and(|s| s.skin == skin))
            .collect();
        let coloured = parts.iter().any(|m| m.colors.is_some());
        let mut out = ModelMesh {
            name: head
                .name
                .split(" #")
                .next()
                .unwrap_or(&head.name)
                .to_owned(),
            positions: Vec::new(),
            normals: Vec::new(),
            uvs: None,
            colors: coloured.then(Vec::new),
            indices: Vec::new(),
            skinning: Some(Skinning {
                skin,
                joints: Vec::new(),
                weights: Vec::new(),
            }),
            node: head.node,
        };
        for part in parts {
            let base = out.positions.len() as u32;
            out.positions.extend_from_slice(&part.positions);
            out.normals.extend_from_slice(&part.normals);
            if let Some(colors) = &mut out.colors {
                match &part.colors {
                    Some(c) => colors.extend_from_slice(c),
                    None => colors.extend(std::iter::repeat_n(Vec4::ONE, part.positions.len())),
                }
            }
            out.indices.extend(part.indices.iter().map(|i| i + base));
            if let (Some(to), Some(from)) = (&mut out.skinning, &part.skinning) {
                to.joints.extend_from_slice(&from.joints);
                to.weights.extend_from_slice(&from.weights);
            }
        }
        Some(out)
    }

    /// The clip named `name`.
    pub fn clip(&self, name: &str) -> Option<usize> {
        self.clips.iter().position(|c| c.name == name)
    }

    /// The rest pose (every node at its rest transform).
    pub fn rest_pose(&self) -> Pose {
        Pose {
            nodes: self.nodes.iter().map(|n| n.rest).collect(),
        }
    }

    /// Fills `globals` with every node's model-space transform in `pose` (reusing its storage).
    pub fn globals(&self, pose: &Pose, globals: &mut Vec<Mat4>) {
        globals.clear();
        globals.resize(self.nodes.len(), Mat4::IDENTITY);
        for &i in &self.order {
            let local = pose.nodes[i].matrix();
            globals[i] = match self.nodes[i].parent {
                Some(p) => globals[p] * local,
                None => local,
            };
        }
    }

    /// Fills `out` with skin `skin`'s joint matrices (global joint transform times inverse
    /// bind) from `globals` (see [`Model::globals`]).
    pub fn joint_matrices(&self, skin: usize, globals: &[Mat4], out: &mut Vec<Mat4>) {
        out.clear();
        if let Some(s) = self.skins.get(skin) {
            out.extend(
                s.joints
                    .iter()
                    .zip(&s.inverse_bind)
                    .map(|(&node, inverse)| globals[node] * *inverse),
            );
        }
    }
}

impl Trs {
    /// The transform as a matrix (scale, then rotation, then translation).
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// The identity transform.
pub const IDENTITY_TRS: Trs = Trs {
    translation: Vec3::ZERO,
    rotation: Quat::IDENTITY,
    scale: Vec3::ONE,
};
