/**
 * The Insight tab: for a library genome, its CPPN (nodes, activations, links),
 * the substrate network it decodes to (the paper's Figs. 7 and 10; decoded in
 * the live worker, never on the page's thread), and its fitness with every
 * term broken out.
 */
import type { GenomeLibrary } from '../library/store.js';
import type { LiveClient } from '../live-client.js';
import type { ControllerSlots } from '../controllers.js';
import { drawCppn } from './cppn-draw.js';
import { drawSubstrate } from './substrate-draw.js';
import { errorText } from '../toast.js';

export class InsightPanel {
  private readonly select = document.createElement('select');
  private readonly cppn = canvas('cppn-canvas', 330, 240);
  private readonly substrate = canvas('substrate-canvas', 600, 240);
  private readonly terms = document.createElement('table');
  private readonly note = document.createElement('p');
  private readonly evalBtn = document.createElement('button');
  private shown = '';
  /** Links drawn in the last substrate picture (the tests read it). */
  drawnLinks = -1;

  constructor(root: HTMLElement, private readonly library: GenomeLibrary, private readonly live: LiveClient, private readonly slots: ControllerSlots) {
    this.terms.className = 'data';
    this.terms.id = 'fitness-terms';
    this.note.className = 'muted';
    this.select.addEventListener('change', () => void this.show(this.select.value));
    const side = document.createElement('div');
    side.style.width = '250px';
    this.evalBtn.className = 'small';
    this.evalBtn.textContent = 'evaluate now (10 s episode, seed 1)';
    this.evalBtn.dataset.action = 'evaluate';
    this.evalBtn.addEventListener('click', () => void this.evaluate());
    side.append(this.select, this.terms, this.note, this.evalBtn);
    const cols = document.createElement('div');
    cols.className = 'cols';
    cols.append(side, this.cppn, this.substrate);
    root.append(cols);
    library.onChange(() => this.options());
    this.options();
  }

  /** Draws when the tab is opened (canvases have no size while hidden). */
  refresh(): void {
    void this.show(this.select.value || this.slots.get('walk') || this.library.entries[0]?.id || '');
  }

  async show(id: string): Promise<void> {
    if (!id) return;
    this.shown = id;
    this.select.value = id;
    const entry = this.library.get(id);
    try {
      const file = await this.library.file(id);
      drawCppn(this.cppn, file.cppn.genome, 'CPPN');
      this.showTerms(file.task, file.fitness.value, file.fitness.terms);
      this.note.textContent = Object.keys(file.fitness.terms).length ? `generation ${file.provenance.generation ?? '?'}, seed ${file.provenance.seed ?? '?'}` : 'no fitness recorded (imported, not evaluated by Arachne)';
      const links = await this.live.api.network(file);
      if (this.shown !== id) return; // another genome was picked meanwhile
      drawSubstrate(this.substrate, links, file.substrate.maxWeight, `substrate network of ${entry?.name ?? id}`);
      this.drawnLinks = links.sources.length;
    } catch (err) {
      this.note.textContent = `cannot draw this genome: ${errorText(err)}`;
    }
  }

  /** Scores the shown genome now (in the live worker), with the physics the live world uses. */
  async evaluate(): Promise<void> {
    const id = this.shown;
    if (!id) return;
    this.evalBtn.disabled = true;
    try {
      const file = await this.library.file(id);
      const r = await this.live.api.evaluate(file, 10, 1, this.slots.defaultPhysics);
      if (this.shown !== id) return;
      this.showTerms(file.task, r.fitness, r.terms);
      this.note.textContent = r.error ?? `evaluated now: 10 s, seed 1${r.fell ? `, fell at ${r.fellAt?.toFixed(2)} s` : ''}`;
    } catch (err) {
      this.note.textContent = `evaluation failed: ${errorText(err)}`;
    } finally {
      this.evalBtn.disabled = false;
    }
  }

  private showTerms(task: string, value: number, terms: Readonly<Record<string, number>>): void {
    const rows = Object.entries(terms).map(([k, v]) => `<tr><td>${k}</td><td>${v.toFixed(3)}</td></tr>`).join('');
    this.terms.innerHTML = `<thead><tr><th>fitness (${task})</th><th>${value.toFixed(3)}</th></tr></thead><tbody>${rows}</tbody>`;
  }

  private options(): void {
    const current = this.select.value;
    this.select.replaceChildren(...this.library.entries.map((e) => new Option(`${e.name} [${e.task}]`, e.id)));
    if (current) this.select.value = current;
  }
}

function canvas(id: string, w: number, h: number): HTMLCanvasElement {
  const c = document.createElement('canvas');
  c.id = id;
  c.className = 'insight';
  c.style.width = `${w}px`;
  c.style.height = `${h}px`;
  return c;
}
