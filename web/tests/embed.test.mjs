// <wobble-demo> on the example article page: lazy loading, matching native captures, many per
// page, teardown without leaks, pausing what nobody sees, device loss, zero sizes, panics.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { BASE_URL, BIN, OUT, compareImages, openBrowser } from './browser.mjs';

const ARTICLE = `${BASE_URL}web/examples/article.html`;

/** Waits until demo `id`'s stats satisfy `predicate` (an error state ends the wait); returns them. */
async function waitDemo(page, id, predicate, timeout = 60000) {
  const handle = await page.waitForFunction(([demo, source]) => {
    const s = document.getElementById(demo)?.stats();
    return s && (s.error || new Function('s', `return (${source})(s)`)(s)) ? s : null;
  }, [id, predicate.toString()], { timeout, polling: 50 });
  const stats = await handle.jsonValue();
  assert.equal(stats.error, undefined, `demo ${id}: ${stats.error}`);
  return stats;
}

const demoStats = (page, id) => page.evaluate((demo) => document.getElementById(demo).stats(), id);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

/** A page with the element defined and no demo on it: the article with its demos removed. */
async function emptyArticle(page) {
  await page.goto(ARTICLE);
  await page.evaluate(async () => {
    await customElements.whenDefined('wobble-demo');
    for (const demo of document.querySelectorAll('wobble-demo')) demo.remove();
  });
}

/** Adds `<wobble-demo id=... attrs>` sized `width` x `height` CSS pixels at the top of the page. */
async function addDemo(page, id, attributes, width = 240, height = 135) {
  await page.evaluate(([demoId, attrs, w, h]) => {
    const demo = document.createElement('wobble-demo');
    demo.id = demoId;
    for (const [k, v] of Object.entries(attrs)) demo.setAttribute(k, v);
    demo.style.cssText = `width:${w}px;height:${h}px;border-radius:0`;
    document.body.prepend(demo);
  }, [id, attributes, width, height]);
}

/** Restarts demo `id` at a fixed CSS size with a step limit, waits for the held frame on screen,
 *  and FLIP-compares it with `wobble screenshot` of `scene` at that step. */
async function matchesNative(page, id, scene, steps, name) {
  await page.evaluate(([demo, n]) => {
    const el = document.getElementById(demo);
    el.removeAttribute('controls');
    // Fixed at the corner: whole-pixel bounds, so the screenshot is exactly the canvas.
    el.style.cssText = 'position:fixed;left:0;top:0;z-index:9;width:320px;height:180px;' +
      'border-radius:0;aspect-ratio:auto';
    el.steps = n;
  }, [id, steps]);
  const held = await waitDemo(page, id, new Function(`return (s) => s.steps === ${steps} && s.width === 320`)());
  await waitDemo(page, id, new Function(`return (s) => s.frame >= ${held.frame + 3}`)());
  const png = await page.locator(`#${id}`).screenshot();
  const native = join(OUT, `${name}.native.png`);
  execFileSync(BIN, ['screenshot', '--scene', scene, '--frames', String(steps), '--size', '320x180',
    '--out', native], { encoding: 'utf8', env: { ...process.env } });
  return compareImages(png, native, name);
}

test('the article renders both demos, the second only once scrolled to, and both match native', async () => {
  const browser = await openBrowser({ width: 800, height: 600 });
  const { page } = browser;
  try {
    // Capture listeners see the elements' events, which do not bubble.
    await page.addInitScript(() => {
      window.demoEvents = [];
      for (const type of ['load', 'progress', 'error']) {
        document.addEventListener(type, (e) => {
          if (e.target.localName === 'wobble-demo') {
            window.demoEvents.push({ type, id: e.target.id, detail: e.detail, at: performance.now() });
          }
        }, true);
      }
    });
    await page.goto(ARTICLE);
    await waitDemo(page, 'jelly-demo', (s) => s.frame >= 3);
    await sleep(500);
    const lazy = await demoStats(page, 'cloth-demo');
    assert.deepEqual(lazy, { loading: true }, 'the lazy demo below the fold has not started');
    const posterShown = await page.evaluate(() => !document.getElementById('cloth-demo')
      .shadowRoot.querySelector('.poster').hidden);
    assert.ok(posterShown, 'the lazy demo shows its poster');
    const events = await page.evaluate(() => window.demoEvents);
    const wasm = events.filter((e) => e.type === 'progress' && e.detail.what === 'wasm');
    assert.ok(wasm.length >= 1, 'wasm progress events');
    const last = wasm[wasm.length - 1].detail;
    assert.ok(last.total > 0 && last.loaded === last.total, `wasm progress ends complete: ${JSON.stringify(last)}`);
    const loaded = events.find((e) => e.type === 'load' && e.id === 'jelly-demo');
    assert.ok(loaded, 'the first demo fired load');
    console.log(`article: wasm ${last.total} bytes in ${wasm.length} progress events; first demo's` +
      ` first frame ${loaded.at.toFixed(0)} ms after navigation`);

    await page.evaluate(() => document.getElementById('cloth-demo').scrollIntoView());
    await waitDemo(page, 'cloth-demo', (s) => s.frame >= 3);
    const scene = await page.evaluate(() => window.demoEvents
      .filter((e) => e.id === 'cloth-demo' && e.type === 'progress' && e.detail.what === 'scene').length);
    assert.ok(scene >= 1, 'the cloth demo fetched its scene file with progress');
    console.log(`cloth vs native: ${await matchesNative(page, 'cloth-demo', 'examples/cloth.json', 90, 'embed-cloth-90')}`);
    await page.evaluate(() => {
      document.getElementById('cloth-demo').remove();
      document.getElementById('jelly-demo').scrollIntoView();
    });
    console.log(`jelly vs native: ${await matchesNative(page, 'jelly-demo', 'jelly', 60, 'embed-jelly-60')}`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('two demos on a page run on their own: keys go to the focused one only', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    await addDemo(page, 'a', { scene: 'basic', autoplay: '' });
    await addDemo(page, 'b', { scene: 'jelly', autoplay: '' });
    await waitDemo(page, 'a', (s) => s.frame >= 2);
    await waitDemo(page, 'b', (s) => s.frame >= 2);
    const focus = (id) => page.evaluate((demo) => document.getElementById(demo).shadowRoot
      .querySelector('canvas').focus(), id);
    const [a0, b0] = [(await demoStats(page, 'a')).balls, (await demoStats(page, 'b')).balls];
    await focus('a');
    await page.keyboard.press('f');
    await waitDemo(page, 'a', new Function(`return (s) => s.balls === ${a0 + 1}`)());
    await focus('b');
    // Two taps back to back land inside one frame: both are thrown.
    await page.keyboard.press('f');
    await page.keyboard.press('f');
    await waitDemo(page, 'b', new Function(`return (s) => s.balls === ${b0 + 2}`)());
    assert.equal((await demoStats(page, 'a')).balls, a0 + 1, 'keys for b did not reach a');
    // Pausing one leaves the other running.
    await page.evaluate(() => document.getElementById('a').pause());
    const a = await waitDemo(page, 'a', (s) => s.paused);
    const b = await demoStats(page, 'b');
    await sleep(600);
    assert.equal((await demoStats(page, 'a')).steps, a.steps, 'a paused');
    assert.ok((await demoStats(page, 'b')).steps > b.steps, 'b runs on');
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('removing and re-adding a demo 20 times leaves listeners, nodes and memory flat', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    const cdp = await page.context().newCDPSession(page);
    const sample = async () => {
      await cdp.send('HeapProfiler.collectGarbage');
      const dom = await cdp.send('Memory.getDOMCounters');
      const heap = await cdp.send('Runtime.getHeapUsage');
      return { listeners: dom.jsEventListeners, nodes: dom.nodes, heap: heap.usedSize };
    };
    const cycle = async () => {
      await addDemo(page, 'cycled', { scene: 'jelly', autoplay: '' });
      const stats = await waitDemo(page, 'cycled', (s) => s.frame >= 2);
      await page.evaluate(() => document.getElementById('cycled').remove());
      return stats.wasmBytes;
    };
    for (let i = 0; i < 3; i += 1) await cycle();
    const before = await sample();
    let wasmBefore = 0;
    let wasmAfter = 0;
    for (let i = 0; i < 20; i += 1) {
      const bytes = await cycle();
      if (i === 0) wasmBefore = bytes;
      wasmAfter = bytes;
    }
    const after = await sample();
    console.log(`20 removals: listeners ${before.listeners} -> ${after.listeners}, nodes ${before.nodes}` +
      ` -> ${after.nodes}, JS heap ${before.heap} -> ${after.heap} bytes, wasm memory ${wasmBefore} -> ${wasmAfter}`);
    assert.equal(after.listeners, before.listeners, 'every listener is removed with its demo');
    assert.ok(after.nodes <= before.nodes + 20, `DOM nodes grew: ${before.nodes} -> ${after.nodes}`);
    // A demo's game and GPU objects are hundreds of KiB: 20 leaked ones would show.
    assert.ok(after.heap - before.heap < 512 * 1024, `JS heap grew ${after.heap - before.heap} bytes`);
    assert.equal(wasmAfter, wasmBefore, 'wasm memory does not grow: each game is freed');
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a demo offscreen or in a hidden tab stops stepping, and resumes without a jump', async () => {
  const browser = await openBrowser({ width: 800, height: 600 });
  const { page } = browser;
  try {
    await page.goto(ARTICLE);
    await waitDemo(page, 'jelly-demo', (s) => s.frame >= 3 && s.running);
    // Headless Chromium never hides a tab, so the test sets what a browser sets on a tab switch.
    const setHidden = (hidden) => page.evaluate((h) => {
      Object.defineProperty(document, 'visibilityState', { value: h ? 'hidden' : 'visible', configurable: true });
      document.dispatchEvent(new Event('visibilitychange'));
    }, hidden);
    for (const [what, hide, show] of [
      ['hidden tab', () => setHidden(true), () => setHidden(false)],
      ['scrolled away', () => page.evaluate(() => window.scrollTo(0, document.body.scrollHeight)),
        () => page.evaluate(() => window.scrollTo(0, 0))],
    ]) {
      await hide();
      const stopped = await waitDemo(page, 'jelly-demo', (s) => !s.running);
      await sleep(1500);
      const still = await demoStats(page, 'jelly-demo');
      assert.equal(still.steps, stopped.steps, `${what}: no steps while unseen`);
      assert.equal(still.frame, stopped.frame, `${what}: no frames while unseen`);
      const shownAt = Date.now();
      await show();
      const resumed = await waitDemo(page, 'jelly-demo', new Function(`return (s) => s.running && s.frame >= ${still.frame + 3}`)());
      const realSeconds = (Date.now() - shownAt) / 1000;
      const simSeconds = resumed.simTime - still.simTime;
      console.log(`${what}: ${simSeconds.toFixed(3)} s simulated in the ${realSeconds.toFixed(3)} s after return`);
      // The 1.5 s unseen are not simulated: at most the time since the return.
      assert.ok(simSeconds <= realSeconds + 0.02, `${what}: jumped ${simSeconds} s in ${realSeconds} s`);
    }
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a lost GPU device is recreated and the game goes on from the same step', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    await addDemo(page, 'd', { scene: 'jelly', autoplay: '' });
    await waitDemo(page, 'd', (s) => s.frame >= 3);
    await page.evaluate(() => document.getElementById('d').pause());
    const paused = await waitDemo(page, 'd', (s) => s.paused);
    const hash = () => page.evaluate(() => document.getElementById('d').api.stateHash());
    const before = await hash();
    await page.evaluate(() => document.getElementById('d').api.debugLoseDevice());
    const back = await waitDemo(page, 'd', new Function(`return (s) => s.deviceRecoveries === 1 && s.frame > ${paused.frame}`)());
    assert.equal(back.steps, paused.steps, 'same step after the new device');
    assert.equal(await hash(), before, 'same state after the new device');
    await page.evaluate(() => document.getElementById('d').play());
    await waitDemo(page, 'd', new Function(`return (s) => s.steps > ${paused.steps + 10}`)());
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a zero-sized demo starts without drawing and renders once it has a size', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    await addDemo(page, 'z', { scene: 'basic', autoplay: '' }, 0, 0);
    await page.waitForFunction(() => document.getElementById('z').api !== null, null, { timeout: 60000 });
    await sleep(500);
    const empty = await demoStats(page, 'z');
    assert.equal(empty.frame, 0, 'nothing drawn at 0x0');
    assert.equal(empty.steps, 0, 'nothing stepped at 0x0: no one sees it');
    assert.equal(await page.evaluate(() => document.getElementById('z').shadowRoot
      .querySelector('.progress').hidden), false, 'no load event before a drawn frame');
    assert.equal(empty.error, undefined);
    await page.evaluate(() => { document.getElementById('z').style.cssText = 'width:200px;height:120px'; });
    const drawn = await waitDemo(page, 'z', (s) => s.frame >= 2 && s.width === 200 && s.height === 120);
    assert.equal(drawn.error, undefined);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('errors show in the element: a bad scene, a missing scene file, a panic', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    const errorOf = async (id) => {
      await page.waitForFunction((demo) => document.getElementById(demo).error !== null, id, { timeout: 60000 });
      return page.evaluate((demo) => {
        const el = document.getElementById(demo);
        const box = el.shadowRoot.querySelector('.message');
        return { error: el.error, shown: !box.hidden, text: box.textContent };
      }, id);
    };
    await addDemo(page, 'bad', { scene: 'nope' });
    const bad = await errorOf('bad');
    assert.match(bad.error, /scene must be one of "basic"/);
    assert.ok(bad.shown && bad.text === bad.error, 'the message is shown in the element');
    await addDemo(page, 'missing', { scene: 'no/such/scene.json' });
    assert.match((await errorOf('missing')).error, /no\/such\/scene\.json: HTTP 404/);

    await addDemo(page, 'p', { scene: 'basic', autoplay: '' });
    await addDemo(page, 'o', { scene: 'basic', autoplay: '' });
    await waitDemo(page, 'p', (s) => s.frame >= 2);
    await waitDemo(page, 'o', (s) => s.frame >= 2);
    await page.evaluate(() => {
      window.panicEvent = null;
      document.getElementById('p').addEventListener('error', (e) => { window.panicEvent = e.detail.message; });
      try { document.getElementById('p').api.debugPanic(); } catch { /* the trap */ }
    });
    const panic = await errorOf('p');
    assert.match(panic.error, /debugPanic was called/);
    // The module is shared and not to be trusted after a panic: every demo stops.
    const other = await errorOf('o');
    assert.match(other.error, /another demo panicked: [\s\S]*debugPanic was called/);
    assert.ok(other.shown);
    assert.ok(panic.shown, 'the panic message is shown, not a frozen canvas');
    assert.match(await page.evaluate(() => window.panicEvent), /debugPanic was called/);
    // The panic is logged, and Chromium logs the 404; nothing else is.
    assert.ok(browser.consoleErrors.every((e) => /debugPanic|unreachable|panicked|404/.test(e)),
      `unexpected console errors: ${browser.consoleErrors.join('\n')}`);
  } finally {
    await browser.close();
  }
});

test('the WebGL2 build renders the shadow-box scene with its shadow volumes, as native GL does', async () => {
  const browser = await openBrowser({ width: 320, height: 180 });
  const { page } = browser;
  try {
    await page.goto(`${BASE_URL}?scene=shadow-box&steps=0&hud=0&backend=webgl`);
    const shown = await page.waitForFunction(() => {
      const s = window.wobble?.stats?.();
      return s && (s.error || s.frame >= 3) ? s : null;
    }, null, { timeout: 60000, polling: 50 }).then((h) => h.jsonValue());
    assert.equal(shown.error, undefined, shown.error);
    assert.equal(shown.build, 'webgl');
    assert.equal(shown.backend, 'gl');
    assert.equal(shown.shadows, 'volumes');
    const png = await page.locator('#wobble').screenshot();
    const native = join(OUT, 'webgl-shadow-box.native-gl.png');
    execFileSync(BIN, ['screenshot', '--scene', 'shadow-box', '--frames', '0', '--size', '320x180',
      '--out', native], { encoding: 'utf8', env: { ...process.env, WGPU_BACKEND: 'gl' } });
    console.log(`WebGL2 vs native GL: ${compareImages(png, native, 'webgl-shadow-box')};` +
      ` first frame ${(shown.firstFrameMs - shown.loadMs).toFixed(0)} ms after mount`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('attributes changed in a burst end in their last values, and a bad one never kills the demo', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    await addDemo(page, 'r', { scene: 'basic', autoplay: '' });
    await waitDemo(page, 'r', (s) => s.frame >= 2);
    await page.evaluate(() => {
      window.burstErrors = [];
      const d = document.getElementById('r');
      d.addEventListener('error', (e) => window.burstErrors.push(e.detail.message));
      // Two scenes in one tick (this froze the tab once: the attribute and the switch
      // chased each other), then a slow scene file overtaken by a built-in one.
      d.setScene('jelly');
      d.setScene('level');
      d.setAttribute('scene', '/assets/scenes/jelly.json');
      d.setAttribute('scene', 'basic');
      d.setAttribute('shadows', 'soft');
    });
    await page.waitForTimeout(1500);
    const after = await demoStats(page, 'r');
    assert.equal(after.error, undefined);
    assert.equal(after.scene, 'basic', 'the last scene asked for is the one shown');
    assert.equal(after.shadows, 'volumes', 'a bad shadows value leaves the mode in force');
    const messages = await page.evaluate(() => window.burstErrors);
    assert.ok(messages.some((m) => m.includes('setShadowMode: mode must be one of')), messages.join('; '));
    // steps set and removed in one tick: the demo ends without a step limit.
    await page.evaluate(() => {
      const d = document.getElementById('r');
      d.setAttribute('steps', '10');
      d.removeAttribute('steps');
    });
    await waitDemo(page, 'r', (s) => s.steps > 40);
    // A bad steps value stops it with a message naming the attribute; a good one restarts it.
    await page.evaluate(() => document.getElementById('r').setAttribute('steps', 'abc'));
    await page.waitForFunction(() => document.getElementById('r').error !== null, null, { timeout: 30000 });
    assert.match(await page.evaluate(() => document.getElementById('r').error), /steps must be a whole number of steps, got "abc"/);
    await page.evaluate(() => document.getElementById('r').setAttribute('steps', '20'));
    await waitDemo(page, 'r', (s) => s.steps === 20);
    // backend changed on a live demo: it restarts on a fresh canvas.
    await page.evaluate(() => document.getElementById('r').setAttribute('backend', 'webgl'));
    await waitDemo(page, 'r', (s) => s.build === 'webgl' && s.frame >= 2);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});

test('a paused demo nobody touches draws nothing, and draws again on input', async () => {
  const browser = await openBrowser({ width: 600, height: 400 });
  const { page } = browser;
  try {
    await emptyArticle(page);
    await addDemo(page, 'q', { scene: 'jelly' });
    // Without autoplay it waits paused behind its play button.
    const first = await waitDemo(page, 'q', (s) => s.frame >= 1 && s.paused);
    await page.waitForTimeout(1000);
    const idle = await demoStats(page, 'q');
    assert.ok(idle.frame <= first.frame + 2, `paused and untouched: ${idle.frame - first.frame} more frames`);
    assert.equal(idle.steps, 0);
    // A drag orbits the camera: it draws again, and still does not step.
    const box = await page.locator('#q').boundingBox();
    await page.mouse.move(box.x + 50, box.y + 50);
    await page.mouse.down();
    await page.mouse.move(box.x + 120, box.y + 60, { steps: 5 });
    await page.mouse.up();
    const moved = await waitDemo(page, 'q', new Function(`return (s) => s.frame > ${idle.frame}`)());
    assert.equal(moved.steps, 0);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});
