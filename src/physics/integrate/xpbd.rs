//! XPBD with small steps (Macklin et al. 2019), solved by symmetric Gauss-Seidel.
//!
//! Why symmetric: with velocities derived from positions, a constraint error `e` evolves roughly as
//! `e' = G (2e - e_prev)` where `G` is one sweep's error propagation. A forward Gauss-Seidel sweep
//! has complex eigenvalues that the momentum term amplifies beyond 1 (a 64x64 cloth of light
//! particles or a soft body's heavily connected centre explodes); a forward sweep followed by a
//! backward one has real eigenvalues in [0, 1), so the product stays below 1 at any stiffness,
//! mass and node degree.
//!
//! Speed: springs are packed in batches of four that share no particle and solved a batch at a
//! time in SIMD lanes (`wide::f32x4`: SSE2 natively, simd128 in the browser, plain arrays
//! elsewhere, the same IEEE operations everywhere, so every build takes the same path bit for
//! bit).

use glam::{Vec3, Vec3A};
use wide::f32x4;

use super::{Scratch, StepConfig};
use crate::physics::SpringMesh;
use crate::physics::{self_collision, tether};

/// Passes over the touching pairs per substep.
const SELF_COLLISION_PASSES: usize = 2;

/// Springs per SIMD batch.
const LANES: usize = 4;
/// Lane marker for padding (its spring index).
const PAD: u32 = u32::MAX;

/// Which spring each lane of each batch solves (`PAD` for padding), in solve order; built when
/// the mesh's shape changes.
#[derive(Debug, Clone, Default)]
pub(crate) struct Layout {
    batches: Vec<[u32; LANES]>,
}

/// Four springs that share no particle as the solver reads them, everything constant over a step
/// precomputed: ends, rest length, end weights, compliance, damping and the update's denominator.
/// Padding and inactive springs have zero weights and denominator.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Batch {
    a: [u32; LANES],
    b: [u32; LANES],
    rest: f32x4,
    wa: f32x4,
    wb: f32x4,
    alpha: f32x4,
    gamma: f32x4,
    inv_denom: f32x4,
}

/// One spring in the same terms, before it is put in its lane.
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

/// Springs packed together: a block this size touches a few hundred particles, which stay in
/// the L1 cache while its batches are solved one after another.
const BLOCK: usize = 1024;

/// Packs each block of consecutive springs (the builders emit springs near each other in memory,
/// so a block is a patch of the mesh) into batches of four that share no particle, and sizes the
/// step's buffers to match.
///
/// First fit in order of falling end degree: the springs of the busiest particle (a soft body's
/// centre, tied to every surface particle) each open a batch, and the rest fill the lanes left.
/// A plain colouring would give every centre spring a colour of its own and leave its batches
/// three-quarters padding: a 57-particle jelly cube solved at a third of the lane rate.
pub(crate) fn layout(mesh: &SpringMesh, s: &mut Scratch) {
    let n = mesh.particles.len();
    let ends = &mesh.springs.ends;
    let mut degree = vec![0u32; n];
    let mut order: Vec<u32> = Vec::with_capacity(BLOCK);
    // Open batches of the block: lanes filled and the particles they touch.
    let mut open: Vec<(usize, [u32; 2 * LANES])> = Vec::new();
    let l = &mut s.layout;
    l.batches.clear();
    for start in (0..ends.len()).step_by(BLOCK) {
        let block = start..(start + BLOCK).min(ends.len());
        for i in block.clone() {
            for e in ends[i] {
                degree[e as usize] += 1;
            }
        }
        let busiest = |i: u32| {
            ends[i as usize]
                .map(|e| degree[e as usize])
                .into_iter()
                .max()
        };
        order.clear();
        order.extend(block.clone().map(|i| i as u32));
        order.sort_by_key(|&i| (std::cmp::Reverse(busiest(i)), i));
        let first = l.batches.len();
        open.clear();
        for &i in &order {
            let [a, b] = ends[i as usize];
            let free = |(filled, touched): &(usize, [u32; 2 * LANES])| {
                *filled < LANES && !touched[..2 * filled].iter().any(|&t| t == a || t == b)
            };
            let k = match open.iter().position(free) {
                Some(k) => k,
                None => {
                    open.push((0, [PAD; 2 * LANES]));
                    l.batches.push([PAD; LANES]);
                    open.len() - 1
                }
            };
            let (filled, touched) = &mut open[k];
            l.batches[first + k][*filled] = i;
            touched[2 * *filled] = a;
            touched[2 * *filled + 1] = b;
            *filled += 1;
        }
        for i in block {
            for e in ends[i] {
                degree[e as usize] = 0;
            }
        }
    }
    s.batches.resize(l.batches.len(), Batch::default());
    s.lambda4.resize(l.batches.len(), f32x4::ZERO);
    // One spare entry: padding lanes point at it.
    s.xd.resize(n + 1, [Vec3A::ZERO; 2]);
}

/// Fills the batches with the springs' constants for substeps of `h` (once per step,
/// so edits between steps are honoured). Inactive springs (zero stiffness or both ends fixed) get
/// zero weights and move nothing.
pub(crate) fn pack(mesh: &SpringMesh, s: &mut Scratch, h: f32) {
    // Per kind: alpha~ = 1 / (k h^2) and gamma = alpha~ b h (None when inactive).
    s.kind_consts.clear();
    s.kind_consts.extend(mesh.kinds.iter().map(|k| {
        let alpha = 1.0 / (k.stiffness * h * h);
        (k.stiffness > 0.0).then_some((alpha, alpha * (k.damping * h), k.one_sided))
    }));
    let consts = &s.kind_consts;
    let pad = mesh.particles.len() as u32;
    for (batch, lanes) in s.batches.iter_mut().zip(&s.layout.batches) {
        let p = lanes.map(|i| match i {
            PAD => Packed {
                a: pad,
                b: pad,
                ..Packed::default()
            },
            i => packed(mesh, consts, i as usize),
        });
        *batch = Batch {
            a: p.map(|p| p.a),
            b: p.map(|p| p.b),
            rest: f32x4::from_array(p.map(|p| p.rest)),
            wa: f32x4::from_array(p.map(|p| p.wa)),
            wb: f32x4::from_array(p.map(|p| p.wb)),
            alpha: f32x4::from_array(p.map(|p| p.alpha)),
            gamma: f32x4::from_array(p.map(|p| p.gamma)),
            inv_denom: f32x4::from_array(p.map(|p| p.inv_denom)),
        };
    }
}

#[inline]
fn packed(mesh: &SpringMesh, consts: &[Option<(f32, f32, bool)>], i: usize) -> Packed {
    let sp = &mesh.springs;
    let w = &mesh.particles.inv_mass;
    let [a, b] = sp.ends[i];
    let idle = Packed {
        a,
        b,
        ..Packed::default()
    };
    let Some(&Some((alpha, gamma, one_sided))) = consts.get(usize::from(sp.kind[i])) else {
        return idle;
    };
    let wa = if one_sided { 0.0 } else { w[a as usize] };
    let wb = w[b as usize];
    let wsum = wa + wb;
    if wsum <= 0.0 {
        return idle;
    }
    Packed {
        a,
        b,
        rest: sp.rest[i],
        wa,
        wb,
        alpha,
        gamma,
        inv_denom: 1.0 / ((1.0 + gamma) * wsum + alpha),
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
    begin(mesh, config, s, h);
    for _ in 0..config.xpbd_iterations {
        sweep(s, true);
        sweep(s, false);
    }
    finish(mesh, s, h);
}

/// The substep's prediction into `xd` (and the self-collision pairs it will touch); the
/// multipliers start from zero.
pub(super) fn begin(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let (g, c) = (config.environment.gravity, config.environment.air_drag);
    // Predict into `xd`: per particle its position and its displacement over the substep
    // (prediction plus corrections), side by side as 16-byte vectors so that a spring's end is one
    // 32-byte read and each vector one SIMD register. The new velocity is `disp / h` rather than
    // `(x - x_prev) / h`, which would cancel catastrophically in f32 far from the origin.
    let xd = &mut s.xd;
    for (((xd, x), v), &w) in xd
        .iter_mut()
        .zip(&p.pos)
        .zip(p.vel.iter_mut())
        .zip(&p.inv_mass)
    {
        if w > 0.0 {
            // Drag implicitly, so no rate overshoots.
            *v = (*v + g * h) * (1.0 / (1.0 + c * h));
        }
        let d = *v * h;
        *xd = [(*x + d).into(), d.into()];
    }
    let n = p.len();
    if let Some(sc) = &mesh.self_collision {
        let reach = xd[..n]
            .iter()
            .map(|x| x[1].length_squared())
            .fold(0.0, f32::max)
            .sqrt();
        s.pairs.refresh(sc, xd, n, reach);
    }
    p.force.fill(Vec3::ZERO);
    s.lambda4.fill(f32x4::ZERO);
}

/// One Gauss-Seidel sweep over every batch, forward or backward (a symmetric iteration is one of
/// each).
pub(super) fn sweep(s: &mut Scratch, forward: bool) {
    let xd = &mut s.xd;
    let pairs = s.batches.iter().zip(s.lambda4.iter_mut());
    if forward {
        for (batch, lambda) in pairs {
            project4(batch, lambda, xd);
        }
    } else {
        for (batch, lambda) in pairs.rev() {
            project4(batch, lambda, xd);
        }
    }
}

/// Self-collision and tethers, then the positions and the velocities from the displacements.
pub(super) fn finish(mesh: &mut SpringMesh, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let xd = &mut s.xd;
    if let Some(sc) = &mesh.self_collision {
        // A heap is a stack: one pass leaves layers pressed into each other (49 pairs closer
        // than half the thickness in the 30x200 heap of `cargo xtask peers`), two leave 1.
        for _ in 0..SELF_COLLISION_PASSES {
            self_collision::project(sc, &s.pairs.pairs, xd, &p.inv_mass);
        }
    }
    tether::project(&mesh.tethers, xd, &p.inv_mass);
    let inv_h = 1.0 / h;
    let mut moved = 0.0f32;
    for (((x, v), &[xa, d]), &w) in p
        .pos
        .iter_mut()
        .zip(p.vel.iter_mut())
        .zip(xd.iter())
        .zip(&p.inv_mass)
    {
        moved = moved.max(d.length_squared());
        *x = xa.into();
        // Pinned particles keep their (kinematic) velocity exactly.
        if w > 0.0 {
            *v = Vec3::from(d) * inv_h;
        }
    }
    s.pairs.moved(moved.sqrt());
}

/// Hands the solve's current positions to `pos` (read by contacts inside the solve).
pub(super) fn positions_out(xd: &[[Vec3A; 2]], pos: &mut [Vec3]) {
    for (x, &[xa, _]) in pos.iter_mut().zip(xd) {
        *x = xa.into();
    }
}

/// Takes back what contacts moved in `pos` as part of the substep's displacement, so the
/// velocities are the motion. Kept out of them, a particle resting on another body kept the
/// approach the push had stopped (1.4 m/s while it sat still in a heap), and every substep
/// found it colliding again.
pub(super) fn positions_in(xd: &mut [[Vec3A; 2]], pos: &[Vec3]) {
    for (xd, &x) in xd.iter_mut().zip(pos) {
        let x = Vec3A::from(x);
        xd[1] += x - xd[0];
        xd[0] = x;
    }
}

/// Projects four springs that share no particle, one per lane: the same update as [`project`].
/// Ends are loaded as whole vectors and transposed to lanes (and back) with 4x4 shuffles.
#[inline(always)]
fn project4(sp: &Batch, lambda: &mut f32x4, xd: &mut [[Vec3A; 2]]) {
    let ends_a = sp.a.map(|i| xd[i as usize]);
    let ends_b = sp.b.map(|i| xd[i as usize]);
    let [dx, dy, dz, _] =
        f32x4::transpose(std::array::from_fn(|i| simd(ends_b[i][0] - ends_a[i][0])));
    let [vx, vy, vz, _] =
        f32x4::transpose(std::array::from_fn(|i| simd(ends_b[i][1] - ends_a[i][1])));
    let l2 = dx * dx + dy * dy + dz * dz;
    let active = l2.simd_gt(f32x4::ZERO) & sp.inv_denom.simd_gt(f32x4::ZERO);
    let l = l2.sqrt();
    let inv_l = active.select(f32x4::ONE / l, f32x4::ZERO);
    let (nx, ny, nz) = (dx * inv_l, dy * inv_l, dz * inv_l);
    let rate = nx * vx + ny * vy + nz * vz;
    let dl = (sp.rest - l - sp.alpha * *lambda - sp.gamma * rate) * sp.inv_denom;
    let dl = active.select(dl, f32x4::ZERO);
    *lambda += dl;
    let (sb, sa) = (sp.wb * dl, sp.wa * dl);
    let cb = f32x4::transpose([nx * sb, ny * sb, nz * sb, f32x4::ZERO]);
    let ca = f32x4::transpose([nx * sa, ny * sa, nz * sa, f32x4::ZERO]);
    for i in 0..LANES {
        let (cb, ca) = (vector(cb[i]), vector(ca[i]));
        let ([xa, da], [xb, db]) = (ends_a[i], ends_b[i]);
        xd[sp.b[i] as usize] = [xb + cb, db + cb];
        xd[sp.a[i] as usize] = [xa - ca, da - ca];
    }
}

/// A vector as one SIMD value (lanes x, y, z, 0).
#[inline(always)]
fn simd(v: Vec3A) -> f32x4 {
    f32x4::from_array([v.x, v.y, v.z, 0.0])
}

/// Lanes x, y, z of a SIMD value as a vector.
#[inline(always)]
fn vector(v: f32x4) -> Vec3A {
    let [x, y, z, _] = v.to_array();
    Vec3A::new(x, y, z)
}

/// Projects one spring: the XPBD update of its multiplier and both ends.
#[inline(always)]
#[allow(dead_code)]
fn project(sp: &Packed, lambda: &mut f32, xd: &mut [[Vec3A; 2]]) {
    let (a, b) = (sp.a as usize, sp.b as usize);
    let ([xa, da], [xb, db]) = (xd[a], xd[b]);
    let d = xb - xa;
    let l2 = d.dot(d);
    if l2 <= 0.0 || sp.inv_denom == 0.0 {
        return;
    }
    let l = l2.sqrt();
    let n = d * (1.0 / l);
    let rate = n.dot(db - da);
    let dl = (sp.rest - l - sp.alpha * *lambda - sp.gamma * rate) * sp.inv_denom;
    *lambda += dl;
    let (cb, ca) = (n * (sp.wb * dl), n * (sp.wa * dl));
    xd[b] = [xb + cb, db + cb];
    xd[a] = [xa - ca, da - ca];
}
