/**
 * The 3D view: the stage, the spider meshes, and a render loop that draws the
 * latest frame the live worker sent. Rendering never waits for physics; with no
 * new frame it simply redraws (the orbit camera stays smooth while paused).
 */
import { createSpiderModel } from '../sim/model.js';
import { POSE_FLOATS } from '../sim/world.js';
import { SpiderMesh } from './scene/spider-mesh.js';
import { Stage } from './scene/stage.js';
import type { LiveClient, LiveFrame } from './live-client.js';

export class View {
  readonly stage: Stage;
  readonly spider: SpiderMesh;
  private readonly sternum: number;
  private shown: LiveFrame | null = null;
  frames = 0;

  constructor(host: HTMLElement, private readonly live: () => LiveClient | null) {
    const model = createSpiderModel();
    this.stage = new Stage(host);
    this.spider = new SpiderMesh(model);
    this.stage.add(this.spider.group);
    this.sternum = model.sternum;
    const s = model.bodies[this.sternum].origin;
    this.stage.track(s[0], s[1], s[2]);
    // Compile the shaders off the main thread where the browser can (KHR_parallel_shader_compile),
    // then start drawing; a software rasteriser otherwise blocks the page for seconds here.
    this.stage.renderer.compileAsync(this.stage.scene, this.stage.camera)
      .catch(() => {})
      .finally(() => requestAnimationFrame(this.draw));
  }

  /** Minimum ms between frames: unlimited on a GPU, ~7 fps in software (a frame costs ~90 ms there) so the page stays responsive. */
  private get frameGap(): number { return this.stage.lowQuality ? 140 : 0; }
  private lastDraw = 0;

  private readonly draw = (now: number): void => {
    requestAnimationFrame(this.draw);
    if (now - this.lastDraw < this.frameGap) return;
    this.lastDraw = now;
    const f = this.live()?.latest ?? null;
    if (f && f !== this.shown) {
      this.shown = f;
      this.spider.apply(f.poses);
      const o = this.sternum * POSE_FLOATS;
      this.stage.track(f.poses[o], f.poses[o + 1], f.poses[o + 2]);
    }
    this.stage.render();
    this.frames++;
  };
}
