/**
 * window.__arachne: a small, read-mostly handle for the end-to-end tests (and
 * for curious users in the console). Numbers come from the simulation itself
 * (sim time, sternum position and speed), never from wall-clock timers.
 */
import type { View } from './view.js';
import type { LiveClient } from './live-client.js';
import type { GenomeLibrary } from './library/store.js';
import type { ControllerSlots } from './controllers.js';
import type { LibraryPanel } from './library/panel.js';
import type { DrivePanel } from './drive/panel.js';
import type { TrainPanel } from './train/panel.js';
import type { InsightPanel } from './insight/panel.js';
import { createSpiderModel } from '../sim/model.js';
import { POSE_FLOATS } from '../sim/world.js';
import { eulerAngles } from '../sim/sensors.js';
import { serializeGenomeFile } from '../evolve/files/genome-file.js';

export interface HookParts {
  view: View;
  live: LiveClient;
  library: GenomeLibrary;
  slots: ControllerSlots;
  libraryPanel: LibraryPanel;
  drive: DrivePanel;
  train: TrainPanel;
  insight: InsightPanel;
}

export interface TestHook {
  ready: boolean;
  parts: HookParts;
  extra: Record<string, unknown>;
  /** Sternum position, heading (yaw, rad; increases turning left) and speed of the latest frame. */
  sim(): { time: number; x: number; z: number; heading: number; speed: number; active: string; controllers: string[]; fell: boolean; down: boolean; falls: number; touching: boolean } | null;
  sample(): ReturnType<View['stage']['sample']>;
  library(): { id: string; name: string; task: string; source: string }[];
  /** The genome file of an entry, serialised (to compare round trips exactly). */
  genomeText(id: string): Promise<string>;
  shareUrl(id: string): Promise<string>;
  /** Every tick's (sim time, speed, forward velocity) since the page started (the last 20k). */
  trace(from?: number): { t: number[]; speed: number[]; forward: number[] };
  training(): {
    state: string; generations: number; charted: number; best: number[];
    /** The Train tab's mode; in a recipe run, the stage line, the stage champions' library entries and the result's. */
    mode: string; stage: string; stages: { stage: number; name: string; id: string }[]; result: string | null;
  };
}

export function installTestHook(parts: HookParts): TestHook {
  const sternum = createSpiderModel().sternum * POSE_FLOATS;
  const log = { t: [] as number[], speed: [] as number[], forward: [] as number[] };
  let epoch = -1;
  parts.live.onFrame((f) => {
    if (f.epoch !== epoch) { epoch = f.epoch; log.t.length = log.speed.length = log.forward.length = 0; }
    for (let i = 0; i < f.times.length; i++) { log.t.push(f.times[i]); log.speed.push(f.speeds[i]); log.forward.push(f.forward[i]); }
    if (log.t.length > 30000) { log.t.splice(0, 10000); log.speed.splice(0, 10000); log.forward.splice(0, 10000); }
  });
  const hook: TestHook = {
    ready: true,
    parts,
    extra: {},
    sim() {
      const f = parts.live.latest;
      // Until a frame of the current run arrives, the numbers would describe the world before a reset.
      if (!f || f.epoch !== parts.live.status.epoch) return null;
      const p = f.poses;
      const euler = [0, 0, 0];
      eulerAngles(p[sternum + 3], p[sternum + 4], p[sternum + 5], p[sternum + 6], euler);
      return {
        time: f.time, x: p[sternum], z: p[sternum + 2], heading: euler[2],
        speed: f.speeds.length ? f.speeds[f.speeds.length - 1] : 0,
        active: f.active, controllers: parts.live.status.controllers, fell: f.fell, down: f.down, falls: f.falls, touching: f.touching,
      };
    },
    sample: () => parts.view.stage.sample(),
    library: () => parts.library.entries.map(({ id, name, task, source }) => ({ id, name, task, source })),
    genomeText: async (id) => serializeGenomeFile(await parts.library.file(id)),
    shareUrl: (id) => parts.libraryPanel.share(parts.library.get(id)!),
    trace(from = -Infinity) {
      const i = log.t.findIndex((t) => t >= from);
      const k = i < 0 ? log.t.length : i;
      return { t: log.t.slice(k), speed: log.speed.slice(k), forward: log.forward.slice(k) };
    },
    training: () => ({
      state: parts.train.session.state,
      generations: parts.train.generationsDone,
      charted: parts.train.charts.count,
      best: parts.train.session.records.map((r) => r.best),
      mode: parts.train.mode,
      stage: parts.train.stageText,
      stages: parts.train.stages.map(({ stage, name, id }) => ({ stage, name, id })),
      result: parts.train.result?.id ?? null,
    }),
  };
  (window as unknown as { __arachne: TestHook }).__arachne = hook;
  return hook;
}
