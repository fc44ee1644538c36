//! The quadtree and the uniform grid agree exactly with brute force on random worlds: no
//! overlapping pair or query hit is ever missed (or invented), including objects outside the
//! world, objects wider than the world, points, and objects on cell boundaries, after random
//! moves and removals. The shared overlap tests agree with an f64 reference, and so do all three
//! broad phases in worlds centred up to 1e6 m from the origin at depth 12 (`far_worlds_*`). Also:
//! once built, moves, queries and pair finding allocate nothing.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use glam::{Vec2, Vec3};
use proptest::prelude::*;
use wobble::physics::quadtree::{
    circle_overlaps_box, circle_overlaps_segment, circles_overlap, BroadPhase, BruteForce,
    ObjectId, Quadtree, QuadtreeDesc, UniformGrid, UniformGridDesc,
};

/// Counts this thread's allocations (tests run on several threads at once).
struct CountingAlloc;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

// SAFETY: forwards every call unchanged to the system allocator; only counts.
unsafe impl GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// World used by the property tests: x in [-47, 53], z in [-57, 43].
const CENTRE: Vec2 = Vec2::new(3.0, -7.0);
const HALF_WIDTH: f32 = 50.0;

#[derive(Debug, Clone, Copy)]
struct Sphere {
    centre: Vec3,
    radius: f32,
}

fn coord(centre: f32) -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => (centre - 55.0)..(centre + 55.0),
        // A crowd, so that many objects overlap.
        4 => (centre - 8.0)..(centre + 8.0),
        // Exactly on the cell boundaries of depths 0..=4.
        2 => (-16i32..=16).prop_map(move |k| centre + k as f32 * 6.25),
        // Outside, near and far.
        1 => (centre + 45.0)..(centre + 400.0),
        1 => (centre - 400.0)..(centre - 45.0),
        1 => -1e6f32..1e6,
    ]
}

fn radius() -> impl Strategy<Value = f32> {
    prop_oneof![
        5 => 0.05f32..3.0,
        1 => Just(0.0f32),
        1 => 0.0f32..0.01,
        // Exactly the reach of a depth: the boundary of the depth formula.
        1 => (0u32..8).prop_map(|k| HALF_WIDTH / (1u32 << k) as f32),
        1 => 5.0f32..40.0,
        1 => 50.0f32..500.0,
    ]
}

fn sphere() -> impl Strategy<Value = Sphere> {
    (coord(CENTRE.x), -5.0f32..5.0, coord(CENTRE.y), radius()).prop_map(|(x, y, z, radius)| {
        Sphere {
            centre: Vec3::new(x, y, z),
            radius,
        }
    })
}

#[derive(Debug, Clone)]
enum Op {
    Insert(Sphere),
    /// Moves the k-th live object (modulo the count).
    Move(usize, Sphere),
    /// Nudges the k-th live object a little, as a physics step would.
    Nudge(usize, Vec2),
    Remove(usize),
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        2 => sphere().prop_map(Op::Insert),
        3 => (any::<usize>(), sphere()).prop_map(|(k, s)| Op::Move(k, s)),
        3 => (any::<usize>(), -1.0f32..1.0, -1.0f32..1.0).prop_map(|(k, x, z)| Op::Nudge(k, Vec2::new(x, z))),
        2 => any::<usize>().prop_map(Op::Remove),
    ]
}

#[derive(Debug, Clone)]
enum Query {
    Circle(Vec2, f32),
    Box(Vec2, Vec2),
    Ray(Vec2, Vec2, f32),
}

fn query() -> impl Strategy<Value = Query> {
    let point = || (coord(CENTRE.x), coord(CENTRE.y)).prop_map(|(x, z)| Vec2::new(x, z));
    let t_max = prop_oneof![3 => 0.0f32..150.0, 1 => Just(f32::INFINITY), 1 => Just(0.0f32)];
    let dir = prop_oneof![
        4 => (-1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, z)| Vec2::new(x, z)),
        1 => Just(Vec2::X),
        1 => Just(Vec2::new(0.0, -1.0)),
        1 => Just(Vec2::ZERO),
    ];
    prop_oneof![
        (point(), radius()).prop_map(|(c, r)| Query::Circle(c, r)),
        (point(), 0.0f32..60.0, 0.0f32..60.0)
            .prop_map(|(a, w, h)| Query::Box(a, a + Vec2::new(w, h))),
        (point(), dir, t_max).prop_map(|(o, d, t)| Query::Ray(o, d, t)),
    ]
}

/// The same objects in every broad phase, plus the plain list the oracle reads.
struct Worlds {
    tree: Quadtree,
    grid: UniformGrid,
    brute: BruteForce,
    /// Live objects: (user id, sphere, handles in tree / grid / brute).
    live: Vec<(u32, Sphere, [ObjectId; 3])>,
    next_user: u32,
}

impl Worlds {
    fn new(max_depth: u8, cells_per_side: u32) -> Self {
        let tree = Quadtree::new(&QuadtreeDesc {
            centre: CENTRE,
            half_width: HALF_WIDTH,
            max_depth,
        });
        let grid = UniformGrid::new(&UniformGridDesc {
            centre: CENTRE,
            half_width: HALF_WIDTH,
            cells_per_side,
        });
        Self {
            tree: tree.unwrap(),
            grid: grid.unwrap(),
            brute: BruteForce::new(),
            live: Vec::new(),
            next_user: 0,
        }
    }

    fn apply(&mut self, op: &Op) {
        let n = self.live.len();
        match *op {
            Op::Insert(s) => {
                let user = self.next_user;
                self.next_user += 1;
                let ids = [
                    self.tree.insert(s.centre, s.radius, user).unwrap(),
                    self.grid.insert(s.centre, s.radius, user).unwrap(),
                    self.brute.insert(s.centre, s.radius, user).unwrap(),
                ];
                self.live.push((user, s, ids));
            }
            Op::Move(k, s) if n > 0 => self.move_to(k % n, s),
            Op::Nudge(k, d) if n > 0 => {
                let mut s = self.live[k % n].1;
                s.centre += Vec3::new(d.x, 0.0, d.y);
                self.move_to(k % n, s);
            }
            Op::Remove(k) if n > 0 => {
                let (user, _, ids) = self.live.swap_remove(k % n);
                assert_eq!(self.tree.remove(ids[0]), Ok(user));
                assert_eq!(self.grid.remove(ids[1]), Ok(user));
                assert_eq!(self.brute.remove(ids[2]), Ok(user));
            }
            _ => {}
        }
    }

    fn move_to(&mut self, i: usize, s: Sphere) {
        let (_, old, ids) = &mut self.live[i];
        *old = s;
        self.tree.move_object(ids[0], s.centre, s.radius).unwrap();
        self.grid.move_object(ids[1], s.centre, s.radius).unwrap();
        self.brute.move_object(ids[2], s.centre, s.radius).unwrap();
    }

    fn oracle_pairs(&self) -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for (i, (ua, a, _)) in self.live.iter().enumerate() {
            for (ub, b, _) in &self.live[i + 1..] {
                let (ca, cb) = (xz(a.centre), xz(b.centre));
                let hit = circles_overlap(ca, a.radius, cb, b.radius);
                agrees(hit, reference::circles(ca, a.radius, cb, b.radius));
                if hit {
                    out.push((*ua.min(ub), *ua.max(ub)));
                }
            }
        }
        out.sort_unstable();
        out
    }

    fn oracle_query(&self, q: &Query) -> Vec<u32> {
        let hit = |s: &Sphere| {
            let (c, r) = (xz(s.centre), s.radius);
            let (hit, expected) = match *q {
                Query::Circle(p, pr) => (
                    circles_overlap(c, r, p, pr),
                    reference::circles(c, r, p, pr),
                ),
                Query::Box(min, max) => (
                    circle_overlaps_box(c, r, min, max),
                    reference::circle_box(c, r, min, max),
                ),
                Query::Ray(o, d, t) => (
                    circle_overlaps_segment(c, r, o, d, t),
                    reference::circle_segment(c, r, o, d, t),
                ),
            };
            agrees(hit, expected);
            hit
        };
        let mut out: Vec<u32> = self
            .live
            .iter()
            .filter(|(_, s, _)| hit(s))
            .map(|(u, _, _)| *u)
            .collect();
        out.sort_unstable();
        out
    }
}

/// The shared filter's answer agrees with the f64 reference (outside its knife-edge band).
fn agrees(hit: bool, expected: Option<bool>) {
    if let Some(e) = expected {
        assert_eq!(hit, e, "the overlap test disagrees with the f64 reference");
    }
}

fn xz(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.z)
}

fn sorted_pairs(b: &impl BroadPhase) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    b.pairs_into(&mut out);
    assert!(out.iter().all(|&(a, b)| a <= b), "pairs must be ordered");
    out.sort_unstable();
    out
}

fn sorted_query(b: &impl BroadPhase, q: &Query) -> Vec<u32> {
    let mut out = Vec::new();
    match *q {
        Query::Circle(c, r) => b.query_sphere(Vec3::new(c.x, 9.0, c.y), r, &mut out),
        Query::Box(min, max) => b.query_box(min, max, &mut out),
        Query::Ray(o, d, t) => b.query_ray_3d(
            Vec3::new(o.x, 1.0, o.y),
            Vec3::new(d.x, -0.5, d.y),
            t,
            &mut out,
        ),
    }
    out.sort_unstable();
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn pairs_and_queries_match_brute_force(
        max_depth in 0u8..=7,
        cells_per_side in 1u32..=40,
        initial in prop::collection::vec(sphere(), 0..60),
        ops in prop::collection::vec(op(), 0..40),
        queries in prop::collection::vec(query(), 1..12),
    ) {
        let mut w = Worlds::new(max_depth, cells_per_side);
        for s in &initial {
            w.apply(&Op::Insert(*s));
        }
        for op in &ops {
            w.apply(op);
        }
        prop_assert_eq!(w.tree.len(), w.live.len());
        let expected = w.oracle_pairs();
        prop_assert_eq!(&sorted_pairs(&w.tree), &expected, "quadtree pairs");
        prop_assert_eq!(&sorted_pairs(&w.grid), &expected, "grid pairs");
        prop_assert_eq!(&sorted_pairs(&w.brute), &expected, "brute-force pairs");
        for q in &queries {
            let expected = w.oracle_query(q);
            prop_assert_eq!(&sorted_query(&w.tree, q), &expected, "quadtree {:?}", q);
            prop_assert_eq!(&sorted_query(&w.grid, q), &expected, "grid {:?}", q);
            prop_assert_eq!(&sorted_query(&w.brute, q), &expected, "brute force {:?}", q);
        }
    }

    /// Objects exactly as wide as their cells allow (or a hair less), on a lattice of cell edges
    /// and centres at one depth: pairs that touch across a cell edge, the case looseness exists for.
    #[test]
    fn objects_that_just_fit_their_cells_are_found(
        depth in 1u8..=6,
        extra_depth in 0u8..=2,
        cells_per_side in 1u32..=40,
        objects in prop::collection::vec(
            (0u32..=130, 0u32..=130, prop::sample::select(vec![1.0f32, 0.999, 0.5, 0.01, 1.001]), -1.0f32..1.0, any::<bool>()),
            1..80,
        ),
        queries in prop::collection::vec(query(), 1..6),
    ) {
        let cells = (1u32 << depth) as f32;
        let reach = HALF_WIDTH / cells;
        let mut w = Worlds::new(depth + extra_depth, cells_per_side);
        for (kx, kz, scale, jitter, jittered) in objects {
            // Half-cell lattice: kx even is a cell edge, odd a cell centre (past 2 * cells: outside).
            let at = |k: u32, min: f32| min + k as f32 * reach + if jittered { jitter * 0.02 * reach } else { 0.0 };
            let x = at(kx % (2 * cells as u32 + 3), CENTRE.x - HALF_WIDTH);
            let z = at(kz % (2 * cells as u32 + 3), CENTRE.y - HALF_WIDTH);
            w.apply(&Op::Insert(Sphere { centre: Vec3::new(x, 0.0, z), radius: reach * scale }));
        }
        let expected = w.oracle_pairs();
        prop_assert_eq!(&sorted_pairs(&w.tree), &expected, "quadtree pairs");
        prop_assert_eq!(&sorted_pairs(&w.grid), &expected, "grid pairs");
        for q in &queries {
            let expected = w.oracle_query(q);
            prop_assert_eq!(&sorted_query(&w.tree, q), &expected, "quadtree {:?}", q);
            prop_assert_eq!(&sorted_query(&w.grid, q), &expected, "grid {:?}", q);
        }
    }

    #[test]
    fn same_history_gives_same_pair_order(
        initial in prop::collection::vec(sphere(), 0..60),
        ops in prop::collection::vec(op(), 0..40),
    ) {
        let run = || {
            let mut w = Worlds::new(6, 16);
            for s in &initial {
                w.apply(&Op::Insert(*s));
            }
            for op in &ops {
                w.apply(op);
            }
            let (mut t, mut g) = (Vec::new(), Vec::new());
            w.tree.pairs_into(&mut t);
            w.grid.pairs_into(&mut g);
            (t, g)
        };
        prop_assert_eq!(run(), run());
    }
}

/// A tiny deterministic generator, so the allocation test needs no proptest machinery.
fn lcg(state: &mut u64) -> f32 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 40) as f32 / (1u64 << 24) as f32
}

#[test]
fn moves_queries_and_pairs_do_not_allocate_once_built() {
    let mut tree = Quadtree::new(&QuadtreeDesc::default()).unwrap();
    let mut seed = 7u64;
    let mut ids = Vec::new();
    for user in 0..3000 {
        let c = Vec3::new(
            lcg(&mut seed) * 220.0 - 110.0,
            0.0,
            lcg(&mut seed) * 220.0 - 110.0,
        );
        ids.push((tree.insert(c, 0.2 + lcg(&mut seed) * 1.8, user).unwrap(), c));
    }
    let (mut hits, mut pairs) = (Vec::with_capacity(3000), Vec::with_capacity(100_000));
    let before = allocations();
    for step in 0..20 {
        for (id, c) in &mut ids {
            *c += Vec3::new(lcg(&mut seed) - 0.5, 0.0, lcg(&mut seed) - 0.5) * 0.2;
            tree.move_object(*id, *c, 0.2 + (step % 3) as f32 * 0.5)
                .unwrap();
        }
        hits.clear();
        tree.query_circle(Vec2::new(10.0, 10.0), 15.0, &mut hits);
        tree.query_box(Vec2::new(-120.0, -5.0), Vec2::new(120.0, 5.0), &mut hits);
        tree.query_ray(
            Vec2::new(-150.0, -90.0),
            Vec2::new(1.0, 0.7),
            f32::INFINITY,
            &mut hits,
        );
        pairs.clear();
        tree.pairs_into(&mut pairs);
    }
    assert!(!pairs.is_empty() && !hits.is_empty());
    assert_eq!(
        allocations() - before,
        0,
        "the broad phase allocated in steady state"
    );
}

// ---------------------------------------------------------------------------------------------
// Far from the origin: every broad phase against an f64 reference.

/// The f64 reference: the broad phases' own `f32` inputs, widened to `f64`, tested with textbook
/// formulas (distances by square root, a segment's closest point by its clamped parameter),
/// written here independently of the library's filters.
///
/// `f64` arithmetic is not exact either, and the library evaluates other formulas, so exactly at
/// a knife edge the two may round to different answers. A verdict is therefore "clear" only when
/// the distance differs from the radius by more than [`reference::TOL`] times the sizes involved
/// (never the world's offset), or when every step was exact (checked); inside the band either
/// answer is accepted, and the far test checks that such cases stay rare.
mod reference {
    use glam::Vec2;

    /// Width of the knife-edge band, relative to the sizes named at each test. The library's and
    /// this module's rounding are both below 1e-15 of those sizes.
    pub const TOL: f64 = 1e-12;

    fn wide(v: Vec2) -> (f64, f64) {
        (f64::from(v.x), f64::from(v.y))
    }

    /// `Some(overlap)` when `distance` is clearly inside or beyond `radius`, `None` in the band.
    fn verdict(distance: f64, radius: f64, scale: f64) -> Option<bool> {
        let margin = distance - radius;
        if margin.abs() <= TOL * scale {
            None
        } else {
            Some(margin < 0.0)
        }
    }

    /// `x * x` if it is exact in `f64` (checked with a fused multiply-add, which rounds once).
    fn exact_square(x: f64) -> Option<f64> {
        let p = x * x;
        (x.mul_add(x, -p) == 0.0).then_some(p)
    }

    /// `a + b` if it is exact in `f64` (Knuth's two-sum error term is 0).
    fn exact_sum(a: f64, b: f64) -> Option<f64> {
        let s = a + b;
        let bb = s - a;
        ((a - (s - bb)) + (b - bb) == 0.0).then_some(s)
    }

    /// `|a - b| <= r` when every step is exact in `f64` (as for points on a lattice, objects
    /// exactly touching, a point in a box), so that exact knife edges get a clear verdict.
    fn exactly_within(a: (f64, f64), b: (f64, f64), r: f64) -> Option<bool> {
        let (dx, dz) = (exact_sum(a.0, -b.0)?, exact_sum(a.1, -b.1)?);
        let d2 = exact_sum(exact_square(dx)?, exact_square(dz)?)?;
        Some(d2 <= exact_square(r)?)
    }

    /// Two circles. Band: `TOL * (ra + rb + distance)`, about `2 TOL (ra + rb)` at the edge.
    pub fn circles(a: Vec2, ra: f32, b: Vec2, rb: f32) -> Option<bool> {
        let ((ax, az), (bx, bz)) = (wide(a), wide(b));
        let r = f64::from(ra) + f64::from(rb);
        if let Some(within) = exact_sum(f64::from(ra), f64::from(rb))
            .and_then(|r| exactly_within(wide(a), wide(b), r))
        {
            return Some(within);
        }
        let d = (ax - bx).hypot(az - bz);
        verdict(d, r, r + d)
    }

    /// A circle and the box `min..=max`. Band: `TOL * (radius + distance to the box)`.
    pub fn circle_box(c: Vec2, r: f32, min: Vec2, max: Vec2) -> Option<bool> {
        if !(min.x <= max.x && min.y <= max.y) {
            return Some(false);
        }
        let (cx, cz) = wide(c);
        let px = cx.clamp(f64::from(min.x), f64::from(max.x));
        let pz = cz.clamp(f64::from(min.y), f64::from(max.y));
        if let Some(within) = exactly_within((cx, cz), (px, pz), f64::from(r)) {
            return Some(within);
        }
        let d = (cx - px).hypot(cz - pz);
        verdict(d, f64::from(r), f64::from(r) + d)
    }

    /// A circle and the segment `o + t * dir`, `0 <= t <= max_t`. Band: `TOL * (radius +
    /// distance from the segment's origin to the centre)`: the rounding of a closest point grows
    /// with how far along the segment it lies.
    pub fn circle_segment(c: Vec2, r: f32, o: Vec2, dir: Vec2, max_t: f32) -> Option<bool> {
        if max_t.is_nan() || max_t < 0.0 {
            return Some(false);
        }
        let ((cx, cz), (ox, oz), (dx, dz)) = (wide(c), wide(o), wide(dir));
        if (cx, cz) == (ox, oz) {
            return Some(true);
        }
        let (wx, wz) = (cx - ox, cz - oz);
        let len2 = dx * dx + dz * dz;
        let t = if len2 > 0.0 {
            ((wx * dx + wz * dz) / len2).clamp(0.0, f64::from(max_t))
        } else {
            0.0
        };
        // A closest point computed as the centre itself may be a rounding: a distance of 0 is
        // clear only for a radius outside the band.
        let d = (dx * t - wx).hypot(dz * t - wz);
        let scale = f64::from(r) + wx.hypot(wz);
        if d == 0.0 {
            return (f64::from(r) > TOL * scale).then_some(true);
        }
        verdict(d, f64::from(r), scale)
    }
}

/// How a reported set compares with the reference.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
struct Score {
    /// Verdicts compared.
    checked: u64,
    /// Clearly overlapping, not reported.
    missed: u64,
    /// Clearly apart, reported.
    invented: u64,
    /// Inside the knife-edge band (either answer accepted).
    knife_edge: u64,
}

impl Score {
    fn add(&mut self, expected: Option<bool>, reported: bool) {
        self.checked += 1;
        match (expected, reported) {
            (None, _) => self.knife_edge += 1,
            (Some(true), false) => self.missed += 1,
            (Some(false), true) => self.invented += 1,
            _ => {}
        }
    }

    fn merge(&mut self, other: &Score) {
        self.checked += other.checked;
        self.missed += other.missed;
        self.invented += other.invented;
        self.knife_edge += other.knife_edge;
    }

    fn wrong(&self) -> u64 {
        self.missed + self.invented
    }
}

/// A live object as the far tests see it: (user id, centre x z, radius).
type Obj = (u32, Vec2, f32);

/// Scores what a broad phase reported (sorted) against the reference verdicts.
fn score<T: Ord>(expected: &[(T, Option<bool>)], reported: &[T]) -> Score {
    let mut s = Score::default();
    for (key, verdict) in expected {
        s.add(*verdict, reported.binary_search(key).is_ok());
    }
    s
}

/// The far worlds: 200 m across, depth 12 (5 cm cells, finer than `f32`'s 6 cm spacing at 1e6 m).
const FAR_HALF_WIDTH: f32 = 100.0;
const FAR_DEPTH: u8 = 12;
/// The grid's cells (0.78 m): every object too big for a cell searches all of them for pairs,
/// which a finer grid makes slow in debug.
const FAR_GRID_CELLS: u32 = 256;
/// World centres: the origin, then 1e3, 1e5 and 1e6 m away, with both signs on each axis.
const FAR_CENTRES: [Vec2; 7] = [
    Vec2::ZERO,
    Vec2::new(1e3, -1e3),
    Vec2::new(-1e3, 1e3),
    Vec2::new(1e5, -1e5),
    Vec2::new(-1e5, 1e5),
    Vec2::new(1e6, -1e6),
    Vec2::new(-1e6, 1e6),
];

/// A quadtree, a grid and brute force over one far world, reused from case to case (a depth-12
/// tree is 89 MB of cells).
struct Far {
    centre: Vec2,
    tree: Quadtree,
    grid: UniformGrid,
    brute: BruteForce,
    live: Vec<(Obj, [ObjectId; 3])>,
    next_user: u32,
}

impl Far {
    fn new(centre: Vec2) -> Self {
        let tree = Quadtree::new(&QuadtreeDesc {
            centre,
            half_width: FAR_HALF_WIDTH,
            max_depth: FAR_DEPTH,
        });
        let grid = UniformGrid::new(&UniformGridDesc {
            centre,
            half_width: FAR_HALF_WIDTH,
            cells_per_side: FAR_GRID_CELLS,
        });
        Self {
            centre,
            tree: tree.unwrap(),
            grid: grid.unwrap(),
            brute: BruteForce::new(),
            live: Vec::new(),
            next_user: 0,
        }
    }

    fn clear(&mut self) {
        for ((user, _, _), ids) in self.live.drain(..) {
            assert_eq!(self.tree.remove(ids[0]), Ok(user));
            assert_eq!(self.grid.remove(ids[1]), Ok(user));
            assert_eq!(self.brute.remove(ids[2]), Ok(user));
        }
        assert!(self.tree.is_empty() && self.grid.is_empty() && self.brute.is_empty());
    }

    fn insert(&mut self, c: Vec2, r: f32) {
        let user = self.next_user;
        self.next_user += 1;
        let p = Vec3::new(c.x, 0.5, c.y);
        let ids = [
            self.tree.insert(p, r, user).unwrap(),
            self.grid.insert(p, r, user).unwrap(),
            self.brute.insert(p, r, user).unwrap(),
        ];
        self.live.push(((user, c, r), ids));
    }

    fn move_to(&mut self, k: usize, c: Vec2, r: f32) {
        let ((_, oc, or), ids) = &mut self.live[k];
        (*oc, *or) = (c, r);
        let p = Vec3::new(c.x, -0.5, c.y);
        self.tree.move_object(ids[0], p, r).unwrap();
        self.grid.move_object(ids[1], p, r).unwrap();
        self.brute.move_object(ids[2], p, r).unwrap();
    }

    /// The world point at `offset` from the centre (rounded to `f32`, as a game would).
    fn at(&self, offset: Vec2) -> Vec2 {
        self.centre + offset
    }

    /// The point `distance` from `from` in direction `angle`, computed in f64 and rounded once.
    fn beside(from: Vec2, angle: f32, distance: f64) -> Vec2 {
        let a = f64::from(angle);
        Vec2::new(
            (f64::from(from.x) + distance * a.cos()) as f32,
            (f64::from(from.y) + distance * a.sin()) as f32,
        )
    }

    /// The reference verdict for every two live objects.
    fn expected_pairs(&self) -> Vec<((u32, u32), Option<bool>)> {
        let mut out = Vec::new();
        for (i, &((ua, a, ra), _)) in self.live.iter().enumerate() {
            for &((ub, b, rb), _) in &self.live[i + 1..] {
                out.push(((ua.min(ub), ua.max(ub)), reference::circles(a, ra, b, rb)));
            }
        }
        out
    }

    /// The reference verdict for every live object against a query.
    fn expected_hits(&self, q: &Query) -> Vec<(u32, Option<bool>)> {
        let verdict = |c: Vec2, r: f32| match *q {
            Query::Circle(p, pr) => reference::circles(c, r, p, pr),
            Query::Box(min, max) => reference::circle_box(c, r, min, max),
            Query::Ray(o, d, t) => reference::circle_segment(c, r, o, d, t),
        };
        self.live
            .iter()
            .map(|&((u, c, r), _)| (u, verdict(c, r)))
            .collect()
    }

    /// Each broad phase's pairs (quadtree, grid, brute force), scored.
    fn score_pairs(&self) -> [(Score, Vec<(u32, u32)>); 3] {
        let expected = self.expected_pairs();
        let scored = |pairs: Vec<(u32, u32)>| (score(&expected, &pairs), pairs);
        [
            scored(sorted_pairs(&self.tree)),
            scored(sorted_pairs(&self.grid)),
            scored(sorted_pairs(&self.brute)),
        ]
    }

    /// Each broad phase's hits for one query (quadtree, grid, brute force), scored.
    fn score_query(&self, q: &Query) -> [(Score, Vec<u32>); 3] {
        let expected = self.expected_hits(q);
        let scored = |hits: Vec<u32>| (score(&expected, &hits), hits);
        [
            scored(sorted_query(&self.tree, q)),
            scored(sorted_query(&self.grid, q)),
            scored(sorted_query(&self.brute, q)),
        ]
    }
}

fn far_offset() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -110.0f32..110.0,
        // A crowd.
        3 => -3.0f32..3.0,
        // Exactly on a depth-12 cell edge (before rounding to the world's f32 spacing).
        2 => (0u32..=4096).prop_map(|k| -FAR_HALF_WIDTH + k as f32 * (FAR_HALF_WIDTH / 2048.0)),
        // Outside.
        1 => -1e4f32..1e4,
    ]
}

fn far_radius() -> impl Strategy<Value = f32> {
    prop_oneof![
        // Depths 11 and 12 (reach 4.9 cm and 2.4 cm).
        4 => 0.0f32..0.05,
        3 => 0.05f32..3.0,
        1 => Just(0.0f32),
        1 => (0u32..=12).prop_map(|k| FAR_HALF_WIDTH / (1u32 << k) as f32),
        1 => 5.0f32..60.0,
        // 100 m to 1e8 m: where an f32 squared distance is off by metres.
        1 => (2.0f32..8.0).prop_map(|e| 10f32.powf(e)),
    ]
}

/// A gap relative to a sum of radii: mostly right at the knife edge.
fn far_gap() -> impl Strategy<Value = f32> {
    prop_oneof![
        2 => -2e-7f32..2e-7,
        1 => -1e-5f32..1e-5,
        1 => -0.05f32..0.05,
        1 => Just(0.0f32),
    ]
}

#[derive(Debug, Clone)]
enum FarObject {
    /// At an offset from the world centre.
    Free(Vec2, f32),
    /// Radius `r`, at `(1 + gap) x` the sum of radii from an earlier object, at an angle.
    Touching(usize, f32, f32, f32),
}

#[derive(Debug, Clone)]
enum FarQuery {
    /// Circle at an offset, radius.
    Circle(Vec2, f32),
    /// Box at an offset, size.
    Box(Vec2, Vec2),
    /// Ray from an offset, direction, `max_t`.
    Ray(Vec2, Vec2, f32),
    /// A circle of radius `r` at `(1 + gap) x` the sum of radii from an object, at an angle.
    NearCircle(usize, f32, f32, f32),
    /// A box of this size whose corner is `(1 + gap) x` an object's radius from it, at an angle
    /// (the quadrant the angle falls in decides which corner).
    NearBox(usize, f32, f32, Vec2),
    /// A ray from an offset aimed `side x radius` past an object's centre, going `reach x` the
    /// distance to it (`None`: an infinite ray).
    Aimed(Vec2, usize, f32, Option<f32>),
}

fn far_object() -> impl Strategy<Value = FarObject> {
    let free = (far_offset(), far_offset(), far_radius())
        .prop_map(|(x, z, r)| FarObject::Free(Vec2::new(x, z), r));
    let touching = (
        any::<usize>(),
        0.0f32..std::f32::consts::TAU,
        far_gap(),
        far_radius(),
    )
        .prop_map(|(k, a, g, r)| FarObject::Touching(k, a, g, r));
    prop_oneof![3 => free, 2 => touching]
}

fn far_query() -> impl Strategy<Value = FarQuery> {
    let offset = || (far_offset(), far_offset()).prop_map(|(x, z)| Vec2::new(x, z));
    let angle = || 0.0f32..std::f32::consts::TAU;
    // Query sizes stay small: a depth-12 query walks every cell it covers.
    let radius = prop_oneof![3 => 0.0f32..3.0, 1 => Just(0.0f32)];
    let size = || (0.0f32..5.0, 0.0f32..5.0).prop_map(|(w, h)| Vec2::new(w, h));
    let dir = prop_oneof![
        4 => (-1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, z)| Vec2::new(x, z)),
        1 => Just(Vec2::X),
        1 => Just(Vec2::new(0.0, -1.0)),
        1 => Just(Vec2::ZERO),
    ];
    let t_max = prop_oneof![3 => 0.0f32..150.0, 1 => Just(f32::INFINITY), 1 => Just(0.0f32)];
    let reach = prop_oneof![2 => Just(None), 3 => (0.0f32..1.2).prop_map(Some)];
    prop_oneof![
        1 => (offset(), radius.clone()).prop_map(|(c, r)| FarQuery::Circle(c, r)),
        1 => (offset(), size()).prop_map(|(a, s)| FarQuery::Box(a, s)),
        1 => (offset(), dir, t_max).prop_map(|(o, d, t)| FarQuery::Ray(o, d, t)),
        1 => (any::<usize>(), angle(), far_gap(), radius)
            .prop_map(|(k, a, g, r)| FarQuery::NearCircle(k, a, g, r)),
        1 => (any::<usize>(), angle(), far_gap(), size())
            .prop_map(|(k, a, g, s)| FarQuery::NearBox(k, a, g, s)),
        2 => (offset(), any::<usize>(), -1.5f32..1.5, reach)
            .prop_map(|(o, k, s, t)| FarQuery::Aimed(o, k, s, t)),
    ]
}

impl Far {
    fn place(&mut self, o: &FarObject) {
        match *o {
            FarObject::Free(off, r) => self.insert(self.at(off), r),
            FarObject::Touching(k, a, gap, r) => match self.live.get(k % self.live.len().max(1)) {
                Some(&((_, pc, pr), _)) => {
                    let sum = f64::from(pr) + f64::from(r);
                    let c = Self::beside(pc, a, sum * (1.0 + f64::from(gap)));
                    self.insert(c, r);
                }
                None => self.insert(self.centre, r),
            },
        }
    }

    /// The concrete query, or `None` if it needs an object and there is none.
    fn query(&self, q: &FarQuery) -> Option<Query> {
        let object = |k: usize| {
            let n = self.live.len();
            (n > 0).then(|| self.live[k % n].0)
        };
        Some(match *q {
            FarQuery::Circle(off, r) => Query::Circle(self.at(off), r),
            FarQuery::Box(off, s) => {
                let min = self.at(off);
                Query::Box(min, min + s)
            }
            FarQuery::Ray(off, d, t) => Query::Ray(self.at(off), d, t),
            FarQuery::NearCircle(k, a, gap, r) => {
                let (_, c, cr) = object(k)?;
                let sum = f64::from(cr) + f64::from(r);
                Query::Circle(Self::beside(c, a, sum * (1.0 + f64::from(gap))), r)
            }
            FarQuery::NearBox(k, a, gap, s) => {
                let (_, c, cr) = object(k)?;
                let corner = Self::beside(c, a, f64::from(cr) * (1.0 + f64::from(gap)));
                // The box extends away from the object, so its nearest point is the corner.
                let (sx, sz) = (a.cos().signum(), a.sin().signum());
                let far = corner + Vec2::new(sx * s.x, sz * s.y);
                Query::Box(corner.min(far), corner.max(far))
            }
            FarQuery::Aimed(off, k, side, reach) => {
                let (_, c, cr) = object(k)?;
                let o = self.at(off);
                let (wx, wz) = (
                    f64::from(c.x) - f64::from(o.x),
                    f64::from(c.y) - f64::from(o.y),
                );
                let len = wx.hypot(wz);
                if len == 0.0 {
                    return Some(Query::Ray(o, Vec2::X, 1.0));
                }
                // Aim at the point `side * cr` beside the centre, perpendicular to the sight line.
                let s = f64::from(side) * f64::from(cr) / len;
                let d = Vec2::new((wx - wz * s) as f32, (wz + wx * s) as f32);
                Query::Ray(o, d, reach.unwrap_or(f32::INFINITY))
            }
        })
    }
}

/// Checks one far case: every broad phase matches the reference (outside the knife-edge band)
/// and the quadtree and grid report exactly what brute force does (no cell search loses an object
/// the shared filter accepts). Returns brute force's score, for the knife-edge tally.
fn check_far(far: &Far, queries: &[FarQuery]) -> Result<Score, TestCaseError> {
    let mut total = Score::default();
    let names = ["quadtree", "grid", "brute force"];
    let pairs = far.score_pairs();
    for (name, (s, p)) in names.iter().zip(&pairs) {
        prop_assert_eq!(s.wrong(), 0, "{} pairs at {}: {:?}", name, far.centre, s);
        prop_assert_eq!(p, &pairs[2].1, "{} pairs differ from brute force", name);
    }
    total.merge(&pairs[2].0);
    for fq in queries {
        let Some(q) = far.query(fq) else { continue };
        let hits = far.score_query(&q);
        for (name, (s, h)) in names.iter().zip(&hits) {
            prop_assert_eq!(s.wrong(), 0, "{} {:?} at {}: {:?}", name, q, far.centre, s);
            prop_assert_eq!(h, &hits[2].1, "{} {:?}: differs from brute force", name, q);
        }
        total.merge(&hits[2].0);
    }
    Ok(total)
}

/// Worlds centred 0, 1e3, 1e5 and 1e6 m away (both signs), depth 12: the quadtree, the grid and
/// brute force all agree with the f64 reference on pairs, circles, boxes and rays, including
/// objects of up to 1e8 m and pairs and queries placed right at the knife edge.
#[test]
fn far_worlds_match_the_f64_reference() {
    use proptest::test_runner::{Config, TestRunner};
    let case = (
        prop::collection::vec(far_object(), 1..50),
        prop::collection::vec((any::<usize>(), -0.5f32..0.5, -0.5f32..0.5), 0..10),
        prop::collection::vec(far_query(), 1..16),
    );
    for centre in FAR_CENTRES {
        let far = std::cell::RefCell::new(Far::new(centre));
        let tally = Cell::new(Score::default());
        let config = Config {
            cases: 20,
            failure_persistence: None,
            ..Config::default()
        };
        let result = TestRunner::new(config).run(&case, |(objects, nudges, queries)| {
            let mut far = far.borrow_mut();
            far.clear();
            for o in &objects {
                far.place(o);
            }
            for &(k, dx, dz) in &nudges {
                let k = k % far.live.len();
                let ((_, c, r), _) = far.live[k];
                let c = c + Vec2::new(dx, dz);
                far.move_to(k, c, r);
            }
            let score = check_far(&far, &queries)?;
            let mut t = tally.get();
            t.merge(&score);
            tally.set(t);
            Ok(())
        });
        if let Err(e) = result {
            panic!("world centred at {centre}: {e}");
        }
        // The band is for rounding at exact knife edges (in practice, zero-radius points that a
        // ray passes through), not a place where answers go unchecked.
        let t = tally.get();
        assert!(
            t.knife_edge * 100 <= t.checked,
            "world centred at {centre}: {t:?} in the knife-edge band"
        );
    }
}

/// The measurement behind the fix (issue 14, item 5), kept as a regression test: per world
/// (1e5 and 1e6 m away, depth 12), a crowd of 300 objects of 0 to 12 m within 10 m of the centre,
/// 3000 rays (up to 10 m, one in 50 infinite), 200 circles, 200 boxes and all pairs, then 150
/// objects of 1e5 to 1e8 m each at the knife edge of the one before (gaps within 2e-7 of the sum
/// of radii): how many queries (or pairs) each broad phase gets wrong against the f64 reference,
/// as (with a miss, with an invented hit), and how many queries the quadtree and the grid answer
/// differently from brute force.
#[test]
fn far_worlds_measured() {
    let mut report = Vec::new();
    let mut bad = false;
    for centre in [Vec2::new(1e5, -1e5), Vec2::new(1e6, -1e6)] {
        let mut far = Far::new(centre);
        let mut seed = 11u64;
        let mut u = |lo: f32, hi: f32| lo + (hi - lo) * lcg(&mut seed);
        for _ in 0..300 {
            let off = Vec2::new(u(-10.0, 10.0), u(-10.0, 10.0));
            let pick = u(0.0, 1.0);
            // Depth 12 (reach 2.4 cm), depths 6 and 7, depths 3 and 4.
            let r = if pick < 0.5 {
                u(0.0, 0.024)
            } else if pick < 0.9 {
                u(0.4, 1.5)
            } else {
                u(4.0, 12.0)
            };
            far.insert(far.at(off), r);
        }
        // Per kind (rays, circles, boxes) and broad phase: queries with a miss, with an invention.
        let mut wrong = [[(0u64, 0u64); 3]; 3];
        // Per kind: queries where the quadtree, the grid differ from brute force.
        let mut differ = [[0u64; 2]; 3];
        for (kind, count) in [3000, 200, 200].into_iter().enumerate() {
            for _ in 0..count {
                let at = far.at(Vec2::new(u(-15.0, 15.0), u(-15.0, 15.0)));
                let q = match kind {
                    0 => {
                        let d = Vec2::new(u(-1.0, 1.0), u(-1.0, 1.0));
                        let t = if u(0.0, 1.0) < 0.02 {
                            f32::INFINITY
                        } else {
                            u(0.0, 10.0)
                        };
                        Query::Ray(at, d, t)
                    }
                    1 => Query::Circle(at, u(0.0, 3.0)),
                    _ => Query::Box(at, at + Vec2::new(u(0.0, 5.0), u(0.0, 5.0))),
                };
                let scored = far.score_query(&q);
                for (w, (s, _)) in wrong[kind].iter_mut().zip(&scored) {
                    w.0 += u64::from(s.missed > 0);
                    w.1 += u64::from(s.invented > 0);
                }
                for (d, (_, hits)) in differ[kind].iter_mut().zip(&scored) {
                    *d += u64::from(hits != &scored[2].1);
                }
            }
        }
        let pairs = far.score_pairs().map(|(s, _)| (s.missed, s.invented));
        far.clear();
        let mut prev = (far.centre, 1e6f32);
        for _ in 0..150 {
            let r = 10f32.powf(u(5.0, 8.0));
            let gap = f64::from(u(-2e-7, 2e-7));
            let sum = f64::from(prev.1) + f64::from(r);
            let c = Far::beside(prev.0, u(0.0, std::f32::consts::TAU), sum * (1.0 + gap));
            far.insert(c, r);
            prev = (c, r);
        }
        let huge = far.score_pairs().map(|(s, _)| (s.missed, s.invented));
        bad |= wrong
            .iter()
            .flatten()
            .chain(&pairs)
            .chain(&huge)
            .any(|&(m, i)| m + i > 0)
            || differ.iter().flatten().any(|&d| d > 0);
        report.push(format!(
            "centre {centre}: (missed, invented) for quadtree, grid, brute force: rays {:?} of \
             3000, circles {:?} of 200, boxes {:?} of 200; pairs {pairs:?}, huge pairs {huge:?}; \
             quadtree, grid differ from brute force: rays {:?}, circles {:?}, boxes {:?}",
            wrong[0], wrong[1], wrong[2], differ[0], differ[1], differ[2]
        ));
    }
    assert!(!bad, "{}", report.join("\n"));
}
