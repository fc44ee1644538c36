//! The pile scene: it starts with 50 jelly cubes in its pen, each drop adds 50 more above the heap
//! (never inside it), and drops stop at the scene's limit.

use wobble::game::Game;
use wobble::scene::load_scene;

fn lowest_and_highest(game: &Game, bodies: std::ops::Range<usize>) -> (f32, f32) {
    let (mut lo, mut hi) = (f32::MAX, f32::MIN);
    for body in &game.bodies[bodies] {
        for p in &game.world.mesh(body.handle).expect("mesh").particles.pos {
            (lo, hi) = (lo.min(p.y), hi.max(p.y));
        }
    }
    (lo, hi)
}

#[test]
fn each_drop_adds_the_scenes_count_above_the_heap_until_its_limit() {
    let mut scene = load_scene("pile").expect("pile scene");
    let dropper = scene.dropper.clone().expect("the pile scene has a dropper");
    assert_eq!(dropper.count, 50);
    scene.dropper.as_mut().expect("dropper").max_cubes = 120;
    let mut game = Game::new(scene).expect("game");
    assert_eq!(game.bodies.len(), dropper.initial as usize);
    for _ in 0..90 {
        game.step(1.0 / 60.0);
    }
    let before = game.bodies.len();
    assert_eq!(game.drop_jellies(), Ok(50));
    assert_eq!(game.bodies.len(), before + 50);
    let (_, heap_top) = lowest_and_highest(&game, 0..before);
    let (new_bottom, _) = lowest_and_highest(&game, before..before + 50);
    assert!(
        new_bottom > heap_top + 0.1,
        "new cubes start at {new_bottom} m, the heap reaches {heap_top} m"
    );
    // 120 in all: 50 at the start, 50, then the 20 left, then none.
    assert_eq!(game.drop_jellies(), Ok(20));
    assert_eq!(game.drop_jellies(), Ok(0));
    assert_eq!(game.dropped(), 120);
    for _ in 0..120 {
        game.step(1.0 / 60.0);
    }
    let (lowest, _) = lowest_and_highest(&game, 0..game.bodies.len());
    assert!(lowest > -0.01, "a particle {lowest} m below the ground");
}

#[test]
fn a_scene_without_a_dropper_refuses_to_drop_and_names_itself() {
    let mut game = Game::new(load_scene("jelly").expect("jelly scene")).expect("game");
    let bodies = game.bodies.len();
    assert_eq!(
        game.drop_jellies(),
        Err("scene `jelly` has no dropper".to_owned())
    );
    assert_eq!(game.bodies.len(), bodies);
}
