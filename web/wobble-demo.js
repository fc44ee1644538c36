// <wobble-demo>: Wobble as an HTML element, for any page (an ES module, no build step).
//
//   <script type="module" src="web/wobble-demo.js"></script>
//   <wobble-demo scene="jelly" autoplay></wobble-demo>
//
// Attributes (each also a property): scene (built-in name or scene JSON URL), shadows
// (volumes|maps), controls (HUD and panel), autoplay (run once loaded; else it waits paused
// behind a play button), paused, loading (eager|lazy: lazy starts when scrolled near the
// viewport), poster (image shown until the first frame), steps (stop after N fixed steps),
// backend (auto|webgpu|webgl: auto takes WebGPU where the browser has it, else WebGL2).
// Methods: play(), pause(), reset(), setScene(name), stats(); `api` is the full mount handle.
// Events: load (first frame drawn), progress ({ what, loaded, total }), error ({ message }),
// frame (at most four a second, detail: stats). Sized by CSS like an <img>; 640 x 360 unless
// the page says otherwise. Removing it from the page frees its GPU device and listeners.
import { mount } from './main.js';
import { attachHud, attachPanel } from './panel.js';

const ATTRIBUTES = ['scene', 'shadows', 'controls', 'autoplay', 'paused', 'loading', 'poster', 'steps',
  'backend'];
const FRAME_EVENT_MS = 250;
/** How far outside the viewport a lazy demo starts loading. */
const LAZY_MARGIN = '200px';

const STYLE = `
:host { display: inline-block; position: relative; width: 640px; height: 360px;
  overflow: hidden; contain: content; background: #6b85a8; color: #f2f2f2;
  font: 13px/1.4 system-ui, sans-serif; vertical-align: top; }
:host([hidden]) { display: none; }
canvas { display: block; width: 100%; height: 100%; outline: none; touch-action: none; }
canvas:focus-visible { outline: 2px solid #9cf; outline-offset: -2px; }
.poster { position: absolute; inset: 0; width: 100%; height: 100%; object-fit: cover; }
.progress { position: absolute; left: 10%; right: 10%; bottom: 14px; height: 4px;
  background: #ffffff40; border-radius: 2px; }
.progress > div { height: 100%; width: 0; background: #fff; border-radius: 2px; }
.play { position: absolute; left: 50%; top: 50%; transform: translate(-50%, -50%);
  width: 64px; height: 64px; border: 0; border-radius: 50%; background: #1d2430c0;
  color: #fff; font-size: 26px; cursor: pointer; }
.message { position: absolute; inset: 0; display: flex; align-items: center;
  justify-content: center; padding: 1rem; background: #1d2430; text-align: center;
  white-space: pre-line; }
.hud { position: absolute; left: 0.5rem; bottom: 0.4rem; opacity: 0.85; font-size: 11px;
  text-shadow: 0 1px 2px #0008; pointer-events: none; }
.side { position: absolute; right: 0.5rem; top: 0.4rem; max-height: calc(100% - 1rem);
  overflow: auto; }
[hidden] { display: none !important; }
`;

export class WobbleDemo extends HTMLElement {
  static observedAttributes = ATTRIBUTES;

  #parts;
  #handle = null;
  #starting = null;
  /** Bumped by every start and stop, so a start that finishes after a removal cleans up. */
  #generation = 0;
  #lazy = null;
  #lastFrameEvent = 0;
  #loaded = false;
  #error = null;
  #stopUi = [];
  /** What the running instance was mounted with (a change restarts it). */
  #mounted = null;
  /** The scene it shows (or is switching to). */
  #shownScene = null;
  #scenePromise = Promise.resolve(true);

  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    const css = new URL('./panel.css', import.meta.url);
    root.innerHTML = `<style>${STYLE}</style><link rel="stylesheet" href="${css}">` +
      '<canvas part="canvas" aria-label="Wobble 3D scene"></canvas>' +
      '<img class="poster" part="poster" alt="" hidden>' +
      '<div class="progress" part="progress" hidden><div></div></div>' +
      '<button class="play" part="play" type="button" aria-label="Play" hidden>&#9654;</button>' +
      '<div class="hud" part="hud" hidden></div><div class="side" part="panel" hidden></div>' +
      '<div class="message" part="message" role="alert" hidden></div>';
    const $ = (selector) => root.querySelector(selector);
    this.#parts = {
      canvas: $('canvas'), poster: $('.poster'), progress: $('.progress'), bar: $('.progress > div'),
      play: $('.play'), hud: $('.hud'), side: $('.side'), message: $('.message'),
    };
    this.#parts.play.addEventListener('click', () => { this.play(); this.#parts.canvas.focus(); });
  }

  connectedCallback() {
    this.#showPoster();
    if (this.loading === 'lazy') {
      this.#lazy = new IntersectionObserver((entries) => {
        if (entries.some((e) => e.isIntersecting)) {
          this.#lazy?.disconnect();
          this.#lazy = null;
          this.#start();
        }
      }, { rootMargin: LAZY_MARGIN });
      this.#lazy.observe(this);
    } else {
      this.#start();
    }
  }

  disconnectedCallback() {
    this.#lazy?.disconnect();
    this.#lazy = null;
    this.#teardown();
  }

  attributeChangedCallback(name, old, value) {
    if (old === value) return;
    if (name === 'poster') this.#showPoster();
    // A demo stopped by a bad value starts again when a value changes (the fix, perhaps).
    if (this.#error && this.isConnected && name !== 'poster' && this.loading === 'eager') {
      this.#restart();
      return;
    }
    // While starting, the start reconciles what changed meanwhile.
    if (this.#handle) this.#reconcile();
  }

  /** Brings the running instance in line with every attribute: the last value wins. */
  #reconcile() {
    const api = this.#handle;
    if (!api) return;
    if (this.steps !== this.#mounted.steps || this.backend !== this.#mounted.backend) {
      this.#restart();
      return;
    }
    try {
      api.setShadowMode(this.shadows);
    } catch (error) {
      // A bad value is reported; the demo keeps what it had.
      this.#dispatch('error', { message: String(error?.message ?? error) });
    }
    if (api.stats().paused !== this.paused) this.#setPaused(this.paused);
    if (this.controls !== !this.#parts.hud.hidden) this.#showControls();
    if (this.scene !== this.#shownScene) this.#applyScene(this.scene);
  }

  #applyScene(name) {
    const generation = this.#generation;
    this.#shownScene = name;
    this.#scenePromise = this.#handle.setScene(name);
    this.#scenePromise.catch((error) => {
      if (generation !== this.#generation) return;
      // The running scene stays; the attribute says what was asked, the event why not.
      this.#dispatch('error', { message: String(error?.message ?? error) });
    });
  }

  get scene() { return this.getAttribute('scene') ?? 'basic'; }
  set scene(v) { this.setAttribute('scene', v); }
  get shadows() { return this.getAttribute('shadows') ?? 'volumes'; }
  set shadows(v) { this.setAttribute('shadows', v); }
  get controls() { return this.hasAttribute('controls'); }
  set controls(v) { this.toggleAttribute('controls', Boolean(v)); }
  get autoplay() { return this.hasAttribute('autoplay'); }
  set autoplay(v) { this.toggleAttribute('autoplay', Boolean(v)); }
  get paused() { return this.hasAttribute('paused'); }
  set paused(v) { this.toggleAttribute('paused', Boolean(v)); }
  get loading() { return this.getAttribute('loading') === 'lazy' ? 'lazy' : 'eager'; }
  set loading(v) { this.setAttribute('loading', v); }
  get poster() { return this.getAttribute('poster') ?? ''; }
  set poster(v) { this.setAttribute('poster', v); }
  get steps() { return this.hasAttribute('steps') ? Number(this.getAttribute('steps')) : undefined; }
  set steps(v) { v === undefined || v === null ? this.removeAttribute('steps') : this.setAttribute('steps', String(v)); }
  get backend() { return this.getAttribute('backend') ?? 'auto'; }
  set backend(v) { this.setAttribute('backend', v); }

  /** The mount handle (web/main.js) once started, else null: every call of the embedding API. */
  get api() { return this.#handle; }
  /** The error message that stopped the demo, or null. */
  get error() { return this.#error; }

  /** Runs the simulation (and clears `paused`). */
  play() { this.paused = false; }
  /** Pauses the simulation (and sets `paused`); frames keep drawing. */
  pause() { this.paused = true; }
  /** Starts the scene again. */
  reset() { this.#handle?.reset(); }
  /** Switches the scene (built-in name or URL) by setting the attribute; resolves true once it
   *  runs (false when a later change overtook it), rejects with the message. */
  setScene(name) {
    this.setAttribute('scene', name);
    return this.#handle ? this.#scenePromise : Promise.resolve(true);
  }
  /** The running demo's numbers (see the README's stats list); `{ error }` or `{ loading }`. */
  stats() {
    if (this.#error) return { error: this.#error };
    return this.#handle ? this.#handle.stats() : { loading: true };
  }

  async #start() {
    if (this.#starting || this.#handle) return;
    const generation = ++this.#generation;
    this.#error = null;
    this.#parts.message.hidden = true;
    this.#parts.progress.hidden = false;
    this.#parts.bar.style.width = '0';
    this.#loaded = false;
    const steps = this.steps;
    const backend = this.backend;
    const scene = this.scene;
    const stepsText = this.getAttribute('steps');
    if (stepsText !== null && !/^\s*\d+\s*$/.test(stepsText)) {
      this.#fail(new RangeError(`<wobble-demo> steps must be a whole number of steps, got "${stepsText}"`));
      return;
    }
    // A bad shadows value is reported and the default used: it never stops the demo.
    let shadows = this.shadows;
    if (shadows !== 'volumes' && shadows !== 'maps') {
      const message = `<wobble-demo> shadows must be "volumes" or "maps", got "${shadows}"`;
      setTimeout(() => this.#dispatch('error', { message }), 0);
      shadows = 'volumes';
    }
    this.#starting = mount(this.#parts.canvas, {
      scene,
      shadows,
      steps,
      backend,
      paused: this.paused || !this.autoplay,
      onProgress: (p) => {
        if (generation !== this.#generation) return;
        if (p.total > 0) this.#parts.bar.style.width = `${Math.min(100, (100 * p.loaded) / p.total)}%`;
        this.#dispatch('progress', p);
      },
      onFrame: () => this.#frame(generation),
      onError: (message) => this.#fail(message),
    });
    try {
      const handle = await this.#starting;
      if (generation !== this.#generation) {
        handle.destroy();
        return;
      }
      this.#handle = handle;
      this.#mounted = { steps, backend };
      this.#shownScene = scene;
      this.#parts.play.hidden = !(this.paused || !this.autoplay);
      // Without autoplay the demo waits paused; `paused` then says so.
      if (!this.autoplay && !this.paused) this.toggleAttribute('paused', true);
      this.#showControls();
      // Attributes changed while it started.
      this.#reconcile();
    } catch (error) {
      if (generation === this.#generation) this.#fail(error);
    } finally {
      if (generation === this.#generation) this.#starting = null;
    }
  }

  #frame(generation) {
    if (generation !== this.#generation || !this.#handle) return;
    if (!this.#loaded) {
      this.#loaded = true;
      this.#parts.poster.hidden = true;
      this.#parts.progress.hidden = true;
      this.#dispatch('load', {});
    }
    const now = performance.now();
    if (now - this.#lastFrameEvent >= FRAME_EVENT_MS) {
      this.#lastFrameEvent = now;
      const stats = this.#handle.stats();
      // The panel's Pause and the P key pause too: the attribute follows them.
      if (stats.paused !== this.paused) this.toggleAttribute('paused', stats.paused);
      this.#dispatch('frame', stats);
    }
  }

  #setPaused(paused) {
    this.#handle?.setPaused(paused);
    this.#parts.play.hidden = !paused;
  }

  #showControls() {
    for (const stop of this.#stopUi) stop();
    this.#stopUi = [];
    const { hud, side } = this.#parts;
    hud.replaceChildren();
    side.replaceChildren();
    hud.hidden = side.hidden = !this.controls;
    if (!this.controls || !this.#handle) return;
    this.#stopUi.push(attachHud(hud, this.#handle));
    const panel = attachPanel(side, this.#handle);
    this.#stopUi.push(panel.stop);
  }

  #showPoster() {
    const { poster } = this.#parts;
    if (this.poster && !this.#loaded) {
      poster.src = new URL(this.poster, document.baseURI).href;
      poster.hidden = false;
    } else {
      poster.hidden = true;
    }
  }

  #restart() {
    this.#teardown();
    if (this.isConnected) this.#start();
  }

  #teardown() {
    this.#generation += 1;
    this.#starting = null;
    this.#mounted = null;
    this.#shownScene = null;
    // A fresh canvas: a canvas keeps the first kind of context it gave (WebGPU or WebGL2).
    const fresh = this.#parts.canvas.cloneNode(false);
    this.#parts.canvas.replaceWith(fresh);
    this.#parts.canvas = fresh;
    for (const stop of this.#stopUi) stop();
    this.#stopUi = [];
    this.#handle?.destroy();
    this.#handle = null;
    this.#loaded = false;
    this.#parts.hud.replaceChildren();
    this.#parts.side.replaceChildren();
  }

  #fail(error) {
    const message = String(error?.message ?? error);
    this.#error = message;
    this.#parts.progress.hidden = true;
    this.#parts.play.hidden = true;
    this.#parts.message.textContent = message;
    this.#parts.message.hidden = false;
    // A task later, so scripts after the element (module scripts included) hear it too.
    setTimeout(() => this.#dispatch('error', { message }), 0);
  }

  #dispatch(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }
}

if (!customElements.get('wobble-demo')) customElements.define('wobble-demo', WobbleDemo);
