/**
 * fileRequest (src/evolve/file-request.ts): a genome file's evaluation request is what the file
 * records unless an override says otherwise, and a lead-in's seconds are the recorded ones only
 * for the recorded seed. Requests only (no physics): that they replay to the recorded fitness is
 * tests/sim/paper-mode.test.ts and tests/cli/replay*.test.ts.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { parseGenomeFile, recordedEvaluation, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { fileRequest } from '../../../src/evolve/train/file-request.js';
import { DEFAULT_LEAD_SECONDS, drawLeadSeconds } from '../../../src/evolve/episode/lead.js';
import { JSON_ORDER_TRAINING_SIM_PARAMS, validateSimParams } from '../../../src/sim/params.js';

const load = (name: string): GenomeFile => parseGenomeFile(readFileSync(`public/genomes/${name}`, 'utf8'));

describe('fileRequest', () => {
  it('is the recorded evaluation by default', () => {
    const file = load('arachne-walker.json');
    const rec = recordedEvaluation(file);
    const sim = validateSimParams(file.params.sim);
    if (!sim.ok) throw new Error(sim.errors.join('; '));
    expect(fileRequest(file)).toEqual({
      index: 0, genome: file.cppn.genome, substrate: file.substrate, oscillator: file.controller.oscillator,
      task: file.task, sim: sim.params, seconds: rec.seconds, seed: rec.seed, rules: rec.rules, math: rec.math,
      stallSeconds: rec.stallSeconds,
    });
  });

  it('applies each override, and none leaks into the file', () => {
    const file = load('arachne-walker.json');
    const before = JSON.stringify(file);
    const req = fileRequest(file, {
      index: 3, task: 'stand', seconds: 2, seed: 9, rules: 1, math: 'portable', stallSeconds: 0,
      kicks: { count: 2, strength: 0.3 }, sim: { restNoise: 0.02 },
    });
    expect(req).toMatchObject({ index: 3, task: 'stand', seconds: 2, seed: 9, rules: 1, math: 'portable', kicks: { count: 2, strength: 0.3 } });
    expect(req.stallSeconds).toBeUndefined(); // 0: no stall stop
    expect(req.sim.restNoise).toBe(0.02);
    expect(req.sim.maxMotorVelocity).toBe(file.params.sim.maxMotorVelocity);
    expect(JSON.stringify(file)).toBe(before);
  });

  it('physics replace the file\'s before sim overrides go on top', () => {
    const file = load('original-walker.json');
    const req = fileRequest(file, { physics: JSON_ORDER_TRAINING_SIM_PARAMS, sim: { motorGain: 3 } });
    const want = validateSimParams({ ...JSON_ORDER_TRAINING_SIM_PARAMS, motorGain: 3 });
    if (!want.ok) throw new Error(want.errors.join('; '));
    expect(req.sim).toEqual(want.params);
  });

  it('the recorded lead-in for the recorded seed; for another seed, drawn from it in the recorded range', () => {
    const file = load('arachne-stander-robust.json');
    const lead = file.lead!;
    expect(fileRequest(file).lead).toEqual({ genome: lead.genome, substrate: lead.substrate, oscillator: lead.controller.oscillator, seconds: lead.seconds });
    expect(fileRequest(file, { seed: 9 }).lead!.seconds).toBe(drawLeadSeconds(9, lead.secondsRange));
    expect(fileRequest(file, { seed: 9, leadSeconds: 1.5 }).lead!.seconds).toBe(1.5);
    expect(fileRequest(file, { lead: null }).lead).toBeUndefined();
  });

  it('another lead controller; without a recorded lead its seconds are drawn from the default range', () => {
    const file = load('arachne-stander.json');
    const walker = load('arachne-walker.json');
    const req = fileRequest(file, { lead: walker });
    expect(req.lead!.genome).toEqual(walker.cppn.genome);
    expect(req.lead!.seconds).toBe(drawLeadSeconds(recordedEvaluation(file).seed, DEFAULT_LEAD_SECONDS));
    expect(() => fileRequest(file, { leadSeconds: 2 })).toThrow(/no lead/);
  });

  it('refuses physics that do not validate, naming them', () => {
    expect(() => fileRequest(load('arachne-walker.json'), { sim: { restNoise: 9 } })).toThrow(/sim\.restNoise: 9 outside/);
  });
});
