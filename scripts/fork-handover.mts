// Forks a run's evolved population into a handover-pool run (issue 9): each evaluation is first
// driven by one of the lead files, as a person switches on the page. The champion and records
// start afresh (the old scores were measured without handovers); the population, its species and
// innovations carry on, so evolution resumes from a diverse population instead of one init genome.
//   npx tsx scripts/fork-handover.mts SRC/checkpoint.json DST/checkpoint.json --lead A.json [--lead B.json ...]
//     [--lead-seconds LO,HI (1,15)] [--draws K] [--seconds S] [--kicks N,S] [--task T (same controller kind)]
//     [--sim K=V,... (physics overrides, e.g. insertionOrder=original,restNoise=0.01)]
//     [--mirror (evaluate the genomes' mirror images from now on: a left turner's population as right turners)]
//     [--before FILE ... [--before-count LO,HI (1,2)] [--before-seconds LO,HI (1,10)]: a chain of these controllers
//      drives before the lead, drawn per evaluation, as a person's earlier keys do (lead-config.ts LeadConfig.before)]
//     [--rest LO,HI (the rest pose holds LO-HI s after the lead, as a set's bridge via "rest" does; lead-config.ts LeadConfig.rest)]
//     [--handoff FILE ... [--handoff-seconds LO,HI (3,4)] [--handoff-weight W (0.5)] [--handoff-speed V (1)]: after each
//      evaluation one of these controllers takes over and the fitness is scaled by how far it gets (episode/handoff.ts);
//      --handoff-at LO,HI: it takes over that many seconds into the candidate's part, drawn per evaluation]
// SRC may be a plain or a recipe checkpoint; then `scripts/train-long.sh TASK SEED DST` resumes DST.
import { readFileSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { parseGenomeFile } from '../src/evolve/files/genome-file.js';
import { checkedLead } from '../src/evolve/train/lead-config.js';
import { checkedHandoff } from '../src/evolve/train/handoff-config.js';
import { controllerKind } from '../src/evolve/episode/controller-kinds.js';
import { isTaskName } from '../src/evolve/episode/task-registry.js';
import { validateSimParams } from '../src/sim/params.js';
import { withImprovementRestarted } from '../src/evolve/neat/index.js';

const { values, positionals } = parseArgs({
  allowPositionals: true,
  options: { lead: { type: 'string', multiple: true }, 'lead-seconds': { type: 'string', default: '1,15' }, draws: { type: 'string' }, seconds: { type: 'string' }, kicks: { type: 'string' }, task: { type: 'string' }, sim: { type: 'string' }, mirror: { type: 'boolean', default: false }, before: { type: 'string', multiple: true }, 'before-count': { type: 'string', default: '1,2' }, 'before-seconds': { type: 'string', default: '1,10' }, rest: { type: 'string' }, handoff: { type: 'string', multiple: true }, 'handoff-seconds': { type: 'string', default: '3,4' }, 'handoff-weight': { type: 'string', default: '0.5' }, 'handoff-speed': { type: 'string', default: '1' }, 'handoff-at': { type: 'string' } },
});
const [src, dst] = positionals;
if (!src || !dst || !values.lead?.length) throw new Error('usage: fork-handover.mts SRC DST --lead FILE [--lead FILE ...]');
const ck = JSON.parse(readFileSync(src, 'utf8'));
const t = ck.format === 'arachne-recipe-checkpoint' ? ck.trainer : ck;
const leads = values.lead.map((p) => ({ file: parseGenomeFile(readFileSync(p, 'utf8')), path: p }));
const pair = (s: string): [number, number] => { const [a, b] = s.split(',').map(Number); return [a, b ?? a]; };
const [lo, hi] = pair(values['lead-seconds']);
t.config.generations = Math.max(300, t.population.generation + 1);
if (values.draws) t.config.robust = { draws: Number(values.draws), aggregate: 'lowerHalfMean', racing: true, keep: 0.5 };
if (values.seconds) t.config.seconds = Number(values.seconds);
if (values.sim) {
  for (const kv of values.sim.split(',')) {
    const [k, raw] = kv.split('=');
    t.config.sim[k] = Number.isFinite(Number(raw)) ? Number(raw) : raw;
  }
  const checked = validateSimParams(t.config.sim);
  if (!checked.ok) throw new Error(`--sim: ${checked.errors.join('; ')}`);
}
if (values.task) {
  if (!isTaskName(values.task) || controllerKind(values.task) !== controllerKind(t.config.task)) throw new Error(`--task ${values.task}: not a task of the run's controller kind (${t.config.task})`);
  t.config.task = values.task;
}
if (values.mirror) t.config.mirror = !t.config.mirror;
if (values.kicks) { const [count, strength] = values.kicks.split(',').map(Number); t.config.kicks = { count, strength }; }
const before = values.before?.length
  ? { pool: values.before.map((p) => ({ file: parseGenomeFile(readFileSync(p, 'utf8')), path: p })), count: pair(values['before-count']), seconds: pair(values['before-seconds']) }
  : undefined;
t.config.lead = checkedLead({ file: leads[0].file, path: leads[0].path, seconds: [lo, hi], ...(leads.length > 1 ? { others: leads.slice(1) } : {}), ...(before ? { before } : {}), ...(values.rest ? { rest: pair(values.rest) } : {}) });
if (values.handoff?.length) {
  t.config.handoff = checkedHandoff({
    pool: values.handoff.map((p) => ({ file: parseGenomeFile(readFileSync(p, 'utf8')), path: p })),
    seconds: pair(values['handoff-seconds']), weight: Number(values['handoff-weight']), speed: Number(values['handoff-speed']),
    ...(values['handoff-at'] ? { at: pair(values['handoff-at']) } : {}),
  }, t.config.seconds);
}
t.records = [];
t.champion = null;
// The old scores were measured on other conditions: NEAT's stagnation counters start afresh too, or the
// population's best-ever from before the fork reads as 20 generations without progress and delta coding
// cuts the population to its two best species (it did so in session 8's first chain forks).
t.population = withImprovementRestarted(t.population);
writeFileSync(dst, JSON.stringify(t));
console.log(`forked ${src} at generation ${t.population.generation} into ${dst}: ${leads.length} leads, ${lo}-${hi} s${before ? `, after ${before.count.join('-')} of ${before.pool.length} for ${before.seconds.join('-')} s` : ''}${values.rest ? `, then the rest pose for ${values.rest} s` : ''}${values.handoff?.length ? `, then ${values.handoff.length} followers for ${values['handoff-seconds']} s (weight ${values['handoff-weight']}, speed ${values['handoff-speed']})` : ''}; config`, JSON.stringify({ ...t.config, lead: undefined, handoff: undefined, neat: undefined, substrate: undefined, initialGenome: undefined }));

