//! The glTF loader on small files written here: interpolation modes, a 3-level hierarchy,
//! 4-weight vertices, bad files with their messages; and the project's own character.

use glam::{Mat4, Quat, Vec3, Vec4};
use serde_json::json;
use wobble::model::glb::BufferBuilder;
use wobble::model::{
    character, load_model, Interpolation, Model, ModelError, SkinScratch, MAX_JOINTS, NO_RESOURCES,
};

fn load(name: &str, bytes: &[u8]) -> Result<Model, ModelError> {
    load_model(name, bytes, NO_RESOURCES)
}

/// A 3-level chain (root -> middle -> tip, 1 m apart up y) skinning one triangle whose first
/// vertex has four weights; one clip with a LINEAR translation, a STEP scale and a
/// CUBICSPLINE rotation. `weights` overrides the first vertex's weights.
fn chain_file(weights: [f32; 4], joint_count: usize) -> Vec<u8> {
    let mut buf = BufferBuilder::default();
    let positions = [0.0, 0.5, 0.0, 0.1, 1.5, 0.0, 0.0, 2.5, 0.1];
    let position = buf.floats(&positions, "VEC3", true, true);
    let joints = buf.joints(&[[0, 1, 2, 1], [1, 0, 0, 0], [2, 0, 0, 0]]);
    let mut all_weights = weights.to_vec();
    all_weights.extend([1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let weight = buf.floats(&all_weights, "VEC4", true, false);
    let indices = buf.indices(&[0, 1, 2]);
    let inverse: Vec<f32> = (0..joint_count)
        .flat_map(|j| {
            Mat4::from_translation(Vec3::new(0.0, -(j.min(2) as f32), 0.0)).to_cols_array()
        })
        .collect();
    let inverse = buf.floats(&inverse, "MAT4", false, false);
    let times = buf.floats(&[0.0, 1.0, 2.0], "SCALAR", false, true);
    let translations = buf.floats(
        &[0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 2.0, 4.0, 0.0],
        "VEC3",
        false,
        false,
    );
    let scales = buf.floats(
        &[1.0, 1.0, 1.0, 3.0, 3.0, 3.0, 5.0, 5.0, 5.0],
        "VEC3",
        false,
        false,
    );
    // CUBICSPLINE: (in-tangent, value, out-tangent) per key; zero tangents ease in and out.
    let q1 = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2).to_array();
    let mut spline = Vec::new();
    for value in [[0.0, 0.0, 0.0, 1.0], q1, q1] {
        spline.extend([0.0; 4]);
        spline.extend(value);
        spline.extend([0.0; 4]);
    }
    let rotations = buf.floats(&spline, "VEC4", false, false);
    let mut nodes = vec![
        json!({ "name": "root", "children": [1] }),
        json!({ "name": "middle", "translation": [0.0, 1.0, 0.0], "children": [2] }),
        json!({ "name": "tip", "translation": [0.0, 1.0, 0.0] }),
        json!({ "name": "mesh", "mesh": 0, "skin": 0 }),
    ];
    // Extra joints (beyond the chain) for the joint-limit case.
    let mut joint_nodes: Vec<usize> = vec![0, 1, 2];
    for j in 3..joint_count {
        nodes.push(json!({ "name": format!("extra {j}") }));
        joint_nodes.push(nodes.len() - 1);
    }
    let doc = json!({
        "asset": { "version": "2.0" },
        "scene": 0,
        "scenes": [{ "nodes": (0..nodes.len()).filter(|&n| n == 0 || n >= 3).collect::<Vec<_>>() }],
        "nodes": nodes,
        "meshes": [{ "name": "tri", "primitives": [{ "attributes": { "POSITION": position, "JOINTS_0": joints, "WEIGHTS_0": weight }, "indices": indices }] }],
        "skins": [{ "joints": joint_nodes, "inverseBindMatrices": inverse }],
        "animations": [{ "name": "move", "samplers": [
            { "input": times, "output": translations, "interpolation": "LINEAR" },
            { "input": times, "output": scales, "interpolation": "STEP" },
            { "input": times, "output": rotations, "interpolation": "CUBICSPLINE" },
        ], "channels": [
            { "sampler": 0, "target": { "node": 0, "path": "translation" } },
            { "sampler": 1, "target": { "node": 1, "path": "scale" } },
            { "sampler": 2, "target": { "node": 2, "path": "rotation" } },
        ] }],
    });
    buf.finish(doc)
}

fn good_chain() -> Vec<u8> {
    chain_file([1.0, 1.0, 1.0, 1.0], 3)
}

#[test]
fn every_interpolation_mode_samples_as_the_spec_says() {
    let model = load("chain.glb", &good_chain()).expect("loads");
    let clip = &model.clips[model.clip("move").expect("clip")];
    assert_eq!(clip.duration, 2.0);
    let modes: Vec<Interpolation> = clip.channels.iter().map(|c| c.interpolation).collect();
    assert_eq!(
        modes,
        [
            Interpolation::Linear,
            Interpolation::Step,
            Interpolation::CubicSpline
        ]
    );
    let mut pose = model.rest_pose();
    clip.sample_into(0.5, false, &mut pose);
    // LINEAR: halfway from 0 to (2, 0, 0).
    assert!((pose.nodes[0].translation - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-6);
    // STEP: holds the first key's value until the second.
    assert_eq!(pose.nodes[1].scale, Vec3::ONE);
    // CUBICSPLINE with zero tangents: the Hermite ease 3s^2 - 2s^3 = 0.5 at s = 0.5, then normalised.
    let q1 = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let expected = Quat::from_vec4((Vec4::from(Quat::IDENTITY) + Vec4::from(q1)) * 0.5).normalize();
    assert!(pose.nodes[2].rotation.angle_between(expected) < 1e-5);
    clip.sample_into(1.25, false, &mut pose);
    assert_eq!(pose.nodes[1].scale, Vec3::splat(3.0));
    // Past the end: clamped, or wrapped when looping.
    clip.sample_into(9.0, false, &mut pose);
    assert!((pose.nodes[0].translation - Vec3::new(2.0, 4.0, 0.0)).length() < 1e-6);
    clip.sample_into(2.5, true, &mut pose);
    assert!((pose.nodes[0].translation - Vec3::new(1.0, 0.0, 0.0)).length() < 1e-6);
}

#[test]
fn a_three_level_hierarchy_composes_and_four_weights_are_renormalised() {
    let model = load("chain.glb", &good_chain()).expect("loads");
    assert_eq!(model.nodes[2].parent, Some(1));
    assert_eq!(model.nodes[1].parent, Some(0));
    let mut globals = Vec::new();
    model.globals(&model.rest_pose(), &mut globals);
    assert!((globals[2].transform_point3(Vec3::ZERO) - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6);
    let skinning = model.meshes[0].skinning.as_ref().expect("skinned");
    assert_eq!(skinning.weights[0], [0.25; 4], "1 + 1 + 1 + 1 renormalised");
    assert_eq!(skinning.joints[0], [0, 1, 2, 1]);
    // At rest, skinning gives back the bind positions.
    let mut scratch = SkinScratch::default();
    scratch.pose(&model, 0, &model.rest_pose());
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    scratch.skin(&model.meshes[0], &mut positions, &mut normals);
    for (p, bind) in positions.iter().zip(&model.meshes[0].positions) {
        assert!((*p - *bind).length() < 1e-6, "{p} vs {bind}");
    }
    // Rotating the middle joint 90 degrees about z swings the tip's vertex about it.
    let mut pose = model.rest_pose();
    pose.nodes[1].rotation = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    scratch.pose(&model, 0, &pose);
    scratch.skin(&model.meshes[0], &mut positions, &mut normals);
    // Bind (0, 2.5, 0.1) is 1.5 above the middle joint at (0, 1, 0): it ends 1.5 to the -x side.
    assert!(
        (positions[2] - Vec3::new(-1.5, 1.0, 0.1)).length() < 1e-5,
        "{}",
        positions[2]
    );
}

/// The message of loading `bytes` as `name`, which must fail.
fn refused(name: &str, bytes: &[u8]) -> String {
    match load(name, bytes) {
        Ok(_) => panic!("{name} loaded"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_files_are_refused_with_the_file_the_place_and_the_problem() {
    let good = good_chain();
    let truncated = refused("cut.glb", &good[..good.len() - 40]);
    assert!(
        truncated.starts_with("cut.glb: the file: is ")
            && truncated.ends_with("the file is cut short"),
        "{truncated}"
    );
    let header = refused("header.glb", &good[..10]);
    assert!(
        header.contains("shorter than a .glb's 12-byte header"),
        "{header}"
    );
    // A chunk that runs past the end the header gives.
    let mut chunk = good.clone();
    chunk[12..16].copy_from_slice(&(good.len() as u32).to_le_bytes());
    let chunk = refused("chunk.glb", &chunk);
    assert!(
        chunk.contains("chunk 0 at byte 12 says it holds") && chunk.contains("past the file's end"),
        "{chunk}"
    );
    let mut magic = good.clone();
    magic[..4].copy_from_slice(b"gLTf");
    let magic = refused("magic.glb", &magic);
    assert!(
        magic.contains("must start with the magic `glTF`"),
        "{magic}"
    );
    assert_eq!(
        refused("empty.glb", &[]),
        "empty.glb: the file: is empty (0 bytes)"
    );
    // A clip's last key past an hour.
    let doc = glb_json(&good);
    let input = doc["animations"][0]["samplers"][0]["input"]
        .as_u64()
        .expect("input") as usize;
    let accessor = &doc["accessors"][input];
    let view = &doc["bufferViews"][accessor["bufferView"].as_u64().expect("view") as usize];
    let count = accessor["count"].as_u64().expect("count") as usize;
    let at = view["byteOffset"].as_u64().unwrap_or(0) as usize
        + accessor["byteOffset"].as_u64().unwrap_or(0) as usize
        + 4 * (count - 1);
    let json_len = u32::from_le_bytes([good[12], good[13], good[14], good[15]]) as usize;
    let mut long = good.clone();
    long[28 + json_len + at..32 + json_len + at].copy_from_slice(&1e9f32.to_le_bytes());
    let long = refused("long.glb", &long);
    assert!(
        long.contains("its last key is at 1000000000 s; a clip is at most 3600 s"),
        "{long}"
    );

    // An accessor whose range runs past its view.
    let mut doc = glb_json(&good);
    doc["accessors"][0]["count"] = json!(1000);
    let range = refused("range.glb", &rewrite(&good, &doc));
    assert!(
        range.contains("meshes[0].primitives[0] POSITION") && range.contains("do not fit"),
        "{range}"
    );

    let nan = refused("nan.glb", &chain_file([f32::NAN, 1.0, 1.0, 1.0], 3));
    assert!(
        nan.contains("WEIGHTS_0") && nan.contains("element 0 is not finite"),
        "{nan}"
    );

    let zero = refused("zero.glb", &chain_file([0.0; 4], 3));
    assert!(
        zero.contains("WEIGHTS_0") && zero.contains("vertex 0") && zero.contains("sum to 0"),
        "{zero}"
    );

    let many = refused("many.glb", &chain_file([1.0; 4], MAX_JOINTS + 1));
    assert!(
        many.contains("skins[0]") && many.contains(&format!("1 to {MAX_JOINTS}")),
        "{many}"
    );

    // A joint slot beyond the skin.
    let mut doc = glb_json(&good);
    doc["skins"][0]["joints"] = json!([0, 1]);
    let mut bytes = rewrite(&good, &doc);
    let slot = refused("slot.glb", &bytes);
    assert!(
        slot.contains("inverse bind matrices") || slot.contains("uses joint 2"),
        "{slot}"
    );
    doc["skins"][0]
        .as_object_mut()
        .expect("object")
        .remove("inverseBindMatrices");
    bytes = rewrite(&good, &doc);
    let slot = refused("slot.glb", &bytes);
    assert!(
        slot.contains("vertex 0 uses joint 2, and skin 0 has 2"),
        "{slot}"
    );

    // References the gltf crate would follow blindly (it panicked on these).
    for (edit, expected) in [
        (
            &(|d: &mut serde_json::Value| {
                d["animations"][0]["channels"][0]["target"]["node"] = json!(99)
            }) as &dyn Fn(&mut serde_json::Value),
            "animations[0].channels[0]: targets node 99, and there are 4",
        ),
        (
            &|d: &mut serde_json::Value| {
                d["animations"][0]["channels"][0]["target"]["path"] = json!("color")
            },
            "animates an unknown property",
        ),
        (
            &|d: &mut serde_json::Value| {
                d["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99)
            },
            "POSITION: names accessor 99",
        ),
        (
            &|d: &mut serde_json::Value| {
                d["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_1"] = json!(2)
            },
            "has WEIGHTS_1: at most four joint weights",
        ),
        (
            &|d: &mut serde_json::Value| d["asset"]["version"] = json!("3.0"),
            "asset.version: is `3.0`; only glTF 2.x is read",
        ),
        (
            &|d: &mut serde_json::Value| d["nodes"][1]["children"] = json!([1]),
            "nodes[1]: is its own child",
        ),
        (
            &|d: &mut serde_json::Value| {
                let node = d["nodes"][0].as_object_mut().expect("node");
                for key in ["translation", "rotation", "scale"] {
                    node.remove(key);
                }
                let flat = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0];
                node.insert("matrix".into(), json!(flat));
            },
            "nodes[0]: its matrix does not split into translation, rotation and scale (it is singular",
        ),
    ] {
        let mut doc = glb_json(&good);
        edit(&mut doc);
        let message = refused("ref.glb", &rewrite(&good, &doc));
        assert!(message.contains(expected), "{message}");
    }

    let json = refused("json.gltf", b"{ not json");
    assert!(json.starts_with("json.gltf: the file: "), "{json}");
}

/// The JSON chunk of a `.glb` written by `BufferBuilder`.
fn glb_json(glb: &[u8]) -> serde_json::Value {
    let len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]) as usize;
    serde_json::from_slice(&glb[20..20 + len]).expect("json chunk")
}

/// The same `.glb` with its JSON replaced by `doc`.
fn rewrite(glb: &[u8], doc: &serde_json::Value) -> Vec<u8> {
    let len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]) as usize;
    let bin_len =
        u32::from_le_bytes([glb[20 + len], glb[21 + len], glb[22 + len], glb[23 + len]]) as usize;
    let bin = &glb[28 + len..28 + len + bin_len];
    wobble::model::glb::write_glb(doc, bin)
}

#[test]
fn the_model_files_are_what_the_generators_write() {
    for (repo_path, generate) in wobble::model::GENERATED_MODELS {
        let path = format!("{}/{repo_path}", env!("CARGO_MANIFEST_DIR"));
        let committed = std::fs::read(&path)
            .unwrap_or_else(|e| panic!("{repo_path}: {e} (run `wobble assets`)"));
        assert!(
            committed == generate(),
            "{repo_path} is stale: run `wobble assets`"
        );
    }
}

#[test]
fn the_character_has_its_skeleton_clips_and_a_closed_consistently_wound_body() {
    let model = load("character.glb", &character::character_glb()).expect("loads");
    let joints = model.skins[0].joints.len();
    assert!((15..=25).contains(&joints), "{joints} joints");
    let names: Vec<&str> = model.clips.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["idle", "walk", "run", "jump"]);
    let mesh = &model.meshes[0];
    assert!(mesh.colors.is_some() && mesh.skinning.is_some());
    // Closed and consistently wound: weld by position, then every directed edge has exactly
    // one opposite twin.
    let key = |i: u32| mesh.positions[i as usize].to_array().map(f32::to_bits);
    let mut edges = std::collections::HashMap::new();
    for t in mesh.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *edges.entry((key(a), key(b))).or_insert(0) += 1;
        }
    }
    for (&(a, b), &count) in &edges {
        assert_eq!(count, 1, "edge used twice in one direction");
        assert_eq!(edges.get(&(b, a)), Some(&1), "open edge");
    }
    // Every clip moves the figure, and walking moves the feet more than idling does.
    let mut scratch = SkinScratch::default();
    let foot = |model: &Model, clip: usize, t: f32, scratch: &mut SkinScratch| {
        let mut pose = model.rest_pose();
        model.clips[clip].sample_into(t, true, &mut pose);
        scratch.pose(model, 0, &pose);
        scratch.globals[15].transform_point3(Vec3::ZERO)
    };
    let walk = model.clip("walk").expect("walk");
    let idle = model.clip("idle").expect("idle");
    let step =
        (foot(&model, walk, 0.25, &mut scratch) - foot(&model, walk, 0.75, &mut scratch)).length();
    let sway =
        (foot(&model, idle, 0.5, &mut scratch) - foot(&model, idle, 1.5, &mut scratch)).length();
    assert!(
        step > 0.3 && sway < 0.05,
        "walk stride {step} m, idle sway {sway} m"
    );
}

#[test]
fn files_next_to_a_gltf_are_found_by_percent_encoded_name_and_never_outside_its_folder() {
    use wobble::model::load_model_file;
    let dir = std::env::temp_dir().join(format!("wobble-gltf-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sub")).expect("dir");
    // A .gltf whose buffer is the chain's binary chunk in a file with a space in its name.
    let good = good_chain();
    let len = u32::from_le_bytes([good[12], good[13], good[14], good[15]]) as usize;
    let bin_len = u32::from_le_bytes([
        good[20 + len],
        good[21 + len],
        good[22 + len],
        good[23 + len],
    ]) as usize;
    std::fs::write(
        dir.join("sub/tri space.bin"),
        &good[28 + len..28 + len + bin_len],
    )
    .expect("bin");
    let mut doc = glb_json(&good);
    doc["buffers"][0]["uri"] = json!("sub/tri%20space.bin");
    std::fs::write(dir.join("model.gltf"), doc.to_string()).expect("gltf");
    let model = load_model_file(&dir.join("model.gltf")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.meshes.len(), 1);
    for (uri, expected) in [
        ("../outside.bin", "outside the model's folder"),
        ("/etc/passwd", "not a file name next to the model"),
    ] {
        doc["buffers"][0]["uri"] = json!(uri);
        std::fs::write(dir.join("bad.gltf"), doc.to_string()).expect("gltf");
        let message = load_model_file(&dir.join("bad.gltf"))
            .expect_err("refused")
            .to_string();
        assert!(message.contains(expected), "{message}");
    }
    #[cfg(unix)]
    {
        std::os::unix::fs::symlink("/etc/hostname", dir.join("link.bin")).expect("symlink");
        doc["buffers"][0]["uri"] = json!("link.bin");
        std::fs::write(dir.join("link.gltf"), doc.to_string()).expect("gltf");
        let message = load_model_file(&dir.join("link.gltf"))
            .expect_err("refused")
            .to_string();
        assert!(message.contains("outside the model's folder"), "{message}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_deep_hierarchy_loads_in_linear_time() {
    // 20 000 nodes in one chain: the parents-first order once took seconds (quadratic).
    let nodes: Vec<serde_json::Value> = (0..20_000)
        .map(|i| {
            if i + 1 < 20_000 {
                json!({ "children": [i + 1] })
            } else {
                json!({})
            }
        })
        .collect();
    let doc =
        json!({ "asset": { "version": "2.0" }, "nodes": nodes, "scenes": [{ "nodes": [0] }] });
    let model = load("deep.gltf", doc.to_string().as_bytes()).expect("loads");
    assert_eq!(model.order.len(), 20_000);
    assert_eq!(model.nodes[19_999].parent, Some(19_998));
}

#[test]
fn a_character_draws_every_primitive_of_its_skinned_mesh() {
    // The character as an exporter with two materials writes it: its triangles in two
    // primitives of one mesh, on one node and skin.
    let mut model = load("character.glb", &character::character_glb()).expect("loads");
    let whole = model.meshes[0].clone();
    let half = whole.indices.len() / 6 * 3;
    let (mut top, mut rest) = (whole.clone(), whole.clone());
    top.indices.truncate(half);
    rest.indices.drain(..half);
    rest.colors = None;
    model.meshes = vec![top, rest];
    let joined = model.joined_skinned(0).expect("skinned");
    assert_eq!(joined.indices.len(), whole.indices.len(), "every triangle");
    assert_eq!(joined.positions.len(), 2 * whole.positions.len());
    let colors = joined.colors.as_ref().expect("colours kept");
    assert_eq!(
        colors[whole.positions.len()],
        glam::Vec4::ONE,
        "white where none"
    );
    let drawn = wobble::render::skinned::skin_vertices_of(&joined);
    assert_eq!(drawn.cap_indices, whole.indices.len());
    assert!(drawn.closed, "the two halves close the body again");
}
