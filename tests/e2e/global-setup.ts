/**
 * Global setup of the e2e project (vitest.config.ts): one vite build of the page per test run,
 * shared by every e2e file (each file still has its own server and Chromium). Vitest calls it
 * only when an e2e file is queued, so unit-test runs build nothing; with ARACHNE_SKIP_E2E=1 it
 * builds nothing either. The build directory is removed at teardown unless ARACHNE_E2E_DIST
 * names a directory to keep.
 */
import { rmSync } from 'node:fs';
import type { TestProject } from 'vitest/node';
import { buildDist } from './server.js';

export default async function setup(project: TestProject): Promise<(() => void) | undefined> {
  if (process.env.ARACHNE_SKIP_E2E === '1') {
    project.provide('e2eDist', '');
    return undefined;
  }
  const started = Date.now();
  const { dir, owned } = await buildDist();
  console.log(`e2e: page built once for all e2e files in ${((Date.now() - started) / 1000).toFixed(1)} s (${dir})`);
  project.provide('e2eDist', dir);
  return () => { if (owned) rmSync(dir, { recursive: true, force: true }); };
}
