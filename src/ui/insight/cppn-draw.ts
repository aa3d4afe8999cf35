/**
 * Draws a CPPN genome as a layered graph: the seven inputs (x1 y1 z1 x2 y2 z2,
 * bias) at the bottom, the two outputs (link, weight) at the top, hidden nodes
 * in between at their depth (longest feed-forward path from an input; recurrent
 * links do not count). Each node shows its activation; links are orange
 * (positive) or blue (negative), width by |weight|, disabled ones dashed.
 */
import type { CppnGenome } from '../../evolve/genome/genome-types.js';

const INPUT_NAMES = ['x1', 'y1', 'z1', 'x2', 'y2', 'z2', 'bias'];
const OUTPUT_NAMES = ['link', 'weight'];
const SHORT: Record<string, string> = {
  signed_sigmoid: 'sig±', unsigned_sigmoid: 'sig', tanh: 'tanh', tanh_cubic: 'tanh³', signed_step: 'step±',
  unsigned_step: 'step', signed_gauss: 'gau±', unsigned_gauss: 'gau', abs: 'abs', signed_sine: 'sin±',
  unsigned_sine: 'sin', linear: 'lin', relu: 'relu', softplus: 'soft+',
};

function depths(genome: CppnGenome): Map<number, number> {
  const depth = new Map<number, number>();
  for (const n of genome.nodes) depth.set(n.id, n.kind === 'input' || n.kind === 'bias' ? 0 : 1);
  const forward = genome.connections.filter((c) => !c.recurrent && c.from !== c.to);
  // Bellman-Ford style relaxation, bounded by the node count (a cycle cannot loop forever).
  for (let pass = 0; pass < genome.nodes.length; pass++) {
    let changed = false;
    for (const c of forward) {
      const d = (depth.get(c.from) ?? 0) + 1;
      if (d > (depth.get(c.to) ?? 0) && d <= genome.nodes.length) { depth.set(c.to, d); changed = true; }
    }
    if (!changed) break;
  }
  const top = Math.max(1, ...[...depth.values()]) + 1;
  for (const n of genome.nodes) if (n.kind === 'output') depth.set(n.id, top);
  return depth;
}

export function drawCppn(canvas: HTMLCanvasElement, genome: CppnGenome, title: string): void {
  const dpr = window.devicePixelRatio || 1;
  const W = canvas.clientWidth || 360;
  const H = canvas.clientHeight || 240;
  canvas.width = W * dpr;
  canvas.height = H * dpr;
  const g = canvas.getContext('2d')!;
  g.scale(dpr, dpr);
  g.clearRect(0, 0, W, H);
  const depth = depths(genome);
  const top = Math.max(...depth.values());
  const layers = new Map<number, number[]>();
  for (const n of genome.nodes) {
    const d = depth.get(n.id)!;
    layers.set(d, [...(layers.get(d) ?? []), n.id]);
  }
  const pos = new Map<number, [number, number]>();
  for (const [d, ids] of layers) {
    ids.forEach((id, i) => pos.set(id, [((i + 1) * W) / (ids.length + 1), H - 22 - (d / top) * (H - 50)]));
  }
  const maxW = Math.max(1e-9, ...genome.connections.map((c) => Math.abs(c.weight)));
  for (const c of genome.connections) {
    const a = pos.get(c.from);
    const b = pos.get(c.to);
    if (!a || !b) continue;
    g.setLineDash(c.enabled ? [] : [3, 3]);
    g.lineWidth = 0.5 + 2.5 * (Math.abs(c.weight) / maxW);
    g.strokeStyle = c.enabled ? (c.weight >= 0 ? 'rgba(255,122,26,0.8)' : 'rgba(90,176,255,0.8)') : 'rgba(140,140,140,0.4)';
    g.beginPath();
    if (c.from === c.to) g.arc(a[0] + 8, a[1] - 8, 6, 0, 2 * Math.PI);
    else if (c.recurrent || b[1] >= a[1]) {
      g.moveTo(a[0], a[1]);
      g.quadraticCurveTo((a[0] + b[0]) / 2 + 30, (a[1] + b[1]) / 2, b[0], b[1]);
    } else { g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]); }
    g.stroke();
  }
  g.setLineDash([]);
  g.font = '10px system-ui';
  g.textAlign = 'center';
  let inputIdx = 0;
  let outputIdx = 0;
  for (const n of genome.nodes) {
    const [x, y] = pos.get(n.id)!;
    g.fillStyle = n.kind === 'hidden' ? '#3a4048' : n.kind === 'output' ? '#7a3d12' : '#24414f';
    g.beginPath(); g.arc(x, y, 9, 0, 2 * Math.PI); g.fill();
    g.fillStyle = '#e6e9ee';
    const label = n.kind === 'bias' ? 'bias' : n.kind === 'input' ? INPUT_NAMES[inputIdx++] ?? `in${inputIdx}` : n.kind === 'output' ? OUTPUT_NAMES[outputIdx++] ?? 'out' : '';
    g.fillText(SHORT[n.activation] ?? n.activation, x, y + 3);
    if (label) g.fillText(label, x, n.kind === 'output' ? y - 12 : y + 20);
  }
  g.textAlign = 'left';
  g.fillStyle = '#8b949e';
  const enabled = genome.connections.filter((c) => c.enabled).length;
  g.fillText(`${title}: ${genome.nodes.length} nodes, ${enabled}/${genome.connections.length} links enabled`, 6, 12);
}
