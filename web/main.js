// Embedding API: `mount(canvas, { scene, steps })` starts Wobble in any canvas and returns a
// small read-only handle. The canvas follows its CSS size times devicePixelRatio.
import init, { physicsHash, replayHash, sceneHash, startWobble } from '../pkg/wobble.js';

const NO_WEBGPU = 'Wobble needs WebGPU, and this browser does not offer it.\n' +
  'Try a current Chrome, Edge or Firefox, or enable WebGPU in the browser settings.';

/** Shows a full-page message instead of a blank canvas. */
export function showMessage(element, text) {
  element.textContent = text;
  element.hidden = false;
}

/** Starts Wobble in `canvas`; rejects with a readable message when it cannot. */
export async function mount(canvas, { scene = 'basic', steps, shadows = 'volumes' } = {}) {
  const loadMs = performance.now();
  if (!navigator.gpu) throw new Error(NO_WEBGPU);
  await init();
  sizeCanvas(canvas, canvas.clientWidth, canvas.clientHeight, window.devicePixelRatio);
  const app = await startWobble(canvas, scene, steps);
  app.setShadowMode(shadows);
  let firstFrameMs = null;
  let running = true;

  new ResizeObserver((entries) => {
    const entry = entries[entries.length - 1];
    const box = entry.devicePixelContentBoxSize?.[0];
    if (box) {
      setSize(canvas, box.inlineSize, box.blockSize);
    } else {
      sizeCanvas(canvas, entry.contentRect.width, entry.contentRect.height, window.devicePixelRatio);
    }
    app.resize(canvas.width, canvas.height);
  }).observe(canvas);

  attachControls(canvas, app);

  const tick = (now) => {
    if (!running) return;
    app.frame(now);
    if (firstFrameMs === null) firstFrameMs = performance.now();
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);

  return Object.freeze({
    /** Frame number, simulated time, adapter and backend names, timings. */
    stats: () => ({ ...app.stats(), loadMs, firstFrameMs }),
    /** Hash of the physics state after `steps` steps of the determinism scenario. */
    physicsHash: (steps) => physicsHash(steps),
    /** Hash of a built-in scene's game state (collision world included) after `steps` steps. */
    sceneHash: (name, steps) => sceneHash(name, steps),
    /** Shadows: 'volumes' (stencil shadow volumes) or 'maps' (shadow maps). */
    setShadowMode: (mode) => app.setShadowMode(mode),
    /** Plays the replay file at `url` headless in its scene; resolves to the game's state hash,
     *  equal to `wobble replay --input FILE` natively. */
    replay: async (url) => {
      const response = await fetch(url);
      if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
      return replayHash(await response.text(), url);
    },
    /** Drops the scene's next batch of jelly cubes (scenes with a dropper, e.g. `pile`);
     *  returns how many were added. */
    dropJellies: () => app.dropJellies(),
    /** Stops the animation loop. */
    stop: () => { running = false; },
  });
}

function sizeCanvas(canvas, cssWidth, cssHeight, dpr) {
  setSize(canvas, Math.round(cssWidth * dpr), Math.round(cssHeight * dpr));
}

function setSize(canvas, width, height) {
  const max = 8192;
  canvas.width = Math.min(Math.max(0, width), max);
  canvas.height = Math.min(Math.max(0, height), max);
}

// Keys held, by `KeyboardEvent.code` (layout-independent: WASD is where it is on any keyboard).
const MOVE_KEYS = {
  KeyW: [0, 1], ArrowUp: [0, 1], KeyS: [0, -1], ArrowDown: [0, -1],
  KeyA: [-1, 0], ArrowLeft: [-1, 0], KeyD: [1, 0], ArrowRight: [1, 0],
};
const LOOK_PER_PIXEL = 0.006;

function attachControls(canvas, app) {
  const held = new Set();
  const sendControls = () => {
    let x = 0;
    let y = 0;
    for (const code of held) {
      const m = MOVE_KEYS[code];
      if (m) { x += m[0]; y += m[1]; }
    }
    const run = held.has('ShiftLeft') || held.has('ShiftRight');
    app.setControls(Math.sign(x), Math.sign(y), run, held.has('Space'));
  };
  // A scene with a player plays with pointer lock (click to capture, Esc to release); other
  // scenes orbit by dragging.
  const playable = () => app.stats().player !== undefined;
  canvas.tabIndex = canvas.tabIndex >= 0 ? canvas.tabIndex : 0;
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    canvas.focus();
    if (playable() && canvas.requestPointerLock) {
      canvas.requestPointerLock();
      return;
    }
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (document.pointerLockElement === canvas) {
      app.look(-e.movementX * LOOK_PER_PIXEL, e.movementY * LOOK_PER_PIXEL);
      return;
    }
    if (!drag) return;
    app.look(-(e.clientX - drag.x) * LOOK_PER_PIXEL, (e.clientY - drag.y) * LOOK_PER_PIXEL);
    drag = { x: e.clientX, y: e.clientY };
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  window.addEventListener('keydown', (e) => {
    if (MOVE_KEYS[e.code] || e.code === 'Space' || e.code.startsWith('Shift')) {
      held.add(e.code);
      sendControls();
      if (e.code === 'Space' || e.code.startsWith('Arrow')) e.preventDefault();
    }
    // M switches shadow volumes and shadow maps, for a side-by-side look at the two.
    if (e.key === 'm' || e.key === 'M') {
      app.setShadowMode(app.stats().shadows === 'maps' ? 'volumes' : 'maps');
    }
    // J drops more jellies where the scene has a dropper (the pile scene).
    if ((e.key === 'j' || e.key === 'J') && app.stats().dropper) app.dropJellies();
  });
  window.addEventListener('keyup', (e) => {
    if (held.delete(e.code)) sendControls();
  });
  // A key released while the page had no focus never sends keyup: let go of everything.
  window.addEventListener('blur', () => { held.clear(); sendControls(); });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    app.zoom(-Math.sign(e.deltaY));
  }, { passive: false });
}
