//! The game played by recorded input (`assets/replays/*.json`): the player is stopped by walls,
//! walks up the hill, stands on a jelly that squashes under it, pushes a jelly along, bounces
//! on the cloth trampoline; the spring camera keeps its distance from every surface and keeps
//! the player in sight.

use glam::Vec3;
use wobble::app::{run_replay, App};
use wobble::game::{Game, Replay, TraceRow};

/// Steps the camera may lose sight of the player for in a row (a few frames at 60 Hz).
const MAX_HIDDEN_STEPS: u32 = 8;

struct Played {
    app: App,
    rows: Vec<TraceRow>,
    /// Whatever the test samples from the game after each step.
    samples: Vec<f32>,
}

fn play(name: &str, sample: impl Fn(&Game) -> f32) -> Played {
    let path = format!("{}/assets/replays/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("replay file reads");
    let replay = Replay::parse(&path, &text).expect("replay parses");
    let scene = replay.scene.clone().expect("replay names its scene");
    let (mut rows, mut samples) = (Vec::new(), Vec::new());
    let app = run_replay(&scene, &replay, None, |_, game| {
        rows.push(game.trace_row().expect("the level has a player"));
        samples.push(sample(game));
    })
    .expect("replay runs");
    let radius = app.game().scene.camera.spring.radius;
    let min = rows
        .iter()
        .map(|r| r.clearance)
        .fold(f32::INFINITY, f32::min);
    let (mut hidden, mut longest) = (0u32, 0u32);
    for r in &rows {
        hidden = if r.sees_player { 0 } else { hidden + 1 };
        longest = longest.max(hidden);
    }
    println!("{name}: camera clearance min {min:.3} m (radius {radius}), hidden {longest} steps");
    assert!(
        min >= radius - 2e-3,
        "{name}: camera clearance {min} below its radius {radius}"
    );
    assert!(
        longest <= MAX_HIDDEN_STEPS,
        "{name}: the player was hidden for {longest} steps in a row"
    );
    assert!(rows
        .iter()
        .all(|r| r.position.is_finite() && r.eye.is_finite()));
    Played { app, rows, samples }
}

/// The jelly cube the player climbs and pushes (the scene's last jelly): its mean position and
/// the height of its top face's middle (the highest particle within 0.3 m of its vertical axis).
fn climb_jelly(game: &Game) -> (Vec3, f32) {
    let body = game
        .bodies
        .iter()
        .find(|b| b.color == [0.55, 0.35, 0.85])
        .expect("the level's purple jelly");
    let mesh = game.world.mesh(body.handle).expect("a jelly");
    let p = &mesh.particles.pos;
    let centre = p.iter().copied().sum::<Vec3>() / p.len() as f32;
    let top = p
        .iter()
        .filter(|q| (q.x - centre.x).hypot(q.z - centre.z) < 0.3)
        .map(|q| q.y)
        .fold(f32::MIN, f32::max);
    (centre, top)
}

/// The trampoline (the scene's last cloth): its lowest particle.
fn trampoline_low(game: &Game) -> f32 {
    let body = game.bodies.last().expect("the level has cloth");
    let mesh = game.world.mesh(body.handle).expect("a cloth");
    mesh.particles
        .pos
        .iter()
        .map(|q| q.y)
        .fold(f32::MAX, f32::min)
}

#[test]
fn the_player_stops_at_a_wall_and_never_enters_it() {
    // The back wall's near face is at z = -7.8; the capsule's radius is 0.3.
    let played = play("walk-to-wall", |_| 0.0);
    let face = -7.8 + played.app.game().player.as_ref().expect("player").radius;
    let closest = played
        .rows
        .iter()
        .map(|r| r.position.z)
        .fold(f32::INFINITY, f32::min);
    let last = played.rows.last().expect("rows").position;
    println!("wall: closest centre z {closest:.4}, last {last:?}");
    assert!(closest >= face - 0.01, "entered the wall: z {closest}");
    assert!(
        last.z - face < 0.05,
        "stopped {} m short of the wall",
        last.z - face
    );
}

#[test]
fn the_player_walks_up_the_hill() {
    let played = play("walk-up-hill", |g| {
        g.player.as_ref().map_or(0.0, |p| p.feet().y)
    });
    let highest = played.samples.iter().copied().fold(f32::MIN, f32::max);
    let grounded = played.rows.iter().filter(|r| r.on_ground).count();
    println!(
        "hill: highest feet {highest:.3} m, on ground {grounded} of {}",
        played.rows.len()
    );
    assert!(highest > 1.5, "climbed only to {highest} m");
    assert!(grounded * 10 >= played.rows.len() * 9);
}

#[test]
fn the_player_jumps_onto_a_jelly_and_squashes_it() {
    let played = play("jump-onto-jelly", |g| climb_jelly(g).1);
    let rest_top = played.samples[50];
    let end_top = *played.samples.last().expect("samples");
    let last = played.rows.last().expect("rows");
    let feet = played.app.game().player.as_ref().expect("player").feet();
    println!(
        "jelly: top {rest_top:.3} m at rest, {end_top:.3} m under the player (pushed down {:.3} m); feet {:.3}",
        rest_top - end_top,
        feet.y
    );
    assert!(last.on_ground, "not standing");
    assert!(feet.y > 0.4, "feet at {} m: not on the jelly", feet.y);
    assert!(rest_top - end_top > 0.05, "the jelly did not squash");
    // The feet rest on the surface (its skin), not sunk between the particles.
    assert!(
        end_top - feet.y < 0.12,
        "feet {} m under the top",
        end_top - feet.y
    );
}

#[test]
fn the_player_pushes_a_jelly_along_the_ground() {
    let played = play("push-jelly", |g| climb_jelly(g).0.x);
    let moved = played.samples[0] - played.samples.last().expect("samples");
    println!("push: the jelly moved {moved:.3} m");
    assert!(moved > 0.5, "the jelly moved only {moved} m");
}

#[test]
fn the_player_bounces_on_the_trampoline() {
    // The membrane is pinned along its border 0.45 m up; the player jumps on it, keeps jumping
    // (Space held) for 3 s, then stands.
    let played = play("trampoline", trampoline_low);
    let game = played.app.game();
    let player = game.player.as_ref().expect("player");
    let feet: Vec<f32> = played
        .rows
        .iter()
        .map(|r| r.position.y - 0.5 * player.height())
        .collect();
    let first_touch = played
        .samples
        .iter()
        .position(|&low| low < played.samples[40] - 0.05)
        .expect("the player never pressed the membrane down");
    let highest = feet[first_touch..].iter().copied().fold(f32::MIN, f32::max);
    let last = played.rows.last().expect("rows");
    let sag = 0.45 - trampoline_low(game);
    println!(
        "trampoline: highest feet after landing on it {highest:.3} m; standing at {:.3} m, membrane sags {sag:.3} m",
        player.feet().y
    );
    assert!(highest > 1.0, "feet rose only to {highest} m");
    assert!(
        last.on_ground && player.feet().y > 0.05,
        "not standing on the membrane"
    );
    assert!(
        sag > 0.05,
        "the membrane carries the player without sagging"
    );
}
