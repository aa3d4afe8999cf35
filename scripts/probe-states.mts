/**
 * The perturbed states the probes start from, drawn per start number `s` so that every probe
 * measures the same ones: stop-probe.mts and response-oracle.mts brake after a walk, phase-probe.mts
 * and response-oracle.mts --start start the walker after a walk and a stand.
 */
import { Rng, deriveSeed } from '../src/core/rng.js';

/** Seconds the walker walks from start `s` before the brake takes over: uniform in [5, 20). */
export function stopStateWalkSeconds(s: number): number {
  return 5 + 15 * new Rng(deriveSeed(21, s, 1)).next();
}

/** Start `s`'s walk (5-20 s) and stand (1-10 s) before W, and the stream for any further draw of that start. */
export function startState(s: number): { walkSeconds: number; standSeconds: number; rng: Rng } {
  const rng = new Rng(deriveSeed(21, s, 3));
  const walkSeconds = 5 + 15 * rng.next();
  const standSeconds = 1 + 9 * rng.next();
  return { walkSeconds, standSeconds, rng };
}
