// The level in the page for two real minutes: frames and steps keep advancing, the wasm memory
// grows by at most one page after the warm-up and the JS heap (after a forced collection) stays flat.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { BASE_URL, openBrowser, waitForStats } from './browser.mjs';

const WARM_UP_MS = 20000;
const RUN_MS = 120000;
const EVERY_MS = 20000;
/** JS heap growth allowed over the run (the HUD's and the driver's own bookkeeping). */
const MAX_HEAP_GROWTH = 1 << 20;
/** Wasm memory growth allowed after the warm-up: one 64 KiB page, as the native soak allows
 *  (scratch buffers reach their peak late: a walker first meets the jelly stack after 30 s). */
const MAX_WASM_GROWTH = 64 << 10;

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

test('the level runs two minutes with flat wasm memory and JS heap, frames advancing', async () => {
  const browser = await openBrowser({ width: 320, height: 180 });
  try {
    const started = Date.now();
    await browser.page.goto(`${BASE_URL}?scene=level&msaa=1`);
    await waitForStats(browser.page, (s) => s.frame >= 2, 60000);
    const cdp = await browser.page.context().newCDPSession(browser.page);
    const sample = async () => {
      await cdp.send('HeapProfiler.collectGarbage');
      const heap = await cdp.send('Runtime.getHeapUsage');
      const s = await browser.page.evaluate(() => window.wobble.stats());
      return { at: Date.now() - started, frame: s.frame, steps: s.steps, wasm: s.wasmBytes, heap: heap.usedSize };
    };
    await sleep(WARM_UP_MS);
    const samples = [await sample()];
    while (samples.at(-1).at < RUN_MS) {
      await sleep(EVERY_MS);
      samples.push(await sample());
    }
    console.log(samples.map((s) => `${(s.at / 1000).toFixed(0)} s: frame ${s.frame}, step ${s.steps}, ` +
      `wasm ${s.wasm} B, heap ${s.heap} B`).join('\n'));
    for (let i = 1; i < samples.length; i++) {
      assert.ok(samples[i].frame > samples[i - 1].frame, `frames stopped at ${samples[i].at} ms`);
      assert.ok(samples[i].steps > samples[i - 1].steps, `steps stopped at ${samples[i].at} ms`);
      assert.ok(samples[i].wasm - samples[0].wasm <= MAX_WASM_GROWTH,
        `wasm memory grew from ${samples[0].wasm} to ${samples[i].wasm} B by ${samples[i].at} ms`);
    }
    const growth = Math.max(...samples.map((s) => s.heap)) - samples[0].heap;
    assert.ok(growth <= MAX_HEAP_GROWTH, `JS heap grew by ${growth} bytes`);
    assert.deepEqual(browser.consoleErrors, []);
  } finally {
    await browser.close();
  }
});
