//! The scene's deforming bodies (jellies and cloth): spring meshes handed to the collision world,
//! plus what drawing them needs.

use crate::physics::world::{
    BodyHandle, DeformableDesc, DeformableKind, Material, World, WorldError,
};
use crate::physics::{
    build_cloth, build_soft_body, ClothDesc, PhysicsError, SoftBodyDesc, SpringKindParams,
};
use crate::scene::{
    shapes, ClothMaterialDesc, ClothSheetDesc, JellyDesc, JellyMaterialDesc, JellyShape,
    NormalMode, SceneDesc, SurfaceDesc,
};
use glam::Vec3;
use std::sync::Arc;

/// A surface's contact material.
pub fn material(s: &SurfaceDesc) -> Material {
    Material {
        restitution: s.restitution,
        friction: s.friction,
    }
}

/// One deforming body: its handle in the world and how to draw it.
#[derive(Clone, Debug)]
pub struct Deformable {
    /// The body in [`crate::game::Game::world`].
    pub handle: BodyHandle,
    /// Surface triangles in particle indices (shared with the renderer, never copied per frame).
    pub triangles: Arc<[[u32; 3]]>,
    /// Particles that carry the surface (the soft body's centre particle comes after them).
    pub surface_particles: usize,
    /// A cloth is an open sheet: lit and shadowed from both sides.
    pub two_sided: bool,
    /// Grid shape of a cloth, for its grid normals.
    pub grid: Option<(usize, usize)>,
    /// The soft body's centre particle, for the sphere normal approximation.
    pub centre: Option<usize>,
    /// sRGB colour.
    pub color: [f32; 3],
    /// How its normals are made.
    pub normals: NormalMode,
    /// Smooth normals keep edges creased where faces meet at more than this angle (cosine).
    pub crease_cos: f32,
}

/// Why a scene's bodies or colliders could not be built.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyError {
    /// Which part of the scene, e.g. `jellies[1]`.
    pub body: String,
    /// What the physics said.
    pub error: WorldError,
}

impl std::fmt::Display for BodyError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.body, self.error)
    }
}

impl std::error::Error for BodyError {}

/// Adds one jelly built the game's way (welded shape, springs from `stiffness`, 2 cm skin),
/// with the default jelly material. A `mesh` jelly needs its scene: see [`add_bodies`].
pub fn add_jelly(world: &mut World, desc: &JellyDesc) -> Result<Deformable, WorldError> {
    add_jelly_with(world, desc, &JellyMaterialDesc::default())
}

/// [`add_jelly`] with a scene's jelly material.
pub fn add_jelly_with(
    world: &mut World,
    desc: &JellyDesc,
    m: &JellyMaterialDesc,
) -> Result<Deformable, WorldError> {
    let shape = match desc.shape {
        Some(JellyShape::Ball) => shapes::icosphere(2),
        Some(JellyShape::Cube) => shapes::cube_grid(3),
        None => {
            return Err(WorldError::Physics(PhysicsError::EmptyMesh {
                vertices: 0,
                indices: 0,
            }))
        }
    };
    // The built-in shapes span -1..1.
    build_jelly(
        world,
        desc,
        m,
        (&shape.positions, &shape.indices),
        0.5 * desc.size,
    )
}

/// A jelly from a model's mesh (the scene has loaded the model): centred on `desc.centre`,
/// scaled so its largest extent is `desc.size`.
fn add_mesh_jelly(
    world: &mut World,
    scene: &SceneDesc,
    desc: &JellyDesc,
) -> Result<Deformable, WorldError> {
    let mesh = desc
        .mesh
        .as_deref()
        .and_then(|name| scene.model(name))
        .and_then(|model| crate::scene::jelly_mesh(&model, desc.node.as_deref()));
    let Some((mut positions, indices)) = mesh else {
        return add_jelly_with(world, desc, &scene.materials.jelly);
    };
    let (lo, hi) = positions.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(lo, hi), p| (lo.min(*p), hi.max(*p)),
    );
    let mid = 0.5 * (lo + hi);
    for p in &mut positions {
        *p -= mid;
    }
    let extent = (hi - lo).max_element().max(f32::MIN_POSITIVE);
    let scale = desc.size / extent;
    let built = build_jelly(
        world,
        desc,
        &scene.materials.jelly,
        (&positions, &indices),
        scale,
    );
    // An edge the builder names is in the scene's coordinates: give it in the file's, so it
    // can be found in a modelling tool.
    let centre = Vec3::from_array(desc.centre);
    let in_file = |p: [f32; 3]| ((Vec3::from_array(p) - centre) / scale + mid).to_array();
    built.map_err(|e| match e {
        WorldError::Physics(PhysicsError::NotClosed {
            from,
            to,
            triangles,
        }) => WorldError::Physics(PhysicsError::NotClosed {
            from: in_file(from),
            to: in_file(to),
            triangles,
        }),
        other => other,
    })
}

fn build_jelly(
    world: &mut World,
    desc: &JellyDesc,
    m: &JellyMaterialDesc,
    (positions, indices): (&[Vec3], &[u32]),
    scale: f32,
) -> Result<Deformable, WorldError> {
    // Checked before it becomes the builder's `scale` (half the size), which the user never set.
    if !(desc.size.is_finite() && desc.size > 0.0) {
        return Err(WorldError::invalid(
            "size",
            desc.size,
            "finite and > 0 metres",
        ));
    }
    let k = desc.stiffness;
    let mut body = build_soft_body(
        positions,
        indices,
        &SoftBodyDesc {
            particle_mass: m.particle_mass,
            centre_mass: m.centre_mass,
            surface: SpringKindParams::new(k, m.damping),
            diagonal: SpringKindParams::new(k, m.damping),
            volume: SpringKindParams::new(k * 0.5, m.damping),
            scale,
            translation: Vec3::from_array(desc.centre),
            require_closed: !desc.open,
            ..SoftBodyDesc::default()
        },
    )?;
    body.mesh
        .particles
        .vel
        .fill(Vec3::from_array(desc.velocity));
    let centre = body.centre.0 as usize;
    let triangles: Arc<[[u32; 3]]> = body.triangles.clone().into();
    let handle = world.add_deformable(DeformableDesc::soft(body, m.skin, material(&m.surface)))?;
    Ok(Deformable {
        handle,
        triangles,
        surface_particles: centre,
        two_sided: false,
        grid: None,
        centre: Some(centre),
        color: desc.color,
        normals: desc.normals,
        crease_cos: desc.crease_degrees.to_radians().cos(),
    })
}

fn cloth(
    world: &mut World,
    desc: &ClothSheetDesc,
    m: &ClothMaterialDesc,
) -> Result<Deformable, WorldError> {
    let [w, h] = desc.resolution;
    let cloth = build_cloth(&ClothDesc {
        width: w,
        height: h,
        spacing: desc.spacing,
        origin: Vec3::from_array(desc.origin),
        u_axis: Vec3::from_array(desc.u_axis),
        v_axis: Vec3::from_array(desc.v_axis),
        particle_mass: m.particle_mass,
        // Scaled from the default 200 / 60 / 4 N/m (exactly, at the default).
        stretch: SpringKindParams::new(desc.stiffness, m.stretch_damping),
        shear: SpringKindParams::new(desc.stiffness / 200.0 * 60.0, m.shear_damping),
        bend: SpringKindParams::new(desc.stiffness / 200.0 * 4.0, m.bend_damping),
        pinned: desc.pinned.iter().map(|p| (p[0], p[1])).collect(),
        tethers: desc.tethers,
        ..ClothDesc::default()
    })?;
    // Wound so their normals follow u x v, the grid normals' orientation.
    let mut triangles = Vec::with_capacity(((w - 1) * (h - 1) * 2) as usize);
    for j in 0..h - 1 {
        for i in 0..w - 1 {
            let k = j * w + i;
            triangles.push([k, k + 1, k + w + 1]);
            triangles.push([k, k + w + 1, k + w]);
        }
    }
    let shared: Arc<[[u32; 3]]> = triangles.clone().into();
    let handle = world.add_deformable(DeformableDesc {
        mesh: cloth.mesh,
        triangles,
        thickness: m.thickness,
        material: material(&m.surface),
        kind: DeformableKind::Cloth,
    })?;
    Ok(Deformable {
        handle,
        surface_particles: (w * h) as usize,
        triangles: shared,
        two_sided: true,
        grid: Some((w as usize, h as usize)),
        centre: None,
        color: desc.color,
        normals: desc.normals,
        // Grid normals are always smooth.
        crease_cos: -1.0,
    })
}

/// Adds every jelly and cloth of `scene` to `world`, in scene order (jellies, then cloths).
pub fn add_bodies(world: &mut World, scene: &SceneDesc) -> Result<Vec<Deformable>, BodyError> {
    let mut list = Vec::with_capacity(scene.jellies.len() + scene.cloths.len());
    for (i, j) in scene.jellies.iter().enumerate() {
        let jelly = match j.mesh {
            Some(_) => add_mesh_jelly(world, scene, j),
            None => add_jelly_with(world, j, &scene.materials.jelly),
        };
        list.push(jelly.map_err(|error| BodyError {
            body: match &j.mesh {
                Some(mesh) => format!("jellies[{i}] (mesh `{mesh}`)"),
                None => format!("jellies[{i}]"),
            },
            error,
        })?);
    }
    for (i, c) in scene.cloths.iter().enumerate() {
        list.push(
            cloth(world, c, &scene.materials.cloth).map_err(|error| BodyError {
                body: format!("cloths[{i}]"),
                error,
            })?,
        );
    }
    Ok(list)
}

#[cfg(test)]
mod count_tests {
    use super::*;
    use crate::physics::world::WorldConfig;
    use crate::scene::limits::{cloth_counts, jelly_counts};

    fn built(world: &World, d: &Deformable) -> (usize, usize) {
        let mesh = world.mesh(d.handle).expect("added");
        (mesh.particles.len(), mesh.springs.len())
    }

    /// The scene limits count bodies before they are built: the counts must be what is built.
    #[test]
    fn scene_limit_counts_are_what_the_game_builds() {
        let mut world = World::new(WorldConfig::default()).expect("world");
        for shape in [JellyShape::Cube, JellyShape::Ball] {
            for (size, centre) in [(0.5, [0.0, 1.0, 0.0]), (0.37, [12.3, 4.56, -7.89])] {
                let desc = JellyDesc {
                    shape: Some(shape),
                    mesh: None,
                    node: None,
                    open: false,
                    centre,
                    size,
                    color: [1.0; 3],
                    normals: NormalMode::Face,
                    crease_degrees: 60.0,
                    stiffness: 1500.0,
                    velocity: [0.0; 3],
                };
                let jelly = add_jelly(&mut world, &desc).expect("jelly");
                let c = jelly_counts(shape);
                assert_eq!(built(&world, &jelly), (c.particles, c.springs), "{shape:?}");
            }
        }
        for resolution in [[2, 2], [3, 7], [29, 29], [128, 5]] {
            let desc = ClothSheetDesc {
                resolution,
                ..serde_json::from_str::<ClothSheetDesc>(
                    r#"{"origin":[0,3,0],"u_axis":[1,0,0],"v_axis":[0,0,1],"spacing":0.05,
                        "resolution":[2,2],"color":[1,1,1],"tethers":true,"pinned":[[0,0]]}"#,
                )
                .expect("cloth json")
            };
            let sheet = cloth(&mut world, &desc, &ClothMaterialDesc::default()).expect("cloth");
            let c = cloth_counts(resolution[0], resolution[1]);
            assert_eq!(
                built(&world, &sheet),
                (c.particles, c.springs),
                "{resolution:?}"
            );
        }
    }
}
