/**
 * Draws a decoded substrate network as the paper's Figs. 7 and 10 do: the three
 * 7 x 8 neuron grids (inputs z = -1, hidden z = 0, outputs z = +1) in an oblique
 * view, every expressed link as a line (orange positive, blue negative, opacity
 * by |weight| / maxWeight), self loops as small rings. Neuron numbering is
 * MultiNEAT's: [56 inputs][56 outputs][56 hidden].
 */
import { HIDDEN_OFFSET, OUTPUT_OFFSET, ROWS, SLOT_COUNT, slotXY } from '../../evolve/hyperneat/substrate.js';
import type { LinkArrays } from '../../evolve/hyperneat/substrate-network.js';

const LAYER_Z = (neuron: number): number => (neuron < OUTPUT_OFFSET ? -1 : neuron < HIDDEN_OFFSET ? 1 : 0);

export function drawSubstrate(canvas: HTMLCanvasElement, links: LinkArrays, maxWeight: number, title: string): void {
  const dpr = window.devicePixelRatio || 1;
  const W = canvas.clientWidth || 560;
  const H = canvas.clientHeight || 240;
  canvas.width = W * dpr;
  canvas.height = H * dpr;
  const g = canvas.getContext('2d')!;
  g.scale(dpr, dpr);
  g.clearRect(0, 0, W, H);
  // Oblique projection: x across each layer, layers spread left to right by z, y up, a slight shear for depth.
  const left = 44; // room for the row names
  const layerW = (W - left) / 3;
  const cx = left + (W - left) / 2;
  const proj = (neuron: number): [number, number] => {
    const [x, y] = slotXY(neuron % SLOT_COUNT);
    const z = LAYER_Z(neuron);
    return [cx + z * layerW + x * layerW * 0.36 + y * 8, H / 2 + 8 - y * (H * 0.36)];
  };
  const n = links.sources.length;
  g.lineWidth = 0.6;
  for (let k = 0; k < n; k++) {
    const s = links.sources[k];
    const t = links.targets[k];
    const w = links.weights[k];
    // Faint by default: dense champions have ~10,000 links; only strong ones should stand out.
    const a = Math.min(1, Math.abs(w) / maxWeight) * 0.3 + 0.015;
    g.strokeStyle = w >= 0 ? `rgba(255,122,26,${a})` : `rgba(90,176,255,${a})`;
    const [x1, y1] = proj(s);
    const [x2, y2] = proj(t);
    g.beginPath();
    if (s === t) g.arc(x1, y1 - 5, 4, 0, 2 * Math.PI);
    else { g.moveTo(x1, y1); g.lineTo(x2, y2); }
    g.stroke();
  }
  g.fillStyle = '#d8dde3';
  for (let neuron = 0; neuron < 3 * SLOT_COUNT; neuron++) {
    const [x, y] = proj(neuron);
    g.beginPath(); g.arc(x, y, 2.2, 0, 2 * Math.PI); g.fill();
  }
  g.fillStyle = '#8b949e';
  g.font = '11px system-ui';
  g.textAlign = 'center';
  for (const [label, z] of [['inputs (z = -1)', -1], ['hidden (z = 0)', 0], ['outputs (z = +1)', 1]] as const) {
    g.fillText(label, cx + z * layerW, H - 6);
  }
  g.textAlign = 'left';
  g.fillText(`${title}: ${n} links`, 6, 13);
  // Row names beside the input layer, column names under it: which sensor or joint each neuron is.
  g.font = '9px system-ui';
  g.textAlign = 'right';
  ROWS.forEach((row, r) => {
    const [x, y] = proj(r * 8); // column 0 is L1 at x = -1, the layer's left edge
    g.fillText(row.name, x - 6, y + 3);
  });
}
