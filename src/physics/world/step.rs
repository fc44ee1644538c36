//! [`World::step`] and its stages.

use super::body::{Body, Deformable, Shape};
use super::contact::{push_apart, solve_colliding, solve_resting, Side};
use super::desc::{DeformableKind, StepStats, WorldError};
use super::sweep::{sweep_features, sweep_particles};
use super::{ball, narrow, BodyHandle, Divergence, World};
use crate::physics::integrate::check_state;
use crate::physics::integrate::{Integrator, Stepper};
use crate::physics::{PhysicsError, SpringMesh, StepConfig};
use glam::Vec3;

impl World {
    /// Advances the world by `dt` seconds in `config.step.substeps` substeps, or more with XPBD
    /// while a stiff soft body is awake: enough that `k h^2 (w_a + w_b)` of its stiffest spring
    /// stays within 0.8, up to `config.max_substeps` (see [`StepStats::substeps`] and
    /// [`StepStats::substeps_wanted`]).
    /// Each substep:
    ///
    /// 1. **Forces**: gravity and drag are taken from the state at the start of the substep (the
    ///    springs' forces are evaluated from that same state by the integrator in stage 5).
    /// 2. **Predict**: every awake body's positions are predicted for the end of the substep, and
    ///    its bounding sphere, swept from start to prediction, is moved in the loose quadtree.
    /// 3. **Find colliding pairs**: the quadtree reports overlapping bounding spheres (only awake
    ///    bodies query, so sleepers cost nothing); the narrow phase turns them, and every body
    ///    against the static colliders, into contacts at the predicted positions (faces, edges and
    ///    vertices of triangles).
    /// 4. **Colliding contacts**: contacts approaching faster than `resting_speed` get impulses,
    ///    iterated, that separate them at `restitution` times their start-of-substep speed, with
    ///    Coulomb friction.
    /// 5. **Integrate**: soft bodies and cloth with the configured integrator (one substep), balls
    ///    ballistically in sub-moves against the static colliders, the capsule along its velocity.
    ///    With XPBD every contact is pushed apart between the forward and the backward spring
    ///    sweep, so the springs answer the push within the same solve; the push is part of the
    ///    substep's motion, so velocities are the motion; between two moving bodies an overlap
    ///    older than the substep goes back at no more than `depenetration_speed`.
    /// 6. **Resting contacts**: whatever still approaches loses that speed (fully inelastic) with
    ///    Coulomb friction, and what the solve pushed apart leaves no faster than its restitution
    ///    allows; without XPBD overlaps are pushed apart here too. Static contacts get a last
    ///    push (with XPBD only for a particle centre behind the surface), so a particle squeezed
    ///    against one by the capsule or a heap stays outside.
    /// 7. **Sweep** (also between 5 and 6): each particle's motion over the substep, start to
    ///    end, is swept against the static colliders (planes included); one that entered a
    ///    surface goes back to the entry point on the side it came from and loses its speed into
    ///    the surface, so no particle crosses a wall, however fast and however thin. Likewise a
    ///    static mesh's edge or corner that passed through a soft body's face pushes that face
    ///    back.
    ///
    /// With XPBD the contact pushes are followed by the volume floor, and in the first substep
    /// a soft body found collapsed or inside out at the end of the last step is reset into its
    /// rest shape after stage 5 (see `shape_guard`).
    ///
    /// After the substeps, every awake soft body or cloth is checked: a non-finite state or a
    /// particle faster than the step's `runaway_speed` puts the body back where it ended the last
    /// good step, at rest; it is counted in [`StepStats::bodies_restored`] and
    /// [`World::divergences`] and logged with its handle. Then bodies that stayed calm long enough
    /// fall asleep. Nothing allocates once the scratch buffers have grown to the scene's needs.
    pub fn step(&mut self, dt: f32) -> Result<(), WorldError> {
        if !(dt.is_finite() && dt > 0.0 && dt <= 1.0) {
            return Err(WorldError::invalid("dt", dt, "finite, > 0 and <= 1 second"));
        }
        self.steps = self.steps.wrapping_add(1);
        let (substeps, substeps_wanted) = self.substeps_for(dt);
        let h = dt / substeps as f32;
        self.prepare_awake(h)?;
        self.stats = StepStats {
            substeps,
            substeps_wanted,
            ..StepStats::default()
        };
        for b in &mut self.bodies {
            if let Shape::Capsule(c) = &mut b.shape {
                c.received = Vec3::ZERO;
            }
            if b.asleep {
                self.stats.bodies_asleep += 1;
            } else {
                self.stats.bodies_awake += 1;
            }
        }
        for k in 0..substeps {
            self.predict(h)?; // 1, 2
            if k == 0 {
                std::mem::swap(&mut self.candidates, &mut self.last_candidates);
                std::mem::swap(
                    &mut self.candidate_particles,
                    &mut self.last_candidate_particles,
                );
                self.candidates.clear();
                self.candidate_particles.clear();
            }
            self.find_contacts(h, (substeps - k) as f32 * h)?; // 3
            self.resolve_colliding(); // 4
            let pushed = self.integrate(h)?; // 5
            if k == 0 {
                self.reshape_collapsed();
            }

            // 7 before 6 as well: resting contacts push out of the nearest surface, which for a
            // particle past a thin wall's middle is the far one.
            self.sweep(h);
            self.resolve_resting(h, !pushed); // 6
            self.sweep(h); // 7
        }
        self.check_divergence();
        self.check_collapsed(dt);
        self.update_sleep(dt);
        Ok(())
    }

    /// The substeps of a step of `dt` and those wanted: the configured count, raised for the
    /// stiffest awake soft body (XPBD only; cloth, stiff by design and light, would slow every
    /// scene that has one) up to `max_substeps`.
    fn substeps_for(&mut self, dt: f32) -> (u32, u32) {
        let base = self.config.step.substeps;
        let most = self.config.max_substeps;
        if most <= base || self.config.step.integrator != Integrator::Xpbd {
            return (base, base);
        }
        // Found once per edit, not per step: a pass over every awake body's springs.
        let rate = self
            .bodies
            .iter_mut()
            .filter(|b| !b.asleep)
            .filter_map(|b| match &mut b.shape {
                Shape::Deformable(d) if d.kind == DeformableKind::Soft => Some(
                    *d.stiffest_rate
                        .get_or_insert_with(|| d.mesh.stiffest_rate()),
                ),
                _ => None,
            })
            .fold(0.0f32, f32::max);
        let needed = (dt * (rate / STIFF_RATIO).sqrt()).ceil();
        if needed <= base as f32 {
            (base, base)
        } else {
            // (The cast saturates when `needed` is huge.)
            let wanted = needed as u32;
            (wanted.min(most), wanted)
        }
    }

    /// Validates every awake deformable before anything moves, so an edited mesh fails the step
    /// with its body named and the world untouched. Bodies woken later in the step are validated
    /// when they are first integrated.
    fn prepare_awake(&mut self, h: f32) -> Result<(), WorldError> {
        let config = self.stepper_config(h);
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if let (false, Shape::Deformable(d)) = (b.asleep, &mut b.shape) {
                prepare(d, &config, self.steps).map_err(|error| WorldError::Body {
                    index: i as u32,
                    error,
                })?;
            }
        }
        Ok(())
    }

    /// Stage 4.
    fn resolve_colliding(&mut self) {
        self.stats.colliding += solve_colliding(
            &mut self.contacts,
            &mut self.bodies,
            self.config.collision_iterations,
            self.config.resting_speed,
        );
    }

    /// Stage 6; `shift_out` when no contact was pushed apart inside the spring solve.
    fn resolve_resting(&mut self, h: f32, shift_out: bool) {
        self.stats.resting += solve_resting(
            &mut self.contacts,
            &mut self.bodies,
            &self.statics,
            self.config.resting_iterations,
            h,
            (shift_out, self.config.depenetration_speed * h),
        );
    }

    /// Stage 7.
    fn sweep(&mut self, h: f32) {
        let g = self.config.step.environment.gravity.length();
        self.stats.swept += sweep_features(&mut self.bodies, &self.awake, &self.statics, h, g);
        self.stats.swept += sweep_particles(&mut self.bodies, &self.awake, &self.statics);
    }

    /// Stages 1 and 2 for every awake body.
    fn predict(&mut self, h: f32) -> Result<(), WorldError> {
        let env = self.config.step.environment;
        let margin = self.config.contact_margin;
        self.awake.clear();
        for (i, b) in self.bodies.iter_mut().enumerate() {
            if b.asleep {
                self.stats.particles_skipped += b.particle_count() as u64;
                continue;
            }
            b.predict(env.gravity, h, margin);
            self.tree.move_object(b.proxy, b.centre, b.radius)?;
            self.awake.push(i as u32);
        }
        Ok(())
    }

    /// Stage 3: broad phase from the awake bodies, then the narrow phase; `left` is the time to
    /// the end of the step, over which a pair's candidate particles must stay valid.
    fn find_contacts(&mut self, h: f32, left: f32) -> Result<(), WorldError> {
        self.pairs.clear();
        self.contacts.clear();
        let wake = WAKE_FACTOR * self.config.sleep_speed;
        let mut k = 0;
        // Index loop: waking a sleeper appends it to `awake`, and it then queries too.
        while k < self.awake.len() {
            let i = self.awake[k];
            k += 1;
            let (centre, radius) = (
                self.bodies[i as usize].centre,
                self.bodies[i as usize].radius,
            );
            self.found.clear();
            self.tree.query_sphere(centre, radius, &mut self.found);
            for f in 0..self.found.len() {
                let j = self.found[f];
                let other = &self.bodies[j as usize];
                if j == i || (!other.asleep && j < i) {
                    continue;
                }
                let reach = radius + other.radius;
                if (other.centre - centre).length_squared() > reach * reach {
                    continue;
                }
                if other.asleep {
                    // Only something moving wakes a sleeper; a calm neighbour leans on it, and
                    // so does one wobbling in place (measured over its calm window).
                    let towards = (other.centre - centre).normalize_or_zero();
                    let dt = h * self.stats.substeps as f32;
                    let v = self.bodies[i as usize].sustained_velocity(dt);
                    let approach = v.dot(towards);
                    // The player's capsule wakes what it touches: a sleeper cannot carry it.
                    let player = matches!(self.bodies[i as usize].shape, Shape::Capsule(_));
                    // Just woken, a body moves while it settles against its sleeping
                    // neighbours' overlaps; that is not a push to pass on.
                    let settling = self.bodies[i as usize].since_woken < WAKE_GRACE;
                    if (approach <= wake || settling) && !player {
                        self.pairs.push((i.min(j), i.max(j)));
                        continue;
                    }
                    let env = self.config.step.environment;
                    let b = &mut self.bodies[j as usize];
                    (b.asleep, b.calm, b.since_woken) = (false, 0.0, 0.0);
                    b.predict(env.gravity, h, self.config.contact_margin);
                    self.tree.move_object(b.proxy, b.centre, b.radius)?;
                    self.awake.push(j);
                    self.stats.woken += 1;
                }
                self.pairs.push((i.min(j), i.max(j)));
            }
        }
        self.pairs.sort_unstable();
        self.pairs.dedup();
        self.stats.broad_pairs += self.pairs.len() as u64;
        for &(i, j) in &self.pairs {
            fit_trees(&mut self.bodies, i, j);
        }
        let margin = self.config.contact_margin;
        for &i in &self.awake {
            narrow::body_vs_statics(&mut self.contacts, &self.bodies, &self.statics, i, margin);
        }
        let g = self.config.step.environment.gravity.length();
        for k in 0..self.pairs.len() {
            let pair = self.pairs[k];
            let (ci, cj) = if narrow::uses_candidates(&self.bodies, pair) {
                let c = self.pair_candidates(pair, left, g);
                (c.start..c.split, c.split..c.end)
            } else {
                (0..0, 0..0)
            };
            let motion = self.bodies[pair.0 as usize].travel(h, g)
                + self.bodies[pair.1 as usize].travel(h, g);
            let (head, tail) = self.candidate_particles.split_at_mut(cj.start as usize);
            narrow::pair(
                &mut self.contacts,
                &self.bodies,
                &self.statics,
                pair,
                margin,
                &mut self.stats,
                (
                    &mut head[ci.start as usize..ci.end as usize],
                    &mut tail[..(cj.end - cj.start) as usize],
                    motion,
                ),
            );
        }
        self.stats.contacts += self.contacts.len() as u64;
        self.count_contacts_per_particle();
        #[cfg(test)]
        super::narrow_check::after_find_contacts(self);
        Ok(())
    }

    /// The most contacts one particle holds, into the stats (the bound the narrow phase keeps).
    fn count_contacts_per_particle(&mut self) {
        let mut most = self.stats.max_contacts_per_particle;
        for pass in 0..2 {
            for c in &self.contacts {
                let Side::Particle(b, p) = c.a else { continue };
                let Shape::Deformable(d) = &mut self.bodies[b as usize].shape else {
                    continue;
                };
                d.contact_count.resize(d.mesh.particles.len(), 0);
                let n = &mut d.contact_count[p as usize];
                if pass == 0 {
                    *n = n.saturating_add(1);
                    most = most.max(u32::from(*n));
                } else {
                    *n = 0;
                }
            }
        }
        self.stats.max_contacts_per_particle = most;
    }

    /// The candidate particles of a deformable pair, found the first time the pair meets in this
    /// step (they hold until its end: the search reaches as far as both bodies can travel).
    fn pair_candidates(&mut self, pair: (u32, u32), left: f32, g: f32) -> PairCandidates {
        match self.candidates.binary_search_by_key(&pair, |c| c.pair) {
            Ok(k) => self.candidates[k],
            Err(k) => {
                let (i, j) = pair;
                let travel = self.bodies[i as usize].travel(left, g)
                    + self.bodies[j as usize].travel(left, g);
                let margin = self.config.contact_margin;
                let out = &mut self.candidate_particles;
                let start = out.len() as u32;
                narrow::candidates(&self.bodies, (i, j), margin, travel, out);
                let split = out.len() as u32;
                narrow::candidates(&self.bodies, (j, i), margin, travel, out);
                let c = PairCandidates {
                    pair,
                    start,
                    split,
                    end: out.len() as u32,
                };
                self.carry_over(c);
                self.candidates.insert(k, c);
                self.stats.candidate_particles += u64::from(c.end - c.start);
                c
            }
        }
    }

    /// Gives a pair's new candidates what the same particles knew at the end of the last step:
    /// the triangle touched (checked before it is trusted, as between substeps) and how long they
    /// stay clear. Without it every contact of a heap was searched again in each step's first
    /// substep: a third of the searches.
    fn carry_over(&mut self, c: PairCandidates) {
        let Ok(k) = self
            .last_candidates
            .binary_search_by_key(&c.pair, |l| l.pair)
        else {
            return;
        };
        let last = self.last_candidates[k];
        let (new, old) = (
            &mut self.candidate_particles,
            &self.last_candidate_particles,
        );
        let range = |a: u32, b: u32| a as usize..b as usize;
        narrow::carry_over(
            &mut new[range(c.start, c.split)],
            &old[range(last.start, last.split)],
        );
        narrow::carry_over(
            &mut new[range(c.split, c.end)],
            &old[range(last.split, last.end)],
        );
    }

    /// Stage 5 for every awake body; whether the contacts were pushed apart inside the spring
    /// solve (there are XPBD bodies).
    fn integrate(&mut self, h: f32) -> Result<bool, WorldError> {
        let config = self.stepper_config(h);
        let gravity = self.config.step.environment.gravity;
        let mut split = false;
        for &i in &self.awake {
            let b = &mut self.bodies[i as usize];
            match &mut b.shape {
                Shape::Deformable(d) => {
                    prepare(d, &config, self.steps)
                        .map_err(|error| WorldError::Body { index: i, error })?;
                    if d.stepper.is_xpbd() {
                        d.stepper.xpbd_begin(&mut d.mesh);
                        split = true;
                    } else {
                        d.stepper.advance(&mut d.mesh);
                    }
                    self.stats.particles_integrated += d.mesh.particles.len() as u64;
                }
                Shape::Ball(s) => {
                    ball::advance(
                        s,
                        b.material,
                        &self.statics,
                        gravity,
                        h,
                        self.config.resting_speed,
                    );
                    self.stats.particles_integrated += 1;
                }
                Shape::Capsule(c) => c.pos = c.pred,
            }
        }
        if split {
            self.solve_xpbd_with_contacts(h);
        }
        Ok(split)
    }

    /// The XPBD bodies' spring sweeps with the contacts pushed apart between each forward sweep
    /// and the backward one that follows, then the end of their substep.
    fn solve_xpbd_with_contacts(&mut self, h: f32) {
        // With no contacts the hand-over copies would move nothing (a lone cloth).
        let contacts = !self.contacts.is_empty();
        for _ in 0..self.config.step.xpbd_iterations {
            self.each_xpbd(|s, _| s.xpbd_sweep(true));
            if contacts {
                self.each_xpbd(|s, m| s.xpbd_positions_out(m));
                let limit = self.config.depenetration_speed * h;
                push_apart(
                    &mut self.contacts,
                    &mut self.bodies,
                    &self.statics,
                    h,
                    limit,
                );
                self.hold_volume_floors(h);
                self.each_xpbd(|s, m| s.xpbd_positions_in(m));
            }
            self.each_xpbd(|s, _| s.xpbd_sweep(false));
        }
        self.each_xpbd(|s, m| s.xpbd_finish(m));
    }

    /// Calls `f` with the stepper and mesh of every awake XPBD deformable.
    fn each_xpbd(&mut self, mut f: impl FnMut(&mut Stepper, &mut SpringMesh)) {
        for &i in &self.awake {
            if let Shape::Deformable(d) = &mut self.bodies[i as usize].shape {
                if d.stepper.is_xpbd() {
                    f(&mut d.stepper, &mut d.mesh);
                }
            }
        }
    }

    /// Puts back every awake deformable whose step diverged; remembers the state of the others.
    fn check_divergence(&mut self) {
        let speed = self.config.step.runaway_speed;
        for &i in &self.awake {
            let Shape::Deformable(d) = &mut self.bodies[i as usize].shape else {
                continue;
            };
            match check_state(&d.mesh, speed) {
                Ok(()) => d.good.copy_from_slice(&d.mesh.particles.pos),
                Err(error) => {
                    d.mesh.particles.pos.copy_from_slice(&d.good);
                    d.mesh.particles.vel.fill(Vec3::ZERO);
                    log::warn!("body {i}: {error}");
                    self.stats.bodies_restored += 1;
                    self.divergences += 1;
                    self.last_divergence = Some(Divergence {
                        body: BodyHandle(i),
                        error,
                    });
                }
            }
        }
    }

    /// Bodies calm for `sleep_time` fall asleep; the capsule never does.
    fn update_sleep(&mut self, dt: f32) {
        let Some(sleep_time) = self.config.sleep_time else {
            return;
        };
        // Moving less than `sleep_speed` on average over the window, measured by where the
        // particles are rather than how fast they vibrate.
        let radius = self.config.sleep_speed * sleep_time;
        for b in &mut self.bodies {
            b.since_woken += dt;
            if !b.asleep {
                let c = b.centroid();
                b.centroid_velocity = (c - b.last_centroid) / dt;
                b.last_centroid = c;
            }
            let sleeps = !(b.asleep || matches!(b.shape, Shape::Capsule(_)));
            b.restless = sleeps && !(b.calm > 0.0 && b.within_anchor(radius));
            b.held = false;
        }
        // A body touching one that still moves stays awake with it: asleep it would be an
        // immovable wall to its neighbour's slow push, and when something woke it later, what
        // had piled against it meanwhile slumped and woke the heap (the 200-cube pen, 9-12 s).
        for c in &self.contacts {
            let (Some(a), Some(b)) = (c.a.body(), c.b.body()) else {
                continue;
            };
            if a != b {
                let (ra, rb) = (
                    self.bodies[a as usize].restless,
                    self.bodies[b as usize].restless,
                );
                self.bodies[a as usize].held |= rb;
                self.bodies[b as usize].held |= ra;
            }
        }
        for b in &mut self.bodies {
            if b.asleep || matches!(b.shape, Shape::Capsule(_)) {
                continue;
            }
            if b.restless {
                // Counted from the end of this step.
                b.open_calm_window();
                continue;
            }
            b.calm += dt;
            if b.calm >= sleep_time && !b.held {
                b.asleep = true;
                b.freeze();
            }
        }
    }
}

/// The largest `k h^2 (w_a + w_b)` a soft body's spring may have in a substep. Measured with
/// the game's thrown ball (2 kg, 14 m/s) on a 1 m game cube at 8 substeps: 0 % gain at 5000 N/m
/// (0.87), +25 % at 10000 (1.74); at 30000 N/m +2.7 % at 16 substeps (1.30), 0 at 32 (0.33).
pub(crate) const STIFF_RATIO: f32 = 0.8;

/// An awake body wakes a sleeper it reaches when its mean velocity exceeds this many times
/// `sleep_speed`: a heap's settling creep (a few cm/s) leans on sleepers, a push, a fall or a
/// throw wakes them. Measured on the 200-cube pen: at 2x, sleepers woke one another in
/// cascades and 82 of 200 were awake at 10 s; at 5x the heap sleeps by 20 s.
const WAKE_FACTOR: f32 = 5.0;

/// Seconds after a neighbour woke it during which a body wakes no sleeper.
const WAKE_GRACE: f32 = 0.25;

/// A deformable pair met in this step and where its candidate particles are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct PairCandidates {
    pub pair: (u32, u32),
    pub start: u32,
    pub split: u32,
    pub end: u32,
}

/// Fits the triangle trees a pair's narrow phase searches: both deformables of a pair that is
/// not cloth against cloth, a soft body against a ball or the capsule.
fn fit_trees(bodies: &mut [Body], i: u32, j: u32) {
    let soft_under_rigid = match (&bodies[i as usize].shape, &bodies[j as usize].shape) {
        (Shape::Deformable(d), Shape::Capsule(_) | Shape::Ball(_))
        | (Shape::Capsule(_) | Shape::Ball(_), Shape::Deformable(d)) => {
            d.kind == DeformableKind::Soft
        }
        _ => false,
    };
    if !(soft_under_rigid || narrow::uses_candidates(bodies, (i, j))) {
        return;
    }
    for k in [i, j] {
        if let Shape::Deformable(d) = &mut bodies[k as usize].shape {
            d.fit_tree();
        }
    }
}

/// Gives a deformable's stepper this step's configuration and validates its mesh, once per step.
fn prepare(d: &mut Deformable, config: &StepConfig, step: u64) -> Result<(), PhysicsError> {
    if d.stepper.config() != config {
        d.stepper.set_config(*config)?;
        d.prepared_in = u64::MAX;
    }
    if d.prepared_in != step {
        d.stepper.prepare(&d.mesh)?;
        d.prepared_in = step;
    }
    Ok(())
}
