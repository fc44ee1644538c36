// `cargo xtask peers`: Wobble next to Bullet (ammo.js) in node and in headless Chromium, Wobble
// natively too; writes docs/peers.md. Usage:
//   node web/bench/run.mjs --native target/release/wobble --url http://127.0.0.1:PORT/ --out docs/peers.md [--sizes 32,64,128]
import { writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { execFileSync } from 'node:child_process';
import os from 'node:os';
import * as peers from './peers.mjs';
import { openBrowser } from '../tests/browser.mjs';
import { arg, loadWasm } from './common.mjs';

const sizes = arg('sizes', '32,64,128').split(',').map(Number);
const out = arg('out', 'docs/peers.md');
const url = arg('url');
const nativeBin = arg('native');
const log = (m) => console.log(`peers: ${m}`);

const wobble = await loadWasm('pkg');
const Ammo = await createRequire(import.meta.url)('ammojs-typed/wasm')();

log('node: converged references');
const reference = {};
for (const n of sizes) {
  reference[n] = peers.runCase(() => peers.wobbleCloth(wobble, n, peers.REFERENCE), 'cloth', 0).heights;
}
log('node: all cases');
const node = peers.runAll(wobble, Ammo, sizes, (m) => log(`node: ${m}`));

let chromium = null, browserName = 'not run (no --url)';
if (url) {
  const browser = await openBrowser();
  try {
    await browser.page.goto(new URL('web/bench/peers.html', url).href);
    await browser.page.waitForFunction(() => window.runPeers || window.peersError, null, { timeout: 60000 });
    browserName = await browser.page.evaluate(() => navigator.userAgent.match(/(HeadlessChrome|Chrome)\/[\d.]+/)?.[0] ?? navigator.userAgent);
    log(`chromium (${browserName}): all cases`);
    chromium = await browser.page.evaluate((s) => window.runPeers(s), sizes);
  } finally {
    await browser.close();
  }
}

const native = { cloth: {}, sphere: {} };
if (nativeBin) {
  log('native: wobble cases');
  const run = (args) => JSON.parse(execFileSync(nativeBin, ['peers', ...args, '--runs', String(peers.TIMED_RUNS), '--frames', String(peers.FRAMES)]).toString());
  for (const n of sizes) {
    native.cloth[n] = {};
    for (const s of peers.WOBBLE_SETTINGS) {
      native.cloth[n][`wobble: ${s.name}`] = run(['cloth', '--n', String(n), '--k', String(peers.K),
        '--substeps', String(s.substeps), '--iterations', String(s.iterations), '--tethers', s.tethers ? '1' : '0']);
    }
  }
  native.sphere['wobble: game default'] = run(['sphere']);
  native.heap = { 'wobble: 10 substeps, self-collision': run(['heap']) };
}

const sorted = (a) => [...a].sort((x, y) => x - y);
const minMed = (r) => (r ? `${sorted(r.ms)[0].toFixed(2)} / ${sorted(r.ms)[r.ms.length >> 1].toFixed(2)}` : '-');
const median = (r) => sorted(r.ms)[r.ms.length >> 1];
const pct = (x) => `${(100 * x).toFixed(2)} %`;
const comError = (h, ref) => Math.max(...h.map((y, i) => Math.abs(y - ref[i])));
const same = (a, b) => b && a.heights.every((y, i) => Math.abs(y - b.heights[i]) <= 1e-6 * Math.max(1, Math.abs(y)));

const lines = [
  '# Wobble next to Bullet',
  '',
  'Written by `cargo xtask peers` (node `web/bench/run.mjs`); do not edit by hand. One run on',
  `${os.cpus()[0]?.model ?? 'unknown CPU'} (${os.cpus().length} cores), node ${process.version}, ${browserName};`,
  `Bullet is ammo.js from npm \`ammojs-typed\` (wasm build), Wobble its release wasm build (\`pkg/\`) and native binary.`,
  '',
  `Every case runs ${peers.FRAMES} frames of 1/60 s (3 s): one untimed run records the motion, then`,
  `${peers.TIMED_RUNS} timed runs give ms per frame (min / median). Stretch is the structural links' relative`,
  'length error at the end; "exploded" means a failed step, a non-finite position or a link over 100 %.',
  `The centre-of-mass error is the largest difference, over all frames, of the cloth's mean height from`,
  `Wobble's converged ${peers.REFERENCE.name} run in node, so a setting that keeps stretch low by damping the motion away cannot win.`,
  '',
  `## Hanging cloth: 2 m square, 1 kg, pinned at two corners of one edge, starting horizontal at 2 m`,
  '',
  `Wobble: stretch k = ${peers.K} N/m, shear 0.5 k, bend 0.1 k, damping 0.05 N s/m each. Bullet: \`CreatePatch\``,
  'with diagonals, corners 00 and 10 fixed, `kLST = 1`, `setTotalMass(1)`, one internal step per frame.',
  '"same in all three" says whether node, Chromium and native produced the same motion (to 1e-6 m).',
];
for (const n of sizes) {
  lines.push('', `### ${n} x ${n} (${n * n} particles)`, '',
    '| engine: setting | node ms/frame | Chromium ms/frame | native ms/frame | wasm / native | mean stretch | max stretch | exploded | centre-of-mass error | same in all three |',
    '|---|---:|---:|---:|---:|---:|---:|---|---:|---|');
  for (const [label, r] of Object.entries(node.cloth[n])) {
    const c = chromium?.cloth[n]?.[label];
    const v = native.cloth[n]?.[label];
    const ratio = v ? (median(r) / median(v)).toFixed(2) : '-';
    const agree = label.startsWith('wobble') ? (same(r, c) && same(r, v) ? 'yes' : 'no') : '-';
    lines.push(`| ${label} | ${minMed(r)} | ${minMed(c)} | ${minMed(v)} | ${ratio} | ${pct(r.mean)} | ${pct(r.max)} | ${r.exploded ? 'yes' : 'no'} | ${(100 * comError(r.heights, reference[n])).toFixed(1)} cm | ${agree} |`);
  }
}
lines.push('', '## Soft sphere dropped on the ground: radius 0.5 m, 1 kg, centre 1.5 m up, 3 s', '',
  'Wobble: icosphere (642 welded surface particles and a centre), surface 2000 N/m, volume springs 1000 N/m,',
  'on a ground plane, `WorldConfig::default()` without sleeping. Bullet: `CreateEllipsoid` with 642 nodes,',
  '`kPR = 20` pressure (rest volume at 30 iterations), `kLST = 0.9`, `kDF = 0.6`, collision margin 0.01 m, on a static box. Volume is the enclosed volume over the rest volume.',
  '',
  '| engine: setting | node ms/frame | Chromium ms/frame | native ms/frame | volume at 3 s | smallest volume | centre height at 3 s | exploded |',
  '|---|---:|---:|---:|---:|---:|---:|---|');
for (const [label, r] of Object.entries(node.sphere)) {
  lines.push(`| ${label} | ${minMed(r)} | ${minMed(chromium?.sphere[label])} | ${minMed(native.sphere[label])} | ${pct(r.volumeEnd)} | ${pct(r.volumeMin)} | ${r.heightEnd.toFixed(3)} m | ${r.exploded ? 'yes' : 'no'} |`);
}
lines.push('', '## Self-collision heap: a 30 x 200 cloth falling onto the ground', '',
  "Ten Minute Physics' self-collision demo as Wobble runs it: 6000 particles 1 cm apart, 1 cm thick,",
  'hanging straight down from 2 m and let go; XPBD in 10 substeps per frame, speeds capped at 0.2',
  "thicknesses per substep as in that demo; 3 s. That demo's JavaScript takes 46.7 ms per frame on this",
  'machine. Of the 18 million pairs of particles more than two thicknesses apart at rest: the closest',
  'at 3 s, and how many are closer than half the thickness (layers pressed into each other).',
  '',
  '| engine: setting | node ms/frame | Chromium ms/frame | native ms/frame | closest far pair | pairs closer than half the thickness | top of the heap |',
  '|---|---:|---:|---:|---:|---:|---:|');
for (const [label, r] of Object.entries(node.heap)) {
  lines.push(`| ${label} | ${minMed(r)} | ${minMed(chromium?.heap?.[label])} | ${minMed(native.heap?.[label])} | ${(1000 * r.closest).toFixed(1)} mm | ${r.pressed} | ${r.top.toFixed(3)} m |`);
}
lines.push('', 'Reproduce: `cargo xtask peers` (builds the release wasm and native binary, serves the page, about 10 minutes on 2 cores).', '');
writeFileSync(out, lines.join('\n'));
log(`wrote ${out}`);
