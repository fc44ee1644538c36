//! A uniform grid: one level of the quadtree's cells, plus a list for objects too big for them.

use glam::{Vec2, Vec3};

use super::cells::{CellRange, Level, Node, Slots, NIL};
use super::{
    check_sphere, circle_overlaps_box, circle_overlaps_segment, circles_overlap, ordered,
    BroadPhase, ObjectId, QuadtreeError,
};

/// World bounds and resolution of a [`UniformGrid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformGridDesc {
    /// Centre of the square world on the ground plane (x, z).
    pub centre: Vec2,
    /// Half the world's side, in metres (> 0).
    pub half_width: f32,
    /// Cells per side (1 to 4096); a cell's side is `2 * half_width / cells_per_side`.
    pub cells_per_side: u32,
}

/// A uniform grid over the ground plane, with the [`super::Quadtree`]'s API.
///
/// An object whose radius is at most half a cell lives in the cell holding its centre (clamped
/// to the border for objects outside the world), so a query grows by half a cell. Bigger objects
/// go to a separate "oversize" list that every query and every object's pair search checks:
/// the grid is good when radii are close to uniform, and degrades (like all grids) when they are
/// not, which is what the benchmarks compare against the quadtree.
#[derive(Debug, Clone)]
pub struct UniformGrid {
    desc: UniformGridDesc,
    level: Level,
    /// The largest radius kept in the cells.
    reach: f32,
    /// The extra list's index in `slots.heads`.
    oversize: u32,
    slots: Slots,
}

impl UniformGrid {
    /// An empty grid; allocates its `cells_per_side^2` cells now.
    pub fn new(desc: &UniformGridDesc) -> Result<Self, QuadtreeError> {
        let UniformGridDesc {
            centre,
            half_width: w,
            cells_per_side: n,
        } = *desc;
        let (lo, hi) = (centre - w, centre + w);
        if !(centre.is_finite() && w.is_finite() && w > 0.0 && lo.is_finite() && hi.is_finite()) {
            return Err(QuadtreeError::InvalidWorld {
                centre,
                half_width: w,
            });
        }
        if !(1..=4096).contains(&n) {
            return Err(QuadtreeError::InvalidCellCount { cells_per_side: n });
        }
        let size = 2.0 * w / n as f32;
        if !(size.is_finite() && size >= f32::MIN_POSITIVE) {
            return Err(QuadtreeError::InvalidWorld {
                centre,
                half_width: w,
            });
        }
        let reach = 0.5 * size;
        // The corner in f64: exactly centre - W (both are f32), wherever the world sits.
        let min = centre.as_dvec2() - f64::from(w);
        Ok(Self {
            desc: *desc,
            level: Level::new(min, f64::from(size), n, 0, f64::from(reach)),
            reach,
            oversize: n * n,
            slots: Slots::new((n * n) as usize + 1),
        })
    }

    /// The bounds and resolution this grid was built with.
    pub fn desc(&self) -> &UniformGridDesc {
        &self.desc
    }

    /// Makes room for `additional` more objects.
    pub fn reserve(&mut self, additional: usize) {
        self.slots.reserve(additional);
    }

    fn cell_for(&self, centre: Vec2, radius: f32) -> u32 {
        if radius <= self.reach {
            self.level.cell_of(centre)
        } else {
            self.oversize
        }
    }

    fn walk(&self, cell: u32, f: &mut impl FnMut(u32, &Node)) {
        let cell = cell as usize;
        self.slots.walk_cells(cell..cell + 1, f);
    }

    /// Walks the objects in the cells `r` and the oversize list.
    fn visit(&self, r: CellRange, mut f: impl FnMut(u32, &Node)) {
        self.slots.walk_range(&self.level, r, &mut f);
        self.walk(self.oversize, &mut f);
    }

    /// Reports the pairs object `b` is responsible for: a small object, its partners at cell
    /// level that come before it (see `Slots::walk_earlier`); an oversize one, every small
    /// partner in the cells its box covers and the oversize partners in lower slots.
    fn pairs_of(&self, b: usize, f: &mut impl FnMut(u32, u32)) {
        let nb = self.slots.nodes[b];
        let user_b = self.slots.user[b];
        let big = self.slots.cell[b] == self.oversize;
        let mut report = |a: u32, na: &Node| {
            if circles_overlap(na.centre, na.radius, nb.centre, nb.radius) {
                let (p, q) = ordered(self.slots.user[a as usize], user_b);
                f(p, q);
            }
        };
        let r = self.level.range_circle(nb.centre, nb.radius);
        if big {
            self.slots.walk_range(&self.level, r, &mut report);
            self.walk(self.oversize, &mut |a, na| {
                if (a as usize) < b {
                    report(a, na);
                }
            });
        } else {
            self.slots.walk_earlier(&self.level, r, b, &mut report);
        }
    }
}

impl BroadPhase for UniformGrid {
    fn insert(&mut self, centre: Vec3, radius: f32, user: u32) -> Result<ObjectId, QuadtreeError> {
        let c = check_sphere(centre, radius)?;
        let cell = self.cell_for(c, radius);
        self.slots.insert(c, radius, user, cell).map(ObjectId)
    }

    fn move_object(
        &mut self,
        id: ObjectId,
        centre: Vec3,
        radius: f32,
    ) -> Result<(), QuadtreeError> {
        let i = self.slots.live(id)?;
        let c = check_sphere(centre, radius)?;
        let cell = self.cell_for(c, radius);
        self.slots.nodes[i].centre = c;
        self.slots.nodes[i].radius = radius;
        if cell != self.slots.cell[i] {
            self.slots.unlink(i);
            self.slots.link(i, cell);
        }
        Ok(())
    }

    fn remove(&mut self, id: ObjectId) -> Result<u32, QuadtreeError> {
        let i = self.slots.live(id)?;
        Ok(self.slots.remove(i))
    }

    fn len(&self) -> usize {
        self.slots.len()
    }

    /// Each pair is reported once (see `pairs_of`). Order: when the grid is sparse (fewer
    /// objects than a quarter of the cells) by slot, otherwise cell by cell and then the
    /// oversize list, which keeps neighbouring searches in cache; deterministic either way.
    fn for_each_pair<F: FnMut(u32, u32)>(&self, mut f: F) {
        let cells = self.level.cells();
        if self.slots.len() * 4 < cells.len() {
            for (b, &cell) in self.slots.cell.iter().enumerate() {
                if cell != NIL {
                    self.pairs_of(b, &mut f);
                }
            }
            return;
        }
        for cell in cells.chain([self.oversize as usize]) {
            let mut b = self.slots.heads[cell];
            while b != NIL {
                self.pairs_of(b as usize, &mut f);
                b = self.slots.nodes[b as usize].next;
            }
        }
    }

    fn query_circle(&self, centre: Vec2, radius: f32, out: &mut Vec<u32>) {
        if !(centre.is_finite() && radius >= 0.0) {
            return;
        }
        self.visit(self.level.range_circle(centre, radius), |s, n| {
            if circles_overlap(n.centre, n.radius, centre, radius) {
                out.push(self.slots.user[s as usize]);
            }
        });
    }

    fn query_box(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>) {
        if !(min.x <= max.x && min.y <= max.y) {
            return;
        }
        self.visit(self.level.range(min, max), |s, n| {
            if circle_overlaps_box(n.centre, n.radius, min, max) {
                out.push(self.slots.user[s as usize]);
            }
        });
    }

    fn query_ray(&self, origin: Vec2, dir: Vec2, max_t: f32, out: &mut Vec<u32>) {
        if !(origin.is_finite() && dir.is_finite() && max_t >= 0.0) {
            return;
        }
        let mut hit = |s: u32, n: &Node| {
            if circle_overlaps_segment(n.centre, n.radius, origin, dir, max_t) {
                out.push(self.slots.user[s as usize]);
            }
        };
        self.level.segment_rows(origin, dir, max_t, |x0, x1, z| {
            self.slots.walk_cells(self.level.row(z, x0, x1), &mut hit);
        });
        self.walk(self.oversize, &mut hit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> UniformGrid {
        UniformGrid::new(&UniformGridDesc {
            centre: Vec2::ZERO,
            half_width: 10.0,
            cells_per_side: 10,
        })
        .unwrap()
    }

    #[test]
    fn small_objects_go_to_cells_big_ones_to_the_oversize_list() {
        let mut g = grid();
        let small = g.insert(Vec3::new(0.5, 0.0, 0.5), 1.0, 1).unwrap();
        let big = g.insert(Vec3::new(0.5, 0.0, 0.5), 1.01, 2).unwrap();
        let far = g.insert(Vec3::new(-50.0, 0.0, 0.2), 0.5, 3).unwrap();
        assert_eq!(g.slots.cell[small.index() as usize], 5 * 10 + 5);
        assert_eq!(g.slots.cell[big.index() as usize], g.oversize);
        assert_eq!(g.slots.cell[far.index() as usize], 5 * 10);
        g.move_object(big, Vec3::new(-49.0, 0.0, 0.0), 0.6).unwrap();
        assert_eq!(g.slots.cell[big.index() as usize], 5 * 10);
        let mut pairs = Vec::new();
        g.pairs_into(&mut pairs);
        assert_eq!(pairs, vec![(2, 3)]);
        g.move_object(big, Vec3::new(0.0, 0.0, 0.0), 60.0).unwrap();
        pairs.clear();
        g.pairs_into(&mut pairs);
        pairs.sort_unstable();
        assert_eq!(pairs, vec![(1, 2), (2, 3)]);
        let mut out = Vec::new();
        g.query_ray(Vec2::new(-60.0, 0.2), Vec2::X, 5.0, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![2]);
        out.clear();
        g.query_ray(Vec2::new(-60.0, 0.2), Vec2::X, 10.0, &mut out);
        out.sort_unstable();
        assert_eq!(out, vec![2, 3]);
        assert_eq!(g.remove(far), Ok(3));
        assert_eq!(g.len(), 2);
    }

    #[test]
    fn bad_grids_are_rejected() {
        let bad = |half_width: f32, cells_per_side: u32| {
            UniformGrid::new(&UniformGridDesc {
                centre: Vec2::ZERO,
                half_width,
                cells_per_side,
            })
            .is_err()
        };
        assert!(bad(10.0, 0));
        assert!(bad(10.0, 4097));
        assert!(bad(0.0, 4));
        assert!(bad(f32::MAX, 4));
        assert!(!bad(10.0, 1));
    }
}
