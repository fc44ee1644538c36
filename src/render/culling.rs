//! What a light pass can skip: lights that reach nothing visible, and casters whose shadow
//! volumes cannot reach the view.

use crate::extract::LightKind;
use glam::{Mat4, Vec3, Vec4};

/// The view frustum's planes (left, right, bottom, top, near; the far plane is at infinity).
/// A point p is inside when `n.dot(p) + d >= 0` for every plane (n, d).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frustum {
    planes: [Vec4; 5],
}

impl Frustum {
    /// The planes of a `clip_from_world` with depth 0..1 (Gribb and Hartmann).
    pub fn from_clip_from_world(m: Mat4) -> Self {
        let rows = [m.row(0), m.row(1), m.row(2), m.row(3)];
        let planes = [
            rows[3] + rows[0],
            rows[3] - rows[0],
            rows[3] + rows[1],
            rows[3] - rows[1],
            rows[2],
        ];
        Self {
            planes: planes.map(|p| p / p.truncate().length().max(1e-12)),
        }
    }

    /// Whether a sphere may be visible.
    pub fn sees_sphere(&self, centre: Vec3, radius: f32) -> bool {
        self.planes
            .iter()
            .all(|p| p.truncate().dot(centre) + p.w >= -radius)
    }

    /// Whether a light can light anything in view: a point light's range must touch the
    /// frustum; a sun always can.
    pub fn sees_light(&self, light: &LightKind) -> bool {
        match *light {
            LightKind::Directional { .. } => true,
            LightKind::Point { position, range } => self.sees_sphere(position, range),
        }
    }

    /// Whether the shadow volume of a caster (bounding sphere `centre`, `radius`) can reach
    /// the view. It cannot when one plane has the caster outside and every shadow ray from
    /// the caster heads further out of it.
    pub fn sees_volume(&self, centre: Vec3, radius: f32, light: &LightKind) -> bool {
        let outside_for_good = |p: &Vec4| {
            let n = p.truncate();
            let caster_out = n.dot(centre) + p.w < -radius;
            let rays_leave = match *light {
                LightKind::Directional { to_light } => n.dot(-to_light) <= 0.0,
                LightKind::Point { position, .. } => n.dot(centre - position) + radius <= 0.0,
            };
            caster_out && rays_leave
        };
        !self.planes.iter().any(outside_for_good)
    }
}

/// The pixels a point light's range can touch, as a scissor rectangle `(x, y, width, height)`
/// within a `width` x `height` target: the screen bounds of the box around its range sphere.
/// The whole target when the box reaches behind the eye; `None` when it misses the target.
pub fn light_scissor(
    clip_from_world: Mat4,
    light: &LightKind,
    (width, height): (u32, u32),
) -> Option<(u32, u32, u32, u32)> {
    let LightKind::Point { position, range } = *light else {
        return Some((0, 0, width, height));
    };
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
    for corner in 0..8 {
        let sign = |bit: u32| if corner & bit != 0 { 1.0 } else { -1.0 };
        let p = position + Vec3::new(sign(1), sign(2), sign(4)) * range;
        let clip = clip_from_world * p.extend(1.0);
        if clip.w <= 1e-4 {
            return Some((0, 0, width, height));
        }
        let ndc = glam::Vec2::new(clip.x, clip.y) / clip.w;
        lo = lo.min(ndc);
        hi = hi.max(ndc);
    }
    let (w, h) = (width as f32, height as f32);
    // NDC y points up, pixel rows down.
    let x0 = ((lo.x * 0.5 + 0.5) * w).floor().clamp(0.0, w);
    let x1 = ((hi.x * 0.5 + 0.5) * w).ceil().clamp(0.0, w);
    let y0 = ((0.5 - hi.y * 0.5) * h).floor().clamp(0.0, h);
    let y1 = ((0.5 - lo.y * 0.5) * h).ceil().clamp(0.0, h);
    (x1 > x0 && y1 > y0).then_some((x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32))
}

/// Whether a point light reaches a caster's bounding sphere at all.
pub fn light_reaches(light: &LightKind, centre: Vec3, radius: f32) -> bool {
    match *light {
        LightKind::Directional { .. } => true,
        LightKind::Point { position, range } => position.distance(centre) <= range + radius,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frustum() -> Frustum {
        let view =
            glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let proj = glam::camera::rh::proj::directx::perspective_infinite(1.0, 1.0, 0.1);
        Frustum::from_clip_from_world(proj * view)
    }

    #[test]
    fn spheres_in_front_are_seen_and_behind_are_not() {
        let f = frustum();
        assert!(f.sees_sphere(Vec3::ZERO, 0.5));
        assert!(
            f.sees_sphere(Vec3::new(0.0, 0.0, -1000.0), 0.5),
            "far plane is at infinity"
        );
        assert!(!f.sees_sphere(Vec3::new(0.0, 0.0, 20.0), 1.0));
    }

    #[test]
    fn a_volume_behind_the_camera_pointing_away_is_culled_but_one_pointing_in_is_not() {
        let f = frustum();
        let behind = Vec3::new(0.0, 0.0, 20.0);
        let away = LightKind::Directional {
            to_light: Vec3::NEG_Z,
        };
        let towards = LightKind::Directional { to_light: Vec3::Z };
        assert!(!f.sees_volume(behind, 1.0, &away));
        assert!(f.sees_volume(behind, 1.0, &towards));
    }

    #[test]
    fn a_point_light_is_scissored_to_its_range_on_screen() {
        let view =
            glam::camera::rh::view::look_at_mat4(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, Vec3::Y);
        let proj = glam::camera::rh::proj::directx::perspective_infinite(1.0, 1.0, 0.1);
        let m = proj * view;
        let size = (200, 100);
        let small = LightKind::Point {
            position: Vec3::new(1.0, 0.0, 0.0),
            range: 0.5,
        };
        let (x, y, w, h) = light_scissor(m, &small, size).unwrap();
        // Right of centre, around the middle row, far smaller than the target.
        assert!(
            x > 100 && x + w <= 200 && y < 50 && y + h > 50,
            "{x} {y} {w} {h}"
        );
        assert!(w * h < 200 * 100 / 4);
        let around_eye = LightKind::Point {
            position: Vec3::new(0.0, 0.0, 5.0),
            range: 1.0,
        };
        assert_eq!(light_scissor(m, &around_eye, size), Some((0, 0, 200, 100)));
        let sun = LightKind::Directional { to_light: Vec3::Y };
        assert_eq!(light_scissor(m, &sun, size), Some((0, 0, 200, 100)));
    }

    #[test]
    fn point_lights_out_of_view_or_range_are_skipped() {
        let f = frustum();
        let hidden = LightKind::Point {
            position: Vec3::new(0.0, 0.0, 30.0),
            range: 5.0,
        };
        assert!(!f.sees_light(&hidden));
        assert!(!light_reaches(&hidden, Vec3::ZERO, 1.0));
        let near = LightKind::Point {
            position: Vec3::new(0.0, 2.0, 0.0),
            range: 5.0,
        };
        assert!(f.sees_light(&near));
        assert!(light_reaches(&near, Vec3::ZERO, 1.0));
    }
}
