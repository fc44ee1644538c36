//! Point masses stored as structure-of-arrays.

use glam::Vec3;

use super::params::positive;
use super::PhysicsError;

/// Lightest particle accepted, in kg (the solvers are tested from 1e-5 kg).
pub const MIN_MASS: f32 = 1e-6;
/// Heaviest particle accepted, in kg.
pub const MAX_MASS: f32 = 1e6;

/// Typed index of a particle inside one [`Particles`] set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParticleId(pub u32);

/// Point masses as parallel arrays (index `i` of every array is particle `i`).
///
/// An inverse mass of 0 pins a particle: forces never move it, but it still follows its own velocity,
/// so a game can drive it kinematically.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Positions in metres.
    pub pos: Vec<Vec3>,
    /// Velocities in m/s.
    pub vel: Vec<Vec3>,
    /// Force accumulator in newtons (spring forces of the last evaluation).
    pub force: Vec<Vec3>,
    /// Inverse masses in 1/kg; 0 = pinned.
    pub inv_mass: Vec<f32>,
}

impl Particles {
    /// The first particle whose position or velocity is NaN or infinite.
    pub fn first_non_finite(&self) -> Option<usize> {
        self.pos
            .iter()
            .zip(&self.vel)
            .position(|(x, v)| !(x.is_finite() && v.is_finite()))
    }

    /// An empty set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.pos.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Adds a particle at rest with the given mass (kg, between [`MIN_MASS`] and [`MAX_MASS`]).
    pub fn push(&mut self, pos: Vec3, mass: f32) -> Result<ParticleId, PhysicsError> {
        positive("mass", mass)?;
        if !(MIN_MASS..=MAX_MASS).contains(&mass) {
            return Err(PhysicsError::InvalidParameter {
                name: "mass",
                value: mass.into(),
                expected: "between 1e-6 and 1e6 kg",
            });
        }
        for c in pos.to_array() {
            super::params::finite("position", c)?;
        }
        let id = u32::try_from(self.pos.len()).map_err(|_| PhysicsError::TooManyParticles)?;
        self.pos.push(pos);
        self.vel.push(Vec3::ZERO);
        self.force.push(Vec3::ZERO);
        self.inv_mass.push(1.0 / mass);
        Ok(ParticleId(id))
    }

    /// Pins a particle (inverse mass 0) and stops it.
    pub fn pin(&mut self, id: ParticleId) -> Result<(), PhysicsError> {
        let count = self.len();
        let i = id.0 as usize;
        match (self.inv_mass.get_mut(i), self.vel.get_mut(i)) {
            (Some(w), Some(v)) => {
                *w = 0.0;
                *v = Vec3::ZERO;
                Ok(())
            }
            _ => Err(PhysicsError::ParticleOutOfRange { index: id.0, count }),
        }
    }

    /// Total kinetic energy in joules (pinned particles carry none), accumulated in f64.
    pub fn kinetic_energy(&self) -> f64 {
        self.vel
            .iter()
            .zip(&self.inv_mass)
            .filter(|(_, &w)| w > 0.0)
            .map(|(v, &w)| 0.5 * f64::from(v.length_squared()) / f64::from(w))
            .sum()
    }
}
