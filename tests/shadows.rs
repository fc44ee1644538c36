//! Shadow volumes, checked by what the pixels mean rather than against a reference image.

use wobble::app::{App, LoopConfig};
use wobble::platform::headless::{Headless, Rgba};
use wobble::scene::load_scene;

fn capture(scene: &str) -> Rgba {
    let scene = load_scene(scene).unwrap_or_else(|e| panic!("{e}"));
    let mut headless = Headless::new().unwrap_or_else(|e| panic!("needs a GPU adapter: {e}"));
    let app = App::new(scene, LoopConfig::default()).unwrap_or_else(|e| panic!("{e}"));
    headless
        .capture(&app, 320, 180)
        .unwrap_or_else(|e| panic!("{e}"))
}

fn luminance(image: &Rgba, x: u32, y: u32) -> f32 {
    let p = image.get_pixel(x, y).0;
    0.2126 * f32::from(p[0]) + 0.7152 * f32::from(p[1]) + 0.0722 * f32::from(p[2])
}

#[test]
fn camera_inside_the_wall_shadow_sees_near_ground_dark_and_far_ground_lit() {
    // The camera stands in the wall's shadow (z-fail handles a camera inside a volume; z-pass
    // would invert it). Bottom centre is shadowed ground, just below the horizon is lit ground.
    let image = capture("inside-shadow");
    let near = luminance(&image, 160, 175);
    let far = luminance(&image, 60, 80);
    assert!(
        near * 1.5 < far,
        "near ground {near} should be much darker than far ground {far}"
    );
}

#[test]
fn the_box_shadow_falls_away_from_the_sun() {
    // The sun shines towards -x: the ground left of the box is shadowed, right of it is lit.
    let image = capture("shadow-box");
    let left = luminance(&image, 135, 95);
    let right = luminance(&image, 215, 105);
    assert!(
        left * 1.5 < right,
        "shadowed ground {left} should be darker than lit ground {right}"
    );
}
