//! The lab's test problems (each with a known answer) and the integrator variants it compares.

use glam::{DVec3, Vec3};

use crate::physics::{
    build_cloth, build_soft_body, Cloth, ClothDesc, Environment, Integrator, PhysicsError,
    SoftBody, SoftBodyDesc, SpringKindParams, SpringMesh, StepConfig,
};

/// The game's frame: every run steps in frames of 1/60 s split into substeps.
pub(crate) const FRAME: f32 = 1.0 / 60.0;

/// One curve of the comparison: an integrator plus the solver knobs it has.
#[derive(Debug, Clone)]
pub(crate) struct Variant {
    pub label: &'static str,
    pub integrator: Integrator,
    pub cg_iterations: u32,
    /// The seed's clamp at 10 % on every spring kind (cloth work-precision only).
    pub clamp: bool,
}

/// Every integrator; implicit Euler twice (a cheap and a converged CG).
pub(crate) fn variants() -> Vec<Variant> {
    let v = |label, integrator, cg_iterations| Variant {
        label,
        integrator,
        cg_iterations,
        clamp: false,
    };
    vec![
        v("explicit_euler", Integrator::ExplicitEuler, 0),
        v("symplectic_euler", Integrator::SymplecticEuler, 0),
        v("velocity_verlet", Integrator::VelocityVerlet, 0),
        v("rk4", Integrator::Rk4, 0),
        v("implicit_euler_cg5", Integrator::ImplicitEuler, 5),
        v("implicit_euler_cg25", Integrator::ImplicitEuler, 25),
        v("xpbd", Integrator::Xpbd, 0),
    ]
}

/// Variants with the seed's clamp, to measure what it does to accuracy.
pub(crate) fn clamp_variants() -> Vec<Variant> {
    let v = |label, integrator| Variant {
        label,
        integrator,
        cg_iterations: 0,
        clamp: true,
    };
    vec![
        v("explicit_euler+clamp", Integrator::ExplicitEuler),
        v("symplectic_euler+clamp", Integrator::SymplecticEuler),
        v("xpbd+clamp", Integrator::Xpbd),
    ]
}

/// The step configuration of a variant at `substeps` per frame.
pub(crate) fn config(v: &Variant, substeps: u32, environment: Environment) -> StepConfig {
    let mut c = StepConfig {
        substeps,
        environment,
        ..StepConfig::new(v.integrator, FRAME)
    };
    if v.cg_iterations > 0 {
        c.cg_iterations = v.cg_iterations;
        c.cg_tolerance = 1e-6;
    }
    c
}

/// Problem 1: one damped spring, mass 1 kg on a pinned anchor, k = 100 N/m, b = 0.5 N s/m
/// (damping ratio 0.025), released 0.1 m stretched, no gravity.
pub(crate) struct DampedSpring {
    pub k: f64,
    pub b: f64,
    pub m: f64,
    pub x0: f64,
}

pub(crate) const SPRING: DampedSpring = DampedSpring {
    k: 100.0,
    b: 0.5,
    m: 1.0,
    x0: 0.1,
};

impl DampedSpring {
    pub(crate) fn mesh(&self) -> Result<SpringMesh, PhysicsError> {
        self.mesh_with(SpringKindParams::new(self.k as f32, self.b as f32))
    }

    pub(crate) fn mesh_with(&self, kind: SpringKindParams) -> Result<SpringMesh, PhysicsError> {
        let mut mesh = SpringMesh::new();
        let kind = mesh.add_kind(kind)?;
        let a = mesh.add_particle(Vec3::ZERO, 1.0)?;
        let p = mesh.add_particle(Vec3::X, self.m as f32)?;
        mesh.add_spring(a, p, kind)?;
        mesh.particles.pin(a)?;
        mesh.particles.pos[1].x += self.x0 as f32;
        Ok(mesh)
    }

    /// Underdamped closed form: displacement and velocity at time `t`.
    pub(crate) fn exact(&self, t: f64) -> (f64, f64) {
        let w0 = (self.k / self.m).sqrt();
        let zeta = self.b / (2.0 * (self.k * self.m).sqrt());
        let wd = w0 * (1.0 - zeta * zeta).sqrt();
        let s = zeta * w0;
        let e = (-s * t).exp();
        let (c, sn) = ((wd * t).cos(), (wd * t).sin());
        let x = self.x0 * e * (c + s / wd * sn);
        let v = -self.x0 * e * (w0 * w0 / wd) * sn;
        (x, v)
    }

    pub(crate) fn energy(&self, x: f64, v: f64) -> f64 {
        0.5 * self.k * x * x + 0.5 * self.m * v * v
    }
}

/// Problem 2: a 12 x 12 cloth (1.1 m square, 10 g per particle), horizontal at the start, pinned at
/// the two corners of one edge, falling and swinging under gravity with light air drag.
pub(crate) fn hanging_cloth(clamp: bool) -> Result<Cloth, PhysicsError> {
    let kind = |k: f32, b: f32| {
        let p = SpringKindParams::new(k, b);
        if clamp {
            p.with_tolerance(0.1)
        } else {
            p
        }
    };
    build_cloth(&ClothDesc {
        width: 12,
        height: 12,
        spacing: 0.1,
        particle_mass: 0.01,
        stretch: kind(1000.0, 0.1),
        shear: kind(200.0, 0.05),
        bend: kind(20.0, 0.01),
        pinned: vec![(0, 0), (11, 0)],
        ..ClothDesc::default()
    })
}

/// Environment of problems 2 and 3 (cloth uses drag 0.2/s, the soft body 2/s to settle).
pub(crate) fn env(drag: f32) -> Environment {
    Environment {
        air_drag: drag,
        ..Environment::default()
    }
}

/// A cube of side `size` with `n x n` quads per face, exported the way modelling packages do:
/// each face has its own (n+1)^2 vertices, so edges and corners are split and must be welded.
pub(crate) fn subdivided_cube(n: u32, size: f32) -> (Vec<Vec3>, Vec<u32>) {
    let mut pos = Vec::new();
    let mut idx = Vec::new();
    // (normal axis, sign): u, v chosen so that u x v points outwards.
    let faces = [
        (Vec3::X, Vec3::Y, Vec3::Z),
        (-Vec3::X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::Z, Vec3::X),
        (-Vec3::Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (-Vec3::Z, Vec3::Y, Vec3::X),
    ];
    for (normal, u, v) in faces {
        let base = pos.len() as u32;
        for j in 0..=n {
            for i in 0..=n {
                let (a, b) = (i as f32 / n as f32 - 0.5, j as f32 / n as f32 - 0.5);
                pos.push((normal * 0.5 + u * a + v * b) * size);
            }
        }
        for j in 0..n {
            for i in 0..n {
                let c = base + j * (n + 1) + i;
                let (c1, c2, c3) = (c + 1, c + n + 2, c + n + 1);
                idx.extend_from_slice(&[c, c1, c2, c, c2, c3]);
            }
        }
    }
    (pos, idx)
}

/// Problem 3: a 0.5 m soft cube (3 x 3 quads per face) hanging from the four corners of its top face.
pub(crate) fn soft_cube() -> Result<SoftBody, PhysicsError> {
    let (p, idx) = subdivided_cube(3, 0.5);
    let mut body = build_soft_body(
        &p,
        &idx,
        &SoftBodyDesc {
            particle_mass: 0.02,
            centre_mass: 0.05,
            surface: SpringKindParams::new(300.0, 0.2),
            diagonal: SpringKindParams::new(300.0, 0.2),
            volume: SpringKindParams::new(150.0, 0.2),
            ..SoftBodyDesc::default()
        },
    )?;
    let top = body
        .mesh
        .particles
        .pos
        .iter()
        .map(|p| p.y)
        .fold(f32::MIN, f32::max);
    let corners: Vec<u32> = (0..body.mesh.particles.len() as u32)
        .filter(|&i| {
            let p = body.mesh.particles.pos[i as usize];
            p.y == top && p.x.abs() == 0.25 && p.z.abs() == 0.25
        })
        .collect();
    for i in corners {
        body.mesh.particles.pin(crate::physics::ParticleId(i))?;
    }
    Ok(body)
}

/// Static equilibrium of a mesh under gravity: minimises the spring + gravity energy over the free
/// particles in f64 by Newton's method (Hessian with the compressed-spring transverse term clamped
/// to keep it positive definite, solved by CG, with a backtracking line search). Returns positions
/// and the final gradient norm.
pub(crate) fn static_equilibrium(mesh: &SpringMesh, gravity: Vec3) -> (Vec<DVec3>, f64) {
    let n = mesh.particles.len();
    let w = &mesh.particles.inv_mass;
    let free: Vec<bool> = w.iter().map(|&w| w > 0.0).collect();
    let mass: Vec<f64> = w
        .iter()
        .map(|&w| if w > 0.0 { 1.0 / f64::from(w) } else { 0.0 })
        .collect();
    let g = gravity.as_dvec3();
    let springs = &mesh.springs;
    let k_of = |s: usize| f64::from(mesh.kinds[springs.kind[s] as usize].stiffness);
    let mut x: Vec<DVec3> = mesh.particles.pos.iter().map(|p| p.as_dvec3()).collect();
    let energy = |x: &[DVec3]| {
        let mut e = 0.0;
        for (s, &[a, b]) in springs.ends.iter().enumerate() {
            let l = (x[b as usize] - x[a as usize]).length();
            let d = l - f64::from(springs.rest[s]);
            e += 0.5 * k_of(s) * d * d;
        }
        e - (0..n).map(|i| mass[i] * x[i].dot(g)).sum::<f64>()
    };
    let mut grad = vec![DVec3::ZERO; n];
    let mut gnorm = f64::MAX;
    for _ in 0..100 {
        // Gradient of the energy (= minus the net force).
        for i in 0..n {
            grad[i] = if free[i] { -g * mass[i] } else { DVec3::ZERO };
        }
        let mut dirs = Vec::with_capacity(springs.len());
        for (s, &[a, b]) in springs.ends.iter().enumerate() {
            let d = x[b as usize] - x[a as usize];
            let l = d.length();
            let u = d / l;
            let f = u * (k_of(s) * (l - f64::from(springs.rest[s])));
            if free[b as usize] {
                grad[b as usize] += f;
            }
            if free[a as usize] {
                grad[a as usize] -= f;
            }
            dirs.push((
                u,
                k_of(s),
                k_of(s) * (1.0 - f64::from(springs.rest[s]) / l).max(0.0),
            ));
        }
        gnorm = grad.iter().map(|v| v.length_squared()).sum::<f64>().sqrt();
        if gnorm < 1e-11 {
            break;
        }
        let apply = |y: &[DVec3], out: &mut [DVec3]| {
            out.fill(DVec3::ZERO);
            for (s, &[a, b]) in springs.ends.iter().enumerate() {
                let (u, ka, kt) = dirs[s];
                let d = y[b as usize] - y[a as usize];
                let t = u * (ka * u.dot(d)) + (d - u * u.dot(d)) * kt;
                out[b as usize] += t;
                out[a as usize] -= t;
            }
            for i in 0..n {
                if !free[i] {
                    out[i] = DVec3::ZERO;
                }
            }
        };
        // CG on H dx = -grad.
        let mut dx = vec![DVec3::ZERO; n];
        let mut r: Vec<DVec3> = grad.iter().map(|g| -*g).collect();
        let mut p = r.clone();
        let mut q = vec![DVec3::ZERO; n];
        let mut rr: f64 = r.iter().map(|v| v.length_squared()).sum();
        for _ in 0..2000 {
            apply(&p, &mut q);
            let pq: f64 = p.iter().zip(&q).map(|(a, b)| a.dot(*b)).sum();
            if pq <= 0.0 {
                break;
            }
            let alpha = rr / pq;
            for i in 0..n {
                dx[i] += p[i] * alpha;
                r[i] -= q[i] * alpha;
            }
            let rr_new: f64 = r.iter().map(|v| v.length_squared()).sum();
            if rr_new < 1e-28 * (1.0 + gnorm * gnorm) {
                break;
            }
            for i in 0..n {
                p[i] = r[i] + p[i] * (rr_new / rr);
            }
            rr = rr_new;
        }
        let e0 = energy(&x);
        let mut step = 1.0;
        loop {
            let trial: Vec<DVec3> = x.iter().zip(&dx).map(|(a, d)| *a + *d * step).collect();
            if energy(&trial) <= e0 || step < 1e-6 {
                x = trial;
                break;
            }
            step *= 0.5;
        }
    }
    (x, gnorm)
}

/// Root-mean-square distance between two position sets.
pub(crate) fn rms(a: &[Vec3], b: &[DVec3]) -> f64 {
    let s: f64 = a
        .iter()
        .zip(b)
        .map(|(a, b)| (a.as_dvec3() - *b).length_squared())
        .sum();
    (s / a.len().max(1) as f64).sqrt()
}

/// Classical RK4 in f64 (same force law, gravity and drag as the engine), used as the converged
/// reference for the cloth so the reference is not limited by f32 rounding. Returns final positions.
pub(crate) fn reference_rk4_f64(
    mesh: &SpringMesh,
    env: Environment,
    dt: f64,
    steps: u64,
) -> Vec<DVec3> {
    let n = mesh.particles.len();
    let w: Vec<f64> = mesh
        .particles
        .inv_mass
        .iter()
        .map(|&w| f64::from(w))
        .collect();
    let (g, c) = (env.gravity.as_dvec3(), f64::from(env.air_drag));
    let springs = &mesh.springs;
    let kinds: Vec<(f64, f64)> = mesh
        .kinds
        .iter()
        .map(|k| (f64::from(k.stiffness), f64::from(k.damping)))
        .collect();
    let acc = |x: &[DVec3], v: &[DVec3], out: &mut Vec<DVec3>| {
        out.clear();
        out.resize(n, DVec3::ZERO);
        for (s, &[a, b]) in springs.ends.iter().enumerate() {
            let (a, b) = (a as usize, b as usize);
            let (k, damp) = kinds[springs.kind[s] as usize];
            let d = x[b] - x[a];
            let l = d.length();
            if l <= 0.0 {
                continue;
            }
            let u = d / l;
            let f = u * -(k * (l - f64::from(springs.rest[s])) + damp * (v[b] - v[a]).dot(u));
            out[b] += f;
            out[a] -= f;
        }
        for i in 0..n {
            out[i] = if w[i] > 0.0 {
                out[i] * w[i] + g - v[i] * c
            } else {
                DVec3::ZERO
            };
        }
    };
    let mut x: Vec<DVec3> = mesh.particles.pos.iter().map(|p| p.as_dvec3()).collect();
    let mut v: Vec<DVec3> = mesh.particles.vel.iter().map(|p| p.as_dvec3()).collect();
    let (mut a1, mut a2, mut a3, mut a4) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut xt = vec![DVec3::ZERO; n];
    let mut v2 = vec![DVec3::ZERO; n];
    let mut v3 = vec![DVec3::ZERO; n];
    let mut v4 = vec![DVec3::ZERO; n];
    for _ in 0..steps {
        acc(&x, &v, &mut a1);
        for i in 0..n {
            xt[i] = x[i] + v[i] * (dt / 2.0);
            v2[i] = v[i] + a1[i] * (dt / 2.0);
        }
        acc(&xt, &v2, &mut a2);
        for i in 0..n {
            xt[i] = x[i] + v2[i] * (dt / 2.0);
            v3[i] = v[i] + a2[i] * (dt / 2.0);
        }
        acc(&xt, &v3, &mut a3);
        for i in 0..n {
            xt[i] = x[i] + v3[i] * dt;
            v4[i] = v[i] + a3[i] * dt;
        }
        acc(&xt, &v4, &mut a4);
        for i in 0..n {
            x[i] += (v[i] + (v2[i] + v3[i]) * 2.0 + v4[i]) * (dt / 6.0);
            v[i] += (a1[i] + (a2[i] + a3[i]) * 2.0 + a4[i]) * (dt / 6.0);
        }
    }
    x
}
