//! The scene file format. Every field is plain data; `load` validates it.

use super::play::{CameraMode, PlayerDesc, SpringDesc};
use serde::Deserialize;

/// A whole scene: what the page and the screenshot tool build a world from.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a scene object with keys name, camera, sun, point_lights, ambient, sky, ground, world, boxes, spheres, jellies, cloths, dropper, player, characters, materials"
)]
pub struct SceneDesc {
    /// Short name, shown in stats and used by `--scene`.
    pub name: String,
    /// Where the camera starts.
    pub camera: CameraDesc,
    /// The directional light.
    pub sun: SunDesc,
    /// Point lights (each casts shadows).
    #[serde(default)]
    pub point_lights: Vec<PointLightDesc>,
    /// Hemisphere ambient light.
    pub ambient: AmbientDesc,
    /// The sky's gradient and the distance fog; without it, the sky fades from the ambient
    /// sky colour overhead to a paler horizon and there is no fog.
    #[serde(default)]
    pub sky: Option<SkyDesc>,
    /// The ground plane.
    pub ground: GroundDesc,
    /// Simulation settings.
    #[serde(default)]
    pub world: WorldDesc,
    /// Boxes: static props (walls, crates).
    #[serde(default)]
    pub boxes: Vec<BoxDesc>,
    /// Spheres: static, or dynamic when they have a velocity.
    #[serde(default)]
    pub spheres: Vec<SphereDesc>,
    /// Soft bodies.
    #[serde(default)]
    pub jellies: Vec<JellyDesc>,
    /// Cloth sheets.
    #[serde(default)]
    pub cloths: Vec<ClothSheetDesc>,
    /// Where the page's "drop jellies" button (key J) drops more jelly cubes, if anywhere.
    #[serde(default)]
    pub dropper: Option<DropperDesc>,
    /// The player, if the scene can be played.
    #[serde(default)]
    pub player: Option<PlayerDesc>,
    /// Animated characters (glTF models) standing or walking in the scene.
    #[serde(default)]
    pub characters: Vec<CharacterDesc>,
    /// Material and body constants (friction, masses, damping, shine); each defaults to the
    /// game's own value.
    #[serde(default)]
    pub materials: super::MaterialsDesc,
    /// The model files the scene names (not built-in ones), loaded with it.
    #[serde(skip)]
    pub models: super::SceneModels,
    /// Where it was read from (a built-in name, a file or a URL), for the errors of what is
    /// built from it.
    #[serde(skip)]
    pub source: String,
}

/// An animated character: a model playing one of its clips where it stands, or walking a
/// looping path on a capsule of its own (then its clips follow its speed).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a character object with keys model, position, yaw_degrees, clip, time, speed, path, walk_speed"
)]
pub struct CharacterDesc {
    /// A built-in model (`character`) or a glTF file's path, relative to the scene file.
    pub model: String,
    /// Where its feet stand (x, y, z), metres.
    pub position: [f32; 3],
    /// Facing, degrees about +y (0 faces +z).
    #[serde(default)]
    pub yaw_degrees: f32,
    /// The clip it plays standing (the character's: `idle`, `walk`, `run`, `jump`); a walking
    /// character (with a `path`) blends idle, walk and run itself.
    #[serde(default)]
    pub clip: Option<String>,
    /// Where in the clip it starts, seconds.
    #[serde(default)]
    pub time: f32,
    /// Playback rate, 0..=10 (0 holds the pose).
    #[serde(default = "one")]
    pub speed: f32,
    /// Waypoints (x, z) it walks to in turn, looping back to the first; empty: it stands.
    #[serde(default, deserialize_with = "waypoints")]
    pub path: Vec<[f32; 2]>,
    /// Walking speed along the path, m/s.
    #[serde(default = "stroll")]
    pub walk_speed: f32,
}

/// `[x, z]` pairs, with an error that says so for anything else (`[x, y, z]` is the usual slip:
/// walkers keep to the ground, so a waypoint has no height).
fn waypoints<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f32; 2]>, D::Error> {
    struct Waypoint([f32; 2]);
    impl<'de> Deserialize<'de> for Waypoint {
        fn deserialize<E: serde::Deserializer<'de>>(d: E) -> Result<Self, E::Error> {
            let numbers = Vec::<f32>::deserialize(d)?;
            match numbers[..] {
                [x, z] => Ok(Waypoint([x, z])),
                _ => Err(serde::de::Error::custom(format!(
                    "has {} numbers; a waypoint is [x, z] on the ground (walkers keep to it: no y)",
                    numbers.len()
                ))),
            }
        }
    }
    let points = Vec::<Waypoint>::deserialize(d)?;
    Ok(points.into_iter().map(|w| w.0).collect())
}

fn stroll() -> f32 {
    1.3
}

fn one() -> f32 {
    1.0
}

/// A square area over which more of the game's 0.5 m jelly cubes are dropped in layers, on
/// demand: the first layer 0.6 m above the highest particle of any jelly already there.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a dropper object with keys centre, half_width, count, max_cubes, initial"
)]
pub struct DropperDesc {
    /// Centre of the area (x, z), metres.
    pub centre: [f32; 2],
    /// Half width of the area, metres (at least 0.5).
    pub half_width: f32,
    /// Cubes per drop (1..=200).
    #[serde(deserialize_with = "super::whole::one")]
    pub count: u32,
    /// Most dropped cubes the scene accepts in all (1..=2000); a drop past it adds none.
    #[serde(deserialize_with = "super::whole::one")]
    pub max_cubes: u32,
    /// Cubes dropped when the scene starts (0..=max_cubes).
    #[serde(default, deserialize_with = "super::whole::one")]
    pub initial: u32,
}

/// The shape a jelly is built from.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum JellyShape {
    /// A cube exported with split faces (welded by the builder).
    Cube,
    /// A geodesic ball.
    Ball,
}

/// How a deforming body's normals are made each frame.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NormalMode {
    /// Flat: each triangle's normal, computed in the vertex shader.
    #[default]
    Face,
    /// Smooth with a crease angle, on the CPU from a precomputed adjacency.
    Smooth,
    /// The seed's sphere approximation in the shader: position minus centre, with a per-vertex
    /// sign for concave parts found by ray casts at load.
    Sphere,
}

/// A soft body built from a triangle mesh (seed, Appendix A).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a jelly object with keys shape, mesh, node, open, centre, size, color, normals, crease_degrees, stiffness, velocity"
)]
pub struct JellyDesc {
    /// Cube or ball (or a `mesh` instead).
    #[serde(default)]
    pub shape: Option<JellyShape>,
    /// A glTF model's mesh instead of a shape: a built-in model (`jelly`) or a file's path,
    /// relative to the scene file. Its seams are welded; it must be closed unless `open`.
    #[serde(default)]
    pub mesh: Option<String>,
    /// Which of the model's meshes: a mesh's or a node's name (default the first mesh).
    #[serde(default)]
    pub node: Option<String>,
    /// Build the mesh even when it is open or not manifold (it holds its shape less well).
    #[serde(default)]
    pub open: bool,
    /// Centre, metres.
    pub centre: [f32; 3],
    /// Edge length (cube), diameter (ball) or the mesh's largest extent, metres.
    pub size: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// How normals are computed.
    #[serde(default)]
    pub normals: NormalMode,
    /// Smooth normals: edges sharper than this angle stay creased, degrees (180 = all smooth).
    #[serde(default = "default_crease")]
    pub crease_degrees: f32,
    /// Surface spring stiffness, N/m (volume springs get half).
    #[serde(default = "default_jelly_stiffness")]
    pub stiffness: f32,
    /// Initial velocity, m/s.
    #[serde(default)]
    pub velocity: [f32; 3],
}

fn default_crease() -> f32 {
    60.0
}

fn default_jelly_stiffness() -> f32 {
    400.0
}

fn default_cloth_stiffness() -> f32 {
    200.0
}

/// A rectangular cloth: a grid of particles `spacing` apart along two axes from `origin`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a cloth sheet object with keys origin, u_axis, v_axis, spacing, resolution, pinned, tethers, stiffness, color, normals"
)]
pub struct ClothSheetDesc {
    /// Corner at grid (0, 0), metres.
    pub origin: [f32; 3],
    /// Direction of the columns.
    pub u_axis: [f32; 3],
    /// Direction of the rows.
    pub v_axis: [f32; 3],
    /// Distance between neighbouring particles, metres.
    pub spacing: f32,
    /// Particles along u and v (2..=128).
    #[serde(deserialize_with = "super::whole::pair")]
    pub resolution: [u32; 2],
    /// Pinned particles as (column, row).
    #[serde(default, deserialize_with = "super::whole::pairs")]
    pub pinned: Vec<[u32; 2]>,
    /// Tether every particle to its two nearest pins at its rest distance, so the sheet hangs
    /// without stretching at any resolution (default false: the scene cloth's springs are soft and
    /// meant to stretch and drape).
    #[serde(default)]
    pub tethers: bool,
    /// Stretch spring constant, N/m (shear springs get 0.3 of it, bend 0.02 of it): the default drapes;
    /// a trampoline wants thousands.
    #[serde(default = "default_cloth_stiffness")]
    pub stiffness: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// How normals are computed (smooth uses the grid directly).
    #[serde(default)]
    pub normals: NormalMode,
}

/// A look-at camera.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a camera object with keys eye, target, fov_y_degrees, near, mode, spring"
)]
pub struct CameraDesc {
    /// Eye position, metres.
    pub eye: [f32; 3],
    /// Point looked at, metres.
    pub target: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Near plane distance, metres (the far plane is at infinity).
    #[serde(default = "default_near")]
    pub near: f32,
    /// `orbit` or `spring`; when absent, `spring` if the scene has a player, else `orbit`.
    #[serde(default)]
    pub mode: Option<CameraMode>,
    /// The spring camera's parameters.
    #[serde(default)]
    pub spring: SpringDesc,
}

fn default_near() -> f32 {
    0.1
}

/// A directional light.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a sun object with keys direction, color, intensity"
)]
pub struct SunDesc {
    /// Direction the light travels (from the sun towards the ground).
    pub direction: [f32; 3],
    /// sRGB colour.
    pub color: [f32; 3],
    /// Multiplier on the colour.
    pub intensity: f32,
}

/// A point light with a finite reach.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a point light object with keys position, color, intensity, range"
)]
pub struct PointLightDesc {
    /// Position, metres.
    pub position: [f32; 3],
    /// sRGB colour.
    pub color: [f32; 3],
    /// Radiance at 1 m (falls off with the inverse square).
    pub intensity: f32,
    /// Beyond this distance the light is cut off smoothly, metres.
    pub range: f32,
}

/// Hemisphere ambient: sky colour from above, ground colour from below.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "an ambient object with keys sky, ground, intensity"
)]
pub struct AmbientDesc {
    /// sRGB colour of light from the sky (also the background).
    pub sky: [f32; 3],
    /// sRGB colour of light bounced off the ground.
    pub ground: [f32; 3],
    /// Multiplier on both.
    pub intensity: f32,
}

/// The background sky and the fog that fades distant surfaces into its horizon.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a sky object with keys zenith, horizon, fog_density"
)]
pub struct SkyDesc {
    /// sRGB colour seen straight up.
    pub zenith: [f32; 3],
    /// sRGB colour seen at the horizon (also the fog's colour).
    pub horizon: [f32; 3],
    /// Fog per metre: a surface d metres away keeps exp(-fog_density * d) of its own light.
    #[serde(default)]
    pub fog_density: f32,
}

/// A square checkered ground plane at y = 0.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a ground object with keys half_size, color, tile, terrain"
)]
pub struct GroundDesc {
    /// Half the side length, metres.
    pub half_size: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// Checker tile size, metres (0 = plain).
    #[serde(default)]
    pub tile: f32,
    /// Rolling terrain over the same square instead of a flat plane.
    #[serde(default)]
    pub terrain: Option<TerrainDesc>,
}

/// Heightfield terrain: smooth hills (or dips) summed over the ground square.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a terrain object with keys resolution, hills"
)]
pub struct TerrainDesc {
    /// Height samples along each side (2..=257).
    #[serde(deserialize_with = "super::whole::one")]
    pub resolution: u32,
    /// The bumps; the terrain is flat at y = 0 away from them.
    #[serde(default)]
    pub hills: Vec<HillDesc>,
}

/// One smooth bump: `height * (1 - (d / radius)^2)^2` within `radius` of `centre`.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a hill object with keys centre, radius, height"
)]
pub struct HillDesc {
    /// (x, z) of the top, metres.
    pub centre: [f32; 2],
    /// Reach, metres.
    pub radius: f32,
    /// Height at the centre, metres (negative for a dip).
    pub height: f32,
}

/// Simulation settings of a scene.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a world object with keys gravity, fixed_dt"
)]
pub struct WorldDesc {
    /// Gravity, m/s^2.
    pub gravity: [f32; 3],
    /// Fixed simulation step, seconds.
    pub fixed_dt: f32,
}

impl Default for WorldDesc {
    fn default() -> Self {
        Self {
            gravity: [0.0, -9.81, 0.0],
            fixed_dt: 1.0 / 120.0,
        }
    }
}

/// An oriented box.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a box object with keys centre, half_extents, yaw_degrees, pitch_degrees, color, casts_shadow"
)]
pub struct BoxDesc {
    /// Centre, metres.
    pub centre: [f32; 3],
    /// Half extents along the box's own axes, metres.
    pub half_extents: [f32; 3],
    /// Rotation about +Y, degrees.
    #[serde(default)]
    pub yaw_degrees: f32,
    /// Then a tilt about the box's own x axis, degrees: positive lifts its +z end (a ramp).
    #[serde(default)]
    pub pitch_degrees: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// Whether it casts a shadow.
    #[serde(default = "default_true")]
    pub casts_shadow: bool,
}

impl BoxDesc {
    /// The box's orientation: the yaw, then the tilt (as `Quat::from_rotation_y` and `_x`, with
    /// libm's sine and cosine so native and wasm colliders agree to the bit; std's call the
    /// platform's, which differ in the last bit for about 2 % of angles).
    pub fn rotation(&self) -> glam::Quat {
        let half = |degrees: f32| {
            let a = 0.5 * degrees.to_radians();
            (libm::sinf(a), libm::cosf(a))
        };
        let ((sy, cy), (sx, cx)) = (half(self.yaw_degrees), half(-self.pitch_degrees));
        glam::Quat::from_xyzw(0.0, sy, 0.0, cy) * glam::Quat::from_xyzw(sx, 0.0, 0.0, cx)
    }

    /// Places the unit box (±1, [`crate::scene::shapes::unit_box`]): scale by the half
    /// extents, rotate, move to the centre. The collider, the drawn cube and the tests all use
    /// this one transform.
    pub fn world_from_local(&self) -> glam::Mat4 {
        glam::Mat4::from_scale_rotation_translation(
            glam::Vec3::from_array(self.half_extents),
            self.rotation(),
            glam::Vec3::from_array(self.centre),
        )
    }
}

fn default_true() -> bool {
    true
}

/// A sphere; with a velocity it is a dynamic ball that bounces on the ground.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(
    deny_unknown_fields,
    expecting = "a sphere object with keys centre, radius, color, velocity, restitution, mass, casts_shadow"
)]
pub struct SphereDesc {
    /// Centre, metres.
    pub centre: [f32; 3],
    /// Radius, metres.
    pub radius: f32,
    /// sRGB colour.
    pub color: [f32; 3],
    /// Initial velocity, m/s; absent means static.
    #[serde(default)]
    pub velocity: Option<[f32; 3]>,
    /// Bounce: 0 = dead, 1 = perfectly elastic.
    #[serde(default = "default_restitution")]
    pub restitution: f32,
    /// Mass of a dynamic ball, kg.
    #[serde(default = "default_ball_mass")]
    pub mass: f32,
    /// Whether it casts a shadow.
    #[serde(default = "default_true")]
    pub casts_shadow: bool,
}

fn default_restitution() -> f32 {
    0.6
}

fn default_ball_mass() -> f32 {
    1.0
}
