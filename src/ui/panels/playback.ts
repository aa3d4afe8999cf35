/**
 * Playback and view controls (lil-gui): pause, speed (real time up to "max",
 * as fast as the live worker can step), single step, reset, camera mode, and
 * which physics the live world uses (the genome files' recorded parameters or
 * Arachne's training physics, TRAINING_SIM_PARAMS), and whether the set's bridged switches
 * (transitions) apply.
 */
import GUI from 'lil-gui';
import type { LiveClient } from '../live-client.js';
import type { Stage } from '../scene/stage.js';
import type { ControllerSlots } from '../controllers.js';
import { errorText, toast } from '../toast.js';

export const SPEEDS: Record<string, number> = { '0.25x': 0.25, '0.5x': 0.5, '1x (real time)': 1, '2x': 2, '4x': 4, '8x': 8, max: Infinity };

/** The shipped controller sets to offer; choosing one loads it and returns the physics it asks for. */
export interface SetChoice {
  labels: string[];
  current: string;
  choose: (label: string) => Promise<void>;
}

export function playbackFolder(gui: GUI, live: LiveClient, stage: Stage, slots: ControllerSlots, onReset: () => void, sets?: SetChoice): GUI {
  const state = {
    set: sets?.current ?? '',
    paused: false,
    speed: '1x (real time)',
    camera: stage.cameraMode,
    physics: slots.defaultPhysics ? 'Arachne training physics' : 'from genome file',
    seed: 1,
    bridges: slots.bridges,
    step: () => void live.api.step(1),
    reset: async () => { await live.refresh(live.api.reset(state.seed)); onReset(); },
    recentre: () => stage.recentre(),
  };
  const f = gui.addFolder('Playback');
  f.add(state, 'paused').name('pause').onChange((p: boolean) => void live.api.setPaused(p));
  f.add(state, 'speed', Object.keys(SPEEDS)).name('speed').onChange((k: string) => void live.api.setSpeed(SPEEDS[k]));
  f.add(state, 'step').name('step one tick (paused)');
  f.add(state, 'seed', 0, 1e6, 1).name('reset seed');
  f.add(state, 'reset').name('reset spider');
  f.add(state, 'camera', ['follow', 'orbit']).name('camera').onChange((m: 'follow' | 'orbit') => { stage.cameraMode = m; stage.recentre(); });
  f.add(state, 'recentre').name('recentre camera');
  const physics = f.add(state, 'physics', ['from genome file', 'Arachne training physics']).name('physics').onChange(async (v: string) => {
    slots.defaultPhysics = v === 'Arachne training physics';
    try { await slots.reload(); onReset(); } catch (err) { toast(errorText(err), 'error'); }
  });
  f.add(state, 'bridges').name('bridge switches').onChange(async (on: boolean) => {
    slots.bridges = on;
    try { await slots.reload(); onReset(); } catch (err) { toast(errorText(err), 'error'); }
  });
  if (sets) {
    f.add(state, 'set', sets.labels).name('controller set').onChange(async (label: string) => {
      try {
        await sets.choose(label);
        state.physics = slots.defaultPhysics ? 'Arachne training physics' : 'from genome file';
        physics.updateDisplay();
        onReset();
      } catch (err) { toast(errorText(err), 'error'); }
    });
  }
  return f;
}
