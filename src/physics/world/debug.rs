//! Read-only views of the world's internals for debug overlays (the last substep's contacts
//! and the broad phase's cells) and queries (energy, points, ground height, free space).

use glam::{Vec2, Vec3};

use super::body::Shape;
use super::contact::point_of;
use super::desc::DeformableKind;
use super::geometry::closest_on_triangle;
use super::narrow::inside_closed;
use super::statics::Static;
use super::World;

impl World {
    /// Every contact of the last substep as (point on its first side, normal, depth). The
    /// normal points from the second side towards the first.
    pub fn for_each_contact(&self, mut f: impl FnMut(Vec3, Vec3, f32)) {
        for c in &self.contacts {
            if let Some((p, _)) = point_of(&self.bodies, c.a, false) {
                f(p, c.normal, c.depth);
            }
        }
    }

    /// Every body's loose-quadtree cell as (min corner on the ground plane, side, the height
    /// of the body's lowest point). The cell's loose bounds are this square grown by half its
    /// side on every edge.
    pub fn for_each_broad_phase_cell(&self, mut f: impl FnMut(Vec2, f32, f32)) {
        for b in &self.bodies {
            if let Ok((depth, x, z)) = self.tree.location(b.proxy) {
                if let Some((min, side)) = self.tree.cell_square(depth, x, z) {
                    f(min, side, b.centre.y - b.radius);
                }
            }
        }
    }
}

impl World {
    /// Mechanical energy of the dynamic bodies: soft bodies' and cloths' kinetic, spring and
    /// gravitational energy, plus the balls' kinetic and gravitational energy (potential
    /// measured from y = 0), joules. The player's capsule is moved by its controller, not
    /// counted.
    pub fn energy(&self) -> f64 {
        let env = self.config.step.environment;
        let g = f64::from(-env.gravity.y);
        self.bodies
            .iter()
            .map(|b| match &b.shape {
                Shape::Deformable(d) => d.mesh.energy(&env),
                Shape::Ball(ball) if ball.inv_mass > 0.0 => {
                    let m = 1.0 / f64::from(ball.inv_mass);
                    0.5 * m * f64::from(ball.vel.length_squared()) + m * g * f64::from(ball.pos.y)
                }
                _ => 0.0,
            })
            .sum()
    }

    /// Calls `f` with every dynamic point of the world: each particle of every soft body and
    /// cloth, and each ball's centre; the second argument is the point's radius below which
    /// it may rest on a surface (a ball's radius, 0 for particles).
    pub fn for_each_point(&self, mut f: impl FnMut(Vec3, f32)) {
        for b in &self.bodies {
            match &b.shape {
                Shape::Deformable(d) => d.mesh.particles.pos.iter().for_each(|&p| f(p, 0.0)),
                Shape::Ball(ball) => f(ball.pos, ball.radius),
                Shape::Capsule(_) => {}
            }
        }
    }
}

impl World {
    /// Whether a ball of `radius` at `p` would touch a soft body: its surface within the body's
    /// skin of a surface triangle, or its centre inside a (convex) body. The game keeps a thrown
    /// ball clear of jellies with it: one placed inside is pushed out with energy.
    pub fn sphere_touches_soft_body(&self, p: Vec3, radius: f32) -> bool {
        self.bodies.iter().any(|b| {
            let Shape::Deformable(d) = &b.shape else {
                return false;
            };
            let reach = radius + d.thickness;
            if d.kind != DeformableKind::Soft || b.centre.distance(p) > b.radius + reach {
                return false;
            }
            let x = &d.mesh.particles.pos;
            inside_closed(x, &d.triangles, p)
                || d.triangles.iter().any(|t| {
                    let [a, b, c] = t.map(|k| x[k as usize]);
                    closest_on_triangle(p, a, b, c).0.distance_squared(p) <= reach * reach
                })
        })
    }

    /// The height of the ground under (x, z): the highest heightfield or upward-facing plane
    /// there, None when the world has neither. Boxes, spheres and meshes are not ground.
    pub fn ground_height(&self, x: f32, z: f32) -> Option<f32> {
        self.statics
            .iter()
            .filter_map(|s| match &s.shape {
                Static::Heightfield(h) => Some(h.height(x, z)),
                // Points on the plane satisfy normal . p = offset.
                Static::Plane { normal, offset } if normal.y > 1e-3 => {
                    Some((offset - normal.x * x - normal.z * z) / normal.y)
                }
                _ => None,
            })
            .reduce(f32::max)
    }
}
