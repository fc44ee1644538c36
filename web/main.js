// Embedding API: `mount(canvas, { scene, steps, shadows, msaa })` starts Wobble in any canvas and returns a
// small read-only handle. Every argument is checked (web/checks.js): a bad one throws, naming it. The canvas follows its CSS size times devicePixelRatio.
import init, { builtinScenes, physicsHash, replayHash, sceneHash, startWobble } from '../pkg/wobble.js';
import { boolean, knownKeys, oneOf, settingValue, text, wholeNumber } from './checks.js';

/** Most steps a hash call may run (about 5 minutes of the level at 120 Hz). */
const MAX_HASH_STEPS = 36000;
/** Largest `steps` limit for mount (the simulation stops there). */
const MAX_STEP_LIMIT = 2 ** 31 - 1;

const NO_WEBGPU = 'Wobble needs WebGPU, and this browser does not offer it.\n' +
  'Try a current Chrome, Edge or Firefox, or enable WebGPU in the browser settings.';

/** Shows a full-page message instead of a blank canvas. */
export function showMessage(element, text) {
  element.textContent = text;
  element.hidden = false;
}

/** Starts Wobble in `canvas`; rejects with a readable message when it cannot (no WebGPU, a bad
 *  option: nothing starts then). */
export async function mount(canvas, options = {}) {
  const loadMs = performance.now();
  knownKeys('mount options', options, ['scene', 'steps', 'shadows', 'msaa']);
  const { scene = 'basic', steps, shadows = 'volumes', msaa = 4 } = options;
  if (!(canvas instanceof HTMLCanvasElement)) {
    throw new TypeError(`mount: the first argument must be a <canvas>, got ${String(canvas)}`);
  }
  text('mount: scene', scene);
  if (steps !== undefined) wholeNumber('mount: steps', steps, 0, MAX_STEP_LIMIT);
  oneOf('mount: shadows', shadows, ['volumes', 'maps']);
  oneOf('mount: msaa', msaa, [1, 4]);
  if (!navigator.gpu) throw new Error(NO_WEBGPU);
  const wasm = await init();
  const scenes = builtinScenes();
  oneOf('mount: scene', scene, scenes);
  sizeCanvas(canvas, canvas.clientWidth, canvas.clientHeight, window.devicePixelRatio);
  const app = await startWobble(canvas, scene, steps, msaa);
  app.setShadowMode(shadows);
  let firstFrameMs = null;
  let running = true;

  new ResizeObserver((entries) => {
    const entry = entries[entries.length - 1];
    const box = entry.devicePixelContentBoxSize?.[0];
    const { width, height } = entry.contentRect;
    const dpr = window.devicePixelRatio;
    // The exact device-pixel box when the browser's agrees with the ratio; an emulated ratio
    // (devtools, test drivers) changes devicePixelRatio but not that box.
    const agrees = box && Math.abs(box.inlineSize - width * dpr) <= 1.5 &&
      Math.abs(box.blockSize - height * dpr) <= 1.5;
    if (agrees) {
      setSize(canvas, box.inlineSize, box.blockSize);
    } else {
      sizeCanvas(canvas, width, height, dpr);
    }
    app.resize(canvas.width, canvas.height);
  }).observe(canvas);

  const controls = attachControls(canvas, app);

  let lastTick = null;
  const tick = (now) => {
    if (!running) return;
    controls.pollGamepad(lastTick === null ? 0 : Math.min(0.1, (now - lastTick) / 1000));
    lastTick = now;
    app.frame(now);
    if (firstFrameMs === null) firstFrameMs = performance.now();
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);

  return Object.freeze({
    /** Frame number, simulated time, adapter and backend names, timings. */
    stats: () => ({ ...app.stats(), loadMs, firstFrameMs, wasmBytes: wasm.memory.buffer.byteLength }),
    /** Hash of the physics state after `steps` steps of the determinism scenario. */
    physicsHash: (steps) => physicsHash(wholeNumber('physicsHash: steps', steps, 0, MAX_HASH_STEPS)),
    /** Hash of a built-in scene's game state (collision world included) after `steps` steps. */
    sceneHash: (name, steps) => sceneHash(
      oneOf('sceneHash: name', name, scenes),
      wholeNumber('sceneHash: steps', steps, 0, MAX_HASH_STEPS),
    ),
    /** The running game's state hash: equal before and after anything that changes nothing. */
    stateHash: () => app.stateHash(),
    /** Shadows: 'volumes' (stencil shadow volumes) or 'maps' (shadow maps). */
    setShadowMode: (mode) => app.setShadowMode(oneOf('setShadowMode: mode', mode, ['volumes', 'maps'])),
    /** Plays the replay file at `url` headless in its scene; resolves to the game's state hash,
     *  equal to `wobble replay --input FILE` natively. */
    replay: async (url) => {
      text('replay: url', url);
      const response = await fetch(url);
      if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
      return replayHash(await response.text(), url);
    },
    /** Drops the scene's next batch of jelly cubes (scenes with a dropper, e.g. `pile`);
     *  returns how many were added. */
    dropJellies: () => app.dropJellies(),
    /** Throws a ball where the camera looks (F). */
    throwBall: () => app.throwBall(),
    /** Starts the scene again (R); the panel's settings carry over. */
    reset: () => app.reset(),
    /** Every panel setting: `[{ key, value, type: 'number'|'choice'|'toggle', min, max, step,
     *  options }]`. */
    params: () => JSON.parse(app.params()),
    /** Sets one setting by key (e.g. `substeps`, `jelly.volume.stiffness`, `overlay.springs`);
     *  throws a readable error for a bad key or value. */
    setParam: (key, value) => app.setParam(text('setParam: key', key), settingValue(`setParam: ${key}`, value)),
    /** Pauses (true) or resumes the simulation (P); frames keep drawing. */
    setPaused: (paused) => app.setPaused(boolean('setPaused: paused', paused)),
    /** One fixed step (N), meant for while paused. */
    step: () => app.step(),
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
  let touch = null;
  const sendControls = () => {
    let x = 0;
    let y = 0;
    for (const code of held) {
      const m = MOVE_KEYS[code];
      if (m) { x += m[0]; y += m[1]; }
    }
    const run = held.has('ShiftLeft') || held.has('ShiftRight');
    const t = touch?.state;
    if (t && (t.x !== 0 || t.y !== 0 || t.jump)) {
      // The stick runs when pushed to its edge.
      app.setControls(t.x, t.y, Math.hypot(t.x, t.y) > 0.95, t.jump);
      return;
    }
    app.setControls(Math.sign(x), Math.sign(y), run, held.has('Space'));
  };
  // A scene with a player plays with pointer lock (click to capture, Esc to release; then the
  // button grabs what the centre of the view shows); other scenes grab under the cursor, or
  // orbit when the press is not on a body.
  const playable = () => app.stats().player !== undefined;
  const locked = () => document.pointerLockElement === canvas;
  const aspect = () => canvas.clientWidth / Math.max(1, canvas.clientHeight);
  const pointAt = (e, grab) => {
    const r = canvas.getBoundingClientRect();
    const x = ((e.clientX - r.left) / Math.max(1, r.width)) * 2 - 1;
    const y = 1 - ((e.clientY - r.top) / Math.max(1, r.height)) * 2;
    app.setPointer(Math.max(-1, Math.min(1, x)), Math.max(-1, Math.min(1, y)), aspect(), grab);
  };
  canvas.tabIndex = canvas.tabIndex >= 0 ? canvas.tabIndex : 0;
  touch = attachTouch(canvas, app, sendControls);
  let drag = null;
  canvas.addEventListener('pointerdown', (e) => {
    if (e.pointerType === 'touch') return;
    canvas.focus();
    if (locked()) {
      app.setPointer(0, 0, aspect(), true);
      return;
    }
    if (playable() && canvas.requestPointerLock) {
      canvas.requestPointerLock();
      return;
    }
    pointAt(e, true);
    drag = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (e.pointerType === 'touch') return;
    if (locked()) {
      app.look(-e.movementX * LOOK_PER_PIXEL, e.movementY * LOOK_PER_PIXEL);
      return;
    }
    if (!drag) return;
    if (app.grabbing()) {
      pointAt(e, true);
    } else {
      app.look(-(e.clientX - drag.x) * LOOK_PER_PIXEL, (e.clientY - drag.y) * LOOK_PER_PIXEL);
    }
    drag = { x: e.clientX, y: e.clientY };
  });
  canvas.addEventListener('pointerup', (e) => {
    if (e.pointerType === 'touch') return;
    drag = null;
    if (locked()) app.setPointer(0, 0, aspect(), false);
    else app.clearPointer();
  });
  window.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || e.target instanceof HTMLSelectElement) return;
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
    if (e.code === 'KeyF' && !e.repeat) app.throwBall();
    if (e.code === 'KeyR' && !e.repeat) app.reset();
    if (e.code === 'KeyP' && !e.repeat) app.setPaused(!app.stats().paused);
    if (e.code === 'KeyN') app.step();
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
  return { pollGamepad: gamepadPoller(app, sendControls) };
}

// Touch: a virtual stick where a finger lands on the left half, dragging on the right half
// looks, and a jump button (shown once the canvas is touched).
const STICK_PX = 60;

function attachTouch(canvas, app, sendControls) {
  const state = { x: 0, y: 0, jump: false };
  let stick = null;
  let look = null;
  const button = document.createElement('button');
  button.type = 'button';
  button.textContent = 'Jump';
  button.className = 'wobble-jump';
  button.hidden = true;
  button.style.cssText = 'position:absolute;right:24px;bottom:24px;z-index:2;padding:18px;' +
    'border-radius:50%;opacity:0.7;touch-action:none';
  canvas.parentElement?.appendChild(button);
  const press = (down) => (e) => { e.preventDefault(); state.jump = down; sendControls(); };
  button.addEventListener('pointerdown', press(true));
  button.addEventListener('pointerup', press(false));
  button.addEventListener('pointercancel', press(false));
  canvas.style.touchAction = 'none';
  canvas.addEventListener('pointerdown', (e) => {
    if (e.pointerType !== 'touch') return;
    button.hidden = false;
    const r = canvas.getBoundingClientRect();
    if (e.clientX - r.left < r.width / 2 && !stick) {
      stick = { id: e.pointerId, x: e.clientX, y: e.clientY };
    } else if (!look) {
      look = { id: e.pointerId, x: e.clientX, y: e.clientY };
    }
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', (e) => {
    if (stick?.id === e.pointerId) {
      const dx = (e.clientX - stick.x) / STICK_PX;
      const dy = (stick.y - e.clientY) / STICK_PX;
      const len = Math.max(1, Math.hypot(dx, dy));
      state.x = dx / len;
      state.y = dy / len;
      sendControls();
    } else if (look?.id === e.pointerId) {
      app.look(-(e.clientX - look.x) * LOOK_PER_PIXEL, (e.clientY - look.y) * LOOK_PER_PIXEL);
      look.x = e.clientX;
      look.y = e.clientY;
    }
  });
  const end = (e) => {
    if (stick?.id === e.pointerId) {
      stick = null;
      state.x = 0;
      state.y = 0;
      sendControls();
    }
    if (look?.id === e.pointerId) look = null;
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  return { state };
}

// Gamepad (standard mapping): left stick moves, right stick looks, A jumps, X throws, the left
// stick pressed in runs. Polled once per frame; it takes over while it is used.
const DEAD_ZONE = 0.15;
const PAD_LOOK_PER_SECOND = 2.5;

function gamepadPoller(app, sendControls) {
  let active = false;
  let throwWasDown = false;
  return (dt) => {
    const pad = navigator.getGamepads?.().find((p) => p && p.connected);
    if (!pad) return;
    const axis = (i) => (Math.abs(pad.axes[i] ?? 0) > DEAD_ZONE ? pad.axes[i] : 0);
    const down = (i) => Boolean(pad.buttons[i]?.pressed);
    const [mx, my, lx, ly] = [axis(0), -axis(1), axis(2), axis(3)];
    const used = mx !== 0 || my !== 0 || down(0) || down(10);
    if (used) {
      app.setControls(mx, my, down(10), down(0));
      active = true;
    } else if (active) {
      active = false;
      sendControls();
    }
    if (lx !== 0 || ly !== 0) {
      app.look(-lx * PAD_LOOK_PER_SECOND * dt, ly * PAD_LOOK_PER_SECOND * dt);
    }
    if (down(2) && !throwWasDown) app.throwBall();
    throwWasDown = down(2);
  };
}
