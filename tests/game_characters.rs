//! Characters in play: the player's avatar blends its clips by speed and jump state, walkers
//! follow their paths on the ground, bump into the player instead of passing through it, and
//! push jellies and cloth aside. Each case is a small scene played through `Game`.

use glam::{Vec2, Vec3};
use wobble::game::{Game, InputState};
use wobble::scene::{load_scene, parse_scene};

const DT: f32 = 1.0 / 120.0;

fn game(extra: &str) -> Game {
    let text = format!(
        r#"{{ "name": "characters-test",
  "camera": {{ "eye": [0, 3, 6], "target": [0, 1, 0], "fov_y_degrees": 50 }},
  "sun": {{ "direction": [-0.4, -1, -0.3], "color": [1, 1, 1], "intensity": 2 }},
  "ambient": {{ "sky": [0.5, 0.6, 0.8], "ground": [0.3, 0.3, 0.3], "intensity": 0.5 }},
  "world": {{ "gravity": [0, -9.81, 0], "fixed_dt": 0.008333333 }},
  "ground": {{ "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 }},
  {extra} }}"#
    );
    let scene = parse_scene("characters-test.json", &text).expect("test scene parses");
    Game::new(scene).expect("test scene builds")
}

fn step(g: &mut Game, input: &InputState, steps: u32) {
    for _ in 0..steps {
        g.update(input);
        g.step(DT);
    }
}

fn clip_name(g: &Game, c: &wobble::game::characters::Character) -> String {
    let _ = g;
    c.model.clips[c.animator.dominant().clip].name.clone()
}

#[test]
fn the_avatar_idles_walks_runs_and_jumps_with_the_player() {
    let mut g = game(r#""player": { "spawn": [0, 0, 0], "model": "character" }"#);
    step(&mut g, &InputState::default(), 120);
    let avatar = g.avatar.clone().expect("the player has an avatar");
    assert_eq!(clip_name(&g, &avatar), "idle");
    let walk = InputState {
        movement: Vec2::new(0.0, 1.0),
        ..InputState::default()
    };
    step(&mut g, &walk, 120);
    assert_eq!(clip_name(&g, g.avatar.as_ref().expect("avatar")), "walk");
    let run = InputState { run: true, ..walk };
    step(&mut g, &run, 120);
    assert_eq!(clip_name(&g, g.avatar.as_ref().expect("avatar")), "run");
    // Jump: the jump clip takes over in the air and hands back after landing.
    let jump = InputState { jump: true, ..run };
    step(&mut g, &jump, 1);
    let mut most_air = 0.0f32;
    for _ in 0..60 {
        step(&mut g, &run, 1);
        let a = g.avatar.as_ref().expect("avatar");
        most_air = most_air.max(a.animator.layers[3].weight);
    }
    assert!(most_air > 0.99, "jump weight reached only {most_air}");
    step(&mut g, &run, 120);
    let a = g.avatar.as_ref().expect("avatar");
    assert!(g.player.as_ref().expect("player").on_ground);
    assert_eq!(
        a.animator.layers[3].weight, 0.0,
        "landed: the jump faded out"
    );
    // It stands where the player's feet are, scaled to the player's height.
    let p = g.player.as_ref().expect("player");
    let place = a.world_from_model.w_axis.truncate();
    assert!(
        (place - p.feet()).length() < 1e-5,
        "{place} vs {}",
        p.feet()
    );
    let scale = a.world_from_model.x_axis.length();
    assert!((scale * 1.71 - p.height()).abs() < 0.02, "scale {scale}");
}

#[test]
fn level_walkers_follow_their_paths_on_the_ground() {
    let mut g = Game::new(load_scene("level").expect("level")).expect("builds");
    let walkers = g.characters.iter().filter(|c| c.walker.is_some()).count();
    assert!(walkers >= 2, "the level has {walkers} walkers");
    let mut visited = vec![0usize; g.characters.len()];
    let mut last = vec![usize::MAX; g.characters.len()];
    for _ in 0..(40.0 / DT) as u32 {
        step(&mut g, &InputState::default(), 1);
        for (i, c) in g.characters.iter().enumerate() {
            let Some(w) = &c.walker else { continue };
            if w.next != last[i] {
                visited[i] += 1;
                last[i] = w.next;
            }
            let feet = w.body.feet();
            assert!(
                feet.is_finite() && feet.y > -1.0 && feet.y < 3.0,
                "{i}: {feet}"
            );
        }
    }
    for (i, c) in g.characters.iter().enumerate() {
        let Some(w) = &c.walker else { continue };
        assert!(
            visited[i] > w.path.len(),
            "character {i} reached {} waypoints in 40 s (path of {})",
            visited[i] - 1,
            w.path.len()
        );
        assert_eq!(clip_name(&g, c), "walk", "character {i} walks");
    }
}

#[test]
fn a_walker_bumps_into_the_player_instead_of_passing_through() {
    let mut g = game(
        r#""player": { "spawn": [0, 0, 0] },
        "characters": [ { "model": "character", "position": [0, 0, -4],
                          "path": [[0, -4], [0, 4]], "walk_speed": 1.5 } ]"#,
    );
    let mut closest = f32::MAX;
    for _ in 0..(6.0 / DT) as u32 {
        step(&mut g, &InputState::default(), 1);
        let p = g.player.as_ref().expect("player");
        let w = &g.characters[0].walker.as_ref().expect("walker").body;
        let gap = Vec2::new(p.pos.x - w.pos.x, p.pos.z - w.pos.z).length();
        closest = closest.min(gap - p.radius - w.radius);
    }
    assert!(
        closest > -0.02,
        "the capsules overlapped by {:.3} m",
        -closest
    );
    let p = g.player.as_ref().expect("player");
    assert!(
        p.pos.z > 0.2 || p.pos.x.abs() > 0.2,
        "the walker shoved the player: {}",
        p.pos
    );
}

#[test]
fn a_walker_pushes_a_jelly_and_a_curtain_aside() {
    let mut g = game(
        r#""jellies": [ { "shape": "ball", "centre": [0, 0.32, -1.5], "size": 0.6,
                          "color": [0.3, 0.8, 0.4], "stiffness": 1500 } ],
        "boxes": [ { "centre": [-0.9, 1.0, 1.5], "half_extents": [0.05, 1.0, 0.05], "color": [1, 1, 1] },
                   { "centre": [0.9, 1.0, 1.5], "half_extents": [0.05, 1.0, 0.05], "color": [1, 1, 1] } ],
        "cloths": [ { "origin": [-0.8, 1.9, 1.5], "u_axis": [1, 0, 0], "v_axis": [0, -1, 0],
                      "spacing": 0.1, "resolution": [17, 17], "pinned": [[0, 0], [16, 0]],
                      "color": [0.8, 0.2, 0.2] } ],
        "characters": [ { "model": "character", "position": [0, 0, -4],
                          "path": [[0, -4], [0, 4]], "walk_speed": 1.3 } ]"#,
    );
    let start = jelly_centre(&g);
    let cloth_start: Vec<Vec3> = particles(&g, 1);
    let mut most_cloth = 0.0f32;
    let mut furthest = f32::MIN;
    for _ in 0..(8.0 / DT) as u32 {
        step(&mut g, &InputState::default(), 1);
        let w = g.characters[0].walker.as_ref().expect("walker");
        furthest = furthest.max(w.body.pos.z);
        let now = particles(&g, 1);
        let moved = now
            .iter()
            .zip(&cloth_start)
            .map(|(a, b)| (a - b).length())
            .fold(0.0, f32::max);
        most_cloth = most_cloth.max(moved);
    }
    let moved = (jelly_centre(&g) - start).length();
    assert!(moved > 0.3, "the jelly moved {moved:.3} m");
    assert!(
        most_cloth > 0.2,
        "the curtain moved at most {most_cloth:.3} m"
    );
    assert!(furthest > 3.0, "the walker got only to z = {furthest:.2}");
}

fn particles(g: &Game, body: usize) -> Vec<Vec3> {
    g.world
        .mesh(g.bodies[body].handle)
        .expect("body")
        .particles
        .pos
        .clone()
}

fn jelly_centre(g: &Game) -> Vec3 {
    let body = &g.bodies[0];
    particles(g, 0)[body.centre.expect("a jelly has a centre")]
}

#[test]
fn a_walker_blocked_by_a_wall_walks_on_to_its_next_waypoint() {
    let mut g = game(
        r#""boxes": [ { "centre": [0, 1, 0], "half_extents": [3, 1, 0.1], "color": [1, 1, 1] } ],
        "characters": [ { "model": "character", "position": [0, 0, -3],
                          "path": [[0, -3], [0, 3], [2, -4]], "walk_speed": 1.5 } ]"#,
    );
    let mut reached_last = false;
    for _ in 0..(10.0 / DT) as u32 {
        step(&mut g, &InputState::default(), 1);
        let w = g.characters[0].walker.as_ref().expect("walker");
        assert!(w.body.pos.z < -0.1, "through the wall: {}", w.body.pos);
        reached_last |= w.next == 0;
    }
    assert!(
        reached_last,
        "stuck at the wall, never gave up on the waypoint behind it"
    );
}

#[test]
fn a_walker_walking_into_a_soft_blob_neither_drives_it_into_the_ground_nor_adds_energy() {
    // The walker climbs the blob, sinks into it and carries it along (a known miss, issue 15).
    // What must hold: the particles it squeezes against the ground stay above it (static
    // surfaces have the last word; before, the capsule's push came last: -0.04 m), and the blob
    // gains no more than the walker's work.
    let mut g = game(
        r#""jellies": [ { "mesh": "jelly", "centre": [0, 0.5, 0], "size": 0.9,
                          "color": [0.3, 0.7, 0.9], "stiffness": 800 } ],
        "characters": [ { "model": "character", "position": [0, 0, -3],
                          "path": [[0, -3], [0, 3]], "walk_speed": 1.5 } ]"#,
    );
    let start = g.world.energy();
    let (mut most, mut lowest) = (start, f32::MAX);
    for _ in 0..(20.0 / DT) as u32 {
        step(&mut g, &InputState::default(), 1);
        most = most.max(g.world.energy());
        let mesh = g.world.mesh(g.bodies[0].handle).expect("blob");
        lowest = mesh
            .particles
            .pos
            .iter()
            .map(|p| p.y)
            .fold(lowest, f32::min);
    }
    let work: f64 = g.characters[0].walker.as_ref().expect("walker").work;
    println!("blob: energy {start:.1} J -> max {most:.1} J (walker put in {work:.1} J), lowest particle {lowest:.4} m");
    assert!(
        lowest > -0.01,
        "a particle went {lowest:.3} m into the ground"
    );
    assert!(
        most < start + work + 1.0 + 0.01 * start.abs(),
        "energy rose to {most:.1} J"
    );
}

#[test]
fn the_avatar_is_scaled_by_its_height_as_drawn_not_by_its_raw_vertices() {
    // The character under a new root node scaled 2: it is drawn twice as tall from the same
    // vertices (a centimetre model under a 0.01 root is the same case), so the avatar must
    // scale it by half as much to stand at the player's height.
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("avatar-scaled-root");
    std::fs::create_dir_all(&dir).expect("folder");
    let glb = wobble::model::character::character_glb();
    let len = u32::from_le_bytes([glb[12], glb[13], glb[14], glb[15]]) as usize;
    let mut doc: serde_json::Value = serde_json::from_slice(&glb[20..20 + len]).expect("json");
    let bin_len = u32::from_le_bytes([glb[20 + len], glb[21 + len], glb[22 + len], glb[23 + len]]);
    let bin = &glb[28 + len..28 + len + bin_len as usize];
    let roots = doc["scenes"][0]["nodes"].clone();
    let nodes = doc["nodes"].as_array_mut().expect("nodes");
    nodes.push(serde_json::json!({ "name": "grow", "scale": [2.0, 2.0, 2.0], "children": roots }));
    let grow = nodes.len() - 1;
    doc["scenes"][0]["nodes"] = serde_json::json!([grow]);
    std::fs::write(
        dir.join("big.glb"),
        wobble::model::glb::write_glb(&doc, bin),
    )
    .expect("write");
    let scale_of = |model: &str| {
        let text = format!(
            r#"{{ "name": "avatar-scale",
  "camera": {{ "eye": [0, 3, 6], "target": [0, 1, 0], "fov_y_degrees": 50 }},
  "sun": {{ "direction": [-0.4, -1, -0.3], "color": [1, 1, 1], "intensity": 2 }},
  "ambient": {{ "sky": [0.5, 0.6, 0.8], "ground": [0.3, 0.3, 0.3], "intensity": 0.5 }},
  "ground": {{ "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 }},
  "player": {{ "spawn": [0, 0, 0], "model": "{model}" }} }}"#
        );
        let path = dir.join(format!("{}.json", model.replace('.', "-")));
        std::fs::write(&path, text).expect("scene");
        let g = Game::new(load_scene(&path.display().to_string()).expect("loads")).expect("builds");
        let avatar = g.avatar.as_ref().expect("avatar");
        avatar.world_from_model.x_axis.truncate().length()
    };
    let (plain, big) = (scale_of("character"), scale_of("big.glb"));
    println!("avatar scale: plain {plain:.4}, under a root scaled 2: {big:.4}");
    assert!(
        (big * 2.0 - plain).abs() < 1e-3 * plain,
        "{big} is not half of {plain}"
    );
}
