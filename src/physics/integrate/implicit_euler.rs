//! Backward Euler, linearised (Baraff and Witkin 1998), solved matrix-free by conjugate gradient.

use glam::Vec3;

use super::{Scratch, StepConfig};
use crate::physics::{accumulate_forces, SpringMesh};

/// Solves `(M (1 + h c) - h D - h^2 K) dv = h (f0 + M (g - c v0)) + h^2 K v0` for the velocity change,
/// then `v += dv; x += h v`.
///
/// `K` and `D` are the springs' position and velocity Jacobians, applied spring by spring without
/// assembling a matrix. Per spring with direction `x` and length `l`, `K` acts on a relative
/// displacement `d` as `k (x.d) x + k max(0, 1 - L0/l) (d - (x.d) x)`: the transverse term is clamped
/// at 0 for compressed springs so the system stays symmetric positive definite, and `D` is `b x x^T`.
/// One-sided springs contribute only B's diagonal block (the coupling to A stays explicit) to keep
/// the matrix symmetric. Pinned particles are filtered: their rows and unknowns are zero, so they
/// keep their velocity. Returns the CG iterations used.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) -> u32 {
    let p = &mut mesh.particles;
    let springs = &mesh.springs;
    let kinds = &mesh.kinds;
    let (g, c) = (config.environment.gravity, config.environment.air_drag);
    accumulate_forces(springs, kinds, &p.pos, &p.vel, &mut p.force);

    // Masses (filtered particles get 0) and the diagonal of M (1 + h c).
    let h2 = h * h;
    for ((((m, dg), rhs), &w), (&f, &v)) in s
        .mass
        .iter_mut()
        .zip(s.diag.iter_mut())
        .zip(s.rhs.iter_mut())
        .zip(&p.inv_mass)
        .zip(p.force.iter().zip(&p.vel))
    {
        if w > 0.0 {
            *m = 1.0 / w;
            *dg = *m * (1.0 + h * c);
            *rhs = (f + (g - v * c) * *m) * h;
        } else {
            *m = 0.0;
            *dg = 1.0;
            *rhs = Vec3::ZERO;
        }
    }

    // Per-spring Jacobian data: direction, h^2 k (along), h b (along, damping), h^2 k (1 - L0/l)+ (across).
    for ((((dir, coef), &[a, b]), &rest), &kind) in s
        .dir
        .iter_mut()
        .zip(s.coef.iter_mut())
        .zip(&springs.ends)
        .zip(&springs.rest)
        .zip(&springs.kind)
    {
        let (a, b) = (a as usize, b as usize);
        let k = kinds[kind as usize];
        let d = p.pos[b] - p.pos[a];
        let l2 = d.dot(d);
        if l2 <= 0.0 {
            *dir = Vec3::ZERO;
            *coef = [0.0; 3];
            continue;
        }
        let l = l2.sqrt();
        let x = d * (1.0 / l);
        let across = (1.0 - rest / l).max(0.0);
        *dir = x;
        *coef = [h2 * k.stiffness, h * k.damping, h2 * k.stiffness * across];
        // Right-hand side: + h^2 K v0, row B exactly (and row A for two-sided springs).
        let dv = p.vel[b] - p.vel[a];
        let along = x.dot(dv);
        let kv = x * (coef[0] * along) + (dv - x * along) * coef[2];
        if p.inv_mass[b] > 0.0 {
            s.rhs[b] -= kv;
        }
        if !k.one_sided && p.inv_mass[a] > 0.0 {
            s.rhs[a] += kv;
        }
        // Jacobi preconditioner: a third of each spring block's trace.
        let t = (coef[0] + coef[1] + 2.0 * coef[2]) * (1.0 / 3.0);
        if p.inv_mass[b] > 0.0 {
            s.diag[b] += t;
        }
        if !k.one_sided && p.inv_mass[a] > 0.0 {
            s.diag[a] += t;
        }
    }

    let iterations = conjugate_gradient(mesh, config, s, h);
    let p = &mut mesh.particles;
    for (((x, v), &dv), &w) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(&s.dv)
        .zip(&p.inv_mass)
    {
        if w > 0.0 {
            *v += dv;
        }
        *x += *v * h;
    }
    iterations
}

/// `q = A y` for the system matrix, spring by spring; pinned rows are zeroed.
fn apply(
    mesh: &SpringMesh,
    s_dir: &[Vec3],
    s_coef: &[[f32; 3]],
    mass_diag: &[f32],
    y: &[Vec3],
    q: &mut [Vec3],
    c_h: f32,
) {
    let w = &mesh.particles.inv_mass;
    for ((q, &y), (&m, &wi)) in q.iter_mut().zip(y).zip(mass_diag.iter().zip(w)) {
        *q = if wi > 0.0 {
            y * (m * (1.0 + c_h))
        } else {
            Vec3::ZERO
        };
    }
    for (((&[a, b], &kind), &x), coef) in mesh
        .springs
        .ends
        .iter()
        .zip(&mesh.springs.kind)
        .zip(s_dir)
        .zip(s_coef)
    {
        let (a, b) = (a as usize, b as usize);
        let one_sided = mesh.kinds[kind as usize].one_sided;
        // One-sided springs only see B's own motion.
        let d = if one_sided { y[b] } else { y[b] - y[a] };
        let along = x.dot(d);
        let t = x * ((coef[0] + coef[1]) * along) + (d - x * along) * coef[2];
        if w[b] > 0.0 {
            q[b] += t;
        }
        if !one_sided && w[a] > 0.0 {
            q[a] -= t;
        }
    }
}

/// f64 dot product over all particles in index order (fixed order keeps it deterministic).
fn dot(a: &[Vec3], b: &[Vec3]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |s, (x, y)| s + f64::from(x.dot(*y)))
}

/// Jacobi-preconditioned CG from `dv = 0`; stops at `cg_tolerance` relative residual or after
/// `cg_iterations`. Returns the iterations used.
fn conjugate_gradient(mesh: &SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) -> u32 {
    let c_h = h * config.environment.air_drag;
    s.dv.fill(Vec3::ZERO);
    s.r.copy_from_slice(&s.rhs);
    let rhs2 = dot(&s.rhs, &s.rhs);
    if rhs2 == 0.0 {
        return 0;
    }
    let tol2 = f64::from(config.cg_tolerance) * f64::from(config.cg_tolerance) * rhs2;
    for ((z, &r), &d) in s.z.iter_mut().zip(&s.r).zip(&s.diag) {
        *z = r * (1.0 / d);
    }
    s.p.copy_from_slice(&s.z);
    let mut rz = dot(&s.r, &s.z);
    let mut it = 0;
    while it < config.cg_iterations {
        it += 1;
        apply(mesh, &s.dir, &s.coef, &s.mass, &s.p, &mut s.q, c_h);
        let pq = dot(&s.p, &s.q);
        if pq <= 0.0 {
            break;
        }
        let alpha = (rz / pq) as f32;
        for (((dv, r), &p), &q) in s.dv.iter_mut().zip(s.r.iter_mut()).zip(&s.p).zip(&s.q) {
            *dv += p * alpha;
            *r -= q * alpha;
        }
        if dot(&s.r, &s.r) <= tol2 {
            break;
        }
        for ((z, &r), &d) in s.z.iter_mut().zip(&s.r).zip(&s.diag) {
            *z = r * (1.0 / d);
        }
        let rz_new = dot(&s.r, &s.z);
        let beta = (rz_new / rz) as f32;
        rz = rz_new;
        for (p, &z) in s.p.iter_mut().zip(&s.z) {
            *p = z + *p * beta;
        }
    }
    it
}
