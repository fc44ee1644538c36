//! Distance from a point to the nearest solid surface: static colliders and the deforming
//! triangles of jellies and cloth (the camera keeps clear of both).

use super::Deformable;
use crate::physics::world::{closest_on_triangle, World};
use glam::Vec3;

/// Nearest surface within `reach` of `p`: signed distance (negative inside a static) and the
/// unit direction that leads out of it.
pub fn nearest_surface(
    world: &World,
    bodies: &[Deformable],
    p: Vec3,
    reach: f32,
) -> Option<(f32, Vec3)> {
    let mut best: Option<(f32, Vec3)> = None;
    let mut take = |d: f32, n: Vec3| {
        if d < reach && best.is_none_or(|(b, _)| d < b) {
            best = Some((d, n));
        }
    };
    world.static_hits(p, reach, |hit| take(hit.distance, hit.normal));
    for body in bodies {
        let Ok(mesh) = world.mesh(body.handle) else {
            continue;
        };
        let x = &mesh.particles.pos;
        // Cheap rejection: the body's box, grown by the reach.
        let (lo, hi) = x[..body.surface_particles.min(x.len())]
            .iter()
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), q| {
                (lo.min(*q), hi.max(*q))
            });
        if (p.clamp(lo, hi) - p).length_squared() > reach * reach {
            continue;
        }
        for t in body.triangles.iter() {
            let [a, b, c] = t.map(|i| x.get(i as usize).copied().unwrap_or(Vec3::ZERO));
            let (q, _) = closest_on_triangle(p, a, b, c);
            let d = p - q;
            let len = d.length();
            if len < reach {
                let n = if len > 1e-6 {
                    d / len
                } else {
                    (b - a).cross(c - a).normalize_or(Vec3::Y)
                };
                take(len, n);
            }
        }
    }
    best
}
