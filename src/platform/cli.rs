//! The native command line.

use super::headless::{flip_compare, render_bench, BenchOptions, Headless, BENCH_SCENES};
use crate::extract::Overlays;
use crate::render::ShadowMode;
use crate::scene::load_scene;
use std::path::Path;

const USAGE: &str = "usage:
  wobble screenshot --scene NAME|FILE.json --frames N --size WxH --out FILE.png
                    [--shadows volumes|maps] [--overlays springs,normals,quadtree,contacts,camera|all]
                    [--msaa 4|1]
      render the scene after N fixed steps, exactly as the page shows it (with debug overlays)
  wobble compare --reference A.png --actual B.png [--diff D.png] [--max-mean X] [--max-p99 Y]
      FLIP-compare two images; prints mean and 99th percentile, fails above X or Y
  wobble lab [--quick] --out DIR
      the integrator accuracy lab: CSV, SVG plots and report.md into DIR
  wobble hash [--steps N] [--scene NAME|FILE.json]
      the physics determinism hash (the page's wobble.physicsHash(N) must print the same);
      with --scene, the game's state hash after N steps (wobble.sceneHash(NAME, N));
      N in 0..=36000, default 300
  wobble render-bench [--scenes a,b] [--frames N] [--size WxH] [--steps N] [--msaa 4|1] [--out FILE.md]
      GPU ms per pass and wall ms per frame of each scene, shadow volumes and shadow maps
  wobble peers cloth --n N --k K --substeps S --iterations I --tethers 0|1 [--runs R] [--frames F]
  wobble peers sphere|heap [--runs R] [--frames F]
      one native case of the Bullet side-by-side bench as JSON (`cargo xtask peers` runs them all)
  wobble pile [--cubes N] [--seconds S] [--every E] [--asleep]
      the game's jelly cubes dropped into a walled pen: contacts, cost and penetration every E s
      (defaults 200 cubes, 3 s, 0.25 s; a last row for a remainder shorter than E; 200 cubes
      cost 20-45 ms per simulated step on 2 cores);
      --asleep then puts every cube to sleep and adds a row for E s of the sleeping pile
  wobble replay --input FILE.json [--scene NAME|FILE.json] [--steps N] [--trace OUT.csv]
      play recorded input in the game; prints the state hash (the page's wobble.replay(url)
      prints the same), the camera's minimum clearance and the physics ms per step
  wobble soak [--scene all|NAME,NAME] [--seconds S]
      every built-in scene (or those named) for S simulated seconds (default 3600) without
      input, on all cores: energy against its bound, the lowest point, lost bodies, live bytes
  wobble assets [--out DIR]
      write the generated models (the character) into DIR (default assets/models)
  wobble model --input FILE.glb|FILE.gltf
      load a glTF model: its meshes, joints and clips, and the load time";

/// Runs the command line; returns the exit code.
pub fn main() -> i32 {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("screenshot") => screenshot(&Flags::parse("screenshot", &args[1..])),
        Some("compare") => compare(&Flags::parse("compare", &args[1..])),
        Some("lab") => lab(&Flags::parse("lab", &args[1..])),
        Some("hash") => hash(&Flags::parse("hash", &args[1..])),
        Some("render-bench") => render_bench_cmd(&Flags::parse("render-bench", &args[1..])),
        Some("peers") => peers(
            args.get(1).map(String::as_str),
            &Flags::parse("peers", &args[2.min(args.len())..]),
        ),
        Some("pile") => pile(&Flags::parse("pile", &args[1..])),
        Some("replay") => replay(&Flags::parse("replay", &args[1..])),
        Some("soak") => soak(&Flags::parse("soak", &args[1..])),
        Some("assets") => Flags::parse("assets", &args[1..]).and_then(|f| {
            super::model_native::write_assets(Path::new(f.get("out").unwrap_or("assets/models")))
        }),
        Some("model") => Flags::parse("model", &args[1..])
            .and_then(|f| super::model_native::describe(Path::new(f.require("input")?))),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            Ok(())
        }
        Some(other) => Err(format!("unknown command `{other}`\n{USAGE}")),
        None => Err(USAGE.to_owned()),
    };
    match result {
        Ok(()) => 0,
        Err(message) => {
            eprintln!("wobble: {message}");
            1
        }
    }
}

/// Each command's flags that take a value, then its bare switches; anything else is an error.
const COMMAND_FLAGS: &[(&str, &[&str], &[&str])] = &[
    (
        "screenshot",
        &[
            "scene", "frames", "size", "out", "shadows", "overlays", "msaa",
        ],
        &[],
    ),
    (
        "compare",
        &["reference", "actual", "diff", "max-mean", "max-p99"],
        &[],
    ),
    ("lab", &["out"], &["quick"]),
    ("hash", &["steps", "scene"], &[]),
    (
        "render-bench",
        &["scenes", "frames", "size", "steps", "msaa", "out"],
        &[],
    ),
    (
        "peers",
        &[
            "n",
            "k",
            "substeps",
            "iterations",
            "tethers",
            "runs",
            "frames",
        ],
        &[],
    ),
    ("pile", &["cubes", "seconds", "every"], &["asleep"]),
    ("replay", &["input", "scene", "steps", "trace"], &[]),
    ("soak", &["scene", "seconds"], &[]),
    ("assets", &["out"], &[]),
    ("model", &["input"], &[]),
];

/// `--name value` pairs and bare `--switch`es, checked against the command's own flags: an
/// unknown flag, a repeated one, a value flag without its value or a switch given one is an
/// error that names it.
struct Flags<'a> {
    command: &'a str,
    pairs: Vec<(&'a str, Option<&'a str>)>,
}

impl<'a> Flags<'a> {
    fn parse(command: &'a str, args: &'a [String]) -> Result<Self, String> {
        let (valued, switches) = COMMAND_FLAGS
            .iter()
            .find(|(c, _, _)| *c == command)
            .map(|(_, v, s)| (*v, *s))
            .ok_or_else(|| format!("unknown command `{command}`"))?;
        let mut pairs: Vec<(&'a str, Option<&'a str>)> = Vec::new();
        let mut i = 0;
        while i < args.len() {
            let Some(name) = args[i].strip_prefix("--") else {
                return Err(format!("{command}: unexpected argument `{}`", args[i]));
            };
            let next = args.get(i + 1).map(String::as_str);
            // A value may be negative (`--x -1`) but is never another flag.
            let value = next.filter(|v| !v.starts_with("--"));
            if pairs.iter().any(|(n, _)| *n == name) {
                return Err(format!("{command}: --{name} is given twice"));
            }
            if valued.contains(&name) {
                let value = value.ok_or_else(|| format!("{command}: --{name} needs a value"))?;
                pairs.push((name, Some(value)));
                i += 2;
            } else if switches.contains(&name) {
                if let Some(v) = value {
                    return Err(format!("{command}: --{name} takes no value (got `{v}`)"));
                }
                pairs.push((name, None));
                i += 1;
            } else {
                let known: Vec<String> = valued
                    .iter()
                    .chain(switches)
                    .map(|f| format!("--{f}"))
                    .collect();
                return Err(format!(
                    "{command}: unknown flag --{name} (its flags: {})",
                    known.join(" ")
                ));
            }
        }
        Ok(Self { command, pairs })
    }

    fn switch(&self, name: &str) -> bool {
        self.pairs.iter().any(|(n, _)| *n == name)
    }

    fn get(&self, name: &str) -> Option<&'a str> {
        self.pairs
            .iter()
            .find(|(n, _)| *n == name)
            .and_then(|(_, v)| *v)
    }

    fn require(&self, name: &str) -> Result<&'a str, String> {
        self.get(name)
            .ok_or_else(|| format!("missing --{name}\n{USAGE}"))
    }

    /// A whole number within `range` (`default` when absent); read as any number first, so
    /// `-1`, `1.5` and `1e20` get the range in their error rather than "not a valid number".
    fn count(
        &self,
        name: &str,
        default: u32,
        range: std::ops::RangeInclusive<u32>,
    ) -> Result<u32, String> {
        let n: f64 = self.number(name)?.unwrap_or(f64::from(default));
        let whole =
            n.fract() == 0.0 && (f64::from(*range.start())..=f64::from(*range.end())).contains(&n);
        match whole {
            true => Ok(n as u32),
            false => Err(format!(
                "{}: --{name} {} must be a whole number within {}..={}",
                self.command,
                self.get(name).unwrap_or("?"),
                range.start(),
                range.end()
            )),
        }
    }

    fn number<T: std::str::FromStr>(&self, name: &str) -> Result<Option<T>, String> {
        self.get(name)
            .map(|v| {
                v.parse()
                    .map_err(|_| format!("{}: --{name} `{v}` is not a valid number", self.command))
            })
            .transpose()
    }
}

fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let bad = || format!("--size `{text}` must be WxH with both in 1..=8192, e.g. 640x360");
    let (w, h) = text.split_once('x').ok_or_else(bad)?;
    let w: u32 = w.parse().map_err(|_| bad())?;
    let h: u32 = h.parse().map_err(|_| bad())?;
    match (1..=8192).contains(&w) && (1..=8192).contains(&h) {
        true => Ok((w, h)),
        false => Err(bad()),
    }
}

fn screenshot(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let scene = load_scene(flags.require("scene")?).map_err(|e| e.to_string())?;
    let steps: u32 = flags.number("frames")?.ok_or("missing --frames")?;
    let (width, height) = parse_size(flags.require("size")?)?;
    let out = flags.require("out")?;
    let mode = shadow_mode(flags)?;
    let overlays = Overlays::parse(flags.get("overlays").unwrap_or("none"))
        .map_err(|e| format!("--overlays: {e}"))?;
    let samples = msaa(flags)?;
    if !out.to_ascii_lowercase().ends_with(".png") {
        return Err(format!(
            "--out `{out}`: screenshots are written as PNG (end the name in .png)"
        ));
    }
    let mut headless = Headless::with_samples(samples).map_err(|e| e.to_string())?;
    headless.renderer_mut().set_shadow_mode(mode);
    headless.set_overlays(overlays);
    let image = headless
        .render_scene(scene, steps, width, height)
        .map_err(|e| e.to_string())?;
    image
        .save(out)
        .map_err(|e| format!("{out}: cannot write: {e}"))?;
    println!(
        "wrote {out} ({width}x{height}, {steps} steps, shadow {}, {} on {})",
        mode.name(),
        headless.ctx.adapter_name(),
        headless.ctx.backend_name()
    );
    Ok(())
}

fn msaa(flags: &Flags<'_>) -> Result<u32, String> {
    match flags.get("msaa").unwrap_or("4") {
        "4" => Ok(4),
        "1" => Ok(1),
        other => Err(format!("--msaa `{other}` must be 4 or 1")),
    }
}

fn render_bench_cmd(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let scenes = match flags.get("scenes") {
        Some(list) => list.split(',').map(str::to_owned).collect(),
        None => BENCH_SCENES.iter().map(|s| (*s).to_owned()).collect(),
    };
    let options = BenchOptions {
        scenes,
        frames: flags.number("frames")?.unwrap_or(20),
        size: parse_size(flags.get("size").unwrap_or("1280x720"))?,
        steps: flags.number("steps")?.unwrap_or(120),
        samples: msaa(flags)?,
    };
    let report = render_bench(&options)?;
    print!("{report}");
    if let Some(path) = flags.get("out") {
        std::fs::write(path, &report).map_err(|e| format!("{path}: cannot write: {e}"))?;
    }
    Ok(())
}

fn shadow_mode(flags: &Flags<'_>) -> Result<ShadowMode, String> {
    match flags.get("shadows") {
        None => Ok(ShadowMode::default()),
        Some(text) => ShadowMode::parse(text)
            .ok_or_else(|| format!("--shadows `{text}` must be `volumes` or `maps`")),
    }
}

fn lab(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let options = crate::lab::LabOptions {
        quick: flags.switch("quick"),
        out_dir: flags.require("out")?.into(),
    };
    let report = crate::lab::run(&options).map_err(|e| e.to_string())?;
    println!("{report}");
    Ok(())
}

fn replay(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let s = super::replay_native::run(
        flags.get("scene"),
        flags.require("input")?,
        flags.number("steps")?,
        flags.get("trace"),
    )?;
    println!("{}", s.hash);
    eprintln!(
        "{} steps; camera clearance min {:.3} m; player hidden at most {} steps in a row; \
         {:.3} ms per step",
        s.steps, s.min_clearance, s.longest_hidden, s.ms_per_step
    );
    Ok(())
}

fn hash(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let steps: u32 = flags.number("steps")?.unwrap_or(DEFAULT_HASH_STEPS);
    if steps > MAX_HASH_STEPS {
        // As the page's hash calls: 36 000 steps of the level take minutes; 4e9 took days.
        return Err(format!(
            "hash: --steps must be in 0..={MAX_HASH_STEPS}, got {steps}"
        ));
    }
    match flags.get("scene") {
        Some(scene) => println!("{}", crate::app::scene_hash(scene, steps)?),
        None => println!("{:016x}", crate::physics::reference_hash_run(steps)),
    }
    Ok(())
}

fn peers(problem: Option<&str>, flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let runs = flags.count("runs", 3, 1..=100)?;
    let frames = flags.count("frames", 180, 1..=100_000)?;
    let json = match problem {
        Some("cloth") => {
            let n = flags.number("n")?.ok_or("--n is required")?;
            let k = flags.number("k")?.ok_or("--k is required")?;
            let setting = crate::bench::peers::PeerSetting {
                substeps: flags.number("substeps")?.ok_or("--substeps is required")?,
                iterations: flags
                    .number("iterations")?
                    .ok_or("--iterations is required")?,
                tethers: flags
                    .number::<u8>("tethers")?
                    .ok_or("--tethers is required")?
                    != 0,
            };
            super::peers_native::cloth(n, k, setting, runs, frames)?
        }
        Some("sphere") => super::peers_native::sphere(runs, frames)?,
        Some("heap") => super::peers_native::heap(runs, frames)?,
        _ => {
            return Err(format!(
                "peers: expected `cloth`, `sphere` or `heap`\n{USAGE}"
            ))
        }
    };
    println!("{json}");
    Ok(())
}

fn pile(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let (cubes, seconds, every) = pile_args(flags)?;
    super::pile_native::run(cubes, seconds, every, flags.switch("asleep"))
}

/// `wobble pile`'s step, seconds.
const STEP: f32 = 1.0 / 60.0;

/// `wobble pile`'s cube count, duration and sample interval, checked.
fn pile_args(flags: &Flags<'_>) -> Result<(u32, f32, f32), String> {
    let cubes = flags.count("cubes", 200, 1..=5000)?;
    let seconds: f32 = flags.number("seconds")?.unwrap_or(3.0);
    if !(STEP..=600.0).contains(&seconds) {
        return Err(format!(
            "pile: --seconds {seconds} must be in [1/60, 600] (at least one 1/60 s step)"
        ));
    }
    let every = flags.number("every")?.unwrap_or(seconds.min(0.25));
    if !(every > 0.0 && every <= seconds) {
        return Err(format!(
            "pile: --every {every} must be in (0, seconds] (seconds is {seconds})"
        ));
    }
    Ok((cubes, seconds, every))
}

/// Steps of the determinism run when `--steps` is not given.
pub const DEFAULT_HASH_STEPS: u32 = 300;

/// Most steps a hash runs (the page's `physicsHash` and `sceneHash` have the same cap).
pub const MAX_HASH_STEPS: u32 = 36_000;

fn read_png(path: &str) -> Result<image::RgbaImage, String> {
    image::open(Path::new(path))
        .map(|i| i.to_rgba8())
        .map_err(|e| format!("{path}: {e}"))
}

fn soak(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let seconds: f64 = flags.number("seconds")?.unwrap_or(3600.0);
    let scenes: Vec<String> = match flags.get("scene") {
        None | Some("all") => crate::scene::BUILTIN_SCENES
            .iter()
            .map(|(name, _)| (*name).to_owned())
            .collect(),
        Some(list) => list.split(',').map(str::to_owned).collect(),
    };
    super::soak_native::run(&scenes, seconds)
}

fn compare(flags: &Result<Flags<'_>, String>) -> Result<(), String> {
    let flags = flags.as_ref().map_err(Clone::clone)?;
    let reference = read_png(flags.require("reference")?)?;
    let actual = read_png(flags.require("actual")?)?;
    let report = flip_compare(&reference, &actual)?;
    let colours: std::collections::BTreeSet<[u8; 4]> = actual.pixels().map(|p| p.0).collect();
    println!(
        "flip mean={:.5} p99={:.5} max={:.5} actual_colours={}",
        report.mean,
        report.p99,
        report.max,
        colours.len()
    );
    if let Some(path) = flags.get("diff") {
        report
            .diff
            .save(path)
            .map_err(|e| format!("{path}: cannot write: {e}"))?;
    }
    let limits = [
        ("mean", report.mean, "max-mean"),
        ("99th percentile", report.p99, "max-p99"),
    ];
    for (what, value, flag) in limits {
        if let Some(limit) = flags.number::<f32>(flag)? {
            // Written so that a NaN score fails too.
            if value.partial_cmp(&limit) != Some(std::cmp::Ordering::Less) && value != limit {
                return Err(format!(
                    "images differ: FLIP {what} {value:.5} is above {limit}"
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_steps_are_capped_like_the_pages() {
        let args = strings(&["--steps", "36001"]);
        let err = hash(&Flags::parse("hash", &args)).expect_err("refused");
        assert_eq!(err, "hash: --steps must be in 0..=36000, got 36001");
        let args = strings(&["--steps", "4000000000", "--scene", "level"]);
        let err = hash(&Flags::parse("hash", &args)).expect_err("refused");
        assert!(err.contains("0..=36000"), "{err}");
    }

    #[test]
    fn size_must_be_positive_and_bounded() {
        assert_eq!(parse_size("640x360"), Ok((640, 360)));
        assert!(parse_size("0x10").is_err());
        assert!(parse_size("10").is_err());
        assert!(parse_size("99999x10").is_err());
    }

    #[test]
    fn pile_and_peers_numbers_are_checked_with_their_range() {
        let pile = |args: &[&str]| {
            let args = strings(args);
            pile_args(&Flags::parse("pile", &args).expect("parses"))
        };
        assert_eq!(pile(&[]), Ok((200, 3.0, 0.25)));
        // A short run samples once at its end by default.
        assert_eq!(pile(&["--seconds", "0.1"]), Ok((200, 0.1, 0.1)));
        for (args, message) in [
            (
                &["--cubes", "-1"][..],
                "pile: --cubes -1 must be a whole number within 1..=5000",
            ),
            (
                &["--cubes", "99999999999999999999"][..],
                "pile: --cubes 99999999999999999999 must be a whole number within",
            ),
            (&["--cubes", "1.5"][..], "pile: --cubes 1.5 must be a whole"),
            (
                &["--seconds", "0.008"][..],
                "pile: --seconds 0.008 must be in [1/60, 600]",
            ),
            (
                &["--cubes", "lots"][..],
                "pile: --cubes `lots` is not a valid number",
            ),
            (
                &["--seconds", "0.1", "--every", "1"][..],
                "pile: --every 1 must be in",
            ),
        ] {
            let err = pile(args).expect_err("rejected");
            assert!(err.starts_with(message), "{args:?}: {err}");
        }
        let args = strings(&["--runs", "0"]);
        let err = peers(Some("heap"), &Flags::parse("peers", &args)).expect_err("rejected");
        assert_eq!(err, "peers: --runs 0 must be a whole number within 1..=100");
    }

    #[test]
    fn flags_pair_names_with_values() {
        let args = strings(&["--out", "d", "--quick"]);
        let flags = Flags::parse("lab", &args).expect("parses");
        assert_eq!(flags.get("out"), Some("d"));
        assert!(flags.switch("quick"));
        let args = strings(&["--frames", "12"]);
        let flags = Flags::parse("screenshot", &args).expect("parses");
        assert_eq!(flags.number::<u32>("frames"), Ok(Some(12)));
        assert!(flags
            .number::<u32>("size")
            .expect("absent is fine")
            .is_none());
    }

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|s| s.to_string()).collect()
    }

    #[test]
    fn unknown_repeated_and_valueless_flags_are_errors() {
        let cases = [
            (
                "screenshot",
                &["--frame", "3"][..],
                "unknown flag --frame (its flags: --scene",
            ),
            (
                "screenshot",
                &["--frames", "3", "--frames", "4"][..],
                "--frames is given twice",
            ),
            ("screenshot", &["--frames"][..], "--frames needs a value"),
            (
                "screenshot",
                &["--frames", "--size", "2x2"][..],
                "--frames needs a value",
            ),
            (
                "lab",
                &["--quick", "yes"][..],
                "--quick takes no value (got `yes`)",
            ),
            ("hash", &["12"][..], "unexpected argument `12`"),
        ];
        for (command, args, expected) in cases {
            let args = strings(args);
            let err = Flags::parse(command, &args).err().expect("refused");
            assert!(err.starts_with(command) && err.contains(expected), "{err}");
        }
    }

    #[test]
    fn every_command_in_the_usage_has_its_flags_listed() {
        for (command, valued, _) in COMMAND_FLAGS {
            assert!(USAGE.contains(&format!("wobble {command}")), "{command}");
            for flag in *valued {
                assert!(USAGE.contains(&format!("--{flag}")), "{command} --{flag}");
            }
        }
    }
}
