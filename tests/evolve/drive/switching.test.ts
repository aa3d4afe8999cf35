import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { validateSimParams } from '../../../src/sim/params.js';
import { parseGenomeFile, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { runSwitchExperiment } from '../../../src/evolve/drive/switching.js';

const load = (name: string): GenomeFile => parseGenomeFile(readFileSync(`public/genomes/${name}`, 'utf8'));
const controller = (f: GenomeFile) => ({
  phenome: buildPhenome({ genome: f.cppn.genome, substrate: f.substrate, oscillator: f.controller.oscillator }),
  oscillator: f.controller.oscillator,
});

describe('the control-strategy experiment', () => {
  it('alternates walk and stand on schedule, records every tick, and is deterministic', async () => {
    const walk = load('arachne-walker.json');
    const stand = load('original-stander.json');
    const sim = validateSimParams(walk.params.sim);
    if (!sim.ok) throw new Error(sim.errors.join('; '));
    const run = async () => {
      const world = new SpiderWorld(await loadAmmoNode(), sim.params);
      try {
        return runSwitchExperiment(world, controller(walk), controller(stand), { interval: 2, duration: 8, seed: 3 });
      } finally {
        world.dispose();
      }
    };
    const r = await run();
    expect(r.trace).toHaveLength(480);
    expect(r.switches).toBe(3);
    expect(r.responses.map((x) => `${x.from}->${x.to}`)).toEqual(['walk->stand', 'stand->walk', 'walk->stand']);
    expect(r.responses[0].at).toBeCloseTo(2 + 1 / 60, 9);
    expect(r.trace.slice(0, 120).every((s) => s.mode === 'walk')).toBe(true);
    // The walker really moves the spider before the first switch.
    expect(Math.max(...r.trace.slice(0, 120).map((s) => s.speed))).toBeGreaterThan(0.5);
    expect((await run()).trace).toEqual(r.trace);
  });
});
