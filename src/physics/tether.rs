//! Long-range attachments (Kim, Chentanez and Müller 2012): a particle may not move farther from a
//! pinned anchor than its rest distance. A chain of springs hanging from a pin stretches by the sum
//! of every spring's error, which grows with resolution; one unilateral constraint per particle
//! bounds the whole chain at once, for the cost of a single extra sweep.

use glam::{Vec3, Vec3A};

use super::PhysicsError;

/// `particle` stays within `length` of `anchor` while the anchor is pinned (inverse mass 0); a
/// released anchor disables its tethers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tether {
    /// The constrained particle.
    pub particle: u32,
    /// The pinned particle it hangs from.
    pub anchor: u32,
    /// Largest allowed distance in metres (the rest distance).
    pub length: f32,
}

/// Checks every tether's indices and length (tethers are few: once per step is cheap).
pub(crate) fn validate(tethers: &[Tether], count: usize) -> Result<(), PhysicsError> {
    for (tether, t) in tethers.iter().enumerate() {
        for (role, i) in [("particle", t.particle), ("anchor", t.anchor)] {
            if i as usize >= count {
                return Err(PhysicsError::InvalidTether {
                    tether,
                    what: format!("{role} {i} does not exist (there are {count} particles)"),
                });
            }
        }
        if !(t.length.is_finite() && t.length >= 0.0) {
            return Err(PhysicsError::InvalidTether {
                tether,
                what: format!("length {} must be finite and >= 0 metres", t.length),
            });
        }
    }
    Ok(())
}

/// Projects every taut tether after a force-based substep: moves its particle back onto the
/// sphere of allowed distance and removes its outward velocity. Only ever removes motion.
pub(crate) fn project_velocity(
    tethers: &[Tether],
    pos: &mut [Vec3],
    vel: &mut [Vec3],
    inv_mass: &[f32],
) {
    for t in tethers {
        if let Some((n, corr)) = correction(
            t,
            inv_mass,
            pos[t.particle as usize],
            pos[t.anchor as usize],
        ) {
            let p = t.particle as usize;
            pos[p] += corr;
            let out = vel[p].dot(n);
            if out > 0.0 {
                vel[p] -= n * out;
            }
        }
    }
}

/// Projects every taut tether inside an XPBD substep (`xd`: position and substep displacement per
/// particle; the velocity follows from the displacement). Only ever removes motion.
pub(crate) fn project(tethers: &[Tether], xd: &mut [[Vec3A; 2]], inv_mass: &[f32]) {
    for t in tethers {
        let p = t.particle as usize;
        let ([x, d], [anchor, _]) = (xd[p], xd[t.anchor as usize]);
        if let Some((_, corr)) = correction(t, inv_mass, x.into(), anchor.into()) {
            let corr = Vec3A::from(corr);
            xd[p] = [x + corr, d + corr];
        }
    }
}

/// The tether's direction and the move that puts its particle back in reach, when it is active
/// (anchor pinned, particle free) and taut.
#[inline]
fn correction(t: &Tether, inv_mass: &[f32], x: Vec3, anchor: Vec3) -> Option<(Vec3, Vec3)> {
    if inv_mass[t.anchor as usize] > 0.0 || inv_mass[t.particle as usize] == 0.0 {
        return None;
    }
    let d = x - anchor;
    let l2 = d.length_squared();
    if l2 <= t.length * t.length {
        return None;
    }
    let l = l2.sqrt();
    let n = d * (1.0 / l);
    Some((n, n * (t.length - l)))
}

/// Tethers from every free particle to its `per_particle` nearest anchors (by rest distance),
/// appended to `out`. `anchors` lists the pinned particles; `rest` gives rest positions.
pub(crate) fn nearest_anchors(
    rest: &[Vec3],
    anchors: &[u32],
    per_particle: usize,
    out: &mut Vec<Tether>,
) {
    let mut best: Vec<(f32, u32)> = Vec::with_capacity(anchors.len());
    for (i, &x) in rest.iter().enumerate() {
        if anchors.contains(&(i as u32)) {
            continue;
        }
        best.clear();
        best.extend(anchors.iter().map(|&a| (x.distance(rest[a as usize]), a)));
        best.sort_by(|l, r| l.0.total_cmp(&r.0));
        out.extend(
            best.iter()
                .take(per_particle)
                .map(|&(length, anchor)| Tether {
                    particle: i as u32,
                    anchor,
                    length,
                }),
        );
    }
}
