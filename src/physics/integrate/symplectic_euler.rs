//! Semi-implicit (symplectic) Euler.

use super::StepConfig;
use crate::physics::{accumulate_forces, SpringMesh};

/// `v += h a(t); x += h v(t + h)`: one force evaluation, then one fused pass over the particles.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, h: f32) {
    let p = &mut mesh.particles;
    accumulate_forces(&mesh.springs, &mesh.kinds, &p.pos, &p.vel, &mut p.force);
    let (g, c) = (config.environment.gravity, config.environment.air_drag);
    for (((x, v), &f), &w) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(&p.force)
        .zip(&p.inv_mass)
    {
        if w > 0.0 {
            *v += (f * w + (g - *v * c)) * h;
        }
        *x += *v * h;
    }
}
