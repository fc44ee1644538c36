//! The CPU reference skinning: the oracle the GPU's skinning is tested against.

use super::{Model, ModelMesh, Pose};
use glam::{Mat4, Vec3};

/// Buffers one character reuses every frame, so posing it allocates nothing.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SkinScratch {
    /// Every node's model-space transform.
    pub globals: Vec<Mat4>,
    /// The skin's joint matrices.
    pub joints: Vec<Mat4>,
}

impl SkinScratch {
    /// Fills `globals` and the joint matrices of skin `skin` for `pose`.
    pub fn pose(&mut self, model: &Model, skin: usize, pose: &Pose) {
        model.globals(pose, &mut self.globals);
        model.joint_matrices(skin, &self.globals, &mut self.joints);
    }

    /// [`skin_vertices`] of `mesh` with this scratch's globals and joints.
    pub fn skin(&self, mesh: &ModelMesh, positions: &mut Vec<Vec3>, normals: &mut Vec<Vec3>) {
        skin_vertices(mesh, &self.globals, &self.joints, positions, normals);
    }
}

/// Skins `mesh` with `joints` (see [`Model::joint_matrices`]) into `positions` and `normals`
/// (reusing their storage). A rigid mesh is placed by its node's global transform from
/// `globals` instead.
pub fn skin_vertices(
    mesh: &ModelMesh,
    globals: &[Mat4],
    joints: &[Mat4],
    positions: &mut Vec<Vec3>,
    normals: &mut Vec<Vec3>,
) {
    positions.clear();
    normals.clear();
    match &mesh.skinning {
        Some(skinning) => {
            for (i, (p, n)) in mesh.positions.iter().zip(&mesh.normals).enumerate() {
                let mut m = Mat4::ZERO;
                for (slot, weight) in skinning.joints[i].iter().zip(skinning.weights[i]) {
                    if weight != 0.0 {
                        m += joints[usize::from(*slot)] * weight;
                    }
                }
                positions.push(m.transform_point3(*p));
                normals.push(m.transform_vector3(*n).normalize_or_zero());
            }
        }
        None => {
            let m = globals.get(mesh.node).copied().unwrap_or(Mat4::IDENTITY);
            positions.extend(mesh.positions.iter().map(|p| m.transform_point3(*p)));
            normals.extend(
                mesh.normals
                    .iter()
                    .map(|n| m.transform_vector3(*n).normalize_or_zero()),
            );
        }
    }
}
