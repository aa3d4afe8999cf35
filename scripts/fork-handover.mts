// Forks a run's population into a handover-pool run (issue 9): the walker meets the stander and both
// turners as leads. Usage: npx tsx scripts/fork-handover.mts SRC/checkpoint.json DST/checkpoint.json
// (the champion and records start afresh: the old scores were measured without handovers).
import { readFileSync, writeFileSync } from 'node:fs';
import { parseGenomeFile } from '../src/evolve/genome-file.js';
const [src, dst] = process.argv.slice(2);
const ck = JSON.parse(readFileSync(src, 'utf8'));
const t = ck.format === 'arachne-recipe-checkpoint' ? ck.trainer : ck;
const read = (p: string) => ({ file: parseGenomeFile(readFileSync(p, 'utf8')), path: p });
const [stand, left, right] = ['public/genomes/arachne-stander.json', 'public/genomes/arachne-turn-left-rhythm.json', 'public/genomes/arachne-turn-right-rhythm.json'].map(read);
t.config.generations = 300;
t.config.robust = { draws: 6, aggregate: 'lowerHalfMean', racing: true, keep: 0.5 };
t.config.lead = { file: stand.file, path: stand.path, seconds: [1, 15], others: [left, right] };
t.records = [];
t.champion = null;
writeFileSync(dst, JSON.stringify(t));
console.log('forked generation', t.population.generation, 'config', JSON.stringify({ ...t.config, lead: '3 leads', neat: '...', substrate: '...' }));
