// Argument checks for the embedding API: a bad value throws a TypeError or RangeError that
// names the call and the argument, before anything reaches the simulation.

/** How a value reads in a message: strings quoted, NaN and objects spelled out. */
export function shown(value) {
  if (typeof value === 'string') return JSON.stringify(value);
  if (typeof value === 'number' || typeof value === 'boolean' || value == null) return String(value);
  try { return JSON.stringify(value) ?? typeof value; } catch { return typeof value; }
}

/** A whole number in min..=max. */
export function wholeNumber(what, value, min, max) {
  if (typeof value !== 'number' || !Number.isInteger(value)) {
    throw new TypeError(`${what} must be a whole number in ${min}..=${max}, got ${shown(value)}`);
  }
  if (value < min || value > max) {
    throw new RangeError(`${what} must be in ${min}..=${max}, got ${value}`);
  }
  return value;
}

/** One of `options` (strings or numbers), compared strictly. */
export function oneOf(what, value, options) {
  if (!options.includes(value)) {
    throw new RangeError(`${what} must be one of ${options.map(shown).join(', ')}, got ${shown(value)}`);
  }
  return value;
}

/** true or false, never a truthy stand-in ("false" is a string). */
export function boolean(what, value) {
  if (typeof value !== 'boolean') throw new TypeError(`${what} must be true or false, got ${shown(value)}`);
  return value;
}

/** A non-empty string. */
export function text(what, value) {
  if (typeof value !== 'string' || value.length === 0) {
    throw new TypeError(`${what} must be a non-empty string, got ${shown(value)}`);
  }
  return value;
}

/** A setting's value: a finite number, a string or a boolean, passed on as text. */
export function settingValue(what, value) {
  if (typeof value === 'number' && Number.isFinite(value)) return String(value);
  if (typeof value === 'string' || typeof value === 'boolean') return String(value);
  throw new TypeError(`${what} must be a finite number, a string or a boolean, got ${shown(value)}`);
}

/** Rejects option keys the call does not know (a typo would otherwise be ignored). */
export function knownKeys(what, options, keys) {
  if (options === null || typeof options !== 'object' || Array.isArray(options)) {
    throw new TypeError(`${what} must be an object, got ${shown(options)}`);
  }
  for (const key of Object.keys(options)) {
    if (!keys.includes(key)) {
      throw new TypeError(`${what}: unknown option ${shown(key)} (known: ${keys.join(', ')})`);
    }
  }
  return options;
}
