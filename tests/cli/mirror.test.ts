/** `arachne mirror`, in-process with real Bullet: the mirrored file replays to the fitness it records, and mirroring it again gives the original controller. */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run } from '../../src/cli/mirror.js';
import { run as replay } from '../../src/cli/replay.js';

const IN = 'public/genomes/arachne-turn-left-handover.json';

describe('arachne mirror', () => {
  it('writes a right turner that replays to its recorded fitness; mirrored back it is the left turner', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'arachne-mirror-'));
    const out = join(dir, 'right.json');
    const summary = JSON.parse((await captured(() => run([IN, '--out', out, '--json']))).trim());
    expect(summary).toMatchObject({ task: 'turn_right', mirror: true });
    const file = JSON.parse(readFileSync(out, 'utf8'));
    expect(file.controller.mirror).toBe(true);
    expect(file.lead.controller.mirror).toBe(true);
    expect(file.fitness.value).toBe(summary.fitness);
    const replayed = JSON.parse((await captured(() => replay([out, '--json']))).trim().split('\n').pop()!);
    expect(replayed.fitness).toBe(file.fitness.value);
    expect(replayed.task).toBe('turn_right');

    const back = join(dir, 'left.json');
    await captured(() => run([out, '--out', back, '--json']));
    const original = JSON.parse(readFileSync(IN, 'utf8'));
    const again = JSON.parse(readFileSync(back, 'utf8'));
    expect(again.task).toBe('turn_left');
    expect(again.controller).toEqual(original.controller);
    expect(again.lead.controller).toEqual(original.lead.controller);
    expect(again.cppn.genome).toEqual(original.cppn.genome);
    expect(again.fitness.value).toBe(original.fitness.value); // the same evaluation as the original's
  });

  it('refuses what it cannot do, clearly', async () => {
    await expect(run([])).rejects.toThrow(/give one genome file/);
    await expect(run([IN])).rejects.toThrow(/--out OUT is required/);
    await expect(run([IN, '--out', IN])).rejects.toThrow(/must not be the input/);
  });
});
