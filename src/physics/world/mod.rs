//! The world step: dynamic bodies (soft bodies, cloth, balls, the player's capsule), static
//! colliders (planes, heightfield terrain, triangle meshes), contacts with restitution and Coulomb
//! friction, resting contact, and sleeping.
//!
//! Bodies are created from plain-data `*Desc`s and named by [`BodyHandle`]s; static colliders by
//! [`ColliderHandle`]s. [`World::step`] follows the loop the seed write-up proposes (see there).

mod ball;
mod body;
mod contact;
mod debug;
mod desc;
mod geometry;
mod narrow;
#[cfg(test)]
mod narrow_check;
mod shape_guard;
mod statics;
mod sweep;
mod tri_tree;

pub use desc::{
    CapsuleDesc, DeformableDesc, DeformableKind, HeightfieldDesc, Material, PlaneDesc, SphereDesc,
    StaticSphereDesc, StepStats, TriMeshDesc, WorldConfig, WorldError,
};
pub use geometry::{closest_on_segment, closest_on_triangle};
pub use statics::{Heightfield, SurfaceHit};

use glam::Vec3;

use body::{Ball, Body, Capsule, Deformable, Shape};
use contact::Contact;
use statics::{Static, StaticCollider, TriMesh};

use crate::physics::quadtree::Quadtree;
use crate::physics::{PhysicsError, SpringMesh, StepConfig, Stepper};

/// Typed handle of a dynamic body in one [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct BodyHandle(u32);

impl BodyHandle {
    /// The body's dense index (creation order).
    pub fn index(self) -> u32 {
        self.0
    }
}

/// Typed handle of a static collider in one [`World`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ColliderHandle(u32);

/// Dynamic bodies, static colliders, the broad phase and every scratch buffer the step reuses.
///
/// ```
/// use glam::Vec3;
/// use wobble::physics::world::{Material, PlaneDesc, SphereDesc, World, WorldConfig};
/// use wobble::scene::{JellyDesc, JellyShape, NormalMode};
/// let mut world = World::new(WorldConfig::default())?;
/// world.add_plane(&PlaneDesc { normal: Vec3::Y, offset: 0.0, material: Material::DEFAULT })?;
/// let ball = world.add_sphere(&SphereDesc {
///     position: Vec3::new(0.0, 1.0, 0.0),
///     velocity: Vec3::ZERO,
///     radius: 0.1,
///     mass: 0.5,
///     material: Material::DEFAULT,
/// })?;
/// // The game's jelly cube, 0.5 m, dropped from a little above the ground.
/// let jelly = wobble::game::add_jelly(&mut world, &JellyDesc {
///     shape: Some(JellyShape::Cube),
///     mesh: None,
///     node: None,
///     open: false,
///     centre: [1.0, 0.4, 0.0],
///     size: 0.5,
///     color: [0.9, 0.3, 0.4],
///     normals: NormalMode::Face,
///     crease_degrees: 60.0,
///     stiffness: 1500.0,
///     velocity: [0.0; 3],
/// })?;
/// for _ in 0..120 {
///     world.step(1.0 / 60.0)?;
/// }
/// let (centre, _) = world.position_velocity(ball)?;
/// assert!((centre.y - 0.1).abs() < 1e-3);
/// assert!(world.is_asleep(ball)?);
/// // Its particles rest on their 2 cm skin, none below the ground.
/// let lowest = world.mesh(jelly.handle)?.particles.pos.iter().map(|p| p.y).fold(f32::MAX, f32::min);
/// assert!((0.0..0.03).contains(&lowest), "lowest particle at {lowest}");
/// // No stiff body wanted more substeps than the cap allowed.
/// assert!(world.stats().substeps_wanted <= world.stats().substeps);
/// # Ok::<(), wobble::physics::world::WorldError>(())
/// ```
#[derive(Debug, Clone)]
pub struct World {
    config: WorldConfig,
    bodies: Vec<Body>,
    statics: Vec<StaticCollider>,
    tree: Quadtree,
    contacts: Vec<Contact>,
    pairs: Vec<(u32, u32)>,
    /// Deformable pairs met in this step, sorted, with their candidate particles' ranges in
    /// `candidate_particles` (`i`'s in `start..split`, `j`'s in `split..end`).
    candidates: Vec<step::PairCandidates>,
    candidate_particles: Vec<narrow::Candidate>,
    /// The last step's, which carry over (see `World::carry_over`).
    last_candidates: Vec<step::PairCandidates>,
    last_candidate_particles: Vec<narrow::Candidate>,
    found: Vec<u32>,
    awake: Vec<u32>,
    stats: StepStats,
    divergences: u64,
    last_divergence: Option<Divergence>,
    /// `World::step` calls so far.
    steps: u64,
}

/// A body whose step diverged (non-finite state or runaway speed) and was put back.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// The body.
    pub body: BodyHandle,
    /// What the physics layer found (names the particle).
    pub error: crate::physics::PhysicsError,
}

impl World {
    /// An empty world.
    pub fn new(config: WorldConfig) -> Result<Self, WorldError> {
        validate(&config)?;
        Ok(Self {
            config,
            bodies: Vec::new(),
            statics: Vec::new(),
            tree: Quadtree::new(&config.quadtree)?,
            contacts: Vec::new(),
            pairs: Vec::new(),
            candidates: Vec::new(),
            candidate_particles: Vec::new(),
            last_candidates: Vec::new(),
            last_candidate_particles: Vec::new(),
            found: Vec::new(),
            awake: Vec::new(),
            stats: StepStats::default(),
            divergences: 0,
            last_divergence: None,
            steps: 0,
        })
    }

    /// Bodies restored after a diverged step since the world was made, and the latest one.
    pub fn divergences(&self) -> (u64, Option<&Divergence>) {
        (self.divergences, self.last_divergence.as_ref())
    }

    /// The configuration in use.
    pub fn config(&self) -> &WorldConfig {
        &self.config
    }

    /// Replaces the configuration (a parameter change wakes every body). The quadtree keeps the
    /// bounds it was built with.
    pub fn set_config(&mut self, config: WorldConfig) -> Result<(), WorldError> {
        validate(&config)?;
        self.config = WorldConfig {
            quadtree: self.config.quadtree,
            ..config
        };
        for b in &mut self.bodies {
            b.asleep = false;
            b.calm = 0.0;
        }
        Ok(())
    }

    fn stepper_config(&self, h: f32) -> StepConfig {
        StepConfig {
            dt: h,
            substeps: 1,
            ..self.config.step
        }
    }

    fn insert(&mut self, shape: Shape, material: Material) -> Result<BodyHandle, WorldError> {
        material.validate()?;
        let index = u32::try_from(self.bodies.len()).map_err(|_| WorldError::InvalidDesc {
            what: "too many bodies",
        })?;
        let mut body = Body {
            shape,
            material,
            proxy: self.tree.insert(Vec3::ZERO, 0.0, index)?,
            centre: Vec3::ZERO,
            radius: 0.0,
            asleep: false,
            calm: 0.0,
            anchor: Vec::new(),
            restless: false,
            held: false,
            since_woken: f32::INFINITY,
            last_centroid: Vec3::ZERO,
            centroid_velocity: Vec3::ZERO,
            anchor_centroid: Vec3::ZERO,
        };
        body.predict(Vec3::ZERO, 0.0, self.config.contact_margin);
        body.last_centroid = body.centroid();
        self.tree
            .move_object(body.proxy, body.centre, body.radius)?;
        // Room for every particle as a candidate against one neighbour, for a contact per
        // particle and for a few pairs, so the step's buffers do not grow (and a page's wasm
        // memory with them) the first time bodies meet, seconds into play.
        grow_by(&mut self.candidate_particles, body.particle_count());
        grow_by(&mut self.last_candidate_particles, body.particle_count());
        grow_by(&mut self.last_candidates, 4);
        grow_by(&mut self.contacts, body.particle_count());
        grow_by(&mut self.candidates, 4);
        grow_by(&mut self.pairs, 4);
        grow_by(&mut self.found, 1);
        self.bodies.push(body);
        Ok(BodyHandle(index))
    }

    /// Adds a soft body or cloth.
    pub fn add_deformable(&mut self, desc: DeformableDesc) -> Result<BodyHandle, WorldError> {
        desc.mesh.validate()?;
        // Checked here, or the broad phase reports a non-finite centre and blames the position.
        if let Some(i) = desc.mesh.particles.first_non_finite() {
            return Err(PhysicsError::InvalidParticle {
                particle: i as u32,
                what: "position or velocity is NaN or infinite",
            }
            .into());
        }
        let n = desc.mesh.particles.len();
        if n == 0 || desc.triangles.iter().flatten().any(|&i| i as usize >= n) {
            return Err(WorldError::InvalidDesc {
                what: "deformable needs particles and in-range triangle indices",
            });
        }
        if !(desc.thickness.is_finite() && desc.thickness > 0.0) {
            return Err(WorldError::invalid("thickness", desc.thickness, "> 0"));
        }
        let stepper = Stepper::new(self.stepper_config(self.config.step.substep_dt()))?;
        let x = &desc.mesh.particles.pos;
        let shortest = desc
            .triangles
            .iter()
            .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
            .map(|(a, b)| (x[a as usize] - x[b as usize]).length())
            .fold(f32::MAX, f32::min);
        let feature_spacing = (0.5 * shortest).max(desc.thickness);
        let shape = Shape::Deformable(Box::new(Deformable {
            tree: tri_tree::TriTree::new(x, &desc.triangles),
            tree_stale: false,
            stiffest_rate: None,
            speed: 0.0,
            moved: 0.0,
            contact_count: vec![0; n],
            guard: shape_guard::ShapeGuard::new(
                desc.kind,
                x,
                &desc.mesh.particles.inv_mass,
                &desc.triangles,
            ),
            pred: desc.mesh.particles.pos.clone(),
            start: desc.mesh.particles.pos.clone(),
            good: desc.mesh.particles.pos.clone(),
            prepared_in: u64::MAX,
            feature_spacing,
            mesh: desc.mesh,
            triangles: desc.triangles,
            thickness: desc.thickness,
            kind: desc.kind,
            stepper,
        }));
        self.insert(shape, desc.material)
    }

    /// Adds a ball.
    pub fn add_sphere(&mut self, d: &SphereDesc) -> Result<BodyHandle, WorldError> {
        if !(d.radius.is_finite() && d.radius > 0.0 && d.mass.is_finite() && d.mass > 0.0) {
            return Err(WorldError::InvalidDesc {
                what: "sphere radius and mass must be finite and > 0",
            });
        }
        if !(d.position.is_finite() && d.velocity.is_finite()) {
            return Err(WorldError::InvalidDesc {
                what: "sphere position and velocity must be finite",
            });
        }
        let ball = Ball {
            pos: d.position,
            vel: d.velocity,
            pred: d.position,
            start: d.position,
            radius: d.radius,
            inv_mass: 1.0 / d.mass,
        };
        self.insert(Shape::Ball(ball), d.material)
    }

    /// Adds the player's kinematic capsule.
    pub fn add_capsule(&mut self, d: &CapsuleDesc) -> Result<BodyHandle, WorldError> {
        if !(d.radius.is_finite() && d.radius > 0.0 && d.half_height >= 0.0) {
            return Err(WorldError::InvalidDesc {
                what: "capsule radius must be > 0 and half height >= 0",
            });
        }
        let cap = Capsule {
            pos: d.position,
            vel: d.velocity,
            pred: d.position,
            start: d.position,
            half_height: d.half_height,
            radius: d.radius,
            received: Vec3::ZERO,
        };
        self.insert(Shape::Capsule(cap), d.material)
    }

    fn add_static(&mut self, s: StaticCollider) -> ColliderHandle {
        self.statics.push(s);
        ColliderHandle(self.statics.len() as u32 - 1)
    }

    /// Adds an infinite static plane.
    pub fn add_plane(&mut self, d: &PlaneDesc) -> Result<ColliderHandle, WorldError> {
        Ok(self.add_static(StaticCollider::plane(d)?))
    }

    /// Adds a static solid sphere.
    pub fn add_static_sphere(
        &mut self,
        d: &StaticSphereDesc,
    ) -> Result<ColliderHandle, WorldError> {
        Ok(self.add_static(StaticCollider::sphere(d)?))
    }

    /// Adds heightfield terrain.
    pub fn add_heightfield(&mut self, d: &HeightfieldDesc) -> Result<ColliderHandle, WorldError> {
        let shape = Static::Heightfield(Heightfield::new(d)?);
        Ok(self.add_static(StaticCollider {
            shape,
            material: d.material,
        }))
    }

    /// Adds a static triangle mesh.
    pub fn add_trimesh(&mut self, d: &TriMeshDesc) -> Result<ColliderHandle, WorldError> {
        let shape = Static::Mesh(TriMesh::new(d)?);
        Ok(self.add_static(StaticCollider {
            shape,
            material: d.material,
        }))
    }

    /// The heightfield behind a collider handle, for height and normal queries.
    pub fn heightfield(&self, h: ColliderHandle) -> Option<&Heightfield> {
        match &self.statics.get(h.0 as usize)?.shape {
            Static::Heightfield(t) => Some(t),
            _ => None,
        }
    }

    fn body(&self, h: BodyHandle) -> Result<&Body, WorldError> {
        self.bodies
            .get(h.0 as usize)
            .ok_or(WorldError::UnknownBody { index: h.0 })
    }

    fn body_mut(&mut self, h: BodyHandle) -> Result<&mut Body, WorldError> {
        self.bodies
            .get_mut(h.0 as usize)
            .ok_or(WorldError::UnknownBody { index: h.0 })
    }

    /// Number of dynamic bodies.
    pub fn body_count(&self) -> usize {
        self.bodies.len()
    }

    /// Handles of every body, in creation order.
    pub fn bodies(&self) -> impl Iterator<Item = BodyHandle> + '_ {
        (0..self.bodies.len() as u32).map(BodyHandle)
    }

    /// The spring mesh of a soft body or cloth (for drawing and measuring).
    pub fn mesh(&self, h: BodyHandle) -> Result<&SpringMesh, WorldError> {
        match &self.body(h)?.shape {
            Shape::Deformable(d) => Ok(&d.mesh),
            _ => Err(WorldError::WrongBodyKind {
                expected: "a soft body or cloth",
            }),
        }
    }

    /// The spring mesh of a soft body or cloth, for changing it (tuning spring kinds, dragging
    /// particles); the body is woken, since a parameter change may set it moving.
    pub fn mesh_mut(&mut self, h: BodyHandle) -> Result<&mut SpringMesh, WorldError> {
        let b = self.body_mut(h)?;
        (b.asleep, b.calm) = (false, 0.0);
        match &mut b.shape {
            Shape::Deformable(d) => {
                // Springs or masses may change.
                d.stiffest_rate = None;
                Ok(&mut d.mesh)
            }
            _ => Err(WorldError::WrongBodyKind {
                expected: "a soft body or cloth",
            }),
        }
    }

    /// The surface triangles of a soft body or cloth.
    pub fn triangles(&self, h: BodyHandle) -> Result<&[[u32; 3]], WorldError> {
        match &self.body(h)?.shape {
            Shape::Deformable(d) => Ok(&d.triangles),
            _ => Err(WorldError::WrongBodyKind {
                expected: "a soft body or cloth",
            }),
        }
    }

    /// Centre and velocity of a ball or capsule.
    pub fn position_velocity(&self, h: BodyHandle) -> Result<(Vec3, Vec3), WorldError> {
        match &self.body(h)?.shape {
            Shape::Ball(b) => Ok((b.pos, b.vel)),
            Shape::Capsule(c) => Ok((c.pos, c.vel)),
            Shape::Deformable(_) => Err(WorldError::WrongBodyKind {
                expected: "a ball or capsule",
            }),
        }
    }

    /// Moves the player's capsule; it sweeps along `velocity` during the next step.
    pub fn set_capsule(
        &mut self,
        h: BodyHandle,
        position: Vec3,
        velocity: Vec3,
    ) -> Result<(), WorldError> {
        match &mut self.body_mut(h)?.shape {
            Shape::Capsule(c) => {
                (c.pos, c.vel) = (position, velocity);
                Ok(())
            }
            _ => Err(WorldError::WrongBodyKind {
                expected: "the capsule",
            }),
        }
    }

    /// The impulse (N s) the bodies the capsule pushed gave it back during the last step: the
    /// capsule is kinematic, so the game applies this to its player to feel their weight.
    pub fn capsule_impulse(&self, h: BodyHandle) -> Result<Vec3, WorldError> {
        match &self.body(h)?.shape {
            Shape::Capsule(c) => Ok(c.received),
            _ => Err(WorldError::WrongBodyKind {
                expected: "the capsule",
            }),
        }
    }

    /// Calls `f` with the nearest surface point of every static collider that `p` is within
    /// `reach` of (or inside): a character or camera pushes itself out of all of them.
    pub fn static_hits(&self, p: Vec3, reach: f32, mut f: impl FnMut(SurfaceHit)) {
        for s in self.statics.iter().filter(|s| s.may_touch(p, reach)) {
            if let Some(hit) = s.nearest(p, reach) {
                f(hit);
            }
        }
    }

    /// Where the segment `from..to` first enters a static collider through its surface: the
    /// fraction along the segment and the outward normal there (planes included).
    pub fn cast_statics(&self, from: Vec3, to: Vec3) -> Option<(f32, Vec3)> {
        cast(&self.statics, from, to)
    }

    /// Puts a ball somewhere else with a new velocity (wakes it).
    pub fn set_ball(
        &mut self,
        h: BodyHandle,
        position: Vec3,
        velocity: Vec3,
    ) -> Result<(), WorldError> {
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(WorldError::InvalidDesc {
                what: "ball position and velocity must be finite",
            });
        }
        let b = self.body_mut(h)?;
        match &mut b.shape {
            Shape::Ball(s) => {
                (s.pos, s.vel) = (position, velocity);
                (b.asleep, b.calm) = (false, 0.0);
                Ok(())
            }
            _ => Err(WorldError::WrongBodyKind { expected: "a ball" }),
        }
    }

    /// Changes a body's material (wakes it).
    pub fn set_material(&mut self, h: BodyHandle, material: Material) -> Result<(), WorldError> {
        material.validate()?;
        let b = self.body_mut(h)?;
        b.material = material;
        (b.asleep, b.calm) = (false, 0.0);
        Ok(())
    }

    /// Wakes a body.
    pub fn wake(&mut self, h: BodyHandle) -> Result<(), WorldError> {
        let b = self.body_mut(h)?;
        (b.asleep, b.calm) = (false, 0.0);
        Ok(())
    }

    /// Puts a body to sleep now (a level can start at rest); it stops until woken.
    pub fn put_to_sleep(&mut self, h: BodyHandle) -> Result<(), WorldError> {
        let b = self.body_mut(h)?;
        if !matches!(b.shape, Shape::Capsule(_)) {
            b.asleep = true;
            b.freeze();
        }
        Ok(())
    }

    /// Whether a body sleeps.
    pub fn is_asleep(&self, h: BodyHandle) -> Result<bool, WorldError> {
        Ok(self.body(h)?.asleep)
    }

    /// What the last step did.
    pub fn stats(&self) -> &StepStats {
        &self.stats
    }
}

/// [`World::cast_statics`] over `statics`.
fn cast(statics: &[StaticCollider], from: Vec3, to: Vec3) -> Option<(f32, Vec3)> {
    let mut best: Option<(f32, Vec3)> = None;
    for s in statics {
        let hit = match &s.shape {
            Static::Plane { normal, offset } => {
                let (d0, d1) = (normal.dot(from) - offset, normal.dot(to) - offset);
                (d0 >= 0.0 && d1 < 0.0).then(|| (d0 / (d0 - d1), *normal))
            }
            _ => s.entry(from, to).map(|e| (e.t, e.normal)),
        };
        if let Some(h) = hit.filter(|h| best.is_none_or(|b| h.0 < b.0)) {
            best = Some(h);
        }
    }
    best
}

/// Rejects configurations the step cannot run with.
fn validate(config: &WorldConfig) -> Result<(), WorldError> {
    config.step.validate()?;
    if !(1..=crate::physics::integrate::MAX_SUBSTEPS).contains(&config.max_substeps) {
        return Err(WorldError::invalid(
            "max_substeps",
            config.max_substeps as f32,
            "between 1 and 1000",
        ));
    }
    let depenetration = config.depenetration_speed;
    if depenetration.is_nan() || depenetration <= 0.0 {
        return Err(WorldError::invalid(
            "depenetration_speed",
            depenetration,
            "> 0 m/s (infinity for no limit)",
        ));
    }
    if config.collision_iterations == 0 || config.resting_iterations == 0 {
        return Err(WorldError::InvalidDesc {
            what: "collision and resting iterations must be >= 1",
        });
    }
    // Zero would mean "never calm": a sleep that silently never happens. None says it plainly.
    if let Some(t) = config.sleep_time {
        for (name, v) in [("sleep_time", t), ("sleep_speed", config.sleep_speed)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(WorldError::invalid(
                    name,
                    v,
                    "finite and > 0 while sleeping is on (sleep_time None turns it off)",
                ));
            }
        }
    }
    for (name, v) in [
        ("resting_speed", config.resting_speed),
        ("contact_margin", config.contact_margin),
        ("sleep_speed", config.sleep_speed),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(WorldError::invalid(name, v, "finite and >= 0"));
        }
    }
    Ok(())
}

mod step;

/// Raises a buffer's capacity by `more` over what it already has (`reserve` counts from its
/// length, which the step clears, and may double: once per body added, that is exponential).
fn grow_by<T>(v: &mut Vec<T>, more: usize) {
    let want = v.capacity() + more;
    v.reserve_exact(want.saturating_sub(v.len()));
}
