// Embedding API: `mount(canvas, { scene, steps })` starts Wobble in any canvas and returns a
// small read-only handle. The canvas follows its CSS size times devicePixelRatio.
import init, { physicsHash, sceneHash, startWobble } from '../pkg/wobble.js';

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

function attachControls(canvas, app) {
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (!drag) return;
    app.orbit(-(e.clientX - drag.x) * 0.006, (e.clientY - drag.y) * 0.006);
    drag = { x: e.clientX, y: e.clientY };
  });
  canvas.addEventListener('pointerup', () => { drag = null; });
  // M switches shadow volumes and shadow maps, for a side-by-side look at the two.
  window.addEventListener('keydown', (e) => {
    if (e.key === 'm' || e.key === 'M') {
      app.setShadowMode(app.stats().shadows === 'maps' ? 'volumes' : 'maps');
    }
    // J drops more jellies where the scene has a dropper (the pile scene).
    if ((e.key === 'j' || e.key === 'J') && app.stats().dropper) app.dropJellies();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    app.zoom(-Math.sign(e.deltaY));
  }, { passive: false });
}
