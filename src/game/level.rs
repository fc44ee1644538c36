//! The level's static colliders, built from the scene: flat ground or heightfield terrain, boxes
//! (walls, crates) as triangle meshes, static spheres.

use super::bodies::material;
use super::BodyError;
use crate::physics::quadtree::QuadtreeDesc;
use crate::physics::world::{
    HeightfieldDesc, Material, PlaneDesc, StaticSphereDesc, TriMeshDesc, World, WorldConfig,
    WorldError,
};
use crate::physics::StepConfig;
use crate::scene::{shapes, terrain_grid, BoxDesc, SceneDesc, TerrainGrid};
use glam::{Vec2, Vec3};

/// Substep of the game's world: 1/480 s, the lab's choice for the XPBD default (8 at 60 Hz).
const SUBSTEP_HZ: f32 = 480.0;

/// Static surfaces: firm and grippy.
/// A box collider's material when none is given (the default `materials.boxes`).
const BOX: Material = Material {
    restitution: 0.2,
    friction: 0.7,
};

fn named(body: &str) -> impl Fn(WorldError) -> BodyError + '_ {
    move |error| BodyError {
        body: body.to_owned(),
        error,
    }
}

/// The world's configuration for a scene: its gravity and fixed step, a quadtree over its ground.
pub fn world_config(scene: &SceneDesc) -> WorldConfig {
    let mut step = StepConfig::game_default();
    step.dt = scene.world.fixed_dt;
    step.substeps = ((scene.world.fixed_dt * SUBSTEP_HZ).round() as u32).max(1);
    step.environment.gravity = Vec3::from_array(scene.world.gravity);
    step.environment.air_drag = scene.materials.air_drag;
    WorldConfig {
        step,
        quadtree: QuadtreeDesc {
            centre: Vec2::ZERO,
            half_width: scene.ground.half_size,
            ..QuadtreeDesc::default()
        },
        ..WorldConfig::default()
    }
}

/// A world holding the scene's static colliders; returns the terrain samples when it has terrain.
pub fn build_level(scene: &SceneDesc) -> Result<(World, Option<TerrainGrid>), BodyError> {
    let mut world = World::new(world_config(scene)).map_err(named("world"))?;
    let ground = material(&scene.materials.ground);
    let terrain = scene
        .ground
        .terrain
        .as_ref()
        .map(|t| terrain_grid(&scene.ground, t));
    match &terrain {
        Some(grid) => {
            world
                .add_heightfield(&HeightfieldDesc {
                    origin: Vec2::from_array(grid.origin),
                    spacing: grid.spacing,
                    columns: grid.samples,
                    rows: grid.samples,
                    heights: grid.heights.to_vec(),
                    material: ground,
                })
                .map_err(named("ground.terrain"))?;
        }
        None => {
            world
                .add_plane(&PlaneDesc {
                    normal: Vec3::Y,
                    offset: 0.0,
                    material: ground,
                })
                .map_err(named("ground"))?;
        }
    }
    for (i, b) in scene.boxes.iter().enumerate() {
        world
            .add_trimesh(&TriMeshDesc {
                material: material(&scene.materials.boxes),
                ..box_collider(b)
            })
            .map_err(named(&format!("boxes[{i}]")))?;
    }
    for (i, s) in scene.spheres.iter().enumerate() {
        if s.velocity.is_none() {
            let desc = StaticSphereDesc {
                centre: Vec3::from_array(s.centre),
                radius: s.radius,
                material: material(&scene.materials.spheres),
            };
            world
                .add_static_sphere(&desc)
                .map_err(named(&format!("spheres[{i}]")))?;
        }
    }
    Ok((world, terrain))
}

/// A box as 8 corners and 12 outward triangles (the unit box, placed).
pub fn box_collider(b: &BoxDesc) -> TriMeshDesc {
    let half = Vec3::from_array(b.half_extents);
    let world_from_local = b.world_from_local();
    let (corners, indices) = shapes::unit_box();
    let vertices = corners
        .iter()
        .map(|&p| world_from_local.transform_point3(p))
        .collect();
    let triangles = indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
    TriMeshDesc {
        vertices,
        triangles,
        // A point is inside a wall only as deep as its thinnest half: deeper is the other side.
        solid_depth: half.min_element(),
        material: BOX,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_triangles_face_outward() {
        let b = BoxDesc {
            centre: [1.0, 2.0, 3.0],
            half_extents: [0.5, 1.0, 2.0],
            yaw_degrees: 30.0,
            pitch_degrees: 0.0,
            color: [0.5; 3],
            casts_shadow: true,
        };
        let mesh = box_collider(&b);
        let centre = Vec3::from_array(b.centre);
        for t in &mesh.triangles {
            let [a, p, q] = t.map(|i| mesh.vertices[i as usize]);
            let n = (p - a).cross(q - a);
            assert!(n.dot((a + p + q) / 3.0 - centre) > 0.0, "inward {t:?}");
        }
    }
}
