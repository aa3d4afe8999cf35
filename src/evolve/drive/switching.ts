/**
 * The paper's control-strategy experiment (section 3.3, Controller.cpp):
 * start walking after the preparation, toggle walk <-> stand every
 * `interval` seconds for `duration` seconds, record the sternum speed every
 * tick, and report response times and falls.
 */
import type { SpiderWorld } from '../../sim/world.js';
import { FALL_CLEAR_SECONDS } from './drive-metrics.js';
import { SpiderDriver, type DriverController } from '../episode/driver.js';
import { meanResponseTimes, switchResponses, type SpeedSample, type SwitchResponse } from '../episode/response-times.js';

export interface SwitchOptions {
  interval: number;
  duration: number;
  seed: number;
}

export interface SwitchReport {
  trace: SpeedSample[];
  responses: SwitchResponse[];
  responseTimes: ReturnType<typeof meanResponseTimes>;
  /** Separate falls: a vital part touching the ground after at least 1 s clear of it. */
  falls: number;
  switches: number;
}


export function runSwitchExperiment(world: SpiderWorld, walk: DriverController, stand: DriverController, opts: SwitchOptions): SwitchReport {
  const driver = new SpiderDriver(world, new Map([['walk', walk], ['stand', stand]]));
  driver.reset(opts.seed);
  while (!world.inControl) driver.tick();
  const hz = world.params.controlHz;
  // Falls are counted as drive-metrics.ts counts them: a new one after FALL_CLEAR_SECONDS clear.
  const clearNeeded = Math.round(FALL_CLEAR_SECONDS * hz);
  const ticks = Math.round(opts.duration * hz);
  const every = Math.round(opts.interval * hz);
  const trace: SpeedSample[] = [];
  let mode = 'walk';
  driver.use(mode);
  let switches = 0;
  let falls = 0;
  let clearTicks = clearNeeded;
  for (let t = 0; t < ticks; t++) {
    if (t > 0 && t % every === 0) {
      mode = mode === 'walk' ? 'stand' : 'walk';
      driver.use(mode);
      switches++;
    }
    driver.tick();
    if (world.vitalContact) {
      if (clearTicks >= clearNeeded) falls++;
      clearTicks = 0;
    } else clearTicks++;
    trace.push({ t: (t + 1) / hz, speed: driver.speed(), mode });
  }
  const responses = switchResponses(trace);
  return { trace, responses, responseTimes: meanResponseTimes(responses), falls, switches };
}
