//! Mass-spring physics: particles (structure-of-arrays), springs with per-kind parameters, soft-body
//! and cloth builders, six run-time selectable integrators, and a determinism hash.

mod cloth;
mod error;
mod hash;
pub mod integrate;
mod mesh;
mod params;
mod particles;
pub mod quadtree;
mod self_collision;
mod soft_body;
mod springs;
mod tether;
pub mod world;

pub use cloth::{build_cloth, Cloth, ClothDesc};
pub use error::{DegenerateReason, PhysicsError};
pub use hash::{hash_vec3s, reference_hash_run, state_hash, HASH_SEED};
pub use integrate::{Integrator, StepConfig, Stepper};
pub use mesh::SpringMesh;
pub use params::Environment;
pub use particles::{ParticleId, Particles, MAX_MASS, MIN_MASS};
pub use self_collision::SelfCollision;
pub use soft_body::{build_soft_body, SoftBody, SoftBodyDesc, MAX_SCALE, MIN_SCALE};
pub use springs::{accumulate_forces, spring_length, SpringKind, SpringKindParams, Springs};
pub use tether::Tether;
