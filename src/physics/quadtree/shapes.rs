//! Exact ground-plane overlap tests shared by every broad phase (and by their tests), so all of
//! them agree bit for bit on what "overlapping" means.

use glam::Vec2;

/// Whether two circles overlap or touch.
pub fn circles_overlap(a: Vec2, ra: f32, b: Vec2, rb: f32) -> bool {
    let r = ra + rb;
    a.distance_squared(b) <= r * r
}

/// Whether a circle overlaps or touches the box `min..=max`. An inverted box (min > max on an
/// axis) overlaps nothing.
pub fn circle_overlaps_box(centre: Vec2, radius: f32, min: Vec2, max: Vec2) -> bool {
    if !(min.x <= max.x && min.y <= max.y) {
        return false;
    }
    let closest = centre.clamp(min, max);
    centre.distance_squared(closest) <= radius * radius
}

/// Whether a circle overlaps or touches the segment `origin + t * dir`, `0 <= t <= max_t`.
///
/// `max_t` may be infinite (a ray). A zero `dir` is the point `origin`. A negative or NaN `max_t`
/// touches nothing.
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
    let len2 = dir.length_squared();
    let t = if len2 > 0.0 {
        ((centre - origin).dot(dir) / len2).clamp(0.0, max_t)
    } else {
        0.0
    };
    // t is finite (clamped from a finite value, or 0), so `dir * t` has no 0 * inf.
    let closest = origin + dir * t;
    centre.distance_squared(closest) <= radius * radius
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
