//! Time integration: the run-time selectable [`Integrator`], its [`StepConfig`], and the [`Stepper`]
//! that owns every scratch buffer so a step never allocates.

mod explicit_euler;
mod implicit_euler;
mod rk4;
mod symplectic_euler;
mod verlet;
mod xpbd;

use std::fmt;

use glam::{Vec3, Vec3A};

use super::params::{non_negative, positive};
use super::particles::MIN_MASS;
use super::springs::clamp_velocities;
use super::tether;
use super::{accumulate_forces, Environment, PhysicsError, SpringKindParams, SpringMesh, Springs};

/// The integration scheme, selectable at run time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Integrator {
    /// Forward Euler: position from the old velocity, velocity from the old force. The seed's
    /// baseline; pair it with [`StepConfig::max_speed`] as the seed did.
    ExplicitEuler,
    /// Semi-implicit Euler: velocity first, then position from the new velocity.
    SymplecticEuler,
    /// Velocity Verlet (kick-drift-kick). The damping force in the second half-kick is evaluated with
    /// the half-step velocity, which keeps one force evaluation per substep.
    VelocityVerlet,
    /// Classical fourth-order Runge-Kutta on positions and velocities (4 force evaluations).
    Rk4,
    /// Backward Euler linearised once per substep (Baraff and Witkin 1998), solved matrix-free by
    /// Jacobi-preconditioned conjugate gradient.
    ImplicitEuler,
    /// Extended position-based dynamics with small steps (Macklin et al. 2019): springs are distance
    /// constraints with compliance `1/k`; spring damping `b` becomes XPBD constraint damping.
    Xpbd,
}

impl Integrator {
    /// Every integrator, in a fixed order.
    pub const ALL: [Integrator; 6] = [
        Self::ExplicitEuler,
        Self::SymplecticEuler,
        Self::VelocityVerlet,
        Self::Rk4,
        Self::ImplicitEuler,
        Self::Xpbd,
    ];

    /// Short stable name (used in files and reports).
    pub const fn name(self) -> &'static str {
        match self {
            Self::ExplicitEuler => "explicit_euler",
            Self::SymplecticEuler => "symplectic_euler",
            Self::VelocityVerlet => "velocity_verlet",
            Self::Rk4 => "rk4",
            Self::ImplicitEuler => "implicit_euler",
            Self::Xpbd => "xpbd",
        }
    }

    /// Force evaluations per substep (a rough cost model; implicit adds CG iterations).
    pub const fn evaluations_per_substep(self) -> u32 {
        match self {
            Self::Rk4 => 4,
            _ => 1,
        }
    }
}

impl fmt::Display for Integrator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Everything a step needs besides the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepConfig {
    /// The scheme.
    pub integrator: Integrator,
    /// Time advanced by one [`Stepper::step`] call, in seconds (0 < dt <= 1).
    pub dt: f32,
    /// Each step is split into this many equal substeps (>= 1).
    pub substeps: u32,
    /// Gravity and drag.
    pub environment: Environment,
    /// After each substep, free particles faster than this (m/s) are slowed to it. The seed used this
    /// with explicit Euler; any integrator honours it.
    pub max_speed: Option<f32>,
    /// Most conjugate-gradient iterations per implicit substep (>= 1).
    pub cg_iterations: u32,
    /// Conjugate gradient stops when the residual norm falls below this times the right-hand side's.
    pub cg_tolerance: f32,
    /// Symmetric constraint sweeps (forward, then backward) per XPBD substep (1 to 100).
    pub xpbd_iterations: u32,
    /// A step that leaves any free particle faster than this (m/s) has diverged: it is undone and
    /// reported (see [`Stepper::step`]). Default 1000 m/s.
    pub runaway_speed: f32,
}

impl StepConfig {
    /// Defaults for one integrator: 1 substep, default environment, 50 CG iterations at 1e-4,
    /// 1 XPBD iteration, speed capped at 100 m/s for explicit Euler only.
    pub fn new(integrator: Integrator, dt: f32) -> Self {
        Self {
            integrator,
            dt,
            substeps: 1,
            environment: Environment::default(),
            max_speed: (integrator == Integrator::ExplicitEuler).then_some(100.0),
            cg_iterations: 50,
            cg_tolerance: 1e-4,
            xpbd_iterations: 1,
            runaway_speed: 1000.0,
        }
    }

    /// The recommended game default, chosen from the lab's measurements (docs/lab/report.md).
    pub fn game_default() -> Self {
        Self {
            substeps: 8,
            ..Self::new(Integrator::Xpbd, 1.0 / 60.0)
        }
    }

    /// Rejects absurd time steps and counts, and NaN or negative parameters.
    pub fn validate(&self) -> Result<(), PhysicsError> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 1.0) {
            return Err(PhysicsError::InvalidParameter {
                name: "dt",
                value: self.dt.into(),
                expected: "finite, > 0 and <= 1 second",
            });
        }
        let count = |name, v: u32, max: u32, expected| {
            if (1..=max).contains(&v) {
                Ok(())
            } else {
                Err(PhysicsError::InvalidParameter {
                    name,
                    value: v.into(),
                    expected,
                })
            }
        };
        count(
            "substeps",
            self.substeps,
            MAX_SUBSTEPS,
            "between 1 and 1000",
        )?;
        count(
            "cg_iterations",
            self.cg_iterations,
            1000,
            "between 1 and 1000",
        )?;
        count(
            "xpbd_iterations",
            self.xpbd_iterations,
            100,
            "between 1 and 100",
        )?;
        non_negative("cg_tolerance", self.cg_tolerance)?;
        positive("runaway_speed", self.runaway_speed)?;
        // Drag acts on velocity like a damper: explicit schemes overshoot once c h > 1; XPBD and
        // implicit Euler apply it implicitly and take any rate up to the cap.
        let drag_limit = if matches!(
            self.integrator,
            Integrator::Xpbd | Integrator::ImplicitEuler
        ) {
            MAX_AIR_DRAG
        } else {
            MAX_AIR_DRAG.min(1.0 / self.substep_dt())
        };
        if self.environment.air_drag > drag_limit {
            return Err(PhysicsError::InvalidParameter {
                name: "air_drag",
                value: self.environment.air_drag.into(),
                expected: "at most 100 1/s, and at most 1 / substep for explicit integrators",
            });
        }
        if let Some(s) = self.max_speed {
            positive("max_speed", s)?;
        }
        self.environment.validate()
    }

    /// Length of one substep in seconds.
    pub fn substep_dt(&self) -> f32 {
        self.dt / self.substeps as f32
    }
}

/// Most substeps per step: beyond this a step costs seconds, not milliseconds.
pub const MAX_SUBSTEPS: u32 = 1000;

/// Largest air drag rate in 1/s (a particle loses 63 % of its speed in 10 ms).
pub const MAX_AIR_DRAG: f32 = 100.0;

/// Buffers reused by every step; sized on first use and resized only when the mesh's size changes.
#[derive(Debug, Default, Clone)]
pub(crate) struct Scratch {
    particles: usize,
    springs: usize,
    kinds: usize,
    pub(crate) acc: Vec<Vec3>,
    pub(crate) xt: Vec<Vec3>,
    pub(crate) vt: Vec<Vec3>,
    pub(crate) sx: Vec<Vec3>,
    pub(crate) sv: Vec<Vec3>,
    pub(crate) mass: Vec<f32>,
    pub(crate) diag: Vec<f32>,
    pub(crate) rhs: Vec<Vec3>,
    pub(crate) dv: Vec<Vec3>,
    pub(crate) r: Vec<Vec3>,
    pub(crate) z: Vec<Vec3>,
    pub(crate) p: Vec<Vec3>,
    pub(crate) q: Vec<Vec3>,
    pub(crate) dir: Vec<Vec3>,
    pub(crate) coef: Vec<[f32; 3]>,
    pub(crate) lambda: Vec<f32>,
    /// XPBD: position and substep displacement of each particle as SIMD-width vectors.
    pub(crate) xd: Vec<[Vec3A; 2]>,
    /// XPBD: the solve order, its batches packed for the current step, and their multipliers.
    pub(crate) layout: xpbd::Layout,
    pub(crate) batches: Vec<xpbd::Batch>,
    pub(crate) lambda4: Vec<wide::f32x4>,
    /// XPBD self-collision: the particle hash and this substep's touching pairs.
    pub(crate) pairs: crate::physics::self_collision::Pairs,
    /// XPBD: per kind, compliance, damping and one-sidedness for this step (None: inactive).
    pub(crate) kind_consts: Vec<Option<(f32, f32, bool)>>,
    /// Positions before the step, restored when it diverges.
    pub(crate) good: Vec<Vec3>,
}

impl Scratch {
    /// Sizes the buffers; returns true when the mesh's shape changed (so it must be re-validated).
    fn ensure(&mut self, n: usize, m: usize, k: usize) -> bool {
        if self.particles == n && self.springs == m && self.kinds == k && !self.acc.is_empty() {
            return false;
        }
        for v in [
            &mut self.acc,
            &mut self.xt,
            &mut self.vt,
            &mut self.sx,
            &mut self.sv,
            &mut self.rhs,
            &mut self.dv,
            &mut self.r,
            &mut self.z,
            &mut self.p,
            &mut self.q,
        ] {
            v.resize(n, Vec3::ZERO);
        }
        self.mass.resize(n, 0.0);
        self.diag.resize(n, 0.0);
        self.dir.resize(m, Vec3::ZERO);
        self.coef.resize(m, [0.0; 3]);
        self.lambda.resize(m, 0.0);
        self.kind_consts.reserve(k);
        (self.particles, self.springs, self.kinds) = (n, m, k);
        true
    }
}

/// Advances spring meshes in time with one configured integrator.
///
/// ```
/// use wobble::physics::{build_cloth, ClothDesc, Integrator, StepConfig, Stepper};
/// let mut cloth = build_cloth(&ClothDesc { pinned: vec![(0, 0)], ..ClothDesc::default() })?;
/// let mut stepper = Stepper::new(StepConfig { substeps: 4, ..StepConfig::new(Integrator::Xpbd, 1.0 / 60.0) })?;
/// for _ in 0..60 {
///     stepper.step(&mut cloth.mesh)?;
/// }
/// # Ok::<(), wobble::physics::PhysicsError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Stepper {
    config: StepConfig,
    scratch: Scratch,
    cg_iterations_used: u32,
    /// XPBD's packed springs must be rebuilt (set by `prepare` and `set_config`).
    pack_stale: bool,
}

impl Stepper {
    /// A stepper with a validated configuration (buffers are allocated by the first step).
    pub fn new(config: StepConfig) -> Result<Self, PhysicsError> {
        config.validate()?;
        Ok(Self {
            config,
            scratch: Scratch::default(),
            cg_iterations_used: 0,
            pack_stale: true,
        })
    }

    /// The configuration in use.
    pub fn config(&self) -> &StepConfig {
        &self.config
    }

    /// Switches configuration (integrator, dt, ...) keeping the buffers.
    pub fn set_config(&mut self, config: StepConfig) -> Result<(), PhysicsError> {
        config.validate()?;
        self.config = config;
        self.pack_stale = true;
        Ok(())
    }

    /// Conjugate-gradient iterations summed over the last step's substeps (implicit Euler only).
    pub fn cg_iterations_used(&self) -> u32 {
        self.cg_iterations_used
    }

    /// Advances `mesh` by `dt`: `substeps` times, evaluate the spring forces once from the start of
    /// the substep, integrate, then apply the seed's clamp (kinds with a tolerance) and the speed cap.
    ///
    /// Checked: the kinds and inverse masses are validated every step (fields edited by hand are
    /// caught), an explicit integrator whose damping is unstable at this substep is refused before
    /// it moves anything, and a step that ends with a non-finite state or a particle faster than
    /// [`StepConfig::runaway_speed`] is undone: the mesh gets back its positions from before the
    /// step, at rest, and the error names the particle.
    pub fn step(&mut self, mesh: &mut SpringMesh) -> Result<(), PhysicsError> {
        self.prepare(mesh)?;
        self.scratch.good.clear();
        self.scratch.good.extend_from_slice(&mesh.particles.pos);
        self.advance(mesh);
        if let Err(e) = check_state(mesh, self.config.runaway_speed) {
            let p = &mut mesh.particles;
            p.pos.copy_from_slice(&self.scratch.good);
            p.vel.fill(Vec3::ZERO);
            return Err(e);
        }
        Ok(())
    }

    /// Validates what a step reads: array lengths, the springs' references when the shape changed,
    /// every kind and every inverse mass, and the explicit integrators' damping bound.
    pub(crate) fn prepare(&mut self, mesh: &SpringMesh) -> Result<(), PhysicsError> {
        self.pack_stale = true;
        // Positions may have been moved between steps (a restore, an edit): search afresh.
        self.scratch.pairs.invalidate();
        let n = mesh.particles.len();
        let p = &mesh.particles;
        if p.vel.len() != n || p.force.len() != n || p.inv_mass.len() != n {
            return Err(PhysicsError::InconsistentMesh {
                what: "particle pos/vel/force/inv_mass",
            });
        }
        if mesh.springs.rest.len() != mesh.springs.ends.len()
            || mesh.springs.kind.len() != mesh.springs.ends.len()
        {
            return Err(PhysicsError::InconsistentMesh {
                what: "spring ends/rest/kind",
            });
        }
        if self.scratch.ensure(n, mesh.springs.len(), mesh.kinds.len()) {
            if let Err(e) = mesh.validate() {
                // Forget the sizes so the next call checks again.
                self.scratch.particles = usize::MAX;
                return Err(e);
            }
            xpbd::layout(mesh, &mut self.scratch);
        }
        for k in &mesh.kinds {
            k.validate()?;
        }
        tether::validate(&mesh.tethers, n)?;
        if let Some(sc) = &mesh.self_collision {
            sc.validate(n)?;
            if self.config.integrator != Integrator::Xpbd {
                return Err(PhysicsError::InvalidParameter {
                    name: "self_collision",
                    value: f64::from(sc.thickness),
                    expected: "the XPBD integrator (self-collision is solved inside its sweeps)",
                });
            }
        }
        let max_w = 1.0 / MIN_MASS;
        if let Some(particle) = p
            .inv_mass
            .iter()
            .position(|w| !(w.is_finite() && (0.0..=max_w).contains(w)))
        {
            return Err(PhysicsError::InvalidParticle {
                particle: particle as u32,
                what: "inverse mass is negative, not finite or above 1e6 (a mass below 1e-6 kg)",
            });
        }
        if let Some(particle) = p.first_non_finite() {
            return Err(PhysicsError::InvalidParticle {
                particle: particle as u32,
                what: "position or velocity is NaN or infinite before the step",
            });
        }
        check_explicit_damping(mesh, &self.config, &mut self.scratch.diag)
    }

    /// The step itself, after [`Self::prepare`] (the world prepares once per frame and advances
    /// once per substep, so what `prepare` checked and packed is reused); the world checks the
    /// result once per frame.
    pub(crate) fn advance(&mut self, mesh: &mut SpringMesh) {
        let h = self.config.substep_dt();
        let clamp = mesh.kinds.iter().any(|k| k.tolerance.is_some());
        self.cg_iterations_used = 0;
        if self.config.integrator == Integrator::VelocityVerlet {
            verlet::prime(mesh, &self.config, &mut self.scratch);
        }
        if self.config.integrator == Integrator::Xpbd && self.pack_stale {
            xpbd::pack(mesh, &mut self.scratch, h);
            self.pack_stale = false;
        }
        for _ in 0..self.config.substeps {
            match self.config.integrator {
                Integrator::ExplicitEuler => explicit_euler::substep(mesh, &self.config, h),
                Integrator::SymplecticEuler => symplectic_euler::substep(mesh, &self.config, h),
                Integrator::VelocityVerlet => {
                    verlet::substep(mesh, &self.config, &mut self.scratch, h)
                }
                Integrator::Rk4 => rk4::substep(mesh, &self.config, &mut self.scratch, h),
                Integrator::ImplicitEuler => {
                    self.cg_iterations_used +=
                        implicit_euler::substep(mesh, &self.config, &mut self.scratch, h);
                }
                Integrator::Xpbd => xpbd::substep(mesh, &self.config, &mut self.scratch, h),
            }
            finish_substep(mesh, &self.config, clamp);
        }
    }
}

/// The world's XPBD substep in phases, so that contacts between bodies are solved between the
/// sweeps (one substep; the stepper's own `substeps` is 1 in a world).
impl Stepper {
    /// Whether this stepper solves XPBD (then the world drives the phases below).
    pub(crate) fn is_xpbd(&self) -> bool {
        self.config.integrator == Integrator::Xpbd
    }

    /// Packs the springs if needed and predicts the substep.
    pub(crate) fn xpbd_begin(&mut self, mesh: &mut SpringMesh) {
        let h = self.config.substep_dt();
        self.cg_iterations_used = 0;
        if self.pack_stale {
            xpbd::pack(mesh, &mut self.scratch, h);
            self.pack_stale = false;
        }
        xpbd::begin(mesh, &self.config, &mut self.scratch, h);
    }

    /// One sweep over the springs.
    pub(crate) fn xpbd_sweep(&mut self, forward: bool) {
        xpbd::sweep(&mut self.scratch, forward);
    }

    /// The solve's current positions into `mesh`'s positions, for contacts to read and move.
    pub(crate) fn xpbd_positions_out(&self, mesh: &mut SpringMesh) {
        xpbd::positions_out(&self.scratch.xd, &mut mesh.particles.pos);
    }

    /// Takes back the positions contacts moved (a shift, not a velocity).
    pub(crate) fn xpbd_positions_in(&mut self, mesh: &SpringMesh) {
        xpbd::positions_in(&mut self.scratch.xd, &mesh.particles.pos);
    }

    /// Ends the substep: positions, velocities, speed limits.
    pub(crate) fn xpbd_finish(&mut self, mesh: &mut SpringMesh) {
        let h = self.config.substep_dt();
        xpbd::finish(mesh, &mut self.scratch, h);
        let clamp = mesh.kinds.iter().any(|k| k.tolerance.is_some());
        finish_substep(mesh, &self.config, clamp);
    }
}

/// Explicit integrators apply a particle's spring damping as a force: with inverse mass `w` and
/// damping coefficients summing to `B` over its springs, the velocity along a mode shrinks by
/// `1 - h w B` per substep, which overshoots and grows once `h w B > 2` (a light centre particle
/// with hundreds of damped springs). Refuse such a step instead of letting it pump energy.
/// `sum` is scratch (one per particle).
fn check_explicit_damping(
    mesh: &SpringMesh,
    config: &StepConfig,
    sum: &mut [f32],
) -> Result<(), PhysicsError> {
    if matches!(
        config.integrator,
        Integrator::Xpbd | Integrator::ImplicitEuler
    ) {
        return Ok(());
    }
    if mesh.kinds.iter().all(|k| k.damping == 0.0) {
        return Ok(());
    }
    sum.fill(0.0);
    for (&[a, b], &kind) in mesh.springs.ends.iter().zip(&mesh.springs.kind) {
        let Some(k) = mesh.kinds.get(usize::from(kind)) else {
            continue;
        };
        sum[b as usize] += k.damping;
        if !k.one_sided {
            sum[a as usize] += k.damping;
        }
    }
    let h = config.substep_dt();
    for (i, (&bsum, &w)) in sum.iter().zip(&mesh.particles.inv_mass).enumerate() {
        let factor = h * w * bsum;
        if factor > EXPLICIT_DAMPING_LIMIT {
            return Err(PhysicsError::UnstableDamping {
                particle: i as u32,
                factor,
                integrator: config.integrator.name(),
            });
        }
    }
    Ok(())
}

/// `h w B` above this makes explicit damping alone grow (the stiffness has its own, tighter bound,
/// which the divergence check catches).
pub(crate) const EXPLICIT_DAMPING_LIMIT: f32 = 2.0;

/// A step diverged when any position or velocity is not finite or any free particle moves faster
/// than `runaway_speed`.
pub(crate) fn check_state(mesh: &SpringMesh, runaway_speed: f32) -> Result<(), PhysicsError> {
    let p = &mesh.particles;
    let limit2 = runaway_speed * runaway_speed;
    for (i, (x, v)) in p.pos.iter().zip(&p.vel).enumerate() {
        if !(x.is_finite() && v.is_finite()) {
            return Err(PhysicsError::Diverged {
                particle: i as u32,
                speed: f32::NAN,
            });
        }
        let s2 = v.length_squared();
        if s2 > limit2 && p.inv_mass[i] > 0.0 {
            return Err(PhysicsError::Diverged {
                particle: i as u32,
                speed: s2.sqrt(),
            });
        }
    }
    Ok(())
}

/// Applies the tethers, the seed's clamp and the speed cap after a substep.
fn finish_substep(mesh: &mut SpringMesh, config: &StepConfig, clamp: bool) {
    let p = &mut mesh.particles;
    // XPBD projects its tethers inside the solve, where the velocity follows from the correction.
    if config.integrator != Integrator::Xpbd {
        tether::project_velocity(&mesh.tethers, &mut p.pos, &mut p.vel, &p.inv_mass);
    }
    if clamp {
        clamp_velocities(&mesh.springs, &mesh.kinds, &p.pos, &mut p.vel, &p.inv_mass);
    }
    if let Some(max) = config.max_speed {
        let max2 = max * max;
        for (v, &w) in p.vel.iter_mut().zip(&p.inv_mass) {
            let s2 = v.dot(*v);
            if w > 0.0 && s2 > max2 {
                *v *= max / s2.sqrt();
            }
        }
    }
}

/// Evaluates accelerations at state (`pos`, `vel`): spring forces into `force`, then
/// `a = F w + g - c v` for free particles and 0 for pinned ones.
#[allow(
    clippy::too_many_arguments,
    reason = "plain slices keep the hot loop borrow-friendly"
)]
pub(crate) fn accelerations(
    springs: &Springs,
    kinds: &[SpringKindParams],
    inv_mass: &[f32],
    env: &Environment,
    pos: &[Vec3],
    vel: &[Vec3],
    force: &mut [Vec3],
    acc: &mut [Vec3],
) {
    accumulate_forces(springs, kinds, pos, vel, force);
    let (g, c) = (env.gravity, env.air_drag);
    for (((a, &f), &v), &w) in acc.iter_mut().zip(force.iter()).zip(vel).zip(inv_mass) {
        *a = if w > 0.0 {
            f * w + (g - v * c)
        } else {
            Vec3::ZERO
        };
    }
}
