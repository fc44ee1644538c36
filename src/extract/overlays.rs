//! Debug overlays as coloured line segments: springs by strain, vertex normals, broad-phase
//! cells, contacts and the camera's spring. Off by default; when off they cost nothing.

use super::{ExtractedFrame, LineVertex};
use crate::game::{CameraRig, Game};
use glam::{Vec2, Vec3};

/// Most overlay lines in one frame: a pile's springs stop here rather than grow the buffer
/// without bound.
pub const MAX_OVERLAY_LINES: usize = 262_144;

/// Which overlays are drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Overlays {
    /// Every spring, blue compressed, white at rest, red stretched (full colour at 10 %).
    pub springs: bool,
    /// Each surface vertex's area-weighted normal, 8 cm long, yellow.
    pub normals: bool,
    /// The loose quadtree cell of each body, green, at the height of its lowest point.
    pub quadtree: bool,
    /// The last substep's contacts: a magenta tick along the normal.
    pub contacts: bool,
    /// The spring camera's spring, head to eye, cyan stretched / orange compressed, and a
    /// white line from the eye to a white cross where the spring holds the camera at rest.
    pub camera_spring: bool,
}

impl Overlays {
    /// The names `set` and `parse` accept, in the order of the fields.
    pub const NAMES: [&'static str; 5] = ["springs", "normals", "quadtree", "contacts", "camera"];

    /// Every overlay on.
    pub const ALL: Self = Self {
        springs: true,
        normals: true,
        quadtree: true,
        contacts: true,
        camera_spring: true,
    };

    /// Turns the overlay called `name` (one of [`Overlays::NAMES`]) on or off.
    pub fn set(&mut self, name: &str, on: bool) -> Result<(), String> {
        let flag = match name {
            "springs" => &mut self.springs,
            "normals" => &mut self.normals,
            "quadtree" => &mut self.quadtree,
            "contacts" => &mut self.contacts,
            "camera" => &mut self.camera_spring,
            other => {
                return Err(format!(
                    "unknown overlay `{other}` (expected one of {}, all, none)",
                    Self::NAMES.join(", ")
                ))
            }
        };
        *flag = on;
        Ok(())
    }

    /// A comma-separated list of names, or `all`, or `none`.
    pub fn parse(list: &str) -> Result<Self, String> {
        let mut out = Self::default();
        for name in list.split(',').map(str::trim) {
            match name {
                "all" => out = Self::ALL,
                "none" | "" => {}
                name => out.set(name, true)?,
            }
        }
        Ok(out)
    }

    /// Whether any overlay is on.
    pub fn any(&self) -> bool {
        *self != Self::default()
    }
}

const SPRING_REST: Vec3 = Vec3::new(2.0, 2.0, 2.0);
const STRETCHED: Vec3 = Vec3::new(4.0, 0.3, 0.2);
const COMPRESSED: Vec3 = Vec3::new(0.2, 0.6, 4.0);
const NORMAL: Vec3 = Vec3::new(3.0, 2.6, 0.3);
const CELL: Vec3 = Vec3::new(0.3, 3.0, 0.5);
const CONTACT: Vec3 = Vec3::new(3.5, 0.3, 3.5);
const CAMERA_STRETCHED: Vec3 = Vec3::new(0.3, 3.0, 3.5);
const CAMERA_COMPRESSED: Vec3 = Vec3::new(3.5, 1.5, 0.2);
const NORMAL_LENGTH: f32 = 0.08;
const CONTACT_LENGTH: f32 = 0.1;

fn push(lines: &mut Vec<LineVertex>, a: Vec3, b: Vec3, color: Vec3) {
    if lines.len() < 2 * MAX_OVERLAY_LINES && a.is_finite() && b.is_finite() {
        let color = color.to_array();
        lines.push(LineVertex {
            position: a.to_array(),
            color,
        });
        lines.push(LineVertex {
            position: b.to_array(),
            color,
        });
    }
}

/// Replaces `out.lines` with the overlays that are on (clears them when none is).
pub fn extract_overlays(game: &Game, overlays: Overlays, out: &mut ExtractedFrame) {
    out.lines.clear();
    if overlays.springs {
        springs(game, &mut out.lines);
    }
    if overlays.normals {
        normals(game, &mut out.lines, &mut out.normal_scratch);
    }
    if overlays.quadtree {
        game.world.for_each_broad_phase_cell(|min, side, y| {
            let y = y + 0.02;
            let corner = |dx: f32, dz: f32| {
                let c = min + Vec2::new(dx, dz) * side;
                Vec3::new(c.x, y, c.y)
            };
            let [a, b, c, d] = [
                corner(0., 0.),
                corner(1., 0.),
                corner(1., 1.),
                corner(0., 1.),
            ];
            for (p, q) in [(a, b), (b, c), (c, d), (d, a)] {
                push(&mut out.lines, p, q, CELL);
            }
        });
    }
    if overlays.contacts {
        game.world.for_each_contact(|p, n, _| {
            push(&mut out.lines, p, p + n * CONTACT_LENGTH, CONTACT);
        });
    }
    if overlays.camera_spring {
        camera_spring(game, &mut out.lines);
    }
}

fn springs(game: &Game, lines: &mut Vec<LineVertex>) {
    for body in &game.bodies {
        let Ok(mesh) = game.world.mesh(body.handle) else {
            continue;
        };
        let pos = &mesh.particles.pos;
        for (&[i, j], &rest) in mesh.springs.ends.iter().zip(&mesh.springs.rest) {
            let (Some(&a), Some(&b)) = (pos.get(i as usize), pos.get(j as usize)) else {
                continue;
            };
            let strain = if rest > 0.0 {
                (a.distance(b) / rest - 1.0) * 10.0
            } else {
                0.0
            };
            let color = match strain >= 0.0 {
                true => SPRING_REST.lerp(STRETCHED, strain.min(1.0)),
                false => SPRING_REST.lerp(COMPRESSED, (-strain).min(1.0)),
            };
            push(lines, a, b, color);
        }
    }
}

fn normals(game: &Game, lines: &mut Vec<LineVertex>, scratch: &mut Vec<Vec3>) {
    for body in &game.bodies {
        let Ok(mesh) = game.world.mesh(body.handle) else {
            continue;
        };
        let pos = &mesh.particles.pos;
        let count = body.surface_particles.min(pos.len());
        scratch.clear();
        scratch.resize(count, Vec3::ZERO);
        for t in body.triangles.iter() {
            let [a, b, c] = t.map(|i| i as usize);
            if a.max(b).max(c) >= count {
                continue;
            }
            // Twice the area times the unit normal: larger faces weigh more.
            let n = (pos[b] - pos[a]).cross(pos[c] - pos[a]);
            for i in [a, b, c] {
                scratch[i] += n;
            }
        }
        for (&p, &n) in pos.iter().zip(scratch.iter()) {
            if let Some(n) = n.try_normalize() {
                push(lines, p, p + n * NORMAL_LENGTH, NORMAL);
            }
        }
    }
}

fn camera_spring(game: &Game, lines: &mut Vec<LineVertex>) {
    let CameraRig::Spring(cam) = &game.camera else {
        return;
    };
    let span = cam.pos - cam.target;
    if span.length_squared() < 1e-12 {
        return;
    }
    let stretch = (span.length() - cam.length) / cam.length.max(1e-3);
    let color = match stretch >= 0.0 {
        true => CAMERA_STRETCHED,
        false => CAMERA_COMPRESSED,
    };
    push(lines, cam.target, cam.pos, color);
    // Where the spring holds the camera at rest (its natural length, at the held pitch and
    // yaw). The spring itself lies along the view ray, so from the camera's own view this
    // anchor and the pull towards it are what shows while the camera lags.
    let (sin_p, cos_p) = (libm::sinf(cam.pitch), libm::cosf(cam.pitch));
    let (sin_y, cos_y) = (libm::sinf(cam.yaw), libm::cosf(cam.yaw));
    let rest = cam.target + Vec3::new(cos_p * sin_y, sin_p, cos_p * cos_y) * cam.length;
    push(lines, cam.pos, rest, SPRING_REST);
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        push(lines, rest - axis * 0.08, rest + axis * 0.08, SPRING_REST);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_unknown_ones_are_named() {
        let o = Overlays::parse("springs, contacts").expect("valid");
        assert!(o.springs && o.contacts && !o.normals && !o.quadtree && !o.camera_spring);
        assert_eq!(Overlays::parse("all"), Ok(Overlays::ALL));
        assert_eq!(Overlays::parse("none"), Ok(Overlays::default()));
        let e = Overlays::parse("springs,wireframe").expect_err("unknown");
        assert!(e.contains("`wireframe`") && e.contains("quadtree"), "{e}");
        for name in Overlays::NAMES {
            let mut o = Overlays::default();
            o.set(name, true).expect("a known name");
            assert!(o.any(), "{name} turns something on");
        }
    }

    #[test]
    fn the_camera_spring_runs_from_the_head_to_the_eye() {
        let scene = crate::scene::load_scene("level").expect("level loads");
        let mut game = Game::new(scene).expect("level builds");
        for _ in 0..30 {
            game.step(1.0 / 120.0);
        }
        let mut frame = ExtractedFrame::default();
        let camera = Overlays {
            camera_spring: true,
            ..Overlays::default()
        };
        extract_overlays(&game, camera, &mut frame);
        let CameraRig::Spring(cam) = &game.camera else {
            panic!("the level follows the player");
        };
        // The spring, the pull towards the rest point, then a cross of three lines there.
        assert_eq!(frame.lines.len(), 2 * 5);
        assert_eq!(frame.lines[0].position, cam.target.to_array());
        assert_eq!(frame.lines[1].position, cam.pos.to_array());
        assert_eq!(frame.lines[2].position, cam.pos.to_array());
        let rest = Vec3::from_array(frame.lines[3].position);
        assert!((rest.distance(cam.target) - cam.length).abs() < 1e-4);
        let cross = Vec3::from_array(frame.lines[4].position)
            .lerp(Vec3::from_array(frame.lines[5].position), 0.5);
        assert!(cross.distance(rest) < 1e-5);
        // Held at its pitch: the rest point is above the head by length * sin(pitch).
        let rise = (rest.y - cam.target.y) / cam.length;
        assert!(
            (rise - cam.pitch.sin()).abs() < 1e-4,
            "{rise} vs {}",
            cam.pitch.sin()
        );
        // Off again: no lines, no cost.
        extract_overlays(&game, Overlays::default(), &mut frame);
        assert!(frame.lines.is_empty());
    }
}
