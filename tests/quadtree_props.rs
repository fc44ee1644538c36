//! The quadtree and the uniform grid agree exactly with brute force on random worlds: no
//! overlapping pair or query hit is ever missed (or invented), including objects outside the
//! world, objects wider than the world, points, and objects on cell boundaries, after random
//! moves and removals. Also: once built, moves, queries and pair finding allocate nothing.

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
                if circles_overlap(xz(a.centre), a.radius, xz(b.centre), b.radius) {
                    out.push((*ua.min(ub), *ua.max(ub)));
                }
            }
        }
        out.sort_unstable();
        out
    }

    fn oracle_query(&self, q: &Query) -> Vec<u32> {
        let hit = |s: &Sphere| {
            let c = xz(s.centre);
            match *q {
                Query::Circle(p, r) => circles_overlap(c, s.radius, p, r),
                Query::Box(min, max) => circle_overlaps_box(c, s.radius, min, max),
                Query::Ray(o, d, t) => circle_overlaps_segment(c, s.radius, o, d, t),
            }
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
