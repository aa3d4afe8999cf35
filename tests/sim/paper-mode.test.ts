/**
 * Paper mode (issue 13): the original's insertion order (bodies by name, each hinge after its
 * child body) and the walking champion's missing fall check. In that physics the paper's own
 * champions walk and stand as the paper reports; the JSON order, which every file trained in
 * sessions 1-3 records, still replays those files to the very hashes they had before the order
 * became a parameter.
 */
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { SpiderWorld, insertionOrderOf } from '../../src/sim/world.js';
import { createSpiderModel } from '../../src/sim/model.js';
import { ORIGINAL_SIM_PARAMS, validateSimParams } from '../../src/sim/params.js';
import { parseGenomeFile, type GenomeFile } from '../../src/evolve/files/genome-file.js';
import { fileRequest } from '../../src/evolve/train/file-request.js';
import { EvalContext } from '../../src/evolve/train/eval-context.js';
import type { TaskName } from '../../src/evolve/episode/tasks.js';

let ammo: AmmoModule;
let ctx: EvalContext;
beforeAll(async () => { ammo = await loadAmmoNode(); ctx = new EvalContext(ammo); });
afterAll(() => ctx.dispose());

const load = (name: string): GenomeFile => parseGenomeFile(readFileSync(`public/genomes/${name}`, 'utf8'));

function evaluate(file: GenomeFile, seconds: number, seed = 0, sim: Record<string, unknown> = {}) {
  const checked = validateSimParams({ ...file.params.sim, ...sim });
  if (!checked.ok) throw new Error(checked.errors.join('; '));
  return ctx.evaluate({
    index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
    task: file.task as TaskName, sim: checked.params, seconds, seed,
  });
}

describe('insertion order', () => {
  it("'original' adds bodies in bytewise name order and hinges in their child body's order; 'json' keeps the file's", () => {
    const m = createSpiderModel('original');
    const json = insertionOrderOf(m, 'json');
    expect(json.bodies).toEqual(m.bodies.map((_, i) => i));
    expect(json.hinges).toEqual(m.hinges.map((_, i) => i));
    const orig = insertionOrderOf(m, 'original');
    const names = orig.bodies.map((i) => m.bodies[i].name);
    // A std::map<std::string> orders by bytes: compare as bytes, not with the JS sort under test.
    for (let k = 1; k < names.length; k++) expect(Buffer.compare(Buffer.from(names[k - 1]), Buffer.from(names[k]))).toBe(-1);
    expect(new Set(orig.bodies).size).toBe(45);
    const children = orig.hinges.map((i) => m.hinges[i].bodyA);
    for (let k = 1; k < children.length; k++) expect(Buffer.compare(Buffer.from(children[k - 1]), Buffer.from(children[k]))).toBe(-1);
    expect(new Set(orig.hinges).size).toBe(44);
    expect(names[0]).toBe('Abdomin'); // upper-case before lower-case, 'Abdomin' < 'Eye' < 'FemurL1'
    expect(children.slice(0, 3)).toEqual(['Abdomin', 'Eye', 'FemurL1']);
  });

  it('the rest pose stands at different heights in the two orders (the solver is order-sensitive)', () => {
    const heights = (['json', 'original'] as const).map((insertionOrder) => {
      const w = new SpiderWorld(ammo, { insertionOrder });
      try {
        w.reset(0);
        w.prepare();
        return w.poses[w.model.sternum * 7 + 1];
      } finally {
        w.dispose();
      }
    });
    expect(Math.abs(heights[0] - heights[1])).toBeGreaterThan(0.05);
  });

  it('is deterministic in either order: the same hash twice, in one world and in a new one', () => {
    for (const insertionOrder of ['json', 'original'] as const) {
      const run = (w: SpiderWorld): string => {
        w.reset(3);
        w.prepare();
        const a = new Float64Array(40).map((_, j) => Math.sin(j));
        for (let t = 0; t < 120; t++) w.step(a);
        return w.hash();
      };
      const w1 = new SpiderWorld(ammo, { ...ORIGINAL_SIM_PARAMS, insertionOrder });
      const w2 = new SpiderWorld(ammo, { ...ORIGINAL_SIM_PARAMS, insertionOrder });
      try {
        const h = run(w1);
        expect(run(w1)).toBe(h);
        expect(run(w2)).toBe(h);
      } finally {
        w1.dispose();
        w2.dispose();
      }
    }
  });
});

describe("the paper's champions in paper mode", () => {
  it('the walker (no fall termination, as Walking08) walks at least 15 units in 10 s and reports when it first touches', () => {
    const walker = load('original-walker.json');
    expect(walker.params.sim).toMatchObject({ insertionOrder: 'original', fallRule: 'never', motorGain: 1, massPreset: 'original' });
    const r = evaluate(walker, 10);
    expect(r.fell).toBe(false);
    expect(r.distance).toBeGreaterThanOrEqual(15);
    expect(r.terms.lifespan).toBe(10);
    // In JSON order the same controller goes backwards.
    expect(evaluate(walker, 10, 0, { insertionOrder: 'json' }).distance).toBeLessThan(0);
  });

  it('the stander stays up at least 20 s (in JSON order it falls within a second)', () => {
    const stander = load('original-stander.json');
    expect(stander.params.sim).toMatchObject({ insertionOrder: 'original', fallRule: 'vital' });
    const r = evaluate(stander, 30);
    expect(r.fellAt === null || r.fellAt >= 20).toBe(true);
    expect(r.terms.lifespan).toBeGreaterThanOrEqual(20);
    const json = evaluate(stander, 30, 0, { insertionOrder: 'json' });
    expect(json.fellAt).not.toBeNull();
    expect(json.fellAt!).toBeLessThan(1);
  });
});

/**
 * Golden: the hashes and fitness of every shipped Arachne genome replayed with its recorded seed,
 * length, rules and stall stop, taken with the code before insertion order became a parameter
 * (commit 5bc3972, `arachne replay FILE --json`). The JSON order must keep reproducing them.
 */
const BEFORE_ORDER_PARAMETER: Record<string, [string, number]> = {
  'arachne-stander-robust.json': ['911511786614bb36', 9.3368039000299],
  'arachne-stander.json': ['5545c2dd0a9a9e99', 5.203137664364978],
  'arachne-turn-left.json': ['9641d16efef65767', 25.936880129634662],
  'arachne-turn-right.json': ['c56231c389bdc3a2', 12.59392161612954],
  'arachne-walker-robust.json': ['bb536efdfdee890e', 14.480035100214678],
  'arachne-walker.json': ['5ae3bd78da3f44b1', 16.84767971597612],
};

describe('files trained in JSON order', () => {
  for (const [name, [hash, fitness]] of Object.entries(BEFORE_ORDER_PARAMETER)) {
    it(`${name} replays to the hash and fitness it had before the order was a parameter`, () => {
      const file = load(name);
      expect(file.params.sim.insertionOrder).toBeUndefined(); // absent means 'json'
      // The file's recorded evaluation (seed, length, rules, math, stall stop, lead-in), as replay runs it.
      const req = fileRequest(file);
      expect(req.math).toBe('native'); // recorded before the math rule: Node's Math
      const r = ctx.evaluate(req);
      expect(r.hash).toBe(hash);
      expect(r.fitness).toBe(fitness);
      expect(r.fitness).toBe(file.fitness.value);
      // Measured when the portable math came (src/core/det-math.ts): the trajectories stay the same to
      // the bit (a last-bit change reaches the float32 physics only when it crosses a float32 rounding
      // boundary), and so does every fitness but the turners': their heading credit is an atan2 sum.
      const p = ctx.evaluate({ ...req, math: 'portable' });
      expect(p.hash).toBe(hash);
      if (file.task.startsWith('turn')) expect(Math.abs(p.fitness - fitness)).toBeLessThan(1e-12 * fitness);
      else expect(p.fitness).toBe(fitness);
    }, 60_000);
  }
});
