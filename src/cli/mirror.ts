/**
 * `arachne mirror IN --out OUT`: a genome file's mirror image (src/evolve/hyperneat/mirror.ts):
 * the same genome, run with left and right legs swapped, so a left turner turns right. The task
 * swaps turn_left and turn_right (others stay), a recorded lead is mirrored with it, so the
 * recorded evaluation is the mirror image of the original's, and that evaluation is run again to
 * record the file's own fitness (Bullet is not exactly symmetric, so it differs a little).
 * Mirroring a mirror gives the original controller back.
 */
import { parseArgs } from 'node:util';
import { basename } from 'node:path';
import { loadAmmoNode } from '../sim/load-ammo-node.js';
import { EvalContext } from '../evolve/train/eval-context.js';
import { fileRequest } from '../evolve/train/file-request.js';
import { validateGenomeFile, type GenomeFile } from '../evolve/files/genome-file.js';
import { readGenomeFile, writeGenomeFile } from './genome-io.js';
import { printHelp } from './args.js';

const HELP = `usage: arachne mirror IN --out OUT [--json]

Writes IN's mirror image to OUT: the same genome run with left and right legs swapped (roll and
heading inputs negated), so a left turner becomes a right turner. turn_left and turn_right swap;
the other tasks stay. A recorded lead is mirrored too, the recorded evaluation is run again, and
OUT records the fitness it measured. Mirroring OUT again gives IN's controller back.

options:
  --out OUT   the file to write (refused if it is IN)
  --json      one line of JSON: task, fitness, the original's fitness, mirror
  -h, --help  this text

example:
  npx arachne mirror public/genomes/arachne-turn-left-handover.json --out right.json
`;

const SWAP: Record<string, string> = { turn_left: 'turn_right', turn_right: 'turn_left' };
const swapTask = <T extends string>(task: T): T => (SWAP[task] ?? task) as T;

/** The mirrored file before its fitness is measured again (pure). */
export function mirroredFile(file: GenomeFile, from: string): GenomeFile {
  const flip = (c: GenomeFile['controller']): GenomeFile['controller'] => {
    const { mirror, ...rest } = c;
    return mirror ? rest : { ...rest, mirror: true };
  };
  const note = `Mirror image of ${from} (arachne mirror): left and right legs swapped.`;
  return validateGenomeFile({
    ...file,
    task: swapTask(file.task),
    controller: flip(file.controller),
    provenance: { ...file.provenance, notes: [note, file.provenance.notes].filter(Boolean).join(' ').slice(0, 2000) },
    ...(file.lead ? {
      lead: {
        ...file.lead, task: swapTask(file.lead.task), controller: flip(file.lead.controller),
        // The whole recorded drive stretch is mirrored: its chain before the lead too.
        ...(file.lead.before ? { before: file.lead.before.map((b) => ({ ...b, task: swapTask(b.task), controller: flip(b.controller) })) } : {}),
      },
    } : {}),
    // And the follower that took over after it (episode/handoff.ts).
    ...(file.handoff ? { handoff: { ...file.handoff, task: swapTask(file.handoff.task), controller: flip(file.handoff.controller) } } : {}),
  });
}

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  const { values, positionals } = parseArgs({
    args: argv,
    allowPositionals: true,
    options: { out: { type: 'string' }, json: { type: 'boolean', default: false }, help: { type: 'boolean', short: 'h', default: false } },
  });
  if (positionals.length !== 1) throw new Error('mirror: give one genome file (see arachne mirror --help)');
  if (!values.out) throw new Error('mirror: --out OUT is required');
  if (values.out === positionals[0]) throw new Error('mirror: --out must not be the input file');
  const original = readGenomeFile(positionals[0]);
  const file = mirroredFile(original, basename(positionals[0]));
  const ctx = new EvalContext(await loadAmmoNode());
  try {
    const r = ctx.evaluate(fileRequest(file, {}));
    if (r.error) throw new Error(`${positionals[0]}: the mirrored evaluation failed: ${r.error}`);
    const out: GenomeFile = { ...file, fitness: { ...file.fitness, value: r.fitness, terms: r.terms } };
    writeGenomeFile(values.out, validateGenomeFile(out));
    const summary = { task: out.task, fitness: r.fitness, original_fitness: original.fitness.value, mirror: out.controller.mirror === true, out: values.out };
    process.stdout.write(values.json ? JSON.stringify(summary) + '\n' : `${out.task}: fitness ${r.fitness.toFixed(3)} (the original ${original.task}: ${original.fitness.value.toFixed(3)}); wrote ${values.out}\n`);
    return 0;
  } finally {
    ctx.dispose();
  }
}
