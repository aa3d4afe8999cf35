/**
 * The page's handle on the live simulation worker. Frames arrive through a
 * callback; the latest one wins (rendering never queues old frames), while the
 * per-tick samples of every frame go to the listeners (drive plot, response
 * times), so no tick is missed whatever the frame rate.
 */
import * as Comlink from 'comlink';
import type { LiveApi, LiveFrame, LiveStatus } from '../workers/live-worker.js';
import { ammoModule } from './wasm.js';

export type { LiveFrame, LiveStatus };

export class LiveClient {
  readonly api: Comlink.Remote<LiveApi>;
  latest: LiveFrame | null = null;
  status: LiveStatus = { controllers: [], active: 'rest', requested: 'rest', task: null, auto: false, epoch: -1 };
  private readonly listeners = new Set<(f: LiveFrame) => void>();
  private readonly worker: Worker;

  private constructor() {
    this.worker = new Worker(new URL('../workers/live-worker.ts', import.meta.url), { type: 'module', name: 'arachne-live' });
    this.worker.addEventListener('error', (e) => console.error('live worker failed:', e.message));
    this.api = Comlink.wrap<LiveApi>(this.worker);
  }

  static async start(seed = 1): Promise<LiveClient> {
    const c = new LiveClient();
    c.status = await c.api.init(await ammoModule(), seed);
    await c.api.subscribe(Comlink.proxy(async (f: LiveFrame) => c.receive(f)));
    return c;
  }

  onFrame(fn: (f: LiveFrame) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  async refresh(p: Promise<LiveStatus>): Promise<LiveStatus> {
    this.status = await p;
    return this.status;
  }

  private receive(f: LiveFrame): void {
    this.latest = f;
    this.status = { ...this.status, active: f.active };
    for (const fn of this.listeners) fn(f);
  }
}
