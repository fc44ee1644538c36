//! A bounding-box tree over a deformable's surface triangles: built once from the rest shape
//! (median splits), refitted to the predicted positions every substep (topology never changes,
//! so a refit is one pass). The narrow phase asks it for the triangle nearest a point, which
//! costs a few box tests instead of one closest-point search per triangle: in a heap of jelly
//! every particle near a neighbour used to test all of the neighbour's triangles.

use glam::Vec3;

use super::geometry::closest_on_triangle;

/// Triangles per leaf.
const LEAF: usize = 4;
/// Deepest descent the query's fixed stack allows (a median tree of 2^40 triangles).
const STACK: usize = 64;

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: Vec3,
    hi: Vec3,
    /// Leaf: first triangle in `tris`; inner: index of the first child (the second follows).
    first: u32,
    /// Triangles in a leaf; 0 for an inner node.
    count: u32,
}

/// The tree. Nodes come after their parent, so refitting runs backwards.
#[derive(Debug, Clone, Default)]
pub(crate) struct TriTree {
    nodes: Vec<Node>,
    /// Triangles in leaf order.
    tris: Vec<[u32; 3]>,
    /// Their corners at the last refit, in the same order: a query reads one leaf's triangles
    /// from consecutive memory instead of gathering particles by index.
    corners: Vec<[Vec3; 3]>,
}

impl TriTree {
    /// Builds the tree over `triangles` at positions `pos`, then fits it to them.
    pub fn new(pos: &[Vec3], triangles: &[[u32; 3]]) -> Self {
        let mut tris = triangles.to_vec();
        let centroid = |t: &[u32; 3]| t.iter().map(|&k| pos[k as usize]).sum::<Vec3>() / 3.0;
        let mut tree = Self {
            nodes: Vec::with_capacity(2 * triangles.len() / LEAF + 1),
            tris: Vec::new(),
            corners: vec![[Vec3::ZERO; 3]; triangles.len()],
        };
        if !tris.is_empty() {
            tree.nodes.push(Node {
                lo: Vec3::ZERO,
                hi: Vec3::ZERO,
                first: 0,
                count: tris.len() as u32,
            });
            // Split nodes breadth-first so both children of a node sit side by side.
            let mut k = 0;
            while k < tree.nodes.len() {
                let Node { first, count, .. } = tree.nodes[k];
                if count as usize > LEAF {
                    let slice = &mut tris[first as usize..(first + count) as usize];
                    let (lo, hi) = slice.iter().fold(
                        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
                        |(lo, hi), t| (lo.min(centroid(t)), hi.max(centroid(t))),
                    );
                    let axis = (hi - lo).max_position();
                    let half = slice.len() / 2;
                    slice.select_nth_unstable_by(half, |a, b| {
                        centroid(a)[axis].total_cmp(&centroid(b)[axis])
                    });
                    let child = tree.nodes.len() as u32;
                    let half = half as u32;
                    tree.nodes.push(Node {
                        first,
                        count: half,
                        ..tree.nodes[k]
                    });
                    tree.nodes.push(Node {
                        first: first + half,
                        count: count - half,
                        ..tree.nodes[k]
                    });
                    tree.nodes[k].first = child;
                    tree.nodes[k].count = 0;
                }
                k += 1;
            }
        }
        tree.tris = tris;
        tree.refit(pos);
        tree
    }

    /// Fits every box to `pos` (leaves from their triangles, inner nodes from their children);
    /// queries answer at these positions until the next refit.
    pub fn refit(&mut self, pos: &[Vec3]) {
        for k in (0..self.nodes.len()).rev() {
            let n = self.nodes[k];
            let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
            if n.count > 0 {
                let leaf = n.first as usize..(n.first + n.count) as usize;
                for (t, corners) in self.tris[leaf.clone()].iter().zip(&mut self.corners[leaf]) {
                    // Corners in registers: min/max over a copied array read it back from the
                    // stack before the stores had landed (a quarter of the refit's time).
                    let (a, b, c) = (pos[t[0] as usize], pos[t[1] as usize], pos[t[2] as usize]);
                    *corners = [a, b, c];
                    lo = lo.min(a.min(b).min(c));
                    hi = hi.max(a.max(b).max(c));
                }
            } else {
                for c in &self.nodes[n.first as usize..n.first as usize + 2] {
                    lo = lo.min(c.lo);
                    hi = hi.max(c.hi);
                }
            }
            self.nodes[k].lo = lo;
            self.nodes[k].hi = hi;
        }
    }

    /// The box around every triangle (empty, inverted, without triangles).
    pub fn bounds(&self) -> (Vec3, Vec3) {
        self.nodes
            .first()
            .map_or((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |n| {
                (n.lo, n.hi)
            })
    }

    /// Calls `f` with every triangle in a leaf whose box overlaps `lo..hi`.
    pub fn for_each_in_box(&self, lo: Vec3, hi: Vec3, mut f: impl FnMut([u32; 3])) {
        let mut stack = [0u32; STACK];
        let mut top = usize::from(!self.nodes.is_empty());
        while top > 0 {
            top -= 1;
            let n = self.nodes[stack[top] as usize];
            if n.lo.cmpgt(hi).any() || n.hi.cmplt(lo).any() {
                continue;
            }
            if n.count == 0 {
                push_children(&mut stack, &mut top, n.first);
                continue;
            }
            for &tri in &self.tris[n.first as usize..(n.first + n.count) as usize] {
                f(tri);
            }
        }
    }

    /// Whether any triangle comes within `within` of `x`: stops at the first one found.
    pub fn any_within(&self, x: Vec3, within: f32) -> bool {
        let bound = within * within;
        let mut stack = NearStack::new(!self.nodes.is_empty());
        while let Some((k, _)) = stack.pop() {
            let n = self.nodes[k as usize];
            if n.count == 0 {
                self.push_nearer_last(&mut stack, n.first, x, bound);
                continue;
            }
            let leaf = n.first as usize..(n.first + n.count) as usize;
            for &[a, b, c] in &self.corners[leaf] {
                let normal = (b - a).cross(c - a);
                let s = normal.dot(x - a);
                if s * s > bound * normal.length_squared() {
                    continue;
                }
                let (q, _) = closest_on_triangle(x, a, b, c);
                if (x - q).length_squared() <= bound {
                    return true;
                }
            }
        }
        false
    }

    /// The triangle nearest `x` (faces, edges and vertices) within `within`, and the squared
    /// distance to it; ties (a point nearest a shared edge or vertex) go to the triangle that faces
    /// the point most directly, so a corner resting on a corner pushes along the top face's normal.
    /// Nearer boxes are searched first, so the bound shrinks early and prunes the rest.
    pub fn nearest(&self, x: Vec3, within: f32) -> Option<(f32, [u32; 3])> {
        // (squared distance, facing, triangle)
        let mut best: Option<(f32, f32, [u32; 3])> = None;
        let mut bound = within * within;
        // A little slack keeps near-ties reachable for the facing rule.
        let slack = 1.0 + 1e-4;
        let mut stack = NearStack::new(!self.nodes.is_empty());
        while let Some((k, gap2)) = stack.pop() {
            if gap2 > bound * slack {
                continue;
            }
            let n = self.nodes[k as usize];
            if n.count == 0 {
                self.push_nearer_last(&mut stack, n.first, x, bound * slack);
                continue;
            }
            let leaf = n.first as usize..(n.first + n.count) as usize;
            for (&[a, b, c], &tri) in self.corners[leaf.clone()].iter().zip(&self.tris[leaf]) {
                let normal = (b - a).cross(c - a);
                let s = normal.dot(x - a);
                // The plane test is a cheap filter: a far point needs no closest-point search.
                if s * s > bound * slack * normal.length_squared() {
                    continue;
                }
                let (q, _) = closest_on_triangle(x, a, b, c);
                let d2 = (x - q).length_squared();
                if d2 > within * within {
                    continue;
                }
                let facing = normal.dot(x - q) / (normal.length_squared() * d2).sqrt().max(1e-30);
                let better = match best {
                    None => true,
                    Some((b2, bf, _)) => {
                        d2 < b2 * (1.0 - 1e-4) || (d2 <= b2 * (1.0 + 1e-4) && facing > bf)
                    }
                };
                if better {
                    best = Some((d2, facing, tri));
                    bound = bound.min(d2);
                }
            }
        }
        best.map(|(d2, _, tri)| (d2, tri))
    }

    /// Pushes the children of an inner node (side by side from `first`) that lie within
    /// `bound` (squared) of `x`, the nearer one last so that it is searched first.
    fn push_nearer_last(&self, stack: &mut NearStack, first: u32, x: Vec3, bound: f32) {
        let gap2 = |k: u32| {
            let n = &self.nodes[k as usize];
            (n.lo - x).max(x - n.hi).max(Vec3::ZERO).length_squared()
        };
        let (g0, g1) = (gap2(first), gap2(first + 1));
        let (near, far) = if g1 < g0 {
            ((first + 1, g1), (first, g0))
        } else {
            ((first, g0), (first + 1, g1))
        };
        for (k, gap2) in [far, near] {
            if gap2 <= bound {
                stack.push(k, gap2);
            }
        }
    }
}

/// A nearest search's stack of nodes with their squared distance from the point. Nodes and
/// distances sit in separate arrays: an (index, distance) pair written as two 4-byte stores and
/// read back as one 8-byte load stalled the search on every pop.
struct NearStack {
    node: [u32; STACK],
    gap2: [f32; STACK],
    top: usize,
}

impl NearStack {
    /// Holding the root (node 0, distance 0) when `root`.
    fn new(root: bool) -> Self {
        Self {
            node: [0; STACK],
            gap2: [0.0; STACK],
            top: usize::from(root),
        }
    }

    fn push(&mut self, node: u32, gap2: f32) {
        if self.top < STACK {
            self.node[self.top] = node;
            self.gap2[self.top] = gap2;
            self.top += 1;
        }
    }

    fn pop(&mut self) -> Option<(u32, f32)> {
        self.top = self.top.checked_sub(1)?;
        Some((self.node[self.top], self.gap2[self.top]))
    }
}

/// Pushes an inner node's two children (side by side from `first`) onto a query's stack.
fn push_children(stack: &mut [u32; STACK], top: &mut usize, first: u32) {
    if *top + 2 <= STACK {
        stack[*top] = first;
        stack[*top + 1] = first + 1;
        *top += 2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::icosphere;

    /// The tree finds the same nearest distance (and the same answer to "any within") as testing
    /// every triangle, for points inside, on and around a sphere.
    #[test]
    fn nearest_matches_brute_force() {
        let s = icosphere(3);
        let tris: Vec<[u32; 3]> = s.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
        let mut pos = s.positions.clone();
        let tree0 = TriTree::new(&pos, &tris);
        // Deform, then refit: the tree must follow.
        for p in &mut pos {
            *p *= Vec3::new(1.5, 0.7, 1.0);
        }
        let mut tree = tree0.clone();
        tree.refit(&pos);
        let mut k = 0u32;
        for i in 0..400 {
            k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            let u = |s: u32| ((k >> s) & 1023) as f32 / 512.0 - 1.0;
            let x = Vec3::new(u(0), u(10), u(20)) * 2.0;
            let within = if i % 2 == 0 { f32::INFINITY } else { 0.3 };
            let brute = tris
                .iter()
                .map(|t| {
                    let [a, b, c] = t.map(|j| pos[j as usize]);
                    (x - closest_on_triangle(x, a, b, c).0).length_squared()
                })
                .fold(f32::MAX, f32::min);
            let found = tree.nearest(x, within).map(|(d2, _)| d2);
            if within.is_finite() && (brute - within * within).abs() > 1e-6 {
                let any = tree.any_within(x, within);
                assert_eq!(any, brute <= within * within, "{x}: any within {within}");
            }
            if brute <= within * within {
                let d2 = found.expect("a triangle within reach");
                assert!(
                    (d2 - brute).abs() <= 1e-4 * brute + 1e-9,
                    "{x}: {d2} vs {brute}"
                );
            } else {
                assert!(found.is_none(), "{x}: nothing is within {within}");
            }
        }
    }
}

#[cfg(test)]
mod speed {
    use super::*;

    #[test]
    #[ignore]
    fn query_speed() {
        let s = crate::scene::shapes::cube_grid(3);
        let b = crate::physics::build_soft_body(
            &s.positions,
            &s.indices,
            &crate::physics::SoftBodyDesc {
                scale: 0.25,
                ..Default::default()
            },
        )
        .unwrap();
        let pos = b.mesh.particles.pos.clone();
        let tree = TriTree::new(&pos, &b.triangles);
        let mut k = 1u32;
        let pts: Vec<Vec3> = (0..10000)
            .map(|_| {
                k = k.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                let u = |s: u32| ((k >> s) & 1023) as f32 / 512.0 - 1.0;
                Vec3::new(u(0), u(10), u(20)) * 0.3
            })
            .collect();
        let t = std::time::Instant::now();
        let mut found = 0;
        for _ in 0..20 {
            for &x in &pts {
                found += tree.nearest(x, 0.05).is_some() as u32;
            }
        }
        println!(
            "{} ns per query, {} found, {} nodes",
            t.elapsed().as_nanos() as f64 / 200000.0,
            found,
            tree.nodes.len()
        );
        let t = std::time::Instant::now();
        let mut found = 0;
        let mut tests = 0u64;
        for _ in 0..20 {
            for &x in &pts {
                let mut best = f32::MAX;
                for tri in &b.triangles {
                    let [a, bb, c] = tri.map(|k| pos[k as usize]);
                    let n = (bb - a).cross(c - a);
                    let s = n.dot(x - a);
                    if s * s > 0.0025 * n.length_squared() {
                        continue;
                    }
                    tests += 1;
                    let d = (closest_on_triangle(x, a, bb, c).0 - x).length_squared();
                    best = best.min(d);
                }
                found += (best <= 0.0025) as u32;
            }
        }
        println!(
            "brute {} ns per query, {} found, {} closest tests per query",
            t.elapsed().as_nanos() as f64 / 200000.0,
            found,
            tests as f64 / 200000.0
        );
    }
}
