// Spring evaluations (XPBD projections) per second on the peer cloth under the game default,
// native and in node's wasm with and without SIMD; part of `cargo xtask bench`. Usage:
//   node web/bench/springs.mjs --native target/release/wobble --out docs/springs.md
import { writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { arg, loadWasm as load, pageHead } from './common.mjs';

const out = arg('out', 'docs/springs.md');
const nativeBin = arg('native', 'target/release/wobble');
const RUNS = 3;
const CASES = [{ n: 64, frames: 180 }, { n: 256, frames: 20 }];
const SETTING = { substeps: 8, iterations: 1, tethers: true };
const median = (a) => [...a].sort((x, y) => x - y)[a.length >> 1];

function wasmCase(w, { n, frames }) {
  const ms = [];
  let evaluations = 0, height = 0;
  // One untimed run first, so the engine's optimising compiler has taken over (as in peers.mjs).
  const warm = new w.PeerCloth(n, 1e4, SETTING.substeps, SETTING.iterations, SETTING.tethers);
  for (let f = 0; f < frames; f++) warm.step();
  warm.free();
  for (let r = 0; r < RUNS; r++) {
    const c = new w.PeerCloth(n, 1e4, SETTING.substeps, SETTING.iterations, SETTING.tethers);
    evaluations = c.springEvaluationsPerFrame();
    const start = performance.now();
    for (let f = 0; f < frames; f++) c.step();
    ms.push((performance.now() - start) / frames);
    height = c.centreHeight();
    c.free();
  }
  return { ms: median(ms), evaluations, height };
}

const rows = [];
const builds = [['wasm, simd128 (the page)', await load('pkg')], ['wasm, scalar', await load('pkg-scalar')]];
for (const c of CASES) {
  const native = JSON.parse(execFileSync(nativeBin, ['peers', 'cloth', '--n', String(c.n), '--k', '1e4',
    '--substeps', String(SETTING.substeps), '--iterations', String(SETTING.iterations), '--tethers', '1',
    '--runs', String(RUNS), '--frames', String(c.frames)]).toString());
  const nativeMs = median(native.ms);
  rows.push({ n: c.n, build: 'native', ms: nativeMs, evaluations: native.evaluationsPerFrame, same: 'yes', nativeMs });
  for (const [name, w] of builds) {
    const r = wasmCase(w, c);
    const same = Math.abs(r.height - native.heights[c.frames - 1]) <= 1e-6 ? 'yes' : 'no';
    rows.push({ n: c.n, build: name, ms: r.ms, evaluations: r.evaluations, same, nativeMs });
    console.log(`springs: ${c.n}x${c.n} ${name}: ${r.ms.toFixed(2)} ms`);
  }
}
const lines = [
  ...pageHead('Spring evaluations per second', 'springs.mjs'),
  'The peer cloth (`docs/peers.md`: 2 m, 1 kg, two corner pins, k = 1e4 N/m) under the game default: XPBD,',
  '8 substeps of one symmetric sweep pair, tethers. An evaluation is one spring projection',
  `(springs x substeps x 2 sweeps per frame). Median of ${RUNS} runs after an untimed one; "same motion" compares the final`,
  'centre height with the native run to 1e-6 m.',
  '',
  '| cloth | build | ms per frame | M spring evaluations / s | time / native | same motion as native |',
  '|---|---|---:|---:|---:|---|',
  ...rows.map((r) => `| ${r.n} x ${r.n} | ${r.build} | ${r.ms.toFixed(2)} | ${(r.evaluations / r.ms / 1000).toFixed(0)} | ${(r.ms / r.nativeMs).toFixed(2)} | ${r.same} |`),
  '',
  'Reproduce: `cargo xtask bench --springs-only` (without the flag, the criterion benches run first).',
  '',
];
writeFileSync(out, lines.join('\n'));
console.log(`springs: wrote ${out}`);
