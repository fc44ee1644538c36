// The jelly pens of `wobble::bench::pile` (the game's cubes dropped into a walled pen) stepped
// natively (`wobble pile`) and as wasm in node, one row per simulated second, then asleep; part of
// `cargo xtask bench`. Usage:
//   node web/bench/pile.mjs --native target/release/wobble --out docs/pile.md
import { writeFileSync } from 'node:fs';
import { execFileSync } from 'node:child_process';
import { arg, loadWasm, pageHead } from './common.mjs';

const out = arg('out', 'docs/pile.md');
const nativeBin = arg('native', 'target/release/wobble');
const STEPS_PER_SECOND = 60;
const CASES = [{ cubes: 200, seconds: 10 }, { cubes: 1000, seconds: 2 }];

// `wobble pile`'s markdown rows: t, candidates, contacts/substep, per particle, soft pairs, ms, awake, ...
function native({ cubes, seconds }) {
  const text = execFileSync(nativeBin, ['pile', '--cubes', String(cubes), '--seconds', String(seconds),
    '--every', '1', '--asleep'], { maxBuffer: 1 << 24 }).toString();
  return text.split('\n').filter((l) => /^\| (\d|asleep)/.test(l)).map((l) => {
    const c = l.split('|').slice(1, -1).map((s) => s.trim());
    return { t: c[0], contacts: Number(c[2]), ms: Number(c[5]), awake: Number(c[6]) };
  });
}

function wasm(w, { cubes, seconds }) {
  const pen = new w.PilePen(cubes);
  const rows = [];
  let elapsed = 0;
  for (let s = 1; s <= seconds * STEPS_PER_SECOND; s++) {
    const start = performance.now();
    if (!pen.step()) throw new Error(`pile: ${cubes} cubes: step ${s} failed`);
    elapsed += performance.now() - start;
    if (s % STEPS_PER_SECOND === 0) {
      rows.push({ t: (s / STEPS_PER_SECOND).toFixed(2), contacts: Math.floor(pen.contactsPerSubstep()),
        ms: elapsed / STEPS_PER_SECOND, awake: pen.awake() });
      elapsed = 0;
    }
  }
  if (!pen.sleepAll()) throw new Error(`pile: ${cubes} cubes: could not put them to sleep`);
  const start = performance.now();
  for (let s = 0; s < STEPS_PER_SECOND; s++) pen.step();
  rows.push({ t: 'asleep', contacts: Math.floor(pen.contactsPerSubstep()),
    ms: (performance.now() - start) / STEPS_PER_SECOND, awake: pen.awake() });
  pen.free();
  return rows;
}

const w = await loadWasm('pkg');
// Untimed: lets node's optimising compiler take over before the first timed step.
wasm(w, { cubes: 20, seconds: 1 });

const ms = (x) => x.toFixed(x < 0.1 ? 4 : 2);
const table = [];
for (const c of CASES) {
  const n = native(c);
  const m = wasm(w, c);
  if (n.length !== m.length) throw new Error(`pile: ${c.cubes} cubes: ${n.length} native rows, ${m.length} wasm`);
  n.forEach((r, i) => {
    const same = r.contacts === m[i].contacts && r.awake === m[i].awake ? 'yes' : 'no';
    table.push(`| ${c.cubes} | ${r.t} | ${ms(r.ms)} | ${ms(m[i].ms)} | ${(m[i].ms / r.ms).toFixed(2)} | ${r.contacts} | ${r.awake} | ${same} |`);
  });
  console.log(`pile: ${c.cubes} cubes done`);
}
const lines = [
  ...pageHead('Piles of jelly: native and wasm', 'pile.mjs'),
  "The game's jelly cubes (`cube_grid(3)` welded to 57 particles, 0.5 m, 1500 N/m, 2 cm skin) dropped",
  'in layers of 36 into a walled pen (5 m square for 200, 11.2 m for 1000) on flat ground, the game\'s',
  'default step (1/60 s in 8 substeps), from rest to the time shown: `wobble pile` natively, the page\'s',
  'wasm build (simd128) in node. Each row is the mean cost of the steps of the second that ends at',
  '`t`, with the last step\'s contacts and awake cubes; "asleep" puts every cube to sleep and steps',
  'one more second. "same" says whether both builds counted the same contacts and awake cubes.',
  '',
  '| cubes | t s | native ms / step | wasm ms / step | wasm / native | contacts / substep | awake | same |',
  '|---:|---|---:|---:|---:|---:|---:|---|',
  ...table,
  '',
  'Reproduce: `cargo xtask bench --pile-only` (about 2 minutes on 2 cores).',
  '',
];
writeFileSync(out, lines.join('\n'));
console.log(`pile: wrote ${out}`);
