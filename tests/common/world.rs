//! Helpers shared by the `world_*` behaviour tests.

use glam::{Quat, Vec3};
use wobble::physics::world::closest_on_triangle;
use wobble::physics::world::{BodyHandle, DeformableDesc, Material, PlaneDesc, World, WorldConfig};
use wobble::physics::{build_soft_body, SoftBodyDesc, SpringKindParams};

/// Positions and indices of an axis-aligned cube of side `size` centred on `centre`, each face
/// split into `n x n` quads, counter-clockwise seen from outside.
pub fn cube_mesh(size: f32, n: u32, centre: Vec3) -> (Vec<Vec3>, Vec<u32>) {
    let shape = wobble::scene::shapes::cube_grid(n);
    let pos = shape
        .positions
        .iter()
        .map(|&p| p * (0.5 * size) + centre)
        .collect();
    (pos, shape.indices)
}

/// The game's jelly cube (`add_jelly`) of side `size` at `centre`, turned by `turn` about it,
/// moving at `velocity`, with springs of `stiffness` N/m.
pub fn game_jelly(
    world: &mut World,
    size: f32,
    centre: Vec3,
    turn: Quat,
    velocity: Vec3,
    stiffness: f32,
) -> BodyHandle {
    let desc = jelly_cube_desc(size, centre, velocity, stiffness);
    let h = wobble::game::add_jelly(world, &desc).expect("jelly").handle;
    let mut mesh = world.mesh(h).expect("mesh").clone();
    for p in &mut mesh.particles.pos {
        *p = centre + turn * (*p - centre);
    }
    *world.mesh_mut(h).expect("mesh") = mesh;
    h
}

/// The scene description of a game jelly cube of side `size` at `centre`.
pub fn jelly_cube_desc(
    size: f32,
    centre: Vec3,
    velocity: Vec3,
    stiffness: f32,
) -> wobble::scene::JellyDesc {
    wobble::scene::JellyDesc {
        shape: Some(wobble::scene::JellyShape::Cube),
        mesh: None,
        node: None,
        open: false,
        centre: centre.to_array(),
        size,
        color: [0.5; 3],
        normals: wobble::scene::NormalMode::Face,
        crease_degrees: 60.0,
        stiffness,
        velocity: velocity.to_array(),
    }
}

/// A stiff soft cube ready to add to a world.
pub fn soft_cube(size: f32, centre: Vec3, thickness: f32, material: Material) -> DeformableDesc {
    let (pos, idx) = cube_mesh(size, 2, centre);
    let desc = SoftBodyDesc {
        particle_mass: 0.05,
        centre_mass: 0.05,
        surface: SpringKindParams::new(6000.0, 4.0),
        diagonal: SpringKindParams::new(6000.0, 4.0),
        volume: SpringKindParams::new(3000.0, 4.0),
        ..SoftBodyDesc::default()
    };
    let body = build_soft_body(&pos, &idx, &desc).expect("cube builds");
    DeformableDesc::soft(body, thickness, material)
}

/// A stiff soft cube turned by `rotation` about its centre.
pub fn soft_cube_turned(
    size: f32,
    centre: Vec3,
    rotation: glam::Quat,
    thickness: f32,
    material: Material,
) -> DeformableDesc {
    let mut d = soft_cube(size, centre, thickness, material);
    for p in &mut d.mesh.particles.pos {
        *p = centre + rotation * (*p - centre);
    }
    d
}

/// A world with a ground plane at y = 0.
pub fn world_with_ground(config: WorldConfig, material: Material) -> World {
    let mut world = World::new(config).expect("world");
    world
        .add_plane(&PlaneDesc {
            normal: Vec3::Y,
            offset: 0.0,
            material,
        })
        .expect("plane");
    world
}

/// Mean particle position of a deformable body.
pub fn centroid(world: &World, h: BodyHandle) -> Vec3 {
    let p = &world.mesh(h).expect("mesh").particles.pos;
    p.iter().copied().sum::<Vec3>() / p.len() as f32
}

/// How deep any particle of `a` lies inside convex soft body `b` (0 when none is inside), measured
/// against `b`'s face planes.
pub fn convex_penetration(world: &World, a: BodyHandle, b: BodyHandle) -> f32 {
    let pa = &world.mesh(a).expect("mesh").particles.pos;
    let mb = world.mesh(b).expect("mesh");
    let pb = &mb.particles.pos;
    let tris = world.triangles(b).expect("triangles");
    let mut worst = 0.0f32;
    // Only surface particles: a soft body's centre is inside by design.
    let mut on_surface = vec![false; pa.len()];
    for t in world.triangles(a).expect("triangles") {
        for &k in t {
            on_surface[k as usize] = true;
        }
    }
    for (&x, _) in pa.iter().zip(&on_surface).filter(|(_, &s)| s) {
        let mut depth = f32::MAX;
        for t in tris {
            let [p0, p1, p2] = t.map(|k| pb[k as usize]);
            let n = (p1 - p0).cross(p2 - p0).normalize();
            // Inside when behind every face; depth is the distance to the nearest face.
            depth = depth.min(-n.dot(x - p0));
        }
        worst = worst.max(depth);
    }
    worst
}

/// Smallest distance from a particle of `a` to a surface triangle of `b` (faces, edges, vertices).
pub fn surface_gap(world: &World, a: BodyHandle, b: BodyHandle) -> f32 {
    let pa = &world.mesh(a).expect("mesh").particles.pos;
    let pb = &world.mesh(b).expect("mesh").particles.pos;
    let tris = world.triangles(b).expect("triangles");
    let mut gap = f32::MAX;
    for &x in pa.iter().take(pa.len() - 1) {
        for t in tris {
            let [p0, p1, p2] = t.map(|k| pb[k as usize]);
            gap = gap.min((closest_on_triangle(x, p0, p1, p2).0 - x).length());
        }
    }
    gap
}

/// How deep point `x` lies inside convex soft body `b` (negative when outside).
pub fn point_depth(world: &World, b: BodyHandle, x: Vec3) -> f32 {
    let pb = &world.mesh(b).expect("mesh").particles.pos;
    let mut depth = f32::MAX;
    for t in world.triangles(b).expect("triangles") {
        let [p0, p1, p2] = t.map(|k| pb[k as usize]);
        let n = (p1 - p0).cross(p2 - p0).normalize();
        depth = depth.min(-n.dot(x - p0));
    }
    depth
}
