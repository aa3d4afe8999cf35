/**
 * The page's entry: the 3D view first (so the spider shows at once), then the
 * live worker, then the panels. Everything heavy runs in workers.
 */
import './style.css';
import { View } from './view.js';
import { LiveClient } from './live-client.js';
import { Hud } from './hud.js';

async function main(): Promise<void> {
  let live: LiveClient | null = null;
  const view = new View(document.getElementById('stage-host')!, () => live);
  const hud = new Hud(document.getElementById('hud')!);
  live = await LiveClient.start(1);
  live.onFrame((f) => hud.frame(f));
  (window as unknown as { __arachne: unknown }).__arachne = { view, live, ready: true };
}

main().catch((err) => {
  console.error(err);
  document.getElementById('hud')!.textContent = `Arachne failed to start: ${err instanceof Error ? err.message : String(err)}`;
});
