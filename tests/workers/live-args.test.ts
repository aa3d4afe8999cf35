/**
 * The live worker's API arguments (src/workers/live-args.ts, checked first thing in every call of
 * src/workers/live-worker.ts): good values pass as they are, bad ones throw naming the call, the
 * argument, the range and what came. tests/e2e/app.test.ts checks the worker itself refuses them
 * with nothing changed.
 */
import { describe, expect, it } from 'vitest';
import { MAX_STEP_TICKS, liveArg } from '../../src/workers/live-args.js';

describe('live worker arguments', () => {
  it('pass good values unchanged', () => {
    expect(liveArg('reset', 'seed', 'seed', 0)).toBe(0);
    expect(liveArg('reset', 'seed', 'seed', 0xffffffff)).toBe(0xffffffff);
    expect(liveArg('step', 'n', 'ticks', 0)).toBe(0);
    expect(liveArg('step', 'n', 'ticks', MAX_STEP_TICKS)).toBe(MAX_STEP_TICKS);
    for (const x of [0.25, 1, 8, 1000, Infinity]) expect(liveArg('setSpeed', 'x', 'speed', x)).toBe(x);
    expect(liveArg('setAuto', 'period', 'period', 5)).toBe(5);
    expect(liveArg('evaluate', 'seconds', 'seconds', 10)).toBe(10);
    expect(liveArg('setPaused', 'p', 'flag', true)).toBe(true);
    expect(liveArg('setAuto', 'names', 'names', ['walk', 'stand'])).toEqual(['walk', 'stand']);
    expect(liveArg('setAuto', 'names', 'names', [])).toEqual([]);
    expect(liveArg('load', 'first', 'optionalName', undefined)).toBeUndefined();
    expect(liveArg('load', 'specs', 'specs', [{ name: 'walk', file: {} }])).toEqual([{ name: 'walk', file: {} }]);
    const bridge = { from: 'stand', to: 'turn_left', via: 'walk', seconds: 1 };
    expect(liveArg('load', 'transitions', 'transitions', [bridge])).toEqual([bridge]);
    const steer = { slot: 'turn_right', controller: 'walk', rate: 1 };
    expect(liveArg('load', 'steering', 'steering', [steer])).toEqual([steer]);
  });

  it('refuse bad numbers with the call, argument, range and value in the message', () => {
    const cases: [string, string, Parameters<typeof liveArg>[2], unknown, RegExp][] = [
      ['reset', 'seed', 'seed', -1, /^live worker reset\(seed\): seed must be a whole number in \[0, 4294967295\] \(got -1\)$/],
      ['reset', 'seed', 'seed', 1.5, /seed must be a whole number/],
      ['reset', 'seed', 'seed', NaN, /\(got NaN\)/],
      ['reset', 'seed', 'seed', 2 ** 32, /seed must be a whole number/],
      ['reset', 'seed', 'seed', '7', /seed must be a whole number .*\(got "7"\)/],
      ['init', 'seed', 'seed', null, /\(got null\)/],
      ['step', 'n', 'ticks', 1e9, /^live worker step\(n\): ticks must be a whole number in \[0, 36000\] \(got 1000000000\)$/],
      ['step', 'n', 'ticks', -3, /ticks must be a whole number/],
      ['step', 'n', 'ticks', Infinity, /ticks must be a whole number/],
      ['setSpeed', 'x', 'speed', 0, /^live worker setSpeed\(x\): speed must be a number in \(0, 1000\] or Infinity \(got 0\)$/],
      ['setSpeed', 'x', 'speed', -2, /speed must be/],
      ['setSpeed', 'x', 'speed', NaN, /speed must be/],
      ['setSpeed', 'x', 'speed', -Infinity, /speed must be/],
      ['setSpeed', 'x', 'speed', 1e6, /speed must be/],
      ['setSpeed', 'x', 'speed', '8', /speed must be/],
      ['setAuto', 'period', 'period', 0, /period must be in \[0\.1, 3600\] s/],
      ['setAuto', 'period', 'period', Infinity, /period must be finite/],
      ['evaluate', 'seconds', 'seconds', 0, /seconds must be in \(0, 3600\]/],
      ['evaluate', 'seconds', 'seconds', 1e5, /seconds must be in \(0, 3600\]/],
      ['setPaused', 'p', 'flag', 'yes', /expected true or false \(got "yes"\)/],
      ['setAuto', 'names', 'names', 'walk', /expected a list of controller names/],
      ['setAuto', 'names', 'names', ['walk', 7], /names\(.*\): 1: a controller name must be text|1: a controller name must be text/],
      ['setAuto', 'names', 'names', Array(100).fill('walk'), /at most 16 controllers \(got a list of 100\)/],
      ['use', 'name', 'name', '', /a controller name must not be empty/],
      ['use', 'name', 'name', 'x'.repeat(1000), /at most 64 characters/],
      ['load', 'specs', 'specs', [{ file: {} }], /0\.name/],
      ['load', 'transitions', 'transitions', [{ from: 'stand', to: 'walk', via: 'walk', seconds: 1 }], /three different controllers/],
      ['load', 'transitions', 'transitions', [{ from: 'stand', to: 'walk', via: 'rest', seconds: 1e9 }], /0\.seconds: must be > 0 and at most 5/],
      ['load', 'transitions', 'transitions', 'walk', /\(got "walk"\)/],
      ['load', 'steering', 'steering', [{ slot: 'turn_right', controller: 'walk', rate: 99 }], /0\.rate: must be > 0 and at most 4/],
      ['load', 'steering', 'steering', [{ slot: 'walk', controller: 'walk', rate: 1 }], /0\.slot/],
      ['init', 'wasmModule', 'wasmModule', new Uint8Array(8), /expected a compiled WebAssembly\.Module \(got object\)/],
    ];
    for (const [call, arg, kind, value, want] of cases) expect(() => liveArg(call, arg, kind, value), `${call}(${String(value)})`).toThrow(want);
  });
});
