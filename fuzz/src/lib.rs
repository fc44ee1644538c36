//! Fuzz checks for Wobble's loaders and builders. Each takes raw bytes, feeds them to one entry
//! point and panics when an invariant breaks; libFuzzer drives them (`cargo xtask fuzz`, on
//! nightly) and `tests/corpus.rs` replays the committed corpus plus a fixed-seed random budget
//! on stable, inside `cargo test`.
//!
//! Invariants: nothing panics; every rejection is an error that names its source and the place
//! (file and field, or line and column); a scene that validates builds and steps with every
//! particle finite; a soft body that builds is finite, and each step that returns `Ok` leaves it
//! finite.

use arbitrary::{Arbitrary, Unstructured};
use glam::Vec3;
use serde_json::Value;
use wobble::game::{Game, Replay};
use wobble::physics::{build_soft_body, SoftBodyDesc, SpringKindParams, StepConfig, Stepper};
use wobble::scene::{parse_scene_bytes, shapes, SceneDesc, SceneError, BUILTIN_SCENES};

/// The name every input is loaded under; every error must start with it.
pub const SOURCE: &str = "fuzz.json";

/// What became of one input (the tests count these so a budget that only hits rejections shows).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Refused with an error that names its place.
    Rejected,
    /// Accepted, built and stepped.
    Accepted,
    /// Too short for the structure-aware decoder, or a replay naming a file.
    Skipped,
}

/// Raw bytes as a scene file.
pub fn scene_json(data: &[u8]) -> Outcome {
    match parse_scene_bytes(SOURCE, data) {
        Err(e) => {
            check_scene_error(&e);
            Outcome::Rejected
        }
        Ok(scene) => {
            build_and_step(scene);
            Outcome::Accepted
        }
    }
}

fn check_scene_error(e: &SceneError) {
    let text = e.to_string();
    assert!(
        text.starts_with(SOURCE),
        "the error does not name the file: {text}"
    );
    match e {
        SceneError::Parse { line, message, .. } => {
            assert!(*line >= 1 && !message.is_empty(), "no place: {text}");
            // serde's closing "expected TYPE"; the message may quote the file's own text.
            let rust_type = ["f32", "f64", "u8", "u16", "u32", "u64", "usize"]
                .iter()
                .any(|t| message.ends_with(&format!("expected {t}")))
                || message
                    .rsplit_once("expected struct ")
                    .is_some_and(|(_, n)| n.chars().all(|c| c.is_ascii_alphanumeric()));
            assert!(!rust_type, "Rust types: {text}");
        }
        SceneError::Invalid { field, problem, .. } => {
            assert!(!field.is_empty() && !problem.is_empty(), "no field: {text}");
        }
        SceneError::Io { .. } | SceneError::Unknown { .. } => panic!("bytes gave {text}"),
    }
}

fn build_and_step(scene: SceneDesc) {
    let dt = scene.world.fixed_dt;
    let mut game = match Game::new(scene) {
        Ok(game) => game,
        Err(e) => panic!("a scene that validated does not build: {e}"),
    };
    game.step(dt);
    for body in game.world.bodies() {
        let finite = game.world.mesh(body).map(|m| m.is_finite());
        assert!(
            finite.unwrap_or(true),
            "a validated scene went non-finite in one step"
        );
    }
}

/// One change to a built-in scene's JSON tree.
#[derive(Arbitrary, Debug)]
struct Edit {
    /// Which node (depth-first index, wrapped to the node count).
    node: u16,
    change: Change,
}

#[derive(Arbitrary, Debug)]
enum Change {
    Number(f64),
    Integer(i64),
    Small(i8),
    Text(String),
    Bool(bool),
    Null,
    EmptyArray,
    EmptyObject,
    /// Repeats the node in its array this many times (bigger scenes).
    Repeat(u8),
    /// Removes it from its object or array (missing fields).
    Remove,
    /// Renames its key (unknown fields).
    Rename(String),
}

/// A built-in scene with arbitrary edits: the structure stays scene-like, values go wild.
pub fn scene_structured(data: &[u8]) -> Outcome {
    match structured_scene(data) {
        Some(bytes) => scene_json(&bytes),
        None => Outcome::Skipped,
    }
}

/// The scene file a structure-aware input makes (to reproduce a finding as plain JSON).
pub fn structured_scene(data: &[u8]) -> Option<Vec<u8>> {
    let mut u = Unstructured::new(data);
    let base = u8::arbitrary(&mut u).ok()?;
    let edits = Vec::<Edit>::arbitrary(&mut u).ok()?;
    let (_, text) = BUILTIN_SCENES[usize::from(base) % BUILTIN_SCENES.len()];
    let Ok(mut json) = serde_json::from_str::<Value>(text) else {
        panic!("a built-in scene is not JSON");
    };
    for edit in edits.iter().take(16) {
        let count = count_nodes(&json);
        apply(&mut json, usize::from(edit.node) % count, &edit.change);
    }
    serde_json::to_vec(&json).ok()
}

fn count_nodes(v: &Value) -> usize {
    1 + match v {
        Value::Array(a) => a.iter().map(count_nodes).sum(),
        Value::Object(o) => o.values().map(count_nodes).sum(),
        _ => 0,
    }
}

/// Applies `change` to the node with depth-first index `target` (0 is the root, which is only
/// replaced). Returns how many nodes were passed, for the recursion.
fn apply(v: &mut Value, target: usize, change: &Change) {
    if target == 0 {
        if let Some(new) = replacement(change) {
            *v = new;
        }
        return;
    }
    let mut index = 1;
    visit_children(v, &mut index, target, change);
}

fn visit_children(v: &mut Value, index: &mut usize, target: usize, change: &Change) -> bool {
    let children = match v {
        Value::Array(a) => a.len(),
        Value::Object(o) => o.len(),
        _ => return false,
    };
    for i in 0..children {
        if *index == target {
            edit_child(v, i, change);
            return true;
        }
        *index += 1;
        let child = match v {
            Value::Array(a) => &mut a[i],
            Value::Object(o) => match o.values_mut().nth(i) {
                Some(c) => c,
                None => return false,
            },
            _ => return false,
        };
        if visit_children(child, index, target, change) {
            return true;
        }
    }
    false
}

fn edit_child(parent: &mut Value, i: usize, change: &Change) {
    match (parent, change) {
        (Value::Array(a), Change::Repeat(n)) => {
            let copy = a[i].clone();
            a.extend(std::iter::repeat_n(copy, usize::from(*n)));
        }
        (Value::Array(a), Change::Remove) => {
            a.remove(i);
        }
        (Value::Object(o), Change::Remove) => {
            if let Some(key) = o.keys().nth(i).cloned() {
                o.remove(&key);
            }
        }
        (Value::Object(o), Change::Rename(name)) => {
            if let Some(key) = o.keys().nth(i).cloned() {
                if let Some(value) = o.remove(&key) {
                    o.insert(name.clone(), value);
                }
            }
        }
        (Value::Array(a), change) => {
            if let Some(new) = replacement(change) {
                a[i] = new;
            }
        }
        (Value::Object(o), change) => {
            if let (Some(new), Some(slot)) = (replacement(change), o.values_mut().nth(i)) {
                *slot = new;
            }
        }
        _ => {}
    }
}

fn replacement(change: &Change) -> Option<Value> {
    Some(match change {
        Change::Number(x) => serde_json::Number::from_f64(*x).map_or(Value::Null, Value::Number),
        Change::Integer(n) => Value::from(*n),
        Change::Small(n) => Value::from(*n),
        Change::Text(s) => Value::from(s.as_str()),
        Change::Bool(b) => Value::from(*b),
        Change::Null => Value::Null,
        Change::EmptyArray => Value::Array(Vec::new()),
        Change::EmptyObject => Value::Object(serde_json::Map::new()),
        Change::Repeat(_) | Change::Remove | Change::Rename(_) => return None,
    })
}

/// A coordinate or parameter: mostly tame values, sometimes any bits at all.
#[derive(Arbitrary, Debug, Clone, Copy)]
enum Float {
    /// Millimetres (or thousandths) in ±32.
    Tame(i16),
    Raw(f32),
}

impl Float {
    fn get(self) -> f32 {
        match self {
            Float::Tame(n) => f32::from(n) / 1000.0,
            Float::Raw(x) => x,
        }
    }
}

/// Where a soup starts: nothing, or a built-in shape to break.
#[derive(Arbitrary, Debug)]
enum Base {
    Nothing,
    Cube(u8),
    Ball(u8),
    UvSphere(u8, u8),
}

#[derive(Arbitrary, Debug)]
struct Soup {
    base: Base,
    /// Extra vertices, millimetres in ±32 m.
    positions: Vec<[i16; 3]>,
    /// Extra triangles, wrapped to the vertex count.
    triangles: Vec<[u16; 3]>,
    /// Vertices moved by up to ±12.7 cm.
    jitter: Vec<(u16, [i8; 3])>,
    /// Triangles removed (holes) or turned over (inconsistent winding).
    removed: Vec<u16>,
    flipped: Vec<u16>,
    /// One coordinate replaced by any bits (NaN, infinity, 1e38...).
    raw_coordinate: Option<(u16, u8, Float)>,
    /// One index past the end; one stray index (a count not a multiple of 3).
    bad_index: Option<u16>,
    stray_index: bool,
    /// Builder parameters changed from the game jelly's (index into the list below).
    overrides: Vec<(u8, Float)>,
    steps: u8,
}

/// A random or broken triangle soup through the soft-body builder, then a few steps of the game
/// default.
pub fn soft_body_soup(data: &[u8]) -> Outcome {
    let Ok(soup) = Soup::arbitrary_take_rest(Unstructured::new(data)) else {
        return Outcome::Skipped;
    };
    let shape = match soup.base {
        Base::Nothing => None,
        Base::Cube(n) => Some(shapes::cube_grid(u32::from(n % 5) + 1)),
        Base::Ball(n) => Some(shapes::icosphere(u32::from(n % 3))),
        Base::UvSphere(s, r) => Some(shapes::uv_sphere(
            u32::from(s % 20) + 3,
            u32::from(r % 10) + 2,
        )),
    };
    let (mut positions, mut triangles): (Vec<Vec3>, Vec<[u32; 3]>) = match shape {
        Some(s) => (
            s.positions,
            s.indices
                .chunks_exact(3)
                .map(|t| [t[0], t[1], t[2]])
                .collect(),
        ),
        None => (Vec::new(), Vec::new()),
    };
    positions.extend(
        soup.positions
            .iter()
            .map(|p| Vec3::new(f32::from(p[0]), f32::from(p[1]), f32::from(p[2])) / 1000.0),
    );
    if positions.is_empty() {
        return Outcome::Skipped;
    }
    let n = positions.len() as u32;
    for &(at, d) in &soup.jitter {
        let moved = Vec3::new(f32::from(d[0]), f32::from(d[1]), f32::from(d[2])) / 1000.0;
        let at = usize::from(at) % positions.len();
        positions[at] += moved;
    }
    if let Some((at, axis, value)) = soup.raw_coordinate {
        let at = usize::from(at) % positions.len();
        positions[at][usize::from(axis % 3)] = value.get();
    }
    triangles.extend(soup.triangles.iter().map(|t| t.map(|i| u32::from(i) % n)));
    for &at in &soup.flipped {
        if let Some(t) = triangles.get_mut(usize::from(at)) {
            t.swap(1, 2);
        }
    }
    for &at in &soup.removed {
        if usize::from(at) < triangles.len() {
            triangles.swap_remove(usize::from(at));
        }
    }
    let mut indices: Vec<u32> = triangles.into_iter().flatten().collect();
    if let Some(at) = soup.bad_index {
        let at = usize::from(at) % (indices.len() + 1);
        indices.insert(at, n);
    }
    if soup.stray_index {
        indices.push(0);
    }
    let mut p = [
        0.05, 0.2, 1500.0, 0.5, 1500.0, 0.5, 750.0, 0.5, 0.5, 1e-5, 0.25,
    ];
    for &(which, value) in &soup.overrides {
        p[usize::from(which) % p.len()] = value.get();
    }
    let desc = SoftBodyDesc {
        particle_mass: p[0],
        centre_mass: p[1],
        surface: SpringKindParams::new(p[2], p[3]),
        diagonal: SpringKindParams::new(p[4], p[5]),
        volume: SpringKindParams::new(p[6], p[7]),
        crease_cos: p[8],
        weld_tolerance: p[9],
        scale: p[10],
        translation: Vec3::ZERO,
        // Half the inputs also go through the closed-surface check.
        require_closed: positions.len() % 2 == 0,
    };
    let mut body = match build_soft_body(&positions, &indices, &desc) {
        Err(e) => {
            assert!(!e.to_string().is_empty(), "an empty error");
            return Outcome::Rejected;
        }
        Ok(body) => body,
    };
    assert!(body.mesh.is_finite(), "the builder made a non-finite body");
    let Ok(mut stepper) = Stepper::new(StepConfig::game_default()) else {
        panic!("the game default does not validate");
    };
    for _ in 0..soup.steps % 8 {
        if stepper.step(&mut body.mesh).is_ok() {
            assert!(
                body.mesh.is_finite(),
                "a step returned Ok with a non-finite body"
            );
        }
    }
    Outcome::Accepted
}

/// Raw bytes as a replay file; one that parses plays up to 30 steps in its built-in scene.
pub fn replay(data: &[u8]) -> Outcome {
    let text = String::from_utf8_lossy(data);
    let replay = match Replay::parse(SOURCE, &text) {
        Err(e) => {
            let text = e.to_string();
            assert!(
                text.starts_with(SOURCE),
                "the error does not name the file: {text}"
            );
            assert!(
                !e.place.is_empty() && !e.problem.is_empty(),
                "no place: {text}"
            );
            return Outcome::Rejected;
        }
        Ok(replay) => replay,
    };
    let scene = replay.scene.clone().unwrap_or_else(|| "basic".into());
    // Files named by a fuzzed replay are not read.
    if !BUILTIN_SCENES.iter().any(|(name, _)| *name == scene) {
        return Outcome::Skipped;
    }
    if let Err(e) = wobble::app::run_replay(&scene, &replay, Some(30), |_, _| {}) {
        panic!("a replay that parsed does not play in a built-in scene: {e}");
    }
    Outcome::Accepted
}

/// The name glTF inputs are loaded under.
pub const GLTF_SOURCE: &str = "fuzz.gltf";

/// Raw bytes as a glTF file (JSON with embedded buffers, or binary): never a panic; a refusal
/// names the file; an accepted model samples every clip and skins every mesh without a panic.
pub fn gltf(data: &[u8]) -> Outcome {
    use wobble::model::{load_model, skin_vertices, SkinScratch, NO_RESOURCES};
    let model = match load_model(GLTF_SOURCE, data, NO_RESOURCES) {
        Err(e) => {
            let text = e.to_string();
            assert!(
                text.starts_with(GLTF_SOURCE),
                "error without the file: {text}"
            );
            return Outcome::Rejected;
        }
        Ok(model) => model,
    };
    let mut pose = model.rest_pose();
    let mut scratch = SkinScratch::default();
    let (mut positions, mut normals) = (Vec::new(), Vec::new());
    for clip in &model.clips {
        for t in [0.0, clip.duration * 0.37, clip.duration + 1.0] {
            clip.sample_into(t, true, &mut pose);
        }
    }
    for mesh in &model.meshes {
        let skin = mesh.skinning.as_ref().map_or(0, |s| s.skin);
        scratch.pose(&model, skin, &pose);
        skin_vertices(
            mesh,
            &scratch.globals,
            &scratch.joints,
            &mut positions,
            &mut normals,
        );
        assert_eq!(positions.len(), mesh.positions.len());
    }
    Outcome::Accepted
}
