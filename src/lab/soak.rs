//! Soak: a long run of a cloth and a soft body with the game's default settings.

use std::time::Instant;

use super::problems;
use super::LabError;
use crate::physics::{
    build_cloth, build_soft_body, ClothDesc, SoftBodyDesc, SpringMesh, StepConfig, Stepper,
};

/// Outcome of one soak run.
#[derive(Debug, Clone)]
pub(crate) struct SoakResult {
    pub name: &'static str,
    pub steps: u64,
    pub finite: bool,
    pub max_energy: f64,
    pub final_energy: f64,
    pub worst_stretch: f64,
    pub seconds: f64,
}

/// Both soaks (they run on two threads; nothing here is timed for comparison).
#[derive(Debug, Clone)]
pub(crate) struct Soak {
    pub config: StepConfig,
    pub results: Vec<SoakResult>,
}

fn soak(
    name: &'static str,
    mut mesh: SpringMesh,
    config: StepConfig,
    steps: u64,
) -> Result<SoakResult, LabError> {
    let mut stepper = Stepper::new(config)?;
    let env = config.environment;
    let t = Instant::now();
    let mut max_energy = f64::MIN;
    let mut worst = 0.0f64;
    let mut finite = true;
    for i in 0..steps {
        stepper.step(&mut mesh)?;
        if i % 100 == 0 {
            if !mesh.is_finite() {
                finite = false;
                break;
            }
            max_energy = max_energy.max(mesh.energy(&env));
            worst = worst.max(f64::from(mesh.worst_stretch()));
        }
    }
    finite &= mesh.is_finite();
    Ok(SoakResult {
        name,
        steps,
        finite,
        max_energy,
        final_energy: mesh.energy(&env),
        worst_stretch: worst,
        seconds: t.elapsed().as_secs_f64(),
    })
}

/// 10^6 steps (10^4 in quick mode) of an 8 x 8 default cloth pinned at two corners and of a soft
/// cube hanging from its top corners, with [`StepConfig::game_default`].
pub(crate) fn run(quick: bool) -> Result<Soak, LabError> {
    let steps = if quick { 10_000 } else { 1_000_000 };
    let config = StepConfig::game_default();
    let cloth = build_cloth(&ClothDesc {
        width: 8,
        height: 8,
        pinned: vec![(0, 0), (7, 0)],
        ..ClothDesc::default()
    })?
    .mesh;
    let (p, idx) = problems::subdivided_cube(2, 0.5);
    let mut body = build_soft_body(&p, &idx, &SoftBodyDesc::default())?;
    // Hang it from one top vertex so it swings as well as deforms.
    let top = (0..body.mesh.particles.len()).max_by(|&a, &b| {
        let (pa, pb) = (body.mesh.particles.pos[a], body.mesh.particles.pos[b]);
        (pa.y, pa.x, pa.z)
            .partial_cmp(&(pb.y, pb.x, pb.z))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    if let Some(top) = top {
        body.mesh
            .particles
            .pin(crate::physics::ParticleId(top as u32))?;
    }
    let soft = body.mesh;
    let (a, b) = std::thread::scope(|s| {
        let h = s.spawn(|| soak("cloth 8x8", cloth, config, steps));
        let b = soak("soft cube", soft, config, steps);
        (h.join(), b)
    });
    let a = match a {
        Ok(r) => r?,
        Err(_) => {
            return Err(LabError::Physics(
                crate::physics::PhysicsError::InvalidParameter {
                    name: "soak thread",
                    value: 0.0,
                    expected: "to finish without panicking",
                },
            ))
        }
    };
    Ok(Soak {
        config,
        results: vec![a, b?],
    })
}
