//! Terrain heights from a scene's hills: one function shared by the collider and the drawn mesh,
//! so what a body rests on is exactly what the player sees.

use super::{GroundDesc, TerrainDesc};

/// Height samples on a square grid over the ground.
#[derive(Clone, Debug, PartialEq)]
pub struct TerrainGrid {
    /// (x, z) of sample (0, 0).
    pub origin: [f32; 2],
    /// Distance between samples, metres.
    pub spacing: f32,
    /// Samples per side.
    pub samples: u32,
    /// Row-major heights: sample (i, j) is `heights[j * samples + i]` (shared with the
    /// renderer's copy of the frame, never copied).
    pub heights: std::sync::Arc<[f32]>,
}

/// The terrain's analytic height at (x, z) (the grid interpolates it linearly).
pub fn hill_height(terrain: &TerrainDesc, x: f32, z: f32) -> f32 {
    terrain
        .hills
        .iter()
        .map(|h| {
            let (dx, dz) = (x - h.centre[0], z - h.centre[1]);
            let q = (dx * dx + dz * dz) / (h.radius * h.radius);
            if q < 1.0 {
                h.height * (1.0 - q) * (1.0 - q)
            } else {
                0.0
            }
        })
        .sum()
}

/// Samples the terrain over the ground square.
pub fn terrain_grid(ground: &GroundDesc, terrain: &TerrainDesc) -> TerrainGrid {
    let n = terrain.resolution.max(2);
    let half = ground.half_size;
    let spacing = 2.0 * half / (n - 1) as f32;
    let mut heights = Vec::with_capacity((n * n) as usize);
    for j in 0..n {
        for i in 0..n {
            let (x, z) = (-half + i as f32 * spacing, -half + j as f32 * spacing);
            heights.push(hill_height(terrain, x, z));
        }
    }
    TerrainGrid {
        origin: [-half, -half],
        spacing,
        samples: n,
        heights: heights.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::HillDesc;

    #[test]
    fn hills_peak_at_their_centre_and_vanish_at_their_edge() {
        let t = TerrainDesc {
            resolution: 9,
            hills: vec![HillDesc {
                centre: [1.0, 2.0],
                radius: 2.0,
                height: 1.5,
            }],
        };
        assert_eq!(hill_height(&t, 1.0, 2.0), 1.5);
        assert_eq!(hill_height(&t, 3.0, 2.0), 0.0);
        let ground = GroundDesc {
            half_size: 4.0,
            color: [0.5; 3],
            tile: 0.0,
            terrain: Some(t.clone()),
        };
        let grid = terrain_grid(&ground, &t);
        assert_eq!(grid.heights.len(), 81);
        assert_eq!(grid.spacing, 1.0);
        // Sample (5, 6) lies at (1, 2): the hill's top.
        assert_eq!(grid.heights[6 * 9 + 5], 1.5);
    }
}
