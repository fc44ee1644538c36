//! The pile problem (`wobble pile`, `cargo bench --bench pile`, the piles tests): the game's jelly
//! cubes dropped in layers into a pen of 20 cm static box walls on flat ground, stepped with the
//! game's default step. What it measures: contacts and cost per step while the heap forms, how deep
//! any particle ends up inside a wall or the ground, and how long the heap takes to sleep.

use glam::{Vec2, Vec3};

use crate::game::box_collider;
use crate::physics::world::{BodyHandle, Material, PlaneDesc, World, WorldConfig, WorldError};
use crate::scene::BoxDesc;

/// Thickness of the pen's walls, metres.
pub const WALL_THICKNESS: f32 = 0.2;
/// Height of the pen's walls, metres.
pub const WALL_HEIGHT: f32 = 4.5;

/// A pen whose inside is `2 * inner_half` metres square: 5 m for 200 cubes, growing with the
/// square root of the count so the heap keeps its height.
pub fn inner_half_for(cubes: u32) -> f32 {
    2.5 * (cubes as f32 / 200.0).sqrt().max(1.0)
}

/// The pen's four walls around the origin, inner faces at `±inner_half`.
pub fn pen_walls(inner_half: f32) -> Vec<BoxDesc> {
    let (t, h) = (WALL_THICKNESS * 0.5, WALL_HEIGHT * 0.5);
    let long = inner_half + WALL_THICKNESS;
    let along = |centre: [f32; 3], half_extents: [f32; 3]| BoxDesc {
        centre,
        half_extents,
        yaw_degrees: 0.0,
        pitch_degrees: 0.0,
        color: [0.72, 0.7, 0.66],
        casts_shadow: true,
    };
    let d = inner_half + t;
    vec![
        along([d, h, 0.0], [t, h, long]),
        along([-d, h, 0.0], [t, h, long]),
        along([0.0, h, d], [inner_half, h, t]),
        along([0.0, h, -d], [inner_half, h, t]),
    ]
}

/// The pen with its cubes.
pub struct Pen {
    /// Ground, walls and cubes.
    pub world: World,
    /// The cubes, in drop order.
    pub cubes: Vec<BodyHandle>,
    /// The walls (for measuring penetration).
    pub walls: Vec<BoxDesc>,
}

/// The world configuration of the pen: the game's default step, a quadtree over the pen.
pub fn pen_config(inner_half: f32) -> WorldConfig {
    let mut config = WorldConfig::default();
    config.quadtree.half_width = (4.0 * inner_half).max(16.0);
    config
}

impl Pen {
    /// An empty pen sized for `cubes` jellies, then the cubes.
    pub fn new(cubes: u32, config: WorldConfig) -> Result<Self, WorldError> {
        let inner_half = inner_half_for(cubes);
        let mut world = World::new(config)?;
        world.add_plane(&PlaneDesc {
            normal: Vec3::Y,
            offset: 0.0,
            material: Material {
                restitution: 0.2,
                friction: 0.7,
            },
        })?;
        let walls = pen_walls(inner_half);
        for w in &walls {
            world.add_trimesh(&box_collider(w))?;
        }
        let mut pen = Self {
            world,
            cubes: Vec::with_capacity(cubes as usize),
            walls,
        };
        pen.drop_cubes(cubes, 0.6)?;
        Ok(pen)
    }

    /// Adds `count` more cubes in layers from `base` metres up.
    pub fn drop_cubes(&mut self, count: u32, base: f32) -> Result<(), WorldError> {
        let first = self.cubes.len() as u32;
        let inner_half = self.walls[2].half_extents[0];
        let mut added = Vec::with_capacity(count as usize);
        crate::game::dropper::drop_jellies(
            &mut self.world,
            &mut added,
            (count, first),
            (Vec2::ZERO, inner_half),
            base,
            &crate::scene::JellyMaterialDesc::default(),
        )?;
        self.cubes.extend(added.iter().map(|d| d.handle));
        Ok(())
    }

    /// How deep the cubes' particles are inside the walls and the ground, and how many are
    /// outside the pen.
    pub fn penetration(&self) -> Penetration {
        let mut out = Penetration::default();
        for &h in &self.cubes {
            let Ok(mesh) = self.world.mesh(h) else {
                continue;
            };
            for &p in &mesh.particles.pos {
                out.below_ground = out.below_ground.max(-p.y);
                for w in &self.walls {
                    let c = Vec3::from_array(w.centre);
                    let e = Vec3::from_array(w.half_extents);
                    let depth = (e - (p - c).abs()).min_element();
                    if depth > 0.0 {
                        out.in_wall += 1;
                        out.wall_depth = out.wall_depth.max(depth);
                    }
                }
                let outer = self.walls[0].centre[0] + self.walls[0].half_extents[0];
                if p.x.abs() > outer || p.z.abs() > outer {
                    out.outside += 1;
                }
            }
        }
        out
    }
}

/// How far the pen's particles went into its walls and ground.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Penetration {
    /// Deepest particle centre inside a wall, metres.
    pub wall_depth: f32,
    /// Particles whose centre is inside a wall.
    pub in_wall: u32,
    /// Deepest particle centre below the ground, metres (0 when none is).
    pub below_ground: f32,
    /// Particles beyond a wall's outer face (thrown over it: passing through would have been
    /// seen inside it, the walls being thicker than a step's travel).
    pub outside: u32,
}
