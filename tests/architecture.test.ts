/**
 * The layering docs/ARCHITECTURE.md draws, checked on the source: every relative import in
 * src/core, src/sim and src/evolve points down (core <- sim <- evolve, and inside src/evolve the
 * rooms genome <- neat <- hyperneat <- episode <- files <- train <- drive), and the pure cores
 * import no worker, DOM, three.js, Node or queue module.
 */
import { readFileSync, readdirSync } from 'node:fs';
import { dirname, join, normalize, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOMS = ['genome', 'neat', 'hyperneat', 'episode', 'files', 'train', 'drive'];
// wasm/dist (the Bullet build) sits at the bottom with src/core.
const LAYERS = ['src/core', 'src/sim', 'src/evolve'];
const BOTTOM = 'wasm/dist';

function sources(dir: string): string[] {
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const p = join(dir, e.name);
    return e.isDirectory() ? sources(p) : e.name.endsWith('.ts') ? [p] : [];
  });
}

/** Module specifiers of a file's imports and re-exports (static and dynamic). */
function specifiers(file: string): string[] {
  const text = readFileSync(file, 'utf8');
  const statics = [...text.matchAll(/^\s*(?:import|export)\b[^;'"]*?\bfrom\s*['"]([^'"]+)['"]/gm)].map((m) => m[1]);
  const bare = [...text.matchAll(/^\s*import\s*['"]([^'"]+)['"]/gm)].map((m) => m[1]);
  const dynamic = [...text.matchAll(/\bimport\(\s*['"]([^'"]+)['"]\s*\)/g)].map((m) => m[1]);
  return [...statics, ...bare, ...dynamic];
}

/** Where a file sits: its layer index and, inside src/evolve, its room index. */
function place(file: string): { layer: number; room: number } {
  if (file.startsWith(BOTTOM + '/')) return { layer: 0, room: -1 };
  const layer = LAYERS.findIndex((l) => file === l || file.startsWith(l + '/'));
  const room = layer === 2 ? ROOMS.indexOf(relative('src/evolve', file).split('/')[0]) : -1;
  return { layer, room };
}

describe('architecture', () => {
  const files = LAYERS.flatMap((l) => sources(l));

  it('every src/evolve file lives in one of the rooms', () => {
    for (const f of sources('src/evolve')) expect(place(f).room, f).toBeGreaterThanOrEqual(0);
  });

  it('imports point down: core <- sim <- evolve, and room by room inside src/evolve', () => {
    const upward: string[] = [];
    for (const f of files) {
      const from = place(f);
      for (const s of specifiers(f)) {
        if (!s.startsWith('.')) continue;
        const target = normalize(join(dirname(f), s));
        const to = place(target);
        if (to.layer < 0) upward.push(`${f} -> ${target} (outside the pure layers)`);
        else if (to.layer > from.layer) upward.push(`${f} -> ${target}`);
        else if (to.layer === 2 && from.layer === 2 && to.room > from.room) upward.push(`${f} -> ${target} (${ROOMS[from.room]} -> ${ROOMS[to.room]})`);
      }
    }
    expect(upward).toEqual([]);
  });

  it('the pure cores import no worker, DOM, three.js, Node or queue module', () => {
    const allowed = /^(valibot|neataptic|@stdlib\/math-base-special-[a-z0-9]+)$/;
    const bad = files.flatMap((f) => specifiers(f).filter((s) => !s.startsWith('.') && !allowed.test(s)).map((s) => `${f}: ${s}`));
    // load-ammo-node.ts is the one Node entry of src/sim (it reads the wasm file); nothing in src/evolve imports it.
    expect(bad.filter((b) => !b.startsWith('src/sim/load-ammo-node.ts:'))).toEqual([]);
  });
});
