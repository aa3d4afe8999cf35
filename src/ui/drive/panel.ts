/**
 * The Drive tab: the velocity plot with switch markers, the response-time table
 * (one row per switch, the paper's thresholds as columns), and the automatic
 * experiment (walk and stand alternating every 5 s of simulation time), and the controller set's
 * bridged switches, so a person knows why A after S walks for a second first.
 */
import type { LiveClient, LiveFrame } from '../live-client.js';
import { errorText, toast } from '../toast.js';
import { VelocityPlot } from './plot.js';
import { ResponseMeter, type SwitchRecord } from '../../evolve/episode/response-times.js';
import { transitionText, type Transition } from '../../evolve/drive/transitions.js';
import { steeringText, type Steering } from '../../evolve/drive/steering.js';

export class DrivePanel {
  readonly meter = new ResponseMeter();
  private readonly plot: VelocityPlot;
  private readonly table = document.createElement('table');
  private readonly autoBtn = document.createElement('button');
  private readonly bridgesEl = document.createElement('p');
  private shownRows = -1;
  private epoch = -1;
  private shownFilled = -1;

  constructor(root: HTMLElement, private readonly live: LiveClient) {
    const plotHost = document.createElement('div');
    plotHost.id = 'velocity-plot';
    this.plot = new VelocityPlot(plotHost);
    this.table.className = 'data';
    this.table.id = 'response-table';
    this.autoBtn.className = 'small';
    this.autoBtn.dataset.action = 'auto';
    this.autoBtn.addEventListener('click', () => void this.toggleAuto());
    const side = document.createElement('div');
    const help = document.createElement('p');
    help.className = 'muted';
    help.textContent = 'Response times after each switch: to stand, until speed < 1 and < 0.1 m/s; from stand, until > 0.5 and > 1.5 m/s (the paper, section 3.3).';
    help.style.maxWidth = '420px';
    this.bridgesEl.className = 'muted';
    this.bridgesEl.dataset.testid = 'bridges';
    this.bridgesEl.style.maxWidth = '420px';
    side.append(this.autoBtn, help, this.bridgesEl, this.table);
    const cols = document.createElement('div');
    cols.className = 'cols';
    cols.append(plotHost, side);
    root.append(cols);
    this.renderAuto(false);
    this.renderTable();
  }

  frame(f: LiveFrame): void {
    if (f.epoch !== this.epoch) {
      this.epoch = f.epoch;
      this.meter.reset('rest');
      this.plot.clear();
    }
    // Switch first: the ticks in this frame after a switch belong to it.
    let k = 0;
    for (let i = 0; i < f.times.length; i++) {
      while (k < f.switches.length && f.switches[k].time <= f.times[i] - 1e-6) this.switchAt(f.switches[k++]);
      this.meter.sample(f.times[i], f.speeds[i]);
    }
    while (k < f.switches.length) this.switchAt(f.switches[k++]);
    this.plot.push(f.times, f.speeds, f.forward);
    this.renderTable();
  }

  async toggleAuto(): Promise<void> {
    try {
      const on = !this.live.status.auto;
      if (on && !['walk', 'stand'].every((n) => this.live.status.controllers.includes(n))) {
        throw new Error('the automatic experiment needs both a walk and a stand controller (Genomes tab)');
      }
      const s = await this.live.refresh(this.live.api.setAuto(on ? ['walk', 'stand'] : [], 5));
      this.renderAuto(s.auto);
    } catch (err) {
      toast(errorText(err), 'error');
    }
  }

  /** The bridged switches and steered turns in force (none: every switch is direct, every turn a turner). */
  showBridges(list: readonly Transition[], steering: readonly Steering[] = []): void {
    const bridges = list.length === 0
      ? 'Every switch is direct.'
      : `Bridged switches (the controller set's; Playback: "bridge switches"): ${list.map(transitionText).join('; ')}.`;
    const steered = steering.length === 0 ? '' : ` Steered turns (the walker follows a turning heading, no handover): ${steering.map(steeringText).join('; ')}.`;
    this.bridgesEl.textContent = bridges + steered;
  }

  renderAuto(on: boolean): void {
    this.autoBtn.textContent = on ? 'Stop automatic experiment' : 'Automatic experiment: walk / stand every 5 s';
  }

  private switchAt(s: { time: number; to: string }): void {
    this.meter.switched(s.time, s.to);
    this.plot.marker(s.time, s.to);
  }

  private renderTable(): void {
    const recs = this.meter.records;
    const filled = recs.reduce((n, r) => n + r.thresholds.filter((t) => t.after !== null).length, 0);
    if (recs.length === this.shownRows && filled === this.shownFilled) return;
    this.shownRows = recs.length;
    this.shownFilled = filled;
    const head = '<tr><th>switch at (s)</th><th>from → to</th><th>threshold</th><th>response (s)</th><th>threshold</th><th>response (s)</th></tr>';
    const rows = recs.slice(-12).reverse().map((r) => row(r)).join('');
    this.table.innerHTML = `<thead>${head}</thead><tbody>${rows || '<tr><td colspan="6" class="muted">no switches yet: press W or S</td></tr>'}</tbody>`;
  }
}

function row(r: SwitchRecord): string {
  const cells = r.thresholds.map((t) => `<td>${t.threshold.below !== undefined ? `< ${t.threshold.below}` : `> ${t.threshold.above}`}</td><td>${t.after === null ? '…' : t.after.toFixed(2)}</td>`).join('');
  const pad = '<td></td><td></td>'.repeat(2 - r.thresholds.length);
  return `<tr data-from="${r.from}" data-to="${r.to}"><td>${r.at.toFixed(2)}</td><td>${r.from} → ${r.to}</td>${cells}${pad}</tr>`;
}
