//! The short soak: every built-in scene for one simulated minute, physics only. No point goes
//! non-finite, below the ground or off the level, the energy stays under its bound
//! (`wobble::app::soak`), and the memory the game holds is flat after the first ten seconds.
//! `cargo xtask soak` runs the same for an hour per scene.

use wobble::app::soak::soak;
use wobble::platform::live_bytes::LiveBytes;
use wobble::scene::BUILTIN_SCENES;

// Each scene soaks on its own test thread; the count is per thread.
#[global_allocator]
static GLOBAL: LiveBytes = LiveBytes;

fn live() -> isize {
    LiveBytes::thread_live()
}

fn soak_a_minute(scene: &str) {
    let mut after_warm_up = None;
    let mut most = 0;
    let report = soak(scene, 60.0, |s| {
        if s.time >= 10.0 {
            let now = live();
            after_warm_up.get_or_insert(now);
            most = most.max(now);
        }
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let warm = after_warm_up.expect("sampled after 10 s");
    println!(
        "{scene}: {} bodies, energy {:.1} J -> max {:.1} (bound {:.1}, walkers put in {:.1}) -> {:.1}, lowest {:.4} m, \
         live bytes {warm} at 10 s, most {most} after",
        report.bodies,
        report.initial_energy,
        report.max_energy,
        report.energy_bound(),
        report.walker_work,
        report.final_energy,
        report.clearance
    );
    assert!(
        report.problems().is_empty(),
        "{scene}: {:?}",
        report.problems()
    );
    // Flat: at most 64 KiB more than after the warm-up (scratch that reaches its peak late).
    assert!(
        most - warm <= 64 << 10,
        "{scene}: live bytes grew from {warm} to {most}"
    );
}

macro_rules! soaks {
    ($($test:ident: $scene:literal),* $(,)?) => {
        $(#[test] fn $test() { soak_a_minute($scene); })*

        #[test]
        fn every_builtin_scene_is_soaked() {
            let soaked = [$($scene),*];
            for (name, _) in BUILTIN_SCENES {
                assert!(soaked.contains(name), "{name} has no soak test");
            }
        }
    };
}

soaks! {
    basic: "basic",
    blob: "blob",
    characters: "characters",
    creases: "creases",
    inside_shadow: "inside-shadow",
    jelly: "jelly",
    level: "level",
    normals: "normals",
    pile: "pile",
    shadow_box: "shadow-box",
    two_lights: "two-lights",
}
