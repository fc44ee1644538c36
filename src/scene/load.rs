//! Parsing and validating scene files.

use super::builtin::{builtin_scene_text, BUILTIN_SCENES};
use super::{SceneDesc, SceneError};

/// Loads a scene by built-in name, or from a `.json` file path.
pub fn load_scene(name_or_path: &str) -> Result<SceneDesc, SceneError> {
    if let Some(text) = builtin_scene_text(name_or_path) {
        return parse_scene(name_or_path, text);
    }
    if name_or_path.ends_with(".json") {
        let text = std::fs::read_to_string(name_or_path).map_err(|e| SceneError::Io {
            source_name: name_or_path.to_owned(),
            message: e.to_string(),
        })?;
        return parse_scene(name_or_path, &text);
    }
    Err(SceneError::Unknown {
        name: name_or_path.to_owned(),
        known: BUILTIN_SCENES
            .iter()
            .map(|(name, _)| (*name).to_owned())
            .collect(),
    })
}

/// Parses and validates scene JSON; `source_name` appears in every error.
pub fn parse_scene(source_name: &str, text: &str) -> Result<SceneDesc, SceneError> {
    let scene: SceneDesc = serde_json::from_str(text).map_err(|e| SceneError::Parse {
        source_name: source_name.to_owned(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })?;
    Validator {
        source_name,
        scene: &scene,
    }
    .run()?;
    Ok(scene)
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
                &format!("must be within {}..={}", range.start(), range.end()),
            )),
        }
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
        self.finite("player.spawn", &p.spawn)?;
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
        self.colour("player.color", &p.color)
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

    fn finite(&self, field: &str, values: &[f32]) -> Result<(), SceneError> {
        match values.iter().all(|v| v.is_finite()) {
            true => Ok(()),
            false => Err(self.fail(field.to_owned(), "must be finite (no NaN or infinity)")),
        }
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
        self.finite("camera.eye", &cam.eye)?;
        self.finite("camera.target", &cam.target)?;
        let to_target: Vec<f32> = (0..3).map(|i| cam.target[i] - cam.eye[i]).collect();
        if to_target.iter().map(|c| c * c).sum::<f32>() < 1e-8 {
            return Err(self.fail("camera.target".into(), "must differ from camera.eye"));
        }
        self.positive("camera.near", cam.near)?;
        if !(1.0..=170.0).contains(&cam.fov_y_degrees) {
            return Err(self.fail("camera.fov_y_degrees".into(), "must be within 1..=170"));
        }
        self.play()?;
        self.nonzero_direction("sun.direction", &s.sun.direction)?;
        self.colour("sun.color", &s.sun.color)?;
        self.finite("sun.intensity", &[s.sun.intensity])?;
        for (i, l) in s.point_lights.iter().enumerate() {
            self.finite(&format!("point_lights[{i}].position"), &l.position)?;
            self.colour(&format!("point_lights[{i}].color"), &l.color)?;
            self.finite(&format!("point_lights[{i}].intensity"), &[l.intensity])?;
            self.positive(&format!("point_lights[{i}].range"), l.range)?;
        }
        self.colour("ambient.sky", &s.ambient.sky)?;
        self.colour("ambient.ground", &s.ambient.ground)?;
        self.finite("ambient.intensity", &[s.ambient.intensity])?;
        if let Some(sky) = &s.sky {
            self.colour("sky.zenith", &sky.zenith)?;
            self.colour("sky.horizon", &sky.horizon)?;
            self.finite("sky.fog_density", &[sky.fog_density])?;
            self.within("sky.fog_density", sky.fog_density, 0.0..=1.0)?;
        }
        self.positive("ground.half_size", s.ground.half_size)?;
        self.colour("ground.color", &s.ground.color)?;
        self.finite("ground.tile", &[s.ground.tile])?;
        if let Some(t) = &s.ground.terrain {
            if !(2..=257).contains(&t.resolution) {
                return Err(self.fail("ground.terrain.resolution".into(), "must be within 2..=257"));
            }
            for (i, h) in t.hills.iter().enumerate() {
                self.finite(&format!("ground.terrain.hills[{i}].centre"), &h.centre)?;
                self.positive(&format!("ground.terrain.hills[{i}].radius"), h.radius)?;
                self.finite(&format!("ground.terrain.hills[{i}].height"), &[h.height])?;
            }
        }
        self.finite("world.gravity", &s.world.gravity)?;
        self.positive("world.fixed_dt", s.world.fixed_dt)?;
        if s.world.fixed_dt > 0.1 {
            return Err(self.fail("world.fixed_dt".into(), "must be at most 0.1 s"));
        }
        for (i, b) in s.boxes.iter().enumerate() {
            self.finite(&format!("boxes[{i}].centre"), &b.centre)?;
            for (axis, h) in b.half_extents.iter().enumerate() {
                self.positive(&format!("boxes[{i}].half_extents[{axis}]"), *h)?;
            }
            self.finite(&format!("boxes[{i}].yaw_degrees"), &[b.yaw_degrees])?;
            self.finite(&format!("boxes[{i}].pitch_degrees"), &[b.pitch_degrees])?;
            self.colour(&format!("boxes[{i}].color"), &b.color)?;
        }
        for (i, sp) in s.spheres.iter().enumerate() {
            self.finite(&format!("spheres[{i}].centre"), &sp.centre)?;
            self.positive(&format!("spheres[{i}].radius"), sp.radius)?;
            self.colour(&format!("spheres[{i}].color"), &sp.color)?;
            if let Some(v) = &sp.velocity {
                self.finite(&format!("spheres[{i}].velocity"), v)?;
            }
            if !(0.0..=1.0).contains(&sp.restitution) {
                return Err(self.fail(format!("spheres[{i}].restitution"), "must be within 0..=1"));
            }
            self.positive(&format!("spheres[{i}].mass"), sp.mass)?;
        }
        for (i, j) in s.jellies.iter().enumerate() {
            self.finite(&format!("jellies[{i}].centre"), &j.centre)?;
            self.positive(&format!("jellies[{i}].size"), j.size)?;
            self.colour(&format!("jellies[{i}].color"), &j.color)?;
            self.positive(&format!("jellies[{i}].stiffness"), j.stiffness)?;
            if !(0.0..=180.0).contains(&j.crease_degrees) {
                return Err(self.fail(
                    format!("jellies[{i}].crease_degrees"),
                    "must be within 0..=180",
                ));
            }
            self.finite(&format!("jellies[{i}].velocity"), &j.velocity)?;
        }
        for (i, c) in s.cloths.iter().enumerate() {
            self.finite(&format!("cloths[{i}].origin"), &c.origin)?;
            self.nonzero_direction(&format!("cloths[{i}].u_axis"), &c.u_axis)?;
            self.nonzero_direction(&format!("cloths[{i}].v_axis"), &c.v_axis)?;
            self.positive(&format!("cloths[{i}].spacing"), c.spacing)?;
            if c.resolution.iter().any(|r| !(2..=128).contains(r)) {
                return Err(self.fail(
                    format!("cloths[{i}].resolution"),
                    "must be within 2..=128 on both axes",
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
            self.within(&format!("cloths[{i}].stiffness"), c.stiffness, 0.1..=1e6)?;
            self.colour(&format!("cloths[{i}].color"), &c.color)?;
        }
        if let Some(d) = &s.dropper {
            self.finite("dropper.centre", &d.centre)?;
            self.finite("dropper.half_width", &[d.half_width])?;
            if !(0.5..=100.0).contains(&d.half_width) {
                return Err(self.fail("dropper.half_width".into(), "must be within 0.5..=100"));
            }
            let reach = d.centre.map(f32::abs).map(|c| c + d.half_width);
            if reach.iter().any(|&r| r > s.ground.half_size) {
                return Err(self.fail(
                    "dropper.centre".into(),
                    "must keep the drop area (centre ± half_width) on the ground \
                     (within ground.half_size of the origin)",
                ));
            }
            if !(1..=200).contains(&d.count) {
                return Err(self.fail("dropper.count".into(), "must be within 1..=200"));
            }
            if !(1..=2000).contains(&d.max_cubes) {
                return Err(self.fail("dropper.max_cubes".into(), "must be within 1..=2000"));
            }
            if d.initial > d.max_cubes {
                return Err(self.fail("dropper.initial".into(), "must be at most max_cubes"));
            }
        }
        Ok(())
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
    fn unknown_field_is_rejected() {
        let base = builtin_scene_text("basic").expect("basic exists");
        let mut json: serde_json::Value = serde_json::from_str(base).expect("valid json");
        json["camera"]["zoom"] = serde_json::json!(2.0);
        let err = parse_scene("typo.json", &json.to_string()).unwrap_err();
        assert!(err.to_string().contains("unknown field `zoom`"), "{err}");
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
