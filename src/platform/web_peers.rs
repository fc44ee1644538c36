//! The peer bench's problems for JavaScript (`web/bench/peers.mjs` times them next to ammo.js).

use crate::bench::peers::{PeerCloth, PeerHeap, PeerSetting, PeerSphere};
use crate::bench::pile::{inner_half_for, pen_config, Pen};
use wasm_bindgen::prelude::*;

/// The hanging peer cloth (see [`PeerCloth`]).
#[wasm_bindgen(js_name = PeerCloth)]
pub struct PeerClothJs(PeerCloth);

#[wasm_bindgen(js_class = PeerCloth)]
impl PeerClothJs {
    /// `n x n` particles, stretch stiffness `k`, XPBD `substeps` x `iterations`, with or without
    /// tethers.
    #[wasm_bindgen(constructor)]
    pub fn new(
        n: u32,
        k: f32,
        substeps: u32,
        iterations: u32,
        tethers: bool,
    ) -> Result<PeerClothJs, JsError> {
        let setting = PeerSetting {
            substeps,
            iterations,
            tethers,
        };
        PeerCloth::new(n, k, setting)
            .map(Self)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// One 1/60 s frame; false when the step diverged (and was undone).
    pub fn step(&mut self) -> bool {
        self.0.step().is_ok()
    }

    /// Mean particle height in metres.
    #[wasm_bindgen(js_name = centreHeight)]
    pub fn centre_height(&self) -> f32 {
        self.0.centre_height()
    }

    /// Spring projections per frame (springs x substeps x iterations x 2 sweeps).
    #[wasm_bindgen(js_name = springEvaluationsPerFrame)]
    pub fn spring_evaluations_per_frame(&self) -> f64 {
        self.0.spring_evaluations_per_frame()
    }

    /// Mean structural stretch.
    #[wasm_bindgen(js_name = meanStretch)]
    pub fn mean_stretch(&self) -> f32 {
        self.0.stretch().0
    }

    /// Largest structural stretch.
    #[wasm_bindgen(js_name = maxStretch)]
    pub fn max_stretch(&self) -> f32 {
        self.0.stretch().1
    }
}

/// The self-collision heap (see [`PeerHeap`]).
#[wasm_bindgen(js_name = PeerHeap)]
pub struct PeerHeapJs(PeerHeap);

#[wasm_bindgen(js_class = PeerHeap)]
impl PeerHeapJs {
    /// The hanging 30 x 200 cloth above the ground.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<PeerHeapJs, JsError> {
        PeerHeap::new().map(Self).map_err(|e| JsError::new(&e))
    }

    /// One 1/60 s frame; false on an error.
    pub fn step(&mut self) -> bool {
        self.0.step().is_ok()
    }

    /// Smallest distance between particles far apart at rest (brute force: once).
    #[wasm_bindgen(js_name = closestFarPair)]
    pub fn closest_far_pair(&self) -> f32 {
        self.0.far_pairs().0
    }

    /// How many pairs far apart at rest are closer than half the thickness (brute force: once).
    #[wasm_bindgen(js_name = pressedPairs)]
    pub fn pressed_pairs(&self) -> u32 {
        self.0.far_pairs().1
    }

    /// Height of the highest particle.
    pub fn top(&self) -> f32 {
        self.0.top()
    }
}

/// The dropped peer sphere (see [`PeerSphere`]).
#[wasm_bindgen(js_name = PeerSphere)]
pub struct PeerSphereJs(PeerSphere);

#[wasm_bindgen(js_class = PeerSphere)]
impl PeerSphereJs {
    /// The sphere above the ground, under the game default.
    #[wasm_bindgen(constructor)]
    pub fn new() -> Result<PeerSphereJs, JsError> {
        PeerSphere::new().map(Self).map_err(|e| JsError::new(&e))
    }

    /// One 1/60 s frame; false on an error.
    pub fn step(&mut self) -> bool {
        self.0.step().is_ok()
    }

    /// Enclosed volume over its rest volume.
    #[wasm_bindgen(js_name = volumeRatio)]
    pub fn volume_ratio(&self) -> f32 {
        self.0.volume_ratio()
    }

    /// Height of the centre particle in metres.
    #[wasm_bindgen(js_name = centreHeight)]
    pub fn centre_height(&self) -> f32 {
        self.0.centre_height()
    }
}

/// The pen of game jellies (see [`Pen`]; `web/bench/pile.mjs` times it next to `wobble pile`).
#[wasm_bindgen(js_name = PilePen)]
pub struct PilePenJs(Pen);

#[wasm_bindgen(js_class = PilePen)]
impl PilePenJs {
    /// `cubes` (1..=5000) jelly cubes about to drop into their pen.
    #[wasm_bindgen(constructor)]
    pub fn new(cubes: u32) -> Result<PilePenJs, JsError> {
        if !(1..=5000).contains(&cubes) {
            return Err(JsError::new(&format!(
                "PilePen: {cubes} cubes, expected 1..=5000"
            )));
        }
        Pen::new(cubes, pen_config(inner_half_for(cubes)))
            .map(Self)
            .map_err(|e| JsError::new(&e.to_string()))
    }

    /// One 1/60 s step; false on an error.
    pub fn step(&mut self) -> bool {
        self.0.world.step(1.0 / 60.0).is_ok()
    }

    /// Contacts per substep in the last step.
    #[wasm_bindgen(js_name = contactsPerSubstep)]
    pub fn contacts_per_substep(&self) -> f64 {
        let s = self.0.world.stats();
        s.contacts as f64 / f64::from(s.substeps.max(1))
    }

    /// Bodies awake in the last step.
    pub fn awake(&self) -> u32 {
        self.0.world.stats().bodies_awake
    }

    /// Puts every cube to sleep; false on an error.
    #[wasm_bindgen(js_name = sleepAll)]
    pub fn sleep_all(&mut self) -> bool {
        let pen = &mut self.0;
        pen.cubes.iter().all(|&h| pen.world.put_to_sleep(h).is_ok())
    }
}
