//! The shadow-map mode, where the seed started: depth from each light (one orthographic map for
//! the sun, six perspective faces for a point light), compared in the light pass. It draws the
//! same casters as the volumes, so the two modes can be compared side by side.

use glam::camera::rh::{proj::directx, view::look_at_mat4};
use glam::{Mat4, Vec3};

/// Side of the sun's map, texels.
pub const SUN_MAP_SIZE: u32 = 2048;
/// Side of one face of a point light's map, texels.
pub const FACE_MAP_SIZE: u32 = 512;
/// Matrices the light shader can read: the sun's, then six per point light.
pub const MAX_SHADOW_MATRICES: usize = 48;
/// Depth format of the maps.
pub const SHADOW_MAP_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Offset of one caster-pass matrix in its dynamic uniform buffer.
pub const MATRIX_STRIDE: u64 = 256;
/// Normal offset, in texels, that keeps lit surfaces from shadowing themselves (acne).
const NORMAL_OFFSET_TEXELS: f32 = 1.5;
/// Near plane of a point light's faces, metres.
const FACE_NEAR: f32 = 0.05;

/// How shadows are made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ShadowMode {
    /// Stencil shadow volumes: exact, pixel-sharp edges (the default).
    #[default]
    Volumes,
    /// Shadow maps: filtered edges, resolution-bound, no volume geometry.
    Maps,
}

impl ShadowMode {
    /// Parses `volumes` or `maps`.
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "volumes" | "volume" => Some(Self::Volumes),
            "maps" | "map" => Some(Self::Maps),
            _ => None,
        }
    }

    /// The name `parse` accepts.
    pub fn name(self) -> &'static str {
        match self {
            Self::Volumes => "volumes",
            Self::Maps => "maps",
        }
    }
}

/// What the light shader needs to find a light's map: `params.yzw` of its uniform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapLookup {
    /// 0: no map (lit), 1: the sun's map, 2: a point light's six faces.
    pub kind: f32,
    /// World-space normal offset: metres (sun), or metres per metre of distance (point).
    pub normal_offset: f32,
    /// Index of its first matrix.
    pub first_matrix: f32,
}

impl MapLookup {
    /// No shadow map: the light pass relies on the stencil (or lights everything).
    pub const NONE: Self = Self {
        kind: 0.0,
        normal_offset: 0.0,
        first_matrix: 0.0,
    };
}

/// An orthographic light-space projection enclosing every caster sphere, looking along
/// `direction` (the way the sun's light travels); `None` without casters.
pub fn fit_sun(direction: Vec3, casters: impl Iterator<Item = (Vec3, f32)>) -> Option<(Mat4, f32)> {
    let dir = direction.normalize_or(Vec3::NEG_Y);
    let up = if dir.y.abs() > 0.99 { Vec3::Z } else { Vec3::Y };
    let view = look_at_mat4(Vec3::ZERO, dir, up);
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for (centre, radius) in casters {
        let c = view.transform_point3(centre);
        lo = lo.min(c - Vec3::splat(radius));
        hi = hi.max(c + Vec3::splat(radius));
    }
    if !(hi.x - lo.x > 1e-4 && hi.y - lo.y > 1e-4 && hi.z - lo.z > 1e-4) {
        return None;
    }
    // View space looks down -z: the nearest caster has the largest z.
    let proj = directx::orthographic(lo.x, hi.x, lo.y, hi.y, -hi.z, -lo.z);
    let texel = (hi.x - lo.x).max(hi.y - lo.y) / SUN_MAP_SIZE as f32;
    Some((proj * view, texel * NORMAL_OFFSET_TEXELS))
}

/// The six faces of a point light at `position` reaching `range`: +x, -x, +y, -y, +z, -z.
/// The light shader picks a face by the major axis of the direction from the light, so these
/// matrices are the only convention involved.
pub fn point_faces(position: Vec3, range: f32) -> ([Mat4; 6], f32) {
    let proj = directx::perspective(std::f32::consts::FRAC_PI_2, 1.0, FACE_NEAR, range.max(0.1));
    let axes = [
        Vec3::X,
        Vec3::NEG_X,
        Vec3::Y,
        Vec3::NEG_Y,
        Vec3::Z,
        Vec3::NEG_Z,
    ];
    let faces = axes.map(|axis| {
        let up = if axis.y != 0.0 { Vec3::Z } else { Vec3::Y };
        proj * look_at_mat4(position, position + axis, up)
    });
    // A face spans 2 d at distance d over its texels.
    (faces, 2.0 / FACE_MAP_SIZE as f32 * NORMAL_OFFSET_TEXELS)
}

/// The face of [`point_faces`] that direction `d` (from the light) falls on.
pub fn face_of(d: Vec3) -> usize {
    let a = d.abs();
    let (axis, positive) = if a.x >= a.y && a.x >= a.z {
        (0, d.x > 0.0)
    } else if a.y >= a.z {
        (1, d.y > 0.0)
    } else {
        (2, d.z > 0.0)
    };
    axis * 2 + usize::from(!positive)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(m: Mat4, p: Vec3) -> Vec3 {
        m.project_point3(p)
    }

    #[test]
    fn sun_fit_encloses_every_caster_in_depth_and_area() {
        let casters = [
            (Vec3::new(0.0, 1.0, 0.0), 1.0),
            (Vec3::new(5.0, 0.5, -3.0), 0.5),
        ];
        let (m, offset) = fit_sun(Vec3::new(-0.4, -1.0, -0.3), casters.into_iter()).unwrap();
        assert!(offset > 0.0);
        for (c, r) in casters {
            for d in [
                Vec3::X,
                Vec3::Y,
                Vec3::Z,
                Vec3::NEG_X,
                Vec3::NEG_Y,
                Vec3::NEG_Z,
            ] {
                let p = ndc(m, c + d * r * 0.99);
                assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{p}");
                assert!((0.0..=1.0).contains(&p.z), "{p}");
            }
        }
        assert!(fit_sun(Vec3::NEG_Y, std::iter::empty()).is_none());
    }

    #[test]
    fn a_point_falls_on_the_face_that_sees_it() {
        let light = Vec3::new(1.0, 2.0, 3.0);
        let (faces, _) = point_faces(light, 10.0);
        for d in [
            Vec3::new(2.0, 0.3, -0.5),
            Vec3::new(-1.0, 0.9, 0.2),
            Vec3::new(0.1, 3.0, -1.0),
            Vec3::new(0.4, -2.0, 1.5),
            Vec3::new(-0.5, 0.5, 4.0),
            Vec3::new(0.7, -0.2, -1.0),
        ] {
            let p = ndc(faces[face_of(d)], light + d);
            assert!(p.x.abs() <= 1.0 && p.y.abs() <= 1.0, "{d}: {p}");
            assert!((0.0..=1.0).contains(&p.z), "{d}: {p}");
        }
    }
}
