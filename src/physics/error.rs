//! The physics layer's error type.

use std::fmt;

/// Why a triangle was rejected as degenerate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DegenerateReason {
    /// Two corners name the same (welded) vertex.
    RepeatedVertex,
    /// The three corners are distinct but collinear (or coincide), so the triangle has no area.
    ZeroArea,
}

/// Everything that can go wrong building or configuring a physics object.
///
/// Each message names the offending item (triangle, vertex or parameter) so a user can fix the input.
#[derive(Debug, Clone, PartialEq)]
pub enum PhysicsError {
    /// A numeric parameter is NaN, infinite or outside its allowed range.
    InvalidParameter {
        /// Which parameter, e.g. `"stiffness"`.
        name: &'static str,
        /// The rejected value.
        value: f64,
        /// What the value must be, e.g. `"finite and >= 0"`.
        expected: &'static str,
    },
    /// The mesh has no vertices or no triangles.
    EmptyMesh {
        /// Number of vertices given.
        vertices: usize,
        /// Number of indices given.
        indices: usize,
    },
    /// The index list cannot be split into triangles.
    IndexCountNotMultipleOf3 {
        /// The number of indices given.
        count: usize,
    },
    /// A triangle refers to a vertex that does not exist.
    IndexOutOfRange {
        /// The triangle (index / 3).
        triangle: usize,
        /// The index value found.
        index: u32,
        /// How many vertices there are.
        vertex_count: usize,
    },
    /// A vertex position is NaN or infinite.
    NonFiniteVertex {
        /// The input vertex.
        vertex: usize,
    },
    /// A triangle has no area.
    DegenerateTriangle {
        /// The triangle (index / 3).
        triangle: usize,
        /// What is wrong with it.
        reason: DegenerateReason,
    },
    /// Two triangles use the same three (welded) vertices.
    DuplicateTriangle {
        /// The earlier triangle.
        first: usize,
        /// The later triangle.
        second: usize,
    },
    /// A particle index is out of range (for example a pin or a spring end).
    ParticleOutOfRange {
        /// The index given.
        index: u32,
        /// How many particles there are.
        count: usize,
    },
    /// A spring joins a particle to itself or two particles at the same place (no direction).
    ZeroLengthSpring {
        /// First end.
        a: u32,
        /// Second end.
        b: u32,
    },
    /// A spring names a kind that was never added.
    UnknownSpringKind {
        /// The kind index given.
        kind: u16,
        /// How many kinds exist.
        count: usize,
    },
    /// A tether of [`crate::physics::SpringMesh::tethers`] is invalid.
    InvalidTether {
        /// Its index in the list.
        tether: usize,
        /// What is wrong.
        what: String,
    },
    /// The mesh's parallel arrays disagree in length (it was edited by hand).
    InconsistentMesh {
        /// Which arrays disagree.
        what: &'static str,
    },
    /// A soft body that must be closed is not: an edge has other than two triangles, or the
    /// two wind it the same way (a flipped face).
    NotClosed {
        /// The edge's ends, where the body is built.
        from: [f32; 3],
        /// See `from`.
        to: [f32; 3],
        /// Triangles on the edge.
        triangles: usize,
    },
    /// A closed soft body whose triangles all wind the wrong way round: its normals point in.
    InsideOut {
        /// The signed volume its winding gives, cubic metres (negative).
        volume: f64,
    },
    /// More spring kinds than the compact kind index can address.
    TooManySpringKinds,
    /// More particles than a `u32` index can address.
    TooManyParticles,
    /// A particle's stored state is invalid (edited by hand).
    InvalidParticle {
        /// The particle.
        particle: u32,
        /// What is wrong.
        what: &'static str,
    },
    /// An explicit integrator would apply a particle's spring damping unstably at this substep.
    UnstableDamping {
        /// The particle with the largest load of damping per mass.
        particle: u32,
        /// `h * inverse mass * sum of its springs' damping`.
        factor: f32,
        /// The integrator's name.
        integrator: &'static str,
    },
    /// A step produced a non-finite state or a runaway speed; the mesh was restored.
    Diverged {
        /// The first offending particle.
        particle: u32,
        /// Its speed in m/s (NaN when the state is not finite).
        speed: f32,
    },
    /// A cloth pin names a grid cell outside the grid.
    PinOutsideGrid {
        /// Column given.
        column: u32,
        /// Row given.
        row: u32,
        /// Columns in the grid.
        width: u32,
        /// Rows in the grid.
        height: u32,
    },
    /// The cloth grid is too small.
    ClothTooSmall {
        /// Columns requested.
        width: u32,
        /// Rows requested.
        height: u32,
    },
}

impl fmt::Display for PhysicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidParameter { name, value, expected } => {
                write!(f, "parameter `{name}` is {value}, but it must be {expected}")
            }
            Self::EmptyMesh { vertices, indices } => write!(
                f,
                "mesh is empty ({vertices} vertices, {indices} indices): a soft body needs at least one triangle"
            ),
            Self::IndexCountNotMultipleOf3 { count } => write!(
                f,
                "index count {count} is not a multiple of 3: the index list must hold whole triangles"
            ),
            Self::IndexOutOfRange { triangle, index, vertex_count } => write!(
                f,
                "triangle {triangle} uses vertex {index}, but the mesh has only {vertex_count} vertices"
            ),
            Self::NonFiniteVertex { vertex } => {
                write!(f, "vertex {vertex} has a NaN or infinite coordinate")
            }
            Self::DegenerateTriangle { triangle, reason } => match reason {
                DegenerateReason::RepeatedVertex => write!(
                    f,
                    "triangle {triangle} is degenerate: two of its corners are the same vertex after welding (if the mesh is fine, its weld_tolerance is too large for its smallest edges)"
                ),
                DegenerateReason::ZeroArea => write!(
                    f,
                    "triangle {triangle} is degenerate: its corners are collinear, so it has zero area"
                ),
            },
            Self::DuplicateTriangle { first, second } => write!(
                f,
                "triangles {first} and {second} use the same three vertices (after welding); remove one"
            ),
            Self::InvalidTether { tether, what } => write!(f, "tether #{tether}: {what}"),
            Self::ParticleOutOfRange { index, count } => {
                write!(f, "particle {index} does not exist (there are {count} particles)")
            }
            Self::ZeroLengthSpring { a, b } => write!(
                f,
                "spring between particles {a} and {b} has zero rest length; it has no direction"
            ),
            Self::UnknownSpringKind { kind, count } => {
                write!(f, "spring kind {kind} does not exist (there are {count} kinds)")
            }
            Self::NotClosed {
                from,
                to,
                triangles,
            } => {
                let p = |v: &[f32; 3]| format!("({:.4}, {:.4}, {:.4})", v[0], v[1], v[2]);
                match triangles {
                    2 => write!(
                        f,
                        "the surface has a flipped face: the two triangles on the edge from {} to {} wind it the same way (a closed mesh winds every face the same way round)",
                        p(from),
                        p(to)
                    ),
                    n => write!(
                        f,
                        "the surface is {}: the edge from {} to {} has {n} triangle{} where a closed mesh has exactly 2 (seams closer than the weld tolerance are welded first)",
                        if *n < 2 { "open" } else { "not manifold" },
                        p(from),
                        p(to),
                        if *n == 1 { "" } else { "s" }
                    ),
                }
            }
            Self::InsideOut { volume } => write!(
                f,
                "the surface is inside out: its triangles wind clockwise seen from outside (signed volume {volume:.4} m^3); flip its faces (glTF's front faces wind counter-clockwise)"
            ),
            Self::InconsistentMesh { what } => write!(
                f,
                "mesh arrays disagree in length ({what}); build meshes with SpringMesh's add_* methods"
            ),
            Self::InvalidParticle { particle, what } => {
                write!(f, "particle {particle}: {what}")
            }
            Self::UnstableDamping { particle, factor, integrator } => write!(
                f,
                "{integrator} would be unstable: particle {particle} has substep x damping / mass = {factor:.3} (at most {}); use XPBD or implicit Euler, more substeps, heavier particles or less damping",
                super::integrate::EXPLICIT_DAMPING_LIMIT
            ),
            Self::Diverged { particle, speed } => {
                if speed.is_nan() {
                    write!(f, "the step diverged: particle {particle} became NaN or infinite; the mesh was put back where it was before the step, at rest")
                } else {
                    write!(f, "the step diverged: particle {particle} reached {speed:.0} m/s; the mesh was put back where it was before the step, at rest")
                }
            }
            Self::PinOutsideGrid { column, row, width, height } => write!(
                f,
                "pinned cell (column {column}, row {row}) is outside the {width} x {height} grid (columns 0..{width}, rows 0..{height})"
            ),
            Self::TooManySpringKinds => write!(f, "too many spring kinds (at most 65536)"),
            Self::TooManyParticles => write!(f, "too many particles (at most 2^32 - 1)"),
            Self::ClothTooSmall { width, height } => write!(
                f,
                "cloth grid {width} x {height} is too small: it needs at least 2 x 2 particles"
            ),
        }
    }
}

impl std::error::Error for PhysicsError {}
