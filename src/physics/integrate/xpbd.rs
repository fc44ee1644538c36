//! XPBD with small steps (Macklin et al. 2019), solved by symmetric Gauss-Seidel.
//!
//! Why symmetric: with velocities derived from positions, a constraint error `e` evolves roughly as
//! `e' = G (2e - e_prev)` where `G` is one sweep's error propagation. A forward Gauss-Seidel sweep
//! has complex eigenvalues that the momentum term amplifies beyond 1 (a 64x64 cloth of light
//! particles or a soft body's heavily connected centre explodes); a forward sweep followed by a
//! backward one has real eigenvalues in [0, 1), so the product stays below 1 at any stiffness,
//! mass and node degree.

use glam::Vec3;

use super::{Scratch, StepConfig};
use crate::physics::SpringMesh;

/// A spring as the solver reads it, in solve order, with everything constant over a step
/// precomputed: ends, rest length, end weights, compliance, damping and the update's denominator.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Packed {
    a: u32,
    b: u32,
    rest: f32,
    wa: f32,
    wb: f32,
    alpha: f32,
    gamma: f32,
    inv_denom: f32,
}

/// Spring order for the solve: greedy colouring so that neighbouring springs in memory rarely
/// share a particle (the CPU overlaps them instead of waiting on the previous write). Springs that
/// find no colour among the first 64 keep their relative order at the end.
pub(crate) fn colour_order(mesh: &SpringMesh, order: &mut Vec<u32>) {
    let n = mesh.particles.len();
    let mut used = vec![0u64; n];
    let mut colour = vec![u8::MAX; mesh.springs.len()];
    let mut counts = [0u32; 65];
    for (i, &[a, b]) in mesh.springs.ends.iter().enumerate() {
        let (a, b) = (a as usize, b as usize);
        let free = !(used[a] | used[b]);
        let c = free.trailing_zeros();
        if c < 64 {
            used[a] |= 1 << c;
            used[b] |= 1 << c;
            colour[i] = c as u8;
            counts[c as usize] += 1;
        } else {
            counts[64] += 1;
        }
    }
    let mut start = [0u32; 65];
    let mut sum = 0;
    for (s, &c) in start.iter_mut().zip(&counts) {
        *s = sum;
        sum += c;
    }
    order.clear();
    order.resize(mesh.springs.len(), 0);
    for (i, &c) in colour.iter().enumerate() {
        let slot = &mut start[usize::from(c.min(64))];
        order[*slot as usize] = i as u32;
        *slot += 1;
    }
}

/// Copies the springs into solve order with their constants for substeps of `h` (once per step, so
/// edits between steps are honoured). Inactive springs (zero stiffness or both ends fixed) get zero
/// weights and move nothing.
pub(crate) fn pack(mesh: &SpringMesh, s: &mut Scratch, h: f32) {
    let sp = &mesh.springs;
    let w = &mesh.particles.inv_mass;
    for (p, &i) in s.packed.iter_mut().zip(&s.order) {
        let i = i as usize;
        let [a, b] = sp.ends[i];
        let kind = mesh.kinds.get(usize::from(sp.kind[i]));
        *p = Packed {
            a,
            b,
            ..Packed::default()
        };
        let Some(k) = kind.filter(|k| k.stiffness > 0.0) else {
            continue;
        };
        // alpha~ = 1 / (k h^2), gamma = alpha~ b h.
        let alpha = 1.0 / (k.stiffness * h * h);
        let gamma = alpha * (k.damping * h);
        let wa = if k.one_sided { 0.0 } else { w[a as usize] };
        let wb = w[b as usize];
        let wsum = wa + wb;
        if wsum <= 0.0 {
            continue;
        }
        *p = Packed {
            a,
            b,
            rest: sp.rest[i],
            wa,
            wb,
            alpha,
            gamma,
            inv_denom: 1.0 / ((1.0 + gamma) * wsum + alpha),
        };
    }
}

/// One substep: predict with external forces only, project every spring as a compliant distance
/// constraint (`alpha = 1/k`) in a forward and a backward sweep per iteration, then derive
/// velocities from the displacement.
///
/// Damping: each spring's dashpot `b` is XPBD constraint damping (Macklin et al. 2016, eq. 26) with
/// `gamma = alpha~ * b * h = b / (k h)`, which resists the constraint's rate of change exactly like
/// the force law's `b (v_rel . x)` term, inside the solve, so it cannot pump energy.
/// Zero-stiffness kinds are inactive. One-sided kinds move only B.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let (g, c) = (config.environment.gravity, config.environment.air_drag);
    // Predict. `disp` holds the displacement over the substep (prediction plus corrections), so the
    // new velocity is `disp / h` rather than `(x - x_prev) / h`, which would cancel
    // catastrophically in f32 far from the origin.
    for (((x, v), d), &w) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(s.sx.iter_mut())
        .zip(&p.inv_mass)
    {
        if w > 0.0 {
            // Drag implicitly, so no rate overshoots.
            *v = (*v + g * h) * (1.0 / (1.0 + c * h));
        }
        *d = *v * h;
        *x += *d;
    }
    p.force.fill(Vec3::ZERO);
    s.lambda.fill(0.0);
    let (pos, disp) = (&mut p.pos, &mut s.sx);
    for _ in 0..config.xpbd_iterations {
        for (sp, lambda) in s.packed.iter().zip(s.lambda.iter_mut()) {
            project(sp, lambda, pos, disp);
        }
        for (sp, lambda) in s.packed.iter().zip(s.lambda.iter_mut()).rev() {
            project(sp, lambda, pos, disp);
        }
    }
    let inv_h = 1.0 / h;
    for ((v, &d), &w) in p.vel.iter_mut().zip(&s.sx).zip(&p.inv_mass) {
        // Pinned particles keep their (kinematic) velocity exactly.
        if w > 0.0 {
            *v = d * inv_h;
        }
    }
}

/// Projects one spring: the XPBD update of its multiplier and both ends.
#[inline(always)]
fn project(sp: &Packed, lambda: &mut f32, pos: &mut [Vec3], disp: &mut [Vec3]) {
    let (a, b) = (sp.a as usize, sp.b as usize);
    let d = pos[b] - pos[a];
    let l2 = d.dot(d);
    if l2 <= 0.0 || sp.inv_denom == 0.0 {
        return;
    }
    let l = l2.sqrt();
    let n = d * (1.0 / l);
    let rate = n.dot(disp[b] - disp[a]);
    let dl = (sp.rest - l - sp.alpha * *lambda - sp.gamma * rate) * sp.inv_denom;
    *lambda += dl;
    let (cb, ca) = (n * (sp.wb * dl), n * (sp.wa * dl));
    pos[b] += cb;
    disp[b] += cb;
    pos[a] -= ca;
    disp[a] -= ca;
}
