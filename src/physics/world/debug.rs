//! Read-only views of the world's internals for debug overlays: the last substep's contacts
//! and the broad phase's cells.

use glam::{Vec2, Vec3};

use super::contact::point_of;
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
