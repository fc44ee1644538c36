//! Work-precision: error against cost for every integrator over a sweep of substeps per frame.

use std::fmt::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use glam::DVec3;

use super::problems::{self, Variant, FRAME, SPRING};
use super::svg::{loglog, Series};
use super::{write_file, LabError};
use crate::physics::{Environment, SpringMesh, StepConfig, Stepper};

/// One run: a variant at one substep count.
#[derive(Debug, Clone)]
pub(crate) struct Point {
    pub substeps: u32,
    /// Wall time per particle per 1/60 s frame (all substeps), in ns.
    pub ns_per_particle_frame: f64,
    /// Wall time of the whole run in ms.
    pub total_ms: f64,
    /// Position RMS error at the final time relative to the object's size, in %.
    pub pos_err_pct: f64,
    /// Energy error at the final time relative to the energy scale of the problem.
    pub energy_err: f64,
    /// Worst |l - L0| / L0 seen over the run.
    pub worst_stretch: f64,
}

/// One variant's sweep.
#[derive(Debug, Clone)]
pub(crate) struct Curve {
    pub label: &'static str,
    pub points: Vec<Point>,
}

/// All work-precision results.
#[derive(Debug, Clone)]
pub(crate) struct WorkPrecision {
    pub spring: Vec<Curve>,
    pub cloth: Vec<Curve>,
    pub soft: Vec<Curve>,
    /// Cloth reference convergence: (f64 RK4 substeps, RMS difference to the next halving in %).
    pub cloth_convergence: Vec<(u32, f64)>,
    pub cloth_reference_substeps: u32,
    /// Gradient norm left by the static solver (N).
    pub soft_residual: f64,
    pub substeps: Vec<u32>,
}

/// Steps `frames` frames, calling `sample` after each; stops early on NaN. Returns (ns of stepping, finite).
fn simulate(
    mesh: &mut SpringMesh,
    config: StepConfig,
    frames: u32,
    mut sample: impl FnMut(&SpringMesh),
) -> Result<(f64, bool), LabError> {
    let mut stepper = Stepper::new(config)?;
    let mut ns = 0.0;
    for _ in 0..frames {
        let t = Instant::now();
        stepper.step(mesh)?;
        ns += t.elapsed().as_secs_f64() * 1e9;
        if !mesh.is_finite() {
            return Ok((ns, false));
        }
        sample(mesh);
    }
    Ok((ns, true))
}

#[allow(
    clippy::too_many_arguments,
    reason = "one flat record of a run's measurements"
)]
fn point(
    substeps: u32,
    ns: f64,
    particles: usize,
    frames: u32,
    finite: bool,
    pos_err: f64,
    energy_err: f64,
    stretch: f64,
) -> Point {
    let bad = |v: f64| {
        if finite && v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    };
    Point {
        substeps,
        ns_per_particle_frame: ns / (particles as f64 * f64::from(frames)),
        total_ms: ns * 1e-6,
        pos_err_pct: bad(pos_err),
        energy_err: bad(energy_err),
        worst_stretch: bad(stretch),
    }
}

fn run_spring(v: &Variant, substeps: u32) -> Result<Point, LabError> {
    let frames = 120;
    let mut mesh = SPRING.mesh()?;
    let mut worst = 0.0f64;
    let (ns, finite) = simulate(
        &mut mesh,
        problems::config(v, substeps, Environment::NONE),
        frames,
        |m| {
            worst = worst.max(f64::from(m.worst_stretch()));
        },
    )?;
    let t = f64::from(frames) * f64::from(FRAME);
    let (x, xv) = SPRING.exact(t);
    let exact = DVec3::new(1.0 + x, 0.0, 0.0);
    let err = (mesh.particles.pos[1].as_dvec3() - exact).length() / SPRING.x0 * 100.0;
    let e0 = SPRING.energy(SPRING.x0, 0.0);
    let e = mesh.energy(&Environment::NONE);
    let e_err = (e - SPRING.energy(x, xv)).abs() / e0;
    Ok(point(substeps, ns, 1, frames, finite, err, e_err, worst))
}

const CLOTH_FRAMES: u32 = 60;
const CLOTH_SIZE: f64 = 1.1;

/// Runs the cloth; short runs are repeated (up to 3 times) and the fastest timing is kept, since a
/// single millisecond-scale timing is easily disturbed by the OS.
fn run_cloth(
    config: StepConfig,
    clamp: bool,
) -> Result<(SpringMesh, f64, bool, f64, f64), LabError> {
    let mut best = run_cloth_once(config, clamp)?;
    for _ in 0..2 {
        if best.1 > 50e6 {
            break;
        }
        let again = run_cloth_once(config, clamp)?;
        best.1 = best.1.min(again.1);
    }
    Ok(best)
}

fn run_cloth_once(
    config: StepConfig,
    clamp: bool,
) -> Result<(SpringMesh, f64, bool, f64, f64), LabError> {
    let cloth = problems::hanging_cloth(clamp)?;
    let mut mesh = cloth.mesh;
    let e0 = mesh.energy(&config.environment);
    let mut worst = 0.0f64;
    let (ns, finite) = simulate(&mut mesh, config, CLOTH_FRAMES, |m| {
        worst = worst.max(f64::from(m.worst_stretch()))
    })?;
    Ok((mesh, ns, finite, worst, e0))
}

const SOFT_FRAMES: u32 = 360;
const SOFT_SIZE: f64 = 0.5;

/// Runs every variant over every substep count on the three problems.
pub(crate) fn run(quick: bool) -> Result<WorkPrecision, LabError> {
    let substeps: Vec<u32> = if quick {
        vec![1, 4, 16, 64]
    } else {
        vec![1, 2, 4, 8, 16, 32, 64, 128]
    };
    let variants = problems::variants();
    let rk4 = variants
        .iter()
        .find(|v| v.label == "rk4")
        .cloned()
        .ok_or(LabError::Physics(
            crate::physics::PhysicsError::InvalidParameter {
                name: "rk4 variant",
                value: 0.0,
                expected: "present",
            },
        ))?;

    // Cloth reference: f64 RK4 at successive halvings; the finest is the reference.
    let cloth_env = problems::env(0.2);
    let ladder: Vec<u32> = if quick {
        vec![16, 32, 64]
    } else {
        vec![16, 32, 64, 128, 256]
    };
    let start = problems::hanging_cloth(false)?.mesh;
    let mut finals: Vec<Vec<DVec3>> = Vec::new();
    for &s in &ladder {
        let dt = f64::from(FRAME) / f64::from(s);
        finals.push(problems::reference_rk4_f64(
            &start,
            cloth_env,
            dt,
            u64::from(CLOTH_FRAMES) * u64::from(s),
        ));
    }
    let reference: Vec<DVec3> = finals.last().cloned().unwrap_or_default();
    let mut ref_mesh = start.clone();
    for (p, r) in ref_mesh.particles.pos.iter_mut().zip(&reference) {
        *p = r.as_vec3();
    }
    // The reference's final velocity is not kept, so its energy uses the finest f32 RK4 run.
    let (fine, _, _, _, e0) = run_cloth(problems::config(&rk4, 256, cloth_env), false)?;
    let ref_energy = (e0, fine.energy(&cloth_env));
    let mut cloth_convergence = Vec::new();
    for i in 0..finals.len().saturating_sub(1) {
        let d: f64 = finals[i]
            .iter()
            .zip(&finals[i + 1])
            .map(|(x, y)| (*x - *y).length_squared())
            .sum();
        cloth_convergence.push((
            ladder[i],
            (d / finals[i].len() as f64).sqrt() / CLOTH_SIZE * 100.0,
        ));
    }
    let cloth_reference_substeps = *ladder.last().unwrap_or(&0);
    let e_scale = (ref_energy.0 - ref_energy.1).abs().max(1e-12);

    // Soft body reference: the static equilibrium.
    let soft_env = problems::env(2.0);
    let body = problems::soft_cube()?;
    let (eq, soft_residual) = problems::static_equilibrium(&body.mesh, soft_env.gravity);
    let mut eq_mesh = body.mesh.clone();
    for (p, e) in eq_mesh.particles.pos.iter_mut().zip(&eq) {
        *p = e.as_vec3();
    }
    let e_eq = eq_mesh.energy(&soft_env);
    let soft_e_scale = (body.mesh.energy(&soft_env) - e_eq).abs().max(1e-12);

    let (mut spring, mut cloth, mut soft) = (Vec::new(), Vec::new(), Vec::new());
    let mut clamp_curves = Vec::new();
    for v in &variants {
        let mut sp = Vec::new();
        let mut cl = Vec::new();
        let mut so = Vec::new();
        for &s in &substeps {
            sp.push(run_spring(v, s)?);

            let (mesh, ns, finite, worst, _) = run_cloth(problems::config(v, s, cloth_env), false)?;
            let err = problems::rms(&mesh.particles.pos, &reference) / CLOTH_SIZE * 100.0;
            let e_err = (mesh.energy(&cloth_env) - ref_energy.1).abs() / e_scale;
            cl.push(point(
                s,
                ns,
                mesh.particles.len(),
                CLOTH_FRAMES,
                finite,
                err,
                e_err,
                worst,
            ));

            let mut mesh = body.mesh.clone();
            let (ns, finite) = simulate(
                &mut mesh,
                problems::config(v, s, soft_env),
                SOFT_FRAMES,
                |_| {},
            )?;
            let err = problems::rms(&mesh.particles.pos, &eq) / SOFT_SIZE * 100.0;
            let e_err = (mesh.energy(&soft_env) - e_eq).abs() / soft_e_scale;
            so.push(point(
                s,
                ns,
                mesh.particles.len(),
                SOFT_FRAMES,
                finite,
                err,
                e_err,
                f64::from(mesh.worst_stretch()),
            ));
        }
        spring.push(Curve {
            label: v.label,
            points: sp,
        });
        if v.integrator == crate::physics::Integrator::Xpbd {
            // The clamp variants go on the cloth plot only, after the plain ones.
            for cv in problems::clamp_variants() {
                let mut pts = Vec::new();
                for &s in &substeps {
                    let (mesh, ns, finite, worst, _) =
                        run_cloth(problems::config(&cv, s, cloth_env), cv.clamp)?;
                    let err = problems::rms(&mesh.particles.pos, &reference) / CLOTH_SIZE * 100.0;
                    let e_err = (mesh.energy(&cloth_env) - ref_energy.1).abs() / e_scale;
                    pts.push(point(
                        s,
                        ns,
                        mesh.particles.len(),
                        CLOTH_FRAMES,
                        finite,
                        err,
                        e_err,
                        worst,
                    ));
                }
                clamp_curves.push(Curve {
                    label: cv.label,
                    points: pts,
                });
            }
        }
        cloth.push(Curve {
            label: v.label,
            points: cl,
        });
        soft.push(Curve {
            label: v.label,
            points: so,
        });
    }
    cloth.extend(clamp_curves);
    Ok(WorkPrecision {
        spring,
        cloth,
        soft,
        cloth_convergence,
        cloth_reference_substeps,
        soft_residual,
        substeps,
    })
}

fn csv(curves: &[Curve]) -> String {
    let mut s = String::from("integrator,substeps,dt_s,ns_per_particle_frame,total_ms,pos_err_pct,energy_err,worst_stretch\n");
    for c in curves {
        for p in &c.points {
            let _ = writeln!(
                s,
                "{},{},{:e},{:.3},{:.4},{:e},{:e},{:e}",
                c.label,
                p.substeps,
                f64::from(FRAME) / f64::from(p.substeps),
                p.ns_per_particle_frame,
                p.total_ms,
                p.pos_err_pct,
                p.energy_err,
                p.worst_stretch
            );
        }
    }
    s
}

fn series(curves: &[Curve], x: impl Fn(&Point) -> f64, y: impl Fn(&Point) -> f64) -> Vec<Series> {
    curves
        .iter()
        .map(|c| Series {
            label: c.label.to_string(),
            points: c.points.iter().map(|p| (x(p), y(p))).collect(),
            dashed: false,
        })
        .collect()
}

/// Writes the CSV files and plots.
pub(crate) fn write(
    wp: &WorkPrecision,
    dir: &Path,
    files: &mut Vec<PathBuf>,
) -> Result<(), LabError> {
    let cost = |p: &Point| p.ns_per_particle_frame;
    let err = |p: &Point| p.pos_err_pct;
    let dt = |p: &Point| f64::from(FRAME) / f64::from(p.substeps);
    for (name, title, curves) in [
        (
            "spring",
            "Damped spring: position error at t = 2 s vs cost",
            &wp.spring,
        ),
        (
            "cloth",
            "Hanging cloth 12x12: position RMS error at t = 1 s vs cost",
            &wp.cloth,
        ),
        (
            "soft",
            "Soft cube at rest: RMS distance to static equilibrium at t = 6 s vs cost",
            &wp.soft,
        ),
    ] {
        write_file(
            dir,
            &format!("work_precision_{name}.csv"),
            &csv(curves),
            files,
        )?;
        let svg = loglog(
            title,
            "cost: ns per particle per 1/60 s frame",
            "position error (% of size)",
            &series(curves, cost, err),
        );
        write_file(dir, &format!("work_precision_{name}.svg"), &svg, files)?;
    }
    let svg = loglog(
        "Hanging cloth: error vs substep dt",
        "substep dt (s)",
        "position error (% of size)",
        &series(&wp.cloth, dt, err),
    );
    write_file(dir, "error_vs_dt_cloth.svg", &svg, files)?;
    let svg = loglog(
        "Damped spring: energy error at t = 2 s vs substep dt",
        "substep dt (s)",
        "|E - E_exact| / E0",
        &series(&wp.spring, dt, |p| p.energy_err),
    );
    write_file(dir, "energy_vs_dt_spring.svg", &svg, files)?;
    Ok(())
}
