// The project's generated glTF models pass Khronos' glTF-Validator with zero errors.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';

const MODELS = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'assets', 'models');

test('every model in assets/models validates with zero errors', async () => {
  const files = readdirSync(MODELS).filter((f) => f.endsWith('.glb') || f.endsWith('.gltf'));
  assert.ok(files.length > 0, 'no models found');
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(readFileSync(join(MODELS, file))), { uri: file });
    const { numErrors, numWarnings, numInfos, messages } = report.issues;
    const summary = messages.map((m) => `${m.severity} ${m.code} ${m.pointer ?? ''}: ${m.message}`);
    console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos` +
      (summary.length ? `\n  ${summary.slice(0, 12).join('\n  ')}` : ''));
    assert.equal(numErrors, 0, `${file}:\n${summary.join('\n')}`);
  }
});
