//! Screenshot tests: native captures against `tests/reference/*.png`, compared with FLIP
//! (see `common/reference.rs`). No GPU adapter is a failure, never a skip.

mod common;
use common::reference;

use image::RgbaImage;
use wobble::platform::headless::{flip_compare, Headless};
use wobble::render::ShadowMode;
use wobble::scene::load_scene;

/// Thresholds on FLIP (mean, 99th percentile).
struct Threshold {
    mean: f32,
    p99: f32,
}

const STRICT: Threshold = Threshold {
    mean: reference::STRICT_MEAN,
    p99: reference::STRICT_P99,
};

/// `scene` after `steps` fixed steps, drawn with `mode` shadows.
fn capture(scene: &str, steps: u32, (width, height): (u32, u32), mode: ShadowMode) -> RgbaImage {
    let scene = load_scene(scene).unwrap_or_else(|e| panic!("{e}"));
    let mut headless =
        Headless::new().unwrap_or_else(|e| panic!("screenshot tests need a GPU adapter: {e}"));
    headless.renderer_mut().set_shadow_mode(mode);
    headless
        .render_scene(scene, steps, width, height)
        .unwrap_or_else(|e| panic!("capture failed: {e}"))
}

fn check(name: &str, scene: &str, steps: u32, size: (u32, u32), threshold: Threshold) {
    check_mode(name, scene, steps, size, threshold, ShadowMode::Volumes);
}

/// Captures and compares against reference `name`; returns the capture.
fn check_mode(
    name: &str,
    scene: &str,
    steps: u32,
    size: (u32, u32),
    threshold: Threshold,
    mode: ShadowMode,
) -> RgbaImage {
    let actual = capture(scene, steps, size, mode);
    reference::check_within(name, &actual, threshold.mean, threshold.p99);
    actual
}

#[test]
fn basic_scene_after_one_second_in_flight() {
    // Also the browser test's reference: the page at ?steps=60 in a 320x180 window.
    check("basic-60", "basic", 60, (320, 180), STRICT);
}

#[test]
fn basic_scene_at_start_widescreen() {
    check("basic-0-wide", "basic", 0, (400, 160), STRICT);
}

#[test]
fn box_casts_a_sun_shadow_on_the_ground() {
    check("shadow-box", "shadow-box", 0, (320, 180), STRICT);
}

#[test]
fn two_point_lights_cast_overlapping_coloured_shadows() {
    check("two-lights", "two-lights", 0, (320, 180), STRICT);
}

#[test]
fn camera_inside_a_shadow_volume_sees_correct_shadows() {
    check("inside-shadow", "inside-shadow", 0, (320, 180), STRICT);
}

#[test]
fn soft_bodies_and_cloth_deform_and_cast_shadows() {
    // After one second: the jelly cube has landed and squashed, the cloth drapes over the
    // sphere; both cast shadow volumes built from their deformed triangles.
    check("jelly-120", "jelly", 120, (320, 180), STRICT);
}

#[test]
fn pile_scene_heaps_jelly_cubes_in_its_pen() {
    // 1.5 s in: the 50 starting cubes have landed in the pen, squashed and tilted, each casting
    // its own shadow volume on the heap and the ground.
    check("pile-90", "pile", 90, (320, 180), STRICT);
}

#[test]
fn normal_modes_face_sphere_approximation_and_smooth() {
    // Left to right: a cube with face normals (computed in the vertex shader), the same cube
    // with the sphere approximation, a ball with face normals, a ball with smooth CPU normals.
    check("normals", "normals", 0, (400, 160), STRICT);
}

#[test]
fn crease_threshold_keeps_cube_edges_sharp_while_smooth_rounds_them() {
    // Three squashed cubes: face normals (faceted), smooth with a 60 degree crease (smooth
    // faces, sharp edges), smooth with no crease (edges shaded round).
    check("creases-90", "creases", 90, (400, 160), STRICT);
}

#[test]
fn level_terrain_walls_and_bodies_resting_on_them() {
    // Two seconds in: jellies and cloth have landed on the heightfield terrain, the stack rests
    // against the back wall, the flag hangs between its posts; terrain receives their shadows.
    check("level-240", "level", 240, (400, 240), STRICT);
}

#[test]
fn characters_in_three_poses_cast_volumes_on_the_ground_and_the_wall() {
    // Idle, mid-stride and mid-jump, skinned on the GPU in every pass; the sun puts their
    // shadows on the ground and up the wall, the point light on the wall behind them.
    check("characters", "characters", 1, (400, 240), STRICT);
}

#[test]
fn a_gltf_jelly_squashed_on_the_ground() {
    // The project's blob model (split seams, welded by the builder) as it lands: flattened,
    // its shadow under it and on the wall.
    check("blob", "blob", 76, (400, 250), STRICT);
}

#[test]
fn shadow_maps_and_shadow_volumes_agree_on_the_same_scenes() {
    // The sun's orthographic map and a point light's six faces against the volumes: the same
    // shadows, differing only along their edges (filtered and texel-bound in the maps).
    for (scene, steps) in [("two-lights", 0), ("jelly", 120), ("characters", 1)] {
        let name = format!("{scene}-maps");
        let size = (320, 180);
        let maps = check_mode(&name, scene, steps, size, STRICT, ShadowMode::Maps);
        let volumes = capture(scene, steps, size, ShadowMode::Volumes);
        let report = flip_compare(&volumes, &maps).unwrap_or_else(|e| panic!("{name}: {e}"));
        eprintln!(
            "{scene}: maps vs volumes FLIP mean {:.5} p99 {:.4}",
            report.mean, report.p99
        );
        assert!(
            report.mean < 0.01,
            "{scene}: maps and volumes differ: mean {}",
            report.mean
        );
    }
}
