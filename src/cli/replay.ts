/**
 * `arachne replay FILE [--seconds T] [--seed S] [--json]`: runs a genome file
 * headless and prints task, fitness, distance, fell, fell_at and the final
 * state hash. By default it uses the evaluation seed and episode length the
 * file records, so a champion replays to exactly its recorded fitness.
 * `--gain G` / `--masses paper|original` override the file's physics (to compare).
 */
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { SpiderWorld } from '../sim/world.js';
import { EpisodeRunner } from '../evolve/episode.js';
import { buildPhenome } from '../evolve/controller.js';
import { isTaskName } from '../evolve/tasks.js';
import { validateSimParams } from '../sim/params.js';
import { readGenomeFile } from './genome-io.js';

export async function run(argv: string[]): Promise<number> {
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: {
      seconds: { type: 'string' },
      seed: { type: 'string' },
      task: { type: 'string' },
      gain: { type: 'string' },
      masses: { type: 'string' },
      json: { type: 'boolean', default: false },
    },
  });
  const path = positionals[0];
  if (!path) throw new Error('usage: arachne replay FILE [--seconds T] [--seed S] [--task walk|stand|...] [--json]');
  const file = readGenomeFile(path);
  const task = values.task ?? file.task;
  if (!isTaskName(task)) throw new Error(`cannot replay task ${task}`);
  const overrides: Record<string, unknown> = {};
  if (values.gain !== undefined) overrides.motorGain = Number(values.gain);
  if (values.masses !== undefined) overrides.massPreset = values.masses;
  const sim = validateSimParams({ ...file.params.sim, ...overrides });
  if (!sim.ok) throw new Error(`${path}: ${sim.errors.join('; ')}`);
  const seconds = values.seconds !== undefined ? Number(values.seconds) : file.provenance.episodeSeconds ?? 10;
  if (!(seconds > 0 && seconds <= 3600)) throw new Error('--seconds must be in (0, 3600]');
  const seed = values.seed !== undefined ? Number(values.seed) : file.provenance.evalSeed ?? 0;
  const ammo = await loadAmmoNode();
  const world = new SpiderWorld(ammo, sim.params);
  try {
    const phenome = buildPhenome({ genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator });
    const t0 = performance.now();
    const r = new EpisodeRunner().run(world, phenome, { task, seconds, seed, io: { oscillator: file.controller.oscillator } });
    const elapsed = (performance.now() - t0) / 1000;
    const out = {
      task,
      fitness: r.fitness.value,
      recorded_fitness: file.fitness.value,
      terms: r.fitness.terms,
      distance: r.distance,
      fell: r.fell,
      fell_at: r.fellAt,
      seconds,
      seed,
      nan: r.nan,
      hash: r.hash,
      wall_seconds: Math.round(elapsed * 1000) / 1000,
    };
    if (values.json) process.stdout.write(JSON.stringify(out) + '\n');
    else process.stdout.write(`${task}: fitness ${out.fitness.toFixed(4)} (recorded ${out.recorded_fitness.toFixed(4)}), distance ${out.distance.toFixed(3)}, ` +
      `fell ${out.fell ? `at ${out.fell_at?.toFixed(2)} s` : 'no'}, hash ${out.hash}\n`);
    return 0;
  } finally {
    world.dispose();
  }
}
