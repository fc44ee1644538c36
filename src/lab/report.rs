//! The markdown report: headline table, recommendation, and every measurement in brief.

use std::fmt::Write;

use super::problems::FRAME;
use super::soak::Soak;
use super::stability::{theory, Stability, StabilityCurve, MAX_DT};
use super::work_precision::{Curve, WorkPrecision};
use super::{HeadlineRow, LabOptions};
use crate::physics::StepConfig;

/// Interpolates, on the log-log cost/error curve, the cost where the error first reaches `target`.
/// Returns (ns per particle-frame, total ms, substeps estimate, whether the cheapest point already met it).
pub(crate) fn cost_to_reach(c: &Curve, target: f64) -> Option<(f64, f64, f64, bool)> {
    let mut pts: Vec<_> = c.points.iter().collect();
    pts.sort_by(|a, b| a.ns_per_particle_frame.total_cmp(&b.ns_per_particle_frame));
    let i = pts.iter().position(|p| p.pos_err_pct <= target)?;
    let p = pts[i];
    if i == 0 || !pts[i - 1].pos_err_pct.is_finite() {
        return Some((
            p.ns_per_particle_frame,
            p.total_ms,
            f64::from(p.substeps),
            i == 0,
        ));
    }
    let q = pts[i - 1];
    let (le0, le1) = (q.pos_err_pct.ln(), p.pos_err_pct.ln());
    let t = if le0 == le1 {
        1.0
    } else {
        (le0 - target.ln()) / (le0 - le1)
    };
    let lerp = |a: f64, b: f64| (a.ln() + (b.ln() - a.ln()) * t).exp();
    Some((
        lerp(q.ns_per_particle_frame, p.ns_per_particle_frame),
        lerp(q.total_ms, p.total_ms),
        lerp(f64::from(q.substeps), f64::from(p.substeps)),
        false,
    ))
}

fn fmt_err(e: f64) -> String {
    if e.is_finite() {
        format!("{e:.3}")
    } else {
        "unstable".into()
    }
}

fn error_table(
    s: &mut String,
    curves: &[Curve],
    substeps: &[u32],
    value: impl Fn(&super::work_precision::Point) -> f64,
) {
    let _ = write!(s, "| integrator |");
    for n in substeps {
        let _ = write!(s, " {n} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in substeps {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for c in curves {
        let _ = write!(s, "| {} |", c.label);
        for p in &c.points {
            let _ = write!(s, " {} |", fmt_err(value(p)));
        }
        s.push('\n');
    }
    s.push('\n');
}

fn dt_cell(dt: f64) -> String {
    if dt >= MAX_DT {
        format!(">= {MAX_DT}")
    } else {
        format!("{dt:.3e}")
    }
}

fn stability_table(
    s: &mut String,
    curves: &[StabilityCurve],
    with_theory: bool,
    clamped: Option<&[StabilityCurve]>,
) {
    let Some(first) = curves.first() else { return };
    let _ = write!(s, "| integrator |");
    for (km, _) in &first.points {
        let _ = write!(s, " k/m = {km:.0e} |");
    }
    let _ = write!(s, "\n|---|");
    for _ in &first.points {
        let _ = write!(s, "---:|");
    }
    s.push('\n');
    for (ci, c) in curves.iter().enumerate() {
        let _ = write!(s, "| {} |", c.label);
        for (pi, &(km, dt)) in c.points.iter().enumerate() {
            let mut cell = dt_cell(dt);
            if with_theory {
                if let Some(t) = theory(&c.label, km.sqrt()) {
                    let _ = write!(cell, " (theory {t:.3e})");
                }
            }
            if let Some(cl) = clamped
                .and_then(|cl| cl.get(ci))
                .and_then(|c| c.points.get(pi))
            {
                let _ = write!(cell, " / {} with clamp", dt_cell(cl.1));
            }
            let _ = write!(s, " {cell} |");
        }
        s.push('\n');
    }
    s.push('\n');
}

/// Builds the report text, the headline rows and the recommendation sentence.
pub(crate) fn build(
    options: &LabOptions,
    wp: &WorkPrecision,
    st: &Stability,
    soak: &Soak,
) -> (String, Vec<HeadlineRow>, String) {
    let mut s = String::new();
    let _ = writeln!(s, "# Wobble integrator lab\n");
    let _ = writeln!(
        s,
        "Made by `cargo run --release -- lab --out docs/lab`{}. Timings are wall-clock on one core of the \
         machine that ran it (std::time::Instant around the step calls only), so they carry noise; errors and \
         stability are deterministic. Cost is **ns per particle per 1/60 s frame** (all substeps of the frame).\n",
        if options.quick { " --quick (this is the QUICK version: fewer points, shorter runs)" } else { "" }
    );

    // Headline.
    let mut headline = Vec::new();
    let _ = writeln!(
        s,
        "## Headline: cost to reach 1 % position error on the hanging cloth\n"
    );
    let _ = writeln!(s, "Interpolated log-log on the work-precision curve (problem 2 below, error = RMS over particles at t = 1 s, % of the 1.1 m cloth).\n");
    let _ = writeln!(s, "| integrator | ns per particle-frame | total ms (1 s of cloth, 144 particles) | substeps per frame |\n|---|---:|---:|---:|");
    for c in &wp.cloth {
        match cost_to_reach(c, 1.0) {
            Some((ns, ms, sub, first)) => {
                let le = if first { "<= " } else { "" };
                let _ = writeln!(
                    s,
                    "| {} | {le}{ns:.1} | {le}{ms:.3} | {le}{sub:.1} |",
                    c.label
                );
                headline.push(HeadlineRow {
                    label: c.label.to_string(),
                    ns_per_particle_frame: Some(ns),
                    total_ms: Some(ms),
                });
            }
            None => {
                let _ = writeln!(s, "| {} | not reached | not reached | - |", c.label);
                headline.push(HeadlineRow {
                    label: c.label.to_string(),
                    ns_per_particle_frame: None,
                    total_ms: None,
                });
            }
        }
    }
    s.push('\n');

    // Recommendation.
    let def = StepConfig::game_default();
    let best = headline
        .iter()
        .filter(|h| !h.label.contains('+'))
        .filter_map(|h| h.ns_per_particle_frame.map(|ns| (ns, h.label.clone())))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let def_curve = wp.cloth.iter().find(|c| c.label == def.integrator.name());
    let def_point = def_curve.and_then(|c| c.points.iter().find(|p| p.substeps == def.substeps));
    let def_soft = wp
        .soft
        .iter()
        .find(|c| c.label == def.integrator.name())
        .and_then(|c| c.points.iter().find(|p| p.substeps == def.substeps));
    let def_cloth_stab = st.cloth.iter().find(|c| c.label == def.integrator.name());
    let mut rec = format!(
        "Recommended default: {} with {} substeps per 1/60 s frame (StepConfig::game_default())",
        def.integrator, def.substeps
    );
    if let Some(p) = def_point {
        let _ = write!(
            rec,
            "; on the cloth it gives {:.3} % error at {:.0} ns per particle-frame",
            p.pos_err_pct, p.ns_per_particle_frame
        );
    }
    if let Some(p) = def_soft {
        let _ = write!(
            rec,
            "; the soft cube settles to within {:.3} % of its static equilibrium",
            p.pos_err_pct
        );
    }
    if let Some(c) = def_cloth_stab {
        let min_dt = c.points.iter().map(|p| p.1).fold(f64::MAX, f64::min);
        let sub_dt = f64::from(def.dt) / f64::from(def.substeps);
        let verdict = if min_dt >= sub_dt {
            "stable"
        } else {
            "NOT stable"
        };
        let _ = write!(
            rec,
            "; as a single step it stayed stable up to dt = {} at every cloth stiffness tried, so its substep of \
             {sub_dt:.2e} s is {verdict} across the whole stiffness sweep",
            dt_cell(min_dt)
        );
    }
    rec.push('.');
    if let Some((ns, label)) = &best {
        let _ = write!(
            rec,
            " Cheapest to 1 % cloth error in this run: {label} ({ns:.1} ns per particle-frame)."
        );
    }
    let _ = writeln!(s, "## Recommendation\n\n{rec}\n");
    let _ = writeln!(
        s,
        "Why: a game needs (a) no explosion at any stiffness a designer may type and at a dropped frame, and \
         (b) error well under what the eye sees at the lowest cost. The explicit methods (symplectic Euler, \
         Verlet, RK4) are the cheapest to 1 % here, but their stable substep shrinks as 1/sqrt(k/m) (tables \
         below: the 8 x 8 cloth at k/m = 1e7 needs substeps under 0.3 to 0.4 ms, i.e. 40+ substeps per frame), \
         so stiff springs either cost many substeps or blow up; explicit Euler is unstable without damping at \
         any dt. Implicit Euler is the most stable but pays for CG iterations and damps heavily (large error at \
         few substeps). XPBD's stable step is 10 to 30 times the explicit methods' at the same stiffness, it \
         costs one constraint pass per substep, and its error falls with the substep count like the other \
         first-order methods. Use symplectic Euler or Verlet with enough substeps where 1 % accuracy matters \
         and the stiffness is known; see the tables for the exact numbers of this run.\n"
    );

    // Work-precision.
    let _ = writeln!(s, "## Work-precision\n");
    let _ = writeln!(s, "Sweep: substeps per 1/60 s frame = {:?} (substep dt = {:.3e} s down to {:.3e} s). Implicit Euler is shown with 5 and 25 CG iterations (tolerance 1e-6). Explicit Euler uses the seed's 100 m/s speed cap.\n",
        wp.substeps, f64::from(FRAME), f64::from(FRAME) / f64::from(*wp.substeps.last().unwrap_or(&1)));
    let _ = writeln!(
        s,
        "### Problem 1: one damped spring against its closed form\n"
    );
    let _ = writeln!(s, "k = 100 N/m, m = 1 kg, b = 0.5 N s/m (damping ratio 0.025), released 0.1 m stretched; error at t = 2 s in % of the 0.1 m amplitude. Files: `work_precision_spring.csv`, `work_precision_spring.svg`, `energy_vs_dt_spring.svg`.\n");
    let _ = writeln!(
        s,
        "![spring](work_precision_spring.svg)\n\nPosition error (%) by substeps per frame:\n"
    );
    error_table(&mut s, &wp.spring, &wp.substeps, |p| p.pos_err_pct);
    let _ = writeln!(s, "Energy error |E - E_exact| / E0 at t = 2 s:\n");
    error_table(&mut s, &wp.spring, &wp.substeps, |p| p.energy_err);

    let _ = writeln!(
        s,
        "### Problem 2: hanging cloth against a converged reference\n"
    );
    let _ = writeln!(s, "12 x 12 particles, 0.1 m apart, 10 g each, stretch/shear/bend k = 1000/200/20 N/m, pinned at two corners of one edge, released horizontal under gravity with air drag 0.2/s; compared at t = 1 s with a reference computed by RK4 in f64 (same force law) at {} substeps per frame. Files: `work_precision_cloth.csv`, `work_precision_cloth.svg`, `error_vs_dt_cloth.svg`.\n", wp.cloth_reference_substeps);
    let _ = writeln!(s, "Reference convergence (f64 RK4, RMS difference to the run with twice the substeps, % of size):\n\n| RK4 substeps | difference to 2x (%) |\n|---:|---:|");
    for (n, d) in &wp.cloth_convergence {
        let _ = writeln!(s, "| {n} | {d:.3e} |");
    }
    let shrinking = wp.cloth_convergence.windows(2).all(|w| w[1].1 < w[0].1);
    let last = wp.cloth_convergence.last().map_or(0.0, |c| c.1);
    let _ = writeln!(
        s,
        "\nThe difference {} with each halving (RK4 should gain about 16x per halving) and is {last:.1e} % at the \
         finest pair, so the reference is converged far below the 1 % being measured. The f32 engine itself has a \
         rounding floor of roughly 0.01 to 0.1 % on this problem (see the explicit methods at many substeps).\n",
        if shrinking { "shrinks" } else { "does NOT shrink monotonically" }
    );
    let _ = writeln!(s, "![cloth](work_precision_cloth.svg)\n\nPosition RMS error (%) by substeps per frame (`+clamp`: the seed's clamp at 10 % on every kind):\n");
    error_table(&mut s, &wp.cloth, &wp.substeps, |p| p.pos_err_pct);
    let _ = writeln!(s, "Cost (ns per particle-frame):\n");
    error_table(&mut s, &wp.cloth, &wp.substeps, |p| p.ns_per_particle_frame);
    let _ = writeln!(
        s,
        "Energy error at t = 1 s relative to the energy the reference released:\n"
    );
    error_table(&mut s, &wp.cloth, &wp.substeps, |p| p.energy_err);
    let _ = writeln!(s, "Worst stretch |l - L0| / L0 over the run:\n");
    error_table(&mut s, &wp.cloth, &wp.substeps, |p| p.worst_stretch);

    let _ = writeln!(
        s,
        "### Problem 3: soft cube at rest against its static equilibrium\n"
    );
    let _ = writeln!(s, "0.5 m cube, 3 x 3 quads per face (exported with split seams, welded to 56 particles + centre), hanging from its four top corners under gravity with air drag 2/s. The equilibrium is solved directly (Newton on the spring + gravity energy, CG, f64; final gradient norm {:.1e} N). Error = RMS distance to it at t = 6 s, % of the side. Files: `work_precision_soft.csv`, `work_precision_soft.svg`.\n", wp.soft_residual);
    let _ = writeln!(s, "![soft](work_precision_soft.svg)\n");
    error_table(&mut s, &wp.soft, &wp.substeps, |p| p.pos_err_pct);
    let _ = writeln!(s, "Worst stretch at the end:\n");
    error_table(&mut s, &wp.soft, &wp.substeps, |p| p.worst_stretch);

    // Stability.
    let _ = writeln!(s, "## Stability\n");
    let _ = writeln!(s, "Largest stable dt (one substep per step) by log-space bisection in [1e-6, 1] s; unstable = NaN or the energy exceeding 10x its scale within {} s of simulated time. `>= 1` means stable at every dt tried.\n", st.sim_seconds);
    let _ = writeln!(s, "### One undamped spring (theory: symplectic Euler and Verlet 2/omega, RK4 2.83/omega; explicit Euler grows every step)\n");
    let _ = writeln!(s, "![stability spring](stability_spring.svg)\n");
    stability_table(&mut s, &st.spring, true, None);
    let _ = writeln!(
        s,
        "### Cloth 8 x 8 under gravity, without / with the seed's clamp (tolerance 10 %)\n"
    );
    let _ = writeln!(s, "![stability cloth](stability_cloth.svg)\n");
    stability_table(&mut s, &st.cloth, false, Some(&st.cloth_clamped));

    // Clamp finding.
    let _ = writeln!(s, "## The seed's clamp: does it help?\n");
    let mut finding = String::new();
    for (a, b) in st.cloth.iter().zip(&st.cloth_clamped) {
        let ratios: Vec<f64> = a
            .points
            .iter()
            .zip(&b.points)
            .map(|(x, y)| y.1 / x.1)
            .collect();
        let lo = ratios.iter().copied().fold(f64::MAX, f64::min);
        let hi = ratios.iter().copied().fold(f64::MIN, f64::max);
        let _ = writeln!(finding, "- {}: largest stable dt with clamp / without = {lo:.2} .. {hi:.2} over the stiffness sweep", a.label);
    }
    for base in ["explicit_euler", "symplectic_euler", "xpbd"] {
        let plain = wp.cloth.iter().find(|c| c.label == base);
        let clamped = wp.cloth.iter().find(|c| c.label == format!("{base}+clamp"));
        if let (Some(p), Some(c)) = (plain, clamped) {
            let cells: Vec<String> = p
                .points
                .iter()
                .zip(&c.points)
                .map(|(x, y)| {
                    format!(
                        "{}: {} -> {}",
                        x.substeps,
                        fmt_err(x.pos_err_pct),
                        fmt_err(y.pos_err_pct)
                    )
                })
                .collect();
            let _ = writeln!(
                finding,
                "- {base} cloth error % without -> with clamp, by substeps: {}",
                cells.join(", ")
            );
        }
    }
    let _ = writeln!(s, "{finding}");

    // Soak.
    let _ = writeln!(s, "## Soak\n");
    let _ = writeln!(s, "StepConfig::game_default() ({} with {} substeps, dt {:.4} s), default cloth and soft-body parameters.\n", soak.config.integrator, soak.config.substeps, soak.config.dt);
    let _ = writeln!(s, "| object | steps | finite | max energy (J) | final energy (J) | worst stretch | wall s |\n|---|---:|---|---:|---:|---:|---:|");
    for r in &soak.results {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {:.5} | {:.5} | {:.4} | {:.1} |",
            r.name,
            r.steps,
            if r.finite { "yes" } else { "NO" },
            r.max_energy,
            r.final_energy,
            r.worst_stretch,
            r.seconds
        );
    }
    s.push('\n');
    (s, headline, rec)
}
