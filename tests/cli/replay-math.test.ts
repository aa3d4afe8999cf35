/**
 * The math rule (src/core/det-math.ts) travels with the genome file, as the task rules do: a file
 * from before the rule (no fitness.math) was measured with Node's Math and replays with it to its
 * recorded fitness; a new champion records 'portable' and replays to its fitness under it; replay
 * --math picks another rule; requests and files name only known rules.
 */
import { mkdtempSync, readFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run as trainRun } from '../../src/cli/train.js';
import { run as replayRun } from '../../src/cli/replay.js';
import { fileMathRule, parseGenomeFile, GenomeFileError } from '../../src/evolve/files/genome-file.js';
import { PROTOCOL_VERSION, parseToWorker } from '../../src/workers/protocol.js';

const replayJson = async (args: string[]) => JSON.parse(await captured(() => replayRun([...args, '--json'])));

describe('the math rule in genome files', () => {
  it('a file from before the rule replays with Node\'s Math to its record; --math portable moves only the last bits', async () => {
    const path = 'public/genomes/arachne-turn-left.json';
    const file = parseGenomeFile(readFileSync(path, 'utf8'));
    expect(file.fitness.math).toBeUndefined();
    expect(fileMathRule(file)).toBe('native');
    const own = await replayJson([path]);
    expect(own.math).toBe('native');
    expect(own.fitness).toBe(file.fitness.value);
    const portable = await replayJson([path, '--math', 'portable']);
    expect(portable.math).toBe('portable');
    // Measured: the same trajectory to the bit; the heading credit, a sum of atan2s over the 30 s,
    // differs in the last bits (stdlib's atan2 rounds otherwise than V8's for ~25 % of arguments).
    expect(portable.hash).toBe(own.hash);
    expect(portable.fitness).not.toBe(own.fitness);
    expect(Math.abs(portable.fitness - own.fitness)).toBeLessThan(1e-12 * own.fitness);
    expect((await replayJson([path, '--seconds', '1', '--math', 'current'])).math).toBe('portable');
    await expect(replayRun([path, '--math', 'fast'])).rejects.toThrow(/--math must be current or one of native, portable/);
  });

  it('a new champion records the portable rule and replays to its fitness under it', async () => {
    const out = join(mkdtempSync(join(tmpdir(), 'arachne-math-')), 'run');
    await captured(() => trainRun(['--task', 'turn_left', '--population', '4', '--generations', '1', '--seconds', '0.5', '--workers', '1', '--quiet', '--out', out]));
    const champ = parseGenomeFile(readFileSync(join(out, 'champion.json'), 'utf8'));
    expect(champ.fitness.math).toBe('portable');
    const r = await replayJson([join(out, 'champion.json')]);
    expect(r.math).toBe('portable');
    expect(r.fitness).toBe(champ.fitness.value);
  });

  it('files and evaluation requests name only known rules', () => {
    const file = JSON.parse(readFileSync('public/genomes/arachne-walker.json', 'utf8'));
    expect(parseGenomeFile(JSON.stringify({ ...file, fitness: { ...file.fitness, math: 'portable' } })).fitness.math).toBe('portable');
    let error: unknown;
    try { parseGenomeFile(JSON.stringify({ ...file, fitness: { ...file.fitness, math: 'fast' } })); } catch (e) { error = e; }
    expect(error).toBeInstanceOf(GenomeFileError);
    expect((error as GenomeFileError).path).toBe('fitness.math');
    const request = {
      index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
      task: 'walk', sim: {}, seconds: 1, seed: 1,
    };
    const msg = (math: unknown) => ({ v: PROTOCOL_VERSION, type: 'evaluate', job: 0, request: { ...request, math } });
    const parsed = parseToWorker(msg('native'));
    expect(parsed.type === 'evaluate' && parsed.request.math).toBe('native');
    expect(() => parseToWorker(msg('fast'))).toThrow(/bad message to worker/);
  });
});
