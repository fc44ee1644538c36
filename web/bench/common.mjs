// What the node bench scripts share: their command line and loading a wasm build.
import { readFileSync } from 'node:fs';

/** The value after `--name` on the command line, or `fallback`. */
export const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? process.argv[i + 1] : fallback;
};

/** The repository root. */
export const root = new URL('../../', import.meta.url);

/** The wasm build in `dir` (`pkg`, `pkg-scalar`), initialised. */
export async function loadWasm(dir) {
  const w = await import(new URL(`${dir}/wobble.js`, root));
  w.initSync({ module: readFileSync(new URL(`${dir}/wobble_bg.wasm`, root)) });
  return w;
}
