//! The page's WebGL2 fallback runs on wgpu's GL backend, which guesses a texture's kind from its
//! shape. Native GL (EGL) takes the same path, so the shadow maps are checked on it here: a scene
//! with two point lights (12 face maps) must look the same with maps as with volumes. Its own
//! test binary, because it picks the backend through the process's environment.

use wobble::platform::headless::{flip_compare, Headless};
use wobble::render::ShadowMode;
use wobble::scene::load_scene;

#[test]
fn point_light_shadow_maps_work_on_the_gl_backend() {
    // The only test in this binary: nothing else reads the environment meanwhile.
    std::env::set_var("WGPU_BACKEND", "gl");
    let capture = |mode: ShadowMode| {
        let mut headless =
            Headless::new().unwrap_or_else(|e| panic!("this test needs a GL adapter: {e}"));
        assert_eq!(
            headless.ctx.backend_name(),
            "gl",
            "WGPU_BACKEND=gl was not honoured"
        );
        headless.renderer_mut().set_shadow_mode(mode);
        let scene = load_scene("two-lights").unwrap_or_else(|e| panic!("{e}"));
        headless
            .render_scene(scene, 0, 320, 180)
            .unwrap_or_else(|e| panic!("capture failed: {e}"))
    };
    let (maps, volumes) = (capture(ShadowMode::Maps), capture(ShadowMode::Volumes));
    let report = flip_compare(&volumes, &maps).unwrap_or_else(|e| panic!("{e}"));
    // Before the spare layer, every light read as shadowed: FLIP mean 0.45.
    assert!(
        report.mean < 0.01,
        "GL: maps and volumes differ: FLIP mean {:.4}, p99 {:.4}",
        report.mean,
        report.p99
    );
}
