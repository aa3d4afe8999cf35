/**
 * `arachne import-multineat GENOME --substrate SUBSTRATE --task walk|stand --out FILE`
 *
 * Converts one of the original's MultiNEAT champions (.genome + .substrate) into an Arachne
 * genome file, with the original's controller wiring (walk: feedback slots 4-6 and the sin/cos
 * oscillator; stand: constant 1s, no feedback) and its simulation settings (the code's masses,
 * motor gain 1). The decode is run once as a check, and its facts are printed.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { printHelp } from './args.js';
import { decode, type DecodeStats } from '../evolve/hyperneat/decoder.js';
import { createGenomeFile, serializeGenomeFile } from '../evolve/files/genome-file.js';
import { parseMultiNeatGenome, parseMultiNeatSubstrate } from '../evolve/files/multineat.js';
import { withoutNewParams } from '../evolve/neat/params.js';
import { controllerKind, feedbackSlotsFor, oscillatorForTask } from '../evolve/episode/controller-kinds.js';
import { ORIGINAL_SIM_PARAMS } from '../sim/params.js';
import { ARACHNE_VERSION } from '../core/version.js';

const USAGE = 'usage: arachne import-multineat GENOME --substrate SUBSTRATE --task walk|stand --out FILE\n'
  + '         [--generation N] [--created-at ISO-TIMESTAMP]\n';

const HELP = `${USAGE}
Converts one of the original's MultiNEAT champions (.genome + .substrate) into an Arachne genome
file, with the original's controller wiring (walk: feedback slots 4-6 and the sin/cos oscillator;
stand: constant inputs, no feedback) and physics (the code's masses, motor gain 1, its insertion
order; the walker without fall termination). The decode is run once as a check.

options:
  --substrate FILE        the champion's MultiNEAT .substrate file (required)
  --task walk|stand       which controller it is (required)
  --out FILE              the genome file to write (required)
  --generation N          the generation to record in provenance (default: none)
  --created-at TIMESTAMP  provenance.createdAt (default: now; fixed, the output is reproducible)
  -h, --help              this text

example:
  npx arachne import-multineat tests/fixtures/original/WalkingChampion.genome \\
    --substrate tests/fixtures/original/WalkingChampion.substrate --task walk --out walker.json
`;

/** The original's I/O wiring (original-implementation.md section 3): the kind's 'paper' scheme. */
function originalController(task: 'walk' | 'stand') {
  const oscillator = oscillatorForTask(task, 'paper');
  return { feedbackSlots: feedbackSlotsFor(oscillator), oscillator };
}

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  let args;
  try {
    args = parseArgs({
      args: argv,
      allowPositionals: true,
      options: {
        substrate: { type: 'string' },
        task: { type: 'string' },
        out: { type: 'string' },
        generation: { type: 'string' },
        'created-at': { type: 'string' },
        help: { type: 'boolean', short: 'h' },
      },
    });
  } catch (err) {
    process.stderr.write(`arachne import-multineat: ${(err as Error).message}\n${USAGE}`);
    return 2;
  }
  const { values, positionals } = args;
  if (values.help) {
    process.stdout.write(HELP);
    return 0;
  }
  const task = values.task;
  if (positionals.length !== 1 || !values.substrate || !values.out || (task !== 'walk' && task !== 'stand')) {
    process.stderr.write(`arachne import-multineat: need one GENOME, --substrate, --out and --task walk|stand\n${USAGE}`);
    return 2;
  }
  const generation = values.generation === undefined ? null : Number(values.generation);
  if (generation !== null && !(Number.isInteger(generation) && generation >= 0)) {
    process.stderr.write(`arachne import-multineat: --generation must be an integer >= 0\n`);
    return 2;
  }
  try {
    const genomePath = positionals[0];
    const { id, genome } = parseMultiNeatGenome(readFileSync(genomePath, 'utf8'));
    const substrate = parseMultiNeatSubstrate(readFileSync(values.substrate, 'utf8'));
    const expected = controllerKind(task).substrate();
    if (substrate.maxWeight !== expected.maxWeight || substrate.hiddenActivation !== expected.hiddenActivation) {
      process.stderr.write(`arachne import-multineat: note: this substrate (max weight ${substrate.maxWeight}, ${substrate.hiddenActivation}) `
        + `differs from the original ${task} champion's; the file's values are kept\n`);
    }
    const stats: DecodeStats = { queries: 0, links: 0, minMargin: 0 };
    decode(genome, substrate, stats);
    const file = createGenomeFile({
      task,
      genome,
      substrate,
      controller: originalController(task),
      // The original's physics and insertion order; its walking champion (Walking08) had no fall check.
      params: { sim: { ...ORIGINAL_SIM_PARAMS, ...(task === 'walk' ? { fallRule: 'never' as const } : {}) }, neat: withoutNewParams(controllerKind(task).neat) },
      fitness: { value: 0, terms: {} },
      provenance: {
        seed: null,
        generation,
        arachneVersion: ARACHNE_VERSION,
        wasmBuild: 'none (imported, not evaluated)',
        createdAt: values['created-at'] ?? new Date().toISOString(),
        source: 'multineat-import',
        multineatGenomeId: id,
        notes: `Imported from ${basename(genomePath)} and ${basename(values.substrate)} (MultiNEAT b1aa1e7 format). `
          + 'The original repository kept no fitness values, so fitness is 0 (not evaluated by Arachne). '
          + 'params.neat is the Arachne preset of the original experiment, not the champion population\'s saved parameters.',
      },
    });
    writeFileSync(values.out, serializeGenomeFile(file));
    process.stdout.write(`${values.out}: ${task}, MultiNEAT genome ${id}, CPPN ${genome.nodes.length} nodes / `
      + `${genome.connections.length} links; substrate ${stats.links} links from ${stats.queries} queries, `
      + `min |link output| ${stats.minMargin.toFixed(6)}\n`);
    return 0;
  } catch (err) {
    process.stderr.write(`arachne import-multineat: ${(err as Error).message}\n`);
    return 1;
  }
}

function basename(path: string): string {
  return path.split(/[\\/]/).pop() ?? path;
}
