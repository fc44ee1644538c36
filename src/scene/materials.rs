//! The tuning table: every material and body constant the game builds with, its default here,
//! overridable per scene in an optional `materials` section (each field optional).

use serde::Deserialize;

/// How a surface meets others (physics) and shines (rendering).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    default,
    expecting = "a surface object with keys restitution, friction, specular"
)]
pub struct SurfaceDesc {
    /// Bounce, 0..=1.
    pub restitution: f32,
    /// Coulomb friction coefficient, 0..=10.
    pub friction: f32,
    /// Specular strength, 0..=1.
    pub specular: f32,
}

impl SurfaceDesc {
    const fn new(restitution: f32, friction: f32, specular: f32) -> Self {
        Self {
            restitution,
            friction,
            specular,
        }
    }
}

impl Default for SurfaceDesc {
    fn default() -> Self {
        Self::new(0.2, 0.7, 0.2)
    }
}

/// The game's jelly: its surface plus how its soft body is built.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    default,
    expecting = "a jelly material object with keys surface, particle_mass, centre_mass, damping, skin"
)]
pub struct JellyMaterialDesc {
    /// Contact and shine.
    pub surface: SurfaceDesc,
    /// Mass of each surface particle, kg.
    pub particle_mass: f32,
    /// Mass of the centre particle, kg.
    pub centre_mass: f32,
    /// Damping of every spring, N s/m.
    pub damping: f32,
    /// Contact skin around the surface, metres.
    pub skin: f32,
}

impl Default for JellyMaterialDesc {
    fn default() -> Self {
        Self {
            // A little bounce, good grip, glossy.
            surface: SurfaceDesc::new(0.15, 0.6, 0.6),
            particle_mass: 0.05,
            centre_mass: 0.2,
            damping: 0.5,
            skin: 0.02,
        }
    }
}

/// The game's cloth: its surface plus how its sheet is built.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    default,
    expecting = "a cloth material object with keys surface, particle_mass, stretch_damping, shear_damping, bend_damping, thickness"
)]
pub struct ClothMaterialDesc {
    /// Contact and shine.
    pub surface: SurfaceDesc,
    /// Mass of each particle, kg.
    pub particle_mass: f32,
    /// Damping of the stretch, shear and bend springs, N s/m.
    pub stretch_damping: f32,
    /// See `stretch_damping`.
    pub shear_damping: f32,
    /// See `stretch_damping`.
    pub bend_damping: f32,
    /// Half thickness of the sheet for contacts, metres.
    pub thickness: f32,
}

impl Default for ClothMaterialDesc {
    fn default() -> Self {
        Self {
            // No bounce, clings, matte.
            surface: SurfaceDesc::new(0.0, 0.8, 0.25),
            particle_mass: 0.01,
            stretch_damping: 0.05,
            shear_damping: 0.05,
            bend_damping: 0.01,
            thickness: 0.015,
        }
    }
}

/// Every tuning constant of a scene.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    default,
    expecting = "a materials object with keys ground, boxes, spheres, balls, thrown, player, jelly, cloth, air_drag"
)]
pub struct MaterialsDesc {
    /// The ground plane or terrain.
    pub ground: SurfaceDesc,
    /// Static boxes.
    pub boxes: SurfaceDesc,
    /// Static spheres (and how every sphere shines).
    pub spheres: SurfaceDesc,
    /// Spheres with a velocity: their friction (their restitution is the sphere's own field;
    /// they shine like `spheres`).
    pub balls: SurfaceDesc,
    /// Balls the player throws.
    pub thrown: SurfaceDesc,
    /// The player's capsule.
    pub player: SurfaceDesc,
    /// Jellies (and the dropper's cubes).
    pub jelly: JellyMaterialDesc,
    /// Cloths.
    pub cloth: ClothMaterialDesc,
    /// Air drag on every particle, 1/s.
    pub air_drag: f32,
}

impl Default for MaterialsDesc {
    fn default() -> Self {
        Self {
            ground: SurfaceDesc::new(0.2, 0.7, 0.05),
            boxes: SurfaceDesc::new(0.2, 0.7, 0.2),
            spheres: SurfaceDesc::new(0.2, 0.7, 0.5),
            balls: SurfaceDesc::new(0.2, 0.4, 0.5),
            thrown: SurfaceDesc::new(0.4, 0.4, 0.5),
            player: SurfaceDesc::new(0.0, 0.8, 0.3),
            jelly: JellyMaterialDesc::default(),
            cloth: ClothMaterialDesc::default(),
            air_drag: 0.05,
        }
    }
}
