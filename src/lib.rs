//! Wobble: a soft-body physics game demo.
//!
//! Conventions, everywhere in the crate and its shaders:
//! - Units are metres, seconds and kilograms; angles are radians (scene files say degrees
//!   where they say so in the field name).
//! - Y is up and the world is right-handed; the ground is the x-z plane.
//! - Matrices are column-major (glam and WGSL alike) and named by what they map:
//!   `clip_from_world` takes a world-space point to clip space.
//! - Clip-space depth runs 0..1 with an infinite far plane (needed by shadow volumes).
//! - Colours in scene files are sRGB; everything past loading is linear.
//!
//! Data flows one way: [`scene`] (plain data) -> [`game`] (simulation state) ->
//! [`extract`] (a CPU snapshot of one frame) -> [`render`] (the only module that uses wgpu)
//! -> [`platform`] (browser canvas or native headless capture). [`app`] runs the
//! fixed-timestep loop that ties them together and is shared by every platform.
//! [`model`] loads glTF characters and meshes as plain data beside [`scene`].
//! [`physics`] is the mass-spring core (pure Rust), `lab` (native only) measures its integrators
//! and [`bench`] holds the benchmark problems.

#![warn(missing_docs)]

pub mod app;
pub mod bench;
pub mod extract;
pub mod game;
pub mod model;
// Native only: it writes files and reads the clock.
#[cfg(not(target_arch = "wasm32"))]
pub mod lab;
pub mod physics;
pub mod platform;
pub mod render;
pub mod scene;
