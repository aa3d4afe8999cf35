#!/usr/bin/env node
// `npx arachne <subcommand>`: runs the TypeScript CLI in one Node process with
// tsx's loader (a dependency), so no build step stands between a clone and the
// command line. This launcher ignores Ctrl-C itself: the CLI gets the signal
// once (from the terminal's process group) and decides how to stop.
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const loader = import.meta.resolve('tsx');
const main = fileURLToPath(new URL('../src/cli/main.ts', import.meta.url));
const child = spawn(process.execPath, ['--import', loader, main, ...process.argv.slice(2)], { stdio: 'inherit' });
process.on('SIGINT', () => {});
process.on('SIGTERM', () => child.kill('SIGTERM'));
child.on('exit', (code, signal) => process.exit(code ?? (signal ? 128 + 2 : 1)));
