/**
 * `npx arachne <subcommand> [options]`: the headless entry point. Each
 * subcommand lives in its own module exporting run(argv) -> exit code, loaded
 * on demand so that `arachne sim` never pays for the evolution code.
 */
type Runner = (argv: string[]) => Promise<number>;

const COMMANDS: Record<string, { help: string; load: () => Promise<{ run: Runner }> }> = {
  sim: { help: 'run the standing pose headless and print its state', load: () => import('./sim.js') },
  bench: { help: 'physics (and --evolve) benchmarks against native Bullet and stock ammo', load: () => import('./bench.js') },
  train: { help: 'evolve a controller with HyperNEAT', load: () => import('./train.js') },
  replay: { help: 'run a genome file and print its fitness', load: () => import('./replay.js') },
  rank: { help: 'rank genomes by mean fitness over several seeds (robustness)', load: () => import('./rank.js') },
  switch: { help: "the paper's walk/stand control-strategy experiment", load: () => import('./switch.js') },
  drive: { help: 'play key schedules (fixed or random) on the page\'s controllers: falls, stalls, stop/start times, turn rates', load: () => import('./drive.js') },
  mirror: { help: "a genome file's mirror image (left and right legs swapped: a left turner turns right)", load: () => import('./mirror.js') },
  decode: { help: 'print the decoded substrate network of a genome file', load: () => import('./decode.js') },
  worker: { help: 'serve evaluation jobs from Redis (BullMQ) to `train --redis` runs on other machines', load: () => import('./worker.js') },
  'import-multineat': { help: "convert the original's MultiNEAT champions", load: () => import('./import-multineat.js') },
};

function usage(): string {
  const lines = Object.entries(COMMANDS).map(([name, c]) => `  ${name.padEnd(18)} ${c.help}`);
  return `usage: arachne <command> [options]\n\ncommands:\n${lines.join('\n')}\n\n` +
    '`arachne <command> --help` (or `arachne help <command>`) prints a command\'s usage, options and an example.\n';
}

async function main(argv: string[]): Promise<number> {
  const [first, ...more] = argv;
  // `arachne help CMD` is `arachne CMD --help`.
  const [name, ...rest] = first === 'help' && more[0] !== undefined && Object.hasOwn(COMMANDS, more[0]) ? [more[0], '--help'] : [first, ...more];
  if (!name || name === '--help' || name === '-h' || name === 'help') {
    process.stdout.write(usage());
    return name ? 0 : 2;
  }
  const command = Object.hasOwn(COMMANDS, name) ? COMMANDS[name] : undefined;
  if (!command) {
    process.stderr.write(`arachne: unknown command "${name}"\n\n${usage()}`);
    return 2;
  }
  let mod: { run: Runner };
  try {
    mod = await command.load();
  } catch (err) {
    process.stderr.write(`arachne ${name}: not available in this build (${(err as Error).message})\n`);
    return 2;
  }
  return mod.run(rest);
}

main(process.argv.slice(2)).then(
  (code) => { process.exitCode = code; },
  (err: unknown) => {
    process.stderr.write(`arachne: ${err instanceof Error ? err.message : String(err)}\n`);
    process.exitCode = 1;
  },
);
