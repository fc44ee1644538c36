//! Soft bodies from glTF meshes: the project's jelly welds its split seams into a closed body,
//! open, non-manifold and flipped meshes are refused with the edge named (unless `open`),
//! scenes load model files relative to themselves, a jelly names one mesh of a file, a
//! character comes from a file too, and the blob squashes on landing and springs back.

use glam::Vec3;
use serde_json::json;
use std::path::{Path, PathBuf};
use wobble::game::Game;
use wobble::model::glb::BufferBuilder;
use wobble::model::jelly::JELLY_WELDED_POINTS;
use wobble::scene::{load_scene, parse_scene};

/// A fresh folder under the target directory.
fn folder(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("test folder");
    dir
}

/// A named mesh: positions and triangles.
type NamedMesh<'a> = (&'a str, &'a [[f32; 3]], &'a [u32]);

/// A `.glb` of named meshes.
fn glb(meshes: &[NamedMesh]) -> Vec<u8> {
    let mut buf = BufferBuilder::default();
    let mut gltf_meshes = Vec::new();
    for (name, positions, indices) in meshes {
        let flat: Vec<f32> = positions.iter().flatten().copied().collect();
        let position = buf.floats(&flat, "VEC3", true, true);
        let index = buf.indices(indices);
        gltf_meshes.push(json!({ "name": name, "primitives": [{ "attributes": { "POSITION": position }, "indices": index }] }));
    }
    let nodes: Vec<_> = (0..meshes.len())
        .map(|i| json!({ "name": format!("node{i}"), "mesh": i, "translation": [3.0 * i as f32, 0, 0] }))
        .collect();
    buf.finish(json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": (0..meshes.len()).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": gltf_meshes,
    }))
}

/// A unit cube's corners and its twelve outward-wound triangles.
const CUBE: [[f32; 3]; 8] = [
    [-0.5, -0.5, -0.5],
    [0.5, -0.5, -0.5],
    [0.5, 0.5, -0.5],
    [-0.5, 0.5, -0.5],
    [-0.5, -0.5, 0.5],
    [0.5, -0.5, 0.5],
    [0.5, 0.5, 0.5],
    [-0.5, 0.5, 0.5],
];
const CUBE_TRIS: [u32; 36] = [
    0, 2, 1, 0, 3, 2, // -z
    4, 5, 6, 4, 6, 7, // +z
    0, 1, 5, 0, 5, 4, // -y
    3, 7, 6, 3, 6, 2, // +y
    0, 4, 7, 0, 7, 3, // -x
    1, 2, 6, 1, 6, 5, // +x
];

/// A scene file in `dir` with one jelly (extra fields `jelly`) and `extra` top-level fields.
fn scene_file(dir: &Path, jelly: &str, extra: &str) -> String {
    let text = format!(
        r#"{{ "name": "mesh-jelly",
  "camera": {{ "eye": [0, 2, 4], "target": [0, 0.5, 0], "fov_y_degrees": 45 }},
  "sun": {{ "direction": [-0.4, -1, -0.3], "color": [1, 1, 1], "intensity": 2 }},
  "ambient": {{ "sky": [0.5, 0.6, 0.8], "ground": [0.3, 0.3, 0.3], "intensity": 0.5 }},
  "ground": {{ "half_size": 8, "color": [0.5, 0.6, 0.4], "tile": 1 }},
  "world": {{ "gravity": [0, -9.81, 0], "fixed_dt": 0.008333333 }},
  "jellies": [ {{ "centre": [0, 1, 0], "size": 0.8, "color": [0.3, 0.7, 0.9], {jelly} }} ]
  {extra} }}"#
    );
    let path = dir.join("scene.json");
    std::fs::write(&path, text).expect("scene file");
    path.display().to_string()
}

fn build(scene: &str) -> Result<Game, String> {
    let desc = load_scene(scene).map_err(|e| e.to_string())?;
    Game::new(desc).map_err(|e| e.to_string())
}

fn surface_particles(g: &Game) -> usize {
    g.bodies[0].surface_particles
}

#[test]
fn the_jelly_model_welds_its_seams_into_a_closed_body() {
    let model = wobble::model::builtin_model("jelly").expect("built in");
    let vertices = model.meshes[0].positions.len();
    assert!(vertices > JELLY_WELDED_POINTS, "the file has split seams");
    let dir = folder("jelly-welds");
    for mesh in ["jelly", "assets/models/jelly.glb"] {
        let g = build(&scene_file(&dir, &format!(r#""mesh": "{mesh}""#), "")).expect("builds");
        assert_eq!(
            surface_particles(&g),
            JELLY_WELDED_POINTS,
            "{mesh}: {vertices} file vertices weld to the closed blob's points"
        );
    }
}

#[test]
fn open_non_manifold_and_flipped_meshes_are_refused_with_the_edge_named() {
    let dir = folder("jelly-refused");
    let open = &CUBE_TRIS[..30];
    let mut flipped = CUBE_TRIS;
    flipped.swap(1, 2);
    let mut fin: Vec<u32> = CUBE_TRIS.to_vec();
    fin.extend([0, 1, 6]);
    let mut inside_out = CUBE_TRIS;
    for t in inside_out.chunks_exact_mut(3) {
        t.swap(1, 2);
    }
    for (file, tris, words) in [
        // The edge in the file's coordinates (the cube's corners at +-0.5), not the scene's.
        (
            "open.glb",
            open,
            "is open: the edge from (0.5000, -0.5000, -0.5000)",
        ),
        ("flipped.glb", &flipped[..], "flipped face"),
        ("fin.glb", &fin[..], "not manifold"),
        ("inside-out.glb", &inside_out[..], "is inside out"),
    ] {
        std::fs::write(dir.join(file), glb(&[("box", &CUBE, tris)])).expect("write");
        let scene = scene_file(&dir, &format!(r#""mesh": "{file}""#), "");
        let err = build(&scene)
            .err()
            .unwrap_or_else(|| panic!("{file} built"));
        // The scene file first, then the body, then the problem.
        assert!(
            err.starts_with(&format!("{scene}: jellies[0] (mesh `{file}`)")) && err.contains(words),
            "{file}: {err}"
        );
    }
    // `open` builds it anyway.
    let g = build(&scene_file(&dir, r#""mesh": "open.glb", "open": true"#, "")).expect("builds");
    assert_eq!(surface_particles(&g), 8);
}

#[test]
fn a_closed_file_mesh_builds_and_the_scene_names_one_of_its_meshes() {
    let dir = folder("jelly-nodes");
    let tetra: [[f32; 3]; 4] = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let tetra_tris = [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3];
    std::fs::create_dir_all(dir.join("models")).expect("models folder");
    std::fs::write(
        dir.join("models/two.glb"),
        glb(&[("box", &CUBE, &CUBE_TRIS), ("spike", &tetra, &tetra_tris)]),
    )
    .expect("write");
    let path = scene_file(&dir, r#""mesh": "models/two.glb""#, "");
    assert_eq!(surface_particles(&build(&path).expect("first mesh")), 8);
    for node in ["spike", "node1"] {
        let path = scene_file(
            &dir,
            &format!(r#""mesh": "models/two.glb", "node": "{node}""#),
            "",
        );
        let g = build(&path).expect("named mesh");
        assert_eq!(surface_particles(&g), 4, "{node}");
        // Centred on the jelly's centre and scaled to its size, wherever the file put it.
        let mesh = g.world.mesh(g.bodies[0].handle).expect("body");
        let (lo, hi) = mesh.particles.pos[..4]
            .iter()
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        assert!(((hi - lo).max_element() - 0.8).abs() < 1e-5, "{lo} {hi}");
        assert!((0.5 * (lo + hi) - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-5);
    }
    let path = scene_file(&dir, r#""mesh": "models/two.glb", "node": "tail""#, "");
    let err = build(&path).expect_err("no such mesh");
    assert!(
        err.contains("`jellies[0].node` is `tail`") && err.contains("its meshes are box, spike"),
        "{err}"
    );
}

#[test]
fn missing_and_unreachable_model_files_name_the_field_and_the_file() {
    let dir = folder("jelly-missing");
    let err = build(&scene_file(&dir, r#""mesh": "nowhere.glb""#, "")).expect_err("fails");
    assert!(
        err.contains("`jellies[0].mesh`") && err.contains("nowhere.glb"),
        "{err}"
    );
    // Text without a file: only built-in models.
    let text =
        std::fs::read_to_string(scene_file(&dir, r#""mesh": "blob.glb""#, "")).expect("read");
    let err = parse_scene("typed.json", &text)
        .expect_err("no files")
        .to_string();
    assert!(err.contains("model files load with a scene file"), "{err}");
    // A shape and a mesh at once, or neither.
    let err =
        build(&scene_file(&dir, r#""mesh": "jelly", "shape": "cube""#, "")).expect_err("both");
    assert!(err.contains("a jelly is one or the other"), "{err}");
    let err = build(&scene_file(&dir, r#""normals": "face""#, "")).expect_err("neither");
    assert!(err.contains("give `shape` (cube, ball) or `mesh`"), "{err}");
    // A misspelt built-in name is not taken for a file.
    let err = build(&scene_file(&dir, r#""mesh": "Jelly""#, "")).expect_err("no such model");
    assert!(
        err.contains("is `Jelly`, neither a built-in model (character, jelly) nor a .glb"),
        "{err}"
    );
    // All vertices at one point.
    let point = [[0.25f32, 0.25, 0.25]; 8];
    std::fs::write(dir.join("point.glb"), glb(&[("dot", &point, &CUBE_TRIS)])).expect("write");
    let err = build(&scene_file(&dir, r#""mesh": "point.glb""#, "")).expect_err("zero size");
    assert!(err.contains("is too small to scale to `size`"), "{err}");
}

#[test]
fn a_character_and_the_players_model_come_from_files_too() {
    let dir = folder("character-file");
    std::fs::write(
        dir.join("hero.glb"),
        wobble::model::character::character_glb(),
    )
    .expect("write");
    let extra = r#", "player": { "spawn": [2, 0, 2], "model": "hero.glb" },
        "characters": [ { "model": "hero.glb", "position": [-2, 0, 0], "clip": "walk" } ]"#;
    let g = build(&scene_file(&dir, r#""shape": "ball""#, extra)).expect("builds");
    assert!(g.avatar.is_some());
    assert_eq!(g.characters.len(), 1);
    // A model without walking clips cannot walk.
    std::fs::write(dir.join("box.glb"), glb(&[("box", &CUBE, &CUBE_TRIS)])).expect("write");
    let extra = r#", "player": { "spawn": [2, 0, 2], "model": "box.glb" }"#;
    let err = build(&scene_file(&dir, r#""shape": "ball""#, extra)).expect_err("fails");
    assert!(err.contains("`player.model`"), "{err}");
}

#[test]
fn the_blob_squashes_on_landing_and_springs_back() {
    let mut g = Game::new(load_scene("blob").expect("blob")).expect("builds");
    let dt = g.scene.world.fixed_dt;
    let shape = |g: &Game| {
        let mesh = g.world.mesh(g.bodies[0].handle).expect("body");
        let (lo, hi) = mesh
            .particles
            .pos
            .iter()
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let size = hi - lo;
        size.y / size.x.max(size.z)
    };
    let rest = shape(&g);
    let mut flattest = rest;
    for _ in 0..(1.0 / dt) as u32 {
        g.step(dt);
        flattest = flattest.min(shape(&g));
    }
    for _ in 0..(4.0 / dt) as u32 {
        g.step(dt);
    }
    let settled = shape(&g);
    println!("blob height/width: rest {rest:.3}, flattest {flattest:.3}, after 5 s {settled:.3}");
    assert!(
        flattest < 0.85 * rest,
        "squashed only to {flattest:.3} from {rest:.3}"
    );
    assert!(
        settled > 0.9 * rest,
        "stayed flat: {settled:.3} of {rest:.3}"
    );
}

#[test]
fn a_mirrored_node_keeps_its_faces_pointing_out() {
    // glTF: a transform with a negative determinant reverses the winding. The outward-wound
    // cube on a node scaled by -1 in x is a valid closed surface, not an inside-out one.
    let dir = folder("jelly-mirrored");
    let mut buf = BufferBuilder::default();
    let flat: Vec<f32> = CUBE.iter().flatten().copied().collect();
    let position = buf.floats(&flat, "VEC3", true, true);
    let index = buf.indices(&CUBE_TRIS);
    let file = buf.finish(json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "name": "mirror", "mesh": 0, "scale": [-1.0, 1.0, 1.0] }],
        "meshes": [{ "name": "box", "primitives": [{ "attributes": { "POSITION": position }, "indices": index }] }],
    }));
    std::fs::write(dir.join("mirror.glb"), file).expect("write");
    let g = build(&scene_file(&dir, r#""mesh": "mirror.glb""#, "")).expect("builds");
    assert_eq!(surface_particles(&g), 8);
}
