//! Bit-exact state hashing, to prove runs identical across machines (native and wasm32).

use glam::Vec3;

use super::{
    build_cloth, build_soft_body, ClothDesc, Integrator, Particles, SoftBodyDesc, SpringKindParams,
    StepConfig, Stepper,
};

const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
const FNV_PRIME: u64 = 0x0000_0100_0000_01b3;

fn fnv_bytes(mut h: u64, bytes: &[u8]) -> u64 {
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(FNV_PRIME);
    }
    h
}

/// Starting value of [`hash_vec3s`] chains.
pub const HASH_SEED: u64 = FNV_OFFSET;

/// Continues FNV-1a hash `h` over the little-endian bit patterns of `values`.
pub fn hash_vec3s<'a>(mut h: u64, values: impl IntoIterator<Item = &'a Vec3>) -> u64 {
    for v in values {
        for c in v.to_array() {
            h = fnv_bytes(h, &c.to_bits().to_le_bytes());
        }
    }
    h
}

/// FNV-1a (64-bit) over the little-endian bit patterns of every position, then every velocity.
pub fn state_hash(particles: &Particles) -> u64 {
    hash_vec3s(FNV_OFFSET, particles.pos.iter().chain(&particles.vel))
}

/// Runs a fixed scenario (an 8 x 8 cloth pinned at two corners and a cube soft body, both under
/// gravity with drag and the seed's clamp on some springs) for `steps` steps with every integrator
/// in turn, and combines the state hashes. Equal results on two machines mean bit-identical physics.
/// Returns 0 only if the scenario cannot be built, which would be a bug.
pub fn reference_hash_run(steps: u32) -> u64 {
    let mut h = FNV_OFFSET;
    for integrator in Integrator::ALL {
        let cloth = build_cloth(&ClothDesc {
            width: 8,
            height: 8,
            pinned: vec![(0, 0), (7, 0)],
            stretch: SpringKindParams::new(200.0, 0.05).with_tolerance(0.2),
            ..ClothDesc::default()
        });
        let (p, idx) = crate::scene::shapes::unit_box();
        let body = build_soft_body(
            &p,
            &idx,
            &SoftBodyDesc {
                // A 1 m cube.
                scale: 0.5,
                translation: Vec3::new(0.0, 1.0, 0.0),
                ..SoftBodyDesc::default()
            },
        );
        let config = StepConfig {
            substeps: 2,
            environment: super::Environment {
                air_drag: 0.1,
                ..super::Environment::default()
            },
            ..StepConfig::new(integrator, 1.0 / 120.0)
        };
        let (Ok(mut cloth), Ok(mut body), Ok(mut stepper)) = (cloth, body, Stepper::new(config))
        else {
            return 0;
        };
        if let Some(v) = body.mesh.particles.vel.first_mut() {
            *v = Vec3::new(0.5, 0.0, -0.25); // some motion besides the fall
        }
        for _ in 0..steps {
            if stepper.step(&mut cloth.mesh).is_err() || stepper.step(&mut body.mesh).is_err() {
                return 0;
            }
        }
        h = fnv_bytes(h, &state_hash(&cloth.mesh.particles).to_le_bytes());
        h = fnv_bytes(h, &state_hash(&body.mesh.particles).to_le_bytes());
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_sees_single_bit_changes() {
        let mut p = Particles::new();
        p.push(Vec3::ONE, 1.0).unwrap();
        let h0 = state_hash(&p);
        p.vel[0].x = f32::from_bits(1);
        assert_ne!(h0, state_hash(&p));
    }

    #[test]
    fn reference_run_depends_on_its_steps() {
        // Repeatability across processes is tests/physics_integrators.rs's.
        assert_ne!(reference_hash_run(20), reference_hash_run(21));
        assert_ne!(reference_hash_run(20), 0);
    }
}
