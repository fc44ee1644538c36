//! Velocity Verlet (kick-drift-kick).

use super::{accelerations, Scratch, StepConfig};
use crate::physics::SpringMesh;

/// Evaluates the acceleration at the start of the step; later substeps reuse the one computed at the
/// end of the previous substep, so each substep costs one force evaluation.
pub(super) fn prime(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch) {
    let p = &mut mesh.particles;
    let env = &config.environment;
    accelerations(
        &mesh.springs,
        &mesh.kinds,
        &p.inv_mass,
        env,
        &p.pos,
        &p.vel,
        &mut p.force,
        &mut s.acc,
    );
}

/// `v' = v + a h/2; x += h v'; a = a(x, v' + a h/2); v = v' + a h/2`. Velocity-dependent forces
/// (damping, drag) in the second kick are evaluated at the Euler prediction `v + a h` of the end
/// velocity, which keeps the method second order with damping at one force evaluation.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let half = h * 0.5;
    for (((x, v), vt), &a) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(s.vt.iter_mut())
        .zip(&s.acc)
    {
        *v += a * half;
        *x += *v * h;
        *vt = *v + a * half;
    }
    let env = &config.environment;
    accelerations(
        &mesh.springs,
        &mesh.kinds,
        &p.inv_mass,
        env,
        &p.pos,
        &s.vt,
        &mut p.force,
        &mut s.acc,
    );
    for (v, &a) in p.vel.iter_mut().zip(&s.acc) {
        *v += a * half;
    }
}
