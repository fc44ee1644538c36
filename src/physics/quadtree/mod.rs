//! Broad phase on the ground plane: a loose quadtree, a uniform grid and a brute-force baseline.
//!
//! All three index bounding spheres by their projection on the ground plane (x, z): a sphere
//! becomes a circle there and y is ignored. A [`Vec2`] argument is always `(x, z)`.
//!
//! - [`Quadtree`]: the loose quadtree from the seed write-up (looseness 2). An object's depth
//!   comes from its radius and its cell from its centre, both in O(1), so insert, move and
//!   remove are O(1); queries visit at each depth only the cells whose loose bounds can overlap.
//! - [`UniformGrid`]: one level of the same cells, for comparison.
//! - [`BruteForce`]: every object against every other; the oracle for tests and benchmarks.
//!
//! They share the [`BroadPhase`] trait. Results are exact: candidates are filtered with the
//! shape tests in this module ([`circles_overlap`], [`circle_overlaps_box`],
//! [`circle_overlaps_segment`]) before they are reported, so no false positives reach the caller.
//! Queries append user ids to a caller-owned `Vec` (the caller clears it) and allocate nothing
//! themselves once that `Vec` has grown to the size it needs.
//!
//! Precision does not depend on where the world sits. The shape tests widen their `f32` inputs
//! to `f64` and work on differences of them (centre minus centre, centre minus ray origin), so
//! they give the exact answer for the given `f32` numbers except within about 1e-15 of the sizes
//! involved from a knife edge (the radii; for a ray, also its origin's distance to the centre).
//! Cells and query ranges are computed in `f64` from offsets to the grid's corner, with slack for
//! rounding, so the quadtree and the grid report exactly what the shape tests accept even when
//! their cells are smaller than the `f32` spacing of the coordinates (5 cm cells 1e6 m out). The
//! property tests check all three against an f64 reference for worlds centred up to 1e6 m away,
//! at depth 12, with objects up to 1e8 m across, accepting either answer only within 1e-12 of
//! those sizes from a knife edge.
//!
//! Everything is deterministic: the order of reported ids and pairs depends only on the sequence
//! of inserts, moves and removes (no hashing, no pointers, plain IEEE `f32` and `f64` arithmetic),
//! so native and wasm32 runs agree.

mod brute;
mod cells;
mod error;
mod grid;
mod shapes;
mod tree;

pub use brute::BruteForce;
pub use error::QuadtreeError;
pub use grid::{UniformGrid, UniformGridDesc};
pub use shapes::{circle_overlaps_box, circle_overlaps_segment, circles_overlap};
pub use tree::{Quadtree, QuadtreeDesc, MAX_DEPTH_LIMIT};

use glam::{Vec2, Vec3};

/// A handle to one object in a broad phase (a [`Quadtree`], [`UniformGrid`] or [`BruteForce`]).
///
/// Handles are slot indices: after [`BroadPhase::remove`] the slot may be reused by a later
/// insert, so drop a handle when you remove its object.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ObjectId(u32);

impl ObjectId {
    /// The slot index behind the handle (dense, starting at 0).
    pub fn index(self) -> u32 {
        self.0
    }
}

impl std::fmt::Display for ObjectId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "object #{}", self.0)
    }
}

/// The ground-plane projection `(x, z)` of a point.
pub fn xz(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.z)
}

/// What every broad phase in this module offers: O(1)-ish bookkeeping, exact queries and pairs.
///
/// Objects are bounding spheres (centre, radius) carrying a `u32` chosen by the caller (the
/// "user id", e.g. a body index); queries and pairs report user ids.
pub trait BroadPhase {
    /// Adds a sphere. Fails on a non-finite centre, or a radius that is NaN, infinite or negative.
    fn insert(&mut self, centre: Vec3, radius: f32, user: u32) -> Result<ObjectId, QuadtreeError>;

    /// Moves and/or resizes an object. On error the object is left where it was.
    fn move_object(&mut self, id: ObjectId, centre: Vec3, radius: f32)
        -> Result<(), QuadtreeError>;

    /// Removes an object and returns its user id.
    fn remove(&mut self, id: ObjectId) -> Result<u32, QuadtreeError>;

    /// How many objects are stored.
    fn len(&self) -> usize;

    /// Whether no object is stored.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Calls `f(a, b)` once for every pair of objects whose circles overlap (touching counts),
    /// with `a <= b` (user ids). The order is deterministic.
    fn for_each_pair<F: FnMut(u32, u32)>(&self, f: F);

    /// Appends every overlapping pair to `out` (see [`BroadPhase::for_each_pair`]); does not
    /// clear it first.
    fn pairs_into(&self, out: &mut Vec<(u32, u32)>) {
        self.for_each_pair(|a, b| out.push((a, b)));
    }

    /// Appends the user id of every object whose circle overlaps the circle `(centre, radius)`.
    fn query_circle(&self, centre: Vec2, radius: f32, out: &mut Vec<u32>);

    /// Appends every object overlapping the box `min..=max` (ground-plane x, z).
    fn query_box(&self, min: Vec2, max: Vec2, out: &mut Vec<u32>);

    /// Appends every object touched by the segment `origin + t * dir`, `0 <= t <= max_t`.
    /// `dir` need not be normalised and `max_t` may be infinite.
    fn query_ray(&self, origin: Vec2, dir: Vec2, max_t: f32, out: &mut Vec<u32>);

    /// [`BroadPhase::query_circle`] for a sphere: its centre's y is ignored.
    fn query_sphere(&self, centre: Vec3, radius: f32, out: &mut Vec<u32>) {
        self.query_circle(xz(centre), radius, out);
    }

    /// [`BroadPhase::query_ray`] for a 3D ray: the segment's ground-plane shadow is tested, so
    /// an object is reported when the ray passes above or below it.
    fn query_ray_3d(&self, origin: Vec3, dir: Vec3, max_t: f32, out: &mut Vec<u32>) {
        self.query_ray(xz(origin), xz(dir), max_t, out);
    }
}

/// Rejects what would poison the index: a NaN/infinite centre, a NaN/infinite/negative radius.
fn check_sphere(centre: Vec3, radius: f32) -> Result<Vec2, QuadtreeError> {
    if !centre.is_finite() {
        return Err(QuadtreeError::NonFiniteCentre { centre });
    }
    if !radius.is_finite() || radius < 0.0 {
        return Err(QuadtreeError::InvalidRadius { radius });
    }
    Ok(xz(centre))
}

/// Orders a reported pair so that equal sets of pairs compare equal.
fn ordered(a: u32, b: u32) -> (u32, u32) {
    if a <= b {
        (a, b)
    } else {
        (b, a)
    }
}
