//! The GPU's skinning (the passes' own WGSL, read back through a float target) against the
//! CPU reference, for the character in several poses of every clip.

use glam::{Mat4, Quat, Vec3};
use std::sync::Arc;
use wobble::model::{builtin_model, skin_vertices, Model, SkinScratch, MAX_JOINTS};
use wobble::platform::headless::Headless;
use wobble::render::skin_probe::gpu_skinned_positions;

#[test]
fn gpu_skinning_matches_the_cpu_reference() {
    let model = builtin_model("character").expect("the built-in character");
    compare(&model, "the character");
}

#[test]
fn the_last_joint_slots_skin_on_the_gpu_too() {
    // The character's 19 joints moved to the top slots of a full MAX_JOINTS skin (the slots
    // before them repeat its root): a big rig's high joint indices reach the shader's array.
    let mut model = (*builtin_model("character").expect("the built-in character")).clone();
    let skin = &mut model.skins[0];
    let offset = MAX_JOINTS - skin.joints.len();
    let (root, bind) = (skin.joints[0], skin.inverse_bind[0]);
    skin.joints.splice(0..0, std::iter::repeat_n(root, offset));
    skin.inverse_bind
        .splice(0..0, std::iter::repeat_n(bind, offset));
    let skinning = model.meshes[0].skinning.as_mut().expect("skinned");
    for slots in &mut skinning.joints {
        *slots = slots.map(|j| j + offset as u16);
    }
    compare(&Arc::new(model), "the character in the top joint slots");
}

fn compare(model: &Arc<Model>, what: &str) {
    let headless = Headless::new().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    let model = Arc::clone(model);
    let mesh = 0;
    let world =
        Mat4::from_rotation_translation(Quat::from_rotation_y(0.7), Vec3::new(3.0, 0.2, -2.0));
    let mut scratch = SkinScratch::default();
    let (mut cpu, mut normals) = (Vec::new(), Vec::new());
    let mut worst = 0.0f32;
    let mut corners = 0;
    for clip in 0..model.clips.len() {
        for t in [0.0, 0.13, 0.41] {
            let mut pose = model.rest_pose();
            model.clips[clip].sample_into(t, true, &mut pose);
            scratch.pose(&model, 0, &pose);
            let joints: Vec<Mat4> = scratch.joints.iter().map(|j| world * *j).collect();
            skin_vertices(
                &model.meshes[mesh],
                &scratch.globals,
                &joints,
                &mut cpu,
                &mut normals,
            );
            let gpu = gpu_skinned_positions(&headless.ctx, &model, mesh, &joints)
                .unwrap_or_else(|e| panic!("readback: {e}"));
            assert!(!gpu.is_empty());
            for (source, p) in &gpu {
                worst = worst.max(p.distance(cpu[*source as usize]));
            }
            corners += gpu.len();
        }
    }
    eprintln!("GPU vs CPU skinning, {what}: {corners} corners, worst difference {worst:e} m");
    assert!(
        worst < 1e-4,
        "GPU skinning differs from the CPU reference by {worst} m"
    );
}
