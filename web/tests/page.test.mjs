// The served page in headless Chromium: it runs, draws, matches the native renderer.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { BASE_URL, BIN, FLAGS, NO_WEBGPU_FLAGS, compareImages, openBrowser, waitForStats } from './browser.mjs';

const REFERENCE = process.env.WOBBLE_REFERENCE_DIR ?? 'tests/reference';

/** Serves `dir` at `/files/` on `page`, each path (decoded) noted in `served`. */
function serveFolder(page, dir, served = []) {
  return page.route('**/files/**', (route) => {
    const path = decodeURIComponent(new URL(route.request().url()).pathname.slice('/files/'.length));
    served.push(path);
    route.fulfill({ body: readFileSync(join(dir, path)) });
  });
}

/** Writes a .glb's content as `name` (a .gltf) in `dir` with its binary chunk in the
 *  neighbouring file `bin`, named by a percent-encoded URI. */
function writeGltfWithBuffer(glb, dir, name, bin) {
  const jsonLength = glb.readUInt32LE(12);
  const gltf = JSON.parse(glb.subarray(20, 20 + jsonLength).toString('utf8'));
  const binStart = 20 + jsonLength;
  const binLength = glb.readUInt32LE(binStart);
  gltf.buffers[0].uri = encodeURIComponent(bin);
  writeFileSync(join(dir, name), JSON.stringify(gltf));
  writeFileSync(join(dir, bin), glb.subarray(binStart + 8, binStart + 8 + binLength));
}

test('frames advance and the console stays clean', async () => {
  const browser = await openBrowser();
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic`);
    const first = await waitForStats(browser.page, (s) => s.frame >= 3);
    assert.equal(first.error, undefined, `page error: ${first.error}`);
    const later = await waitForStats(browser.page, (s) => s.frame >= 20);
    assert.ok(later.steps > first.steps, 'simulation steps advance');
    assert.ok(later.simTime > first.simTime, 'simulated time advances');
    assert.equal(later.backend, 'webgpu');
    assert.equal(typeof later.adapter, 'string');
    console.log(`first frame ${(later.firstFrameMs - later.loadMs).toFixed(0)} ms after load;` +
      ` page load to first frame ${later.firstFrameMs.toFixed(0)} ms; adapter "${later.adapter}"`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('canvas follows the window size and devicePixelRatio', async () => {
  // A HiDPI screen: the canvas has two device pixels per CSS pixel each way.
  const browser = await openBrowser({ width: 300, height: 200, scale: 2 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic`);
    assert.equal(await browser.page.evaluate(() => window.devicePixelRatio), 2);
    await waitForStats(browser.page, (s) => s.frame >= 2 && s.width === 600 && s.height === 400);
    const canvas = await browser.page.evaluate(() => {
      const c = document.getElementById('wobble');
      return { width: c.width, height: c.height, css: c.getBoundingClientRect().width };
    });
    assert.deepEqual(canvas, { width: 600, height: 400, css: 300 });
    await browser.page.setViewportSize({ width: 240, height: 160 });
    const resized = await waitForStats(browser.page, (s) => s.width === 480 && s.height === 320);
    assert.equal(resized.error, undefined);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

/** FLIP-compares a canvas screenshot with native reference `name`; returns the output. */
function compareWithNative(png, name) {
  return compareImages(png, join(REFERENCE, `${name}.png`), name);
}

test('canvas is lit and matches the native capture of the same step', async () => {
  const browser = await openBrowser({ width: 320, height: 180 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic&steps=60&hud=0`);
    // Wait for the step limit, then a few more frames so the held frame is on screen.
    const held = await waitForStats(browser.page, (s) => s.steps === 60);
    await waitForStats(browser.page, new Function(`return (s) => s.frame >= ${held.frame + 3}`)());
    const png = await browser.page.locator('#wobble').screenshot();
    console.log(`browser vs native: ${compareWithNative(png, 'basic-60')}`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('skinned characters in the page match the native capture, shadow volumes included', async () => {
  const browser = await openBrowser({ width: 400, height: 240 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=characters&steps=1&hud=0`);
    const held = await waitForStats(browser.page, (s) => s.steps === 1);
    await waitForStats(browser.page, new Function(`return (s) => s.frame >= ${held.frame + 3}`)());
    const png = await browser.page.locator('#wobble').screenshot();
    console.log(`characters, browser vs native: ${compareWithNative(png, 'characters')}`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('the level with its walkers and the player\'s avatar matches the native capture', async () => {
  const browser = await openBrowser({ width: 400, height: 240 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=level&steps=240&hud=0`);
    const held = await waitForStats(browser.page, (s) => s.steps === 240);
    await waitForStats(browser.page, new Function(`return (s) => s.frame >= ${held.frame + 3}`)());
    const png = await browser.page.locator('#wobble').screenshot();
    console.log(`level with characters, browser vs native: ${compareWithNative(png, 'level-240')}`);
    // The running page's state (its frames feed the spring camera empty input) is the native one.
    const hash = await browser.page.evaluate(() => window.wobble.stateHash());
    const native = execFileSync(BIN, ['hash', '--scene', 'level', '--steps', '240'], { encoding: 'utf8' }).trim();
    assert.equal(hash, native, 'the page\'s level state after 240 steps');
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a scene URL\'s model files are fetched next to it and give the native state', async () => {
  // A scene beside a copy of the character (the player's avatar and a walker) and of the blob
  // (a jelly), under names of their own: the page fetches them relative to the scene.
  const dir = mkdtempSync(join(tmpdir(), 'wobble-models-'));
  const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
  // The character as a .gltf whose buffer is a neighbouring file (a URI with a space in it).
  writeGltfWithBuffer(readFileSync(join(root, 'assets/models/character.glb')), dir, 'hero.gltf', 'hero data.bin');
  mkdirSync(join(dir, 'shapes'));
  copyFileSync(join(root, 'assets/models/jelly.glb'), join(dir, 'shapes', 'gumdrop.glb'));
  const scene = JSON.parse(readFileSync(join(root, 'assets/scenes/blob.json'), 'utf8'));
  scene.name = 'models-by-url';
  scene.jellies[0].mesh = 'shapes/gumdrop.glb';
  scene.player = { spawn: [1.5, 0, 1.5], model: 'hero.gltf' };
  scene.characters = [{ model: 'hero.gltf', position: [-1.5, 0, 0.5], path: [[-1.5, 0.5], [-1.5, -0.8]] }];
  writeFileSync(join(dir, 'scene.json'), JSON.stringify(scene));
  const native = execFileSync(BIN, ['hash', '--scene', join(dir, 'scene.json'), '--steps', '120'], { encoding: 'utf8' }).trim();
  const browser = await openBrowser({ width: 320, height: 200 });
  const served = [];
  try {
    await serveFolder(browser.page, dir, served);
    await browser.page.goto(`${BASE_URL}?scene=${encodeURIComponent('/files/scene.json')}&steps=120&hud=0`);
    const stats = await waitForStats(browser.page, (s) => s.steps === 120 || s.error !== undefined);
    assert.equal(stats.error, undefined, stats.error);
    const hash = await browser.page.evaluate(() => window.wobble.stateHash());
    console.log(`models by URL: fetched ${served.join(', ')}; state hash page ${hash}, native ${native}`);
    assert.deepEqual(served.sort(), ['hero data.bin', 'hero.gltf', 'scene.json', 'shapes/gumdrop.glb']);
    assert.equal(hash, native);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
    rmSync(dir, { recursive: true, force: true });
  }
});

test('the page parses every model as natively, and says how long fetching and parsing took', async () => {
  // Every committed model, and the character split into a .gltf and its neighbouring .bin.
  const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
  const dir = mkdtempSync(join(tmpdir(), 'wobble-split-'));
  const models = readdirSync(join(root, 'assets/models')).filter((f) => f.endsWith('.glb'));
  writeGltfWithBuffer(readFileSync(join(root, 'assets/models/character.glb')), dir, 'split.gltf', 'split data.bin');
  const files = [...models.map((f) => [`assets/models/${f}`, join(root, 'assets/models', f)]),
    ['/files/split.gltf', join(dir, 'split.gltf')]];
  const browser = await openBrowser({ width: 320, height: 200 });
  try {
    await serveFolder(browser.page, dir);
    await browser.page.goto(`${BASE_URL}?scene=basic&hud=0`);
    await waitForStats(browser.page, (s) => s.frame >= 1);
    for (const [url, path] of files) {
      const page = await browser.page.evaluate((u) => window.wobble.describeModel(u), url);
      const native = execFileSync(BIN, ['model', '--input', path], { encoding: 'utf8' }).trim();
      const [, summary, nativeMs] = native.match(/^.*?: (.*); loaded in ([\d.]+) ms$/);
      console.log(`${url}: page fetch ${page.fetchMs.toFixed(1)} ms, parse ${page.parseMs.toFixed(1)} ms;` +
        ` native load ${nativeMs} ms; ${page.summary}`);
      assert.equal(page.summary, summary, `${url}: the page and native disagree`);
    }
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a scene URL whose model file is missing fails with the file named', async () => {
  const browser = await openBrowser({ width: 320, height: 200 });
  try {
    await browser.page.route('**/files/**', (route) => {
      const path = new URL(route.request().url()).pathname;
      if (path.endsWith('scene.json')) {
        const scene = JSON.parse(readFileSync(join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'assets/scenes/blob.json'), 'utf8'));
        scene.jellies[0].mesh = 'gone.glb';
        route.fulfill({ body: JSON.stringify(scene) });
      } else {
        route.fulfill({ status: 404, body: 'no' });
      }
    });
    await browser.page.goto(`${BASE_URL}?scene=${encodeURIComponent('/files/scene.json')}&hud=0`);
    const stats = await waitForStats(browser.page, (s) => s.error !== undefined);
    assert.match(stats.error, /model `gone\.glb`.*HTTP 404/);
  } finally {
    await browser.close();
  }
});

test('shadow maps in the page match the native shadow-map capture; M switches modes', async () => {
  const browser = await openBrowser({ width: 320, height: 180 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=two-lights&steps=0&hud=0&shadows=maps`);
    const shown = await waitForStats(browser.page, (s) => s.frame >= 3);
    assert.equal(shown.shadows, 'maps');
    const png = await browser.page.locator('#wobble').screenshot();
    console.log(`browser vs native, shadow maps: ${compareWithNative(png, 'two-lights-maps')}`);
    await browser.page.keyboard.press('m');
    const switched = await waitForStats(browser.page, (s) => s.shadows === 'volumes');
    assert.equal(switched.error, undefined);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a browser without WebGPU gets the WebGL2 build; WebGPU users never download it', async () => {
  for (const [flags, build, notFetched] of [[FLAGS, 'webgpu', 'pkg-gl/'], [NO_WEBGPU_FLAGS, 'webgl', 'pkg/']]) {
    const browser = await openBrowser({ flags });
    const fetched = [];
    browser.page.on('request', (r) => fetched.push(new URL(r.url()).pathname));
    try {
      await browser.page.goto(`${BASE_URL}?scene=basic&hud=0`);
      const stats = await waitForStats(browser.page, (s) => s.frame >= 3);
      assert.equal(stats.error, undefined, stats.error);
      assert.equal(stats.build, build);
      assert.deepEqual(fetched.filter((path) => path.startsWith(`/${notFetched}`)), [],
        `the ${build} page fetched the other build`);
      assert.deepEqual(browser.consoleErrors, []);
    } finally {
      await browser.close();
    }
  }
});

test('a browser with neither WebGPU nor WebGL2 gets a message, not a blank canvas', async () => {
  const browser = await openBrowser({ flags: [...NO_WEBGPU_FLAGS, '--disable-webgl', '--disable-webgl2'] });
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic`);
    const stats = await waitForStats(browser.page, () => false);
    assert.match(stats.error, /WebGPU or WebGL2/);
    const message = browser.page.locator('#wobble-message');
    assert.equal(await message.isVisible(), true);
    assert.match(await message.textContent(), /WebGPU or WebGL2/);
  } finally {
    await browser.close();
  }
});

test('physics in wasm is bit-identical to native', async () => {
  const browser = await openBrowser();
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic`);
    await waitForStats(browser.page, (s) => s.frame >= 1);
    const steps = 300;
    const wasm = await browser.page.evaluate((n) => window.wobble.physicsHash(n), steps);
    const native = execFileSync(BIN, ['hash', '--steps', String(steps)], { encoding: 'utf8' }).trim();
    console.log(`physics hash after ${steps} steps of every integrator: wasm ${wasm}, native ${native}`);
    assert.match(native, /^[0-9a-f]{16}$/);
    assert.equal(wasm, native);
    const level = await browser.page.evaluate((n) => window.wobble.sceneHash('level', n), 240);
    const levelNative = execFileSync(BIN, ['hash', '--scene', 'level', '--steps', '240'], { encoding: 'utf8' }).trim();
    console.log(`level (collision world) hash after 240 steps: wasm ${level}, native ${levelNative}`);
    assert.match(levelNative, /^[0-9a-f]{16}$/);
    assert.equal(level, levelNative);
    // The pile's drops are turned with libm's sine and cosine: with std's they differed from
    // native in the last bit, and the heap with them.
    const pile = await browser.page.evaluate((n) => window.wobble.sceneHash('pile', n), 120);
    const pileNative = execFileSync(BIN, ['hash', '--scene', 'pile', '--steps', '120'], { encoding: 'utf8' }).trim();
    console.log(`pile hash after 120 steps: wasm ${pile}, native ${pileNative}`);
    assert.equal(pile, pileNative);
  } finally {
    await browser.close();
  }
});

test('the pile scene drops more jellies from its button and from J, and counts them', async () => {
  const browser = await openBrowser({ width: 480, height: 270 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=pile`);
    const first = await waitForStats(browser.page, (s) => s.frame >= 3);
    assert.equal(first.error, undefined, `page error: ${first.error}`);
    assert.equal(first.dropper, true);
    assert.equal(first.bodies, 50);
    const button = browser.page.locator('#wobble-drop');
    assert.equal(await button.textContent(), 'Drop 50 jellies');
    await button.click();
    await waitForStats(browser.page, (s) => s.bodies === 100);
    await browser.page.keyboard.press('j');
    const after = await waitForStats(browser.page, (s) => s.bodies === 150 && s.physicsMs > 0);
    assert.equal(after.dropped, 150);
    // The HUD shows the world's numbers (refreshed 4 times a second).
    await browser.page.waitForFunction(() =>
      /physics .* ms\/step .* particles, .* springs, .* contacts .* bodies \d+ awake \/ \d+ asleep/.test(
        document.querySelector('.wobble-counters').textContent));
    console.log(`pile in the page: ${after.contacts.toFixed(0)} contacts per substep, ` +
      `${after.physicsMs.toFixed(1)} ms physics per step with ${after.bodies} bodies`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('held keys walk the player in the level', async () => {
  const browser = await openBrowser({ width: 480, height: 270 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=level`);
    const first = await waitForStats(browser.page, (s) => s.frame >= 3 && s.player?.onGround);
    assert.equal(first.error, undefined, `page error: ${first.error}`);
    await browser.page.keyboard.down('KeyW');
    // 1.5 s of simulated time, however slowly the software renderer draws the frames.
    await waitForStats(browser.page, new Function(`return (s) => s.steps >= ${first.steps + 180}`)());
    await browser.page.keyboard.up('KeyW');
    const stats = await browser.page.evaluate(() => window.wobble.stats());
    const moved = stats.player;
    // The camera starts behind the player, looking along -z: W walks it that way.
    const dz = moved.z - first.player.z;
    console.log(`W held for 1.5 s of game time: the player moved ${dz.toFixed(2)} m along z (${first.steps} steps in);` +
      ` level physics ${stats.physicsMs.toFixed(2)} ms per 1/120 s step in the page`);
    assert.ok(dz < -0.5, `the player moved only ${dz} m`);
    // F throws a ball; R puts everything back where the scene starts.
    const balls = stats.balls;
    await browser.page.keyboard.press('KeyF');
    await waitForStats(browser.page, new Function(`return (s) => s.balls === ${balls + 1}`)());
    await browser.page.keyboard.press('KeyR');
    const reset = await waitForStats(browser.page, new Function(
      `return (s) => s.balls === ${balls} && Math.abs(s.player.z - ${first.player.z}) < 0.05`)());
    assert.equal(reset.error, undefined);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a replay played in the page gives the native state hash', async () => {
  const browser = await openBrowser();
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic`);
    await waitForStats(browser.page, (s) => s.frame >= 1);
    const file = 'assets/replays/jump-onto-jelly.json';
    const wasm = await browser.page.evaluate((url) => window.wobble.replay(url), file);
    const repoFile = join(dirname(fileURLToPath(import.meta.url)), '..', '..', file);
    const native = execFileSync(BIN, ['replay', '--input', repoFile], { encoding: 'utf8' }).trim();
    console.log(`replay ${file}: wasm ${wasm}, native ${native}`);
    assert.match(native, /^[0-9a-f]{16}$/);
    assert.equal(wasm, native);
  } finally {
    await browser.close();
  }
});

test('the panel changes settings, rejects bad ones, pauses, steps and turns on overlays', async () => {
  const browser = await openBrowser({ width: 640, height: 400 });
  try {
    const { page } = browser;
    await page.goto(`${BASE_URL}?scene=level`);
    await waitForStats(page, (s) => s.frame >= 3);
    await page.locator('.wobble-panel summary').click();
    const substeps = page.locator('[data-key="substeps"]');
    await substeps.fill('12');
    await substeps.dispatchEvent('change');
    const value = (key) => page.evaluate((k) => window.wobble.params().find((p) => p.key === k).value, key);
    assert.equal(await value('substeps'), '12');
    await substeps.fill('0');
    await substeps.dispatchEvent('change');
    assert.match(await page.locator('.wobble-error').textContent(), /`substeps` must be within 1..=64/);
    assert.equal(await value('substeps'), '12', 'a rejected value changes nothing');
    await page.locator('[data-key="integrator"]').selectOption('implicit_euler');
    assert.equal(await value('integrator'), 'implicit_euler');
    // Changed from code (or a key): the panel follows within a refresh.
    await page.evaluate(() => window.wobble.setParam('gravity', 2));
    await page.waitForFunction(() => document.querySelector('[data-key="gravity"]').value === '2');
    await page.evaluate(() => window.wobble.setParam('gravity', -9.81));

    await page.locator('[data-key="pause"]').click();
    const paused = await waitForStats(page, (s) => s.paused);
    await page.waitForTimeout(600);
    assert.equal((await page.evaluate(() => window.wobble.stats())).steps, paused.steps, 'paused');
    await page.locator('[data-key="step"]').click();
    await waitForStats(page, new Function(`return (s) => s.steps === ${paused.steps + 1}`)());

    await page.locator('[data-key="overlay.springs"]').check();
    const lines = await waitForStats(page, (s) => s.overlayLines > 1000);
    console.log(`springs overlay: ${lines.overlayLines} lines; HUD: ` +
      await page.locator('.wobble-counters').textContent());
    assert.match(await page.locator('.wobble-counters').textContent(),
      /fps .* physics .* render .* ms (GPU|CPU) .* lights \d+ drawn \/ \d+ culled .* casters \d+ drawn \/ \d+ culled/);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a gamepad walks the player with its left stick and jumps with A', async () => {
  const browser = await openBrowser({ width: 480, height: 270 });
  try {
    const { page } = browser;
    // A standard-mapping pad the test moves by hand (headless Chromium has no real one).
    await page.addInitScript(() => {
      const buttons = Array.from({ length: 17 }, () => ({ pressed: false, value: 0 }));
      window.testPad = { connected: true, id: 'test pad', index: 0, mapping: 'standard', axes: [0, 0, 0, 0], buttons };
      Object.defineProperty(navigator, 'getGamepads', { value: () => [window.testPad] });
    });
    await page.goto(`${BASE_URL}?scene=level`);
    const first = await waitForStats(page, (s) => s.frame >= 3 && s.player?.onGround);
    await page.evaluate(() => { window.testPad.axes[1] = -1; });
    await waitForStats(page, new Function(`return (s) => s.steps >= ${first.steps + 180}`)());
    await page.evaluate(() => { window.testPad.axes[1] = 0; });
    const moved = (await page.evaluate(() => window.wobble.stats())).player;
    const dz = moved.z - first.player.z;
    console.log(`gamepad stick forward for 1.5 s of game time: the player moved ${dz.toFixed(2)} m along z`);
    assert.ok(dz < -0.5, `the player moved only ${dz} m`);
    await waitForStats(page, (s) => s.player.onGround);
    await page.evaluate(() => { window.testPad.buttons[0].pressed = true; });
    await waitForStats(page, (s) => !s.player.onGround);
    await page.evaluate(() => { window.testPad.buttons[0].pressed = false; });
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('touch: a stick on the left half walks the player, the Jump button jumps', async () => {
  const browser = await openBrowser({ width: 480, height: 270 });
  try {
    const { page } = browser;
    await page.goto(`${BASE_URL}?scene=level`);
    const first = await waitForStats(page, (s) => s.frame >= 3 && s.player?.onGround);
    const cdp = await page.context().newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 5 });
    const touch = (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points });
    // A finger lands at (100, 200) and pushes the stick up 70 px (past its 60 px edge).
    await touch('touchStart', [{ x: 100, y: 200, id: 1 }]);
    for (let y = 190; y >= 130; y -= 10) await touch('touchMove', [{ x: 100, y, id: 1 }]);
    await waitForStats(page, new Function(`return (s) => s.steps >= ${first.steps + 180}`)());
    await touch('touchEnd', []);
    const moved = (await page.evaluate(() => window.wobble.stats())).player;
    const dz = moved.z - first.player.z;
    console.log(`touch stick forward for 1.5 s of game time: the player moved ${dz.toFixed(2)} m along z`);
    assert.ok(dz < -0.5, `the player moved only ${dz} m`);
    const jump = page.locator('.wobble-jump');
    assert.equal(await jump.isVisible(), true, 'the Jump button shows once the canvas is touched');
    await waitForStats(page, (s) => s.player.onGround);
    const box = await jump.boundingBox();
    await touch('touchStart', [{ x: box.x + box.width / 2, y: box.y + box.height / 2, id: 2 }]);
    await waitForStats(page, (s) => !s.player.onGround);
    await touch('touchEnd', []);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});
