// The embedding API against bad values: every call refuses them with an error that names the
// call and the argument, and the simulation does not change.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { BASE_URL, openBrowser, waitForStats } from './browser.mjs';

// [call, expected text in the error]; run in the page as `w` = window.wobble.
const BAD_CALLS = [
  ['w.physicsHash(NaN)', 'physicsHash: steps must be a whole number in 0..=36000, got NaN'],
  ['w.physicsHash(-1)', 'physicsHash: steps must be in 0..=36000, got -1'],
  ['w.physicsHash("12")', 'physicsHash: steps must be a whole number in 0..=36000, got "12"'],
  ['w.physicsHash(1e9)', 'physicsHash: steps must be in 0..=36000'],
  ['w.sceneHash("nope", 10)', 'sceneHash: name must be one of "basic"'],
  ['w.sceneHash("level", 2.5)', 'sceneHash: steps must be a whole number'],
  ['w.setShadowMode("soft")', 'setShadowMode: mode must be one of "volumes", "maps", got "soft"'],
  ['w.setShadowMode(1)', 'setShadowMode: mode must be one of'],
  ['w.setPaused("false")', 'setPaused: paused must be true or false, got "false"'],
  ['w.setPaused(0)', 'setPaused: paused must be true or false, got 0'],
  ['w.setParam("substeps", NaN)', 'setParam: substeps must be a finite number, a string or a boolean, got NaN'],
  ['w.setParam("gravity", Infinity)', 'setParam: gravity must be a finite number'],
  ['w.setParam("substeps", {})', 'setParam: substeps must be a finite number, a string or a boolean, got {}'],
  ['w.setParam("substeps", -3)', 'substeps'],
  ['w.setParam("substeps", "many")', 'substeps'],
  ['w.setParam("jelly.surface.stiffness", -5)', 'jelly.surface.stiffness'],
  ['w.setParam("nope", 1)', 'nope'],
  ['w.setParam(undefined, 1)', 'setParam: key must be a non-empty string, got undefined'],
  ['w.replay(42)', 'replay: url must be a non-empty string, got 42'],
  ['w.replay("assets/replays/none.json")', 'assets/replays/none.json: HTTP 404'],
  ['w.describeModel(3)', 'describeModel: url must be a non-empty string, got 3'],
  ['w.describeModel("assets/models/none.glb")', 'describeModel: assets/models/none.glb ('],
  ['w.describeModel("assets/scenes/level.json")', 'assets/scenes/level.json: the file:'],
];

// mount() with bad options rejects before anything starts.
const BAD_MOUNTS = [
  ['{ scene: "nope" }', 'mount: scene must be one of "basic"'],
  ['{ scene: 3 }', 'mount: scene must be a non-empty string, got 3'],
  ['{ steps: -1 }', 'mount: steps must be in 0..=2147483647, got -1'],
  ['{ steps: "60" }', 'mount: steps must be a whole number'],
  ['{ steps: NaN }', 'mount: steps must be a whole number'],
  ['{ shadows: "soft" }', 'mount: shadows must be one of "volumes", "maps"'],
  ['{ msaa: 2 }', 'mount: msaa must be one of 1, 4, got 2'],
  ['{ scnee: "level" }', 'mount options: unknown option "scnee"'],
  ['{ keys: "all" }', 'mount: keys must be one of "focus", "page", got "all"'],
  ['{ paused: 1 }', 'mount: paused must be true or false, got 1'],
  ['{ pauseWhenHidden: "no" }', 'mount: pauseWhenHidden must be true or false'],
  ['{ onFrame: 3 }', 'mount: onFrame must be a function, got 3'],
  ['{ scene: "missing/scene.json" }', 'missing/scene.json: HTTP 404'],
  ['"level"', 'mount options must be an object, got "level"'],
];

async function twoFrames(page) {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
}

test('the API refuses bad values with errors that name them, and nothing changes', async () => {
  const browser = await openBrowser({ width: 320, height: 200 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=jelly&hud=0`);
    await waitForStats(browser.page, (s) => s.frame >= 2);
    await browser.page.evaluate(() => window.wobble.setPaused(true));
    await twoFrames(browser.page);
    const state = () => browser.page.evaluate(() => ({
      hash: window.wobble.stateHash(),
      params: JSON.stringify(window.wobble.params()),
      paused: window.wobble.stats().paused,
      steps: window.wobble.stats().steps,
    }));
    const before = await state();
    assert.equal(before.paused, true);
    for (const [call, expected] of BAD_CALLS) {
      const outcome = await browser.page.evaluate(async (source) => {
        const w = window.wobble;
        try {
          await (0, eval)(`(w) => ${source}`)(w);
          return { threw: false };
        } catch (e) {
          return { threw: true, message: String(e?.message ?? e) };
        }
      }, call);
      assert.equal(outcome.threw, true, `${call} was accepted`);
      assert.ok(outcome.message.includes(expected), `${call}: "${outcome.message}" lacks "${expected}"`);
    }
    await twoFrames(browser.page);
    assert.deepEqual(await state(), before, 'a refused call changed the simulation');
    const mounts = await browser.page.evaluate(async (cases) => {
      const { mount } = await import('./web/main.js');
      const results = [];
      for (const [options] of cases) {
        const canvas = document.createElement('canvas');
        try {
          await mount(canvas, (0, eval)(`(${options})`));
          results.push({ options, threw: false });
        } catch (e) {
          results.push({ options, threw: true, message: String(e?.message ?? e) });
        }
      }
      try {
        await mount('not a canvas', {});
      } catch (e) {
        results.push({ options: 'a string canvas', threw: true, message: String(e.message) });
      }
      return results;
    }, BAD_MOUNTS);
    for (const [i, [options, expected]] of BAD_MOUNTS.entries()) {
      const r = mounts[i];
      assert.equal(r.threw, true, `mount(canvas, ${options}) started`);
      assert.ok(r.message.includes(expected), `mount(canvas, ${options}): "${r.message}" lacks "${expected}"`);
    }
    assert.match(mounts.at(-1).message, /mount: the first argument must be a <canvas>/);
    assert.deepEqual(await state(), before, 'a refused mount changed the running demo');
  } finally {
    await browser.close();
  }
});

test('a page that did not start still has every method, each throwing why', async () => {
  const browser = await openBrowser({ width: 320, height: 200 });
  try {
    await browser.page.goto(`${BASE_URL}?scene=basic&hud=0`);
    await waitForStats(browser.page, (s) => s.frame >= 1);
    const live = await browser.page.evaluate(() => Object.keys(window.wobble).sort());
    await browser.page.goto(`${BASE_URL}?scene=nope&hud=0`);
    const stats = await waitForStats(browser.page, (s) => s.error !== undefined);
    const failed = await browser.page.evaluate(() => {
      let thrown;
      try { window.wobble.stateHash(); } catch (e) { thrown = e.message; }
      return { keys: Object.keys(window.wobble).filter((k) => k !== 'error').sort(), thrown };
    });
    assert.deepEqual(failed.keys, live, 'the stand-in has the live handle\'s methods');
    assert.equal(failed.thrown, `stateHash: Wobble did not start: ${stats.error}`);
  } finally {
    await browser.close();
  }
});
