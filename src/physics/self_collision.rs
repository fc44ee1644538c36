//! Particle-particle collision inside one mesh, so a cloth folds onto itself instead of passing
//! through (after Müller's Ten Minute Physics "self collision" demo): a spatial hash of the
//! particles, rebuilt every substep at the predicted positions, finds the pairs closer than the
//! thickness (leaving pairs that close at rest to the springs); after the spring sweeps each
//! pair is pushed apart to `min(thickness, rest distance)` and part of its sliding is removed
//! (friction). Only ever removes motion.

use glam::{Vec3, Vec3A};

use super::PhysicsError;

/// Self-collision settings of a mesh ([`crate::physics::SpringMesh::self_collision`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SelfCollision {
    /// Particles closer than this (metres) push apart; about the particle spacing, at most half a
    /// substep's travel below it (faster particles can pass each other: cap speeds with
    /// [`crate::physics::StepConfig::max_speed`]).
    pub thickness: f32,
    /// Fraction of a touching pair's sliding removed per substep, in `[0, 1]`.
    pub friction: f32,
    /// Positions at rest: pairs closer than this at rest only keep their rest distance.
    pub rest: Vec<Vec3>,
}

impl SelfCollision {
    /// Settings for a mesh at rest at `rest`.
    pub fn new(thickness: f32, friction: f32, rest: Vec<Vec3>) -> Result<Self, PhysicsError> {
        let s = Self {
            thickness,
            friction,
            rest,
        };
        s.validate(s.rest.len())?;
        Ok(s)
    }

    /// Checks the parameters and that `rest` has one entry per particle.
    pub(crate) fn validate(&self, particles: usize) -> Result<(), PhysicsError> {
        if !(self.thickness.is_finite() && self.thickness > 0.0) {
            return Err(PhysicsError::InvalidParameter {
                name: "self-collision thickness",
                value: self.thickness.into(),
                expected: "finite and > 0 metres",
            });
        }
        if !(0.0..=1.0).contains(&self.friction) {
            return Err(PhysicsError::InvalidParameter {
                name: "self-collision friction",
                value: self.friction.into(),
                expected: "in [0, 1]",
            });
        }
        if self.rest.len() != particles {
            return Err(PhysicsError::InconsistentMesh {
                what: "self-collision rest positions (one per particle)",
            });
        }
        Ok(())
    }
}

/// A dense spatial hash over particle positions: `start[cell]..start[cell + 1]` indexes
/// `entries`, the particles of the cells that hash there, and `pos`, their positions in the
/// same order (a search reads a cell's positions from consecutive memory). Buffers are kept
/// between builds.
#[derive(Debug, Clone, Default)]
pub(crate) struct SpatialHash {
    spacing: f32,
    mask: usize,
    start: Vec<u32>,
    entries: Vec<u32>,
    pos: Vec<Vec3A>,
    rest: Vec<Vec3A>,
}

impl SpatialHash {
    fn cell(&self, p: Vec3A) -> [i32; 3] {
        // `as` saturates: far-away or non-finite positions land in the border cells.
        (p / self.spacing).floor().to_array().map(|c| c as i32)
    }

    fn slot(&self, [x, y, z]: [i32; 3]) -> usize {
        let h = (x.wrapping_mul(92_837_111))
            ^ (y.wrapping_mul(689_287_499))
            ^ (z.wrapping_mul(283_923_481));
        (h as u32 as usize) & self.mask
    }

    /// Hashes the first `n` positions of `xd` with cells of `spacing`.
    fn build(&mut self, xd: &[[Vec3A; 2]], rest: &[Vec3], n: usize, spacing: f32) {
        self.spacing = spacing;
        let size = (2 * n).next_power_of_two().max(2);
        self.mask = size - 1;
        self.start.clear();
        self.start.resize(size + 1, 0);
        self.entries.resize(n, 0);
        for x in &xd[..n] {
            let s = self.slot(self.cell(x[0]));
            self.start[s] += 1;
        }
        let mut sum = 0;
        for s in &mut self.start {
            sum += *s;
            *s = sum;
        }
        self.pos.resize(n, Vec3A::ZERO);
        self.rest.resize(n, Vec3A::ZERO);
        for (i, (x, &r)) in xd[..n].iter().zip(rest).enumerate() {
            let s = self.slot(self.cell(x[0]));
            self.start[s] -= 1;
            let k = self.start[s] as usize;
            (self.entries[k], self.pos[k], self.rest[k]) = (i as u32, x[0], r.into());
        }
    }
}

/// Pairs are searched this many thicknesses out.
const SEARCH_MARGIN: f32 = 1.5;

/// The pairs found by the last search and how far particles may have moved since.
#[derive(Debug, Clone, Default)]
pub(crate) struct Pairs {
    pub(crate) pairs: Vec<[u32; 2]>,
    hash: SpatialHash,
    /// Upper bound of any particle's travel since the search; None: search again.
    travel: Option<f32>,
}

impl Pairs {
    /// Forces a new search at the next substep.
    pub(crate) fn invalidate(&mut self) {
        self.travel = None;
    }

    /// Searches again unless every particle moved so little since the last search (at most
    /// `reach` more this substep) that no pair outside the list can have come within the
    /// thickness: a pair now closer than `t` was closer than `t * SEARCH_MARGIN` then.
    pub(crate) fn refresh(&mut self, sc: &SelfCollision, xd: &[[Vec3A; 2]], n: usize, reach: f32) {
        let slack = 0.5 * (SEARCH_MARGIN - 1.0) * sc.thickness;
        match self.travel {
            Some(t) if t + reach <= slack => {}
            _ => {
                find_pairs(sc, xd, n, &mut self.hash, &mut self.pairs);
                self.travel = Some(0.0);
            }
        }
    }

    /// Adds the substep's largest displacement to the travel bound.
    pub(crate) fn moved(&mut self, distance: f32) {
        if let Some(t) = &mut self.travel {
            *t += distance;
        }
    }
}

/// Finds the pairs within `SEARCH_MARGIN` thicknesses at the predicted positions (each once).
/// Particles are visited cell by cell in the hash's order, so the particles of one cell share
/// the lookup of their 14 neighbour cells and read them from consecutive memory.
fn find_pairs(
    sc: &SelfCollision,
    xd: &[[Vec3A; 2]],
    n: usize,
    hash: &mut SpatialHash,
    pairs: &mut Vec<[u32; 2]>,
) {
    // Pairs a little farther apart may still close in on each other during the sweeps.
    let t = sc.thickness * SEARCH_MARGIN;
    hash.build(xd, &sc.rest, n, t);
    pairs.clear();
    let mut cell = None;
    let mut ranges = [(0usize, 0usize); FORWARD.len()];
    for ((&i, &x), &rest) in hash.entries.iter().zip(&hash.pos).zip(&hash.rest) {
        let here = hash.cell(x);
        if cell != Some(here) {
            cell = Some(here);
            let [cx, cy, cz] = here;
            let mut slots = [usize::MAX; FORWARD.len()];
            for (k, [dx, dy, dz]) in FORWARD.into_iter().enumerate() {
                let s = hash.slot([cx + dx, cy + dy, cz + dz]);
                // Two cells hashed to one slot: visit it once, or its pairs come twice.
                ranges[k] = if slots[..k].contains(&s) {
                    (0, 0)
                } else {
                    (hash.start[s] as usize, hash.start[s + 1] as usize)
                };
                slots[k] = s;
            }
        }
        // Its own cell (later particles only) and the 13 neighbour cells "ahead" of it: every
        // pair in different cells is met from exactly one side.
        for (k, &(from, to)) in ranges.iter().enumerate() {
            let (js, ys, rs) = (
                &hash.entries[from..to],
                &hash.pos[from..to],
                &hash.rest[from..to],
            );
            for ((&j, &y), &r) in js.iter().zip(ys).zip(rs) {
                let ahead = k > 0 || j > i;
                // Pairs this close at rest are neighbours the springs already keep apart.
                if ahead
                    && j != i
                    && (y - x).length_squared() < t * t
                    && (r - rest).length_squared() >= t * t
                {
                    pairs.push([i, j]);
                }
            }
        }
    }
}

/// The cell itself, then the 13 of its 26 neighbours whose offset is lexicographically positive.
const FORWARD: [[i32; 3]; 14] = [
    [0, 0, 0],
    [1, 0, 0],
    [-1, 1, 0],
    [0, 1, 0],
    [1, 1, 0],
    [-1, -1, 1],
    [0, -1, 1],
    [1, -1, 1],
    [-1, 0, 1],
    [0, 0, 1],
    [1, 0, 1],
    [-1, 1, 1],
    [0, 1, 1],
    [1, 1, 1],
];

/// Pushes every touching pair apart and removes part of its sliding, updating positions and
/// substep displacements together (XPBD derives velocity from the displacement).
pub(crate) fn project(
    sc: &SelfCollision,
    pairs: &[[u32; 2]],
    xd: &mut [[Vec3A; 2]],
    inv_mass: &[f32],
) {
    let t2 = sc.thickness * sc.thickness;
    for &[i, j] in pairs {
        let (i, j) = (i as usize, j as usize);
        let (wi, wj) = (inv_mass[i], inv_mass[j]);
        let wsum = wi + wj;
        let ([xi, di], [xj, dj]) = (xd[i], xd[j]);
        let d = xi - xj;
        let dist2 = d.length_squared();
        let rest2 = sc.rest[i].distance_squared(sc.rest[j]);
        if dist2 >= t2 || dist2 == 0.0 || dist2 > rest2 || wsum == 0.0 {
            continue;
        }
        let min = if rest2 < t2 {
            rest2.sqrt()
        } else {
            sc.thickness
        };
        let dist = dist2.sqrt();
        let n = d * (1.0 / dist);
        let push = n * ((min - dist) / wsum);
        let rel = di - dj;
        let slide = (rel - n * n.dot(rel)) * (sc.friction / wsum);
        let (ci, cj) = ((push - slide) * wi, (push - slide) * wj);
        xd[i] = [xi + ci, di + ci];
        xd[j] = [xj - cj, dj - cj];
    }
}
