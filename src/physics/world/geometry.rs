//! Closest-point queries shared by the narrow phase (Ericson, "Real-Time Collision Detection", 5.1).
//!
//! Only `+ - * /` and comparisons, so results are bit-identical on every IEEE platform.

use glam::Vec3;

/// Closest point to `p` on triangle `abc` and its barycentric weights `(wa, wb, wc)`.
///
/// Faces, edges and vertices are all handled, so contacts at a mesh's edges are found too (the seed's
/// collision only tested faces and let edges through).
pub fn closest_on_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> (Vec3, [f32; 3]) {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return (a, [1.0, 0.0, 0.0]);
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return (b, [0.0, 1.0, 0.0]);
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let v = d1 / (d1 - d3);
        return (a + ab * v, [1.0 - v, v, 0.0]);
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return (c, [0.0, 0.0, 1.0]);
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let w = d2 / (d2 - d6);
        return (a + ac * w, [1.0 - w, 0.0, w]);
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        let w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return (b + (c - b) * w, [0.0, 1.0 - w, w]);
    }
    let denom = 1.0 / (va + vb + vc);
    let v = vb * denom;
    let w = vc * denom;
    (a + ab * v + ac * w, [1.0 - v - w, v, w])
}

/// Closest point to `p` on the segment `a..b`, and its parameter in `[0, 1]`.
pub fn closest_on_segment(p: Vec3, a: Vec3, b: Vec3) -> (Vec3, f32) {
    let ab = b - a;
    let len2 = ab.dot(ab);
    if len2 <= 0.0 {
        return (a, 0.0);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    (a + ab * t, t)
}

/// Unit normal of triangle `abc` (counter-clockwise front), or zero for a degenerate triangle.
pub fn triangle_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let n = (b - a).cross(c - a);
    let l2 = n.dot(n);
    if l2 > 0.0 {
        n * (1.0 / l2.sqrt())
    } else {
        Vec3::ZERO
    }
}

/// `v / |v|` and `|v|`, or `fallback` and 0 when `v` is (nearly) zero.
pub fn direction_or(v: Vec3, fallback: Vec3) -> (Vec3, f32) {
    let l2 = v.dot(v);
    if l2 > 1e-24 {
        let l = l2.sqrt();
        (v * (1.0 / l), l)
    } else {
        (fallback, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_edge_and_vertex_regions() {
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Z);
        let (q, w) = closest_on_triangle(Vec3::new(0.2, 1.0, 0.2), a, b, c);
        assert!((q - Vec3::new(0.2, 0.0, 0.2)).length() < 1e-6);
        assert!((w[0] - 0.6).abs() < 1e-6);
        // Beyond the hypotenuse: the edge b-c.
        let (q, _) = closest_on_triangle(Vec3::new(1.0, 0.0, 1.0), a, b, c);
        assert!((q - Vec3::new(0.5, 0.0, 0.5)).length() < 1e-6);
        // Beyond vertex b.
        let (q, w) = closest_on_triangle(Vec3::new(2.0, -1.0, -0.5), a, b, c);
        assert_eq!((q, w), (b, [0.0, 1.0, 0.0]));
    }

    #[test]
    fn segment_clamps_to_ends() {
        let (q, t) = closest_on_segment(Vec3::new(3.0, 1.0, 0.0), Vec3::ZERO, Vec3::X);
        assert_eq!((q, t), (Vec3::X, 1.0));
    }
}
