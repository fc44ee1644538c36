//! The panel's settings, driven natively through `App::set_param` exactly as the page does.

use wobble::app::{App, LoopConfig};
use wobble::physics::Integrator;
use wobble::scene::load_scene;

fn app(scene: &str) -> App {
    App::new(
        load_scene(scene).expect("scene loads"),
        LoopConfig::default(),
    )
    .expect("builds")
}

fn value(app: &App, key: &str) -> String {
    app.params()
        .into_iter()
        .find(|p| p.key == key)
        .unwrap_or_else(|| panic!("no setting `{key}`"))
        .value
}

#[test]
fn every_setting_accepts_its_own_value_and_rejects_nonsense() {
    let mut app = app("level");
    let params = app.params();
    for key in [
        "integrator",
        "substeps",
        "gravity",
        "clamp",
        "camera.stiffness",
    ] {
        assert!(params.iter().any(|p| p.key == key), "`{key}` is listed");
    }
    for p in &params {
        app.set_param(&p.key, &p.value)
            .unwrap_or_else(|e| panic!("`{}` = `{}`: {e}", p.key, p.value));
        assert_eq!(value(&app, &p.key), p.value, "{} round-trips", p.key);
    }
    for (key, bad) in [
        ("substeps", "0"),
        ("substeps", "NaN"),
        ("substeps", "2.5"),
        ("substeps", ""),
        ("gravity", "inf"),
        ("clamp", "5"),
        ("jelly.volume.stiffness", "-1"),
        ("camera.mass", "0"),
        ("integrator", "leapfrog"),
        ("overlay.springs", "maybe"),
    ] {
        let e = app.set_param(key, bad).expect_err("rejected");
        assert!(e.contains(&format!("`{key}`")), "{key}={bad}: {e}");
    }
    let e = app
        .set_param("jelly.elbow.stiffness", "1")
        .expect_err("unknown");
    assert!(e.contains("unknown setting `jelly.elbow.stiffness`"), "{e}");
    // Nothing rejected changed anything.
    assert_eq!(app.params(), params);
}

#[test]
fn spring_multipliers_scale_every_body_and_survive_a_reset() {
    let mut app = app("level");
    let jelly = app
        .game()
        .bodies
        .iter()
        .find(|b| !b.two_sided)
        .expect("a jelly")
        .handle;
    let cloth = app
        .game()
        .bodies
        .iter()
        .find(|b| b.two_sided)
        .expect("a cloth")
        .handle;
    let kinds = |app: &App, h| app.game().world.mesh(h).expect("a body").kinds.clone();
    let (jelly_base, cloth_base) = (kinds(&app, jelly), kinds(&app, cloth));
    app.set_param("jelly.volume.stiffness", "2").expect("valid");
    app.set_param("cloth.bend.damping", "0.5").expect("valid");
    let check = |app: &App| {
        let (j, c) = (kinds(app, jelly), kinds(app, cloth));
        assert_eq!(j[2].stiffness, 2.0 * jelly_base[2].stiffness);
        assert_eq!(j[0], jelly_base[0]);
        assert_eq!(c[2].damping, 0.5 * cloth_base[2].damping);
        assert_eq!(c[2].stiffness, cloth_base[2].stiffness);
    };
    check(&app);
    app.set_param("substeps", "12").expect("valid");
    app.set_param("integrator", "implicit_euler")
        .expect("valid");
    app.set_param("camera.length", "6").expect("valid");
    app.reset().expect("resets");
    check(&app);
    assert_eq!(value(&app, "substeps"), "12");
    assert_eq!(value(&app, "integrator"), "implicit_euler");
    assert_eq!(value(&app, "camera.length"), "6");
}

#[test]
fn every_integrator_runs_the_level() {
    for integrator in Integrator::ALL {
        let mut app = app("level");
        app.set_param("integrator", integrator.name())
            .expect("valid");
        app.set_param("substeps", "16").expect("valid");
        app.step(60);
        let world = &app.game().world;
        let (failed, why) = world.divergences();
        for body in &app.game().bodies {
            let mesh = world.mesh(body.handle).expect("a body");
            assert!(
                mesh.particles.pos.iter().all(|p| p.is_finite()),
                "{}: non-finite particles",
                integrator.name()
            );
        }
        assert!(
            world.stats().particles_integrated > 0,
            "{}: nothing moved",
            integrator.name()
        );
        println!("{}: {failed} divergences ({why:?})", integrator.name());
    }
}

#[test]
fn pause_stops_stepping_and_single_step_advances_one() {
    let mut app = app("level");
    let input = Default::default();
    app.frame(0.05, &input);
    let steps = app.steps();
    app.set_paused(true);
    assert_eq!(app.frame(0.05, &input), 0);
    assert_eq!(app.steps(), steps);
    app.single_step();
    assert_eq!(app.steps(), steps + 1);
    app.set_paused(false);
    assert!(app.frame(0.05, &input) > 0);
}
