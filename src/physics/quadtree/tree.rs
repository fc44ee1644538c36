//! The loose quadtree.

use glam::{Vec2, Vec3};

use super::cells::{CellRange, Level, Node, Slots, NIL};
use super::{
    check_sphere, circle_overlaps_box, circle_overlaps_segment, circles_overlap, ordered,
    BroadPhase, ObjectId, QuadtreeError,
};

/// The deepest tree [`Quadtree::new`] builds. Depth 12 already means 22 million cells (89 MB of
/// list heads); the query slack in the cell maths is sized for this limit too.
pub const MAX_DEPTH_LIMIT: u8 = 12;

/// World bounds and depth of a [`Quadtree`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadtreeDesc {
    /// Centre of the square world on the ground plane (x, z).
    pub centre: Vec2,
    /// Half the world's side, in metres (> 0). Objects outside still work (see [`Quadtree`]).
    pub half_width: f32,
    /// The deepest level (the root is depth 0); at most [`MAX_DEPTH_LIMIT`]. Level `d` has
    /// `4^d` cells of side `2 * half_width / 2^d`.
    pub max_depth: u8,
}

impl Default for QuadtreeDesc {
    /// A 200 m x 200 m world centred on the origin, 8 levels below the root (0.78 m cells).
    fn default() -> Self {
        Self {
            centre: Vec2::ZERO,
            half_width: 100.0,
            max_depth: 8,
        }
    }
}

/// A loose quadtree (looseness 2) over the ground plane.
///
/// A cell's loose bounds are its square grown by half its side on every edge. An object of radius
/// `r` lives at depth `min(max_depth, floor(log2(W / r)))` (`W` the world half-width), the deepest
/// level whose cells' half side `W / 2^d` is at least `r`; there it sits in the cell holding its
/// centre, so it lies inside that cell's loose bounds. Both are computed in O(1) (the depth from
/// `f32` exponent bits, exactly), so insert, move and remove are O(1) list operations, and a
/// move within the same cell only rewrites the centre.
///
/// Objects outside the world bounds are kept in the border cells of their depth (their cell
/// coordinates are clamped). Queries clamp the same way, so such objects are still found; they
/// only make the border cells busier.
///
/// Storage is dense: every level is a flat array of list heads (level `d` has `4^d` cells), and
/// objects are slots in parallel arrays named by [`ObjectId`].
#[derive(Debug, Clone)]
pub struct Quadtree {
    desc: QuadtreeDesc,
    levels: Vec<Level>,
    /// `half_size[d] = W / 2^d`: the largest radius stored at depth `d` (exact in `f32`).
    half_size: Vec<f32>,
    /// Objects per depth, so queries skip empty levels.
    level_len: Vec<u32>,
    depth: Vec<u8>,
    slots: Slots,
}

/// The mantissa bits of an `f32`.
const MANTISSA: u32 = (1 << 23) - 1;

impl Quadtree {
    /// An empty tree. Allocates every level's cells now (`(4^(max_depth+1) - 1) / 3` of them,
    /// 4 bytes each), so later operations never allocate except to grow the object slots.
    pub fn new(desc: &QuadtreeDesc) -> Result<Self, QuadtreeError> {
        let QuadtreeDesc {
            centre,
            half_width: w,
            max_depth,
        } = *desc;
        let world_ok = centre.is_finite() && w.is_finite() && w > 0.0;
        let (lo, hi) = (centre - w, centre + w);
        if !(world_ok && lo.is_finite() && hi.is_finite() && (2.0 * w).is_finite()) {
            return Err(QuadtreeError::InvalidWorld {
                centre,
                half_width: w,
            });
        }
        // The depth computation reads exponent bits, which needs every cell size to be normal.
        let mut limit = MAX_DEPTH_LIMIT;
        while limit > 0 && (w / (1u32 << limit) as f32) < f32::MIN_POSITIVE {
            limit -= 1;
        }
        if max_depth > limit {
            return Err(QuadtreeError::MaxDepthTooLarge { max_depth, limit });
        }
        let mut levels = Vec::with_capacity(max_depth as usize + 1);
        let mut half_size = Vec::with_capacity(max_depth as usize + 1);
        // The corner in f64: exactly centre - W (both are f32), wherever the world sits.
        let min = centre.as_dvec2() - f64::from(w);
        let mut offset = 0u32;
        for d in 0..=max_depth {
            let n = 1u32 << d;
            // Division by a power of two is exact, so these are exactly W / 2^d and 2W / 2^d.
            let half = w / n as f32;
            let half64 = f64::from(half);
            levels.push(Level::new(min, 2.0 * half64, n, offset, half64));
            half_size.push(half);
            offset += n * n;
        }
        Ok(Self {
            desc: *desc,
            levels,
            half_size,
            level_len: vec![0; max_depth as usize + 1],
            depth: Vec::new(),
            slots: Slots::new(offset as usize),
        })
    }

    /// The bounds and depth this tree was built with.
    pub fn desc(&self) -> &QuadtreeDesc {
        &self.desc
    }

    /// Makes room for `additional` more objects, so inserting them does not allocate.
    pub fn reserve(&mut self, additional: usize) {
        self.slots.reserve(additional);
        self.depth.reserve(additional);
    }

    /// The depth an object of this radius lives at: `min(max_depth, floor(log2(W / radius)))`,
    /// clamped at 0 for objects wider than the world.
    ///
    /// O(1) and exact (no floating-point log, no rounded division): for normal positive `W` and
    /// `r` with mantissas `mw`, `mr` in [1, 2) and exponents `ew`, `er`,
    /// `floor(log2(W / r)) = ew - er - (mw < mr)`. A radius of 0 (or below the smallest cell's
    /// reach) gives `max_depth`; NaN also gives `max_depth` (insert rejects it before asking).
    pub fn depth_for_radius(&self, radius: f32) -> u8 {
        let deepest = self.desc.max_depth;
        if radius.is_nan() || radius <= self.half_size[deepest as usize] {
            return deepest;
        }
        if radius >= self.desc.half_width {
            return 0;
        }
        // Here half_size[max] < radius < W: both normal and positive, sign bits clear.
        let (wb, rb) = (self.desc.half_width.to_bits(), radius.to_bits());
        let e =
            (wb >> 23) as i32 - (rb >> 23) as i32 - i32::from((wb & MANTISSA) < (rb & MANTISSA));
        e.clamp(0, i32::from(deepest)) as u8
    }

    /// The cell (column x, row z) holding ground-plane point `p` at `depth`, clamped into the
    /// grid for points outside the world. O(1). `None` if `depth > max_depth`.
    pub fn cell_at(&self, depth: u8, p: Vec2) -> Option<(u32, u32)> {
        self.levels.get(depth as usize).map(|l| l.cell_xz(p))
    }

    /// The square of cell (x, z) at `depth`: its min corner (x, z) and side. `None` if `depth >
    /// max_depth`.
    pub fn cell_square(&self, depth: u8, x: u32, z: u32) -> Option<(Vec2, f32)> {
        let side = 2.0 * *self.half_size.get(depth as usize)?;
        let min = self.desc.centre - Vec2::splat(self.desc.half_width);
        Some((min + Vec2::new(x as f32, z as f32) * side, side))
    }

    /// Where an object is stored: `(depth, column x, row z)`.
    pub fn location(&self, id: ObjectId) -> Result<(u8, u32, u32), QuadtreeError> {
        let i = self.slots.live(id)?;
        let d = self.depth[i];
        let (x, z) = self.levels[d as usize].cell_xz(self.slots.nodes[i].centre);
        Ok((d, x, z))
    }

    /// How many objects live at each depth (index = depth).
    pub fn objects_per_depth(&self) -> &[u32] {
        &self.level_len
    }

    /// The stored ground-plane centre (x, z), radius and user id of an object.
    pub fn get(&self, id: ObjectId) -> Result<(Vec2, f32, u32), QuadtreeError> {
        let i = self.slots.live(id)?;
        let n = self.slots.nodes[i];
        Ok((n.centre, n.radius, self.slots.user[i]))
    }

    fn place(&self, centre: Vec2, radius: f32) -> (u8, u32) {
        let d = self.depth_for_radius(radius);
        (d, self.levels[d as usize].cell_of(centre))
    }

    /// Adds a sphere (its x, z are used) carrying `user`. O(1).
    pub fn insert(
        &mut self,
        centre: Vec3,
        radius: f32,
        user: u32,
    ) -> Result<ObjectId, QuadtreeError> {
        let c = check_sphere(centre, radius)?;
        let (d, cell) = self.place(c, radius);
        let slot = self.slots.insert(c, radius, user, cell)?;
        match self.depth.get_mut(slot as usize) {
            Some(depth) => *depth = d,
            None => self.depth.push(d),
        }
        self.level_len[d as usize] += 1;
        Ok(ObjectId(slot))
    }

    /// Moves and/or resizes an object. O(1); staying in the same cell only rewrites the sphere.
    pub fn move_object(
        &mut self,
        id: ObjectId,
        centre: Vec3,
        radius: f32,
    ) -> Result<(), QuadtreeError> {
        let i = self.slots.live(id)?;
        let c = check_sphere(centre, radius)?;
        let (d, cell) = self.place(c, radius);
        let node = &mut self.slots.nodes[i];
        node.centre = c;
        node.radius = radius;
        if cell != self.slots.cell[i] {
            self.slots.unlink(i);
            self.slots.link(i, cell);
            self.level_len[self.depth[i] as usize] -= 1;
            self.level_len[d as usize] += 1;
            self.depth[i] = d;
        }
        Ok(())
    }

    /// Removes an object and returns its user id. O(1).
    pub fn remove(&mut self, id: ObjectId) -> Result<u32, QuadtreeError> {
        let i = self.slots.live(id)?;
        self.level_len[self.depth[i] as usize] -= 1;
        Ok(self.slots.remove(i))
    }

    /// How many objects are stored.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether no object is stored.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Walks every object in the cells, at every non-empty depth, whose loose bounds may overlap
    /// the query whose cells at a level are `range(level)`; `f` gets the slot and its node.
    fn visit(&self, range: impl Fn(&Level) -> CellRange, mut f: impl FnMut(u32, &Node)) {
        for (level, _) in self
            .levels
            .iter()
            .zip(&self.level_len)
            .filter(|(_, &n)| n > 0)
        {
            self.slots.walk_range(level, range(level), &mut f);
        }
    }

    /// Appends (does not clear) the user id of every object whose circle overlaps the circle
    /// `(centre, radius)` on the ground plane (x, z). Exact; touching counts. A NaN or negative
    /// radius, or a non-finite centre, finds nothing.
    pub fn query_circle(&self, centre: Vec2, radius: f32, out: &mut Vec<u32>) {
        if !(centre.is_finite() && radius >= 0.0) {
            return;
        }
        self.visit(
            |l| l.range_circle(centre, radius),
            |s, n| {
                if circles_overlap(n.centre, n.radius, centre, radius) {
                    out.push(self.slots.user[s as usize]);
                }
            },
        );
    }

    /// [`Quadtree::query_circle`] for a sphere; its y is ignored.
    pub fn query_sphere(&self, centre: Vec3, radius: f32, out: &mut Vec<u32>) {
        self.query_circle(super::xz(centre), radius, out);
    }

    /// Appends (does not clear) every object overlapping the box `min..=max` (ground-plane
    /// x, z). Exact. A box with a NaN corner, or inverted on an axis, finds nothing.
    pub fn query_box(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        if !(min.x <= max.x && min.y <= max.y) {
            return;
        }
        self.visit(
            |l| l.range(min, max),
            |s, n| {
                if circle_overlaps_box(n.centre, n.radius, min, max) {
                    out.push(self.slots.user[s as usize]);
                }
            },
        );
    }

    /// Appends (does not clear) every object touched by the segment `origin + t * dir`,
    /// `0 <= t <= max_t`, in no particular order. Exact. `dir` need not be normalised; `max_t`
    /// may be `+inf`. Non-finite `origin`/`dir` or a NaN/negative `max_t` find nothing.
    ///
    /// Each level walks only the rows the segment crosses, and in each row only the columns of
    /// the segment's piece in that row, so a ray costs O(length / cell size) cells per level.
    pub fn query_ray(&self, origin: Vec2, dir: Vec2, max_t: f32, out: &mut Vec<u32>) {
        if !(origin.is_finite() && dir.is_finite() && max_t >= 0.0) {
            return;
        }
        let mut hit = |s: u32, n: &Node| {
            if circle_overlaps_segment(n.centre, n.radius, origin, dir, max_t) {
                out.push(self.slots.user[s as usize]);
            }
        };
        for (level, _) in self
            .levels
            .iter()
            .zip(&self.level_len)
            .filter(|(_, &n)| n > 0)
        {
            level.segment_rows(origin, dir, max_t, |x0, x1, z| {
                self.slots.walk_cells(level.row(z, x0, x1), &mut hit);
            });
        }
    }

    /// [`Quadtree::query_ray`] for a 3D ray: its ground-plane shadow is tested (y ignored).
    pub fn query_ray_3d(&self, origin: Vec3, dir: Vec3, max_t: f32, out: &mut Vec<u32>) {
        self.query_ray(super::xz(origin), super::xz(dir), max_t, out);
    }

    /// Calls `f(a, b)` (user ids, `a <= b`) exactly once for every pair of objects whose circles
    /// overlap or touch.
    ///
    /// Each object searches, at some depths, the cells whose loose bounds can reach its box
    /// (its box grown by half a cell of that depth). Who searches whom:
    /// - Same depth: both objects' ranges contain each other's cell, so only the object later in
    ///   (cell in row-major order, slot) order reports the pair: it looks at the cells of its
    ///   range up to its own.
    /// - Depths `d < e`: either every object at `e` searches depth `d` (2 to 3 big cells per
    ///   axis each) or every object at `d` searches depth `e` (about `2^(e-d) + 2` small cells
    ///   per axis each), whichever the object counts make cheaper (`search_plan`). Either
    ///   range contains the other object's cell, so each pair is found exactly once.
    ///
    /// Order: objects at sparsely filled depths first, by slot; then, depth by depth, objects at
    /// densely filled depths (at least one per 4 cells) cell by cell, which keeps neighbouring
    /// searches in cache. All of it depends only on the history of operations, so it is
    /// deterministic.
    pub fn for_each_pair(&self, mut f: impl FnMut(u32, u32)) {
        let plan = search_plan(&self.level_len);
        let is_dense = |d: usize| u64::from(self.level_len[d]) * 4 >= 1u64 << (2 * d);
        for (b, &cell) in self.slots.cell.iter().enumerate() {
            if cell != NIL && !is_dense(self.depth[b] as usize) {
                self.pairs_of(b, &plan, &mut f);
            }
        }
        for (d, level) in self.levels.iter().enumerate() {
            if self.level_len[d] == 0 || !is_dense(d) {
                continue;
            }
            for cell in level.cells() {
                let mut b = self.slots.heads[cell];
                while b != NIL {
                    self.pairs_of(b as usize, &plan, &mut f);
                    b = self.slots.nodes[b as usize].next;
                }
            }
        }
    }

    /// Reports the pairs that object `b` is responsible for (see [`Quadtree::for_each_pair`]).
    fn pairs_of(&self, b: usize, plan: &SearchPlan, f: &mut impl FnMut(u32, u32)) {
        let nb = self.slots.nodes[b];
        let user_b = self.slots.user[b];
        let db = self.depth[b] as usize;
        let mut report = |a: u32, na: &Node| {
            if circles_overlap(na.centre, na.radius, nb.centre, nb.radius) {
                let (p, q) = ordered(self.slots.user[a as usize], user_b);
                f(p, q);
            }
        };
        for (d, level) in self.levels.iter().enumerate() {
            if self.level_len[d] == 0 {
                continue;
            }
            if d == db {
                let r = level.range_circle(nb.centre, nb.radius);
                self.slots.walk_earlier(level, r, b, &mut report);
            } else if plan.searches(db, d) {
                let r = level.range_circle(nb.centre, nb.radius);
                self.slots.walk_range(level, r, &mut report);
            }
        }
    }

    /// Appends (does not clear) every overlapping pair; see [`Quadtree::for_each_pair`].
    pub fn pairs_into(&self, out: &mut Vec<(u32, u32)>) {
        self.for_each_pair(|a, b| out.push((a, b)));
    }
}

/// For every two depths, which one's objects search the other (see [`Quadtree::for_each_pair`]).
struct SearchPlan {
    /// Bit `e` of `down[d]` (for `d < e`): objects at depth `d` search depth `e`; otherwise
    /// objects at `e` search `d`.
    down: [u16; MAX_DEPTH_LIMIT as usize + 1],
}

impl SearchPlan {
    /// Whether objects at depth `from` search depth `to` (`from != to`).
    fn searches(&self, from: usize, to: usize) -> bool {
        if from < to {
            self.down[from] & (1 << to) != 0
        } else {
            self.down[to] & (1 << from) == 0
        }
    }
}

/// Picks, for every two depths `d < e`, the cheaper direction by estimated cell visits: each
/// object at `e` searches about 2.5 x 2.5 cells at `d`; each object at `d` searches about
/// `(2^(e-d) + 2)^2` cells at `e`. Big objects are usually few, so they search down and the many
/// small ones skip the levels above them. Only a cost choice: either direction is exact.
fn search_plan(level_len: &[u32]) -> SearchPlan {
    let mut down = [0u16; MAX_DEPTH_LIMIT as usize + 1];
    for d in 0..level_len.len() {
        for e in d + 1..level_len.len() {
            let side = (1u64 << (e - d)) + 2;
            let cost_down = u64::from(level_len[d]) * side * side * 4;
            let cost_up = u64::from(level_len[e]) * 25;
            if cost_down < cost_up {
                down[d] |= 1 << e;
            }
        }
    }
    SearchPlan { down }
}

impl BroadPhase for Quadtree {
    fn insert(&mut self, centre: Vec3, radius: f32, user: u32) -> Result<ObjectId, QuadtreeError> {
        Quadtree::insert(self, centre, radius, user)
    }
    fn move_object(
        &mut self,
        id: ObjectId,
        centre: Vec3,
        radius: f32,
    ) -> Result<(), QuadtreeError> {
        Quadtree::move_object(self, id, centre, radius)
    }
    fn remove(&mut self, id: ObjectId) -> Result<u32, QuadtreeError> {
        Quadtree::remove(self, id)
    }
    fn len(&self) -> usize {
        Quadtree::len(self)
    }
    fn for_each_pair<F: FnMut(u32, u32)>(&self, f: F) {
        Quadtree::for_each_pair(self, f);
    }
    fn query_circle(&self, centre: Vec2, radius: f32, out: &mut Vec<u32>) {
        Quadtree::query_circle(self, centre, radius, out);
    }
    fn query_box(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        Quadtree::query_box(self, min, max, out);
    }
    fn query_ray(&self, origin: Vec2, dir: Vec2, max_t: f32, out: &mut Vec<u32>) {
        Quadtree::query_ray(self, origin, dir, max_t, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tree(max_depth: u8) -> Quadtree {
        Quadtree::new(&QuadtreeDesc {
            centre: Vec2::new(10.0, -20.0),
            half_width: 64.0,
            max_depth,
        })
        .unwrap()
    }

    fn at(x: f32, z: f32) -> Vec3 {
        Vec3::new(x, 3.0, z)
    }

    /// The definition, by search: the deepest level whose cells' half side holds the radius.
    fn depth_by_search(t: &Quadtree, r: f32) -> u8 {
        (0..=t.desc().max_depth)
            .rev()
            .find(|&d| r <= t.half_size[d as usize])
            .unwrap_or(0)
    }

    #[test]
    fn depth_formula_matches_definition_and_log2() {
        let t = tree(8);
        // W = 64: r = 64 / 2^k exactly is depth k; a hair more is k - 1.
        for k in 0..=8u8 {
            let r = 64.0 / (1u32 << k) as f32;
            assert_eq!(t.depth_for_radius(r), k, "r = {r}");
            assert_eq!(
                t.depth_for_radius(r * 1.000_001),
                k.saturating_sub(1),
                "r just above {r}"
            );
        }
        assert_eq!(t.depth_for_radius(0.0), 8);
        assert_eq!(t.depth_for_radius(1e-30), 8);
        assert_eq!(t.depth_for_radius(1e30), 0);
        assert_eq!(t.depth_for_radius(f32::INFINITY), 0);
        assert_eq!(t.depth_for_radius(1.0), 6);
        assert_eq!(t.depth_for_radius(1.5), 5); // 64 / 1.5 = 42.7, log2 = 5.4
                                                // Sweep: agrees with the search and, away from exact powers of two, with log2 in f64.
        let mut r = 1e-4f32;
        while r < 1e3 {
            let d = t.depth_for_radius(r);
            assert_eq!(d, depth_by_search(&t, r), "r = {r}");
            let log = (64.0f64 / f64::from(r)).log2().floor().clamp(0.0, 8.0) as u8;
            assert_eq!(d, log, "r = {r}");
            r *= 1.013;
        }
        // Non-power-of-two world: still exact.
        let odd = Quadtree::new(&QuadtreeDesc {
            centre: Vec2::ZERO,
            half_width: 100.0,
            max_depth: 8,
        })
        .unwrap();
        let mut r = 0.01f32;
        while r < 200.0 {
            assert_eq!(odd.depth_for_radius(r), depth_by_search(&odd, r), "r = {r}");
            r = f32::from_bits(r.to_bits() + 4099);
        }
    }

    #[test]
    fn cell_is_computed_from_the_centre() {
        let t = tree(3);
        // World x, z in [-54, 74] x [-84, 44]; depth 3 cells are 16 m.
        assert_eq!(t.cell_at(3, Vec2::new(-54.0, -84.0)), Some((0, 0)));
        assert_eq!(t.cell_at(3, Vec2::new(-38.0, -84.0)), Some((1, 0)));
        assert_eq!(t.cell_at(3, Vec2::new(73.9, 43.9)), Some((7, 7)));
        assert_eq!(t.cell_at(1, Vec2::new(10.0, -20.0)), Some((1, 1)));
        assert_eq!(t.cell_at(0, Vec2::new(1e9, -1e9)), Some((0, 0)));
        assert_eq!(t.cell_at(4, Vec2::ZERO), None);
        let id = Quadtree::insert(&mut tree(3), at(-40.0, 40.0), 2.0, 7).unwrap();
        assert_eq!(id.index(), 0);
        let mut t = tree(3);
        let id = t.insert(at(-40.0, 40.0), 2.0, 7).unwrap();
        assert_eq!(t.location(id), Ok((3, 0, 7)));
        let id = t.insert(at(-40.0, 40.0), 16.0, 8).unwrap();
        assert_eq!(t.location(id), Ok((2, 0, 3)));
    }

    #[test]
    fn insert_move_remove_bookkeeping() {
        let mut t = tree(4);
        let a = t.insert(at(0.0, 0.0), 1.0, 100).unwrap();
        let b = t.insert(at(1.0, 0.0), 1.0, 101).unwrap();
        let c = t.insert(at(5.0, 5.0), 30.0, 102).unwrap();
        assert_eq!(t.len(), 3);
        assert_eq!(t.objects_per_depth(), &[0, 1, 0, 0, 2]);
        let cell = t.slots.cell[a.index() as usize];
        assert_eq!(t.slots.cell_slots(cell), vec![b.index(), a.index()]);

        // A move inside the cell does not relink: list order is unchanged.
        t.move_object(a, at(0.5, 0.3), 1.1).unwrap();
        assert_eq!(t.slots.cell_slots(cell), vec![b.index(), a.index()]);
        assert_eq!(t.get(a), Ok((Vec2::new(0.5, 0.3), 1.1, 100)));

        // Across cells and depths.
        t.move_object(a, at(30.0, 25.0), 5.0).unwrap();
        assert_eq!(t.slots.cell_slots(cell), vec![b.index()]);
        assert_eq!(t.location(a), Ok((3, 5, 6)));
        assert_eq!(t.objects_per_depth(), &[0, 1, 0, 1, 1]);

        assert_eq!(t.remove(b), Ok(101));
        assert!(t.slots.cell_slots(cell).is_empty());
        assert_eq!(t.remove(b), Err(QuadtreeError::UnknownObject { id: b }));
        assert_eq!(
            t.move_object(b, at(0.0, 0.0), 1.0),
            Err(QuadtreeError::UnknownObject { id: b })
        );
        assert_eq!(t.objects_per_depth(), &[0, 1, 0, 1, 0]);
        // The freed slot is reused.
        let d = t.insert(at(0.0, 0.0), 0.0, 103).unwrap();
        assert_eq!(d, b);
        assert_eq!(t.location(d), Ok((4, 6, 10)));
        assert_eq!(t.len(), 3);
        let mut pairs = Vec::new();
        t.pairs_into(&mut pairs);
        pairs.sort_unstable();
        assert_eq!(pairs, vec![(100, 102), (102, 103)]);
        let _ = c;
    }

    #[test]
    fn bad_numbers_are_errors_not_panics() {
        let mut t = tree(4);
        let a = t.insert(at(0.0, 0.0), 1.0, 1).unwrap();
        for centre in [
            Vec3::new(f32::NAN, 0.0, 0.0),
            Vec3::new(0.0, f32::INFINITY, 0.0),
            Vec3::splat(f32::NEG_INFINITY),
        ] {
            assert!(matches!(
                t.insert(centre, 1.0, 2),
                Err(QuadtreeError::NonFiniteCentre { .. })
            ));
            assert!(matches!(
                t.move_object(a, centre, 1.0),
                Err(QuadtreeError::NonFiniteCentre { .. })
            ));
        }
        for radius in [f32::NAN, f32::INFINITY, -1.0] {
            let e = t.insert(at(0.0, 0.0), radius, 2).unwrap_err();
            assert!(matches!(e, QuadtreeError::InvalidRadius { .. }));
            assert!(e.to_string().contains("radius"));
            assert!(t.move_object(a, at(0.0, 0.0), radius).is_err());
        }
        // A failed move leaves the object where it was.
        assert_eq!(t.get(a), Ok((Vec2::ZERO, 1.0, 1)));
        assert_eq!(t.len(), 1);
        let mut out = Vec::new();
        t.query_circle(Vec2::NAN, 1.0, &mut out);
        t.query_circle(Vec2::ZERO, f32::NAN, &mut out);
        t.query_box(Vec2::NAN, Vec2::ONE, &mut out);
        t.query_ray(Vec2::ZERO, Vec2::NAN, 1.0, &mut out);
        t.query_ray(Vec2::ZERO, Vec2::X, f32::NAN, &mut out);
        assert!(out.is_empty());
    }

    #[test]
    fn bad_worlds_are_rejected() {
        let bad = |centre: Vec2, half_width: f32, max_depth: u8| {
            Quadtree::new(&QuadtreeDesc {
                centre,
                half_width,
                max_depth,
            })
            .is_err()
        };
        assert!(bad(Vec2::ZERO, 0.0, 4));
        assert!(bad(Vec2::ZERO, -1.0, 4));
        assert!(bad(Vec2::ZERO, f32::NAN, 4));
        assert!(bad(Vec2::INFINITY, 1.0, 4));
        assert!(bad(Vec2::ZERO, f32::MAX, 4));
        assert!(bad(Vec2::ZERO, 100.0, MAX_DEPTH_LIMIT + 1));
        assert!(bad(Vec2::ZERO, 1e-37, 8));
        assert!(!bad(Vec2::ZERO, 1e-37, 3));
        assert!(!bad(Vec2::ZERO, 1.0, 0));
    }

    #[test]
    fn objects_outside_the_world_are_kept_and_found() {
        let mut t = tree(5);
        // World is x in [-54, 74], z in [-84, 44].
        let far = t.insert(at(1e6, 3.0), 0.5, 1).unwrap();
        let near = t.insert(at(74.6, 3.0), 0.5, 2).unwrap(); // just outside, overlaps the next
        let inside = t.insert(at(73.8, 3.0), 0.5, 3).unwrap();
        let corner = t.insert(at(-500.0, -500.0), 2.0, 4).unwrap();
        let huge = t.insert(at(-30.0, 0.0), 2e6, 5).unwrap();
        assert_eq!(t.location(far), Ok((5, 31, 21)));
        assert_eq!(t.location(near), Ok((5, 31, 21)));
        assert_eq!(t.location(inside), Ok((5, 31, 21)));
        assert_eq!(t.location(corner), Ok((5, 0, 0)));
        assert_eq!(t.location(huge), Ok((0, 0, 0)));

        let mut out = Vec::new();
        t.query_circle(Vec2::new(1e6, 3.0), 0.1, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![1, 5]);
        out.clear();
        t.query_box(
            Vec2::new(-600.0, -600.0),
            Vec2::new(-499.0, -499.0),
            &mut out,
        );
        out.sort_unstable();
        assert_eq!(out, vec![4, 5]);
        out.clear();
        // A ray along the border row, out past the far object.
        t.query_ray(Vec2::new(0.0, 3.0), Vec2::X, f32::INFINITY, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![1, 2, 3, 5]);
        out.clear();
        t.query_ray_3d(
            Vec3::new(-510.0, 9.0, -500.0),
            Vec3::new(1.0, -1.0, 0.0),
            8.5,
            &mut out,
        );
        out.sort_unstable();
        assert_eq!(out, vec![4, 5]);

        let mut pairs = Vec::new();
        t.pairs_into(&mut pairs);
        pairs.sort_unstable();
        assert_eq!(pairs, vec![(1, 5), (2, 3), (2, 5), (3, 5), (4, 5)]);
        // Moving back inside and out again keeps everything consistent.
        t.move_object(far, at(0.0, 0.0), 0.5).unwrap();
        t.move_object(far, at(-1e7, 1e7), 0.5).unwrap();
        assert_eq!(t.location(far), Ok((5, 0, 31)));
        assert_eq!(t.remove(far), Ok(1));
    }

    #[test]
    fn far_from_the_origin_tiny_cells_still_find_every_hit() {
        // Depth-12 cells (4.9 cm) smaller than the f32 spacing 1e6 m out (6.25 cm).
        let mut t = Quadtree::new(&QuadtreeDesc {
            centre: Vec2::new(1e6, -1e6),
            half_width: 100.0,
            max_depth: 12,
        })
        .unwrap();
        let (o, dir) = (Vec2::new(1e6 - 30.0, -1e6 - 20.0), Vec2::new(0.7, 0.3));
        let mut expected = Vec::new();
        for i in 0..400u32 {
            // Points along the ray, rounded to f32: up to 3 cm off it, against 2 cm radii.
            let p = o + dir * (i as f32 * 0.06);
            t.insert(at(p.x, p.y), 0.02, i).unwrap();
            if circle_overlaps_segment(p, 0.02, o, dir, f32::INFINITY) {
                expected.push(i);
            }
        }
        let mut out = Vec::new();
        t.query_ray(o, dir, f32::INFINITY, &mut out);
        out.sort_unstable();
        assert_eq!(out, expected);
        assert!(expected.len() > 50 && expected.len() < 350);
        // Every object touches the next one's circle or not exactly as the shared test says.
        let mut pairs = Vec::new();
        t.pairs_into(&mut pairs);
        pairs.sort_unstable();
        let mut brute = Vec::new();
        for a in 0..400usize {
            for b in a + 1..400 {
                let (pa, pb) = (t.slots.nodes[a].centre, t.slots.nodes[b].centre);
                if circles_overlap(pa, 0.02, pb, 0.02) {
                    brute.push((a as u32, b as u32));
                }
            }
        }
        assert!(!brute.is_empty());
        assert_eq!(pairs, brute);
    }

    #[test]
    fn search_plan_picks_exactly_one_direction() {
        // Few big objects search down; many small ones do not search up to them.
        let plan = search_plan(&[1, 0, 3, 40, 40, 5000]);
        assert!(plan.searches(0, 5) && !plan.searches(5, 0));
        assert!(plan.searches(2, 5) && !plan.searches(5, 2));
        // Equally filled neighbours: each small object looks up at a few big cells instead.
        assert!(plan.searches(4, 3) && !plan.searches(3, 4));
        for d in 0..6 {
            for e in 0..6 {
                if d != e {
                    assert_ne!(plan.searches(d, e), plan.searches(e, d), "{d} vs {e}");
                }
            }
        }
    }

    #[test]
    fn pairs_are_deterministic_and_unique() {
        let build = || {
            let mut t = tree(6);
            let mut ids = Vec::new();
            for i in 0..200u32 {
                let x = ((i * 37) % 101) as f32 - 40.0;
                let z = ((i * 53) % 97) as f32 - 60.0;
                let r = 0.3 + ((i * 7) % 13) as f32 * 0.4;
                ids.push(t.insert(at(x, z), r, i).unwrap());
            }
            for (k, id) in ids.iter().enumerate().step_by(3) {
                t.move_object(*id, at(k as f32 * 0.5 - 50.0, 1.0), 1.5)
                    .unwrap();
            }
            for id in ids.iter().step_by(7) {
                t.remove(*id).unwrap();
            }
            t
        };
        let (mut p, mut q) = (Vec::new(), Vec::new());
        build().pairs_into(&mut p);
        build().pairs_into(&mut q);
        assert_eq!(p, q);
        assert!(!p.is_empty());
        let n = p.len();
        p.sort_unstable();
        p.dedup();
        assert_eq!(p.len(), n, "a pair was reported twice");
        assert!(p.iter().all(|&(a, b)| a < b));
    }
}
