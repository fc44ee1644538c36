//! Cloth as a rectangular grid with stretch, shear and bend springs.

use glam::Vec3;

use super::params::{finite, positive};
use super::springs::spring_length;
use super::{ParticleId, PhysicsError, SelfCollision, SpringKind, SpringKindParams, SpringMesh};

/// Plain data describing a cloth grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothDesc {
    /// Particles per row (>= 2).
    pub width: u32,
    /// Rows (>= 2).
    pub height: u32,
    /// Distance between neighbouring particles in metres.
    pub spacing: f32,
    /// Position of particle (0, 0).
    pub origin: Vec3,
    /// Direction of increasing column index (normalised by the builder).
    pub u_axis: Vec3,
    /// Direction of increasing row index (normalised by the builder).
    pub v_axis: Vec3,
    /// Mass of each particle in kg.
    pub particle_mass: f32,
    /// Springs to the 4 neighbours.
    pub stretch: SpringKindParams,
    /// Springs along both diagonals of each cell.
    pub shear: SpringKindParams,
    /// Springs to the particles two apart along rows and columns.
    pub bend: SpringKindParams,
    /// Grid coordinates `(column, row)` of pinned particles.
    pub pinned: Vec<(u32, u32)>,
    /// Tether every particle to its 2 nearest pins at its rest distance (default true): a stiff
    /// hanging cloth then keeps its stretch under 10 % at any resolution instead of sagging further
    /// with every row (measured to 200x200 at k = 1e4 N/m, 1 kg). A cloth heavy for its springs
    /// still stretches between the tether lines as its weight says (20 % on a 0.2 kg, k = 1e3
    /// 24x24 cloth).
    pub tethers: bool,
    /// Self-collision thickness in metres (None, the default: the cloth passes through itself).
    /// About the spacing; XPBD only.
    pub self_collision: Option<f32>,
    /// Fraction of sliding removed where the cloth touches itself, in `[0, 1]`.
    pub self_friction: f32,
}

impl Default for ClothDesc {
    fn default() -> Self {
        Self {
            width: 16,
            height: 16,
            spacing: 0.1,
            origin: Vec3::ZERO,
            u_axis: Vec3::X,
            v_axis: Vec3::Z,
            particle_mass: 0.01,
            stretch: SpringKindParams::new(100.0, 0.05),
            shear: SpringKindParams::new(50.0, 0.05),
            bend: SpringKindParams::new(10.0, 0.01),
            pinned: Vec::new(),
            tethers: true,
            self_collision: None,
            self_friction: 0.3,
        }
    }
}

/// A cloth: its spring mesh and grid shape. Particle `(i, j)` is index `j * width + i`.
#[derive(Debug, Clone, PartialEq)]
pub struct Cloth {
    /// Particles and springs.
    pub mesh: SpringMesh,
    /// Particles per row.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// Kind of the stretch springs.
    pub stretch_kind: SpringKind,
    /// Kind of the shear springs.
    pub shear_kind: SpringKind,
    /// Kind of the bend springs.
    pub bend_kind: SpringKind,
}

impl Cloth {
    /// Particle at column `i`, row `j`.
    pub fn particle(&self, i: u32, j: u32) -> ParticleId {
        ParticleId(j * self.width + i)
    }

    /// Mean and largest relative length error `|l - L0| / L0` of the stretch springs.
    pub fn stretch(&self) -> (f32, f32) {
        let m = &self.mesh;
        let (mut sum, mut count, mut max) = (0.0f64, 0u32, 0.0f32);
        for ((&[a, b], &rest), &kind) in m
            .springs
            .ends
            .iter()
            .zip(&m.springs.rest)
            .zip(&m.springs.kind)
        {
            if kind == self.stretch_kind.0 {
                let s = (spring_length(m.particles.pos[a as usize], m.particles.pos[b as usize])
                    - rest)
                    .abs()
                    / rest;
                sum += f64::from(s);
                count += 1;
                max = max.max(s);
            }
        }
        ((sum / f64::from(count.max(1))) as f32, max)
    }
}

/// Tethers per particle for [`ClothDesc::tethers`]: two pins hold a cloth edge both ways.
const TETHERS_PER_PARTICLE: usize = 2;

/// Builds a cloth grid. Springs are emitted particle by particle in row-major order, so the force loop
/// walks memory nearly sequentially.
pub fn build_cloth(desc: &ClothDesc) -> Result<Cloth, PhysicsError> {
    let (w, h) = (desc.width, desc.height);
    if w < 2 || h < 2 {
        return Err(PhysicsError::ClothTooSmall {
            width: w,
            height: h,
        });
    }
    if u64::from(w) * u64::from(h) >= u64::from(u32::MAX) {
        return Err(PhysicsError::TooManyParticles);
    }
    positive("spacing", desc.spacing)?;
    positive("particle_mass", desc.particle_mass)?;
    for c in desc
        .origin
        .to_array()
        .into_iter()
        .chain(desc.u_axis.to_array())
        .chain(desc.v_axis.to_array())
    {
        finite("cloth axis/origin", c)?;
    }
    let (u, v) = (
        desc.u_axis.normalize_or_zero(),
        desc.v_axis.normalize_or_zero(),
    );
    if u == Vec3::ZERO || v == Vec3::ZERO || u.cross(v).length_squared() < 1e-6 {
        return Err(PhysicsError::InvalidParameter {
            name: "u_axis/v_axis",
            value: f64::from(u.dot(v)),
            expected: "two non-zero, non-parallel directions",
        });
    }

    let mut mesh = SpringMesh::new();
    let stretch_kind = mesh.add_kind(desc.stretch)?;
    let shear_kind = mesh.add_kind(desc.shear)?;
    let bend_kind = mesh.add_kind(desc.bend)?;
    for j in 0..h {
        for i in 0..w {
            let p = desc.origin + u * (i as f32 * desc.spacing) + v * (j as f32 * desc.spacing);
            mesh.add_particle(p, desc.particle_mass)?;
        }
    }
    let id = |i: u32, j: u32| ParticleId(j * w + i);
    for j in 0..h {
        for i in 0..w {
            if i + 1 < w {
                mesh.add_spring(id(i, j), id(i + 1, j), stretch_kind)?;
            }
            if j + 1 < h {
                mesh.add_spring(id(i, j), id(i, j + 1), stretch_kind)?;
            }
            if i + 1 < w && j + 1 < h {
                mesh.add_spring(id(i, j), id(i + 1, j + 1), shear_kind)?;
                mesh.add_spring(id(i + 1, j), id(i, j + 1), shear_kind)?;
            }
            if i + 2 < w {
                mesh.add_spring(id(i, j), id(i + 2, j), bend_kind)?;
            }
            if j + 2 < h {
                mesh.add_spring(id(i, j), id(i, j + 2), bend_kind)?;
            }
        }
    }
    for &(i, j) in &desc.pinned {
        if i >= w || j >= h {
            return Err(PhysicsError::PinOutsideGrid {
                column: i,
                row: j,
                width: w,
                height: h,
            });
        }
        mesh.particles.pin(id(i, j))?;
    }
    if desc.tethers {
        mesh.tether_to_pins(TETHERS_PER_PARTICLE);
    }
    if let Some(thickness) = desc.self_collision {
        let rest = mesh.particles.pos.clone();
        mesh.self_collision = Some(SelfCollision::new(thickness, desc.self_friction, rest)?);
    }
    Ok(Cloth {
        mesh,
        width: w,
        height: h,
        stretch_kind,
        shear_kind,
        bend_kind,
    })
}
