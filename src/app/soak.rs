//! Soak: a scene run headless for a long simulated time (physics only, as fast as it goes),
//! checked once per simulated second: every point finite, the energy bounded, no point below
//! the ground, no body lost.

use crate::game::Game;
use crate::scene::load_scene;

/// Energy may rise above its start by this share of the start's magnitude plus
/// [`ENERGY_SLACK_J`] (contacts settling, springs relaxing); anything more is energy the
/// simulation made.
pub const ENERGY_SLACK_SHARE: f64 = 0.01;
/// See [`ENERGY_SLACK_SHARE`], joules.
pub const ENERGY_SLACK_J: f64 = 1.0;
/// A point deeper than this below the ground is below it (contacts resolve within a substep;
/// particles ride a 2 cm skin above it).
pub const BELOW_GROUND_M: f32 = 0.01;
/// A point farther than this outside the ground's square, or this far below the ground, is a
/// lost body.
pub const LOST_M: f32 = 1.0;

/// One simulated second's check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoakSample {
    /// Simulated seconds.
    pub time: f64,
    /// [`crate::physics::world::World::energy`], joules.
    pub energy: f64,
    /// The lowest point's height over the ground under it (a ball's bottom), metres.
    pub clearance: f32,
    /// Every point finite.
    pub finite: bool,
    /// Points lost: outside the ground's square by [`LOST_M`], or that far under it.
    pub lost: usize,
}

/// A whole soak.
#[derive(Clone, Debug, PartialEq)]
pub struct SoakReport {
    /// The scene.
    pub scene: String,
    /// Dynamic bodies (they never change: nothing is added or removed without input).
    pub bodies: usize,
    /// Fixed steps run.
    pub steps: u64,
    /// The first sample (before the first step) and every later one's extremes.
    pub initial_energy: f64,
    /// Highest energy seen, joules.
    pub max_energy: f64,
    /// Energy at the end, joules.
    pub final_energy: f64,
    /// Lowest clearance seen, metres.
    pub clearance: f32,
    /// Every sample finite.
    pub finite: bool,
    /// Most points lost in any sample.
    pub lost: usize,
    /// Work the walking characters did on the bodies they pushed, joules.
    pub walker_work: f64,
}

impl SoakReport {
    /// The energy the soak may reach: the start plus the slack plus what the walkers put in.
    pub fn energy_bound(&self) -> f64 {
        self.initial_energy
            + ENERGY_SLACK_SHARE * self.initial_energy.abs()
            + ENERGY_SLACK_J
            + self.walker_work
    }

    /// What failed, if anything.
    pub fn problems(&self) -> Vec<String> {
        let mut problems = Vec::new();
        if !self.finite {
            problems.push("a point became non-finite".to_owned());
        }
        if self.max_energy > self.energy_bound() {
            problems.push(format!(
                "energy rose to {:.1} J, above the bound {:.1} J",
                self.max_energy,
                self.energy_bound()
            ));
        }
        if self.clearance < -BELOW_GROUND_M {
            problems.push(format!(
                "a point went {:.3} m below the ground",
                -self.clearance
            ));
        }
        if self.lost > 0 {
            problems.push(format!("{} points left the level", self.lost));
        }
        problems
    }
}

fn sample(game: &Game, time: f64) -> SoakSample {
    let world = &game.world;
    let half = game.scene.ground.half_size + LOST_M;
    let (mut clearance, mut finite, mut lost) = (f32::INFINITY, true, 0);
    world.for_each_point(|p, radius| {
        if !p.is_finite() {
            finite = false;
            return;
        }
        let ground = world.ground_height(p.x, p.z).unwrap_or(f32::NEG_INFINITY);
        let above = p.y - radius - ground;
        clearance = clearance.min(above);
        if p.x.abs() > half || p.z.abs() > half || above < -LOST_M {
            lost += 1;
        }
    });
    SoakSample {
        time,
        energy: world.energy(),
        clearance,
        finite,
        lost,
    }
}

fn walker_work(game: &Game) -> f64 {
    game.characters
        .iter()
        .filter_map(|c| c.walker.as_ref())
        .map(|w| w.work)
        .sum()
}

/// Runs `scene` (a built-in name or a file) for `seconds` of simulated time without input,
/// calling `each` after every simulated second (and once before the first step).
pub fn soak(
    scene: &str,
    seconds: f64,
    mut each: impl FnMut(&SoakSample),
) -> Result<SoakReport, String> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 86_400.0) {
        return Err(format!("soak: {seconds} s must be in (0, 86400]"));
    }
    let desc = load_scene(scene).map_err(|e| e.to_string())?;
    let dt = desc.world.fixed_dt;
    let mut game = Game::new(desc).map_err(|e| e.to_string())?;
    let per_second = (1.0 / f64::from(dt)).round().max(1.0) as u64;
    let total = (seconds * per_second as f64).round() as u64;
    let first = sample(&game, 0.0);
    each(&first);
    let mut report = SoakReport {
        scene: scene.to_owned(),
        bodies: game.world.body_count(),
        steps: 0,
        initial_energy: first.energy,
        max_energy: first.energy,
        final_energy: first.energy,
        clearance: first.clearance,
        finite: first.finite,
        lost: first.lost,
        walker_work: 0.0,
    };
    for step in 1..=total {
        game.step(dt);
        if step % per_second != 0 && step != total {
            continue;
        }
        let s = sample(&game, step as f64 * f64::from(dt));
        each(&s);
        report.max_energy = report.max_energy.max(s.energy);
        report.final_energy = s.energy;
        report.clearance = report.clearance.min(s.clearance);
        report.finite &= s.finite;
        report.lost = report.lost.max(s.lost);
        report.walker_work = walker_work(&game);
        if !s.finite {
            break;
        }
    }
    report.steps = total;
    Ok(report)
}
