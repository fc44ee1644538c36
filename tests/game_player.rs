//! The player controller against the static world: walkable slopes are climbed and steeper ones
//! block, static spheres and boxes stop it, it jumps onto a box and stands there. Each case is a
//! small scene of its own, played through `Game` with held controls.

use glam::{Vec2, Vec3};
use wobble::game::{Game, InputState};
use wobble::scene::parse_scene;

const DT: f32 = 1.0 / 120.0;

/// A flat square with a player at the origin facing -z (the spring camera behind it, so
/// "forward" is -z), plus `extra` scene fields.
fn game(extra: &str) -> Game {
    let text = format!(
        r#"{{ "name": "player-test",
  "camera": {{ "eye": [0, 3, 6], "target": [0, 1, 0], "fov_y_degrees": 50 }},
  "sun": {{ "direction": [-0.4, -1, -0.3], "color": [1, 1, 1], "intensity": 2 }},
  "ambient": {{ "sky": [0.5, 0.6, 0.8], "ground": [0.3, 0.3, 0.3], "intensity": 0.5 }},
  "world": {{ "gravity": [0, -9.81, 0], "fixed_dt": 0.008333333 }},
  "player": {{ "spawn": [0, 0, 0] }},
  {extra} }}"#
    );
    let scene = parse_scene("player-test.json", &text).expect("test scene parses");
    Game::new(scene).expect("test scene builds")
}

/// Holds `input` for `steps` steps; returns the player's feet after each step.
fn hold(game: &mut Game, input: InputState, steps: u32) -> Vec<Vec3> {
    (0..steps)
        .map(|_| {
            game.update(&input);
            game.step(DT);
            game.player.as_ref().expect("player").feet()
        })
        .collect()
}

fn forward(run: bool) -> InputState {
    InputState {
        movement: Vec2::new(0.0, 1.0),
        run,
        ..InputState::default()
    }
}

fn terrain(hill: &str) -> String {
    format!(
        r#""ground": {{ "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1,
             "terrain": {{ "resolution": 121, "hills": [ {hill} ] }} }}"#
    )
}

#[test]
fn a_walkable_hill_is_climbed_to_the_top() {
    // Height 1 m over a 5 m radius: at most 17 degrees, under the 40 degree limit.
    let mut g = game(&terrain(
        r#"{ "centre": [0, -6], "radius": 5, "height": 1 }"#,
    ));
    hold(&mut g, InputState::default(), 60);
    let feet = hold(&mut g, forward(false), 240);
    let highest = feet.iter().map(|f| f.y).fold(f32::MIN, f32::max);
    println!("gentle hill: feet reached {highest:.3} m of 1.0");
    assert!(highest > 0.95, "reached only {highest} m");
}

#[test]
fn a_slope_steeper_than_the_limit_blocks_the_player() {
    // Height 3 m over a 3 m radius: its flank is steeper than 40 degrees from 2.6 m in (0.19 m up)
    // to 0.65 m from the top.
    let mut g = game(&terrain(
        r#"{ "centre": [0, -4], "radius": 3, "height": 3 }"#,
    ));
    hold(&mut g, InputState::default(), 60);
    let feet = hold(&mut g, forward(true), 360);
    let highest = feet.iter().map(|f| f.y).fold(f32::MIN, f32::max);
    let nearest = feet
        .iter()
        .map(|f| Vec2::new(f.x, f.z + 4.0).length())
        .fold(f32::MAX, f32::min);
    println!("steep hill: feet reached {highest:.3} m, came within {nearest:.3} m of its axis");
    assert!(highest < 0.5, "climbed the steep flank to {highest} m");
    assert!(nearest > 2.0, "got to {nearest} m from the top");
}

#[test]
fn a_static_sphere_stops_the_player_outside_it() {
    let mut g = game(
        r#""ground": { "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 },
           "spheres": [ { "centre": [0, 1, -3], "radius": 1, "color": [0.5, 0.5, 0.5] } ]"#,
    );
    hold(&mut g, InputState::default(), 30);
    let mut worst = f32::MAX;
    for _ in 0..240 {
        hold(&mut g, forward(true), 1);
        let p = g.player.as_ref().expect("player");
        let centre = Vec3::new(0.0, 1.0, -3.0);
        let core = (p.pos.y - p.half_height)..=(p.pos.y + p.half_height);
        let nearest = Vec3::new(p.pos.x, centre.y.clamp(*core.start(), *core.end()), p.pos.z);
        worst = worst.min(nearest.distance(centre) - 1.0 - p.radius);
    }
    println!("sphere: closest approach {worst:.4} m (negative is inside)");
    assert!(
        worst > -0.01,
        "the capsule entered the sphere by {} m",
        -worst
    );
}

#[test]
fn the_player_jumps_onto_a_box_and_stands_on_it() {
    // A 0.8 m high crate 1.5 m ahead: walk, jump, stand.
    let mut g = game(
        r#""ground": { "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 },
           "boxes": [ { "centre": [0, 0.4, -2.5], "half_extents": [0.6, 0.4, 0.6], "color": [0.7, 0.5, 0.3] } ]"#,
    );
    hold(&mut g, InputState::default(), 30);
    hold(&mut g, forward(false), 20);
    let jump = InputState {
        jump: true,
        ..forward(false)
    };
    hold(&mut g, jump, 40);
    let feet = hold(&mut g, InputState::default(), 120);
    let last = *feet.last().expect("steps");
    let p = g.player.as_ref().expect("player");
    println!("box: standing at {last:?}, on ground {}", p.on_ground);
    assert!(
        (last.y - 0.8).abs() < 0.02,
        "feet at {} m, not on the 0.8 m top",
        last.y
    );
    assert!(p.on_ground);
    assert!(feet.iter().all(|f| f.y > 0.78), "sank into the box");
}

#[test]
fn the_cursor_grabs_a_jelly_and_drags_it_and_f_throws_a_ball() {
    use wobble::game::Pointer;
    let mut g = Game::new(wobble::scene::load_scene("level").expect("level")).expect("builds");
    hold(&mut g, InputState::default(), 60);
    // The purple jelly by the spawn point: aim the cursor inside its top face (off its diagonals
    // and vertices, where a ray meets only triangle edges).
    let jelly = g
        .bodies
        .iter()
        .position(|b| b.color == [0.55, 0.35, 0.85])
        .expect("the purple jelly");
    let top = |g: &Game, i: usize| {
        g.world
            .mesh(g.bodies[jelly].handle)
            .expect("mesh")
            .particles
            .pos[i]
    };
    let pos = &g
        .world
        .mesh(g.bodies[jelly].handle)
        .expect("mesh")
        .particles
        .pos;
    let high = pos.iter().map(|q| q.y).fold(f32::MIN, f32::max);
    let face: Vec<Vec3> = pos.iter().copied().filter(|q| q.y > high - 0.05).collect();
    let aim = face.iter().copied().sum::<Vec3>() / face.len() as f32 + Vec3::new(0.07, 0.0, 0.03);
    let aspect = 16.0 / 9.0;
    let clip = g.camera.clip_from_view(aspect) * g.camera.view_from_world();
    let p = clip * aim.extend(1.0);
    let ndc = Vec2::new(p.x / p.w, p.y / p.w);
    let grab = |ndc: Vec2| InputState {
        grab: true,
        pointer: Some(Pointer { ndc, aspect }),
        ..InputState::default()
    };
    hold(&mut g, grab(ndc), 1);
    let held = g.grab.expect("the cursor over the jelly grabs it");
    assert_eq!(held.body, jelly);
    let start = top(&g, held.particle as usize);
    hold(&mut g, grab(ndc + Vec2::new(0.0, 0.3)), 90);
    let lifted = top(&g, held.particle as usize);
    println!(
        "grab: particle {} lifted {:.3} m",
        held.particle,
        lifted.y - start.y
    );
    assert!(
        lifted.y - start.y > 0.3,
        "dragged up only {} m",
        lifted.y - start.y
    );
    hold(&mut g, InputState::default(), 1);
    assert!(g.grab.is_none(), "released when the button is up");

    let balls = g.balls.len();
    let look = (g.camera.target() - g.camera.eye()).normalize();
    hold(
        &mut g,
        InputState {
            throw: true,
            ..InputState::default()
        },
        1,
    );
    assert_eq!(g.balls.len(), balls + 1);
    let ball = g.balls.last().expect("thrown ball").handle;
    let (from, _) = g.world.position_velocity(ball).expect("ball");
    hold(&mut g, InputState::default(), 20);
    let (to, _) = g.world.position_velocity(ball).expect("ball");
    let along = (to - from).dot(look);
    println!("throw: the ball flew {along:.2} m along the look in 1/6 s");
    assert!(
        along > 1.5,
        "the ball went {along} m where the camera looks"
    );
    // Throwing never grows the world without bound: the oldest ball is reused.
    for _ in 0..2 * wobble::game::MAX_THROWN {
        hold(
            &mut g,
            InputState {
                throw: true,
                ..InputState::default()
            },
            1,
        );
    }
    assert_eq!(g.balls.len(), balls + wobble::game::MAX_THROWN);
}

#[test]
fn a_gap_narrower_than_the_capsule_stops_it_without_shooting_it_through() {
    // Two crates 0.5 m apart (the capsule is 0.6 m wide), one turned 15 degrees: the pushes out
    // of the two disagree.
    let mut g = game(
        r#""ground": { "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 },
           "boxes": [
             { "centre": [-0.75, 0.8, -2], "half_extents": [0.5, 0.8, 0.3], "color": [0.7, 0.5, 0.3] },
             { "centre": [0.75, 0.8, -2], "half_extents": [0.5, 0.8, 0.3], "yaw_degrees": 15, "color": [0.7, 0.5, 0.3] } ]"#,
    );
    hold(&mut g, InputState::default(), 30);
    let mut fastest = 0.0f32;
    let mut furthest = f32::MAX;
    for _ in 0..360 {
        hold(&mut g, forward(true), 1);
        let p = g.player.as_ref().expect("player");
        fastest = fastest.max(p.motion.length());
        furthest = furthest.min(p.pos.z);
    }
    println!("gap: got to z {furthest:.3}, fastest {fastest:.2} m/s");
    assert!(furthest > -2.0, "squeezed through the gap to z {furthest}");
    assert!(fastest < 8.0, "shot at {fastest} m/s");
}

#[test]
fn a_tilted_box_is_a_ramp_up_onto_a_box() {
    // A 20 degree ramp (a box tilted by pitch_degrees) rising towards -z from the player's feet
    // to the top of a 0.96 m box.
    let mut g = game(
        r#""ground": { "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 },
        "boxes": [
          { "centre": [0, 0.385, -1.6], "half_extents": [0.5, 0.1, 1.4], "yaw_degrees": 180,
            "pitch_degrees": 20, "color": [0.6, 0.6, 0.7] },
          { "centre": [0, 0.48, -3.5], "half_extents": [0.6, 0.48, 0.6], "color": [0.8, 0.5, 0.3] }
        ]"#,
    );
    hold(&mut g, InputState::default(), 30);
    let mut feet = hold(&mut g, forward(false), 130);
    feet.extend(hold(&mut g, InputState::default(), 60));
    let end = *feet.last().expect("steps");
    let highest = feet.iter().map(|f| f.y).fold(f32::MIN, f32::max);
    // Along the ramp the feet follow its surface: never far below it.
    // Its top face meets the ground at z = -0.284 (centre 1.4 cos 20 from it).
    let ramp_top = |z: f32| (-z - 0.284) * 20f32.to_radians().tan();
    let deepest = feet
        .iter()
        .filter(|f| (-2.8..-0.5).contains(&f.z))
        .map(|f| ramp_top(f.z) - f.y)
        .fold(f32::MIN, f32::max);
    println!("ramp: feet reached {highest:.3} m, ended at {end:?}, at most {deepest:.3} m under the ramp");
    assert!(deepest < 0.05, "the feet sank {deepest} m into the ramp");
    assert!(
        end.y > 0.9 && (-4.1..-2.9).contains(&end.z),
        "ended at {end:?}, not on the box"
    );
}

#[test]
fn a_ball_thrown_point_blank_at_a_jelly_starts_outside_it() {
    // A 2 m jelly 0.1 m in front of the capsule: the throw's start, 0.3 m past the capsule,
    // was inside it (a ball placed inside a jelly is pushed out with energy: up to +428 %).
    let mut g = game(
        r#""ground": { "half_size": 12, "color": [0.5, 0.6, 0.4], "tile": 1 },
           "jellies": [ { "shape": "cube", "centre": [0, 1.02, -1.42], "size": 2.0,
                          "color": [0.3, 0.8, 0.4], "stiffness": 1500 } ]"#,
    );
    hold(&mut g, InputState::default(), 120);
    let throw = InputState {
        throw: true,
        ..InputState::default()
    };
    // (Before the step: in one step the ball flies 12 cm.)
    g.update(&throw);
    let ball = g.balls.last().expect("thrown ball").handle;
    let (from, _) = g.world.position_velocity(ball).expect("ball");
    g.step(DT);
    assert!(
        !g.world.sphere_touches_soft_body(from, 0.15),
        "the ball started at {from} inside the jelly"
    );
    let start = g.world.energy();
    let mut most = start;
    for _ in 0..240 {
        hold(&mut g, InputState::default(), 1);
        most = most.max(g.world.energy());
    }
    assert!(
        most <= start * (1.0 + 1e-5),
        "the point-blank throw raised the energy from {start:.1} J to {most:.1} J"
    );
}
