//! Dynamic bodies as the world stores them: deformables (soft bodies, cloth), balls and the player's
//! kinematic capsule, with their bounding spheres and sleep state.

use glam::Vec3;

use super::desc::{DeformableKind, Material};
use super::shape_guard::ShapeGuard;
use super::tri_tree::TriTree;
use crate::physics::quadtree::ObjectId;
use crate::physics::{SpringMesh, Stepper};

/// A soft body or cloth inside the world.
#[derive(Debug, Clone)]
pub(crate) struct Deformable {
    pub mesh: SpringMesh,
    pub triangles: Vec<[u32; 3]>,
    pub thickness: f32,
    pub kind: DeformableKind,
    pub stepper: Stepper,
    /// Positions predicted for the end of the substep from gravity alone (stage 2).
    pub pred: Vec<Vec3>,
    /// Positions at the start of the substep (for positional friction).
    pub start: Vec<Vec3>,
    /// Positions at the end of the last step that passed the divergence check.
    pub good: Vec<Vec3>,
    /// The world step in which the stepper last validated the mesh (once per step is enough).
    pub prepared_in: u64,
    /// Spacing at which static edges are sampled against this body's faces: half its shortest
    /// surface edge at rest.
    pub feature_spacing: f32,
    /// Box tree over `triangles`, fitted to `pred` when `tree_stale` is false.
    pub tree: TriTree,
    /// Whether `pred` moved since the tree was fitted: it is refitted only for a substep that
    /// asks it something (a lone cloth never does: 9 % of the self-collision heap's time).
    pub tree_stale: bool,
    /// Fastest particle at the prediction (m/s), for bounding the motion left in the step.
    pub speed: f32,
    /// How far the particles' predictions have moved since the body was made: the sum over
    /// substeps of the farthest any one moved (metres; f64 so that differences stay exact).
    /// No point of the surface moved farther between two substeps than the difference.
    pub moved: f64,
    /// Contacts per particle in this substep (counted for [`super::StepStats`], then cleared).
    pub contact_count: Vec<u16>,
    /// Turns the body back when it collapses or turns inside out.
    pub guard: ShapeGuard,
    /// The mesh's [`SpringMesh::stiffest_rate`], None until found again after an edit.
    pub stiffest_rate: Option<f32>,
}

impl Deformable {
    /// Fits the triangle tree to the predicted positions if they moved since it was fitted.
    pub fn fit_tree(&mut self) {
        if self.tree_stale {
            self.tree.refit(&self.pred);
            self.tree_stale = false;
        }
    }
}

/// A rigid ball.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Ball {
    pub pos: Vec3,
    pub vel: Vec3,
    pub pred: Vec3,
    pub start: Vec3,
    pub radius: f32,
    pub inv_mass: f32,
}

/// The player's kinematic capsule (vertical core segment).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Capsule {
    pub pos: Vec3,
    pub vel: Vec3,
    pub pred: Vec3,
    pub start: Vec3,
    pub half_height: f32,
    pub radius: f32,
    /// Impulse the contacts gave the capsule in this step (N s): what the bodies it pushed
    /// pushed back with. The world never applies it; the game does, to feel heavy bodies.
    pub received: Vec3,
}

impl Capsule {
    /// Core segment end points around a centre.
    pub fn segment(&self, centre: Vec3) -> (Vec3, Vec3) {
        let up = Vec3::new(0.0, self.half_height, 0.0);
        (centre - up, centre + up)
    }
}

/// The shape of a body and its state.
#[derive(Debug, Clone)]
pub(crate) enum Shape {
    Deformable(Box<Deformable>),
    Ball(Ball),
    Capsule(Capsule),
}

/// One dynamic body.
#[derive(Debug, Clone)]
pub(crate) struct Body {
    pub shape: Shape,
    pub material: Material,
    pub proxy: ObjectId,
    /// Bounding sphere covering the start and predicted end of the current substep.
    pub centre: Vec3,
    pub radius: f32,
    pub asleep: bool,
    /// Seconds the body has stayed near `anchor` (0: no calm window open).
    pub calm: f32,
    /// Positions when the calm window opened: a body whose every particle stays within
    /// `sleep_speed * sleep_time` of them for `sleep_time` sleeps, so vibration in place (a heap's
    /// millimetre jitter) does not keep it awake while a slow slide does.
    pub anchor: Vec<Vec3>,
    /// In this step's sleep update: it moved out of its calm window.
    pub restless: bool,
    /// In this step's sleep update: it touches a restless body, so it may not fall asleep yet.
    pub held: bool,
    /// Seconds since a moving neighbour woke it (infinite: not woken that way).
    pub since_woken: f32,
    /// [`Self::centroid`] at the end of the last step, and how fast it moved over that step: the
    /// body's motion as a whole, which its particles' velocities are not (a particle held
    /// between two contacts can report metres per second while it stays in place).
    pub last_centroid: Vec3,
    pub centroid_velocity: Vec3,
    /// [`Self::centroid`] when the calm window opened.
    pub anchor_centroid: Vec3,
}

impl Body {
    /// Stage 2 for one body: predicted positions under gravity, then its swept bounding sphere.
    pub fn predict(&mut self, gravity: Vec3, h: f32, margin: f32) {
        match &mut self.shape {
            Shape::Deformable(d) => {
                let p = &d.mesh.particles;
                let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
                let (mut speed2, mut moved2) = (0.0f32, 0.0f32);
                // `World::mesh_mut` may have changed the particle count (a new particle's move
                // is counted from the origin: more than it moved, never less).
                d.pred.resize(p.len(), Vec3::ZERO);
                d.start.clear();
                d.start.extend_from_slice(&p.pos);
                for (((x, v), &w), pred) in
                    p.pos.iter().zip(&p.vel).zip(&p.inv_mass).zip(&mut d.pred)
                {
                    let g = if w > 0.0 { gravity } else { Vec3::ZERO };
                    let v = *v + g * h;
                    speed2 = speed2.max(v.length_squared());
                    let next = *x + v * h;
                    moved2 = moved2.max((next - *pred).length_squared());
                    *pred = next;
                    lo = lo.min(*x).min(*pred);
                    hi = hi.max(*x).max(*pred);
                }
                self.centre = (lo + hi) * 0.5;
                self.radius = (hi - lo).length() * 0.5 + d.thickness + margin;
                d.tree_stale = true;
                d.speed = speed2.sqrt();
                // A non-finite move counts as a long one: every clearance known runs out.
                let step = moved2.sqrt();
                d.moved += if step.is_finite() {
                    f64::from(step)
                } else {
                    1e9
                };
            }
            Shape::Ball(b) => {
                b.start = b.pos;
                b.pred = b.pos + (b.vel + gravity * h) * h;
                self.centre = (b.pos + b.pred) * 0.5;
                self.radius = (b.pred - b.pos).length() * 0.5 + b.radius + margin;
            }
            Shape::Capsule(c) => {
                c.start = c.pos;
                c.pred = c.pos + c.vel * h;
                self.centre = (c.pos + c.pred) * 0.5;
                self.radius = (c.pred - c.pos).length() * 0.5 + c.half_height + c.radius + margin;
            }
        }
    }

    /// How far any particle can move in `t` seconds from the prediction on (gravity included,
    /// doubled against springs and contacts speeding it up); 0 for balls and capsules.
    pub fn travel(&self, t: f32, gravity: f32) -> f32 {
        match &self.shape {
            Shape::Deformable(d) => 2.0 * (d.speed * t + gravity * t * t),
            _ => 0.0,
        }
    }

    /// Mean of the particles' positions (a ball's or capsule's centre).
    pub fn centroid(&self) -> Vec3 {
        let x = positions(&self.shape);
        x.iter().copied().sum::<Vec3>() / x.len().max(1) as f32
    }

    /// Opens a calm window at the current positions (`calm` becomes the smallest positive
    /// value: open, no time counted yet).
    pub fn open_calm_window(&mut self) {
        self.anchor.clear();
        self.anchor.extend_from_slice(positions(&self.shape));
        self.anchor_centroid = self.centroid();
        self.calm = f32::MIN_POSITIVE;
    }

    /// How fast the body moves as a whole, over its calm window once one step of it has passed
    /// (`dt`: the step), so a jelly wobbling in place counts as still, else over the last step.
    pub fn sustained_velocity(&self, dt: f32) -> Vec3 {
        if self.calm >= 0.5 * dt {
            (self.last_centroid - self.anchor_centroid) / self.calm
        } else {
            self.centroid_velocity
        }
    }

    /// Whether every particle is still within `radius` of where the calm window opened.
    pub fn within_anchor(&self, radius: f32) -> bool {
        let x = positions(&self.shape);
        let r2 = radius * radius;
        x.len() == self.anchor.len()
            && x.iter()
                .zip(&self.anchor)
                .all(|(p, a)| (*p - *a).length_squared() <= r2)
    }

    /// Number of particles (a ball or capsule counts as one).
    pub fn particle_count(&self) -> usize {
        match &self.shape {
            Shape::Deformable(d) => d.mesh.particles.len(),
            _ => 1,
        }
    }

    /// Stops all motion (when falling asleep).
    pub fn freeze(&mut self) {
        match &mut self.shape {
            Shape::Deformable(d) => d.mesh.particles.vel.fill(Vec3::ZERO),
            Shape::Ball(b) => b.vel = Vec3::ZERO,
            Shape::Capsule(_) => {}
        }
    }
}

/// Current positions of a shape (one for a ball or capsule).
fn positions(shape: &Shape) -> &[Vec3] {
    match shape {
        Shape::Deformable(d) => &d.mesh.particles.pos,
        Shape::Ball(b) => std::slice::from_ref(&b.pos),
        Shape::Capsule(c) => std::slice::from_ref(&c.pos),
    }
}
