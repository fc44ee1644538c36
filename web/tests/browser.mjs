// Shared set-up for the browser tests: Debian's Chromium, headless, with the flags that give a
// working WebGPU canvas on SwiftShader (see README, "Testing in a browser").
import { chromium } from 'playwright-core';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const BASE_URL = process.env.WOBBLE_URL ?? 'http://127.0.0.1:8000/';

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
