/**
 * Regenerates the figures of docs/RESULTS.md from recorded data, drawn with Vega-Lite and rendered
 * to SVG in Node by Vega's headless view (no browser, no canvas):
 *   npx tsx scripts/plot-results.ts
 * - docs/img/fitness-<run>.svg from training/<run>/stats.csv (best, mean and best-ever fitness per
 *   generation), docs/img/species-<run>.svg (species per generation, with the run's target band,
 *   read from training/<run>/checkpoint.json when there is one);
 * - docs/img/switch-<name>.svg from docs/data/switch-<name>.csv (`arachne switch --trace`): the
 *   sternum speed, the standing controller's periods shaded, a dashed line at every switch and the
 *   paper's four response thresholds labelled (the paper's Fig. 11);
 * - docs/img/height.svg from docs/data/height-<name>.csv (`arachne replay --trace`).
 * Axes get round ticks and units; legends sit outside the data.
 */
import { readdirSync, readFileSync, writeFileSync, existsSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import * as vega from 'vega';
import { compile, type TopLevelSpec } from 'vega-lite';

type Row = Record<string, string>;

const WIDTH = 640;
const FONT = 'Helvetica, Arial, sans-serif';
const CONFIG = {
  font: FONT,
  background: 'white',
  padding: 8,
  title: { fontSize: 14, anchor: 'start' as const, offset: 10, subtitleFontSize: 11, subtitleColor: '#555' },
  axis: { labelFontSize: 11, titleFontSize: 12, titleFontWeight: 'normal' as const, gridColor: '#e8e8e8', tickCount: 8 },
  legend: { labelFontSize: 11, titleFontSize: 11, orient: 'bottom' as const, direction: 'horizontal' as const, symbolStrokeWidth: 3, labelLimit: 200 },
  view: { stroke: '#bbb' },
  line: { strokeWidth: 1.6 },
};

function csv(path: string): Row[] {
  const [head, ...rows] = readFileSync(path, 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [cols[i], v])));
}

/**
 * Text widths for layout. Without a canvas Vega guesses 0.8 em per character, which leaves wide
 * empty margins; it lets the caller supply the measure instead (textMetrics.width, as vl-convert
 * does). This one sums Helvetica's advance widths (Arial has the same), the fonts the SVGs name.
 */
const HELVETICA_ASCII = [ // 1/1000 em, characters 32..126 (the standard Helvetica AFM metrics)
  278, 278, 355, 556, 556, 889, 667, 191, 333, 333, 389, 584, 278, 333, 278, 278,
  556, 556, 556, 556, 556, 556, 556, 556, 556, 556, 278, 278, 584, 584, 584, 556, 1015,
  667, 667, 722, 722, 667, 611, 778, 722, 278, 500, 667, 556, 833, 722, 778, 667, 778, 722, 667, 611, 722, 667, 944, 667, 667, 611,
  278, 278, 278, 469, 556, 333,
  556, 556, 500, 556, 556, 278, 556, 556, 222, 222, 500, 222, 833, 556, 556, 556, 556, 333, 500, 278, 556, 500, 722, 500, 500, 500,
  334, 260, 334, 584,
];
type TextItem = { fontSize?: number; fontWeight?: string | number; limit?: number };
// vega re-exports vega-scenegraph's textMetrics; its typings leave it out.
(vega as unknown as { textMetrics: { width: (item: TextItem, text?: unknown) => number } }).textMetrics.width = (item, text) => {
  const line = text == null ? '' : String(text).trim();
  let em = 0;
  for (const ch of line) {
    const c = ch.codePointAt(0)!;
    em += c >= 32 && c <= 126 ? HELVETICA_ASCII[c - 32] : 1000;
  }
  const bold = item.fontWeight === 'bold' || Number(item.fontWeight) >= 600;
  const w = (em / 1000) * (item.fontSize ?? 11) * (bold ? 1.07 : 1);
  return item.limit && item.limit > 0 ? Math.min(w, item.limit) : w;
};

async function svg(spec: TopLevelSpec): Promise<string> {
  const view = new vega.View(vega.parse(compile(spec).spec), { renderer: 'none' });
  try {
    return (await view.toSVG()) + '\n';
  } finally {
    view.finalize();
  }
}

/** Horizontal reference lines, each labelled just outside the plot's right edge. */
type Layer = Extract<TopLevelSpec, { layer: unknown }>['layer'][number];

function thresholdLayers(lines: { y: number; label: string }[], color = '#b03a2e'): Layer[] {
  return [
    { data: { values: lines }, mark: { type: 'rule', strokeDash: [3, 3], color, strokeWidth: 1 }, encoding: { y: { field: 'y', type: 'quantitative' } } },
    {
      data: { values: lines },
      // Outside the plot, at the right of each line: no label sits on the data.
      mark: { type: 'text', align: 'left', baseline: 'middle', dx: 4, color, fontSize: 10, x: 'width' },
      encoding: { y: { field: 'y', type: 'quantitative' }, text: { field: 'label' } },
    },
  ];
}

const written: string[] = [];
mkdirSync('docs/img', { recursive: true });

/** The species band the run's NEAT aimed for (its checkpoint's config), else the preset's 10-15. */
function speciesBand(run: string): [number, number] {
  const path = join('training', run, 'checkpoint.json');
  if (existsSync(path)) {
    try {
      const neat = (JSON.parse(readFileSync(path, 'utf8')) as { config?: { neat?: { minSpecies?: number; maxSpecies?: number } } }).config?.neat;
      if (typeof neat?.minSpecies === 'number' && typeof neat?.maxSpecies === 'number') return [neat.minSpecies, neat.maxSpecies];
    } catch {
      // fall through to the preset's band
    }
  }
  return [10, 15];
}

if (existsSync('training')) {
  for (const run of readdirSync('training').sort()) {
    const path = join('training', run, 'stats.csv');
    if (!existsSync(path)) continue;
    const rows = csv(path);
    const series = rows.flatMap((r) => [
      { generation: Number(r.generation), fitness: Number(r.best), series: 'best of the generation' },
      { generation: Number(r.generation), fitness: Number(r.mean), series: 'mean of the generation' },
      { generation: Number(r.generation), fitness: Number(r.bestEver), series: 'best so far' },
    ]);
    const SERIES = ['best of the generation', 'mean of the generation', 'best so far'];
    const x = { field: 'generation', type: 'quantitative' as const, title: 'generation', axis: { tickMinStep: 1, format: 'd' } };
    writeFileSync(`docs/img/fitness-${run}.svg`, await svg({
      $schema: 'https://vega.github.io/schema/vega-lite/v6.json',
      config: CONFIG,
      width: WIDTH, height: 260,
      title: { text: `Fitness per generation: ${run}`, subtitle: `training/${run}/stats.csv; fitness is the task's score (maximised, >= 0)` },
      data: { values: series },
      encoding: {
        x,
        y: { field: 'fitness', type: 'quantitative', title: 'fitness (task score)' },
        color: { field: 'series', type: 'nominal', title: null, scale: { domain: SERIES, range: ['#c0392b', '#2c7fb8', '#999'] } },
      },
      layer: [
        // The best so far is the best of some generation: drawn wide and pale beneath, so both show.
        { transform: [{ filter: "datum.series === 'best so far'" }], mark: { type: 'line', strokeWidth: 5, opacity: 0.45 } },
        { transform: [{ filter: "datum.series !== 'best so far'" }], mark: { type: 'line' } },
      ],
    }));
    const [lo, hi] = speciesBand(run);
    writeFileSync(`docs/img/species-${run}.svg`, await svg({
      $schema: 'https://vega.github.io/schema/vega-lite/v6.json',
      config: CONFIG,
      width: WIDTH, height: 200,
      title: { text: `Species per generation: ${run}`, subtitle: `the compatibility threshold adapts to keep ${lo}-${hi} species` },
      layer: [
        {
          data: { values: rows.map((r) => ({ generation: Number(r.generation), species: Number(r.species) })) },
          mark: { type: 'line', color: '#27ae60', point: { size: 12, color: '#27ae60' } },
          encoding: { x, y: { field: 'species', type: 'quantitative', title: 'species (count)', axis: { tickMinStep: 1, format: 'd' }, scale: { zero: true } } },
        },
        ...thresholdLayers([{ y: lo, label: `target min ${lo}` }, { y: hi, label: `target max ${hi}` }], '#777'),
      ],
    }));
    written.push(`fitness-${run}.svg`, `species-${run}.svg`);
  }
}

if (existsSync('docs/data')) {
  for (const f of readdirSync('docs/data').filter((n) => n.startsWith('switch-') && n.endsWith('.csv')).sort()) {
    const rows = csv(join('docs/data', f));
    const name = f.replace(/\.csv$/, '');
    const samples = rows.map((r) => ({ t: Number(r.t), speed: Number(r.speed) }));
    // Controller periods: [start, end) of each run of one mode, and the switches between them.
    const periods: { start: number; end: number; mode: string }[] = [];
    rows.forEach((r, i) => {
      const t = Number(r.t);
      const last = periods.at(-1);
      if (last && last.mode === r.mode) last.end = t;
      else periods.push({ start: i === 0 ? 0 : last!.end, end: t, mode: r.mode });
    });
    const switches = periods.slice(1).map((p) => ({ t: p.start, to: `→ ${p.mode}` }));
    const standing = periods.filter((p) => p.mode === 'stand').map((p) => ({ ...p, label: 'standing controller' }));
    const tMax = samples.at(-1)?.t ?? 0;
    writeFileSync(`docs/img/${name}.svg`, await svg({
      $schema: 'https://vega.github.io/schema/vega-lite/v6.json',
      config: CONFIG,
      width: WIDTH, height: 280,
      title: {
        text: `Speed over the switching experiment: ${name.slice(7)}`,
        subtitle: `walking first, switched every ${periods[1] ? (periods[1].end - periods[1].start).toFixed(0) : '?'} s (dashed); shaded: the standing controller; thresholds: the paper's (section 3.3)`,
      },
      layer: [
        {
          data: { values: standing },
          mark: { type: 'rect', color: '#e6e6e6' },
          encoding: {
            x: { field: 'start', type: 'quantitative' }, x2: { field: 'end' },
            fill: { field: 'label', type: 'nominal', title: null, scale: { range: ['#e6e6e6'] } },
          },
        },
        {
          data: { values: switches },
          mark: { type: 'rule', strokeDash: [4, 3], color: '#888' },
          encoding: { x: { field: 't', type: 'quantitative' } },
        },
        {
          data: { values: samples.map((s) => ({ ...s, series: 'sternum speed' })) },
          mark: { type: 'line', strokeWidth: 1.2 },
          encoding: {
            x: { field: 't', type: 'quantitative', title: 'time (s)', scale: { domain: [0, tMax], nice: false } },
            y: { field: 'speed', type: 'quantitative', title: 'horizontal sternum speed (units/s)' },
            color: { field: 'series', type: 'nominal', title: null, scale: { range: ['#6c3483'] } },
          },
        },
        ...thresholdLayers([
          { y: 0.1, label: 'stand: below 0.1' }, { y: 1, label: 'stand: below 1' },
          { y: 0.5, label: 'walk: above 0.5' }, { y: 1.5, label: 'walk: above 1.5' },
        ]),
      ],
      resolve: { scale: { color: 'independent', fill: 'independent' } },
    }));
    written.push(`${name}.svg`);
  }

  // Sternum height traces (`arachne replay FILE --trace docs/data/height-NAME.csv`), all in one figure.
  const traces = readdirSync('docs/data').filter((n) => n.startsWith('height-') && n.endsWith('.csv')).sort();
  if (traces.length) {
    const values = traces.flatMap((f) => csv(join('docs/data', f)).map((r) => ({ t: Number(r.t), y: Number(r.y), genome: f.slice(7, -4) })));
    writeFileSync('docs/img/height.svg', await svg({
      $schema: 'https://vega.github.io/schema/vega-lite/v6.json',
      config: CONFIG,
      width: WIDTH, height: 260,
      title: { text: 'Sternum height while walking', subtitle: 'arachne replay --trace; the rest pose holds the sternum at about 0.8' },
      layer: [
        {
          data: { values },
          mark: { type: 'line', strokeWidth: 1.2 },
          encoding: {
            x: { field: 't', type: 'quantitative', title: 'time (s)' },
            y: { field: 'y', type: 'quantitative', title: 'sternum height (units)', scale: { zero: true } },
            color: { field: 'genome', type: 'nominal', title: null, scale: { range: ['#c0392b', '#2c7fb8', '#27ae60', '#8e44ad'] } },
          },
        },
        ...thresholdLayers([{ y: 0.8, label: 'rest pose 0.8' }], '#777'),
      ],
    }));
    written.push('height.svg');
  }
}
console.log(`wrote ${written.length} figures: ${written.join(', ')}`);
