//! Forward Euler, the seed's baseline.

use super::StepConfig;
use crate::physics::{accumulate_forces, SpringMesh};

/// `x += h v(t); v += h a(t)`: both updates use the start-of-substep state.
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
        *x += *v * h;
        if w > 0.0 {
            *v += (f * w + (g - *v * c)) * h;
        }
    }
}
