//! Classical fourth-order Runge-Kutta.

use super::{accelerations, Scratch, StepConfig};
use crate::physics::SpringMesh;

/// Four stages on (x, v). Stage `i`'s state is `x0 + c_i h k_{i-1}^x`, `v0 + c_i h k_{i-1}^v`, where the
/// position slope `k^x` is the previous stage's velocity; slopes are summed in `sx`, `sv` with the
/// fixed weights 1, 2, 2, 1.
pub(super) fn substep(mesh: &mut SpringMesh, config: &StepConfig, s: &mut Scratch, h: f32) {
    let p = &mut mesh.particles;
    let env = &config.environment;
    accelerations(
        &mesh.springs,
        &mesh.kinds,
        &p.inv_mass,
        env,
        &p.pos,
        &p.vel,
        &mut p.force,
        &mut s.acc,
    );
    for ((((sx, sv), vt), &v), &a) in
        s.sx.iter_mut()
            .zip(s.sv.iter_mut())
            .zip(s.vt.iter_mut())
            .zip(&p.vel)
            .zip(&s.acc)
    {
        *sx = v;
        *sv = a;
        *vt = v;
    }
    for (c, weight) in [(0.5f32, 2.0f32), (0.5, 2.0), (1.0, 1.0)] {
        let step = h * c;
        for ((((xt, vt), &x), &v), &a) in
            s.xt.iter_mut()
                .zip(s.vt.iter_mut())
                .zip(&p.pos)
                .zip(&p.vel)
                .zip(&s.acc)
        {
            // `vt` still holds the previous stage's velocity, which is the position slope.
            *xt = x + *vt * step;
            *vt = v + a * step;
        }
        accelerations(
            &mesh.springs,
            &mesh.kinds,
            &p.inv_mass,
            env,
            &s.xt,
            &s.vt,
            &mut p.force,
            &mut s.acc,
        );
        for (((sx, sv), &vt), &a) in s.sx.iter_mut().zip(s.sv.iter_mut()).zip(&s.vt).zip(&s.acc) {
            *sx += vt * weight;
            *sv += a * weight;
        }
    }
    let sixth = h / 6.0;
    for (((x, v), &sx), &sv) in p.pos.iter_mut().zip(p.vel.iter_mut()).zip(&s.sx).zip(&s.sv) {
        *x += sx * sixth;
        *v += sv * sixth;
    }
}
