/**
 * The on-screen HUD: the active controller (always visible), sim time, speed,
 * stepping rate, and the key help; turning keys are greyed out unless turning
 * controllers are loaded.
 */
import type { LiveFrame } from './live-client.js';

const KEYS: { keys: string[]; label: string; controller: string }[] = [
  { keys: ['W', '↑'], label: 'walk', controller: 'walk' },
  { keys: ['S', '↓', 'Space'], label: 'stand', controller: 'stand' },
  { keys: ['A', '←'], label: 'turn left', controller: 'turn_left' },
  { keys: ['D', '→'], label: 'turn right', controller: 'turn_right' },
  { keys: ['R'], label: 'rest pose (built in)', controller: 'rest' },
];

export class Hud {
  private readonly activeEl: HTMLElement;
  private readonly rows: Record<string, HTMLElement> = {};
  private readonly keyEls = new Map<string, HTMLElement>();

  constructor(private readonly root: HTMLElement) {
    root.innerHTML = '';
    this.activeEl = el('div', 'active', 'rest pose');
    this.activeEl.dataset.testid = 'active-controller';
    root.append(el('div', 'muted', 'active controller'), this.activeEl);
    for (const [k, label] of [['time', 'sim time'], ['speed', 'speed'], ['forward', 'forward velocity'], ['rate', 'physics rate'], ['state', 'state']]) {
      const b = document.createElement('b');
      const row = el('div', 'row');
      row.append(el('span', '', label), b);
      this.rows[k] = b;
      root.append(row);
    }
    const keys = el('div', 'keys');
    for (const k of KEYS) {
      const cell = el('span');
      cell.innerHTML = k.keys.map((x) => `<kbd>${x}</kbd>`).join(' ');
      const label = el('span', '', k.label);
      keys.append(cell, label);
      this.keyEls.set(k.controller, cell);
      this.keyEls.set(`${k.controller}:label`, label);
    }
    root.append(keys);
    this.setControllers([]);
  }

  /** Greys out the keys whose controller is not loaded. */
  setControllers(names: readonly string[]): void {
    for (const k of KEYS) {
      const off = k.controller !== 'rest' && !names.includes(k.controller);
      this.keyEls.get(k.controller)!.classList.toggle('off', off);
      this.keyEls.get(`${k.controller}:label`)!.classList.toggle('off', off);
    }
  }

  frame(f: LiveFrame): void {
    const shown = (name: string) => (name === 'rest' ? 'rest pose' : name);
    // A bridged switch (the set's transitions) shows where it is going: "walk → turn_right".
    this.activeEl.textContent = f.requested === f.active ? shown(f.active) : `${shown(f.active)} → ${shown(f.requested)}`;
    for (const k of KEYS) this.keyEls.get(k.controller)!.classList.toggle('on', f.requested === k.controller);
    const last = f.speeds.length ? f.speeds[f.speeds.length - 1] : NaN;
    const fwd = f.forward.length ? f.forward[f.forward.length - 1] : NaN;
    this.rows.time.textContent = `${f.time.toFixed(2)} s`;
    if (Number.isFinite(last)) this.rows.speed.textContent = `${last.toFixed(2)} m/s`;
    if (Number.isFinite(fwd)) this.rows.forward.textContent = `${fwd.toFixed(2)} m/s`;
    this.rows.rate.textContent = `${Math.round(f.ticksPerSecond)} ticks/s (${(f.ticksPerSecond / f.controlHz).toFixed(1)}x)`;
    // "fallen" only while it is down: a spider that got up again shows upright, with its count of falls.
    const falls = f.falls > 0 ? ` (${f.falls} fall${f.falls > 1 ? 's' : ''})` : '';
    this.rows.state.textContent = (f.down ? 'fallen' : f.touching ? 'touching' : 'upright') + (f.down ? '' : falls);
  }
}

function el(tag: string, cls = '', text = ''): HTMLElement {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text) e.textContent = text;
  return e;
}
