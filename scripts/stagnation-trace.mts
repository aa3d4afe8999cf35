// Traces NEAT's stagnation bookkeeping through a recipe run (issue 10, session 17): after each
// generation, how many species may still breed (not stagnant: generations without improvement at
// most speciesMaxStagnation, or the best species), how many genomes they hold, and the population's
// generations since its best-ever rose (the population-stagnation count). Shows what a stage that
// scores lower than the one before does when the records carry over, and what restartImprovement
// changes (RecipeRun.advance, withImprovementRestarted).
//   npx tsx scripts/stagnation-trace.mts RECIPE(NAME|FILE) SEED GENERATIONS [--restart on|off|as-recipe] [--workers N]
import { parseArgs } from 'node:util';
import { loadAmmoNode } from '../src/sim/load-ammo-node.js';
import { SerialEvaluator, type Evaluator } from '../src/evolve/train/evaluator.js';
import { createNodePool } from '../src/workers/node-pool.js';
import { RecipeRun, parseRecipe } from '../src/evolve/train/recipe.js';
import { readLeadFiles, readRecipe } from '../src/cli/train-recipe.js';
import { isStagnant } from '../src/evolve/neat/species.js';

const { values, positionals } = parseArgs({ allowPositionals: true, options: { restart: { type: 'string', default: 'as-recipe' }, workers: { type: 'string', default: '1' } } });
const [name, seedArg, gensArg] = positionals;
if (!name || !seedArg || !gensArg) throw new Error('usage: stagnation-trace.mts RECIPE SEED GENERATIONS [--restart on|off|as-recipe] [--workers N]');
const base = readRecipe(name);
const restart = values.restart === 'as-recipe' ? base.restartImprovement : values.restart === 'on';
const recipe = parseRecipe({ ...base, restartImprovement: restart });
const workers = Number(values.workers);
const evaluator: Evaluator = workers === 1 ? new SerialEvaluator(await loadAmmoNode()) : createNodePool(workers);
const run = RecipeRun.create(recipe, Number(seedArg), readLeadFiles(recipe));
console.log(`# ${recipe.name} seed ${seedArg}, restartImprovement ${restart ? 'on' : 'off'}`);
console.log('generation,stage,best,species,not_stagnant_species,their_genomes,gens_since_best_ever');
try {
  while (!run.done && run.generation < Number(gensArg)) {
    const stage = run.stageName;
    const before = run.toCheckpoint().trainer.population; // its species hold the generation about to be told
    const events = await run.step(evaluator);
    const record = events.find((e) => e.kind === 'generation');
    const after = run.toCheckpoint().trainer.population;
    const p = after.params;
    // A species told this generation bred unless its record (as tell left it) says stagnant. At a stage
    // end with restartImprovement the records are already restarted here, so that line reads as all breeding.
    const told = new Map(after.species.map((s) => [s.id, s]));
    const breeding = before.species.filter((s) => {
      const t = told.get(s.id);
      return !t || !isStagnant(t, p);
    });
    const genomes = breeding.reduce((a, s) => a + s.members.length, 0);
    const best = record?.kind === 'generation' ? record.record.best.toFixed(3) : '';
    console.log([run.generation - 1, stage, best, before.species.length, breeding.length, genomes, after.gensSinceBestFitnessLastChanged].join(','));
  }
} finally {
  await evaluator.close();
}
