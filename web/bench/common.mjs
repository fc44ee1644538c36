// What the node bench scripts share: their command line and loading a wasm build.
import { readFileSync } from 'node:fs';
import os from 'node:os';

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

/** The opening lines of a generated page: its title, what wrote it, and the machine it ran on. */
export const pageHead = (title, script) => [
  `# ${title}`,
  '',
  `Written by \`cargo xtask bench\` (\`web/bench/${script}\`); do not edit by hand. One run on`,
  `${os.cpus()[0]?.model ?? 'unknown CPU'} (${os.cpus().length} cores), node ${process.version}.`,
  '',
];
