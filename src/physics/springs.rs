//! Springs as index pairs with per-kind parameters: the force law and the seed's velocity clamp.

use glam::Vec3;

use super::params::{non_negative, positive};
use super::PhysicsError;

/// Typed index of a spring kind inside one mesh's kind table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct SpringKind(pub u16);

/// Parameters shared by every spring of one kind (stored once, not per spring).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringKindParams {
    /// Stiffness `k` in N/m (finite, >= 0).
    pub stiffness: f32,
    /// Damping `b` along the spring in N s/m (finite, >= 0).
    pub damping: f32,
    /// The seed's empirical clamp: when the length leaves `[(1-t) L0, (1+t) L0]`, both ends lose their
    /// velocity along the spring. `None` turns it off.
    pub tolerance: Option<f32>,
    /// One-sided springs push and pull only end B (for a camera on a spring behind the player).
    pub one_sided: bool,
}

impl SpringKindParams {
    /// A two-sided spring without clamp.
    pub const fn new(stiffness: f32, damping: f32) -> Self {
        Self {
            stiffness,
            damping,
            tolerance: None,
            one_sided: false,
        }
    }

    /// Same parameters with the seed's clamp at tolerance `t`.
    pub const fn with_tolerance(mut self, t: f32) -> Self {
        self.tolerance = Some(t);
        self
    }

    /// Same parameters, acting on end B only.
    pub const fn one_sided(mut self) -> Self {
        self.one_sided = true;
        self
    }

    /// Rejects NaN, infinite or negative values.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        non_negative("stiffness", self.stiffness)?;
        non_negative("damping", self.damping)?;
        if let Some(t) = self.tolerance {
            positive("tolerance", t)?;
        }
        Ok(())
    }
}

/// Springs as parallel arrays: end pairs, rest lengths and kind indices.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Springs {
    /// Particle indices `[a, b]`; the force law's direction is from A to B.
    pub ends: Vec<[u32; 2]>,
    /// Rest lengths `L0` in metres.
    pub rest: Vec<f32>,
    /// Index into the kind table.
    pub kind: Vec<u16>,
}

impl Springs {
    /// Number of springs.
    pub fn len(&self) -> usize {
        self.ends.len()
    }

    /// True when there are no springs.
    pub fn is_empty(&self) -> bool {
        self.ends.is_empty()
    }

    /// Number of springs of one kind.
    pub fn count_of(&self, kind: SpringKind) -> usize {
        self.kind.iter().filter(|&&k| k == kind.0).count()
    }
}

/// Distance between two points, computed the one way the step computes it, so that a spring built
/// at rest sees exactly zero extension.
#[inline]
pub fn spring_length(a: Vec3, b: Vec3) -> f32 {
    let d = b - a;
    d.dot(d).sqrt()
}

/// Zeroes `force` and adds every spring's force, evaluated from `pos` and `vel` (the state at the
/// start of the step). One evaluation per spring: B gets `-(k (l - L0) + b (v_rel . x)) x` and A the
/// opposite, unless the kind is one-sided. Springs of zero current length have no direction and are
/// skipped.
///
/// Only `+ - * / sqrt` in a fixed order, so the result is bit-identical on every IEEE platform.
pub fn accumulate_forces(
    springs: &Springs,
    kinds: &[SpringKindParams],
    pos: &[Vec3],
    vel: &[Vec3],
    force: &mut [Vec3],
) {
    force.fill(Vec3::ZERO);
    for ((&[a, b], &rest), &kind) in springs.ends.iter().zip(&springs.rest).zip(&springs.kind) {
        let Some(p) = kinds.get(kind as usize) else {
            continue;
        };
        let (a, b) = (a as usize, b as usize);
        let d = pos[b] - pos[a];
        let l2 = d.dot(d);
        if l2 <= 0.0 {
            continue;
        }
        let l = l2.sqrt();
        let x = d * (1.0 / l);
        let v_rel = vel[b] - vel[a];
        let f = x * -(p.stiffness * (l - rest) + p.damping * v_rel.dot(x));
        force[b] += f;
        if !p.one_sided {
            force[a] -= f;
        }
    }
}

/// The seed's empirical clamp: for every spring whose kind has a tolerance and whose length is out of
/// `[(1-t) L0, (1+t) L0]`, removes each free end's velocity component along the spring (only B's for a
/// one-sided kind). Springs are visited in index order, so overlapping springs resolve the same way
/// every run.
pub(crate) fn clamp_velocities(
    springs: &Springs,
    kinds: &[SpringKindParams],
    pos: &[Vec3],
    vel: &mut [Vec3],
    inv_mass: &[f32],
) {
    for ((&[a, b], &rest), &kind) in springs.ends.iter().zip(&springs.rest).zip(&springs.kind) {
        let Some(p) = kinds.get(kind as usize) else {
            continue;
        };
        let Some(t) = p.tolerance else { continue };
        let (a, b) = (a as usize, b as usize);
        let d = pos[b] - pos[a];
        let l2 = d.dot(d);
        if l2 <= 0.0 {
            continue;
        }
        let l = l2.sqrt();
        if l >= (1.0 - t) * rest && l <= (1.0 + t) * rest {
            continue;
        }
        let x = d * (1.0 / l);
        if inv_mass[b] > 0.0 {
            vel[b] -= x * vel[b].dot(x);
        }
        if !p.one_sided && inv_mass[a] > 0.0 {
            vel[a] -= x * vel[a].dot(x);
        }
    }
}

/// Elastic energy `sum k (l - L0)^2 / 2` in joules, accumulated in f64 in spring order.
pub(crate) fn potential_energy(springs: &Springs, kinds: &[SpringKindParams], pos: &[Vec3]) -> f64 {
    let mut e = 0.0f64;
    for ((&[a, b], &rest), &kind) in springs.ends.iter().zip(&springs.rest).zip(&springs.kind) {
        let k = kinds
            .get(kind as usize)
            .map_or(0.0, |p| f64::from(p.stiffness));
        let l = f64::from(spring_length(pos[a as usize], pos[b as usize]));
        let s = l - f64::from(rest);
        e += 0.5 * k * s * s;
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two(kind: SpringKindParams) -> (Springs, Vec<SpringKindParams>) {
        let s = Springs {
            ends: vec![[0, 1]],
            rest: vec![1.0],
            kind: vec![0],
        };
        (s, vec![kind])
    }

    #[test]
    fn stretched_spring_pulls_ends_together() {
        let (s, k) = two(SpringKindParams::new(10.0, 0.0));
        let pos = [Vec3::ZERO, Vec3::new(2.0, 0.0, 0.0)];
        let mut f = [Vec3::ZERO; 2];
        accumulate_forces(&s, &k, &pos, &[Vec3::ZERO; 2], &mut f);
        assert_eq!(f[1], Vec3::new(-10.0, 0.0, 0.0));
        assert_eq!(f[0], Vec3::new(10.0, 0.0, 0.0));
    }

    #[test]
    fn damping_opposes_relative_velocity() {
        let (s, k) = two(SpringKindParams::new(0.0, 2.0));
        let pos = [Vec3::ZERO, Vec3::X];
        let vel = [Vec3::ZERO, Vec3::new(3.0, 5.0, 0.0)];
        let mut f = [Vec3::ZERO; 2];
        accumulate_forces(&s, &k, &pos, &vel, &mut f);
        // Only the component along the spring (x) is damped.
        assert_eq!(f[1], Vec3::new(-6.0, 0.0, 0.0));
    }

    #[test]
    fn one_sided_spring_leaves_a_alone() {
        let (s, k) = two(SpringKindParams::new(10.0, 1.0).one_sided());
        let pos = [Vec3::ZERO, Vec3::new(0.0, 3.0, 0.0)];
        let mut f = [Vec3::ZERO; 2];
        accumulate_forces(&s, &k, &pos, &[Vec3::ZERO; 2], &mut f);
        assert_eq!(f[0], Vec3::ZERO);
        assert_eq!(f[1], Vec3::new(0.0, -20.0, 0.0));
    }

    #[test]
    fn clamp_removes_velocity_along_spring_only_out_of_tolerance() {
        let (s, k) = two(SpringKindParams::new(1.0, 0.0).with_tolerance(0.1));
        let w = [1.0, 1.0];
        let mut vel = [Vec3::new(1.0, 1.0, 0.0), Vec3::new(-2.0, 4.0, 0.0)];
        // Within tolerance: untouched.
        clamp_velocities(
            &s,
            &k,
            &[Vec3::ZERO, Vec3::new(1.05, 0.0, 0.0)],
            &mut vel,
            &w,
        );
        assert_eq!(vel[0], Vec3::new(1.0, 1.0, 0.0));
        // Stretched 20 %: x components go.
        clamp_velocities(
            &s,
            &k,
            &[Vec3::ZERO, Vec3::new(1.2, 0.0, 0.0)],
            &mut vel,
            &w,
        );
        assert_eq!(vel[0], Vec3::new(0.0, 1.0, 0.0));
        assert_eq!(vel[1], Vec3::new(0.0, 4.0, 0.0));
    }

    #[test]
    fn invalid_kind_params_are_errors() {
        assert!(SpringKindParams::new(f32::NAN, 0.0).validate().is_err());
        assert!(SpringKindParams::new(1.0, -1.0).validate().is_err());
        assert!(SpringKindParams::new(f32::INFINITY, 0.0)
            .validate()
            .is_err());
        assert!(SpringKindParams::new(1.0, 0.0)
            .with_tolerance(0.0)
            .validate()
            .is_err());
        assert!(SpringKindParams::new(1.0, 0.5).validate().is_ok());
    }
}
