/**
 * Recipe stages with a lead, and recipes with two populations (src/evolve/train/recipe.ts,
 * recipe-leads.ts): a tiny tandem made for the test (tests/fixtures/recipes/tiny-tandem.json: a
 * walker and a stander of 6 genomes, 0.5 s episodes, four alternating stages, each led by the
 * other population's last champion, the last one by a shipped walker file too) walks through
 * every stage; its evaluations carry the lead and score otherwise without it; a resume mid-stage
 * (the walker taken up again after the stander) equals a straight run, through RecipeRun and the
 * CLI; `arachne train --recipe` reads the lead files from public/ and writes the result set; bad
 * leads are refused with the stage and the field named.
 */
import { mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { RecipeRun, parseRecipe, recipePopulations, stageConfig, type Recipe, type RecipeCheckpoint, type StageEvent } from '../../../src/evolve/train/recipe.js';
import { recipeLeadPaths } from '../../../src/evolve/train/recipe-leads.js';
import { Trainer } from '../../../src/evolve/train/trainer.js';
import { SerialEvaluator, type Evaluator } from '../../../src/evolve/train/evaluator.js';
import type { EvalRequest, EvalResult } from '../../../src/evolve/train/eval-context.js';
import { championFile } from '../../../src/evolve/train/champion-file.js';
import { parseGenomeFile, validateGenomeFile } from '../../../src/evolve/files/genome-file.js';
import { parseControllerSet } from '../../../src/evolve/drive/controller-set.js';
import { standSubstrate, walkSubstrate } from '../../../src/evolve/hyperneat/substrate.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import { readLeadFiles, resultSet, runRecipe } from '../../../src/cli/train-recipe.js';
import { parseToTrainWorker } from '../../../src/workers/train-protocol.js';
import { captured } from '../../cli/capture.js';

const FIXTURE = 'tests/fixtures/recipes/tiny-tandem.json';
const tandem = parseRecipe(JSON.parse(readFileSync(FIXTURE, 'utf8')));
const WALKER = 'genomes/arachne-walker.json';
const STANDER = 'genomes/arachne-stander.json';
const read = (p: string): unknown => JSON.parse(readFileSync(join('public', p), 'utf8'));
const leadFiles = { [WALKER]: read(WALKER) };
const SEED = 9;

/** The real evaluator, keeping what it was asked and what it answered (to see the leads). */
class Tap implements Evaluator {
  readonly workers = 1;
  seen: { request: EvalRequest; result: EvalResult }[] = [];
  constructor(private readonly inner: Evaluator) {}
  async evaluate(requests: readonly EvalRequest[], onResult?: (r: EvalResult, done: number) => void): Promise<EvalResult[]> {
    const results = await this.inner.evaluate(requests, onResult);
    requests.forEach((request, i) => this.seen.push({ request, result: results[i] }));
    return results;
  }
  async close(): Promise<void> {}
}

let evaluator: SerialEvaluator;
let tap: Tap;
let dir: string;
beforeAll(async () => {
  evaluator = new SerialEvaluator(await loadAmmoNode());
  tap = new Tap(evaluator);
  dir = mkdtempSync(join(tmpdir(), 'arachne-tandem-'));
});
afterAll(async () => {
  await evaluator.close();
  rmSync(dir, { recursive: true, force: true });
});

async function runAll(run: RecipeRun, e: Evaluator = evaluator): Promise<StageEvent[]> {
  const events: StageEvent[] = [];
  while (!run.done) events.push(...await run.step(e));
  return events;
}

const json = <T>(x: T): T => JSON.parse(JSON.stringify(x)) as T;
let straight: RecipeCheckpoint;
/** Stage k's evaluations in the straight run. */
const byStage: { request: EvalRequest; result: EvalResult }[][] = [[], [], [], []];

describe('a tandem recipe: two populations, each stage led by the other\'s champion', () => {
  it('walks through every stage, alternating populations, each with its own substrate, task and lead', async () => {
    const run = RecipeRun.create(tandem, SEED, leadFiles);
    const events: StageEvent[] = [];
    while (!run.done) {
      const stage = run.stage;
      tap.seen = [];
      events.push(...await run.step(tap));
      byStage[stage].push(...tap.seen);
    }
    straight = json(run.toCheckpoint());
    const ends = events.flatMap((e) => (e.kind === 'stage-end' ? [e] : []));
    expect(ends.map((e) => [e.stage, e.population, e.generations])).toEqual([[0, 'walker', 1], [1, 'stander', 2], [2, 'walker', 2], [3, 'stander', 1]]);
    expect(run.generation).toBe(6);
    expect(ends.map((e) => e.config.task)).toEqual(['walk', 'stand_after_walk', 'walk_after_stand', 'stand_after_walk']);
    expect(ends.map((e) => e.config.substrate)).toEqual([walkSubstrate(), standSubstrate(), walkSubstrate(), standSubstrate()]);
    // Each population counts its own generations and carries on where its last stage left it.
    const gens = events.flatMap((e) => (e.kind === 'generation' ? [e.record.generation] : []));
    expect(gens).toEqual([0, 0, 1, 1, 2, 2]);
    expect(ends[0].config.seed).toBe(SEED);
    expect(ends[1].config.seed).not.toBe(SEED);
    expect(ends[3].config.seed).toBe(ends[1].config.seed);

    // Stage 1 has no lead; each later stage hands over from the other population's last champion.
    const champ = ends.map((e) => e.champion!.genome);
    expect(byStage[0].every(({ request }) => request.lead === undefined)).toBe(true);
    for (const [k, leadGenomes, oscillator] of [[1, [champ[0]], 'rhythm'], [2, [champ[1]], 'steady']] as const) {
      expect(byStage[k].length).toBeGreaterThan(0);
      for (const { request, result } of byStage[k]) {
        expect(leadGenomes).toContainEqual(request.lead!.genome);
        expect(request.lead!.oscillator).toBe(oscillator);
        expect(request.lead!.seconds).toBeGreaterThanOrEqual(0.25);
        expect(request.lead!.seconds).toBeLessThan(0.5);
        expect(result.terms.leadSeconds).toBeDefined();
      }
    }
    // The last stage's pool: the shipped walker file, then the stage-3 walker.
    const walkerFile = validateGenomeFile(leadFiles[WALKER]);
    for (const { request } of byStage[3]) expect([walkerFile.cppn.genome, champ[2]]).toContainEqual(request.lead!.genome);

    // The checkpoint is self-contained: the lead file as read, and the stage champions used as leads.
    expect(straight.leads).toEqual({ [WALKER]: walkerFile });
    expect(Object.keys(straight.champions!).sort()).toEqual(['gait', 'start', 'stop']);
    expect(straight.champions!.stop.cppn.genome).toEqual(champ[1]);
    expect(Object.keys(straight.parked!)).toEqual(['walker']);
    // A stage champion's file records the lead it was measured after.
    const stop = championFile(ends[1].config, ends[1].champion!, '2025-01-01T00:00:00.000Z');
    expect(stop.task).toBe('stand_after_walk');
    expect(stop.lead).toMatchObject({ task: 'walk', genome: champ[0], path: 'stage-1-gait.json', secondsRange: [0.25, 0.5] });
  }, 120_000);

  it('a stage\'s lead is used: the same evaluations without it score otherwise', async () => {
    for (const k of [1, 2]) {
      const withLead = byStage[k].slice(0, 4);
      const without = await evaluator.evaluate(withLead.map(({ request }) => { const { lead: _, ...r } = request; return r; }));
      expect(without.map((r) => r.fitness)).not.toEqual(withLead.map(({ result }) => result.fitness));
      expect(without.every((r) => r.terms.leadSeconds === undefined)).toBe(true);
      // And with it again, to the bit.
      const again = await evaluator.evaluate(withLead.map(({ request }) => request));
      expect(again.map((r) => r.fitness)).toEqual(withLead.map(({ result }) => result.fitness));
    }
  }, 60_000);

  it('resumed mid-stage from a JSON checkpoint (walker taken up again, stander parked), it ends exactly as a straight run; so does the CLI', async () => {
    const first = RecipeRun.create(tandem, SEED, leadFiles);
    while (first.generation < 4) await first.step(evaluator);
    expect([first.stage, first.population, first.stageGenerations]).toEqual([2, 'walker', 1]);
    const mid = json(first.toCheckpoint());
    expect(Object.keys(mid.parked!)).toEqual(['stander']);
    // The lead files are not read again: the checkpoint has them.
    const resumed = RecipeRun.fromCheckpoint(json(mid));
    await runAll(resumed);
    expect(json(resumed.toCheckpoint())).toEqual(straight);

    // `arachne train --recipe FILE` reads the lead file from public/, and --resume continues the mid-run checkpoint.
    const whole = join(dir, 'whole');
    await captured(() => runRecipe(['--recipe', FIXTURE, '--out', whole, '--seed', String(SEED), '--workers', '1', '--quiet']));
    expect(JSON.parse(readFileSync(join(whole, 'checkpoint.json'), 'utf8'))).toEqual(straight);
    const split = join(dir, 'split');
    mkdirSync(split);
    writeFileSync(join(split, 'checkpoint.json'), JSON.stringify(mid));
    writeFileSync(join(split, 'stats.json'), JSON.stringify(JSON.parse(readFileSync(join(whole, 'stats.json'), 'utf8')).slice(0, 4)));
    await captured(() => runRecipe(['--resume', '--out', split, '--workers', '1', '--quiet']));
    expect(JSON.parse(readFileSync(join(split, 'checkpoint.json'), 'utf8'))).toEqual(straight);

    // The output: each stage's champion, and the result as a controller set of the two populations' last champions.
    const set = parseControllerSet(readFileSync(join(whole, 'set.json'), 'utf8'));
    expect(set.controllers).toEqual({ walk: 'stage-3-start.json', stand: 'stage-4-stop-again.json' });
    expect(parseGenomeFile(readFileSync(join(whole, set.controllers.walk!), 'utf8')).task).toBe('walk_after_stand');
    const stand = parseGenomeFile(readFileSync(join(whole, set.controllers.stand!), 'utf8'));
    expect(stand.task).toBe('stand_after_walk');
    expect(stand.lead).toBeDefined();
    for (const f of ['stage-1-gait.json', 'stage-2-stop.json']) expect(() => parseGenomeFile(readFileSync(join(whole, f), 'utf8'))).not.toThrow();
    const csv = readFileSync(join(whole, 'stats.csv'), 'utf8').trim().split('\n');
    expect(csv[0].startsWith('generation,stage,population,best')).toBe(true);
    expect(csv.slice(1).map((l) => l.split(',').slice(0, 3).join(','))).toEqual(
      ['0,gait,walker', '0,stop,stander', '1,stop,stander', '1,start,walker', '2,start,walker', '2,stop-again,stander']);
    // The resumed run's rows are the straight run's (but for the timing columns).
    const untimed = (d: string) => readFileSync(join(d, 'stats.csv'), 'utf8').trim().split('\n').map((l) => l.split(',').slice(0, 8).join(','));
    expect(untimed(split)).toEqual(untimed(whole));
  }, 180_000);

  it('the page\'s training worker takes the same run: start-recipe with the lead files, resume-recipe with the whole checkpoint', () => {
    const wasmModule = new WebAssembly.Module(new Uint8Array([0x00, 0x61, 0x73, 0x6d, 1, 0, 0, 0]));
    const start = parseToTrainWorker({ v: 1, type: 'start-recipe', recipe: structuredClone(tandem), seed: SEED, leads: structuredClone(leadFiles), workers: 1, wasmModule });
    if (start.type !== 'start-recipe') throw new Error('expected start-recipe');
    expect(json(RecipeRun.create(start.recipe, start.seed, start.leads).toCheckpoint())).toEqual(json(RecipeRun.create(tandem, SEED, leadFiles).toCheckpoint()));
    // The checkpoint passes whole: parked populations, stage champions, lead files and the last stage's pool of two leads.
    expect(straight.trainer.config.lead?.others).toHaveLength(1);
    const resume = parseToTrainWorker({ v: 1, type: 'resume-recipe', checkpoint: structuredClone(straight), stageChampions: [], workers: 1, wasmModule });
    expect(resume.type === 'resume-recipe' && json(resume.checkpoint)).toEqual(straight);
  });

  it('the shipped tandem recipe: a walker and a stander, alternating, each stage after the first led by the other\'s last champion', () => {
    const r = parseRecipe(JSON.parse(readFileSync('public/recipes/tandem.json', 'utf8')));
    expect(recipePopulations(r)).toEqual([{ name: 'walker', task: 'walk' }, { name: 'stander', task: 'stand' }]);
    expect(recipeLeadPaths(r)).toEqual([]);
    r.stages.forEach((s, k) => {
      if (k === 0) return expect(s.lead).toBeUndefined();
      expect(s.population).not.toBe(r.stages[k - 1].population);
      expect(s.lead?.stages).toEqual([r.stages[k - 1].name]);
      expect(s.task).toBe(s.population === 'walker' ? 'walk_after_stand' : 'stand_after_walk');
    });
    expect(resultSet(r, 1).controllers).toEqual({ walk: 'stage-5-walk-robust.json', stand: 'stage-6-stand-robust.json' });
    // A stage with a lead has no config without the run's champions.
    expect(() => stageConfig(r, 1, 1, 0)).toThrow(/stages\.1\.lead: stage gait's champion is not in the run/);
  });
});

describe('bad leads are refused, naming the stage and the field', () => {
  const bad = (patch: (r: Recipe) => void): (() => Recipe) => () => { const r = structuredClone(tandem); patch(r); return parseRecipe(r); };

  it('in the recipe', () => {
    const cases: [(r: Recipe) => void, RegExp][] = [
      [(r) => { delete r.stages[1].lead; }, /stages\.1\.task: stand_after_walk is trained from another controller's handover: give the stage a lead/],
      [(r) => { r.stages[1].lead = {}; }, /stages\.1\.lead: names no lead/],
      [(r) => { r.stages[1].lead = { stages: ['stop'] }; }, /stages\.1\.lead\.stages\.0: stage stop does not come before this one/],
      [(r) => { r.stages[1].lead = { stages: ['nope'] }; }, /stages\.1\.lead\.stages\.0: no stage is named nope/],
      [(r) => { r.stages[2].lead = { stages: ['gait'] }; }, /stages\.2\.lead: walk_after_stand takes over from a stander, and no lead is one \(mover\)/],
      [(r) => { r.stages[1].lead!.seconds = [2, 1]; }, /stages\.1\.lead\.seconds: lead-in seconds must satisfy/],
      [(r) => { r.stages[3].lead!.files = ['../secret.json']; }, /stages\.3\.lead\.files\.0: a lead file is a path under public\//],
      [(r) => { r.stages[3].lead!.files = ['/etc/passwd.json']; }, /stages\.3\.lead\.files\.0: a lead file is a path under public\//],
      [(r) => { r.stages[1].task = 'walk_after_stand'; }, /stages\.1\.task: walk_after_stand trains a mover, population stander a stander/],
      [(r) => { r.stages[1].population = 'sitter'; }, /stages\.1\.population: no population sitter/],
      [(r) => { delete r.stages[1].population; }, /stages\.1\.population: required in a recipe with populations/],
      [(r) => { r.task = 'walk'; }, /task: a recipe with populations gives each population its task instead/],
      [(r) => { r.populations![1].task = 'walk'; }, /populations\.1\.task: two populations train walk/],
      [(r) => { r.populations!.push({ name: 'turner', task: 'turn_left' }); }, /populations\.2: no stage trains turner/],
      [(r) => { r.stages[3].name = 'stop'; }, /stages\.3\.name: stop is the name of an earlier stage/],
      [(r) => { (r as { version: number }).version = 1; }, /populations: needs version 2/],
      [(r) => { (r as { version: number }).version = 5; r.restOffset = 0.2; }, /restOffset: is for a recipe of one population/],
    ];
    for (const [patch, want] of cases) expect(bad(patch), String(want)).toThrow(want);
    // A version-1 recipe cannot have a lead either.
    const tiny = JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8'));
    tiny.stages[0].lead = { files: [STANDER] };
    expect(() => parseRecipe(tiny)).toThrow(/stages\.0\.lead: needs version 2 of the recipe format/);
    tiny.stages[0].lead = undefined;
    tiny.stages[0].task = 'walk_after_stand';
    expect(() => parseRecipe(tiny)).toThrow(/stages\.0\.task: walk_after_stand needs version 2/);
  });

  it('in the lead files, at the start of a run', () => {
    expect(() => RecipeRun.create(tandem, 1)).toThrow(/stages\.3\.lead\.files\.0: genomes\/arachne-walker\.json was not read/);
    expect(() => RecipeRun.create(tandem, 1, { [WALKER]: { format: 'arachne-genome', version: 1 } })).toThrow(/stages\.3\.lead\.files\.0: genomes\/arachne-walker\.json is not a genome file: /);
    expect(() => RecipeRun.create(tandem, 1, { [WALKER]: JSON.parse(readFileSync(FIXTURE, 'utf8')) })).toThrow(/is not a genome file/);
    // A stander file alone cannot lead a stand_after_walk stage.
    const r = structuredClone(tandem);
    r.stages[3].lead = { files: [STANDER] };
    expect(() => RecipeRun.create(r, 1, { [STANDER]: read(STANDER) })).toThrow(/stages\.3\.lead: stand_after_walk takes over from a mover \(walk or turn\), and no lead is one \(stander\)/);
    // The CLI names the file it could not find under public/.
    const missing = structuredClone(tandem);
    missing.stages[3].lead!.files = ['genomes/no-such-walker.json'];
    expect(() => readLeadFiles(missing)).toThrow(/lead file genomes\/no-such-walker\.json: no file .*public\/genomes\/no-such-walker\.json/);
    expect(Object.keys(readLeadFiles(tandem))).toEqual([WALKER]);
  });

  it('a version-1 checkpoint (one population, no leads) still loads', () => {
    const tiny = parseRecipe(JSON.parse(readFileSync('tests/fixtures/recipes/tiny.json', 'utf8')));
    const now = json(RecipeRun.create(tiny, 2).toCheckpoint());
    const { leads: _l, champions: _c, parked: _p, ...old } = now;
    const run = RecipeRun.fromCheckpoint({ ...old, version: 1 });
    expect([run.stage, run.generation, run.population]).toEqual([0, 0, 'main']);
    expect(json(run.toCheckpoint())).toEqual(now);
  });

  it('in a checkpoint', () => {
    const cp = (over: Partial<RecipeCheckpoint>): RecipeCheckpoint => ({ ...json(straight), ...over });
    expect(() => RecipeRun.fromCheckpoint(cp({ leads: {} }))).toThrow(/stages\.3\.lead\.files\.0: genomes\/arachne-walker\.json was not read/);
    expect(() => RecipeRun.fromCheckpoint(cp({ champions: { gait: { format: 'arachne-genome' } as never } }))).toThrow(/champions\.gait/);
    expect(() => RecipeRun.fromCheckpoint(cp({ parked: { stander: straight.trainer } }))).toThrow(/parked\.stander: not a population waiting/);
    expect(() => RecipeRun.fromCheckpoint(cp({ version: 4 as never }))).toThrow(/version 4 is not supported/);
  });
});

describe('a stage with a lead-in chain (lead.before)', () => {
  const chained = (): Recipe => {
    const r = structuredClone(tandem);
    r.stages[3].lead!.before = { files: [STANDER], stages: ['gait', 'stop'], count: [1, 2], seconds: [0.25, 0.5] };
    return parseRecipe(r);
  };

  it('draws its chain from files and earlier stages\' champions, and the run reads the chain\'s files', () => {
    const r = chained();
    expect(recipeLeadPaths(r)).toEqual([WALKER, STANDER]);
    const files = { [WALKER]: read(WALKER), [STANDER]: read(STANDER) };
    const run = RecipeRun.create(r, SEED, files);
    const sources = { files: run.toCheckpoint().leads!, champions: { gait: validateGenomeFile(read(WALKER)), stop: validateGenomeFile(read(STANDER)), start: validateGenomeFile(read(WALKER)) } };
    const config = stageConfig(r, 3, SEED, 0, sources);
    expect(config.lead!.before!.pool.map((p) => p.path)).toEqual([STANDER, 'stage-1-gait.json', 'stage-2-stop.json']);
    expect(config.lead!.before!.count).toEqual([1, 2]);
    expect(config.lead!.before!.seconds).toEqual([0.25, 0.5]);
    // The defaults: 1-2 steps of 1-10 s, as `train --before`.
    const d = structuredClone(tandem);
    d.stages[3].lead!.before = { stages: ['gait'] };
    const dc = stageConfig(parseRecipe(d), 3, SEED, 0, sources);
    expect([dc.lead!.before!.count, dc.lead!.before!.seconds]).toEqual([[1, 2], [1, 10]]);
    // Every request of that stage carries a chain of 1-2 steps.
    for (const req of Trainer.create(config).requests()) expect([1, 2]).toContain(req.lead!.before!.length);
  });

  it('refuses a bad chain, naming the stage and the field', () => {
    const bad = (before: unknown): (() => Recipe) => () => { const r = structuredClone(tandem); (r.stages[3].lead as { before?: unknown }).before = before; return parseRecipe(r); };
    expect(bad({ stages: ['gait'], count: [2, 1] })).toThrow(/stages\.3\.lead\.before\.count must be whole numbers/);
    expect(bad({ stages: ['gait'], count: [0, 7] })).toThrow(/stages\.3\.lead\.before\.count/);
    expect(bad({ stages: ['gait'], seconds: [3, 1] })).toThrow(/stages\.3\.lead\.before: lead-in seconds must satisfy/);
    expect(bad({})).toThrow(/stages\.3\.lead\.before: the pool must hold/);
    expect(bad({ stages: ['stop-again'] })).toThrow(/stages\.3\.lead\.before\.stages\.0: stage stop-again does not come before this one/);
    expect(bad({ files: ['../x.json'] })).toThrow(/stages\.3\.lead\.before\.files\.0: a lead file is a path under public\//);
    const r = chained();
    expect(() => RecipeRun.create(r, 1, { [WALKER]: read(WALKER) })).toThrow(/stages\.3\.lead\.before\.files\.0: genomes\/arachne-stander\.json was not read/);
  });
});
