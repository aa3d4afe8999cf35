/**
 * The live velocity plot (the paper's Fig. 11): sternum speed and forward
 * velocity over simulation time, a red vertical line at every controller switch,
 * and dashed lines at the response thresholds. Keeps the last WINDOW_S seconds;
 * redraws at most ~8 times a second, so plotting never costs the page a frame.
 */
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';

const WINDOW_S = 60;
const REDRAW_MS = 125;

export class VelocityPlot {
  private readonly plot: uPlot;
  private t: number[] = [];
  private speed: number[] = [];
  private forward: number[] = [];
  private switches: { time: number; to: string }[] = [];
  private dirty = false;
  private lastDraw = 0;

  constructor(host: HTMLElement, width = 620, height = 200) {
    const markers = (u: uPlot): void => {
      const ctx = u.ctx;
      const { top, height: h } = u.bbox;
      ctx.save();
      ctx.lineWidth = 2 * devicePixelRatio;
      for (const s of this.switches) {
        const x = u.valToPos(s.time, 'x', true);
        if (x < u.bbox.left || x > u.bbox.left + u.bbox.width) continue;
        ctx.strokeStyle = '#ff3b3b';
        ctx.beginPath(); ctx.moveTo(x, top); ctx.lineTo(x, top + h); ctx.stroke();
        ctx.fillStyle = '#ff8a8a';
        ctx.font = `${10 * devicePixelRatio}px system-ui`;
        ctx.fillText(s.to, x + 3 * devicePixelRatio, top + 11 * devicePixelRatio);
      }
      ctx.setLineDash([4 * devicePixelRatio, 4 * devicePixelRatio]);
      ctx.lineWidth = devicePixelRatio;
      ctx.strokeStyle = 'rgba(200,200,200,0.35)';
      for (const v of [0.1, 0.5, 1, 1.5]) {
        const y = u.valToPos(v, 'y', true);
        ctx.beginPath(); ctx.moveTo(u.bbox.left, y); ctx.lineTo(u.bbox.left + u.bbox.width, y); ctx.stroke();
      }
      ctx.restore();
    };
    this.plot = new uPlot({
      width, height,
      scales: { x: { time: false }, y: { range: (_u, min, max) => [Math.min(0, min), Math.max(2, max)] } },
      axes: [
        { stroke: '#8b949e', grid: { stroke: '#2b323b' }, label: 'sim time (s)' },
        { stroke: '#8b949e', grid: { stroke: '#2b323b' }, label: 'm/s' },
      ],
      series: [
        { label: 't' },
        { label: 'speed', stroke: '#ff7a1a', width: 1.5 },
        { label: 'forward velocity', stroke: '#5ab0ff', width: 1 },
      ],
      hooks: { draw: [markers] },
      legend: { live: false },
    }, [[], [], []], host);
    const loop = (): void => { this.redraw(); requestAnimationFrame(loop); };
    requestAnimationFrame(loop);
  }

  push(times: Float32Array, speeds: Float32Array, forward: Float32Array): void {
    for (let i = 0; i < times.length; i++) {
      this.t.push(times[i]); this.speed.push(speeds[i]); this.forward.push(forward[i]);
    }
    this.dirty = times.length > 0 || this.dirty;
  }

  marker(time: number, to: string): void {
    this.switches.push({ time, to });
    this.dirty = true;
  }

  clear(): void {
    this.t = []; this.speed = []; this.forward = []; this.switches = [];
    this.dirty = true;
  }

  private redraw(): void {
    const now = performance.now();
    if (!this.dirty || now - this.lastDraw < REDRAW_MS) return;
    const end = this.t.length ? this.t[this.t.length - 1] : 0;
    // Drop what scrolled out of the window (amortised: only once it is a sizeable chunk).
    let cut = 0;
    while (cut < this.t.length && this.t[cut] < end - WINDOW_S) cut++;
    if (cut > 600) {
      this.t = this.t.slice(cut); this.speed = this.speed.slice(cut); this.forward = this.forward.slice(cut);
      this.switches = this.switches.filter((s) => s.time >= end - WINDOW_S);
    }
    this.plot.setData([this.t, this.speed, this.forward]);
    this.lastDraw = now;
    this.dirty = false;
  }
}
