//! Parsing and validating scene files.

use super::builtin::{builtin_scene_text, BUILTIN_SCENES};
use super::{limits, SceneDesc, SceneError};

/// Loads a scene by built-in name, or from a `.json` file path.
pub fn load_scene(name_or_path: &str) -> Result<SceneDesc, SceneError> {
    if let Some(text) = builtin_scene_text(name_or_path) {
        return parse_scene(name_or_path, text);
    }
    if name_or_path.ends_with(".json") {
        let io = |e: std::io::Error| SceneError::Io {
            source_name: name_or_path.to_owned(),
            message: e.to_string(),
        };
        // Read at most one byte past the limit, so a pipe or /dev/zero is refused, not read.
        let mut bytes = Vec::new();
        let file = std::fs::File::open(name_or_path).map_err(io)?;
        std::io::Read::read_to_end(
            &mut std::io::Read::take(file, limits::MAX_SCENE_BYTES as u64 + 1),
            &mut bytes,
        )
        .map_err(io)?;
        check_size(name_or_path, bytes.len())?;
        // Model files it names are read relative to it.
        let dir = std::path::Path::new(name_or_path)
            .parent()
            .unwrap_or(std::path::Path::new(""))
            .to_path_buf();
        let mut load = |name: &str| crate::model::load_model_file(&dir.join(name));
        return parse_scene_with(name_or_path, &bytes, &mut load);
    }
    Err(SceneError::Unknown {
        name: name_or_path.to_owned(),
        known: BUILTIN_SCENES
            .iter()
            .map(|(name, _)| (*name).to_owned())
            .collect(),
    })
}

fn check_size(source_name: &str, bytes: usize) -> Result<(), SceneError> {
    match bytes <= limits::MAX_SCENE_BYTES {
        true => Ok(()),
        false => Err(SceneError::Invalid {
            source_name: source_name.to_owned(),
            field: "(the file)".into(),
            problem: format!(
                "is larger than the {} bytes scene files are limited to",
                limits::MAX_SCENE_BYTES
            ),
        }),
    }
}

/// Parses and validates scene JSON; `source_name` appears in every error.
pub fn parse_scene(source_name: &str, text: &str) -> Result<SceneDesc, SceneError> {
    parse_scene_bytes(source_name, text.as_bytes())
}

/// [`parse_scene`] on raw bytes (invalid UTF-8 is an error with its line and column).
pub fn parse_scene_bytes(source_name: &str, bytes: &[u8]) -> Result<SceneDesc, SceneError> {
    parse_scene_with(source_name, bytes, &mut super::models::no_files)
}

/// [`parse_scene_bytes`] with the model files the scene names: `load` gets each name that is
/// not a built-in model, as the scene writes it.
pub fn parse_scene_with(
    source_name: &str,
    bytes: &[u8],
    load: super::models::ModelLoader,
) -> Result<SceneDesc, SceneError> {
    check_size(source_name, bytes.len())?;
    let parse_error = |e: serde_json::Error, field: Option<String>| SceneError::Parse {
        source_name: source_name.to_owned(),
        line: e.line(),
        column: e.column(),
        message: match field {
            Some(f) => format!("`{f}`: {}", readable(&e)),
            None => readable(&e),
        },
    };
    let mut json = serde_json::Deserializer::from_slice(bytes);
    let mut scene: SceneDesc = serde_path_to_error::deserialize(&mut json).map_err(|e| {
        let field = e.path().to_string();
        // "." is the whole file, "?" a place serde could not name (the end of the file).
        let field = (field != "." && field != "?").then_some(field);
        parse_error(e.into_inner(), field)
    })?;
    json.end().map_err(|e| parse_error(e, None))?;
    scene.source = source_name.to_owned();
    super::models::load_models(&mut scene, load).map_err(|(field, problem)| {
        SceneError::Invalid {
            source_name: source_name.to_owned(),
            field,
            problem,
        }
    })?;
    Validator {
        source_name,
        scene: &scene,
    }
    .run()?;
    Ok(scene)
}

/// Rust's type names in serde's messages and what a scene author reads instead.
const RUST_TYPES: [(&str, &str); 7] = [
    ("f32", "a number"),
    ("f64", "a number"),
    ("u8", "a whole number (0 or more)"),
    ("u16", "a whole number (0 or more)"),
    ("u32", "a whole number (0 or more)"),
    ("u64", "a whole number (0 or more)"),
    ("usize", "a whole number (0 or more)"),
];

/// serde's message without Rust's type names: "expected f32" reads "expected a number".
fn readable(e: &serde_json::Error) -> String {
    let text = e.to_string();
    // serde_json appends " at line L column C"; the error prints those itself.
    let text = match text.rfind(" at line ") {
        Some(at) if e.line() > 0 => &text[..at],
        _ => &text,
    };
    // Only serde's own closing "expected TYPE" is rewritten: the message also quotes what the
    // file said (a field named `expected f32` stays as written).
    for (rust, plain) in RUST_TYPES {
        if let Some(head) = text.strip_suffix(&format!("expected {rust}")) {
            return format!("{head}expected {plain}");
        }
    }
    match text.rsplit_once("expected struct ") {
        Some((head, name)) if name.chars().all(|c| c.is_ascii_alphanumeric()) => {
            format!("{head}expected an object")
        }
        _ => text.to_owned(),
    }
}

/// A refused value as the file could have written it: plain in the usual range, in exponent
/// form when tiny or huge (1e30, 2.8e-45), so the message stays short.
fn shown(value: f32) -> String {
    if value == 0.0 || (1e-3..1e6).contains(&value.abs()) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

impl Validator<'_> {
    fn within(
        &self,
        field: &str,
        value: f32,
        range: std::ops::RangeInclusive<f32>,
    ) -> Result<(), SceneError> {
        match range.contains(&value) {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!(
                    "must be within {}..={}, got {}",
                    range.start(),
                    range.end(),
                    shown(value)
                ),
            )),
        }
    }

    /// Characters: a built-in model, one of its clips, a place and sane numbers.
    fn characters(&self) -> Result<(), SceneError> {
        let characters = &self.scene.characters;
        if characters.len() > limits::MAX_CHARACTERS {
            return Err(self.fail(
                "characters".into(),
                &format!(
                    "has {} entries; at most {}",
                    characters.len(),
                    limits::MAX_CHARACTERS
                ),
            ));
        }
        for (i, c) in characters.iter().enumerate() {
            let field = |f: &str| format!("characters[{i}].{f}");
            let model = self.model(&field("model"), &c.model)?;
            self.skinned(&field("model"), &c.model, &model)?;
            match (&c.clip, c.path.is_empty()) {
                (Some(clip), _) if model.clip(clip).is_none() => {
                    let clips: Vec<&str> = model.clips.iter().map(|k| k.name.as_str()).collect();
                    let has = match clips.is_empty() {
                        true => "no clips".to_owned(),
                        false => format!("clips {}", clips.join(", ")),
                    };
                    return Err(self.fail(
                        field("clip"),
                        &format!("is `{clip}`; `{}` has {has}", c.model),
                    ));
                }
                (None, true) => return Err(self.fail(
                    field("clip"),
                    "is missing: a standing character (no `path`, or an empty one) plays one clip",
                )),
                (_, false) => {
                    self.walkable(&field("model"), &c.model, &model)?;
                    self.at_most(
                        &field("path"),
                        c.path.len(),
                        limits::MAX_PATH_POINTS,
                        "waypoints",
                    )?;
                    for (k, p) in c.path.iter().enumerate() {
                        let waypoint = field(&format!("path[{k}]"));
                        self.position(&waypoint, p)?;
                        self.on_ground(&waypoint, *p)?;
                    }
                    self.on_ground(&field("position"), [c.position[0], c.position[2]])?;
                    self.within(&field("walk_speed"), c.walk_speed, 0.1..=10.0)?;
                }
                _ => {}
            }
            self.position(&field("position"), &c.position)?;
            self.finite(&field("yaw_degrees"), &[c.yaw_degrees])?;
            self.within(&field("time"), c.time, 0.0..=3600.0)?;
            self.within(&field("speed"), c.speed, 0.0..=10.0)?;
        }
        Ok(())
    }

    /// A character draws its first skinned mesh (meshes without a skin are not drawn).
    fn skinned(
        &self,
        field: &str,
        name: &str,
        model: &crate::model::Model,
    ) -> Result<(), SceneError> {
        match model.meshes.iter().any(|m| m.skinning.is_some()) {
            true => Ok(()),
            false => Err(self.fail(
                field.into(),
                &format!("`{name}` has no skinned mesh: a character draws a skinned mesh (a jelly's `mesh` takes any)"),
            )),
        }
    }

    /// A model that walks (a walker, the player's avatar) needs a skinned mesh and idle and
    /// walk clips.
    fn walkable(
        &self,
        field: &str,
        name: &str,
        model: &crate::model::Model,
    ) -> Result<(), SceneError> {
        self.skinned(field, name, model)?;
        if crate::game::Gaits::of(model).is_none() {
            let clips: Vec<&str> = model.clips.iter().map(|k| k.name.as_str()).collect();
            return Err(self.fail(
                field.into(),
                &format!(
                    "`{name}` has clips {}; a walking character needs `idle` and `walk` (`run` and `jump` are optional)",
                    if clips.is_empty() { "none".into() } else { clips.join(", ") }
                ),
            ));
        }
        Ok(())
    }

    /// The player and the spring camera.
    fn play(&self) -> Result<(), SceneError> {
        let s = self.scene;
        let c = &s.camera.spring;
        self.within("camera.spring.length", c.length, 0.5..=50.0)?;
        self.within("camera.spring.stiffness", c.stiffness, 0.01..=1e5)?;
        self.within("camera.spring.damping", c.damping, 0.0..=1e5)?;
        self.within("camera.spring.mass", c.mass, 0.01..=1e4)?;
        self.within("camera.spring.gravity", c.gravity, 0.0..=1.0)?;
        self.within("camera.spring.friction", c.friction, 0.0..=10.0)?;
        self.within("camera.spring.radius", c.radius, 0.01..=2.0)?;
        self.within("camera.spring.pitch_degrees", c.pitch_degrees, -60.0..=85.0)?;
        self.within("camera.spring.head", c.head, 0.0..=2.0)?;
        let Some(p) = &s.player else {
            if s.camera.mode == Some(super::CameraMode::Spring) {
                return Err(self.fail(
                    "camera.mode".into(),
                    "is `spring`, which follows the player, but the scene has no `player`",
                ));
            }
            return Ok(());
        };
        self.position("player.spawn", &p.spawn)?;
        self.finite("player.yaw_degrees", &[p.yaw_degrees])?;
        self.within("player.radius", p.radius, 0.05..=5.0)?;
        if !(p.height.is_finite() && p.height > 2.0 * p.radius && p.height <= 20.0) {
            return Err(self.fail(
                "player.height".into(),
                "must be more than twice player.radius and at most 20",
            ));
        }
        self.within("player.mass", p.mass, 0.1..=1e5)?;
        self.within("player.walk_speed", p.walk_speed, 0.0..=50.0)?;
        self.within("player.run_speed", p.run_speed, 0.0..=50.0)?;
        self.within("player.jump_speed", p.jump_speed, 0.0..=50.0)?;
        self.within(
            "player.slope_limit_degrees",
            p.slope_limit_degrees,
            0.0..=89.0,
        )?;
        self.colour("player.color", &p.color)?;
        if let Some(name) = &p.model {
            let model = self.model("player.model", name)?;
            self.walkable("player.model", name, &model)?;
        }
        Ok(())
    }

    /// The model a scene names: a built-in one, or a file loaded with the scene.
    fn model(
        &self,
        field: &str,
        name: &str,
    ) -> Result<std::sync::Arc<crate::model::Model>, SceneError> {
        self.scene.model(name).ok_or_else(|| {
            let known: Vec<&str> = crate::model::BUILTIN_MODELS
                .iter()
                .map(|(n, _)| *n)
                .collect();
            self.fail(
                field.into(),
                &format!("is `{name}`; the built-in models are {}", known.join(", ")),
            )
        })
    }

    /// A jelly is a built-in shape or a model's mesh (one that exists and is not too big).
    fn jelly_source(&self, i: usize, j: &super::JellyDesc) -> Result<(), SceneError> {
        let field = |f: &str| format!("jellies[{i}].{f}");
        let name = match (j.shape, &j.mesh) {
            (Some(_), None) => {
                if j.node.is_some() || j.open {
                    return Err(self.fail(
                        field(if j.open { "open" } else { "node" }),
                        "applies to a `mesh` jelly, not a built-in shape",
                    ));
                }
                return Ok(());
            }
            (None, Some(name)) => name,
            (Some(_), Some(_)) => {
                return Err(self.fail(
                    field("mesh"),
                    "and `shape` are both given: a jelly is one or the other",
                ))
            }
            (None, None) => {
                return Err(self.fail(
                    field("shape"),
                    "is missing: give `shape` (cube, ball) or `mesh` (a glTF model)",
                ))
            }
        };
        let model = self.model(&field("mesh"), name)?;
        let Some((positions, _)) = super::jelly_mesh(&model, j.node.as_deref()) else {
            let names = super::models::mesh_names(&model);
            return Err(match &j.node {
                Some(node) => self.fail(
                    field("node"),
                    &format!(
                        "is `{node}`, which names no mesh or node with a mesh in `{name}`; its meshes are {}",
                        if names.is_empty() { "none".to_owned() } else { names.join(", ") }
                    ),
                ),
                None => self.fail(field("mesh"), &format!("`{name}` has no triangle mesh")),
            });
        };
        let (lo, hi) = positions
            .iter()
            .fold((glam::Vec3::MAX, glam::Vec3::MIN), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let extent = (hi - lo).max_element();
        if !(extent > 0.0 && extent * crate::physics::MAX_SCALE >= j.size) {
            return Err(self.fail(
                field("mesh"),
                &format!(
                    "`{name}` is too small to scale to `size` {}: its largest extent is {extent:e} (all its vertices at one point?)",
                    j.size
                ),
            ));
        }
        self.at_most(
            &field("mesh"),
            positions.len(),
            limits::MAX_JELLY_MESH_VERTICES,
            "vertices (counted before the seams are welded)",
        )
    }
}

struct Validator<'a> {
    source_name: &'a str,
    scene: &'a SceneDesc,
}

impl Validator<'_> {
    fn fail(&self, field: String, problem: &str) -> SceneError {
        SceneError::Invalid {
            source_name: self.source_name.to_owned(),
            field,
            problem: problem.to_owned(),
        }
    }

    /// A light's intensity: finite and within 0..=[`limits::MAX_INTENSITY`].
    fn intensity(&self, field: &str, value: f32) -> Result<(), SceneError> {
        self.finite(field, &[value])?;
        self.within(field, value, 0.0..=limits::MAX_INTENSITY)
    }

    fn finite(&self, field: &str, values: &[f32]) -> Result<(), SceneError> {
        match values.iter().all(|v| v.is_finite()) {
            true => Ok(()),
            false => Err(self.fail(field.to_owned(), "must be finite (no NaN or infinity)")),
        }
    }

    /// A point: finite and within [`limits::MAX_COORDINATE`] of the origin on every axis.
    /// A place (x, z) a walker goes to is on the ground square: off it, it would walk off the
    /// edge and fall for ever.
    fn on_ground(&self, field: &str, [x, z]: [f32; 2]) -> Result<(), SceneError> {
        let half = self.scene.ground.half_size;
        match x.abs() <= half && z.abs() <= half {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!("is [{x}, {z}] (x, z), off the ground, which spans -{half}..={half} m in x and z"),
            )),
        }
    }

    fn position(&self, field: &str, values: &[f32]) -> Result<(), SceneError> {
        self.finite(field, values)?;
        match values.iter().all(|v| v.abs() <= limits::MAX_COORDINATE) {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!(
                    "must lie within {} m of the origin on every axis",
                    limits::MAX_COORDINATE
                ),
            )),
        }
    }

    /// A size: within [`limits::MIN_LENGTH`]..=[`limits::MAX_LENGTH`].
    fn length(&self, field: &str, value: f32) -> Result<(), SceneError> {
        self.positive(field, value)?;
        match (limits::MIN_LENGTH..=limits::MAX_LENGTH).contains(&value) {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!(
                    "must be within {}..={} m, got {}",
                    limits::MIN_LENGTH,
                    limits::MAX_LENGTH,
                    shown(value)
                ),
            )),
        }
    }

    /// An initial velocity: finite, at most [`limits::MAX_SPEED`].
    fn velocity(&self, field: &str, v: &[f32; 3]) -> Result<(), SceneError> {
        self.finite(field, v)?;
        match v.iter().map(|c| c * c).sum::<f32>() <= limits::MAX_SPEED * limits::MAX_SPEED {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!("must be at most {} m/s", limits::MAX_SPEED),
            )),
        }
    }

    /// A list no longer than `max`.
    fn at_most(&self, field: &str, len: usize, max: usize, what: &str) -> Result<(), SceneError> {
        match len <= max {
            true => Ok(()),
            false => Err(self.fail(
                field.to_owned(),
                &format!("has {len} {what}; at most {max} are allowed"),
            )),
        }
    }

    /// Jellies must start apart: two whose inscribed spheres meet start inside each other,
    /// which no contact resolves well (and 256 jellies in one place cost minutes per step).
    fn jellies_apart(&self) -> Result<(), SceneError> {
        let jellies = &self.scene.jellies;
        for (i, a) in jellies.iter().enumerate() {
            for (k, b) in jellies.iter().enumerate().take(i) {
                let d2: f32 = (0..3).map(|c| (a.centre[c] - b.centre[c]).powi(2)).sum();
                let reach = 0.5 * (a.size + b.size);
                if d2 < reach * reach {
                    return Err(self.fail(
                        format!("jellies[{i}].centre"),
                        &format!(
                            "puts it inside jellies[{k}] (centres {:.3} m apart, closer than half \
                             their sizes added, {reach:.3} m): jellies must start apart",
                            d2.sqrt()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }

    fn surface(&self, field: &str, s: &crate::scene::SurfaceDesc) -> Result<(), SceneError> {
        self.within(&format!("{field}.restitution"), s.restitution, 0.0..=1.0)?;
        self.within(&format!("{field}.friction"), s.friction, 0.0..=10.0)?;
        self.within(&format!("{field}.specular"), s.specular, 0.0..=1.0)
    }

    /// The tuning table.
    fn materials(&self) -> Result<(), SceneError> {
        let m = &self.scene.materials;
        for (name, s) in [
            ("ground", &m.ground),
            ("boxes", &m.boxes),
            ("spheres", &m.spheres),
            ("balls", &m.balls),
            ("thrown", &m.thrown),
            ("player", &m.player),
            ("jelly.surface", &m.jelly.surface),
            ("cloth.surface", &m.cloth.surface),
        ] {
            self.surface(&format!("materials.{name}"), s)?;
        }
        let j = &m.jelly;
        self.within(
            "materials.jelly.particle_mass",
            j.particle_mass,
            1e-4..=100.0,
        )?;
        self.within("materials.jelly.centre_mass", j.centre_mass, 1e-4..=100.0)?;
        self.within("materials.jelly.damping", j.damping, 0.0..=1e3)?;
        self.within("materials.jelly.skin", j.skin, 0.001..=0.5)?;
        let c = &m.cloth;
        self.within(
            "materials.cloth.particle_mass",
            c.particle_mass,
            1e-4..=100.0,
        )?;
        self.within(
            "materials.cloth.stretch_damping",
            c.stretch_damping,
            0.0..=1e3,
        )?;
        self.within("materials.cloth.shear_damping", c.shear_damping, 0.0..=1e3)?;
        self.within("materials.cloth.bend_damping", c.bend_damping, 0.0..=1e3)?;
        self.within("materials.cloth.thickness", c.thickness, 0.001..=0.5)?;
        self.within("materials.air_drag", m.air_drag, 0.0..=10.0)
    }

    /// Bodies, particles and springs in all, before anything is built.
    fn totals(&self) -> Result<(), SceneError> {
        let s = self.scene;
        let bodies = limits::scene_bodies(s);
        self.at_most(
            "(the scene)",
            bodies,
            limits::MAX_BODIES,
            "bodies (boxes, spheres, jellies, cloths and dropper.max_cubes)",
        )?;
        let counts = limits::scene_counts(s);
        self.at_most(
            "(the scene)",
            counts.particles,
            limits::MAX_PARTICLES,
            "particles (jellies, cloths and dropper.max_cubes cubes)",
        )?;
        self.at_most(
            "(the scene)",
            counts.springs,
            limits::MAX_SPRINGS,
            "springs",
        )
    }

    fn positive(&self, field: &str, value: f32) -> Result<(), SceneError> {
        self.finite(field, &[value])?;
        match value > 0.0 {
            true => Ok(()),
            false => Err(self.fail(field.to_owned(), "must be greater than zero")),
        }
    }

    fn colour(&self, field: &str, rgb: &[f32; 3]) -> Result<(), SceneError> {
        self.finite(field, rgb)?;
        match rgb.iter().all(|c| (0.0..=1.0).contains(c)) {
            true => Ok(()),
            false => Err(self.fail(field.to_owned(), "must have components in 0..=1")),
        }
    }

    fn nonzero_direction(&self, field: &str, v: &[f32; 3]) -> Result<(), SceneError> {
        self.finite(field, v)?;
        match v.iter().map(|c| c * c).sum::<f32>() > 1e-12 {
            true => Ok(()),
            false => Err(self.fail(field.to_owned(), "must not be the zero vector")),
        }
    }

    fn run(&self) -> Result<(), SceneError> {
        let s = self.scene;
        let cam = &s.camera;
        self.position("camera.eye", &cam.eye)?;
        self.position("camera.target", &cam.target)?;
        let to_target: Vec<f32> = (0..3).map(|i| cam.target[i] - cam.eye[i]).collect();
        if to_target.iter().map(|c| c * c).sum::<f32>() < 1e-8 {
            return Err(self.fail("camera.target".into(), "must differ from camera.eye"));
        }
        self.positive("camera.near", cam.near)?;
        self.within("camera.fov_y_degrees", cam.fov_y_degrees, 1.0..=170.0)?;
        self.play()?;
        self.characters()?;
        self.nonzero_direction("sun.direction", &s.sun.direction)?;
        self.colour("sun.color", &s.sun.color)?;
        self.intensity("sun.intensity", s.sun.intensity)?;
        self.at_most(
            "point_lights",
            s.point_lights.len(),
            limits::MAX_POINT_LIGHTS,
            "lights",
        )?;
        for (i, l) in s.point_lights.iter().enumerate() {
            self.position(&format!("point_lights[{i}].position"), &l.position)?;
            self.colour(&format!("point_lights[{i}].color"), &l.color)?;
            self.intensity(&format!("point_lights[{i}].intensity"), l.intensity)?;
            self.length(&format!("point_lights[{i}].range"), l.range)?;
        }
        self.colour("ambient.sky", &s.ambient.sky)?;
        self.colour("ambient.ground", &s.ambient.ground)?;
        self.intensity("ambient.intensity", s.ambient.intensity)?;
        if let Some(sky) = &s.sky {
            self.colour("sky.zenith", &sky.zenith)?;
            self.colour("sky.horizon", &sky.horizon)?;
            self.finite("sky.fog_density", &[sky.fog_density])?;
            self.within("sky.fog_density", sky.fog_density, 0.0..=1.0)?;
        }
        self.length("ground.half_size", s.ground.half_size)?;
        self.colour("ground.color", &s.ground.color)?;
        self.finite("ground.tile", &[s.ground.tile])?;
        if let Some(t) = &s.ground.terrain {
            if !(2..=257).contains(&t.resolution) {
                return Err(self.fail(
                    "ground.terrain.resolution".into(),
                    &format!("must be within 2..=257, got {}", t.resolution),
                ));
            }
            self.at_most(
                "ground.terrain.hills",
                t.hills.len(),
                limits::MAX_HILLS,
                "hills",
            )?;
            for (i, h) in t.hills.iter().enumerate() {
                self.position(&format!("ground.terrain.hills[{i}].centre"), &h.centre)?;
                self.length(&format!("ground.terrain.hills[{i}].radius"), h.radius)?;
                self.position(&format!("ground.terrain.hills[{i}].height"), &[h.height])?;
            }
        }
        self.finite("world.gravity", &s.world.gravity)?;
        if s.world.gravity.iter().any(|g| g.abs() > 1000.0) {
            return Err(self.fail(
                "world.gravity".into(),
                "must be within ±1000 m/s² on every axis",
            ));
        }
        self.positive("world.fixed_dt", s.world.fixed_dt)?;
        if s.world.fixed_dt > 0.1 {
            return Err(self.fail("world.fixed_dt".into(), "must be at most 0.1 s"));
        }
        for (i, b) in s.boxes.iter().enumerate() {
            self.position(&format!("boxes[{i}].centre"), &b.centre)?;
            for (axis, h) in b.half_extents.iter().enumerate() {
                self.length(&format!("boxes[{i}].half_extents[{axis}]"), *h)?;
            }
            self.finite(&format!("boxes[{i}].yaw_degrees"), &[b.yaw_degrees])?;
            self.finite(&format!("boxes[{i}].pitch_degrees"), &[b.pitch_degrees])?;
            self.colour(&format!("boxes[{i}].color"), &b.color)?;
        }
        for (i, sp) in s.spheres.iter().enumerate() {
            self.position(&format!("spheres[{i}].centre"), &sp.centre)?;
            self.length(&format!("spheres[{i}].radius"), sp.radius)?;
            self.colour(&format!("spheres[{i}].color"), &sp.color)?;
            if let Some(v) = &sp.velocity {
                self.velocity(&format!("spheres[{i}].velocity"), v)?;
            }
            self.within(
                &format!("spheres[{i}].restitution"),
                sp.restitution,
                0.0..=1.0,
            )?;
            self.within(&format!("spheres[{i}].mass"), sp.mass, 1e-3..=1e6)?;
        }
        for (i, j) in s.jellies.iter().enumerate() {
            self.jelly_source(i, j)?;
            self.position(&format!("jellies[{i}].centre"), &j.centre)?;
            self.length(&format!("jellies[{i}].size"), j.size)?;
            self.colour(&format!("jellies[{i}].color"), &j.color)?;
            self.within(&format!("jellies[{i}].stiffness"), j.stiffness, 0.1..=1e6)?;
            if !(0.0..=180.0).contains(&j.crease_degrees) {
                return Err(self.fail(
                    format!("jellies[{i}].crease_degrees"),
                    &format!("must be within 0..=180, got {}", shown(j.crease_degrees)),
                ));
            }
            self.velocity(&format!("jellies[{i}].velocity"), &j.velocity)?;
        }
        self.jellies_apart()?;
        self.materials()?;
        for (i, c) in s.cloths.iter().enumerate() {
            self.position(&format!("cloths[{i}].origin"), &c.origin)?;
            self.nonzero_direction(&format!("cloths[{i}].u_axis"), &c.u_axis)?;
            self.nonzero_direction(&format!("cloths[{i}].v_axis"), &c.v_axis)?;
            let (u, v) = (glam::Vec3::from(c.u_axis), glam::Vec3::from(c.v_axis));
            if u.cross(v).length_squared() <= 1e-6 * u.length_squared() * v.length_squared() {
                return Err(self.fail(
                    format!("cloths[{i}].v_axis"),
                    "must not be parallel to u_axis (the sheet would have no area)",
                ));
            }
            self.length(&format!("cloths[{i}].spacing"), c.spacing)?;
            if c.resolution.iter().any(|r| !(2..=128).contains(r)) {
                return Err(self.fail(
                    format!("cloths[{i}].resolution"),
                    &format!(
                        "must be within 2..=128 on both axes, got {:?}",
                        c.resolution
                    ),
                ));
            }
            if let Some(k) = c
                .pinned
                .iter()
                .position(|p| p[0] >= c.resolution[0] || p[1] >= c.resolution[1])
            {
                return Err(self.fail(
                    format!("cloths[{i}].pinned[{k}]"),
                    "must lie inside the resolution",
                ));
            }
            let span = c.spacing * (c.resolution[0].max(c.resolution[1]) - 1) as f32;
            if span > limits::MAX_LENGTH {
                return Err(self.fail(
                    format!("cloths[{i}].spacing"),
                    &format!(
                        "makes the sheet {span} m wide; at most {} m",
                        limits::MAX_LENGTH
                    ),
                ));
            }
            self.within(&format!("cloths[{i}].stiffness"), c.stiffness, 0.1..=1e6)?;
            self.colour(&format!("cloths[{i}].color"), &c.color)?;
        }
        if let Some(d) = &s.dropper {
            self.position("dropper.centre", &d.centre)?;
            self.finite("dropper.half_width", &[d.half_width])?;
            self.within("dropper.half_width", d.half_width, 0.5..=100.0)?;
            let reach = d.centre.map(f32::abs).map(|c| c + d.half_width);
            if reach.iter().any(|&r| r > s.ground.half_size) {
                return Err(self.fail(
                    "dropper.centre".into(),
                    "must keep the drop area (centre ± half_width) on the ground \
                     (within ground.half_size of the origin)",
                ));
            }
            if !(1..=200).contains(&d.count) {
                return Err(self.fail(
                    "dropper.count".into(),
                    &format!("must be within 1..=200, got {}", d.count),
                ));
            }
            if !(1..=2000).contains(&d.max_cubes) {
                return Err(self.fail(
                    "dropper.max_cubes".into(),
                    &format!("must be within 1..=2000, got {}", d.max_cubes),
                ));
            }
            if d.initial > d.max_cubes {
                return Err(self.fail("dropper.initial".into(), "must be at most max_cubes"));
            }
        }
        self.totals()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_builtin_scene_loads() {
        for (name, _) in BUILTIN_SCENES {
            let scene = load_scene(name).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(scene.name, *name);
        }
    }

    #[test]
    fn syntax_error_names_source_line_and_column() {
        let err = parse_scene("bad.json", "{\n  \"name\": \"x\",\n  oops\n}").unwrap_err();
        let text = err.to_string();
        assert!(text.starts_with("bad.json:3:"), "{text}");
    }

    #[test]
    fn invalid_value_names_the_field() {
        let base = builtin_scene_text("basic").expect("basic exists");
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["spheres"][0]["radius"] = serde_json::json!(-1.0);
        let err = parse_scene("edited.json", &json.to_string()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "edited.json: `spheres[0].radius` must be greater than zero"
        );
    }

    #[test]
    fn bad_terrain_and_crease_values_name_their_field() {
        let base = builtin_scene_text("level").expect("level exists");
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["ground"]["terrain"]["hills"][1]["radius"] = serde_json::json!(0.0);
        let err = parse_scene("hills.json", &json.to_string()).unwrap_err();
        assert_eq!(
            err.to_string(),
            "hills.json: `ground.terrain.hills[1].radius` must be greater than zero"
        );
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["ground"]["terrain"]["resolution"] = serde_json::json!(1);
        let err = parse_scene("grid.json", &json.to_string()).unwrap_err();
        assert!(
            err.to_string().contains("ground.terrain.resolution"),
            "{err}"
        );
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["jellies"][0]["crease_degrees"] = serde_json::json!(200.0);
        let err = parse_scene("crease.json", &json.to_string()).unwrap_err();
        assert!(
            err.to_string().contains("jellies[0].crease_degrees"),
            "{err}"
        );
    }

    #[test]
    fn bad_dropper_values_name_their_field() {
        let base = builtin_scene_text("pile").expect("pile exists");
        for (field, value, name) in [
            ("count", serde_json::json!(0), "dropper.count"),
            ("half_width", serde_json::json!(0.1), "dropper.half_width"),
            ("max_cubes", serde_json::json!(5000), "dropper.max_cubes"),
            ("initial", serde_json::json!(501), "dropper.initial"),
            ("centre", serde_json::json!([29.0, 0.0]), "dropper.centre"),
        ] {
            let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
            json["dropper"][field] = value;
            let err = parse_scene("drop.json", &json.to_string()).unwrap_err();
            assert!(err.to_string().contains(&format!("`{name}`")), "{err}");
        }
    }

    #[test]
    fn bad_character_values_name_their_field() {
        let base = builtin_scene_text("characters").expect("characters exists");
        for (field, value, expected) in [
            (
                "model",
                serde_json::json!("robot"),
                "`characters[1].model` is `robot`, neither a built-in model (character, jelly) nor a .glb",
            ),
            (
                "clip",
                serde_json::json!("dance"),
                "`characters[1].clip` is `dance`; `character` has clips idle, walk, run, jump",
            ),
            (
                "position",
                serde_json::json!([1e9, 0.0, 0.0]),
                "`characters[1].position`",
            ),
            (
                "speed",
                serde_json::json!(-1.0),
                "`characters[1].speed` must be within 0..=10",
            ),
            ("time", serde_json::json!(-0.5), "`characters[1].time`"),
            (
                "model",
                serde_json::json!("jelly"),
                "`characters[1].model` `jelly` has no skinned mesh",
            ),
        ] {
            let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
            json["characters"][1][field] = value;
            let err = parse_scene("chars.json", &json.to_string()).unwrap_err();
            assert!(err.to_string().contains(expected), "{err}");
        }
    }

    #[test]
    fn a_waypoint_is_x_z_on_the_ground() {
        let err = edited("level", |j| {
            j["characters"][0]["path"][1] = serde_json::json!([0.0, 1.0, 2.0])
        });
        assert!(
            err.contains("`characters[0].path[1]`: has 3 numbers; a waypoint is [x, z]"),
            "{err}"
        );
        let err = edited("level", |j| {
            j["characters"][0]["path"][2] = serde_json::json!([30.0, 1.0])
        });
        assert!(
            err.contains(
                "`characters[0].path[2]` is [30, 1] (x, z), off the ground, which spans -24..=24 m"
            ),
            "{err}"
        );
        let err = edited("level", |j| {
            j["characters"][1]["position"] = serde_json::json!([0.0, 0.0, -25.0])
        });
        assert!(
            err.contains("`characters[1].position` is [0, -25] (x, z), off the ground"),
            "{err}"
        );
    }

    #[test]
    fn unknown_field_is_rejected() {
        let base = builtin_scene_text("basic").expect("basic exists");
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["camera"]["zoom"] = serde_json::json!(2.0);
        let err = parse_scene("typo.json", &json.to_string()).unwrap_err();
        assert!(err.to_string().contains("unknown field `zoom`"), "{err}");
    }

    fn edited(scene: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
        let base = builtin_scene_text(scene).expect("built-in");
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        edit(&mut json);
        parse_scene("edited.json", &json.to_string())
            .expect_err("must be refused")
            .to_string()
    }

    #[test]
    fn type_errors_name_the_field_in_plain_words() {
        let err = edited("basic", |j| j["spheres"][0]["radius"] = "big".into());
        assert!(err.starts_with("edited.json:1:"), "{err}");
        assert!(
            err.contains("`spheres[0].radius`: invalid type: string \"big\", expected a number"),
            "{err}"
        );
        assert!(!err.contains("f32") && !err.contains(" at line "), "{err}");
        let err = edited("level", |j| {
            j["cloths"][0]["resolution"] = serde_json::json!([-1, 3])
        });
        assert!(
            err.contains("`cloths[0].resolution[0]`") && err.contains("whole number"),
            "{err}"
        );
        let err = edited("basic", |j| j["camera"] = serde_json::json!(3));
        assert!(!err.contains("CameraDesc"), "{err}");
        assert!(
            err.contains(
                "`camera`: invalid type: integer `3`, expected a camera object with keys eye,"
            ),
            "{err}"
        );
        let err = parse_scene("tail.json", "{} trailing")
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("tail.json:1:"), "{err}");
    }

    #[test]
    fn whole_numbers_may_be_written_with_a_zero_fraction() {
        let level = builtin_scene_text("level").expect("level");
        let mut json: serde_json::Value = serde_json::from_str(level).expect("json");
        json["cloths"][0]["resolution"] = serde_json::json!([25.0, 17.0]);
        json["cloths"][0]["pinned"] = serde_json::json!([[0.0, 0], [24, 0.0]]);
        json["ground"]["terrain"]["resolution"] = serde_json::json!(97.0);
        let scene = parse_scene("floats.json", &json.to_string()).expect("25.0 is 25");
        assert_eq!(scene.cloths[0].resolution, [25, 17]);
        assert_eq!(scene.cloths[0].pinned, vec![[0, 0], [24, 0]]);
        let err = edited("level", |j| {
            j["cloths"][0]["resolution"] = serde_json::json!([2.5, 3])
        });
        assert!(
            err.contains("`cloths[0].resolution[0]`: invalid value: floating point `2.5`, expected a whole number (0 or more)"),
            "{err}"
        );
        let err = edited("level", |j| {
            j["cloths"][0]["resolution"] = serde_json::json!([129.0, 3])
        });
        assert!(
            err.contains(
                "`cloths[0].resolution` must be within 2..=128 on both axes, got [129, 3]"
            ),
            "{err}"
        );
        let err = edited("level", |j| {
            j["ground"]["terrain"]["resolution"] = serde_json::json!(1e10)
        });
        assert!(
            err.contains("`ground.terrain.resolution`") && err.contains("whole number"),
            "{err}"
        );
    }

    #[test]
    fn jellies_that_start_inside_each_other_are_refused() {
        let err = edited("jelly", |j| {
            j["jellies"][1]["centre"] = j["jellies"][0]["centre"].clone()
        });
        assert!(
            err.starts_with("edited.json: `jellies[1].centre` puts it inside jellies[0]"),
            "{err}"
        );
    }

    #[test]
    fn parallel_cloth_axes_are_refused() {
        let err = edited("level", |j| {
            j["cloths"][0]["v_axis"] = j["cloths"][0]["u_axis"].clone()
        });
        assert_eq!(
            err,
            "edited.json: `cloths[0].v_axis` must not be parallel to u_axis (the sheet would have no area)"
        );
    }

    #[test]
    fn huge_and_far_values_are_refused_with_file_and_field() {
        let err = edited("jelly", |j| j["jellies"][0]["size"] = 1e30.into());
        assert_eq!(
            err,
            "edited.json: `jellies[0].size` must be within 0.001..=1000 m, got 1e30"
        );
        let err = edited("jelly", |j| j["jellies"][0]["size"] = 2.8e-45.into());
        assert_eq!(
            err,
            "edited.json: `jellies[0].size` must be within 0.001..=1000 m, got 3e-45"
        );
        let err = edited("basic", |j| {
            j["spheres"][0]["centre"] = serde_json::json!([0, 1e5, 0])
        });
        assert!(
            err.starts_with("edited.json: `spheres[0].centre` must lie within"),
            "{err}"
        );
        // 1e39 overflows f32 to infinity.
        let err = edited("basic", |j| j["boxes"][0]["half_extents"][1] = 1e39.into());
        assert!(
            err.contains("`boxes[0].half_extents[1]` must be finite"),
            "{err}"
        );
        let err = edited("jelly", |j| {
            j["jellies"][0]["velocity"] = serde_json::json!([0, 0, 5000])
        });
        assert!(
            err.contains("`jellies[0].velocity` must be at most 1000 m/s"),
            "{err}"
        );
    }

    #[test]
    fn scenes_past_the_limits_are_refused_before_building() {
        // 600 sheets of 128 x 128: ten million particles.
        let err = edited("level", |j| {
            let mut sheet = j["cloths"][0].clone();
            sheet["resolution"] = serde_json::json!([128, 128]);
            sheet["spacing"] = 0.01.into();
            sheet["pinned"] = serde_json::json!([]);
            j["cloths"] = serde_json::Value::Array(vec![sheet; 600]);
        });
        assert!(
            err.contains("has 9831084 particles") && err.contains("at most 250000"),
            "{err}"
        );
        let err = edited("basic", |j| {
            let sphere = j["spheres"][0].clone();
            j["spheres"] = serde_json::Value::Array(vec![sphere; 5000]);
        });
        assert!(err.contains("has 500") && err.contains("bodies"), "{err}");
        let err = edited("basic", |j| {
            let light = serde_json::json!({"position": [0, 3, 0], "color": [1, 1, 1], "intensity": 1, "range": 5});
            j["point_lights"] = serde_json::Value::Array(vec![light; 65]);
        });
        assert!(err.contains("`point_lights` has 65 lights"), "{err}");
        for (name, edit) in [
            (
                "sun.intensity",
                (|j: &mut serde_json::Value| j["sun"]["intensity"] = (-1.0).into())
                    as fn(&mut serde_json::Value),
            ),
            ("ambient.intensity", |j| {
                j["ambient"]["intensity"] = 1e6.into()
            }),
            ("point_lights[0].intensity", |j| {
                j["point_lights"] = serde_json::json!([{"position": [0, 3, 0], "color": [1, 1, 1], "intensity": -0.5, "range": 5}]);
            }),
        ] {
            let err = edited("basic", edit);
            assert!(
                err.contains(name) && err.contains("must be within 0..=1000"),
                "{err}"
            );
        }
        let mut big = builtin_scene_text("basic")
            .expect("basic")
            .as_bytes()
            .to_vec();
        big.resize(limits::MAX_SCENE_BYTES + 1, b' ');
        let err = parse_scene_bytes("big.json", &big).unwrap_err().to_string();
        assert!(
            err.starts_with("big.json: `(the file)` is larger than the 1048576 bytes"),
            "{err}"
        );
        let path = std::env::temp_dir().join(format!("wobble-big-{}.json", std::process::id()));
        std::fs::write(&path, &big).expect("write");
        let err = load_scene(&path.display().to_string())
            .unwrap_err()
            .to_string();
        let _ = std::fs::remove_file(&path);
        assert!(err.contains("is larger than the 1048576 bytes"), "{err}");
    }

    #[test]
    fn unknown_scene_lists_builtins() {
        let err = load_scene("nowhere").unwrap_err();
        assert!(err.to_string().contains("basic"), "{err}");
    }

    #[test]
    fn missing_file_is_an_io_error_naming_it() {
        let err = load_scene("/nonexistent/scene.json").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("/nonexistent/scene.json: cannot read"),
            "{err}"
        );
    }
}
