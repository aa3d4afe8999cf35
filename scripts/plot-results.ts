/**
 * Regenerates the figures of docs/RESULTS.md from recorded data:
 *   npx tsx scripts/plot-results.ts
 * - docs/img/fitness-<run>.svg from training/<run>/stats.csv (best and mean per generation),
 *   docs/img/species-<run>.svg (species per generation);
 * - docs/img/switch-<name>.svg from docs/data/switch-<name>.csv (`arachne switch --trace`),
 * - docs/img/height.svg from docs/data/height-<name>.csv (`arachne replay --trace`),
 *   the sternum speed with a marker at every switch (the paper's Fig. 11).
 */
import { readdirSync, readFileSync, writeFileSync, existsSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { lineChart } from './svg-chart.js';

mkdirSync('docs/img', { recursive: true });
const written: string[] = [];

function csv(path: string): Record<string, string>[] {
  const [head, ...rows] = readFileSync(path, 'utf8').trim().split('\n');
  const cols = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [cols[i], v])));
}

if (existsSync('training')) {
  for (const run of readdirSync('training')) {
    const path = join('training', run, 'stats.csv');
    if (!existsSync(path)) continue;
    const rows = csv(path);
    const g = (r: Record<string, string>) => Number(r.generation);
    writeFileSync(`docs/img/fitness-${run}.svg`, lineChart([
      { name: 'best', color: '#c0392b', points: rows.map((r) => [g(r), Number(r.best)]) },
      { name: 'mean', color: '#2c7fb8', points: rows.map((r) => [g(r), Number(r.mean)]) },
      { name: 'best ever', color: '#555', points: rows.map((r) => [g(r), Number(r.bestEver)]) },
    ], { title: `Fitness per generation: ${run}`, xLabel: 'generation', yLabel: 'fitness' }));
    writeFileSync(`docs/img/species-${run}.svg`, lineChart([
      { name: 'species', color: '#27ae60', points: rows.map((r) => [g(r), Number(r.species)]) },
    ], { title: `Species per generation: ${run}`, xLabel: 'generation', yLabel: 'species', height: 220, hlines: [{ y: 10, label: 'min 10' }, { y: 15, label: 'max 15' }] }));
    written.push(`fitness-${run}.svg`, `species-${run}.svg`);
  }
}

if (existsSync('docs/data')) {
  for (const f of readdirSync('docs/data').filter((n) => n.startsWith('switch-') && n.endsWith('.csv'))) {
    const rows = csv(join('docs/data', f));
    const markers = rows.filter((r, i) => i > 0 && r.mode !== rows[i - 1].mode).map((r) => Number(r.t));
    const name = f.replace(/\.csv$/, '');
    writeFileSync(`docs/img/${name}.svg`, lineChart([
      { name: 'sternum speed', color: '#8e44ad', points: rows.map((r) => [Number(r.t), Number(r.speed)]) },
    ], {
      title: `Speed over the switching experiment (${name.slice(7)}); dashed: switches`, xLabel: 'time (s)', yLabel: 'speed (units/s)',
      markers, hlines: [{ y: 0.1, label: '0.1' }, { y: 0.5, label: '0.5' }, { y: 1, label: '1' }, { y: 1.5, label: '1.5' }],
    }));
    written.push(`${name}.svg`);
  }
}
if (existsSync('docs/data')) {
  // Sternum height traces (`arachne replay FILE --trace docs/data/height-NAME.csv`), several per figure.
  const traces = readdirSync('docs/data').filter((n) => n.startsWith('height-') && n.endsWith('.csv')).sort();
  if (traces.length) {
    const colors = ['#c0392b', '#2c7fb8', '#27ae60', '#8e44ad'];
    writeFileSync('docs/img/height.svg', lineChart(traces.map((f, i) => {
      const rows = csv(join('docs/data', f));
      return { name: f.slice(7, -4), color: colors[i % colors.length], points: rows.map((r) => [Number(r.t), Number(r.y)] as [number, number]) };
    }), { title: 'Sternum height while walking (replay --trace)', xLabel: 'time (s)', yLabel: 'height (units)', hlines: [{ y: 0.8, label: 'rest 0.8' }] }));
    written.push('height.svg');
  }
}
console.log(`wrote ${written.length} figures: ${written.join(', ')}`);
