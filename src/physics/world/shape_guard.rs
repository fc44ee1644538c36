//! Turning a collapsed or inside-out soft body back. A mass-spring body knows lengths, not
//! orientation: turned inside out (a fast throw into a wall) every spring can sit at its rest
//! length, so nothing pushes it back, and it stays inverted for good. The guard watches each soft
//! body's enclosed volume once per step. Below [`COLLAPSED`] of the rest volume, the body is put
//! back into its rest shape where it is: turned as it is now by shape matching (Müller et al.
//! 2005, the rotation found as in Müller et al. 2016, a proper rotation even for an inverted
//! body, so the goal is never inside out), about its centre of mass, moving as a rigid body with
//! its momentum.
//!
//! Most collapses never happen: with XPBD, every soft body with contacts is held above
//! [`FLOOR`] of its rest volume inside the spring solve (one projection of the volume
//! constraint per iteration, with the contact pushes), so a body squashed by a throw or a load
//! it cannot carry bulges instead of caving in. Above the floor nothing changes (the 200-cube pen
//! never reaches it). The reset is for what gets past the floor: the force-based integrators,
//! bodies with no contacts, a body turned inside out from code.
//!
//! Why a reset rather than a gradual pull: pulling part of the way compresses the springs, which
//! then push back, and the pull's work became motion (a 0.5 m cube crushed on a blade gained
//! 1-7 kJ on its 1 kJ). The reset leaves every spring at rest and the centre of mass where it
//! was, and keeps only the rigid part of the velocities (their mass-weighted projection, which has
//! no more kinetic energy than they had), so it never adds energy. It is done in the first
//! substep of the next step, after the integration and before the sweeps, so a particle the reset
//! would carry into static geometry stops on the side it came from.
//!
//! Where the rest shape would run into static geometry the body is left as it is: a blade
//! through the body, and a body crushed on the ground, whose low centre of mass puts its rest
//! shape partly below the ground. Resetting against the blade left springs stretched across it
//! and the energy rose by kilojoules; the goal shifted out of the statics gained 0.25-4.5 kJ;
//! and lifted out of the ground under a load (three cubes of 57 kg on a game cube, implicit
//! Euler) it lifted the load too, +3248 % against +2415 % without (docs/collisions.md). A
//! body still collapsed after [`GIVE_UP`] is left alone until it recovers by itself (above
//! [`RECOVERED`]). A
//! body squashed in a heap (above 0.9 of its volume in the 200-cube pen) never comes near
//! [`COLLAPSED`].

use glam::{Mat3, Quat, Vec3};

use super::body::Shape;
use super::desc::DeformableKind;
use super::{cast, World};

/// Volume fraction below which a body counts as collapsed.
pub(crate) const COLLAPSED: f32 = 0.5;
/// Volume fraction above which a collapsed body counts as recovered.
pub(crate) const RECOVERED: f32 = 0.8;
/// Volume fraction an XPBD soft body with contacts is held above inside the spring solve: a body
/// squashed under a load it cannot carry bulges instead of collapsing (four stacked cubes of
/// 57 kg on 1500 N/m springs collapsed inside out, pushed each other in rather than out, and
/// gained 1257 %).
pub(crate) const FLOOR: f32 = 0.8;
/// How close to the floor the bound on a body's volume may come before it is measured.
const FLOOR_MARGIN: f32 = 0.02;
/// Seconds a body may stay collapsed, reset every step, before the guard gives up on it until it
/// recovers by itself: something holds it collapsed.
const GIVE_UP: f32 = 1.0;
/// Rotation-extraction iterations per reset (warm-started from the last one's rotation).
const ROTATION_ITERATIONS: usize = 20;

/// What the guard keeps per soft body: the rest shape about its centre of mass, its volume, the
/// last rotation found, and whether the body is collapsed now.
#[derive(Debug, Clone, Default)]
pub(crate) struct ShapeGuard {
    rest: Vec<Vec3>,
    rest_volume: f32,
    /// Rest surface area over rest volume (1/m): how fast the volume fraction can fall per metre
    /// the particles move relative to each other.
    area_ratio: f32,
    /// A lower bound on the volume fraction now: measured, then lowered by what the motion since
    /// could have taken, so the floor measures only a body that may be near it.
    fraction: f32,
    turn: Quat,
    pub collapsed: bool,
    /// Seconds collapsed so far.
    collapsed_for: f32,
    /// The reset's positions and velocities (kept to avoid allocating).
    goal: Vec<Vec3>,
    goal_vel: Vec<Vec3>,
}

impl ShapeGuard {
    /// The guard of a body at rest at `pos`, or an inactive one (cloth, pinned particles, or a
    /// surface that encloses no volume).
    pub fn new(kind: DeformableKind, pos: &[Vec3], inv_mass: &[f32], tris: &[[u32; 3]]) -> Self {
        let off = Self::default();
        if kind != DeformableKind::Soft || inv_mass.iter().any(|&w| w <= 0.0) {
            return off;
        }
        let Some(centre) = mass_centre(pos, inv_mass) else {
            return off;
        };
        let rest_volume = volume(pos, tris, centre);
        if !(rest_volume.is_finite() && rest_volume > 0.0) {
            return off;
        }
        Self {
            goal: pos.to_vec(),
            goal_vel: vec![Vec3::ZERO; pos.len()],
            rest: pos.iter().map(|&x| x - centre).collect(),
            rest_volume,
            area_ratio: area(pos, tris) / rest_volume,
            fraction: 1.0,
            turn: Quat::IDENTITY,
            collapsed: false,
            collapsed_for: 0.0,
        }
    }

    /// Once per step (`dt` seconds): whether the body at `pos` is collapsed, with hysteresis.
    /// Returns true when it just collapsed.
    pub fn check(&mut self, pos: &[Vec3], inv_mass: &[f32], tris: &[[u32; 3]], dt: f32) -> bool {
        if self.rest.len() != pos.len() {
            // `World::mesh_mut` changed the particle count: the rest shape no longer applies.
            self.collapsed = false;
            return false;
        }
        let Some(centre) = mass_centre(pos, inv_mass) else {
            return false;
        };
        let fraction = volume(pos, tris, centre) / self.rest_volume;
        self.fraction = fraction;
        let was = self.collapsed;
        if was && fraction >= RECOVERED {
            self.collapsed_for = 0.0;
        }
        self.collapsed = if was {
            fraction < RECOVERED
        } else {
            fraction < COLLAPSED
        };
        if self.collapsed && was {
            self.collapsed_for += dt;
        }
        self.collapsed && !was
    }

    /// Whether the guard resets this body now: collapsed and not given up on.
    pub fn resetting(&self) -> bool {
        self.collapsed && self.collapsed_for <= GIVE_UP
    }

    /// The reset's positions and velocities into `goal` and `goal_vel`: the rest shape turned
    /// as the body is and about its centre of mass, with the rigid part of its velocities.
    /// False when the rest shape no longer applies.
    fn aim(&mut self, pos: &[Vec3], vel: &[Vec3], inv_mass: &[f32]) -> bool {
        if self.rest.len() != pos.len() {
            return false;
        }
        let (Some(centre), Some(linear)) = (mass_centre(pos, inv_mass), mass_centre(vel, inv_mass))
        else {
            return false;
        };
        let mut a = Mat3::ZERO;
        for ((&x, &q), &w) in pos.iter().zip(&self.rest).zip(inv_mass) {
            let d = (x - centre) / w;
            a += Mat3::from_cols(d * q.x, d * q.y, d * q.z);
        }
        self.turn = extract_rotation(a, self.turn);
        let turn = Mat3::from_quat(self.turn);
        // Angular momentum and inertia about the centre, at the goal positions.
        let (mut momentum, mut inertia) = (Vec3::ZERO, Mat3::ZERO);
        for (((&q, &v), &w), goal) in self.rest.iter().zip(vel).zip(inv_mass).zip(&mut self.goal) {
            let r = turn * q;
            *goal = centre + r;
            momentum += r.cross(v - linear) / w;
            inertia += (Mat3::from_diagonal(Vec3::splat(r.length_squared()))
                - Mat3::from_cols(r * r.x, r * r.y, r * r.z))
                * (1.0 / w);
        }
        let spin = inertia.inverse() * momentum;
        let spin = if spin.is_finite() { spin } else { Vec3::ZERO };
        for (gv, &g) in self.goal_vel.iter_mut().zip(&self.goal) {
            *gv = linear + spin.cross(g - centre);
        }
        true
    }

    /// Holds the body's volume above [`FLOOR`] of its rest volume: one projection of the
    /// inequality constraint `V >= FLOOR V0` (the gradient of the enclosed volume, Müller et al.
    /// 2007), as a contact push is one.
    /// `reach` bounds how far any two particles moved towards each other since the last call
    /// (twice the fastest particle's motion in the substep): far from the floor, nothing is
    /// measured (the measurement was a tenth of the 200-cube pen's step).
    pub fn hold_floor(
        &mut self,
        pos: &mut [Vec3],
        inv_mass: &[f32],
        tris: &[[u32; 3]],
        reach: f32,
    ) {
        if self.rest.len() != pos.len() {
            return;
        }
        let fall = self.area_ratio * reach;
        if self.fraction - fall > FLOOR + FLOOR_MARGIN && fall.is_finite() {
            self.fraction -= fall;
            return;
        }
        // Any point near the body keeps f32's digits; the centre of mass would cost a pass.
        let centre = pos[0];
        let floor = FLOOR * self.rest_volume;
        let v = volume(pos, tris, centre);
        self.fraction = v / self.rest_volume;
        // An inside-out or collapsed body is the reset's: pushed from inside out in one
        // projection, a mirrored cube on the ground took 2.9 kJ of motion.
        if !(v < floor && v > 0.0) || self.collapsed {
            return;
        }
        let grad = &mut self.goal;
        grad.fill(Vec3::ZERO);
        for t in tris {
            let [a, b, c] = t.map(|k| pos[k as usize] - centre);
            let [i, j, k] = t.map(|k| k as usize);
            grad[i] += b.cross(c) / 6.0;
            grad[j] += c.cross(a) / 6.0;
            grad[k] += a.cross(b) / 6.0;
        }
        let denom: f32 = grad
            .iter()
            .zip(inv_mass)
            .map(|(g, &w)| w * g.length_squared())
            .sum();
        if denom <= 0.0 || !denom.is_finite() {
            return;
        }
        let lambda = (floor - v) / denom;
        for ((x, g), &w) in pos.iter_mut().zip(grad.iter()).zip(inv_mass) {
            *x += *g * (lambda * w);
        }
        self.fraction = FLOOR;
    }

    /// Puts the body at the goal.
    fn reset(&self, pos: &mut [Vec3], vel: &mut [Vec3]) {
        pos.copy_from_slice(&self.goal);
        vel.copy_from_slice(&self.goal_vel);
    }
}

impl World {
    /// Resets the collapsed soft bodies (see the module) whose rest shape fits: where the goal
    /// would run into static geometry (a blade through the body, the ground under a crushed
    /// one) the body is left as it is.
    pub(super) fn reshape_collapsed(&mut self) {
        for &i in &self.awake {
            let Shape::Deformable(d) = &mut self.bodies[i as usize].shape else {
                continue;
            };
            let p = &mut d.mesh.particles;
            if !(d.guard.resetting() && d.guard.aim(&p.pos, &p.vel, &p.inv_mass)) {
                continue;
            }
            // Every particle's way to the goal is clear, and nothing static runs through the
            // goal's surface (a wall straddled by it would be inside the body).
            let goal = &d.guard.goal;
            let clear = |a: Vec3, b: Vec3| cast(&self.statics, a, b).is_none();
            let fits = p.pos.iter().zip(goal).all(|(&x, &g)| clear(x, g))
                && d.triangles.iter().all(|&[a, b, c]| {
                    let [a, b, c] = [a, b, c].map(|k| goal[k as usize]);
                    clear(a, b) && clear(b, c) && clear(c, a)
                });
            if fits {
                d.guard.reset(&mut p.pos, &mut p.vel);
            }
        }
    }

    /// Holds every awake XPBD soft body above its volume floor (inside the solve, on the
    /// positions handed out to the contacts).
    pub(super) fn hold_volume_floors(&mut self, h: f32) {
        for &i in &self.awake {
            if let Shape::Deformable(d) = &mut self.bodies[i as usize].shape {
                if d.stepper.is_xpbd() {
                    let p = &mut d.mesh.particles;
                    let reach = 2.0 * d.speed * h;
                    d.guard
                        .hold_floor(&mut p.pos, &p.inv_mass, &d.triangles, reach);
                }
            }
        }
    }

    /// Whether each awake soft body has collapsed or turned inside out (or recovered).
    pub(super) fn check_collapsed(&mut self, dt: f32) {
        for &i in &self.awake {
            let Shape::Deformable(d) = &mut self.bodies[i as usize].shape else {
                continue;
            };
            let p = &d.mesh.particles;
            if d.guard.check(&p.pos, &p.inv_mass, &d.triangles, dt) {
                log::info!("body {i}: collapsed or inside out, putting it back into its shape");
            }
        }
        // Sleepers too: one that fell asleep inside out (its reset refused) still is.
        self.stats.bodies_collapsed = self
            .bodies
            .iter()
            .filter(|b| matches!(&b.shape, Shape::Deformable(d) if d.guard.collapsed))
            .count() as u32;
    }
}

/// The mass-weighted centre of the particles, if their masses are finite.
fn mass_centre(pos: &[Vec3], inv_mass: &[f32]) -> Option<Vec3> {
    let (mut sum, mut mass) = (Vec3::ZERO, 0.0f32);
    for (&x, &w) in pos.iter().zip(inv_mass) {
        sum += x / w;
        mass += 1.0 / w;
    }
    let c = sum / mass;
    c.is_finite().then_some(c)
}

/// Total area of the triangles.
fn area(pos: &[Vec3], tris: &[[u32; 3]]) -> f32 {
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| pos[k as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .sum()
}

/// Signed volume a closed, outward-wound surface encloses (measured about `origin` so that f32
/// keeps its digits far from the world origin).
fn volume(pos: &[Vec3], tris: &[[u32; 3]], origin: Vec3) -> f32 {
    tris.iter()
        .map(|t| {
            let [a, b, c] = t.map(|k| pos[k as usize] - origin);
            a.dot(b.cross(c))
        })
        .sum::<f32>()
        / 6.0
}

/// The rotation nearest `a` (Müller, Bender, Chentanez, Macklin 2016), refined from `start`:
/// always a proper rotation, so an inverted body's goal is turned, not mirrored. The axis-angle
/// step uses `libm` so native and wasm builds agree to the bit.
fn extract_rotation(a: Mat3, start: Quat) -> Quat {
    let mut q = start;
    for _ in 0..ROTATION_ITERATIONS {
        let r = Mat3::from_quat(q);
        let omega = r.x_axis.cross(a.x_axis) + r.y_axis.cross(a.y_axis) + r.z_axis.cross(a.z_axis);
        let scale =
            (r.x_axis.dot(a.x_axis) + r.y_axis.dot(a.y_axis) + r.z_axis.dot(a.z_axis)).abs() + 1e-9;
        let omega = omega / scale;
        let angle = omega.length();
        if !(angle > 1e-9 && angle.is_finite()) {
            break;
        }
        let axis = omega / angle;
        let (s, c) = (libm::sinf(0.5 * angle), libm::cosf(0.5 * angle));
        let step = Quat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c);
        q = (step * q).normalize();
    }
    q
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::shapes::cube_grid;

    fn cube() -> (Vec<Vec3>, Vec<f32>, Vec<[u32; 3]>) {
        let s = cube_grid(2);
        let body = crate::physics::build_soft_body(
            &s.positions,
            &s.indices,
            &crate::physics::SoftBodyDesc::default(),
        )
        .expect("cube");
        (
            body.mesh.particles.pos.clone(),
            body.mesh.particles.inv_mass.clone(),
            body.triangles,
        )
    }

    /// A cube turned inside out (mirrored through its centre and turned) is found collapsed and
    /// put back into its rest shape, turned as the rotation extraction says, with its momentum
    /// and no more kinetic energy.
    #[test]
    fn an_inverted_cube_is_put_back_into_its_rest_shape() {
        let (rest, w, tris) = cube();
        let mut guard = ShapeGuard::new(DeformableKind::Soft, &rest, &w, &tris);
        let turn = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.3);
        let centre = Vec3::new(1e3, 2.0, -5.0);
        // Mirrored in x: the winding says inside out.
        let mut pos: Vec<Vec3> = rest
            .iter()
            .map(|&p| centre + turn * (p * Vec3::new(-1.0, 1.0, 1.0)))
            .collect();
        assert!(
            guard.check(&pos, &w, &tris, 0.01),
            "an inverted cube is collapsed"
        );
        assert!(guard.resetting());
        let mut vel: Vec<Vec3> = (0..pos.len())
            .map(|i| Vec3::new((i % 7) as f32, (i % 3) as f32 - 1.0, 2.0))
            .collect();
        let (p0, e0) = momentum_energy(&vel, &w);
        assert!(guard.aim(&pos, &vel, &w));
        guard.reset(&mut pos, &mut vel);
        let (p1, e1) = momentum_energy(&vel, &w);
        assert!(
            (p1 - p0).length() < 1e-4 * p0.length(),
            "momentum {p0} -> {p1}"
        );
        assert!(e1 <= e0, "kinetic energy {e0} -> {e1}");
        assert!(
            !guard.check(&pos, &w, &tris, 0.01) && !guard.collapsed,
            "recovered"
        );
        let c = mass_centre(&pos, &w).expect("centre");
        let v = volume(&pos, &tris, c) / volume(&rest, &tris, Vec3::ZERO);
        assert!((v - 1.0).abs() < 1e-3, "volume back to rest: {v}");
        // Every particle where the rest shape, turned and placed, puts it.
        let r = Mat3::from_quat(guard.turn);
        let c0 = mass_centre(&rest, &w).expect("rest centre");
        for (x, q) in pos.iter().zip(&rest) {
            assert!(
                (*x - (c + r * (*q - c0))).length() < 1e-3,
                "{x} off its goal"
            );
        }
    }

    fn momentum_energy(vel: &[Vec3], w: &[f32]) -> (Vec3, f32) {
        vel.iter()
            .zip(w)
            .fold((Vec3::ZERO, 0.0), |(p, e), (&v, &w)| {
                (p + v / w, e + 0.5 * v.length_squared() / w)
            })
    }

    /// The rotation extraction returns the rotation of a rotated, stretched matrix and a proper
    /// rotation for a mirrored one.
    #[test]
    fn rotation_extraction_is_proper() {
        let turn = Quat::from_rotation_z(1.1) * Quat::from_rotation_x(-0.4);
        let a = Mat3::from_quat(turn) * Mat3::from_diagonal(Vec3::new(2.0, 1.0, 0.5));
        let q = extract_rotation(a, Quat::IDENTITY);
        let q = extract_rotation(a, q);
        assert!(q.angle_between(turn) < 1e-3, "{q} vs {turn}");
        let mirrored = a * Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0));
        let r = Mat3::from_quat(extract_rotation(mirrored, Quat::IDENTITY));
        assert!((r.determinant() - 1.0).abs() < 1e-4);
    }

    /// A squashed but upright cube at 0.9 of its volume is not collapsed; cloth never is.
    #[test]
    fn a_squashed_cube_and_cloth_are_left_alone() {
        let (rest, w, tris) = cube();
        let mut guard = ShapeGuard::new(DeformableKind::Soft, &rest, &w, &tris);
        let squashed: Vec<Vec3> = rest.iter().map(|&p| p * Vec3::new(1.0, 0.9, 1.0)).collect();
        assert!(!guard.check(&squashed, &w, &tris, 0.01));
        let flat: Vec<Vec3> = rest.iter().map(|&p| p * Vec3::new(1.0, 0.3, 1.0)).collect();
        assert!(
            guard.check(&flat, &w, &tris, 0.01),
            "squashed to 0.3 is collapsed"
        );
        let cloth = ShapeGuard::new(DeformableKind::Cloth, &rest, &w, &tris);
        assert!(cloth.rest.is_empty());
    }
}
