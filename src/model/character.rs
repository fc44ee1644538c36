//! The project's own character, modelled and animated in code: a low-poly figure of closed
//! boxes on a 19-joint skeleton, with idle, walk, run and jump clips. `wobble assets` writes it
//! to `assets/models/character.glb`; a test regenerates it and compares the bytes.

use super::glb::BufferBuilder;
use glam::{Mat4, Quat, Vec3};
use serde_json::{json, Value};
use std::f32::consts::TAU;

/// Where the generated character lives in the repository.
pub const CHARACTER_PATH: &str = "assets/models/character.glb";

/// The skeleton: name, parent, offset from the parent in the bind pose (metres; the figure
/// stands on the origin facing +z, 1.71 m tall).
const JOINTS: [(&str, Option<usize>, [f32; 3]); 19] = [
    ("hips", None, [0.0, 0.92, 0.0]),
    ("spine", Some(0), [0.0, 0.12, 0.0]),
    ("chest", Some(1), [0.0, 0.2, 0.0]),
    ("neck", Some(2), [0.0, 0.2, 0.0]),
    ("head", Some(3), [0.0, 0.08, 0.0]),
    ("shoulder.L", Some(2), [0.12, 0.16, 0.0]),
    ("upper_arm.L", Some(5), [0.1, 0.0, 0.0]),
    ("forearm.L", Some(6), [0.0, -0.27, 0.0]),
    ("hand.L", Some(7), [0.0, -0.25, 0.0]),
    ("shoulder.R", Some(2), [-0.12, 0.16, 0.0]),
    ("upper_arm.R", Some(9), [-0.1, 0.0, 0.0]),
    ("forearm.R", Some(10), [0.0, -0.27, 0.0]),
    ("hand.R", Some(11), [0.0, -0.25, 0.0]),
    ("thigh.L", Some(0), [0.1, -0.04, 0.0]),
    ("shin.L", Some(13), [0.0, -0.42, 0.0]),
    ("foot.L", Some(14), [0.0, -0.42, 0.0]),
    ("thigh.R", Some(0), [-0.1, -0.04, 0.0]),
    ("shin.R", Some(16), [0.0, -0.42, 0.0]),
    ("foot.R", Some(17), [0.0, -0.42, 0.0]),
];

const SHIRT: [f32; 4] = [0.86, 0.42, 0.18, 1.0];
const TROUSERS: [f32; 4] = [0.16, 0.22, 0.42, 1.0];
const SKIN: [f32; 4] = [0.93, 0.7, 0.55, 1.0];
const SHOES: [f32; 4] = [0.12, 0.1, 0.09, 1.0];

/// One closed box of the body: its joint, centre and half size in the bind pose, colour
/// (linear), and whether the end nearest the parent joint bends with the parent (half and
/// half), so elbows and knees do not crack open.
struct Part {
    joint: usize,
    centre: [f32; 3],
    half: [f32; 3],
    color: [f32; 4],
    blend_top: bool,
}

const fn part(
    joint: usize,
    centre: [f32; 3],
    half: [f32; 3],
    color: [f32; 4],
    blend_top: bool,
) -> Part {
    Part {
        joint,
        centre,
        half,
        color,
        blend_top,
    }
}

const PARTS: [Part; 18] = [
    part(0, [0.0, 0.95, 0.0], [0.14, 0.08, 0.09], TROUSERS, false),
    part(1, [0.0, 1.1, 0.0], [0.13, 0.08, 0.085], SHIRT, false),
    part(2, [0.0, 1.3, 0.0], [0.16, 0.12, 0.1], SHIRT, false),
    part(3, [0.0, 1.47, 0.0], [0.04, 0.04, 0.04], SKIN, false),
    part(4, [0.0, 1.6, 0.0], [0.1, 0.11, 0.1], SKIN, false),
    part(5, [0.17, 1.39, 0.0], [0.06, 0.05, 0.06], SHIRT, false),
    part(6, [0.22, 1.265, 0.0], [0.05, 0.135, 0.05], SHIRT, true),
    part(7, [0.22, 1.005, 0.0], [0.045, 0.125, 0.045], SKIN, true),
    part(8, [0.22, 0.83, 0.0], [0.04, 0.05, 0.03], SKIN, false),
    part(9, [-0.17, 1.39, 0.0], [0.06, 0.05, 0.06], SHIRT, false),
    part(10, [-0.22, 1.265, 0.0], [0.05, 0.135, 0.05], SHIRT, true),
    part(11, [-0.22, 1.005, 0.0], [0.045, 0.125, 0.045], SKIN, true),
    part(12, [-0.22, 0.83, 0.0], [0.04, 0.05, 0.03], SKIN, false),
    part(13, [0.1, 0.67, 0.0], [0.07, 0.21, 0.07], TROUSERS, true),
    part(14, [0.1, 0.25, 0.0], [0.06, 0.21, 0.06], TROUSERS, true),
    part(15, [0.1, 0.03, 0.04], [0.055, 0.03, 0.1], SHOES, false),
    part(16, [-0.1, 0.67, 0.0], [0.07, 0.21, 0.07], TROUSERS, true),
    part(17, [-0.1, 0.25, 0.0], [0.06, 0.21, 0.06], TROUSERS, true),
];

/// Each joint's bind-pose position (no joint is rotated at rest).
fn bind_positions() -> [Vec3; 19] {
    let mut out = [Vec3::ZERO; 19];
    for (i, (_, parent, offset)) in JOINTS.iter().enumerate() {
        out[i] = parent.map_or(Vec3::ZERO, |p| out[p]) + Vec3::from(*offset);
    }
    out
}

/// The body mesh: positions, normals, colours, joints, weights, indices.
struct Body {
    positions: Vec<f32>,
    normals: Vec<f32>,
    colors: Vec<f32>,
    joints: Vec<[u16; 4]>,
    weights: Vec<f32>,
    indices: Vec<u32>,
}

fn body() -> Body {
    let mut b = Body {
        positions: Vec::new(),
        normals: Vec::new(),
        colors: Vec::new(),
        joints: Vec::new(),
        weights: Vec::new(),
        indices: Vec::new(),
    };
    // Each face: its normal and two in-plane axes with u x v = normal (counter-clockwise
    // seen from outside).
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    for p in &PARTS {
        let (centre, half) = (Vec3::from(p.centre), Vec3::from(p.half));
        let parent = JOINTS[p.joint].1.unwrap_or(p.joint) as u16;
        for (n, u, v) in faces {
            let base = (b.positions.len() / 3) as u32;
            for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let corner = centre + (n + u * su + v * sv) * half;
                b.positions.extend(corner.to_array());
                b.normals.extend(n.to_array());
                b.colors.extend(p.color);
                let top = corner.y > centre.y;
                if p.blend_top && top {
                    b.joints.push([p.joint as u16, parent, 0, 0]);
                    b.weights.extend([0.5, 0.5, 0.0, 0.0]);
                } else {
                    b.joints.push([p.joint as u16, 0, 0, 0]);
                    b.weights.extend([1.0, 0.0, 0.0, 0.0]);
                }
            }
            b.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    b
}

/// A clip as key times and, per animated joint, a rotation per key (plus the hips' height).
struct ClipSpec {
    name: &'static str,
    times: Vec<f32>,
    rotations: Vec<(usize, Vec<Quat>)>,
    hips_lift: Vec<f32>,
}

/// A cyclic clip of `period` seconds sampled at `keys` evenly spaced keys (the last equal to
/// the first, so it loops); `pose(phase)` gives joint rotations and the hips' lift at a phase
/// in 0..1.
fn cyclic(
    name: &'static str,
    period: f32,
    keys: usize,
    pose: impl Fn(f32) -> (Vec<(usize, Quat)>, f32),
) -> ClipSpec {
    let mut spec = ClipSpec {
        name,
        times: Vec::new(),
        rotations: Vec::new(),
        hips_lift: Vec::new(),
    };
    for k in 0..=keys {
        let phase = k as f32 / keys as f32;
        spec.times.push(period * phase);
        let (rotations, lift) = pose(phase % 1.0);
        spec.hips_lift.push(lift);
        for (joint, q) in rotations {
            match spec.rotations.iter_mut().find(|(j, _)| *j == joint) {
                Some((_, list)) => list.push(q),
                None => spec.rotations.push((joint, vec![q])),
            }
        }
    }
    spec
}

fn rx(angle: f32) -> Quat {
    Quat::from_rotation_x(angle)
}

/// Legs and arms swinging: thighs by `legs`, knees by `knees`, arms by `arms`, elbows bent by
/// `elbows`, the spine leaning forward by `lean`, the hips bobbing by `bob`.
fn gait(
    phase: f32,
    legs: f32,
    knees: f32,
    arms: f32,
    elbows: f32,
    lean: f32,
    bob: f32,
) -> (Vec<(usize, Quat)>, f32) {
    let s = libm::sinf(TAU * phase);
    let c = libm::cosf(TAU * phase);
    // A leg bends its knee while it swings forward (thigh going from back to front).
    let knee_l = knees * (0.5 + 0.5 * c).max(0.0);
    let knee_r = knees * (0.5 - 0.5 * c).max(0.0);
    let lift = bob * libm::cosf(2.0 * TAU * phase);
    (
        vec![
            (13, rx(-legs * s)),
            (14, rx(knee_l)),
            (16, rx(legs * s)),
            (17, rx(knee_r)),
            (6, rx(arms * s)),
            (7, rx(-elbows)),
            (10, rx(-arms * s)),
            (11, rx(-elbows)),
            (1, rx(lean)),
        ],
        lift,
    )
}

fn clips() -> Vec<ClipSpec> {
    let idle = cyclic("idle", 2.0, 8, |phase| {
        let breath = libm::sinf(TAU * phase);
        (
            vec![
                (2, rx(0.03 * breath)),
                (6, Quat::from_rotation_z(0.06 + 0.03 * breath)),
                (10, Quat::from_rotation_z(-0.06 - 0.03 * breath)),
                (
                    4,
                    Quat::from_rotation_y(0.08 * libm::sinf(TAU * phase + 1.0)),
                ),
            ],
            0.004 * breath,
        )
    });
    let walk = cyclic("walk", 1.0, 8, |p| {
        gait(p, 0.45, 0.6, 0.35, 0.25, 0.05, 0.02)
    });
    let run = cyclic("run", 0.6, 8, |p| gait(p, 0.85, 1.3, 0.8, 1.2, 0.25, 0.04));
    // The jump is played once: crouch, push off, tuck in the air, land.
    let jump_keys: [(f32, f32, f32, f32, f32); 5] = [
        // time, thighs, knees, arms, hips lift
        (0.0, 0.0, 0.0, 0.0, 0.0),
        (0.15, -0.6, 1.1, 0.5, -0.14),
        (0.3, 0.05, 0.0, -2.6, 0.04),
        (0.55, -0.9, 1.3, -1.6, 0.0),
        (0.8, 0.0, 0.0, 0.0, 0.0),
    ];
    let jump = ClipSpec {
        name: "jump",
        times: jump_keys.iter().map(|k| k.0).collect(),
        rotations: vec![
            (13, jump_keys.iter().map(|k| rx(k.1)).collect()),
            (16, jump_keys.iter().map(|k| rx(k.1)).collect()),
            (14, jump_keys.iter().map(|k| rx(k.2)).collect()),
            (17, jump_keys.iter().map(|k| rx(k.2)).collect()),
            (6, jump_keys.iter().map(|k| rx(k.3)).collect()),
            (10, jump_keys.iter().map(|k| rx(k.3)).collect()),
        ],
        hips_lift: jump_keys.iter().map(|k| k.4).collect(),
    };
    vec![idle, walk, run, jump]
}

/// The character as `.glb` bytes (the same bytes every run).
pub fn character_glb() -> Vec<u8> {
    let mut buf = BufferBuilder::default();
    let bind = bind_positions();
    let b = body();
    let attributes = json!({
        "POSITION": buf.floats(&b.positions, "VEC3", true, true),
        "NORMAL": buf.floats(&b.normals, "VEC3", true, false),
        "COLOR_0": buf.floats(&b.colors, "VEC4", true, false),
        "JOINTS_0": buf.joints(&b.joints),
        "WEIGHTS_0": buf.floats(&b.weights, "VEC4", true, false),
    });
    let indices = buf.indices(&b.indices);
    let inverse_bind: Vec<f32> = bind
        .iter()
        .flat_map(|p| Mat4::from_translation(-*p).to_cols_array())
        .collect();
    let inverse_bind = buf.floats(&inverse_bind, "MAT4", false, false);
    let mut nodes: Vec<Value> = JOINTS
        .iter()
        .enumerate()
        .map(|(i, (name, _, offset))| {
            let children: Vec<usize> = (0..JOINTS.len())
                .filter(|&c| JOINTS[c].1 == Some(i))
                .collect();
            let mut node = json!({ "name": name, "translation": offset });
            if !children.is_empty() {
                node["children"] = json!(children);
            }
            node
        })
        .collect();
    let body_node = nodes.len();
    nodes.push(json!({ "name": "body", "mesh": 0, "skin": 0 }));
    let mut animations = Vec::new();
    for clip in clips() {
        let input = buf.floats(&clip.times, "SCALAR", false, true);
        let mut samplers = Vec::new();
        let mut channels = Vec::new();
        for (joint, rotations) in &clip.rotations {
            let values: Vec<f32> = rotations
                .iter()
                .flat_map(|q| q.normalize().to_array())
                .collect();
            let output = buf.floats(&values, "VEC4", false, false);
            channels.push(json!({ "sampler": samplers.len(), "target": { "node": joint, "path": "rotation" } }));
            samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
        }
        let hips: Vec<f32> = clip
            .hips_lift
            .iter()
            .flat_map(|lift| (Vec3::from(JOINTS[0].2) + Vec3::Y * *lift).to_array())
            .collect();
        let output = buf.floats(&hips, "VEC3", false, false);
        channels.push(
            json!({ "sampler": samplers.len(), "target": { "node": 0, "path": "translation" } }),
        );
        samplers.push(json!({ "input": input, "output": output, "interpolation": "LINEAR" }));
        animations.push(json!({ "name": clip.name, "samplers": samplers, "channels": channels }));
    }
    let doc = json!({
        "asset": { "version": "2.0", "generator": "wobble character generator (src/model/character.rs)" },
        "scene": 0,
        "scenes": [{ "name": "character", "nodes": [0, body_node] }],
        "nodes": nodes,
        "meshes": [{ "name": "body", "primitives": [{ "attributes": attributes, "indices": indices, "mode": 4 }] }],
        "skins": [{ "name": "skeleton", "joints": (0..JOINTS.len()).collect::<Vec<_>>(), "inverseBindMatrices": inverse_bind, "skeleton": 0 }],
        "animations": animations,
    });
    buf.finish(doc)
}
