//! The pile scene: it starts with 50 jelly cubes in its pen, each drop adds 50 more above the heap
//! (never inside it), and drops stop at the scene's limit.

use glam::Vec3;
use wobble::game::Game;
use wobble::physics::world::{World, WorldConfig};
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

/// A dropped cube: its 8 corners (the particles farthest from its centre), centre, face
/// normals (one of each opposite pair) and half edge, from its mesh.
struct Cube {
    corners: Vec<Vec3>,
    centre: Vec3,
    axes: Vec<Vec3>,
    half: f32,
}

fn cube_of(pos: &[Vec3], triangles: &[[u32; 3]]) -> Cube {
    let centre = pos.iter().copied().sum::<Vec3>() / pos.len() as f32;
    let far = pos.iter().map(|p| p.distance(centre)).fold(0.0, f32::max);
    let corners: Vec<Vec3> = pos
        .iter()
        .copied()
        .filter(|p| p.distance(centre) > far - 1e-3)
        .collect();
    let mut axes: Vec<Vec3> = Vec::new();
    for t in triangles {
        let [a, b, c] = t.map(|i| pos[i as usize]);
        let n = (b - a).cross(c - a).normalize();
        if !axes.iter().any(|m| m.dot(n).abs() > 0.999) {
            axes.push(n);
        }
    }
    let half = (pos[triangles[0][0] as usize] - centre).dot(axes[0]).abs();
    Cube {
        corners,
        centre,
        axes,
        half,
    }
}

/// Least distance from cube `a`'s edges, sampled, to cube `b` (exact point-to-box distances);
/// with the same from `b` to `a`, the cubes' distance to the sampling.
fn edges_to(a: &Cube, b: &Cube) -> f32 {
    let c = &a.corners;
    let mut edge = f32::MAX;
    for (i, &p) in c.iter().enumerate() {
        for &q in &c[i + 1..] {
            edge = edge.min(p.distance(q));
        }
    }
    let mut least = f32::MAX;
    for (i, &p) in c.iter().enumerate() {
        for &q in &c[i + 1..] {
            // Edges only: corner pairs one edge length apart (not across a face or the body).
            if p.distance(q) > 1.1 * edge {
                continue;
            }
            for k in 0..=64 {
                let x = p.lerp(q, k as f32 / 64.0) - b.centre;
                let outside: f32 = b
                    .axes
                    .iter()
                    .map(|n| (n.dot(x).abs() - b.half).max(0.0).powi(2))
                    .sum();
                least = least.min(outside.sqrt());
            }
        }
    }
    least
}

/// Every drop starts clear of the others' skins (turned less where it would not be), with the
/// game's 2 cm skin in the 200-cube pen and with a 15 cm skin: cubes that start overlapping are
/// pushed apart in their first step, which adds energy.
#[test]
fn dropped_jellies_start_clear_of_each_others_skins() {
    use glam::Vec2;
    use wobble::bench::pile::{inner_half_for, pen_config, Pen};
    use wobble::game::dropper::drop_jellies;
    use wobble::scene::JellyMaterialDesc;
    let pen = Pen::new(200, pen_config(inner_half_for(200))).expect("pen");
    let mut thick = World::new(WorldConfig::default()).expect("world");
    let material = JellyMaterialDesc {
        skin: 0.15,
        ..JellyMaterialDesc::default()
    };
    let mut out = Vec::new();
    drop_jellies(
        &mut thick,
        &mut out,
        (72, 0),
        (Vec2::ZERO, 2.5),
        0.6,
        &material,
    )
    .expect("drop");
    let thick_cubes: Vec<_> = out.iter().map(|d| d.handle).collect();
    for (world, cubes, skin) in [(&pen.world, &pen.cubes, 0.02), (&thick, &thick_cubes, 0.15)] {
        let shapes: Vec<_> = cubes
            .iter()
            .map(|&h| {
                let mesh = world.mesh(h).expect("mesh");
                cube_of(&mesh.particles.pos, world.triangles(h).expect("triangles"))
            })
            .collect();
        let mut closest = f32::MAX;
        for (i, a) in shapes.iter().enumerate() {
            for b in &shapes[i + 1..] {
                let d = edges_to(a, b).min(edges_to(b, a));
                closest = closest.min(d);
            }
        }
        println!("skin {skin} m: closest drops {closest:.4} m apart");
        assert!(
            closest >= 2.0 * skin,
            "two drops {closest} m apart, skins {skin} m"
        );
    }
}
