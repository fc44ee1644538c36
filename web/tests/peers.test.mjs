// The peer bench's harness (web/bench/peers.mjs) on small cases: both engines build, step and
// report through the same interface, so `cargo xtask peers` cannot rot unnoticed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import * as peers from '../bench/peers.mjs';

const root = new URL('../../', import.meta.url);
const wobble = await import(new URL('pkg/wobble.js', root));
wobble.initSync({ module: readFileSync(new URL('pkg/wobble_bg.wasm', root)) });
const Ammo = await createRequire(import.meta.url)('ammojs-typed/wasm')();

test('both engines hang the same small cloth and report stretch and motion', () => {
  const wob = peers.runCase(() => peers.wobbleCloth(wobble, 8, peers.WOBBLE_SETTINGS[0]), 'cloth', 1);
  const bullet = peers.runCase(() => peers.bulletCloth(Ammo, 8, 10), 'cloth', 1);
  for (const [name, r] of [['wobble', wob], ['bullet', bullet]]) {
    assert.equal(r.heights.length, peers.FRAMES, name);
    assert.ok(!r.exploded, `${name} exploded`);
    // Starts at 2 m and falls: the cloth's centre must have dropped but stay above the floor of
    // its reach (2 m square hanging from 2 m).
    const end = r.heights[peers.FRAMES - 1];
    assert.ok(end < 1.9 && end > -0.1, `${name} centre at ${end}`);
    assert.ok(r.mean >= 0 && r.max >= r.mean, `${name} stretch ${r.mean} ${r.max}`);
    assert.equal(r.ms.length, 1);
  }
  // Wobble's tethered cloth stays near its length; the harness's grid stretch agrees in kind.
  assert.ok(wob.max < 0.1, `wobble max stretch ${wob.max}`);
});

test('both engines drop the sphere onto the ground and keep most of its volume', () => {
  const wob = peers.runCase(() => peers.wobbleSphere(wobble), 'sphere', 0);
  const bullet = peers.runCase(() => peers.bulletSphere(Ammo, 10), 'sphere', 0);
  for (const [name, r] of [['wobble', wob], ['bullet', bullet]]) {
    assert.ok(!r.exploded, `${name} exploded`);
    assert.ok(r.heightEnd > 0.2 && r.heightEnd < 0.8, `${name} rests at ${r.heightEnd}`);
    assert.ok(r.volumeEnd > 0.5 && r.volumeEnd < 1.5, `${name} volume ${r.volumeEnd}`);
  }
  assert.ok(wob.volumeMin > 0.9, `wobble volume fell to ${wob.volumeMin}`);
});
