//! Screenshot tests of the look: multisampled edges (silhouettes and stencil shadow edges),
//! the sky gradient, distance fog, the jelly's rim, and the level's flag without dark specks.
//! Each asserts a measured property of the capture, not only its likeness to a reference.

mod common;
use common::reference;

use image::RgbaImage;
use wobble::extract::Overlays;
use wobble::platform::headless::Headless;
use wobble::scene::{load_scene, parse_scene, CameraMode, SceneDesc};

fn capture(scene: SceneDesc, steps: u32, size: (u32, u32)) -> RgbaImage {
    capture_samples(scene, steps, size, 4)
}

fn capture_samples(scene: SceneDesc, steps: u32, size: (u32, u32), samples: u32) -> RgbaImage {
    render(&mut headless(samples), scene, steps, size)
}

/// A device and renderer; no adapter fails the test.
fn headless(samples: u32) -> Headless {
    Headless::with_samples(samples)
        .unwrap_or_else(|e| panic!("screenshot tests need a GPU adapter: {e}"))
}

fn render(
    headless: &mut Headless,
    scene: SceneDesc,
    steps: u32,
    (width, height): (u32, u32),
) -> RgbaImage {
    headless
        .render_scene(scene, steps, width, height)
        .unwrap_or_else(|e| panic!("capture failed: {e}"))
}

fn scene(json: &str) -> SceneDesc {
    parse_scene("test scene", json).unwrap_or_else(|e| panic!("{e}"))
}

fn luma(image: &RgbaImage, x: u32, y: u32) -> f32 {
    let p = image.get_pixel(x, y).0;
    0.299 * f32::from(p[0]) + 0.587 * f32::from(p[1]) + 0.114 * f32::from(p[2])
}

fn rgb(image: &RgbaImage, x: u32, y: u32) -> [f32; 3] {
    let p = image.get_pixel(x, y).0;
    [f32::from(p[0]), f32::from(p[1]), f32::from(p[2])]
}

fn distance(a: [f32; 3], b: [f32; 3]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f32>()
        .sqrt()
}

/// (blended, stepped) edge crossings along rows and columns: a strong contrast over two
/// pixels is blended when the pixel between lies clearly between its neighbours, stepped when
/// it equals one of them. One sample per pixel gives only stepped crossings.
fn edge_crossings(image: &RgbaImage) -> (usize, usize) {
    let (w, h) = image.dimensions();
    let (mut blended, mut stepped) = (0, 0);
    let mut look = |a: f32, m: f32, b: f32| {
        if (a - b).abs() > 40.0 {
            let between = (a.min(b) + 4.0..a.max(b) - 4.0).contains(&m);
            match between {
                true => blended += 1,
                false => stepped += 1,
            }
        }
    };
    for y in 1..h - 1 {
        for x in 1..w - 1 {
            look(
                luma(image, x - 1, y),
                luma(image, x, y),
                luma(image, x + 1, y),
            );
            look(
                luma(image, x, y - 1),
                luma(image, x, y),
                luma(image, x, y + 1),
            );
        }
    }
    (blended, stepped)
}

const SILHOUETTE_SCENE: &str = r#"{ "name": "msaa-silhouette",
    "camera": { "eye": [0.0, 4.0, 3.0], "target": [0.0, 0.0, 0.0], "fov_y_degrees": 40.0 },
    "sun": { "direction": [0.0, -1.0, 0.0], "color": [1, 1, 1], "intensity": 0.0 },
    "ambient": { "sky": [1, 1, 1], "ground": [1, 1, 1], "intensity": 1.0 },
    "ground": { "half_size": 30.0, "color": [0.9, 0.9, 0.9], "tile": 0.0 },
    "boxes": [ { "centre": [0, 0.3, 0], "half_extents": [0.6, 0.3, 0.6], "yaw_degrees": 23.0,
                 "color": [0.05, 0.05, 0.05] } ] }"#;

// Looking straight down at a plain ground; the only edges are the shadow of a box high above
// and behind the camera, so this measures the stencil test per sample.
const SHADOW_EDGE_SCENE: &str = r#"{ "name": "msaa-shadow",
    "camera": { "eye": [0.0, 3.0, 0.01], "target": [0.0, 0.0, 0.0], "fov_y_degrees": 50.0 },
    "sun": { "direction": [0.0, -1.0, 0.0], "color": [1, 1, 1], "intensity": 3.0 },
    "ambient": { "sky": [1, 1, 1], "ground": [1, 1, 1], "intensity": 0.05 },
    "ground": { "half_size": 30.0, "color": [0.8, 0.8, 0.8], "tile": 0.0 },
    "boxes": [ { "centre": [0, 6.0, 0], "half_extents": [0.5, 0.05, 0.5], "yaw_degrees": 23.0,
                 "color": [0.5, 0.5, 0.5] } ] }"#;

/// Share of strong edge crossings that are blended, at `samples` per pixel.
fn blended_share(json: &str, size: (u32, u32), samples: u32) -> f32 {
    let image = capture_samples(scene(json), 0, size, samples);
    let (blended, stepped) = edge_crossings(&image);
    assert!(blended + stepped > 100, "the edges are in view");
    blended as f32 / (blended + stepped) as f32
}

#[test]
fn silhouettes_are_multisampled() {
    // A dark box against a bright plain ground, no shadows in view.
    let (four, one) = (
        blended_share(SILHOUETTE_SCENE, (240, 160), 4),
        blended_share(SILHOUETTE_SCENE, (240, 160), 1),
    );
    println!("silhouette crossings blended: {four:.2} at 4x, {one:.2} at 1x");
    assert!(
        four > 0.3,
        "only {four:.2} of the silhouette crossings are blended at 4x"
    );
    assert!(
        one < 0.05,
        "{one:.2} blended with one sample: the measure is broken"
    );
}

#[test]
fn stencil_shadow_edges_are_multisampled() {
    let (four, one) = (
        blended_share(SHADOW_EDGE_SCENE, (200, 200), 4),
        blended_share(SHADOW_EDGE_SCENE, (200, 200), 1),
    );
    println!("shadow edge crossings blended: {four:.2} at 4x, {one:.2} at 1x");
    assert!(
        four > 0.3,
        "only {four:.2} of the shadow edge crossings are blended at 4x"
    );
    assert!(
        one < 0.05,
        "{one:.2} blended with one sample: the measure is broken"
    );
}

const SKY_SCENE: &str = r#"{ "name": "sky",
    "camera": { "eye": [0.0, 1.0, 6.0], "target": [0.0, 2.2, 0.0], "fov_y_degrees": 60.0 },
    "sun": { "direction": [0.3, -0.5, 1.0], "color": [1, 1, 1], "intensity": 2.0 },
    "ambient": { "sky": [0.5, 0.6, 0.8], "ground": [0.3, 0.3, 0.3], "intensity": 0.4 },
    "sky": { "zenith": [0.2, 0.4, 0.85], "horizon": [0.85, 0.88, 0.9], "fog_density": FOG },
    "ground": { "half_size": 200.0, "color": [0.4, 0.5, 0.35], "tile": 0.0 },
    "boxes": [ { "centre": [0, 1.0, -40.0], "half_extents": [3.0, 1.0, 0.5], "color": [0.1, 0.1, 0.1] } ] }"#;

fn sky_capture(fog: f32) -> RgbaImage {
    capture(
        scene(&SKY_SCENE.replace("FOG", &fog.to_string())),
        0,
        (160, 200),
    )
}

#[test]
fn sky_fades_from_the_horizon_to_the_zenith() {
    let image = sky_capture(0.0);
    let horizon = [0.85f32, 0.88, 0.9].map(|c| c * 255.0);
    let top = rgb(&image, 10, 0);
    // The lowest sky row, just above the far ground's edge (found by scanning up).
    let x = 10;
    let edge = (0..image.height())
        .rev()
        .find(|&y| distance(rgb(&image, x, y), horizon) < 30.0)
        .expect("the horizon is in view");
    let low = rgb(&image, x, edge);
    println!("top {top:?}, horizon row {edge} {low:?}");
    // The top row looks 41 degrees up: well on the way to the deep blue zenith.
    let blueness = |c: [f32; 3]| c[2] - c[0];
    assert!(
        blueness(top) > blueness(low) + 30.0,
        "bluer towards the zenith"
    );
    assert!(
        luma(&image, x, 0) < luma(&image, x, edge) - 20.0,
        "darker towards the zenith"
    );
    // A smooth gradient: no jump between neighbouring rows.
    for y in 1..edge {
        let jump = (luma(&image, x, y) - luma(&image, x, y - 1)).abs();
        assert!(
            jump < 6.0,
            "sky jumps by {jump} between rows {} and {y}",
            y - 1
        );
    }
}

#[test]
fn fog_fades_far_surfaces_into_the_horizon() {
    let (clear, foggy) = (sky_capture(0.0), sky_capture(0.04));
    let horizon = [0.85f32, 0.88, 0.9].map(|c| c * 255.0);
    // The far wall: the darkest pixel of the clear capture's middle column; the near ground:
    // the bottom row, 3 m away.
    let x = clear.width() / 2;
    let far_y = (0..clear.height())
        .min_by(|&a, &b| luma(&clear, x, a).total_cmp(&luma(&clear, x, b)))
        .expect("rows");
    let near_y = clear.height() - 1;
    let far = |i: &RgbaImage| distance(rgb(i, x, far_y), horizon);
    let near = |i: &RgbaImage| distance(rgb(i, x, near_y), horizon);
    println!(
        "far wall: {:.0} -> {:.0} from the horizon colour; near ground {:.0} -> {:.0}",
        far(&clear),
        far(&foggy),
        near(&clear),
        near(&foggy)
    );
    assert!(far(&clear) > 100.0, "the wall is dark without fog");
    // exp(-0.04 * 46 m) keeps 16 % of the wall's own light, exp(-0.04 * 3 m) 89 % of the
    // ground's.
    assert!(far(&foggy) < 0.25 * far(&clear), "fog hides the far wall");
    assert!(
        near(&foggy) > 0.6 * near(&clear),
        "fog barely touches the near ground"
    );
}

#[test]
fn jelly_has_a_bright_rim_where_a_plain_sphere_has_none() {
    // A static sphere (left) and a jelly ball (right) of the same colour, ambient light only,
    // seen level with their centres: the jelly's limbs reflect the sky (Fresnel).
    let json = r#"{ "name": "rim",
        "camera": { "eye": [0.0, 1.0, 5.0], "target": [0.0, 1.0, 0.0], "fov_y_degrees": 30.0 },
        "sun": { "direction": [0.0, -1.0, 0.0], "color": [1, 1, 1], "intensity": 0.0 },
        "ambient": { "sky": [0.7, 0.8, 1.0], "ground": [0.7, 0.8, 1.0], "intensity": 0.8 },
        "sky": { "zenith": [0.6, 0.7, 0.9], "horizon": [0.9, 0.92, 0.95] },
        "world": { "gravity": [0.0, 0.0, 0.0], "fixed_dt": 0.008333 },
        "ground": { "half_size": 30.0, "color": [0.5, 0.5, 0.5], "tile": 0.0 },
        "spheres": [ { "centre": [-0.7, 1.0, 0.0], "radius": 0.5, "color": [0.8, 0.2, 0.3] } ],
        "jellies": [ { "shape": "ball", "centre": [0.7, 1.0, 0.0], "size": 1.0,
                       "color": [0.8, 0.2, 0.3], "normals": "smooth" } ] }"#;
    let image = capture(scene(json), 0, (320, 160));
    let (w, h) = image.dimensions();
    let y = h / 2;
    // Along the middle row of each ball: its centre pixel and its brightest pixel near a limb.
    let ball = |from: u32, to: u32| {
        let inside: Vec<u32> = (from..to)
            .filter(|&x| {
                let [r, g, _] = rgb(&image, x, y);
                r > g + 30.0
            })
            .collect();
        let (first, last) = (inside[0], inside[inside.len() - 1]);
        let centre = luma(&image, (first + last) / 2, y);
        let limb = (first..first + 3)
            .chain(last - 2..=last)
            .map(|x| luma(&image, x, y))
            .fold(0.0, f32::max);
        (centre, limb)
    };
    let (plain_centre, plain_limb) = ball(0, w / 2);
    let (jelly_centre, jelly_limb) = ball(w / 2, w);
    println!("plain: centre {plain_centre:.0}, limb {plain_limb:.0}; jelly: centre {jelly_centre:.0}, limb {jelly_limb:.0}");
    assert!(
        plain_limb < plain_centre + 10.0,
        "a plain sphere has no rim"
    );
    assert!(
        jelly_limb > jelly_centre + 25.0,
        "the jelly's limb is brighter than its centre"
    );
}

/// The flag's red pixels (away from its hem and the post's shadow) and how many of them are
/// specks: darker than 0.6 of the flag's median, in a patch of such pixels that is small (under
/// 2000 pixels, a few triangles) and does not reach the view's edge, so a triangle shadowed on
/// its own counts and a fold's shading, which runs off the view, does not.
fn flag_specks(image: &RgbaImage) -> (usize, usize) {
    let (w, h) = image.dimensions();
    let red = |x: u32, y: u32| {
        let [r, g, b, _] = image.get_pixel(x, y).0.map(f32::from);
        r > 1.6 * g && r > 1.4 * b && (40..420).contains(&x) && y < 218
    };
    // A patch reaching the measured window's border goes on outside it: a fold's shadow, not a
    // speck (one cut by x = 40 read as a 1913-pixel speck).
    let border = |x: u32, y: u32| x == 40 || x == 419 || y == 217;
    let mut lumas: Vec<f32> = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if red(x, y) {
                lumas.push(luma(image, x, y));
            }
        }
    }
    lumas.sort_by(f32::total_cmp);
    let median = lumas[lumas.len() / 2];
    let dark = |x: u32, y: u32| red(x, y) && luma(image, x, y) < 0.6 * median;
    let mut seen = vec![false; (w * h) as usize];
    let mut specks = 0;
    let mut stack = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if seen[(y * w + x) as usize] || !dark(x, y) {
                continue;
            }
            // Flood the patch of dark pixels this one starts.
            let (mut size, mut edge) = (0, false);
            seen[(y * w + x) as usize] = true;
            stack.push((x, y));
            while let Some((px, py)) = stack.pop() {
                size += 1;
                edge |= px == 0 || py == 0 || px + 1 == w || border(px, py);
                let around = [
                    (px.wrapping_sub(1), py),
                    (px + 1, py),
                    (px, py.wrapping_sub(1)),
                    (px, py + 1),
                ];
                for (nx, ny) in around {
                    if nx < w && ny < h && !seen[(ny * w + nx) as usize] && dark(nx, ny) {
                        seen[(ny * w + nx) as usize] = true;
                        stack.push((nx, ny));
                    }
                }
            }
            if !edge && size < 2000 {
                specks += size;
            }
        }
    }
    (lumas.len(), specks)
}

/// The level with the orbit camera at `eye` looking at `target`, and the sun as its only light.
fn level_view(eye: [f32; 3], target: [f32; 3]) -> SceneDesc {
    let mut level = load_scene("level").unwrap_or_else(|e| panic!("{e}"));
    level.camera.eye = eye;
    level.camera.target = target;
    level.camera.fov_y_degrees = 40.0;
    level.camera.mode = Some(CameraMode::Orbit);
    level.point_lights.clear();
    // Without the walkers: one walks through the flag.
    level.characters.clear();
    level
}

#[test]
fn the_flag_has_no_dark_specks() {
    // The lower half of the flag after 4 s, in the sun. Its sheet is made of 10 cm triangles
    // whose wrinkles used to shadow their neighbours one triangle at a time.
    let image = capture(
        level_view([0.0, 0.9, 4.2], [-0.2, 0.6, 2.6]),
        480,
        (480, 300),
    );
    let (red, specks) = flag_specks(&image);
    let share = specks as f32 / red as f32;
    println!("flag: {red} pixels, {specks} specks ({share:.4})");
    assert!(red > 40_000, "the flag fills the view");
    // Measured: 0.0070 with the volume starting on the sheet, 0.0034 with the 6 cm offset (one
    // triangle of a deeper fold stays dark); 0.0014 once the resting contacts stopped throwing
    // particles off, the flag bulging towards the camera (counting every dark pixel, its
    // shaded top fold read as 0.0084).
    assert!(
        share < 0.005,
        "{specks} dark speck pixels on the flag ({share:.4})"
    );
    reference::check("look-flag", &image);
}

#[test]
fn the_tablecloth_drapes_over_the_boulder() {
    // Its physics is checked in game_level.rs; this is what it looks like after 4 s.
    let image = capture(
        level_view([-0.6, 2.6, -0.6], [-2.5, 1.3, -3.0]),
        480,
        (320, 200),
    );
    reference::check("look-boulder", &image);
}

/// Whether a pixel's colour is an overlay's.
type HueTest = fn([f32; 3]) -> bool;

fn capture_with(scene_name: &str, steps: u32, overlays: Overlays) -> RgbaImage {
    let scene = load_scene(scene_name).unwrap_or_else(|e| panic!("{e}"));
    let mut headless = headless(4);
    headless.set_overlays(overlays);
    render(&mut headless, scene, steps, (320, 180))
}

#[test]
fn each_debug_overlay_draws_lines_of_its_own_colour() {
    // The jelly scene after 1 s: a cube and a ball resting on the ground, a cloth on a sphere.
    let plain = capture_with("jelly", 120, Overlays::default());
    let hue: [(&str, HueTest); 4] = [
        ("springs", |[r, g, b]| r > 200.0 && g > 200.0 && b > 200.0),
        ("normals", |[r, g, b]| r > 170.0 && g > 150.0 && b < 0.6 * g),
        ("quadtree", |[r, g, b]| {
            g > 170.0 && g > 1.4 * r && g > 1.3 * b
        }),
        ("contacts", |[r, g, b]| {
            r > 170.0 && b > 170.0 && g < 0.6 * r
        }),
    ];
    for (name, matches) in hue {
        let mut overlays = Overlays::default();
        overlays.set(name, true).expect("a known overlay");
        let image = capture_with("jelly", 120, overlays);
        let (w, h) = image.dimensions();
        let mut drawn = 0;
        for y in 0..h {
            for x in 0..w {
                let (now, before) = (rgb(&image, x, y), rgb(&plain, x, y));
                if distance(now, before) > 40.0 && matches(now) {
                    drawn += 1;
                }
            }
        }
        println!("{name}: {drawn} pixels of its colour");
        assert!(drawn > 50, "{name} drew only {drawn} pixels of its colour");
    }
    let all = capture_with("jelly", 120, Overlays::ALL);
    reference::check("overlays-all", &all);
}

#[test]
fn the_huds_gpu_time_arrives_without_waiting() {
    let mut headless = headless(4);
    let (device, queue) = (headless.ctx.device.clone(), headless.ctx.queue.clone());
    assert!(
        headless.renderer_mut().enable_gpu_ms(&device, &queue),
        "lavapipe and desktop GPUs offer timestamp queries"
    );
    let scene = load_scene("jelly").unwrap_or_else(|e| panic!("{e}"));
    let mut app = wobble::app::App::new(scene, wobble::app::LoopConfig::default())
        .unwrap_or_else(|e| panic!("{e}"));
    let mut readings = Vec::new();
    for _ in 0..40 {
        app.step(1);
        headless
            .capture(&app, 160, 90)
            .unwrap_or_else(|e| panic!("capture failed: {e}"));
        // The page never waits; here a poll stands in for the browser's event loop.
        device
            .poll(wgpu::PollType::Poll)
            .unwrap_or_else(|e| panic!("{e}"));
        if let Some(ms) = headless.renderer_mut().gpu_ms() {
            if readings.last() != Some(&ms) {
                readings.push(ms);
            }
        }
    }
    println!("GPU times over 40 frames: {readings:?}");
    // Not one reading frozen in place: new frames' times keep arriving.
    assert!(
        readings.len() >= 5,
        "only {} readings arrived",
        readings.len()
    );
    assert!(readings.iter().all(|ms| *ms > 0.0 && ms.is_finite()));
}

#[test]
fn what_a_frame_does_not_need_is_skipped_and_counted() {
    // A point light far behind the camera, a box far out of view, no cloth, no player, shadow
    // volumes: one light pass, the out-of-view caster culled, no map pass, no overlay line.
    let json = r#"{ "name": "skipped",
        "camera": { "eye": [0.0, 2.0, 6.0], "target": [0.0, 0.5, 0.0], "fov_y_degrees": 45.0 },
        "sun": { "direction": [-0.3, -1.0, -0.2], "color": [1, 1, 1], "intensity": 2.0 },
        "point_lights": [ { "position": [0.0, 2.0, 60.0], "color": [1, 1, 1], "intensity": 5.0, "range": 8.0 } ],
        "ambient": { "sky": [0.6, 0.7, 0.9], "ground": [0.3, 0.3, 0.3], "intensity": 0.4 },
        "ground": { "half_size": 200.0, "color": [0.5, 0.5, 0.5], "tile": 1.0 },
        "boxes": [ { "centre": [0, 0.5, 0], "half_extents": [0.5, 0.5, 0.5], "color": [0.8, 0.4, 0.2] },
                   { "centre": [0, 0.5, 150.0], "half_extents": [0.5, 0.5, 0.5], "color": [0.8, 0.4, 0.2] } ] }"#;
    let mut headless = headless(4);
    render(&mut headless, scene(json), 0, (160, 90));
    let stats = *headless.renderer_mut().stats();
    println!("{stats:?}");
    assert_eq!(stats.lights_drawn, 1, "only the sun lights the view");
    assert_eq!(
        stats.lights_skipped, 1,
        "the point light behind the camera is skipped"
    );
    assert_eq!(stats.volume_draws, 1, "the box in view casts");
    assert!(
        stats.volumes_culled >= 1,
        "the box 150 m away casts nothing into the view"
    );
    assert_eq!(stats.map_passes, 0, "shadow volumes draw no shadow maps");
    assert_eq!(stats.overlay_lines, 0, "overlays are off");
    // Ambient, the sun's pass, the overlay resolve and tone mapping.
    assert_eq!(stats.passes, 4);
}

#[test]
fn a_character_out_of_view_and_casting_nothing_into_it_is_not_skinned() {
    // One character in view, one 150 m behind the camera (the sun's shadow falls away from
    // the view), one just out of view to the left whose shadow the sun throws into it.
    let json = r#"{ "name": "skinned-culling",
        "camera": { "eye": [0.0, 1.5, 5.0], "target": [0.0, 0.9, 0.0], "fov_y_degrees": 40.0 },
        "sun": { "direction": [1.0, -0.35, 0.0], "color": [1, 1, 1], "intensity": 2.0 },
        "ambient": { "sky": [0.6, 0.7, 0.9], "ground": [0.3, 0.3, 0.3], "intensity": 0.4 },
        "ground": { "half_size": 200.0, "color": [0.5, 0.5, 0.5], "tile": 1.0 },
        "characters": [
          { "model": "character", "position": [0, 0, 0], "clip": "idle" },
          { "model": "character", "position": [0, 0, 150], "clip": "walk" },
          { "model": "character", "position": [-6.5, 0, 0], "clip": "run" } ] }"#;
    let mut headless = headless(1);
    render(&mut headless, scene(json), 0, (160, 90));
    let stats = *headless.renderer_mut().stats();
    println!("{stats:?}");
    assert_eq!(
        stats.characters_skinned, 2,
        "the one in view and the one casting into it"
    );
    assert_eq!(stats.characters_skipped, 1, "the one behind the camera");
    // Only the one in view draws its surface (ambient and the sun's pass); both draw their
    // shadow volumes (the one to the left only casts).
    let model = wobble::model::builtin_model("character").expect("built in");
    let mesh = wobble::render::skinned::skin_vertices_of(&model.meshes[0]);
    let (surface, volume) = (mesh.cap_indices as u64, mesh.indices.len() as u64);
    assert_eq!(surface, 3 * 216);
    assert_eq!(stats.skinned_corners, 2 * surface + 2 * volume);
}

#[test]
fn a_mirrored_skeleton_draws_as_the_mirror_image() {
    // The character under a new root node scaled by -1 in x: every skin matrix mirrors, which
    // reverses its triangles' winding. It must look like the plain capture flipped left to
    // right (the surfaces cull back faces: without the shader's swap it shows its inside).
    // The ground is one tile, so the checker does not break the symmetry.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("mirrored-skeleton");
    std::fs::create_dir_all(&dir).expect("folder");
    let glb = wobble::model::character::character_glb();
    let len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]) as usize;
    let mut doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + len]).expect("json");
    let bin_len = u32::from_le_bytes([glb[20 + len], glb[21 + len], glb[22 + len], glb[23 + len]]);
    let bin = &glb[28 + len..28 + len + bin_len as usize];
    let roots = doc["scenes"][0]["nodes"].clone();
    let nodes = doc["nodes"].as_array_mut().expect("nodes");
    nodes.push(
        serde_json::json!({ "name": "mirror", "scale": [-1.0, 1.0, 1.0], "children": roots }),
    );
    let mirror = nodes.len() - 1;
    doc["scenes"][0]["nodes"] = serde_json::json!([mirror]);
    std::fs::write(
        dir.join("mirror.glb"),
        wobble::model::glb::write_glb(&doc, bin),
    )
    .expect("write");
    let capture_of = |model: Option<&str>| {
        let characters = model.map_or(String::new(), |m| {
            format!(r#"{{ "model": "{m}", "position": [0, 0, 0], "clip": "walk", "time": 0.3, "speed": 0 }}"#)
        });
        let json = format!(
            r#"{{ "name": "mirror-test",
            "camera": {{ "eye": [0.0, 1.0, 3.4], "target": [0.0, 0.9, 0.0], "fov_y_degrees": 40.0 }},
            "sun": {{ "direction": [0.0, -1.0, -0.6], "color": [1, 1, 1], "intensity": 2.0 }},
            "ambient": {{ "sky": [0.6, 0.7, 0.9], "ground": [0.3, 0.3, 0.3], "intensity": 0.4 }},
            "ground": {{ "half_size": 6.0, "color": [0.5, 0.5, 0.5], "tile": 1.0 }},
            "characters": [ {characters} ] }}"#
        );
        let path = dir.join(format!(
            "{}.json",
            model.unwrap_or("none").replace('.', "-")
        ));
        std::fs::write(&path, json).expect("scene");
        let scene = load_scene(&path.display().to_string()).unwrap_or_else(|e| panic!("{e}"));
        let mut headless = headless(1);
        headless
            .renderer_mut()
            .set_shadow_mode(wobble::render::ShadowMode::Maps);
        render(&mut headless, scene, 0, (160, 160))
    };
    let (empty, plain, mirrored) = (
        capture_of(None),
        capture_of(Some("character")),
        capture_of(Some("mirror.glb")),
    );
    // Only where the character (or its shadow) is: the ground's own pattern is not symmetric.
    let (w, h) = plain.dimensions();
    let covered = |x: u32, y: u32| distance(rgb(&plain, x, y), rgb(&empty, x, y)) > 12.0;
    let (mut as_mirror, mut as_is, mut pixels) = (0.0f32, 0.0f32, 0u32);
    for y in 0..h {
        for x in 0..w {
            if covered(x, y) {
                as_mirror += distance(rgb(&plain, x, y), rgb(&mirrored, w - 1 - x, y));
                as_is += distance(rgb(&plain, x, y), rgb(&mirrored, x, y));
                pixels += 1;
            }
        }
    }
    let (as_mirror, as_is) = (as_mirror / pixels as f32, as_is / pixels as f32);
    println!(
        "mirrored skeleton, over the character's {pixels} pixels: mean RGB difference {as_mirror:.2} from the plain capture flipped, {as_is:.2} from it unflipped"
    );
    assert!(pixels > 1000, "the character covers {pixels} pixels");
    assert!(
        as_mirror < 6.0,
        "the mirrored character is not the mirror image: {as_mirror}"
    );
    assert!(
        as_is > 2.0 * as_mirror,
        "the walk pose is not symmetric enough to tell"
    );
}
