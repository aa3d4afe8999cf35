/**
 * Memory: 1,000 create / reset / step / dispose cycles of SpiderWorld keep the
 * wasm heap flat.
 *
 * Two measures. (1) The heap's size (HEAPF32.buffer.byteLength): growable
 * memory never shrinks, so a leak shows as growth; it must not grow at all
 * after the first 100 cycles. (2) A finer one, since byteLength only moves once
 * the 32 MiB initial heap is used up: the "heap top", the address that malloc
 * gives a block larger than any free chunk a world leaves behind (a world
 * frees ~4 MiB, mostly the collision configuration's pools). dlmalloc serves
 * such a block from the top chunk, so its address is the high-water mark of
 * memory in use; a leak of even ~1 KiB per cycle would move it by ~1 MiB over
 * 1,000 cycles. The probe block comes from ArachneIO's constructor (its
 * buffers are sized by its arguments; no world is touched), then is freed.
 * A last check leaks 5 worlds on purpose and shows both measures catch it.
 */
import { describe, expect, it, beforeAll } from 'vitest';
import { loadAmmoNode } from '../../src/sim/load-ammo-node.js';
import type { AmmoModule } from '../../src/sim/ammo-types.js';
import { SpiderWorld } from '../../src/sim/world.js';
import { restPoseActions } from '../../src/sim/rest-pose.js';

const CYCLES = 1000;
/** Probe: 7 floats x 2^19 bodies = 14.7 MB, more than any free chunk a disposed world leaves. */
const PROBE_BODIES = 1 << 19;

let ammo: AmmoModule;
beforeAll(async () => {
  ammo = await loadAmmoNode();
});

function heapBytes(): number {
  return ammo.HEAPF32.buffer.byteLength;
}

function heapTop(): number {
  const A = ammo as unknown as { ArachneIO: new (world: null, bodies: number, hinges: number) => { poses(): number }; destroy(o: unknown): void };
  const io = new A.ArachneIO(null, PROBE_BODIES, 0);
  const top = io.poses();
  A.destroy(io);
  return top;
}

function cycle(seed: number, steps: number): SpiderWorld {
  const w = new SpiderWorld(ammo);
  w.reset(seed);
  for (let t = 0; t < steps; t++) w.step(null); // preparation ticks: contacts, motors, solver all run
  return w;
}

describe('wasm heap', () => {
  it(`stays flat over ${CYCLES} create/step/dispose cycles`, () => {
    const samples: { cycle: number; bytes: number; top: number }[] = [];
    for (let i = 1; i <= CYCLES; i++) {
      const w = cycle(i, 3);
      if (i % 250 === 0) {
        // Also exercise the control phase (actions, held joints) now and then.
        w.prepare();
        w.step(restPoseActions(w.model));
      }
      w.dispose();
      if (i === 10 || i % 100 === 0) samples.push({ cycle: i, bytes: heapBytes(), top: heapTop() });
    }
    const after100 = samples.find((s) => s.cycle === 100)!;
    const last = samples[samples.length - 1];
    console.log(`heap over ${CYCLES} cycles: ` + samples.map((s) => `${s.cycle}: ${(s.bytes / 2 ** 20).toFixed(1)} MiB, top ${s.top}`).join('; '));
    // byteLength: no growth at all after warm-up.
    expect(last.bytes).toBe(after100.bytes);
    // Heap top: within 64 KiB of where it stood after 100 cycles (measured: 0 bytes).
    expect(Math.abs(last.top - after100.top)).toBeLessThanOrEqual(64 * 1024);
    // And no drift anywhere along the way.
    for (const s of samples.filter((x) => x.cycle >= 100)) expect(Math.abs(s.top - after100.top)).toBeLessThanOrEqual(64 * 1024);
  });

  it('catches a leak: 5 worlds left undisposed move the heap top by megabytes', () => {
    const before = heapTop();
    const beforeBytes = heapBytes();
    const leaked = Array.from({ length: 5 }, (_, i) => cycle(i, 1));
    const after = heapTop();
    console.log(`5 leaked worlds: heap top +${((after - before) / 2 ** 20).toFixed(1)} MiB, byteLength +${((heapBytes() - beforeBytes) / 2 ** 20).toFixed(1)} MiB`);
    expect(after - before).toBeGreaterThan(5 * 1024 * 1024);
    for (const w of leaked) w.dispose();
  });
});
