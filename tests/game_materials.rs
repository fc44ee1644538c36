//! The tuning table: a scene's `materials` section changes what the game builds, its defaults
//! are the game's own values, and bad entries are refused naming the field.

use wobble::extract::{extract_frame, ExtractedFrame};
use wobble::game::Game;
use wobble::scene::{parse_scene, MaterialsDesc, BUILTIN_SCENES};

fn jelly_scene(materials: &str) -> String {
    let base = BUILTIN_SCENES
        .iter()
        .find(|(name, _)| *name == "jelly")
        .map(|(_, text)| *text)
        .expect("jelly scene");
    let mut json: serde_json::Value = serde_json::from_str(base).expect("json");
    json["materials"] = serde_json::from_str(materials).expect("materials json");
    json.to_string()
}

#[test]
fn materials_override_masses_drag_and_shine() {
    let text = jelly_scene(
        r#"{ "jelly": { "particle_mass": 0.1, "surface": { "specular": 0.9 } },
             "cloth": { "particle_mass": 0.02 }, "air_drag": 0.5 }"#,
    );
    let scene = parse_scene("materials.json", &text).expect("valid");
    // Fields left out keep their defaults.
    assert_eq!(
        scene.materials.jelly.centre_mass,
        MaterialsDesc::default().jelly.centre_mass
    );
    let game = Game::new(scene).expect("builds");
    assert_eq!(game.world.config().step.environment.air_drag, 0.5);
    let jelly = game.bodies.iter().find(|b| !b.two_sided).expect("a jelly");
    let cloth = game.bodies.iter().find(|b| b.two_sided).expect("a cloth");
    let inv = |handle| game.world.mesh(handle).expect("mesh").particles.inv_mass[0];
    assert_eq!(inv(jelly.handle), 1.0 / 0.1);
    assert_eq!(inv(cloth.handle), 1.0 / 0.02);
    let mut frame = ExtractedFrame::default();
    extract_frame(&game, 16.0 / 9.0, &mut frame);
    let shine: Vec<f32> = frame.deformables.iter().map(|d| d.specular).collect();
    assert!(
        shine.contains(&0.9) && shine.contains(&MaterialsDesc::default().cloth.surface.specular)
    );
}

#[test]
fn the_defaults_are_what_a_scene_without_materials_builds() {
    let plain = parse_scene("plain.json", &jelly_scene("{}")).expect("valid");
    assert_eq!(plain.materials, MaterialsDesc::default());
    let a = Game::new(plain).expect("builds");
    let b = Game::new(wobble::scene::load_scene("jelly").expect("jelly")).expect("builds");
    assert_eq!(a.state_hash(), b.state_hash());
}

#[test]
fn bad_materials_are_refused_naming_the_field() {
    for (materials, field) in [
        (
            r#"{ "jelly": { "skin": 0 } }"#,
            "`materials.jelly.skin` must be within 0.001..=0.5",
        ),
        (
            r#"{ "ground": { "friction": -1 } }"#,
            "`materials.ground.friction` must be within",
        ),
        (
            r#"{ "cloth": { "surface": { "restitution": 2 } } }"#,
            "`materials.cloth.surface.restitution`",
        ),
        (r#"{ "air_drag": 1e9 }"#, "`materials.air_drag`"),
        (r#"{ "jelly": { "mass": 1 } }"#, "unknown field `mass`"),
        (
            r#"{ "ground": { "friction": "high" } }"#,
            "`materials.ground.friction`: invalid type",
        ),
    ] {
        let err = parse_scene("m.json", &jelly_scene(materials))
            .expect_err(materials)
            .to_string();
        assert!(
            err.starts_with("m.json") && err.contains(field),
            "{materials}: {err}"
        );
    }
}
