/** `arachne mirror`, in-process with real Bullet: the mirrored file replays to the fitness it records, and mirroring it again gives the original controller. */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { mirroredFile, run } from '../../src/cli/mirror.js';
import { parseGenomeFile } from '../../src/evolve/files/genome-file.js';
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

  it('mirrors a recorded chain before the lead with it, and twice gives the chain back', () => {
    const left = parseGenomeFile(readFileSync(IN, 'utf8'));
    const step = { task: 'turn_right', genome: left.cppn.genome, substrate: left.substrate, controller: left.controller, seconds: 1.5 };
    const chained = parseGenomeFile(JSON.stringify({ ...left, lead: { ...left.lead, before: [step, { ...step, task: 'walk' }] } }));
    const m = mirroredFile(chained, IN);
    expect(m.lead!.before!.map((b) => b.task)).toEqual(['turn_left', 'walk']);
    expect(m.lead!.before!.every((b) => b.controller.mirror === true)).toBe(true);
    expect(mirroredFile(m, 'm').lead!.before).toEqual(chained.lead!.before);
  });

  it('mirrors a recorded handoff follower with it, and twice gives it back', () => {
    const left = parseGenomeFile(readFileSync(IN, 'utf8'));
    const handoff = { task: 'walk', genome: left.cppn.genome, substrate: left.substrate, controller: left.controller, seconds: 3, secondsRange: [3, 4], weight: 0.5, speed: 1 };
    const handed = parseGenomeFile(JSON.stringify({ ...left, handoff }));
    const m = mirroredFile(handed, IN);
    expect(m.handoff!.controller.mirror).toBe(true);
    expect(m.handoff!.task).toBe('walk');
    expect(mirroredFile(m, 'm').handoff).toEqual(handed.handoff);
  });

  it('refuses what it cannot do, clearly', async () => {
    await expect(run([])).rejects.toThrow(/give one genome file/);
    await expect(run([IN])).rejects.toThrow(/--out OUT is required/);
    await expect(run([IN, '--out', IN])).rejects.toThrow(/must not be the input/);
  });
});
