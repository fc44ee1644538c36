//! Plain data the world is built from: body and collider descriptions, materials, configuration,
//! per-step statistics and errors.

use std::fmt;

use glam::{Vec2, Vec3};

use crate::physics::quadtree::{QuadtreeDesc, QuadtreeError};
use crate::physics::{Cloth, PhysicsError, SoftBody, SpringMesh, StepConfig};

/// Surface response of a body or collider. A contact uses the larger restitution and the geometric
/// mean of the two frictions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Ratio of separating to approaching normal speed in a colliding contact, in `[0, 1]`.
    pub restitution: f32,
    /// Coulomb friction coefficient (>= 0): tangential impulse is at most this times the normal one.
    pub friction: f32,
}

impl Material {
    /// A soft, grippy default.
    pub const DEFAULT: Self = Self {
        restitution: 0.1,
        friction: 0.6,
    };

    /// Combines two materials for one contact.
    pub fn combine(self, other: Self) -> Self {
        Self {
            restitution: self.restitution.max(other.restitution),
            friction: (self.friction * other.friction).sqrt(),
        }
    }

    pub(crate) fn validate(&self) -> Result<(), WorldError> {
        if !(self.restitution >= 0.0 && self.restitution <= 1.0) {
            return Err(WorldError::invalid(
                "restitution",
                self.restitution,
                "in [0, 1]",
            ));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return Err(WorldError::invalid(
                "friction",
                self.friction,
                "finite and >= 0",
            ));
        }
        Ok(())
    }
}

impl Default for Material {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Whether a deformable body is a closed soft body or an open cloth sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DeformableKind {
    /// A closed surface with outward (counter-clockwise) triangles: it has an inside.
    Soft,
    /// An open sheet: two-sided, no inside.
    Cloth,
}

/// A soft body or cloth: a spring mesh plus the surface used for collision and drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformableDesc {
    /// Particles and springs (moved into the world).
    pub mesh: SpringMesh,
    /// Surface triangles in particle indices (counter-clockwise seen from outside for soft bodies).
    pub triangles: Vec<[u32; 3]>,
    /// Collision skin in metres (> 0): particles and triangles are padded by this.
    pub thickness: f32,
    /// Restitution and friction.
    pub material: Material,
    /// Soft body or cloth.
    pub kind: DeformableKind,
}

impl DeformableDesc {
    /// A soft body built by [`crate::physics::build_soft_body`].
    pub fn soft(body: SoftBody, thickness: f32, material: Material) -> Self {
        Self {
            mesh: body.mesh,
            triangles: body.triangles,
            thickness,
            material,
            kind: DeformableKind::Soft,
        }
    }

    /// A cloth built by [`crate::physics::build_cloth`]: two triangles per grid cell.
    pub fn cloth(cloth: Cloth, thickness: f32, material: Material) -> Self {
        let (w, h) = (cloth.width, cloth.height);
        let mut triangles = Vec::with_capacity(2 * (w as usize - 1) * (h as usize - 1));
        for j in 0..h.saturating_sub(1) {
            for i in 0..w.saturating_sub(1) {
                let p = |i: u32, j: u32| j * w + i;
                triangles.push([p(i, j), p(i, j + 1), p(i + 1, j)]);
                triangles.push([p(i + 1, j), p(i, j + 1), p(i + 1, j + 1)]);
            }
        }
        Self {
            mesh: cloth.mesh,
            triangles,
            thickness,
            material,
            kind: DeformableKind::Cloth,
        }
    }
}

/// A rigid ball (no rotation is simulated; friction only slows its sliding).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphereDesc {
    /// Centre in metres.
    pub position: Vec3,
    /// Velocity in m/s.
    pub velocity: Vec3,
    /// Radius in metres (> 0).
    pub radius: f32,
    /// Mass in kg (> 0).
    pub mass: f32,
    /// Restitution and friction.
    pub material: Material,
}

/// The player's capsule: kinematic (the game sets its motion; contacts never push it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CapsuleDesc {
    /// Centre in metres.
    pub position: Vec3,
    /// Velocity in m/s, used to move it during the step.
    pub velocity: Vec3,
    /// Half the length of its vertical core segment (>= 0).
    pub half_height: f32,
    /// Radius in metres (> 0).
    pub radius: f32,
    /// Restitution and friction.
    pub material: Material,
}

/// An infinite static plane `normal . x = offset` (solid below).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlaneDesc {
    /// Outward normal (normalised by the world).
    pub normal: Vec3,
    /// Signed distance of the plane from the origin along `normal`.
    pub offset: f32,
    /// Restitution and friction.
    pub material: Material,
}

/// A static solid sphere (a boulder, a dome).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticSphereDesc {
    /// Centre in metres.
    pub centre: Vec3,
    /// Radius in metres (> 0).
    pub radius: f32,
    /// Restitution and friction.
    pub material: Material,
}

/// Static terrain: heights on a regular x-z grid, two triangles per cell (solid below).
#[derive(Debug, Clone, PartialEq)]
pub struct HeightfieldDesc {
    /// `(x, z)` of sample `(0, 0)`.
    pub origin: Vec2,
    /// Distance between samples in metres (> 0).
    pub spacing: f32,
    /// Samples along x (>= 2).
    pub columns: u32,
    /// Samples along z (>= 2).
    pub rows: u32,
    /// Heights, row-major: sample `(i, j)` is `heights[j * columns + i]`.
    pub heights: Vec<f32>,
    /// Restitution and friction.
    pub material: Material,
}

/// A static triangle mesh (walls, ramps): counter-clockwise triangles seen from outside.
#[derive(Debug, Clone, PartialEq)]
pub struct TriMeshDesc {
    /// Vertex positions in metres.
    pub vertices: Vec<Vec3>,
    /// Triangles in vertex indices.
    pub triangles: Vec<[u32; 3]>,
    /// How far behind a face a point still counts as inside (and is pushed back out), in metres.
    /// Half the thinnest wall's thickness is right; larger lets points cross thin walls.
    pub solid_depth: f32,
    /// Restitution and friction.
    pub material: Material,
}

/// Everything the world step needs besides its bodies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorldConfig {
    /// Integrator, substeps and environment; `dt` is ignored ([`super::World::step`] takes it).
    pub step: StepConfig,
    /// Passes over the colliding contacts (stage 4).
    pub collision_iterations: u32,
    /// Passes over the resting contacts (stage 6).
    pub resting_iterations: u32,
    /// Contacts approaching slower than this (m/s) are resting: no bounce.
    pub resting_speed: f32,
    /// Extra distance at which contacts are collected, so that motion the prediction misses is
    /// still resolved (metres).
    pub contact_margin: f32,
    /// A body none of whose particles strays more than `sleep_speed * sleep_time` from where it
    /// was over `sleep_time` falls asleep (its mean speed over the window is below this, m/s,
    /// however it vibrates in place); an awake body whose mean velocity exceeds five times this wakes
    /// the sleepers it reaches.
    pub sleep_speed: f32,
    /// Seconds of calm before sleeping; `None` disables sleeping.
    pub sleep_time: Option<f32>,
    /// Bounds and depth of the broad phase's loose quadtree.
    pub quadtree: QuadtreeDesc,
    /// Most substeps a step may take with XPBD: while a stiff soft body is awake, a step uses
    /// more than `step.substeps` until its stiffest spring is within the stable ratio (see
    /// [`super::World::step`]), up to this. At or below `step.substeps` nothing is raised.
    pub max_substeps: u32,
    /// Fastest that an overlap already there when a substep starts is pushed apart, m/s (XPBD,
    /// between two moving bodies). What the substep's own motion pressed in goes back at once;
    /// an older overlap (a ball placed inside a jelly, bodies tangled in an overloaded heap)
    /// goes back at this speed, so the push cannot fling what it separates.
    /// `f32::INFINITY` pushes every overlap out at once.
    pub depenetration_speed: f32,
}

impl Default for WorldConfig {
    fn default() -> Self {
        Self {
            step: StepConfig::game_default(),
            collision_iterations: 4,
            resting_iterations: 2,
            resting_speed: 0.2,
            contact_margin: 0.01,
            sleep_speed: 0.02,
            sleep_time: Some(0.5),
            quadtree: QuadtreeDesc::default(),
            max_substeps: 32,
            depenetration_speed: 0.5,
        }
    }
}

/// What the last step did and what it skipped (for benchmarks and the debug overlay).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct StepStats {
    /// Substeps run.
    pub substeps: u32,
    /// Substeps the stiffest awake soft body wanted (see [`WorldConfig::max_substeps`]): above
    /// `substeps` when the cap held the step back, and stiff bodies may gain energy.
    pub substeps_wanted: u32,
    /// Bodies awake at the start of the step.
    pub bodies_awake: u32,
    /// Bodies asleep at the start of the step (they cost nothing).
    pub bodies_asleep: u32,
    /// Particle updates done, summed over substeps.
    pub particles_integrated: u64,
    /// Particle updates skipped because their body slept, summed over substeps.
    pub particles_skipped: u64,
    /// Body pairs whose bounding spheres overlapped, summed over substeps.
    pub broad_pairs: u64,
    /// Soft-soft pairs tested in the narrow phase, summed over substeps.
    pub soft_soft_pairs: u64,
    /// Pairs the narrow phase skipped by design (cloth against cloth), summed over substeps.
    pub pairs_skipped: u64,
    /// Particles kept as candidates of deformable pairs (searched once per pair and step).
    pub candidate_particles: u64,
    /// Most contacts any one particle had in one substep (at most one per static collider and one
    /// per other body near it).
    pub max_contacts_per_particle: u32,
    /// Contacts collected in stage 3, summed over substeps.
    pub contacts: u64,
    /// Contacts that bounced in stage 4, summed over substeps.
    pub colliding: u64,
    /// Contacts corrected as resting in stage 6, summed over substeps.
    pub resting: u64,
    /// Particles stopped where their substep's motion entered a static collider (stage 7),
    /// summed over substeps.
    pub swept: u64,
    /// Bodies woken during the step.
    pub woken: u32,
    /// Bodies put back after their step diverged.
    pub bodies_restored: u32,
    /// Soft bodies collapsed or inside out at the end of the step (below half their rest
    /// volume), awake or asleep: reset into their rest shape in the next step where that shape is
    /// clear of static geometry.
    pub bodies_collapsed: u32,
}

/// Why a world operation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum WorldError {
    /// A parameter or a spring mesh was rejected by the physics layer.
    Physics(PhysicsError),
    /// The broad phase rejected a body (usually a non-finite position).
    Quadtree(QuadtreeError),
    /// No body has this handle (it never existed or was removed).
    UnknownBody {
        /// The handle's index.
        index: u32,
    },
    /// The body exists but is not of the kind the call needs.
    WrongBodyKind {
        /// What the call expected.
        expected: &'static str,
    },
    /// One body's mesh or parameters were rejected before the step moved anything.
    Body {
        /// The body's index ([`super::BodyHandle::index`]).
        index: u32,
        /// What the physics layer found.
        error: PhysicsError,
    },
    /// A description was inconsistent (for example a triangle index out of range).
    InvalidDesc {
        /// What is wrong, in words.
        what: &'static str,
    },
}

impl WorldError {
    pub(crate) fn invalid(name: &'static str, value: f32, expected: &'static str) -> Self {
        Self::Physics(PhysicsError::InvalidParameter {
            name,
            value: value.into(),
            expected,
        })
    }
}

impl fmt::Display for WorldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Physics(e) => write!(f, "{e}"),
            Self::Quadtree(e) => write!(f, "broad phase: {e}"),
            Self::UnknownBody { index } => write!(f, "no body #{index} in this world"),
            Self::WrongBodyKind { expected } => write!(f, "the body is not {expected}"),
            Self::InvalidDesc { what } => write!(f, "invalid description: {what}"),
            Self::Body { index, error } => write!(f, "body #{index}: {error}"),
        }
    }
}

impl std::error::Error for WorldError {}

impl From<PhysicsError> for WorldError {
    fn from(e: PhysicsError) -> Self {
        Self::Physics(e)
    }
}

impl From<QuadtreeError> for WorldError {
    fn from(e: QuadtreeError) -> Self {
        Self::Quadtree(e)
    }
}
