// Shared set-up for the browser tests: Debian's Chromium, headless, with the flags that give a
// working WebGPU canvas on SwiftShader (see README, "Testing in a browser").
import { chromium } from 'playwright-core';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const BASE_URL = process.env.WOBBLE_URL ?? 'http://127.0.0.1:8000/';
export const BIN = process.env.WOBBLE_BIN ?? 'target/release/wobble';
export const OUT = process.env.WOBBLE_OUT ?? 'target/browser';
// SwiftShader and lavapipe rasterise and round a little differently (measured: mean 0.022,
// p99 0.11). Above these limits the difference is real: a wrong light raises the mean, a
// missing or misplaced object raises the 99th percentile (a ball moved gives p99 0.97).
export const MAX_FLIP_MEAN = 0.05;
export const MAX_FLIP_P99 = 0.4;
mkdirSync(OUT, { recursive: true });

/** FLIP-compares screenshot `png` with the image at `reference` (`wobble compare`); fails above
 *  the limits or for a blank canvas; returns the compare line. `name` names the files in OUT. */
export function compareImages(png, reference, name) {
  const actual = join(OUT, `${name}.browser.png`);
  writeFileSync(actual, png);
  const diff = join(OUT, `${name}.browser-diff.png`);
  const out = execFileSync(BIN, ['compare', '--reference', reference, '--actual', actual,
    '--diff', diff, '--max-mean', String(MAX_FLIP_MEAN),
    '--max-p99', String(MAX_FLIP_P99)], { encoding: 'utf8' });
  const colours = Number(/actual_colours=(\d+)/.exec(out)?.[1] ?? 0);
  assert.ok(colours > 100, `canvas looks blank: only ${colours} colours`);
  return out.trim();
}

export const FLAGS = [
  '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync',
  '--enable-unsafe-webgpu', '--use-vulkan=swiftshader', '--use-angle=swiftshader',
  '--use-webgpu-adapter=swiftshader', '--enable-unsafe-swiftshader',
  // Playwright passes its own --enable-features first; only the last one counts.
  '--enable-features=Vulkan,CDPScreenshotNewSurface,SkipListAccountsWithoutGaiaCookies',
];

/** A fresh browser profile with one page of the given CSS size; `close()` removes it all. */
export async function openBrowser({ width = 320, height = 180, flags = FLAGS, scale = 1 } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'wobble-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: flags,
    viewport: { width, height },
    deviceScaleFactor: scale,
  });
  const page = context.pages()[0] ?? await context.newPage();
  const consoleErrors = [];
  page.on('console', (msg) => { if (msg.type() === 'error') consoleErrors.push(msg.text()); });
  page.on('pageerror', (err) => consoleErrors.push(String(err)));
  return {
    page,
    consoleErrors,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** Waits until `window.wobble.stats()` satisfies `predicate`; returns the stats. */
export async function waitForStats(page, predicate, timeoutMs = 30000) {
  const handle = await page.waitForFunction(
    (source) => {
      const stats = window.wobble?.stats?.();
      return stats && (stats.error || new Function('s', `return (${source})(s)`)(stats)) ? stats : null;
    },
    predicate.toString(),
    { timeout: timeoutMs, polling: 50 },
  );
  return handle.jsonValue();
}

/** Flags of a browser without WebGPU, to test the page's message. */
export const NO_WEBGPU_FLAGS = ['--no-sandbox', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--disable-features=WebGPU,Vulkan', '--disable-gpu'];
