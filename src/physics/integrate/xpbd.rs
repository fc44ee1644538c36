//! XPBD with small steps (Macklin et al. 2019).

use glam::Vec3;

use super::{Scratch, StepConfig};
use crate::physics::SpringMesh;

/// One substep: predict with external forces only, project every spring as a compliant distance
/// constraint (`alpha = 1/k`), then derive velocities from the displacement.
///
/// Damping: each spring's dashpot `b` is XPBD constraint damping (Macklin et al. 2016, eq. 26) with
/// `gamma = alpha~ * b * h = b / (k h)`, which resists the constraint's rate of change exactly like
/// the force law's `b (v_rel . x)` term. Zero-stiffness kinds are inactive. One-sided kinds move only B.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let (g, c) = (config.environment.gravity, config.environment.air_drag);
    // Predict. The constraint corrections are accumulated separately in `sx`, so the new velocity is
    // `v + corrections / h` rather than `(x - x_prev) / h`, which would cancel catastrophically in f32
    // at small substeps.
    for ((((x, v), corr), &w), f) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(s.sx.iter_mut())
        .zip(&p.inv_mass)
        .zip(p.force.iter_mut())
    {
        if w > 0.0 {
            *v += (g - *v * c) * h;
        }
        *x += *v * h;
        *corr = Vec3::ZERO;
        *f = Vec3::ZERO;
    }
    // Per kind: alpha~ = 1 / (k h^2) and gamma = alpha~ b h; k = 0 marks the kind inactive.
    for (kc, k) in s.kind_coef.iter_mut().zip(&mesh.kinds) {
        *kc = if k.stiffness > 0.0 {
            let alpha = 1.0 / (k.stiffness * h * h);
            [alpha, alpha * (k.damping * h)]
        } else {
            [-1.0, 0.0]
        };
    }
    s.lambda.fill(0.0);
    let springs = &mesh.springs;
    for _ in 0..config.xpbd_iterations {
        for (((&[a, b], &rest), &kind), lambda) in springs
            .ends
            .iter()
            .zip(&springs.rest)
            .zip(&springs.kind)
            .zip(s.lambda.iter_mut())
        {
            let kind = kind as usize;
            let [alpha, gamma] = s.kind_coef[kind];
            if alpha < 0.0 {
                continue;
            }
            let (a, b) = (a as usize, b as usize);
            let wa = if mesh.kinds[kind].one_sided {
                0.0
            } else {
                p.inv_mass[a]
            };
            let wb = p.inv_mass[b];
            let wsum = wa + wb;
            if wsum <= 0.0 {
                continue;
            }
            let d = p.pos[b] - p.pos[a];
            let l2 = d.dot(d);
            if l2 <= 0.0 {
                continue;
            }
            let l = l2.sqrt();
            let n = d * (1.0 / l);
            let constraint = l - rest;
            // Displacement over the substep = h v (prediction) + corrections so far.
            let moved_b = p.vel[b] * h + s.sx[b];
            let moved_a = p.vel[a] * h + s.sx[a];
            let rate = n.dot(moved_b - moved_a);
            let dl =
                (-constraint - alpha * *lambda - gamma * rate) / ((1.0 + gamma) * wsum + alpha);
            *lambda += dl;
            let (cb, ca) = (n * (wb * dl), n * (wa * dl));
            p.pos[b] += cb;
            s.sx[b] += cb;
            p.pos[a] -= ca;
            s.sx[a] -= ca;
        }
    }
    let inv_h = 1.0 / h;
    for ((v, &corr), &w) in p.vel.iter_mut().zip(&s.sx).zip(&p.inv_mass) {
        // Pinned particles keep their (kinematic) velocity exactly.
        if w > 0.0 {
            *v += corr * inv_h;
        }
    }
}
