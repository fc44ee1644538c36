// The HUD (live counters) and the controls panel, built from the running app's own list of
// settings (`wobble.params()`), so every setting the Rust side adds shows up here with its
// range. Plain DOM in one container, class names prefixed `wobble-`: no library, no global
// styles, so it embeds in any page.

const SHADOWS = ['volumes', 'maps'];

function element(tag, props = {}, children = []) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

/** Fills `hud` with counters refreshed four times a second; returns a function that stops. */
export function attachHud(hud, wobble) {
  const fps = { frames: 0, since: performance.now(), value: 0 };
  const line = element('div', { className: 'wobble-counters' });
  hud.append(line);
  const timer = setInterval(() => {
    const s = wobble.stats();
    const now = performance.now();
    if (now - fps.since >= 1000) {
      fps.value = ((s.frame - fps.frames) * 1000) / (now - fps.since);
      fps.frames = s.frame;
      fps.since = now;
    }
    const render = s.gpuMs !== undefined
      ? `render ${s.gpuMs.toFixed(2)} ms GPU`
      : `render ${s.renderCpuMs.toFixed(2)} ms CPU`;
    line.textContent = [
      `${fps.value.toFixed(0)} fps`,
      `physics ${s.physicsMs.toFixed(2)} ms/step`,
      render,
      `${s.particles} particles, ${s.springs} springs, ${Math.round(s.contacts)} contacts`,
      `bodies ${s.awake} awake / ${s.asleep} asleep`,
      `lights ${s.lightsDrawn} drawn / ${s.lightsCulled} culled`,
      `casters ${s.castersDrawn} drawn / ${s.castersCulled} culled`,
      s.paused ? 'PAUSED' : '',
    ].filter(Boolean).join(' \u00b7 ');
  }, 250);
  return () => clearInterval(timer);
}

function labelled(text, control) {
  return element('label', { className: 'wobble-row' }, [element('span', { textContent: text }), control]);
}

function numberControl(wobble, p, report) {
  const input = element('input', {
    type: 'number', min: p.min, max: p.max, step: p.step, value: p.value,
  });
  input.dataset.key = p.key;
  input.addEventListener('change', () => report(() => wobble.setParam(p.key, input.value)));
  return input;
}

function choiceControl(options, value, onChange) {
  const select = element('select', {}, options.map((o) => element('option', { value: o, textContent: o })));
  select.value = value;
  select.addEventListener('change', () => onChange(select.value));
  return select;
}

/** A collapsible panel in `container`: simulation, springs, camera spring, overlays, shadows,
 *  pause / step / reset. It re-reads the settings four times a second (and after every change),
 *  so keys, code and rejected values never leave it showing a value that is not in force;
 *  errors from a rejected value show at its top. */
export function attachPanel(container, wobble) {
  const error = element('div', { className: 'wobble-error', role: 'status' });
  const controls = new Map();
  // The focused control, also inside a shadow root (<wobble-demo>).
  const active = () => container.getRootNode().activeElement;
  const refresh = () => {
    const stats = wobble.stats();
    for (const p of wobble.params()) {
      const control = controls.get(p.key);
      if (!control || control === active()) continue;
      if (control.type === 'checkbox') control.checked = p.value === '1';
      else control.value = p.value;
    }
    const shadows = controls.get('shadows');
    if (shadows !== active()) shadows.value = stats.shadows;
    pause.textContent = stats.paused ? 'Resume' : 'Pause';
  };
  const report = (action) => {
    try {
      action();
      error.textContent = '';
    } catch (e) {
      error.textContent = String(e?.message ?? e);
    }
    refresh();
  };
  const groups = new Map();
  const group = (name) => {
    if (!groups.has(name)) groups.set(name, element('fieldset', {}, [element('legend', { textContent: name })]));
    return groups.get(name);
  };
  for (const p of wobble.params()) {
    const [head] = p.key.split('.');
    const name = { jelly: 'jelly springs (x scene)', cloth: 'cloth springs (x scene)', camera: 'camera spring', overlay: 'overlays' }[head] ?? 'simulation';
    const text = head === 'overlay' || head === 'camera' ? p.key.slice(head.length + 1) : p.key;
    let control;
    if (p.type === 'choice') {
      control = choiceControl(p.options, p.value, (v) => report(() => wobble.setParam(p.key, v)));
    } else if (p.type === 'toggle') {
      control = element('input', { type: 'checkbox', checked: p.value === '1' });
      control.addEventListener('change', () => report(() => wobble.setParam(p.key, control.checked ? '1' : '0')));
    } else {
      control = numberControl(wobble, p, report);
    }
    control.dataset.key = p.key;
    controls.set(p.key, control);
    group(name).append(labelled(text, control));
  }
  const shadows = choiceControl(SHADOWS, wobble.stats().shadows, (v) => report(() => wobble.setShadowMode(v)));
  shadows.dataset.key = 'shadows';
  controls.set('shadows', shadows);
  group('simulation').append(labelled('shadows', shadows));
  const pause = element('button', { type: 'button', textContent: 'Pause' });
  pause.dataset.key = 'pause';
  pause.addEventListener('click', () => report(() => wobble.setPaused(!wobble.stats().paused)));
  const step = element('button', { type: 'button', textContent: 'Step' });
  step.dataset.key = 'step';
  step.addEventListener('click', () => wobble.step());
  const reset = element('button', { type: 'button', textContent: 'Reset' });
  reset.dataset.key = 'reset';
  reset.addEventListener('click', () => report(() => wobble.reset()));
  const buttons = element('div', { className: 'wobble-buttons' }, [pause, step, reset]);
  const panel = element('details', { className: 'wobble-panel' }, [
    element('summary', { textContent: 'Controls' }), buttons, error, ...groups.values(),
  ]);
  // Typing into the panel must not drive the player.
  panel.addEventListener('keydown', (e) => e.stopPropagation());
  // A field left after a rejected value shows the value in force again.
  panel.addEventListener('focusout', () => setTimeout(refresh, 0));
  container.append(panel);
  const timer = setInterval(refresh, 250);
  return { panel, refresh, stop: () => clearInterval(timer) };
}
