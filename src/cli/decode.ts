/**
 * `arachne decode FILE [--json] [--input v1,...,v56]`
 *
 * Decodes a genome file's CPPN into its substrate network and prints every link as
 * [source, target, weight] in MultiNEAT numbering ([0..55 inputs][56..111 outputs][112..167
 * hidden]), in MultiNEAT's order. With --input, also the 56 outputs after one control tick
 * (Flush, the inputs, 8 passes) for those inputs. Without --json, a short summary.
 */
import { readFileSync } from 'node:fs';
import { parseArgs } from 'node:util';
import { printHelp } from './args.js';
import { decode, type DecodeStats } from '../evolve/hyperneat/decoder.js';
import { parseGenomeFile } from '../evolve/files/genome-file.js';
import type { CppnGenome } from '../evolve/genome/genome-types.js';
import { OUTPUT_OFFSET, SLOT_COUNT, SLOT_NAMES } from '../evolve/hyperneat/substrate.js';

const USAGE = 'usage: arachne decode FILE [--json] [--input=v1,...,v56]\n'
  + '  (write --input=... when the first value is negative)\n';

const HELP = `${USAGE}
Decodes a genome file's CPPN into its substrate network (the paper's three 7 x 8 grids) and prints a
summary: queries, links per layer pair, the smallest |CPPN link output| that made a link.

options:
  --json             one line of JSON: every link as [source, target, weight] in MultiNEAT's numbering
                     ([0..55] inputs, [56..111] outputs, [112..167] hidden) and order
  --input=V1,...     also the 56 outputs after one control tick (flush, these 56 inputs, 8 passes)
  -h, --help         this text

example:
  npx arachne decode public/genomes/original-walker.json --json
`;

function parseInputs(text: string): number[] {
  const parts = text.split(',').map((s) => s.trim());
  if (parts.length !== SLOT_COUNT) throw new Error(`--input needs ${SLOT_COUNT} comma-separated numbers, got ${parts.length}`);
  return parts.map((p, i) => {
    const x = p === '' ? NaN : Number(p);
    if (!Number.isFinite(x)) throw new Error(`--input value ${i} ("${p}") is not a finite number`);
    return x;
  });
}

const layer = (n: number): string => (n < OUTPUT_OFFSET ? 'input' : n < 2 * SLOT_COUNT ? 'output' : 'hidden');

export async function run(argv: string[]): Promise<number> {
  if (printHelp(argv, HELP)) return 0;
  let args;
  try {
    args = parseArgs({
      args: argv,
      allowPositionals: true,
      options: { json: { type: 'boolean' }, input: { type: 'string' }, help: { type: 'boolean', short: 'h' } },
    });
  } catch (err) {
    process.stderr.write(`arachne decode: ${(err as Error).message}\n${USAGE}`);
    return 2;
  }
  const { values, positionals } = args;
  if (values.help) {
    process.stdout.write(HELP);
    return 0;
  }
  if (positionals.length !== 1) {
    process.stderr.write(`arachne decode: need exactly one genome FILE\n${USAGE}`);
    return 2;
  }
  try {
    const inputs = values.input === undefined ? null : parseInputs(values.input);
    const file = parseGenomeFile(readFileSync(positionals[0], 'utf8'));
    const stats: DecodeStats = { queries: 0, links: 0, minMargin: 0 };
    const net = decode(file.cppn.genome as CppnGenome, file.substrate, stats);
    let outputs: number[] | null = null;
    if (inputs) {
      const out = new Float64Array(SLOT_COUNT);
      net.tick(inputs, out);
      outputs = Array.from(out);
    }
    if (values.json) {
      const result = {
        task: file.task,
        substrate: file.substrate,
        queries: stats.queries,
        linkCount: net.linkCount,
        minMargin: stats.minMargin,
        links: net.links(),
        ...(outputs ? { inputs, outputs } : {}),
      };
      process.stdout.write(`${JSON.stringify(result)}\n`);
      return 0;
    }
    const blocks = new Map<string, number>();
    for (const [s, t] of net.links()) blocks.set(`${layer(s)}->${layer(t)}`, (blocks.get(`${layer(s)}->${layer(t)}`) ?? 0) + 1);
    const lines = [
      `${positionals[0]}: task ${file.task}, ${stats.queries} queries, ${net.linkCount} links, min |link output| ${stats.minMargin.toFixed(6)}`,
      ...[...blocks].map(([k, n]) => `  ${k.padEnd(16)} ${n}`),
    ];
    if (outputs) lines.push('outputs after one tick:', ...outputs.map((o, i) => `  ${String(i).padStart(2)} ${SLOT_NAMES[i].padEnd(14)} ${o.toFixed(6)}`));
    process.stdout.write(`${lines.join('\n')}\n`);
    return 0;
  } catch (err) {
    process.stderr.write(`arachne decode: ${(err as Error).message}\n`);
    return 1;
  }
}
