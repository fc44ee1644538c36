//! Ground-plane overlap tests shared by every broad phase (and by their tests), so all of them
//! agree bit for bit on what "overlapping" means.
//!
//! The inputs are `f32`; the tests widen them to `f64` and work with differences of the inputs
//! (centre minus centre, centre minus box corner, centre minus ray origin), never with absolute
//! coordinates, so where the world sits does not matter. A difference of two `f32` values is exact
//! in `f64` (unless their magnitudes are more than 2^29 apart) and each product of differences
//! rounds once, so every answer is the one exact arithmetic on the given `f32` inputs would give,
//! unless the distance and the radius (or sum of radii) differ by less than about 1e-15 of the
//! sizes involved: the radii and the distance for two circles or a circle and a box, the radius
//! and the distance from the segment's origin to the centre for a segment. Nothing overflows or
//! underflows: every `f32` input squared, or a product of two such squares, is a normal `f64`.

use glam::Vec2;

/// `v` as `f64` `(x, z)`.
#[inline]
fn wide(v: Vec2) -> (f64, f64) {
    (f64::from(v.x), f64::from(v.y))
}

/// `a - b` in `f64`.
#[inline]
fn sub(a: Vec2, b: Vec2) -> (f64, f64) {
    let ((ax, az), (bx, bz)) = (wide(a), wide(b));
    (ax - bx, az - bz)
}

/// Whether two circles overlap or touch.
#[inline]
pub fn circles_overlap(a: Vec2, ra: f32, b: Vec2, rb: f32) -> bool {
    let (dx, dz) = sub(a, b);
    let r = f64::from(ra) + f64::from(rb);
    dx * dx + dz * dz <= r * r
}

/// Whether a circle overlaps or touches the box `min..=max`. An inverted box (min > max on an
/// axis) overlaps nothing.
#[inline]
pub fn circle_overlaps_box(centre: Vec2, radius: f32, min: Vec2, max: Vec2) -> bool {
    if !(min.x <= max.x && min.y <= max.y) {
        return false;
    }
    // Clamping picks one of the f32 inputs per axis, so the closest point is exact.
    let (dx, dz) = sub(centre, centre.clamp(min, max));
    let r = f64::from(radius);
    dx * dx + dz * dz <= r * r
}

/// Whether a circle overlaps or touches the segment `origin + t * dir`, `0 <= t <= max_t`.
///
/// `max_t` may be infinite (a ray). A zero `dir` is the point `origin`. A negative or NaN `max_t`
/// touches nothing.
#[inline]
pub fn circle_overlaps_segment(
    centre: Vec2,
    radius: f32,
    origin: Vec2,
    dir: Vec2,
    max_t: f32,
) -> bool {
    if max_t.is_nan() || max_t < 0.0 {
        return false;
    }
    // Everything relative to the origin: w runs from the origin to the centre.
    let (wx, wz) = sub(centre, origin);
    let (dx, dz) = wide(dir);
    let r2 = f64::from(radius) * f64::from(radius);
    let len2 = dx * dx + dz * dz;
    // The closest point of the line is at t = proj / len2.
    let proj = wx * dx + wz * dz;
    if len2 == 0.0 || proj <= 0.0 {
        // The origin is the closest point.
        return wx * wx + wz * wz <= r2;
    }
    let max_t = f64::from(max_t);
    if proj >= max_t * len2 {
        // The far end (never for an infinite max_t); dir * max_t is exact in f64.
        let (ex, ez) = (wx - dx * max_t, wz - dz * max_t);
        return ex * ex + ez * ez <= r2;
    }
    // Inside: the squared distance to the line is cross^2 / len2, with no closest point rounded.
    let cross = wx * dz - wz * dx;
    cross * cross <= r2 * len2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn touching_circles_overlap() {
        assert!(circles_overlap(Vec2::ZERO, 1.0, Vec2::new(2.0, 0.0), 1.0));
        assert!(!circles_overlap(Vec2::ZERO, 1.0, Vec2::new(2.01, 0.0), 1.0));
    }

    #[test]
    fn huge_and_far_circles_are_exact() {
        // 5.1 m apart at 1e8 m radii, which the f32 squares (4.3e9 apart there) called touching.
        let (a, b) = (Vec2::ZERO, Vec2::new(181_660_384.0, 83_663_056.0));
        assert!(!circles_overlap(a, 1e8, b, 1e8));
        assert!(circles_overlap(a, 1e8, b, 100_000_008.0));
        // Touching exactly, 1e6 m out (f32 spacing 6.25 cm there).
        let c = Vec2::new(1e6, -1e6);
        let d = c + Vec2::new(0.1875, 0.25);
        assert!(circles_overlap(c, 0.25, d, 0.0625));
        assert!(!circles_overlap(c, 0.25, d, 0.0624));
        let (min, max) = (d, d + Vec2::splat(1.0));
        assert!(circle_overlaps_box(c, 0.3125, min, max));
        assert!(!circle_overlaps_box(c, 0.3124, min, max));
    }

    #[test]
    fn segment_far_from_the_origin_is_exact() {
        // The ray passes through c; the circle's centre is 5 x 6.25 cm off it, perpendicular.
        let (c, dir) = (Vec2::new(1e6, -1e6), Vec2::new(3.0, 4.0));
        let o = c - dir * 100.0;
        let centre = c + Vec2::new(-0.25, 0.1875);
        assert!(circle_overlaps_segment(
            centre,
            0.3125,
            o,
            dir,
            f32::INFINITY
        ));
        assert!(!circle_overlaps_segment(
            centre,
            0.3124,
            o,
            dir,
            f32::INFINITY
        ));
        // Ending 2 units short of the foot of the perpendicular: the end is 10 m away.
        assert!(!circle_overlaps_segment(centre, 9.9, o, dir, 98.0));
        assert!(circle_overlaps_segment(centre, 10.01, o, dir, 98.0));
    }

    #[test]
    fn box_corner_uses_distance_not_extent() {
        let (min, max) = (Vec2::ZERO, Vec2::ONE);
        // Within 1 of both edges' lines but 1.41 from the corner.
        assert!(!circle_overlaps_box(Vec2::new(2.0, 2.0), 1.0, min, max));
        assert!(circle_overlaps_box(Vec2::new(1.5, 1.5), 1.0, min, max));
        assert!(circle_overlaps_box(Vec2::splat(0.5), 0.0, min, max));
        assert!(!circle_overlaps_box(Vec2::splat(0.5), 9.0, max, min));
    }

    #[test]
    fn segment_ends_and_infinite_rays() {
        let c = Vec2::new(5.0, 1.0);
        assert!(!circle_overlaps_segment(c, 0.5, Vec2::ZERO, Vec2::X, 4.0));
        let inf = f32::INFINITY;
        assert!(circle_overlaps_segment(c, 1.0, Vec2::ZERO, Vec2::X, inf));
        assert!(!circle_overlaps_segment(c, 1.0, Vec2::ZERO, Vec2::X, 4.0));
        assert!(circle_overlaps_segment(c, 1.0, Vec2::ZERO, Vec2::X, 5.0));
        // Behind the origin does not count.
        assert!(!circle_overlaps_segment(-c, 1.5, Vec2::ZERO, Vec2::X, 10.0));
        // A zero direction is a point.
        assert!(circle_overlaps_segment(
            c,
            1.0,
            Vec2::new(5.0, 0.0),
            Vec2::ZERO,
            1.0
        ));
        assert!(!circle_overlaps_segment(
            c,
            1.0,
            Vec2::ZERO,
            Vec2::X,
            f32::NAN
        ));
    }
}
