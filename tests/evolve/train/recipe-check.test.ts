/**
 * A stage's champion check (recipe version 4, advance.restartUnless; src/evolve/train/recipe.ts): a
 * stage that reaches its fitness with a champion whose falls, over the check's starts, are outside
 * [minFalls, maxFalls] restarts the run (within its restarts); one inside goes on exactly as a stage
 * without the rule, its check in its stage-end event; the check is the champion re-evaluated on
 * its own (champion-check.ts); the rule is checked.
 */
import { describe, expect, it } from 'vitest';
import { RecipeRun, attemptSeed, checkText, parseRecipe, type Recipe } from '../../../src/evolve/train/recipe.js';
import { checkChampion } from '../../../src/evolve/train/champion-check.js';
import { runAll, tinyRecipe, useSerialEvaluator } from './recipe-fixtures.js';

const CHECK = { starts: 3, seconds: 1.5, restNoise: 0.01 };
/** tiny.json whose first stage reaches its fitness (0) after 2 generations, with one restart and, given `falls`, a check. */
function checked(falls?: { minFalls?: number; maxFalls?: number }): Recipe {
  const r = structuredClone(tinyRecipe());
  r.version = 4;
  r.stages[0].advance = { fitness: 0, minGenerations: 2, maxGenerations: 4, restarts: 1, ...(falls ? { restartUnless: { ...CHECK, ...falls } } : {}) };
  return parseRecipe(r);
}
const serial = useSerialEvaluator();

describe('a stage champion check (advance.restartUnless)', () => {
  it('restarts the run when the falls are outside the rule, and goes on exactly as without it when inside', async () => {
    // Without the rule: stage 1 ends at its second generation; its champion's falls, checked on their own.
    const plain = RecipeRun.create(checked(), 3);
    const ends = [...await plain.step(serial()), ...await plain.step(serial())];
    const end = ends.find((e) => e.kind === 'stage-end');
    expect(end?.kind === 'stage-end' && end.champion).toBeTruthy();
    if (end?.kind !== 'stage-end' || !end.champion) return;
    expect(end.check).toBeUndefined();
    const check = await checkChampion(serial(), end.champion, end.config, { starts: CHECK.starts, seconds: CHECK.seconds, noise: CHECK.restNoise });
    expect(check.falls).toBeGreaterThanOrEqual(0);
    expect(check.falls).toBeLessThanOrEqual(CHECK.starts);
    expect(Number.isFinite(check.per10s)).toBe(true);

    // A rule that admits exactly those falls: the same run, the check in the stage-end event.
    const inside = RecipeRun.create(checked({ minFalls: check.falls, maxFalls: check.falls }), 3);
    const insideEvents = await runAll(inside, serial());
    const insideEnd = insideEvents.find((e) => e.kind === 'stage-end' && e.stage === 0);
    expect(insideEnd?.kind === 'stage-end' && insideEnd.check).toEqual(check);
    expect(insideEvents.some((e) => e.kind === 'restart')).toBe(false);
    await runAll(plain, serial());
    expect(inside.toCheckpoint().trainer).toEqual(plain.toCheckpoint().trainer);
    expect(inside.current.champion).toEqual(plain.current.champion);

    // A rule that refuses them: a restart, why 'check', then the attempt's fresh seed.
    const refusing = check.falls < CHECK.starts ? { minFalls: check.falls + 1 } : { maxFalls: check.falls - 1 };
    const outside = RecipeRun.create(checked(refusing), 3);
    const first = [...await outside.step(serial()), ...await outside.step(serial())];
    const restart = first.find((e) => e.kind === 'restart');
    expect(restart).toMatchObject({ kind: 'restart', stage: 0, generations: 2, attempt: 1, why: 'check', check });
    expect(first.some((e) => e.kind === 'stage-end')).toBe(false);
    expect([outside.attempt, outside.stage, outside.generation]).toEqual([1, 0, 2]);
    const once = checked();
    delete once.stages[0].advance.restarts;
    expect(outside.toCheckpoint().trainer).toEqual(RecipeRun.create(parseRecipe(once), attemptSeed(3, 1)).toCheckpoint().trainer);
    // The restart used up, the second attempt's stage 1 ends without a check.
    const rest = await runAll(outside, serial());
    expect(rest.filter((e) => e.kind === 'restart')).toEqual([]);
    const secondEnd = rest.find((e) => e.kind === 'stage-end' && e.stage === 0);
    expect(secondEnd?.kind === 'stage-end' && secondEnd.check).toBeUndefined();
    expect(checkText(check, outside.recipe.stages[0])).toMatch(new RegExp(`^${check.falls} of 3 starts fell \\(goes on with \\d-\\d\\), -?\\d+\\.\\d\\d units per 10 s$`));
  }, 240_000);

  it('checks the rule', () => {
    const bad = (patch: (r: Recipe) => void): (() => void) => () => { const r = structuredClone(checked({ minFalls: 1 })); patch(r); parseRecipe(r); };
    expect(bad(() => {})).not.toThrow();
    expect(bad((r) => { r.version = 3; })).toThrow(/stages\.0\.advance\.restartUnless: needs version 4/);
    expect(bad((r) => { delete r.stages[0].advance.restarts; })).toThrow(/restartUnless: it restarts within advance\.restarts/);
    expect(bad((r) => { delete r.stages[0].advance.restartUnless!.minFalls; })).toThrow(/give minFalls and\/or maxFalls/);
    expect(bad((r) => { r.stages[0].advance.restartUnless!.maxFalls = 0; })).toThrow(/minFalls 1 is more than maxFalls 0/);
    expect(bad((r) => { r.stages[0].advance.restartUnless!.minFalls = 4; })).toThrow(/minFalls 4 is more than its 3 starts/);
    expect(bad((r) => { r.stages[0].advance.restartUnless!.maxFalls = 4; })).toThrow(/maxFalls 4 is more than its 3 starts/);
    expect(bad((r) => { r.stages[0].advance.restartUnless!.starts = 0; })).toThrow(/restartUnless\.starts/);
    expect(bad((r) => { (r.stages[0].advance.restartUnless as Record<string, unknown>).falls = 1; })).toThrow(/restartUnless/);
  });
});
