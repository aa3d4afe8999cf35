/**
 * The 'rhythm' IO scheme's evolved joint rhythm (src/evolve/rhythm.ts), pinned against expectations
 * computed here from the substrate's published coordinates and the formula in rhythm.ts's header,
 * not from the module's own helpers: a hand-built linear CPPN makes every query's output known.
 */
import { beforeAll, describe, expect, it } from 'vitest';
import { CompiledCppn } from '../../../src/evolve/genome/cppn.js';
import { RhythmPhenome, decodeRhythm } from '../../../src/evolve/hyperneat/rhythm.js';
import type { CppnGenome, NodeGene } from '../../../src/evolve/genome/genome-types.js';
import type { Phenome } from '../../../src/evolve/episode/control-loop.js';
import { ControlLoop } from '../../../src/evolve/episode/control-loop.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import { loadAmmoNode } from '../../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../../src/sim/ammo-types.js';
import { SpiderWorld } from '../../../src/sim/world.js';
import { walkSubstrate } from '../../../src/evolve/hyperneat/substrate.js';

let ammo: AmmoModule;
beforeAll(async () => { ammo = await loadAmmoNode(); });

const node = (id: number, kind: NodeGene['kind']): NodeGene => ({ id, kind, activation: 'linear', slope: 1, shift: 0, splitY: 0 });
/** out0 = 0.3 x1 + 0.1 z1, out1 = 0.5 y1 (inputs x1 y1 z1 x2 y2 z2, bias). */
function linearCppn(): CppnGenome {
  const nodes = [1, 2, 3, 4, 5, 6].map((i) => node(i, 'input'));
  nodes.push(node(7, 'bias'), node(8, 'output'), node(9, 'output'));
  const conn = (innovation: number, from: number, to: number, weight: number) => ({ innovation, from, to, weight, enabled: true, recurrent: false });
  return { nodes, connections: [conn(1, 1, 8, 0.3), conn(2, 3, 8, 0.1), conn(3, 2, 9, 0.5)] };
}

// The substrate's layout as documented in substrate.ts: columns L1..R4, joint rows femur, patella, tarsus, tibia, trochanter.
const X = [-1, -0.71, -0.42, -0.14, 1, 0.71, 0.42, 0.14];
const JOINT_ROW_Y = [-0.66, -0.33, 0.33, 0, -1];
const expected = Array.from({ length: 40 }, (_, j) => {
  const x = X[j % 8];
  const y = JOINT_ROW_Y[Math.floor(j / 8)];
  const out0 = 0.3 * x + 0.1 * 2; // the pattern-generator layer sits at z = 2
  return { amplitude: 0.1 + 0.4 * Math.min(1, Math.abs(out0)), phase: Math.PI * 0.5 * y };
});

describe('joint rhythm', () => {
  it('queries amplitude and phase at each joint output position', () => {
    const r = decodeRhythm(new CompiledCppn(linearCppn()));
    for (let j = 0; j < 40; j++) {
      expect(r.amplitude[j]).toBeCloseTo(expected[j].amplitude, 12);
      expect(r.phase[j]).toBeCloseTo(expected[j].phase, 12);
    }
  });

  it('adds amplitude x sin(2 pi 1.2 Hz t + phase) to the network, t the original control clock, clamped to [-1, 1]', () => {
    const world = new SpiderWorld(ammo, {});
    try {
      world.reset(0);
      world.prepare();
      const base = 0.7; // inner network output on every slot: sums above 1 must clamp
      const inner: Phenome = { tick: (_i, o) => o.fill(base) };
      const phenome = new RhythmPhenome(inner, decodeRhythm(new CompiledCppn(linearCppn())));
      const loop = new ControlLoop();
      for (let tick = 0; tick < 90; tick++) {
        const t = (world.controlTicks + 2) / 60; // the original's clock: 2/60 s at the first control tick
        loop.tick(world, phenome, 'rhythm');
        for (let j = 0; j < 40; j++) {
          const want = Math.max(-1, Math.min(1, base + expected[j].amplitude * Math.sin(2 * Math.PI * 1.2 * t + expected[j].phase)));
          expect(loop.outputs[16 + j]).toBeCloseTo(want, 12);
        }
      }
    } finally {
      world.dispose();
    }
  });

  it("buildPhenome adds the rhythm only under the 'rhythm' scheme", () => {
    const g = linearCppn();
    const plain = buildPhenome({ genome: g, substrate: walkSubstrate(), oscillator: 'sincos' });
    const rhythm = buildPhenome({ genome: g, substrate: walkSubstrate(), oscillator: 'rhythm' });
    expect(plain).not.toBeInstanceOf(RhythmPhenome);
    expect(rhythm).toBeInstanceOf(RhythmPhenome);
  });
});
