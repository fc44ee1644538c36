//! A spring mesh: particles, springs and the kind table they share.

use glam::Vec3;

use super::self_collision::SelfCollision;
use super::springs::{potential_energy, spring_length};
use super::tether::{nearest_anchors, Tether};
use super::{
    Environment, ParticleId, Particles, PhysicsError, SpringKind, SpringKindParams, Springs,
};

/// Particles joined by springs; each spring's parameters live once per kind in `kinds`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpringMesh {
    /// The point masses.
    pub particles: Particles,
    /// The springs (index pairs, rest lengths, kinds).
    pub springs: Springs,
    /// Parameters per kind, indexed by [`SpringKind`].
    pub kinds: Vec<SpringKindParams>,
    /// Long-range attachments to pinned particles (see [`SpringMesh::tether_to_pins`]).
    pub tethers: Vec<Tether>,
    /// Particle-particle collision inside this mesh (XPBD only), e.g. a cloth folding on itself.
    pub self_collision: Option<SelfCollision>,
}

impl SpringMesh {
    /// An empty mesh.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a spring kind after validating its parameters.
    pub fn add_kind(&mut self, params: SpringKindParams) -> Result<SpringKind, PhysicsError> {
        params.validate()?;
        let id = u16::try_from(self.kinds.len()).map_err(|_| PhysicsError::TooManySpringKinds)?;
        self.kinds.push(params);
        Ok(SpringKind(id))
    }

    /// Adds a particle at rest (see [`Particles::push`]).
    pub fn add_particle(&mut self, pos: Vec3, mass: f32) -> Result<ParticleId, PhysicsError> {
        self.particles.push(pos, mass)
    }

    /// Adds a spring from A to B whose rest length is their current distance.
    pub fn add_spring(
        &mut self,
        a: ParticleId,
        b: ParticleId,
        kind: SpringKind,
    ) -> Result<(), PhysicsError> {
        let count = self.particles.len();
        let pa = *self
            .particles
            .pos
            .get(a.0 as usize)
            .ok_or(PhysicsError::ParticleOutOfRange { index: a.0, count })?;
        let pb = *self
            .particles
            .pos
            .get(b.0 as usize)
            .ok_or(PhysicsError::ParticleOutOfRange { index: b.0, count })?;
        if kind.0 as usize >= self.kinds.len() {
            return Err(PhysicsError::UnknownSpringKind {
                kind: kind.0,
                count: self.kinds.len(),
            });
        }
        let rest = spring_length(pa, pb);
        if rest <= 0.0 {
            return Err(PhysicsError::ZeroLengthSpring { a: a.0, b: b.0 });
        }
        if !rest.is_finite() {
            return Err(PhysicsError::InvalidParameter {
                name: "rest length",
                value: rest.into(),
                expected: "finite (the mesh is too large: lower its scale)",
            });
        }
        self.springs.ends.push([a.0, b.0]);
        self.springs.rest.push(rest);
        self.springs.kind.push(kind.0);
        Ok(())
    }

    /// Replaces one kind's parameters (for tuning at run time).
    pub fn set_kind(
        &mut self,
        kind: SpringKind,
        params: SpringKindParams,
    ) -> Result<(), PhysicsError> {
        params.validate()?;
        let count = self.kinds.len();
        let slot = self
            .kinds
            .get_mut(kind.0 as usize)
            .ok_or(PhysicsError::UnknownSpringKind {
                kind: kind.0,
                count,
            })?;
        *slot = params;
        Ok(())
    }

    /// Replaces the tethers: every free particle may move at most its current distance away from
    /// each of its `per_particle` nearest pinned particles (long-range attachments, Kim et al.
    /// 2012). Call it at rest, after pinning; cloth built with [`crate::physics::ClothDesc::tethers`]
    /// gets 2 per particle. Keeps a hanging cloth from stretching at any resolution.
    pub fn tether_to_pins(&mut self, per_particle: usize) {
        let p = &self.particles;
        let anchors: Vec<u32> = (0..p.len() as u32)
            .filter(|&i| p.inv_mass[i as usize] == 0.0)
            .collect();
        self.tethers.clear();
        nearest_anchors(&p.pos, &anchors, per_particle, &mut self.tethers);
    }

    /// Kinetic energy in joules.
    pub fn kinetic_energy(&self) -> f64 {
        self.particles.kinetic_energy()
    }

    /// Elastic energy of the springs in joules.
    pub fn spring_energy(&self) -> f64 {
        potential_energy(&self.springs, &self.kinds, &self.particles.pos)
    }

    /// The largest `k (w_a + w_b)` over the springs (1/s^2): XPBD at substep h holds energy under
    /// impacts while `h^2` times this stays small. Springs with a non-finite stiffness are left
    /// out (validation reports them).
    pub fn stiffest_rate(&self) -> f32 {
        let w = &self.particles.inv_mass;
        let mut rate = 0.0f32;
        for (&[a, b], &kind) in self.springs.ends.iter().zip(&self.springs.kind) {
            let k = self.kinds.get(kind as usize).map_or(0.0, |k| k.stiffness);
            let (wa, wb) = (w.get(a as usize), w.get(b as usize));
            if let (Some(wa), Some(wb)) = (wa, wb) {
                let r = k * (wa + wb);
                if r.is_finite() {
                    rate = rate.max(r);
                }
            }
        }
        rate
    }

    /// Total mechanical energy in joules: kinetic + elastic + gravitational (free particles only,
    /// height measured from the origin along `-gravity`).
    pub fn energy(&self, env: &Environment) -> f64 {
        let g = env.gravity.as_dvec3();
        let gravity: f64 = self
            .particles
            .pos
            .iter()
            .zip(&self.particles.inv_mass)
            .filter(|(_, &w)| w > 0.0)
            .map(|(p, &w)| -p.as_dvec3().dot(g) / f64::from(w))
            .sum();
        self.kinetic_energy() + self.spring_energy() + gravity
    }

    /// The largest relative stretch `|l - L0| / L0` over all springs.
    pub fn worst_stretch(&self) -> f32 {
        let pos = &self.particles.pos;
        self.springs
            .ends
            .iter()
            .zip(&self.springs.rest)
            .map(|(&[a, b], &rest)| {
                (spring_length(pos[a as usize], pos[b as usize]) - rest).abs() / rest
            })
            .fold(0.0, f32::max)
    }

    /// True when every position and velocity is finite.
    pub fn is_finite(&self) -> bool {
        self.particles.pos.iter().all(|p| p.is_finite())
            && self.particles.vel.iter().all(|v| v.is_finite())
    }

    /// Checks that every spring refers to existing particles and kinds, so the step can index freely.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        let count = self.particles.len();
        for (&[a, b], &kind) in self.springs.ends.iter().zip(&self.springs.kind) {
            for i in [a, b] {
                if i as usize >= count {
                    return Err(PhysicsError::ParticleOutOfRange { index: i, count });
                }
            }
            if kind as usize >= self.kinds.len() {
                return Err(PhysicsError::UnknownSpringKind {
                    kind,
                    count: self.kinds.len(),
                });
            }
        }
        for k in &self.kinds {
            k.validate()?;
        }
        Ok(())
    }
}
