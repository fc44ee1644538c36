// Embedding API: `mount(canvas, options)` starts Wobble in any canvas and returns a small
// read-only handle; `destroy()` takes it all down again. Every argument is checked
// (web/checks.js): a bad one throws, naming it. The canvas follows its CSS size times
// devicePixelRatio. `<wobble-demo>` (web/wobble-demo.js) is the element built on it.
import { boolean, knownKeys, oneOf, settingValue, text, wholeNumber } from './checks.js';

/** Most steps a hash call may run (about 5 minutes of the level at 120 Hz). */
const MAX_HASH_STEPS = 36000;
/** Largest `steps` limit for mount (the simulation stops there). */
const MAX_STEP_LIMIT = 2 ** 31 - 1;

const NO_WEBGPU = 'Wobble needs WebGPU, and this browser does not offer it.\n' +
  'Try a current Chrome, Edge or Firefox, or enable WebGPU in the browser settings.';
const NO_GPU = 'Wobble needs WebGPU or WebGL2, and this browser offers neither.\n' +
  'Try a current Chrome, Edge, Firefox or Safari, or turn on hardware acceleration.';

/** The two builds: WebGPU, and the WebGL2 fallback (larger: it carries wgpu-core and naga). */
const BUILDS = {
  webgpu: { glue: '../pkg/wobble.js', wasm: '../pkg/wobble_bg.wasm' },
  webgl: { glue: '../pkg-gl/wobble.js', wasm: '../pkg-gl/wobble_bg.wasm' },
};

const MOUNT_OPTIONS = ['scene', 'steps', 'shadows', 'msaa', 'keys', 'paused', 'pauseWhenHidden',
  'backend', 'onProgress', 'onFrame', 'onError'];

/** The methods of the handle `mount` resolves to (a test checks the two lists agree). */
const HANDLE_METHODS = ['stats', 'physicsHash', 'sceneHash', 'stateHash', 'setShadowMode', 'setScene',
  'replay', 'describeModel', 'dropJellies', 'throwBall', 'reset', 'params', 'setParam', 'setPaused',
  'step', 'stop', 'destroy', 'debugLoseDevice', 'debugPanic'];

/** A stand-in for the handle when `mount` failed with `text`: `error`, `stats()` giving it, and
 *  every other method throwing it, so a script calling one learns why (not "not a function"). */
export function failedHandle(text) {
  const handle = { error: text, stats: () => ({ error: text }) };
  for (const name of HANDLE_METHODS.filter((n) => n !== 'stats')) {
    handle[name] = () => { throw new Error(`${name}: Wobble did not start: ${text}`); };
  }
  return Object.freeze(handle);
}

/** Shows a full-page message instead of a blank canvas. */
export function showMessage(element, text) {
  element.textContent = text;
  element.hidden = false;
}

const loads = new Map();
let autoBackend = null;
/** After a panic the shared wasm module cannot be trusted: every demo stops, none starts. */
let poisoned = null;
const failAll = new Set();

/** Which build `backend` ('auto', 'webgpu' or 'webgl') means here: auto takes WebGPU when the
 *  browser has it and gives an adapter, else WebGL2; neither is an error. */
export function chooseBackend(backend = 'auto') {
  oneOf('backend', backend, ['auto', 'webgpu', 'webgl']);
  if (backend === 'webgpu') {
    return navigator.gpu ? Promise.resolve('webgpu') : Promise.reject(new Error(NO_WEBGPU));
  }
  const webgl2 = () => {
    if (!document.createElement('canvas').getContext('webgl2')) throw new Error(NO_GPU);
    return 'webgl';
  };
  if (backend === 'webgl') return Promise.resolve().then(webgl2);
  autoBackend ??= (async () => {
    try {
      if (navigator.gpu && await navigator.gpu.requestAdapter()) return 'webgpu';
    } catch {
      // A browser that throws here has no usable WebGPU either.
    }
    return webgl2();
  })();
  return autoBackend;
}

/** Loads and compiles one build's wasm once per page (streaming: the server sends
 *  application/wasm); resolves to `{ module, wasm, backend }`. `onProgress({ what: 'wasm',
 *  loaded, total })` hears its bytes arrive (`total` is 0 when the server sends no length);
 *  later callers get the same module at once. */
export async function loadWobble(onProgress, backend = 'auto') {
  const build = await chooseBackend(backend);
  let load = loads.get(build);
  if (!load) {
    const listeners = new Set(onProgress ? [onProgress] : []);
    const { glue, wasm } = BUILDS[build];
    const url = new URL(wasm, import.meta.url);
    const promise = (async () => {
      const module = await import(new URL(glue, import.meta.url).href);
      const response = await fetch(url);
      if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
      const total = Number(response.headers.get('content-length') ?? 0);
      const report = (loaded) => {
        for (const listener of listeners) listener({ what: 'wasm', loaded, total });
      };
      const exports = await module.default({ module_or_path: countingResponse(response, report) });
      return { module, wasm: exports, backend: build };
    })().finally(() => listeners.clear());
    load = { promise, listeners };
    loads.set(build, load);
    // A failed load may be retried (a flaky network), not cached.
    promise.catch(() => loads.delete(build));
  } else if (onProgress) {
    // Still loading: hear the rest; loaded: one event saying so.
    load.listeners.add(onProgress);
    load.promise.then(() => {
      load.listeners.delete(onProgress);
      onProgress({ what: 'wasm', loaded: 1, total: 1 });
    }, () => {});
  }
  return load.promise;
}

/** The same response, its body counted as it streams (`report(bytesSoFar)`). */
function countingResponse(response, report) {
  if (!response.body) return response;
  let loaded = 0;
  const counter = new TransformStream({
    transform(chunk, controller) {
      loaded += chunk.byteLength;
      report(loaded);
      controller.enqueue(chunk);
    },
  });
  return new Response(response.body.pipeThrough(counter), {
    status: response.status, statusText: response.statusText, headers: response.headers,
  });
}

/** A scene option's name, JSON text and model files: built-in names have no text; anything
 *  with a `/` or ending in `.json` is a URL, fetched (relative to the page), and so are the
 *  model files it names that are not built in (relative to the scene file). */
async function resolveScene(what, scene, scenes, builtinModels, onProgress) {
  text(what, scene);
  if (!scene.includes('/') && !scene.endsWith('.json')) {
    oneOf(what, scene, scenes);
    return { name: scene, text: undefined, models: undefined };
  }
  const response = await fetch(scene);
  if (!response.ok) throw new Error(`${scene}: HTTP ${response.status}`);
  const total = Number(response.headers.get('content-length') ?? 0);
  const body = await countingResponse(response, (loaded) => onProgress?.({ what: 'scene', loaded, total })).text();
  const base = new URL(scene, document.baseURI);
  const models = [];
  for (const file of modelFiles(body, builtinModels)) {
    const { bytes, resources } = await fetchModel(new URL(file, base), `${scene}: model \`${file}\``, onProgress);
    models.push([file, bytes, resources]);
  }
  return { name: scene, text: body, models };
}

/** A model file's bytes and the buffers it names by URI (a `.gltf`'s neighbouring `.bin`),
 *  fetched next to it: `{ bytes, resources: [[uri, bytes], ...] }`. `what` starts errors. */
async function fetchModel(url, what, onProgress) {
  const reply = await fetch(url);
  if (!reply.ok) throw new Error(`${what} (${url}): HTTP ${reply.status}`);
  const size = Number(reply.headers.get('content-length') ?? 0);
  const counted = countingResponse(reply, (loaded) => onProgress?.({ what: 'model', loaded, total: size }));
  const bytes = new Uint8Array(await counted.arrayBuffer());
  const folder = new URL('.', url).href;
  const resources = [];
  for (const uri of bufferUris(bytes)) {
    const at = new URL(uri, url);
    // As natively: only files in the model's folder (or below), never another site's.
    if (!at.href.startsWith(folder)) throw new Error(`${what}: buffer \`${uri}\` is outside the model's folder ${folder}`);
    const part = await fetch(at);
    if (!part.ok) throw new Error(`${what}: buffer \`${uri}\` (${at}): HTTP ${part.status}`);
    resources.push([uri, new Uint8Array(await part.arrayBuffer())]);
  }
  return { bytes, resources };
}

/** The buffer URIs a glTF (JSON, or a .glb's JSON chunk) names that are not data URIs. A file
 *  that does not parse names none: the loader's own error says what is wrong with it. */
function bufferUris(bytes) {
  let json = bytes;
  const glb = bytes.length >= 20 && new TextDecoder().decode(bytes.subarray(0, 4)) === 'glTF';
  if (glb) {
    const length = new DataView(bytes.buffer, bytes.byteOffset).getUint32(12, true);
    json = bytes.subarray(20, 20 + length);
  }
  let gltf;
  try { gltf = JSON.parse(new TextDecoder().decode(json)); } catch { return []; }
  const buffers = Array.isArray(gltf?.buffers) ? gltf.buffers : [];
  const uris = buffers.map((b) => b?.uri).filter((u) => typeof u === 'string' && !u.startsWith('data:'));
  return [...new Set(uris)];
}

/** The model files a scene's JSON names (the player's and characters' `model`, jellies'
 *  `mesh`) that are not built-in models, each once. Bad JSON names none: the scene's own
 *  error says what is wrong. */
function modelFiles(json, builtinModels) {
  let scene;
  try { scene = JSON.parse(json); } catch { return []; }
  const names = [scene?.player?.model];
  for (const c of Array.isArray(scene?.characters) ? scene.characters : []) names.push(c?.model);
  for (const j of Array.isArray(scene?.jellies) ? scene.jellies : []) names.push(j?.mesh);
  const builtin = (n) => builtinModels.includes(n) ||
    builtinModels.some((m) => n === `assets/models/${m}.glb`);
  return [...new Set(names.filter((n) => typeof n === 'string' && !builtin(n)))];
}

/** Starts Wobble in `canvas`; rejects with a readable message when it cannot (no WebGPU, a bad
 *  option or scene: nothing starts then).
 *  Options: `scene` (built-in name or scene JSON URL), `steps` (stop after N fixed steps),
 *  `shadows` ('volumes'|'maps'), `msaa` (1|4), `keys` ('focus': only while the canvas has the
 *  focus, the default; 'page': anywhere on the page), `paused` (start paused),
 *  `pauseWhenHidden` (default true: no stepping or drawing while the canvas is offscreen or
 *  the tab hidden), `backend` ('auto', the default: WebGPU where the browser has it, else the
 *  WebGL2 build; 'webgpu'; 'webgl'), callbacks `onProgress({ what, loaded, total })`, `onFrame()` (every
 *  drawn frame), `onError(message)` (a panic or a failed device). */
export async function mount(canvas, options = {}) {
  const loadMs = performance.now();
  knownKeys('mount options', options, MOUNT_OPTIONS);
  const {
    scene = 'basic', steps, shadows = 'volumes', msaa = 4, keys = 'focus', paused = false,
    pauseWhenHidden = true, backend = 'auto', onProgress, onFrame, onError,
  } = options;
  if (!(canvas instanceof HTMLCanvasElement)) {
    throw new TypeError(`mount: the first argument must be a <canvas>, got ${String(canvas)}`);
  }
  text('mount: scene', scene);
  if (steps !== undefined) wholeNumber('mount: steps', steps, 0, MAX_STEP_LIMIT);
  oneOf('mount: shadows', shadows, ['volumes', 'maps']);
  oneOf('mount: msaa', msaa, [1, 4]);
  oneOf('mount: keys', keys, ['focus', 'page']);
  boolean('mount: paused', paused);
  boolean('mount: pauseWhenHidden', pauseWhenHidden);
  oneOf('mount: backend', backend, ['auto', 'webgpu', 'webgl']);
  for (const [name, f] of [['onProgress', onProgress], ['onFrame', onFrame], ['onError', onError]]) {
    if (f !== undefined && typeof f !== 'function') {
      throw new TypeError(`mount: ${name} must be a function, got ${String(f)}`);
    }
  }
  if (poisoned) throw new Error(`mount: Wobble stopped after a panic (reload the page): ${poisoned}`);
  const { module, wasm, backend: build } = await loadWobble(onProgress, backend);
  const {
    builtinModels, builtinScenes, createGpu, describeModel, physicsHash, replayHash, sceneHash, startWobble,
  } = module;
  const scenes = builtinScenes();
  const models = builtinModels();
  const first = await resolveScene('mount: scene', scene, scenes, models, onProgress);
  sizeCanvas(canvas, canvas.clientWidth, canvas.clientHeight, window.devicePixelRatio);
  const app = startWobble(await createGpu(canvas, msaa), first.name, first.text, steps, first.models);
  app.setShadowMode(shadows);
  if (paused) app.setPaused(true);
  let firstFrameMs = null;
  let destroyed = false;
  let failed = null;
  let recovering = false;
  let deviceRecoveries = 0;
  let frameRequest = null;
  let onscreen = true;
  // Every listener goes with this signal, so destroy() removes them all.
  const listening = new AbortController();
  const { signal } = listening;

  const resizer = new ResizeObserver((entries) => {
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
    wake();
    // A canvas with no area neither steps nor draws; given a size, it starts.
    showOrHide();
  });

  const controls = attachControls(canvas, app, keys === 'page' ? window : canvas, signal);

  const fail = (error, because = null) => {
    if (failed) return;
    // After a panic the module traps: the panic hook left the message on globalThis.
    const panic = globalThis.__wobblePanic;
    failed = because ?? String(panic ?? error?.message ?? error);
    stopLoop();
    failAll.delete(fail);
    onError?.(failed);
    if (panic && !poisoned) {
      poisoned = String(panic);
      for (const other of [...failAll]) other(null, `another demo panicked: ${poisoned}`);
    }
  };
  failAll.add(fail);
  // Paused and untouched, a demo draws nothing: two frames after the last change, it idles.
  let quiet = 0;
  let lastDrawn = 0;
  const wake = () => { quiet = 0; };
  const recoverDevice = () => {
    recovering = true;
    createGpu(canvas, msaa).then((gpu) => {
      recovering = false;
      if (destroyed) { gpu.free(); return; }
      app.replaceGpu(gpu);
      deviceRecoveries += 1;
      wake();
    }, fail);
  };
  let lastTick = null;
  const tick = (now) => {
    frameRequest = null;
    if (destroyed || failed) return;
    try {
      if (controls.pollGamepad(lastTick === null ? 0 : Math.min(0.1, (now - lastTick) / 1000))) wake();
      lastTick = now;
      if (app.deviceLost()) {
        if (!recovering) recoverDevice();
      } else if (!app.isPaused() || quiet < 2) {
        quiet = app.isPaused() ? quiet + 1 : 0;
        app.frame(now);
        const drawn = app.drawn();
        if (drawn > lastDrawn) {
          lastDrawn = drawn;
          firstFrameMs ??= performance.now();
          onFrame?.();
        }
      }
    } catch (error) {
      fail(error);
      return;
    }
    frameRequest = requestAnimationFrame(tick);
  };
  const stopLoop = () => {
    if (frameRequest !== null) cancelAnimationFrame(frameRequest);
    frameRequest = null;
  };
  const visible = () => onscreen && document.visibilityState !== 'hidden';
  const running = () => !destroyed && !failed && canvas.width > 0 && canvas.height > 0 &&
    (!pauseWhenHidden || visible());
  const startLoop = () => {
    if (frameRequest !== null || !running()) return;
    // Time spent hidden is not simulated: the next frame steps nothing.
    app.restartClock();
    lastTick = null;
    frameRequest = requestAnimationFrame(tick);
  };
  const showOrHide = () => { if (running()) startLoop(); else stopLoop(); };
  const sight = new IntersectionObserver((entries) => {
    onscreen = entries[entries.length - 1].isIntersecting;
    showOrHide();
  });
  sight.observe(canvas);
  resizer.observe(canvas);
  document.addEventListener('visibilitychange', showOrHide, { signal });
  // Any input may change what a paused demo shows.
  for (const type of ['pointerdown', 'pointermove', 'wheel', 'keydown', 'keyup']) {
    (type.startsWith('key') && keys === 'page' ? window : canvas).addEventListener(type, wake, { signal, passive: true });
  }
  startLoop();
  let sceneTicket = 0;

  const live = (name) => {
    if (destroyed) throw new Error(`${name}: this Wobble was destroyed`);
    if (failed) throw new Error(`${name}: this Wobble stopped after an error: ${failed}`);
    return app;
  };
  // A call that may change what is shown: a paused demo draws again.
  const act = (name) => {
    const a = live(name);
    wake();
    return a;
  };
  return Object.freeze({
    /** Frame number, simulated time, adapter and backend names, timings; `running` says
     *  whether it steps and draws now (false offscreen, in a hidden tab, destroyed or failed). */
    stats: () => ({
      ...live('stats').stats(), loadMs, firstFrameMs, wasmBytes: wasm.memory.buffer.byteLength,
      running: frameRequest !== null, visible: visible(), deviceRecoveries, build,
    }),
    /** Hash of the physics state after `steps` steps of the determinism scenario. */
    physicsHash: (steps) => physicsHash(wholeNumber('physicsHash: steps', steps, 0, MAX_HASH_STEPS)),
    /** Hash of a built-in scene's game state (collision world included) after `steps` steps. */
    sceneHash: (name, steps) => sceneHash(
      oneOf('sceneHash: name', name, scenes),
      wholeNumber('sceneHash: steps', steps, 0, MAX_HASH_STEPS),
    ),
    /** The running game's state hash: equal before and after anything that changes nothing. */
    stateHash: () => live('stateHash').stateHash(),
    /** Shadows: 'volumes' (stencil shadow volumes) or 'maps' (shadow maps). */
    setShadowMode: (mode) => act('setShadowMode').setShadowMode(oneOf('setShadowMode: mode', mode, ['volumes', 'maps'])),
    /** Switches to another scene (built-in name or scene JSON URL); on an error the running
     *  scene stays and the promise rejects with the message. */
    setScene: async (name) => {
      // The last call wins: a slow scene file that arrives after a later call is dropped.
      const ticket = ++sceneTicket;
      const next = await resolveScene('setScene: name', name, scenes, models, onProgress);
      if (ticket !== sceneTicket) return false;
      act('setScene').setScene(next.name, next.text, next.models);
      return true;
    },
    /** Plays the replay file at `url` headless in its scene; resolves to the game's state hash,
     *  equal to `wobble replay --input FILE` natively. */
    replay: async (url) => {
      text('replay: url', url);
      const response = await fetch(url);
      if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
      return replayHash(await response.text(), url);
    },
    /** Fetches the model file at `url` (with the buffers it names) and parses it as a scene
     *  would: resolves to `{ summary, fetchMs, parseMs }`, the summary as `wobble model` prints
     *  it; rejects with the loader's message for a bad file. */
    describeModel: async (url) => {
      text('describeModel: url', url);
      const started = performance.now();
      const at = new URL(url, document.baseURI);
      const { bytes, resources } = await fetchModel(at, `describeModel: ${url}`);
      const fetched = performance.now();
      let summary;
      try {
        summary = describeModel([url, bytes, resources]);
      } catch (error) {
        throw new Error(`describeModel: ${error?.message ?? error}`);
      }
      return { summary, fetchMs: fetched - started, parseMs: performance.now() - fetched };
    },
    /** Drops the scene's next batch of jelly cubes (scenes with a dropper, e.g. `pile`);
     *  returns how many were added. */
    dropJellies: () => act('dropJellies').dropJellies(),
    /** Throws a ball where the camera looks (F). */
    throwBall: () => act('throwBall').throwBall(),
    /** Starts the scene again (R); the panel's settings carry over. */
    reset: () => act('reset').reset(),
    /** Every panel setting: `[{ key, value, type: 'number'|'choice'|'toggle', min, max, step,
     *  options }]`. */
    params: () => JSON.parse(live('params').params()),
    /** Sets one setting by key (e.g. `substeps`, `jelly.volume.stiffness`, `overlay.springs`);
     *  throws a readable error for a bad key or value. */
    setParam: (key, value) => act('setParam').setParam(text('setParam: key', key), settingValue(`setParam: ${key}`, value)),
    /** Pauses (true) or resumes the simulation (P); frames keep drawing. */
    setPaused: (paused) => act('setPaused').setPaused(boolean('setPaused: paused', paused)),
    /** One fixed step (N), meant for while paused. */
    step: () => act('step').step(),
    /** Stops the animation loop (the instance stays; `destroy()` frees it). */
    stop: () => { destroyed || stopLoop(); },
    /** Frees everything: the loop, every listener and observer, the GPU device, the wasm
     *  objects. The handle refuses every call afterwards. */
    destroy: () => {
      if (destroyed) return;
      destroyed = true;
      failAll.delete(fail);
      stopLoop();
      listening.abort();
      resizer.disconnect();
      sight.disconnect();
      controls.remove();
      if (document.pointerLockElement === canvas) document.exitPointerLock();
      try {
        app.destroy();
        app.free();
      } catch {
        // After a panic the module refuses calls; its memory goes with the page.
      }
    },
    /** Test hooks: lose the GPU device (it is recreated and the game goes on), panic. */
    debugLoseDevice: () => act('debugLoseDevice').debugLoseDevice(),
    debugPanic: () => act('debugPanic').debugPanic(),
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

/** Pointer, wheel, touch and gamepad on `canvas`, keys on `keyTarget` (the canvas, or window
 *  for a full-page app); every listener goes with `signal`. */
function attachControls(canvas, app, keyTarget, signal) {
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
  touch = attachTouch(canvas, app, sendControls, signal);
  const focused = () => keyTarget === window || canvas.getRootNode().activeElement === canvas;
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
  }, { signal });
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
  }, { signal });
  canvas.addEventListener('pointerup', (e) => {
    if (e.pointerType === 'touch') return;
    drag = null;
    if (locked()) app.setPointer(0, 0, aspect(), false);
    else app.clearPointer();
  }, { signal });
  keyTarget.addEventListener('keydown', (e) => {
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
  }, { signal });
  keyTarget.addEventListener('keyup', (e) => {
    if (held.delete(e.code)) sendControls();
  }, { signal });
  // A key released while the page (or the canvas) had no focus never sends keyup: let go of
  // everything.
  keyTarget.addEventListener('blur', () => { held.clear(); sendControls(); }, { signal });
  // Embedded (keys on the canvas), the wheel zooms only once the demo has the focus: before
  // that it scrolls the page, as readers expect.
  canvas.addEventListener('wheel', (e) => {
    if (!focused()) return;
    e.preventDefault();
    app.zoom(-Math.sign(e.deltaY));
  }, { passive: false, signal });
  return { pollGamepad: gamepadPoller(app, sendControls, focused), remove: () => touch.button.remove() };
}

// Touch: a virtual stick where a finger lands on the left half, dragging on the right half
// looks, and a jump button (shown once the canvas is touched).
const STICK_PX = 60;

function attachTouch(canvas, app, sendControls, signal) {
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
  button.addEventListener('pointerdown', press(true), { signal });
  button.addEventListener('pointerup', press(false), { signal });
  button.addEventListener('pointercancel', press(false), { signal });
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
  }, { signal });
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
  }, { signal });
  const end = (e) => {
    if (stick?.id === e.pointerId) {
      stick = null;
      state.x = 0;
      state.y = 0;
      sendControls();
    }
    if (look?.id === e.pointerId) look = null;
  };
  canvas.addEventListener('pointerup', end, { signal });
  canvas.addEventListener('pointercancel', end, { signal });
  return { state, button };
}

// Gamepad (standard mapping): left stick moves, right stick looks, A jumps, X throws, the left
// stick pressed in runs. Polled once per frame; it takes over while it is used. Returns
// whether it was used.
const DEAD_ZONE = 0.15;
const PAD_LOOK_PER_SECOND = 2.5;

function gamepadPoller(app, sendControls, focused) {
  let active = false;
  let throwWasDown = false;
  return (dt) => {
    const pad = navigator.getGamepads?.().find((p) => p && p.connected);
    if (!pad || !focused()) return false;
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
    // Whether the pad did anything this frame (a paused demo then draws).
    return used || lx !== 0 || ly !== 0 || down(2);
  };
}
