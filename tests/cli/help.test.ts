/**
 * `arachne <command> --help` for every command main.ts lists: usage, options and an example on
 * stdout, exit 0, whatever else is (or is not) on the command line; `arachne help <command>` is the same.
 */
import { execFile } from 'node:child_process';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';

const BIN = new URL('../../bin/arachne.mjs', import.meta.url).pathname;

async function arachne(args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  try {
    const { stdout, stderr } = await promisify(execFile)(process.execPath, [BIN, ...args], { timeout: 60_000 });
    return { code: 0, stdout, stderr };
  } catch (err) {
    const e = err as { code?: number; stdout?: string; stderr?: string };
    return { code: e.code ?? -1, stdout: e.stdout ?? '', stderr: e.stderr ?? '' };
  }
}

/** The commands `arachne help` lists. */
async function commands(): Promise<string[]> {
  const r = await arachne(['help']);
  expect(r.code).toBe(0);
  const block = r.stdout.split('commands:\n')[1].split('\n\n')[0];
  return block.split('\n').map((l) => l.trim().split(/\s+/)[0]);
}

describe('arachne <command> --help', () => {
  it('prints each command\'s usage, options and an example, and exits 0', async () => {
    const names = await commands();
    expect(names).toEqual(expect.arrayContaining(['sim', 'bench', 'train', 'replay', 'rank', 'switch', 'drive', 'decode', 'import-multineat']));
    // Two at a time (two cores): each is a Node process with tsx.
    for (let i = 0; i < names.length; i += 2) {
      await Promise.all(names.slice(i, i + 2).map(async (name) => {
        const r = await arachne([name, '--help']);
        expect(r.code, `${name}: ${r.stderr}`).toBe(0);
        expect(r.stdout, name).toMatch(new RegExp(`^usage: arachne ${name}\\b`));
        expect(r.stdout, name).toMatch(/\noptions:\n[\s\S]*-h, --help[\s\S]*\nexample:\n\s+npx arachne /);
        expect(r.stdout, name).toContain(`npx arachne ${name} `);
      }));
    }
  });

  it('wins over missing or unknown options, and `arachne help CMD` is `arachne CMD --help`', async () => {
    const [bare, bad, viaHelp] = await Promise.all([
      arachne(['train', '--help']), arachne(['train', '--no-such-option', '-h']), arachne(['help', 'train']),
    ]);
    expect(bad.code).toBe(0);
    expect(bad.stdout).toBe(bare.stdout);
    expect(viaHelp.code).toBe(0);
    expect(viaHelp.stdout).toBe(bare.stdout);
    const unknown = await arachne(['toString']);
    expect(unknown.code).toBe(2);
    expect(unknown.stderr).toMatch(/unknown command "toString"/);
  });
});
