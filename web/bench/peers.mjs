// The side-by-side bench's cases and their runs, shared by node (run.mjs) and Chromium
// (peers.html): Wobble's wasm (PeerCloth, PeerSphere) next to Bullet's btSoftBody (ammo.js).

export const FRAMES = 180;
export const DT = 1 / 60;
export const K = 1e4;
export const TIMED_RUNS = 3;

/** Wobble settings: XPBD substeps x symmetric sweeps, with or without tethers. */
export const WOBBLE_SETTINGS = [
  { name: 'game default (8 substeps, tethers)', substeps: 8, iterations: 1, tethers: true },
  { name: '4 substeps, tethers', substeps: 4, iterations: 1, tethers: true },
  { name: '8 substeps, no tethers', substeps: 8, iterations: 1, tethers: false },
];
/** The converged run the centre-of-mass error is measured against. */
export const REFERENCE = { name: 'reference (64 substeps x 2 sweeps)', substeps: 64, iterations: 2, tethers: false };
/** Bullet settings: position iterations of btSoftBody's solver. */
export const BULLET_ITERATIONS = [10, 30];

/** The peer cloth in Bullet: a CreatePatch of n x n nodes, corners 00 and 10 fixed, 1 kg. */
export function bulletCloth(Ammo, n, iterations) {
  const w = bulletWorld(Ammo);
  const v = (x, y, z) => new Ammo.btVector3(x, y, z);
  const body = new Ammo.btSoftBodyHelpers().CreatePatch(
    w.world.getWorldInfo(), v(-1, 2, -1), v(1, 2, -1), v(-1, 2, 1), v(1, 2, 1), n, n, 1 + 2, true);
  body.get_m_cfg().set_piterations(iterations);
  body.get_m_materials().at(0).set_m_kLST(1);
  body.setTotalMass(1, false);
  w.world.addSoftBody(body, 1, -1);
  const nodes = body.get_m_nodes();
  const positions = () => {
    const p = new Float64Array(3 * n * n);
    for (let i = 0; i < n * n; i++) {
      const x = nodes.at(i).get_m_x();
      p[3 * i] = x.x(); p[3 * i + 1] = x.y(); p[3 * i + 2] = x.z();
    }
    return p;
  };
  return {
    step: () => { w.world.stepSimulation(DT, 1, DT); return true; },
    centreHeight: () => { const p = positions(); let s = 0; for (let i = 1; i < p.length; i += 3) s += p[i]; return s / (n * n); },
    stretch: () => gridStretch(positions(), n, 2 / (n - 1)),
    free: () => w.free(),
  };
}

/** Mean and largest relative error of the structural (row and column) links of a grid. */
export function gridStretch(p, n, rest) {
  let sum = 0, count = 0, max = 0;
  for (let j = 0; j < n; j++) {
    for (let i = 0; i < n; i++) {
      for (const [di, dj] of [[1, 0], [0, 1]]) {
        if (i + di >= n || j + dj >= n) continue;
        const a = 3 * (j * n + i), b = 3 * ((j + dj) * n + i + di);
        const e = Math.abs(Math.hypot(p[a] - p[b], p[a + 1] - p[b + 1], p[a + 2] - p[b + 2]) - rest) / rest;
        sum += e; count++; max = Math.max(max, e);
      }
    }
  }
  return { mean: sum / count, max };
}

/** A soft sphere in Bullet: CreateEllipsoid (radius 0.5 m, 642 nodes) with pressure, 1 kg, dropped
 * from 1.5 m onto a static box whose top is y = 0. */
export function bulletSphere(Ammo, iterations, pressure = 20) {
  const w = bulletWorld(Ammo);
  const v = (x, y, z) => new Ammo.btVector3(x, y, z);
  const groundShape = new Ammo.btBoxShape(v(10, 0.5, 10));
  const t = new Ammo.btTransform();
  t.setIdentity();
  t.setOrigin(v(0, -0.5, 0));
  const info = new Ammo.btRigidBodyConstructionInfo(0, new Ammo.btDefaultMotionState(t), groundShape, v(0, 0, 0));
  w.world.addRigidBody(new Ammo.btRigidBody(info));
  const body = new Ammo.btSoftBodyHelpers().CreateEllipsoid(w.world.getWorldInfo(), v(0, 1.5, 0), v(0.5, 0.5, 0.5), 642);
  const cfg = body.get_m_cfg();
  cfg.set_piterations(iterations);
  cfg.set_viterations(iterations);
  cfg.set_kPR(pressure);
  cfg.set_kDF(0.6);
  cfg.set_collisions(0x11);
  body.get_m_materials().at(0).set_m_kLST(0.9);
  body.setTotalMass(1, false);
  // Bullet's soft bodies collide 0.25 m out by default; Wobble's sphere uses 0.01 m.
  Ammo.castObject(body, Ammo.btCollisionObject).getCollisionShape().setMargin(0.01);
  w.world.addSoftBody(body, 1, -1);
  const nodes = body.get_m_nodes();
  const faces = body.get_m_faces();
  const volume = () => {
    let s = 0;
    for (let f = 0; f < faces.size(); f++) {
      const face = faces.at(f);
      const [a, b, c] = [0, 1, 2].map((k) => face.get_m_n(k).get_m_x());
      s += a.x() * (b.y() * c.z() - b.z() * c.y()) - a.y() * (b.x() * c.z() - b.z() * c.x()) + a.z() * (b.x() * c.y() - b.y() * c.x());
    }
    return Math.abs(s) / 6;
  };
  const rest = volume();
  return {
    step: () => { w.world.stepSimulation(DT, 1, DT); return true; },
    volumeRatio: () => volume() / rest,
    centreHeight: () => { let s = 0; for (let i = 0; i < nodes.size(); i++) s += nodes.at(i).get_m_x().y(); return s / nodes.size(); },
    free: () => w.free(),
  };
}

function bulletWorld(Ammo) {
  const config = new Ammo.btSoftBodyRigidBodyCollisionConfiguration();
  const dispatcher = new Ammo.btCollisionDispatcher(config);
  const broadphase = new Ammo.btDbvtBroadphase();
  const solver = new Ammo.btSequentialImpulseConstraintSolver();
  const softSolver = new Ammo.btDefaultSoftBodySolver();
  const world = new Ammo.btSoftRigidDynamicsWorld(dispatcher, broadphase, solver, config, softSolver);
  const g = new Ammo.btVector3(0, -9.81, 0);
  world.setGravity(g);
  world.getWorldInfo().set_m_gravity(g);
  return {
    world,
    free: () => { for (const o of [world, softSolver, solver, broadphase, dispatcher, config]) Ammo.destroy(o); },
  };
}

/** Wobble's problems behind the same small interface. */
export function wobbleCloth(wobble, n, s) {
  const c = new wobble.PeerCloth(n, K, s.substeps, s.iterations, s.tethers);
  return {
    step: () => c.step(),
    centreHeight: () => c.centreHeight(),
    stretch: () => ({ mean: c.meanStretch(), max: c.maxStretch() }),
    free: () => c.free(),
  };
}

export function wobbleSphere(wobble) {
  const s = new wobble.PeerSphere();
  return {
    step: () => s.step(),
    volumeRatio: () => s.volumeRatio(),
    centreHeight: () => s.centreHeight(),
    free: () => s.free(),
  };
}

/** The self-collision heap (Wobble only: Bullet's cloth has no self-collision by default). */
export function wobbleHeap(wobble) {
  const h = new wobble.PeerHeap();
  return {
    step: () => h.step(),
    centreHeight: () => 0,
    free: () => h.free(),
    finish: () => ({ closest: h.closestFarPair(), pressed: h.pressedPairs(), top: h.top() }),
  };
}

/** One untimed run that records every frame (heights, volume, failures), then TIMED_RUNS timed
 * runs of the bare steps: ms per frame of each. */
export function runCase(make, kind, timedRuns = TIMED_RUNS) {
  const first = make();
  const heights = [];
  let exploded = false, volumeMin = Infinity;
  for (let f = 0; f < FRAMES; f++) {
    exploded ||= !first.step();
    heights.push(first.centreHeight());
    if (kind === 'sphere') volumeMin = Math.min(volumeMin, first.volumeRatio());
  }
  const out = { heights, exploded };
  if (kind === 'cloth') {
    const { mean, max } = first.stretch();
    Object.assign(out, { mean, max });
    out.exploded ||= !Number.isFinite(max) || max > 1;
  } else if (kind === 'heap') {
    Object.assign(out, first.finish());
  } else {
    Object.assign(out, { volumeEnd: first.volumeRatio(), volumeMin, heightEnd: heights[FRAMES - 1] });
  }
  first.free();
  out.ms = [];
  for (let r = 0; r < timedRuns; r++) {
    const body = make();
    const start = performance.now();
    for (let f = 0; f < FRAMES; f++) body.step();
    out.ms.push((performance.now() - start) / FRAMES);
    body.free();
  }
  return out;
}

/** Every case of one environment: `{ cloth: { [n]: { [label]: result } }, sphere: {...} }`. */
export function runAll(wobble, Ammo, sizes, log = () => {}) {
  const results = { cloth: {}, sphere: {} };
  for (const n of sizes) {
    const row = (results.cloth[n] = {});
    for (const s of WOBBLE_SETTINGS) {
      row[`wobble: ${s.name}`] = runCase(() => wobbleCloth(wobble, n, s), 'cloth');
      log(`cloth ${n}: wobble ${s.name}`);
    }
    for (const it of BULLET_ITERATIONS) {
      row[`bullet: ${it} iterations`] = runCase(() => bulletCloth(Ammo, n, it), 'cloth');
      log(`cloth ${n}: bullet ${it}`);
    }
  }
  results.sphere['wobble: game default'] = runCase(() => wobbleSphere(wobble), 'sphere');
  for (const it of BULLET_ITERATIONS) {
    results.sphere[`bullet: ${it} iterations, pressure`] = runCase(() => bulletSphere(Ammo, it), 'sphere');
  }
  log('sphere');
  results.heap = { 'wobble: 10 substeps, self-collision': runCase(() => wobbleHeap(wobble), 'heap') };
  log('heap');
  return results;
}
