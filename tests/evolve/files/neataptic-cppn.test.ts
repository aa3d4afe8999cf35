import neataptic from 'neataptic';
import { describe, expect, it } from 'vitest';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import type { CppnGenome } from '../../../src/evolve/genome/genome-types.js';
import { parseMultiNeatGenome } from '../../../src/evolve/files/multineat.js';
import { readOriginal } from '../../fixtures/original.js';
import {
  SQUASH_NAMES, cppnToNetwork, cppnToNetworkJson, innovationDataOf, networkToCppn,
} from '../../../src/evolve/files/neataptic-cppn.js';

const walker = (): CppnGenome => parseMultiNeatGenome(readOriginal('WalkingChampion.genome')).genome;

describe('neataptic bridge', () => {
  it('round-trips the walking champion through a neataptic Network exactly', () => {
    const g = walker();
    const net = cppnToNetwork(g);
    expect(net.nodes.length).toBe(17);
    expect(net.nodes[6].type).toBe('input');
    expect(net.nodes.slice(-2).every((n) => n.type === 'output')).toBe(true);
    // Through neataptic's own serialisation as well, not only our JSON.
    const back = networkToCppn(neataptic.Network.fromJSON(net.toJSON()), innovationDataOf(g));
    expect(back).toEqual(g);
  });

  it('keeps slopes, so the round-tripped CPPN computes the same outputs', () => {
    const g = walker();
    const back = networkToCppn(cppnToNetworkJson(g), innovationDataOf(g));
    const a = new Float64Array(2);
    const b = new Float64Array(2);
    const q = [0.42, -0.66, -1, -0.14, 0.33, 0, 1];
    new CompiledCppn(g).query(q, a);
    new CompiledCppn(back).query(q, b);
    expect(Array.from(b)).toEqual(Array.from(a));
    expect(back.nodes.find((n) => n.id === 73)?.slope).toBe(g.nodes.find((n) => n.id === 73)?.slope);
  });

  it('saves squashes under stable names that load back to functions', () => {
    const json = cppnToNetwork(walker()).toJSON();
    const names = new Set(json.nodes.map((n) => n.squash));
    expect([...names].every((s) => /^ARACHNE_[A-Z_]+$/.test(s))).toBe(true);
    expect(names.has(SQUASH_NAMES.signed_sine)).toBe(true);
    const loaded = neataptic.Network.fromJSON(json);
    expect(typeof loaded.nodes[7].squash).toBe('function');
    expect(loaded.nodes[7].squash.name).toBe(json.nodes[7].squash);
    expect(neataptic.methods.activation.ARACHNE_SIGNED_GAUSS(0)).toBe(1);
  });

  it('carries disabled genes and zero-weight self-loops in the innovation data', () => {
    const g = walker();
    g.connections[3].enabled = false;
    g.connections.push({ innovation: 9999, from: 73, to: 73, weight: 0, enabled: true, recurrent: true });
    const net = cppnToNetwork(g);
    expect(networkToCppn(net, innovationDataOf(g))).toEqual(g);
  });

  it('rejects unknown squash names, gates and connections without innovation numbers', () => {
    const g = walker();
    const data = innovationDataOf(g);
    const json = cppnToNetworkJson(g);
    expect(() => networkToCppn({ ...json, nodes: json.nodes.map((n, i) => (i === 8 ? { ...n, squash: 'LOGISTIC' } : n)) }, data)).toThrow(/unknown squash "LOGISTIC"/);
    expect(() => networkToCppn({ ...json, connections: [...json.connections, { weight: 1, from: 0, to: 16, gater: 3 }] }, data)).toThrow(/gated/);
    expect(() => networkToCppn({ ...json, connections: [...json.connections, { weight: 1, from: 4, to: 16, gater: null }] }, data)).toThrow(/5>9 has no innovation number/);
    expect(() => networkToCppn({ ...json, connections: [...json.connections, { weight: 1, from: 5, to: 16, gater: null }] }, data)).toThrow(/duplicate network connection 6>9/);
  });
});
