import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import {
  GenomeFileError, createGenomeFile, parseGenomeFile, serializeGenomeFile, validateGenomeFile, type GenomeFile,
} from '../../../src/evolve/files/genome-file.js';
import { GENOME_LIMITS } from '../../../src/evolve/files/genome-schema.js';
import { parseMultiNeatGenome } from '../../../src/evolve/files/multineat.js';
import { readOriginal } from '../../fixtures/original.js';
import { walkSubstrate } from '../../../src/evolve/hyperneat/substrate.js';

const walkerGenome = () => parseMultiNeatGenome(readOriginal('WalkingChampion.genome')).genome;

function validFile(): GenomeFile {
  return createGenomeFile({
    task: 'walk',
    genome: walkerGenome(),
    substrate: walkSubstrate(),
    controller: { feedbackSlots: [4, 5, 6], oscillator: 'sincos' },
    params: { sim: { massPreset: 'original', motorGain: 1 }, neat: { populationSize: 150, activationProbs: { linear: 1 } } },
    fitness: { value: 3.25, terms: { forward: 4, lateral: -0.75 } },
    provenance: {
      seed: 7, generation: 12, arachneVersion: '0.1.0', wasmBuild: 'test', createdAt: '2026-01-02T03:04:05.000Z', source: 'arachne',
    },
  });
}

/** A mutable plain copy of a valid file, to break. */
const raw = (): any => JSON.parse(serializeGenomeFile(validFile()));

function rejects(input: string | unknown, path: string, message: RegExp): void {
  try {
    if (typeof input === 'string') parseGenomeFile(input);
    else validateGenomeFile(input);
  } catch (e) {
    expect(e).toBeInstanceOf(GenomeFileError);
    expect((e as GenomeFileError).path).toBe(path);
    expect((e as Error).message).toMatch(message);
    return;
  }
  throw new Error(`expected a GenomeFileError at ${path}`);
}

describe('genome file: round trip', () => {
  it('parse(serialize(file)) is the file, and serialize is stable', () => {
    const file = validFile();
    const text = serializeGenomeFile(file);
    const back = parseGenomeFile(text);
    expect(back).toEqual(file);
    expect(serializeGenomeFile(back)).toBe(text);
  });

  it('the shipped champions load and re-serialize byte for byte', () => {
    for (const name of ['original-walker', 'original-stander']) {
      const text = readFileSync(`public/genomes/${name}.json`, 'utf8');
      const file = parseGenomeFile(text);
      expect(file.provenance.source).toBe('multineat-import');
      expect(serializeGenomeFile(file)).toBe(text);
    }
  });
});

describe('genome file: malformed corpus', () => {
  it('truncated text', () => rejects(serializeGenomeFile(validFile()).slice(0, 700), '', /not valid JSON/));
  it('not an object', () => rejects('[1,2]', '', /expected a JSON object/));
  it('wrong format', () => rejects(JSON.stringify({ ...raw(), format: 'neataptic' }), 'format', /not an Arachne genome file/));
  it('newer version', () => {
    rejects(JSON.stringify({ ...raw(), version: 2 }), 'version', /genome file version 2 is newer than this Arachne supports \(1\)/);
  });
  it('version not a number', () => rejects(JSON.stringify({ ...raw(), version: '1' }), 'version', /expected 1/));

  it('wrong types name the field', () => {
    const a = raw(); a.task = 5;
    rejects(a, 'task', /unknown task/);
    const b = raw(); b.cppn.genome.nodes[0].id = '1';
    rejects(b, 'cppn.genome.nodes.0.id', /Expected number/);
    const c = raw(); c.substrate.links.inputHidden = 'yes';
    rejects(c, 'substrate.links.inputHidden', /Expected boolean/);
  });

  it('NaN-ish weights: strings, null, overflowing literals', () => {
    const a = raw(); a.cppn.genome.connections[3].weight = 'NaN';
    rejects(a, 'cppn.genome.connections.3.weight', /Expected number/);
    const b = raw(); b.cppn.genome.connections[3].weight = null;
    rejects(b, 'cppn.genome.connections.3.weight', /Expected number/);
    // JSON has no NaN or Infinity, but 1e999 parses to Infinity.
    const full = serializeGenomeFile(validFile());
    const at = full.lastIndexOf('"weight": 0.66016617'); // the genome's copy (the network comes first)
    const text = `${full.slice(0, at)}"weight": 1e999${full.slice(at + '"weight": 0.66016617'.length)}`;
    expect(text).toContain('1e999');
    rejects(text, 'cppn.genome.connections.3.weight', /finite/);
    const d = raw(); d.cppn.genome.connections[3].weight = 5e7;
    rejects(d, 'cppn.genome.connections.3.weight', /Invalid value/);
  });

  it('unknown activation names, in the genome and in the network', () => {
    const a = raw(); a.cppn.genome.nodes[9].activation = 'swish';
    rejects(a, 'cppn.genome.nodes.9.activation', /unknown activation name/);
    const b = raw(); b.cppn.network.nodes[8].squash = 'LOGISTIC';
    rejects(b, 'cppn.network.nodes.8.squash', /unknown activation \(squash\) name/);
  });

  it('__proto__ / constructor keys anywhere, without polluting anything', () => {
    const text = serializeGenomeFile(validFile()).replace('"sim": {', '"sim": {"__proto__": {"polluted": true},');
    rejects(text, 'params.sim.__proto__', /forbidden key "__proto__"/);
    expect(({} as Record<string, unknown>).polluted).toBeUndefined();
    const t2 = serializeGenomeFile(validFile()).replace('"fitness": {', '"fitness": {"constructor": 1,');
    rejects(t2, 'fitness.constructor', /forbidden key "constructor"/);
  });

  it('size limits: text, node and connection counts', () => {
    rejects(' '.repeat(GENOME_LIMITS.textChars + 1), '', /limit is/);
    const a = raw();
    const c = a.cppn.genome.connections[0];
    a.cppn.genome.connections = Array.from({ length: GENOME_LIMITS.connections + 1 }, (_, i) => ({ ...c, innovation: i }));
    rejects(a, 'cppn.genome.connections', /Invalid length/);
    const b = raw();
    b.cppn.network.nodes = Array.from({ length: GENOME_LIMITS.nodes + 1 }, () => b.cppn.network.nodes[0]);
    rejects(b, 'cppn.network.nodes', /Invalid length/);
  });

  it('unknown keys, bad fitness, bad timestamps, unknown tasks', () => {
    rejects({ ...raw(), extra: 1 }, 'extra', /Invalid key/);
    const a = raw(); a.fitness.value = -1;
    rejects(a, 'fitness.value', /Invalid value/);
    const b = raw(); b.provenance.createdAt = 'yesterday';
    rejects(b, 'provenance.createdAt', /ISO 8601/);
    const c = raw(); c.task = 'fly';
    rejects(c, 'task', /unknown task \(known: walk, stand, turn_left, turn_right, stand_after_walk, walk_after_stand, walk_steer, stop_after_walk\)/);
    const d = raw(); d.params.neat.deep = { a: { b: 1 } };
    rejects(d, 'params.neat.deep', /Invalid type/);
    const e = raw(); e.fitness.rules = 6;
    rejects(e, 'fitness.rules', /unknown task rules version \(known: 1, 2, 3, 4, 5\)/);
  });

  it('genome structure and network agreement', () => {
    const a = raw(); a.cppn.genome.connections[5].innovation = a.cppn.genome.connections[4].innovation;
    rejects(a, 'cppn.genome', /duplicate innovation/);
    const b = raw(); b.cppn.network.connections[2].weight += 1e-9;
    rejects(b, 'cppn.network', /disagrees with cppn.genome at connection \d+ \(weight\)/);
    const c = raw(); c.cppn.genome.nodes[10].activation = 'signed_step';
    rejects(c, 'cppn.network', /disagrees with cppn.genome at node id 73 \(activation\)/);
    const d = raw(); d.controller.feedbackSlots = [4, 4];
    rejects(d, 'controller.feedbackSlots', /'sincos' scheme feeds back slots \[4, 5, 6\], the file says \[4, 4\]/);
    const d2 = raw(); d2.controller.oscillator = 'constant';
    rejects(d2, 'controller.feedbackSlots', /'constant' scheme feeds back slots \[\]/);
    const e = raw(); e.cppn.network.nodes[3].bias = 0.5;
    rejects(e, 'cppn.network.nodes.3.bias', /bias must be 0/);
  });

  it('an optional lead (the controller that drove first) round-trips, and its genome is checked', () => {
    const f = validFile();
    const lead = {
      task: 'stand', genome: f.cppn.genome, substrate: f.substrate, controller: { feedbackSlots: [], oscillator: 'constant' as const },
      fitness: 1.5, provenance: f.provenance, path: 'public/genomes/original-stander.json', seconds: 3.25, secondsRange: [2, 5] as [number, number],
    };
    const withLead = { ...raw(), task: 'walk_after_stand', lead };
    const parsed = parseGenomeFile(JSON.stringify(withLead));
    expect(parsed.lead).toEqual(lead);
    expect(parseGenomeFile(serializeGenomeFile(parsed))).toEqual(parsed);
    const bad = JSON.parse(JSON.stringify(withLead)); bad.lead.genome.connections[1].innovation = bad.lead.genome.connections[0].innovation;
    rejects(bad, 'lead.genome', /duplicate innovation/);
    const range = JSON.parse(JSON.stringify(withLead)); range.lead.secondsRange = [5, 2];
    rejects(range, 'lead.secondsRange', /lo 5 > hi 2/);
  });
});
