//! Storage shared by the quadtree and the grid: object slots linked into per-cell intrusive
//! doubly-linked lists (O(1) link/unlink, no allocation once the slots exist), and the geometry
//! of one square grid of cells.

use glam::{DVec2, Vec2};

use super::{ObjectId, QuadtreeError};

/// "No slot": ends a list, marks a free slot's cell.
pub(super) const NIL: u32 = u32::MAX;
const _: () = assert!(NIL == u32::from_ne_bytes([0xff; 4]));

/// What a query reads for every object it walks past, kept together (16 bytes) so a list walk
/// touches one cache line per object.
#[derive(Debug, Clone, Copy)]
pub(super) struct Node {
    pub centre: Vec2,
    pub radius: f32,
    /// Next slot in the same cell (or in the free list), `NIL` at the end.
    pub next: u32,
}

/// Object slots and the cell lists they are linked into.
#[derive(Debug, Clone)]
pub(super) struct Slots {
    pub nodes: Vec<Node>,
    prev: Vec<u32>,
    /// The cell a slot is linked into; `NIL` for a free slot.
    pub cell: Vec<u32>,
    pub user: Vec<u32>,
    /// First slot of each cell's list.
    pub heads: Vec<u32>,
    free: u32,
    len: usize,
}

impl Slots {
    pub fn new(cells: usize) -> Self {
        // Every head starts as NIL (all bits set), written as bytes: one memset, where
        // `vec![NIL; cells]` is an element loop that takes a third of a second for a depth-12
        // tree in an unoptimised build.
        let mut heads = vec![0u32; cells];
        bytemuck::cast_slice_mut::<u32, u8>(&mut heads).fill(0xff);
        Self {
            nodes: Vec::new(),
            prev: Vec::new(),
            cell: Vec::new(),
            user: Vec::new(),
            heads,
            free: NIL,
            len: 0,
        }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn reserve(&mut self, additional: usize) {
        self.nodes.reserve(additional);
        self.prev.reserve(additional);
        self.cell.reserve(additional);
        self.user.reserve(additional);
    }

    /// The slot behind `id` if it holds an object.
    pub fn live(&self, id: ObjectId) -> Result<usize, QuadtreeError> {
        let i = id.0 as usize;
        match self.cell.get(i) {
            Some(&c) if c != NIL => Ok(i),
            _ => Err(QuadtreeError::UnknownObject { id }),
        }
    }

    /// Takes a free slot (or a new one) and links it into `cell`.
    pub fn insert(
        &mut self,
        centre: Vec2,
        radius: f32,
        user: u32,
        cell: u32,
    ) -> Result<u32, QuadtreeError> {
        let slot = if self.free != NIL {
            let s = self.free;
            self.free = self.nodes[s as usize].next;
            self.user[s as usize] = user;
            s
        } else {
            let s = u32::try_from(self.nodes.len()).map_err(|_| QuadtreeError::TooManyObjects)?;
            if s == NIL {
                return Err(QuadtreeError::TooManyObjects);
            }
            self.nodes.push(Node {
                centre,
                radius,
                next: NIL,
            });
            self.prev.push(NIL);
            self.cell.push(NIL);
            self.user.push(user);
            s
        };
        let i = slot as usize;
        self.nodes[i].centre = centre;
        self.nodes[i].radius = radius;
        self.link(i, cell);
        self.len += 1;
        Ok(slot)
    }

    /// Unlinks a live slot and puts it on the free list; returns its user id.
    pub fn remove(&mut self, i: usize) -> u32 {
        self.unlink(i);
        self.cell[i] = NIL;
        self.nodes[i].next = self.free;
        self.free = i as u32;
        self.len -= 1;
        self.user[i]
    }

    /// Pushes slot `i` at the front of `cell`'s list.
    pub fn link(&mut self, i: usize, cell: u32) {
        let head = self.heads[cell as usize];
        self.nodes[i].next = head;
        self.prev[i] = NIL;
        if head != NIL {
            self.prev[head as usize] = i as u32;
        }
        self.heads[cell as usize] = i as u32;
        self.cell[i] = cell;
    }

    /// Takes slot `i` out of its cell's list (it stays live; `cell[i]` is stale until relinked).
    pub fn unlink(&mut self, i: usize) {
        let (prev, next) = (self.prev[i], self.nodes[i].next);
        if prev != NIL {
            self.nodes[prev as usize].next = next;
        } else {
            self.heads[self.cell[i] as usize] = next;
        }
        if next != NIL {
            self.prev[next as usize] = prev;
        }
    }

    /// Calls `f(slot, node)` for every object in cells `cells` (a run of one row).
    #[inline]
    pub fn walk_cells(&self, cells: std::ops::Range<usize>, f: &mut impl FnMut(u32, &Node)) {
        for &head in &self.heads[cells] {
            let mut a = head;
            while a != NIL {
                let node = &self.nodes[a as usize];
                f(a, node);
                a = node.next;
            }
        }
    }

    /// Calls `f` for every object in the cells of `r` at `level`.
    #[inline]
    pub fn walk_range(&self, level: &Level, r: CellRange, f: &mut impl FnMut(u32, &Node)) {
        for z in r.z0..=r.z1 {
            self.walk_cells(level.row(z, r.x0, r.x1), f);
        }
    }

    /// The same-level half of a pair search for slot `b` whose cell range is `r`: calls `f` for
    /// the objects in the cells of `r` that come before `b`'s cell in row-major order, and for
    /// those in `b`'s cell in lower slots.
    ///
    /// Two overlapping objects at one level each have the other's cell in their range, so
    /// exactly one of them sees the other here: the one later in (cell, slot) order.
    #[inline]
    pub fn walk_earlier(
        &self,
        level: &Level,
        r: CellRange,
        b: usize,
        f: &mut impl FnMut(u32, &Node),
    ) {
        // b's own cell is inside its range (its centre is inside its own box).
        let (cx, cz) = level.cell_xz(self.nodes[b].centre);
        for z in r.z0..cz {
            self.walk_cells(level.row(z, r.x0, r.x1), f);
        }
        if r.x0 < cx {
            self.walk_cells(level.row(cz, r.x0, cx - 1), f);
        }
        let mut a = self.heads[level.index(cx, cz) as usize];
        while a != NIL {
            let node = &self.nodes[a as usize];
            if (a as usize) < b {
                f(a, node);
            }
            a = node.next;
        }
    }

    /// Every slot in `cell`, in list order (most recently linked first).
    #[cfg(test)]
    pub fn cell_slots(&self, cell: u32) -> Vec<u32> {
        let mut out = Vec::new();
        let mut s = self.heads[cell as usize];
        while s != NIL {
            out.push(s);
            s = self.nodes[s as usize].next;
        }
        out
    }
}

/// One square grid of `n * n` cells of side `size`, stored from `offset` in [`Slots::heads`],
/// row-major (z rows, x columns).
///
/// Cell maths is done in `f64` on offsets from the grid's corner (`min`, exactly the world's
/// centre minus its half-width): a point's offset is the difference of its `f32` coordinate and
/// the corner, exact in `f64` for any point near the grid, so a cell is found as precisely 1e6 m
/// from the origin as at it, even where the cells are smaller than the `f32` spacing of the
/// coordinates there.
///
/// Positions outside the grid map to the border cells (index clamping). Because clamping is
/// monotonic, "the cell range of a box contains the cell of every point in the box" still holds
/// for points and boxes outside the grid, which is what keeps out-of-bounds objects findable.
#[derive(Debug, Clone, Copy)]
pub(super) struct Level {
    min: DVec2,
    size: f64,
    inv_size: f64,
    n: u32,
    offset: u32,
    /// How far a query box is grown to reach every cell whose loose bounds it may touch.
    pad: f64,
}

/// Extra query growth, as a fraction of a cell, that absorbs rounding in the cell computations
/// and in the overlap tests near the grid: `f64` rounding there is about 2^-40 of a cell at the
/// depth limit, so 1/64 of a cell is orders of magnitude more.
const SLACK: f64 = 1.0 / 64.0;

/// Far from the grid (a query or ray starting 1e12 m away) the rounding grows with the
/// magnitudes involved instead: each computed bound is also moved out by `GUARD` times the
/// magnitudes it was computed from, 8 times the `f64` rounding bound of the few operations
/// behind it, so no distance makes a query miss a cell.
const GUARD: f64 = 1.0 / (1u64 << 50) as f64;

/// An inclusive range of cell columns and rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct CellRange {
    pub x0: u32,
    pub x1: u32,
    pub z0: u32,
    pub z1: u32,
}

impl Level {
    /// A grid with its corner at `min` (x, z) and cells of side `size`. `reach` is the largest
    /// radius an object in this grid may have (half a cell for looseness 2): queries grow by it.
    pub fn new(min: DVec2, size: f64, n: u32, offset: u32, reach: f64) -> Self {
        Self {
            min,
            size,
            inv_size: 1.0 / size,
            n,
            offset,
            pad: reach + size * SLACK,
        }
    }

    /// The offset of `p` from the grid's corner, in `f64`.
    #[inline]
    fn rel(&self, p: Vec2) -> DVec2 {
        p.as_dvec2() - self.min
    }

    /// Column (or row) of an offset from the corner, clamped into the grid. NaN maps to 0.
    #[inline]
    fn coord(&self, v: f64) -> u32 {
        // `as` truncates toward zero and saturates; after the clamp that equals `floor` (values
        // in (-1, 0) go to 0 either way) without `floor`'s libm call on baseline x86-64.
        let i = (v * self.inv_size) as i32;
        i.clamp(0, self.n as i32 - 1) as u32
    }

    #[inline]
    pub fn cell_xz(&self, p: Vec2) -> (u32, u32) {
        let r = self.rel(p);
        (self.coord(r.x), self.coord(r.y))
    }

    /// Index into [`Slots::heads`] of the cell holding `p`.
    #[inline]
    pub fn cell_of(&self, p: Vec2) -> u32 {
        let (x, z) = self.cell_xz(p);
        self.index(x, z)
    }

    #[inline]
    pub fn index(&self, x: u32, z: u32) -> u32 {
        self.offset + z * self.n + x
    }

    /// Indices into [`Slots::heads`] of columns `x0..=x1` of row `z`.
    #[inline]
    pub fn row(&self, z: u32, x0: u32, x1: u32) -> std::ops::Range<usize> {
        self.index(x0, z) as usize..self.index(x1, z) as usize + 1
    }

    /// Indices into [`Slots::heads`] of all of this grid's cells, row-major.
    pub fn cells(&self) -> std::ops::Range<usize> {
        self.offset as usize..(self.offset + self.n * self.n) as usize
    }

    /// The columns (or rows) whose loose bounds may reach `lo - grow ..= hi + grow`, `lo` and
    /// `hi` offsets from the corner.
    #[inline]
    fn span(&self, lo: f64, hi: f64, grow: f64) -> (u32, u32) {
        let below = grow + self.pad + GUARD * (lo.abs() + grow);
        let above = grow + self.pad + GUARD * (hi.abs() + grow);
        (self.coord(lo - below), self.coord(hi + above))
    }

    /// Cells whose loose bounds may overlap the box `min..=max`.
    #[inline]
    pub fn range(&self, min: Vec2, max: Vec2) -> CellRange {
        let (lo, hi) = (self.rel(min), self.rel(max));
        let (x0, x1) = self.span(lo.x, hi.x, 0.0);
        let (z0, z1) = self.span(lo.y, hi.y, 0.0);
        CellRange { x0, x1, z0, z1 }
    }

    /// Cells whose loose bounds may overlap the circle `(centre, radius)` (its bounding box,
    /// not rounded to `f32`).
    #[inline]
    pub fn range_circle(&self, centre: Vec2, radius: f32) -> CellRange {
        let (c, r) = (self.rel(centre), f64::from(radius));
        let (x0, x1) = self.span(c.x, c.x, r);
        let (z0, z1) = self.span(c.y, c.y, r);
        CellRange { x0, x1, z0, z1 }
    }

    /// Calls `f(x0, x1, z)` for each row `z` of cells whose loose bounds may touch the segment
    /// `origin + t * dir`, `0 <= t <= max_t`, with the columns `x0..=x1` of that row.
    /// Inputs must be finite except `max_t`, which may be `+inf`.
    pub fn segment_rows(
        &self,
        origin: Vec2,
        dir: Vec2,
        max_t: f32,
        mut f: impl FnMut(u32, u32, u32),
    ) {
        let (o, d, max_t) = (self.rel(origin), dir.as_dvec2(), f64::from(max_t));
        // One coordinate at t, with a bound on its rounding (GUARD times the magnitudes it is
        // made of). `0 * inf` would be NaN: an axis the ray does not move along stays at the
        // origin. An infinite coordinate needs no guard.
        let at = |o: f64, d: f64, t: f64| {
            let s = if d == 0.0 { 0.0 } else { d * t };
            let v = o + s;
            let guard = if v.is_finite() {
                GUARD * (o.abs() + s.abs())
            } else {
                0.0
            };
            (v, guard)
        };
        // The cells reached from the coordinates at two values of t, grown like a query box.
        let cover = |(a, ga): (f64, f64), (b, gb): (f64, f64)| {
            let lo = (a - ga).min(b - gb) - self.pad;
            let hi = (a + ga).max(b + gb) + self.pad;
            (self.coord(lo), self.coord(hi))
        };
        let rows = cover(at(o.y, d.y, 0.0), at(o.y, d.y, max_t));
        for z in rows.0..=rows.1 {
            // The row's band of z, grown like a query box and by the rounding of the t's below;
            // the border rows also stand for everything beyond them (clamped cells), so their
            // band runs to infinity.
            let g = GUARD * o.y.abs();
            let lo = if z == 0 {
                f64::NEG_INFINITY
            } else {
                let v = f64::from(z) * self.size - self.pad;
                v - g - GUARD * v.abs()
            };
            let hi = if z + 1 == self.n {
                f64::INFINITY
            } else {
                let v = f64::from(z + 1) * self.size + self.pad;
                v + g + GUARD * v.abs()
            };
            let (t0, t1) = if d.y == 0.0 {
                if o.y < lo || o.y > hi {
                    continue;
                }
                (0.0, max_t)
            } else {
                let (a, b) = ((lo - o.y) / d.y, (hi - o.y) / d.y);
                (a.min(b).max(0.0), a.max(b).min(max_t))
            };
            // No NaN here: callers pass a non-NaN max_t, and min/max drop a NaN operand.
            if t0 > t1 {
                continue;
            }
            let (x0, x1) = cover(at(o.x, d.x, t0), at(o.x, d.x, t1));
            f(x0, x1, z);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn link_unlink_keeps_lists_consistent() {
        let mut s = Slots::new(3);
        let a = s.insert(Vec2::ZERO, 1.0, 10, 0).unwrap();
        let b = s.insert(Vec2::ZERO, 1.0, 11, 0).unwrap();
        let c = s.insert(Vec2::ZERO, 1.0, 12, 0).unwrap();
        assert_eq!(s.cell_slots(0), vec![c, b, a]);
        // Middle, then head, then last.
        s.unlink(b as usize);
        s.link(b as usize, 2);
        assert_eq!(s.cell_slots(0), vec![c, a]);
        assert_eq!(s.remove(c as usize), 12);
        assert_eq!(s.cell_slots(0), vec![a]);
        assert_eq!(s.remove(a as usize), 10);
        assert_eq!(s.cell_slots(0), Vec::<u32>::new());
        assert_eq!(s.cell_slots(2), vec![b]);
        assert_eq!(s.len(), 1);
        // Freed slots are reused last-freed first.
        assert_eq!(s.insert(Vec2::ONE, 2.0, 13, 1).unwrap(), a);
        assert_eq!(s.user[a as usize], 13);
        assert!(s.live(ObjectId(c)).is_err());
        assert!(s.live(ObjectId(99)).is_err());
    }

    #[test]
    fn coordinates_clamp_to_border_cells() {
        let l = Level::new(DVec2::new(-8.0, -8.0), 2.0, 8, 0, 1.0);
        assert_eq!(l.cell_xz(Vec2::new(-8.0, 7.99)), (0, 7));
        assert_eq!(l.cell_xz(Vec2::new(-1e30, 1e30)), (0, 7));
        assert_eq!(l.cell_xz(Vec2::new(8.0, -8.5)), (7, 0));
        assert_eq!(l.cell_of(Vec2::new(0.5, 0.5)), 4 * 8 + 4);
        // A point query grows by half a cell (plus slack): 2 cells per axis here.
        assert_eq!(
            l.range(Vec2::new(0.5, 0.5), Vec2::new(0.5, 0.5)),
            CellRange {
                x0: 3,
                x1: 4,
                z0: 3,
                z1: 4
            }
        );
    }

    #[test]
    fn segment_rows_cover_a_diagonal_and_beyond_the_border() {
        let l = Level::new(DVec2::ZERO, 1.0, 4, 0, 0.5);
        let mut rows = Vec::new();
        l.segment_rows(
            Vec2::new(0.5, 0.5),
            Vec2::new(1.0, 1.0),
            10.0,
            |x0, x1, z| rows.push((x0, x1, z)),
        );
        // Row 0's loose cells reach z = 1.5, where the segment is at x = 1.5: column 2's corner.
        assert_eq!(rows, vec![(0, 2, 0), (0, 3, 1), (0, 3, 2), (1, 3, 3)]);
        rows.clear();
        // Horizontal ray far outside: only the border row, all columns right of the origin.
        l.segment_rows(
            Vec2::new(1.5, 100.0),
            Vec2::X,
            f32::INFINITY,
            |x0, x1, z| rows.push((x0, x1, z)),
        );
        assert_eq!(rows, vec![(0, 3, 3)]);
    }
}
