//! Stability: the largest stable time step per integrator over a sweep of stiffness, by bisection.

use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::problems::{self, Variant, SPRING};
use super::svg::{loglog, Series};
use super::{write_file, LabError};
use crate::physics::{
    build_cloth, ClothDesc, Environment, SpringKindParams, SpringMesh, StepConfig, Stepper,
};

/// Largest stable dt found per stiffness, per variant.
#[derive(Debug, Clone)]
pub(crate) struct StabilityCurve {
    pub label: String,
    /// (k/m in 1/s^2, largest stable dt in s; `MAX_DT` means stable at the largest dt tried).
    pub points: Vec<(f64, f64)>,
}

/// All stability results.
#[derive(Debug, Clone)]
pub(crate) struct Stability {
    pub spring: Vec<StabilityCurve>,
    pub cloth: Vec<StabilityCurve>,
    pub cloth_clamped: Vec<StabilityCurve>,
    pub sim_seconds: f64,
}

/// Largest dt tried (the step configuration allows at most 1 s).
pub(crate) const MAX_DT: f64 = 1.0;
const MIN_DT: f64 = 1e-6;

/// True when `mesh` survives `seconds` at step `dt`: no NaN and the energy measure never exceeds
/// `limit` (10x its scale).
fn stable(
    mut mesh: SpringMesh,
    config: StepConfig,
    seconds: f64,
    energy: impl Fn(&SpringMesh) -> f64,
    limit: f64,
) -> bool {
    let Ok(mut stepper) = Stepper::new(config) else {
        return false;
    };
    let steps = (seconds / f64::from(config.dt)).ceil() as u64;
    for i in 0..steps {
        if stepper.step(&mut mesh).is_err() {
            return false;
        }
        if i % 16 == 0 || i + 1 == steps {
            if !mesh.is_finite() {
                return false;
            }
            if energy(&mesh) > limit {
                return false;
            }
        }
    }
    true
}

/// Log-space bisection for the stability boundary in `[MIN_DT, MAX_DT]`.
fn largest_stable_dt(iterations: u32, is_stable: impl Fn(f32) -> bool) -> f64 {
    if is_stable(MAX_DT as f32) {
        return MAX_DT;
    }
    let (mut lo, mut hi) = (MIN_DT, MAX_DT);
    for _ in 0..iterations {
        let mid = (lo * hi).sqrt();
        if is_stable(mid as f32) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

fn step_config(v: &Variant, dt: f32, environment: Environment) -> StepConfig {
    StepConfig {
        dt,
        substeps: 1,
        ..problems::config(v, 1, environment)
    }
}

/// An 8 x 8 cloth, 10 g particles 0.1 m apart, pinned at two corners; stretch stiffness `k`,
/// shear `k/5`, bend `k/50`, light damping; optionally the seed's clamp at 10 % on every kind.
fn cloth(k: f32, clamp: bool) -> Result<SpringMesh, LabError> {
    let kind = |k: f32| {
        let p = SpringKindParams::new(k, 0.01);
        if clamp {
            p.with_tolerance(0.1)
        } else {
            p
        }
    };
    let c = build_cloth(&ClothDesc {
        width: 8,
        height: 8,
        spacing: 0.1,
        particle_mass: 0.01,
        stretch: kind(k),
        shear: kind(k / 5.0),
        bend: kind(k / 50.0),
        pinned: vec![(0, 0), (7, 0)],
        ..ClothDesc::default()
    })?;
    Ok(c.mesh)
}

/// Runs the sweeps.
pub(crate) fn run(quick: bool) -> Result<Stability, LabError> {
    let (iterations, seconds) = if quick { (7, 2.0) } else { (12, 10.0) };
    let spring_km: Vec<f64> = if quick {
        vec![1e1, 1e3, 1e5]
    } else {
        vec![1e1, 1e2, 1e3, 1e4, 1e5, 1e6]
    };
    let cloth_k: Vec<f32> = if quick {
        vec![1e2, 1e4]
    } else {
        vec![1e2, 1e3, 1e4, 1e5]
    };
    let mut out = Stability {
        spring: Vec::new(),
        cloth: Vec::new(),
        cloth_clamped: Vec::new(),
        sim_seconds: seconds,
    };
    for v in problems::variants() {
        let mut pts = Vec::new();
        for &km in &spring_km {
            let spring = crate::lab::problems::DampedSpring {
                k: km * SPRING.m,
                b: 0.0,
                ..SPRING
            };
            let mesh = spring.mesh()?;
            let e0 = mesh.energy(&Environment::NONE);
            let dt = largest_stable_dt(iterations, |dt| {
                stable(
                    mesh.clone(),
                    step_config(&v, dt, Environment::NONE),
                    seconds,
                    |m| m.energy(&Environment::NONE),
                    10.0 * e0,
                )
            });
            pts.push((km, dt));
        }
        out.spring.push(StabilityCurve {
            label: v.label.to_string(),
            points: pts,
        });
        for clamp in [false, true] {
            let mut pts = Vec::new();
            for &k in &cloth_k {
                let mesh = cloth(k, clamp)?;
                let env = Environment::default();
                // Energy scale: the cloth's weight times its size (what falling can release).
                let weight: f64 = mesh
                    .particles
                    .inv_mass
                    .iter()
                    .filter(|&&w| w > 0.0)
                    .map(|&w| 9.81 / f64::from(w))
                    .sum();
                let limit = 10.0 * weight * 0.7;
                let dt = largest_stable_dt(iterations, |dt| {
                    stable(
                        mesh.clone(),
                        step_config(&v, dt, env),
                        seconds,
                        |m| m.kinetic_energy() + m.spring_energy(),
                        limit,
                    )
                });
                pts.push((f64::from(k) / 0.01, dt));
            }
            let curve = StabilityCurve {
                label: v.label.to_string(),
                points: pts,
            };
            if clamp {
                out.cloth_clamped.push(curve);
            } else {
                out.cloth.push(curve);
            }
        }
    }
    Ok(out)
}

/// Theoretical largest stable dt for one undamped spring of angular frequency `omega`.
pub(crate) fn theory(label: &str, omega: f64) -> Option<f64> {
    match label {
        "symplectic_euler" | "velocity_verlet" => Some(2.0 / omega),
        "rk4" => Some(2.0 * 2f64.sqrt() / omega),
        _ => None,
    }
}

fn csv(curves: &[StabilityCurve], with_theory: bool) -> String {
    let mut s = String::from("integrator,k_over_m,largest_stable_dt_s,theory_dt_s\n");
    for c in curves {
        for &(km, dt) in &c.points {
            let th = if with_theory {
                theory(&c.label, km.sqrt())
            } else {
                None
            };
            let th = th.map_or(String::new(), |t| format!("{t:e}"));
            let _ = writeln!(s, "{},{km:e},{dt:e},{th}", c.label);
        }
    }
    s
}

fn series(curves: &[StabilityCurve], suffix: &str, dashed: bool) -> Vec<Series> {
    curves
        .iter()
        .map(|c| Series {
            label: format!("{}{suffix}", c.label),
            points: c.points.clone(),
            dashed,
        })
        .collect()
}

/// Writes CSV files and plots.
pub(crate) fn write(st: &Stability, dir: &Path, files: &mut Vec<PathBuf>) -> Result<(), LabError> {
    write_file(dir, "stability_spring.csv", &csv(&st.spring, true), files)?;
    let mut cloth_csv = csv(&st.cloth, false);
    cloth_csv.push_str(
        &csv(&st.cloth_clamped, false)
            .replace("integrator,k_over_m,largest_stable_dt_s,theory_dt_s\n", ""),
    );
    let mut lines: Vec<String> = cloth_csv.lines().map(str::to_string).collect();
    // Mark the clamped half.
    let n = st.cloth.iter().map(|c| c.points.len()).sum::<usize>();
    for (i, l) in lines.iter_mut().enumerate().skip(1) {
        let clamp = if i > n { "yes" } else { "no" };
        l.push_str(&format!(",{clamp}"));
    }
    lines[0].push_str(",seed_clamp");
    write_file(
        dir,
        "stability_cloth.csv",
        &(lines.join("\n") + "\n"),
        files,
    )?;

    let mut s = series(&st.spring, "", false);
    let kms: Vec<f64> = st
        .spring
        .first()
        .map(|c| c.points.iter().map(|p| p.0).collect())
        .unwrap_or_default();
    s.push(Series {
        label: "theory 2/omega".into(),
        points: kms.iter().map(|&k| (k, 2.0 / k.sqrt())).collect(),
        dashed: true,
    });
    s.push(Series {
        label: "theory rk4 2.83/omega".into(),
        points: kms.iter().map(|&k| (k, 2.83 / k.sqrt())).collect(),
        dashed: true,
    });
    let svg = loglog(
        "One undamped spring: largest stable dt",
        "k/m (1/s^2)",
        "largest stable dt (s)",
        &s,
    );
    write_file(dir, "stability_spring.svg", &svg, files)?;
    let mut s = series(&st.cloth, "", false);
    s.extend(series(&st.cloth_clamped, " +clamp", true));
    let svg = loglog(
        "Cloth 8x8: largest stable dt, without and with the seed's clamp",
        "stretch k/m (1/s^2)",
        "largest stable dt (s)",
        &s,
    );
    write_file(dir, "stability_cloth.svg", &svg, files)?;
    Ok(())
}
