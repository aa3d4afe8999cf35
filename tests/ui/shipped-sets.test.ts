/**
 * Every controller set the page offers (SHIPPED_SETS) parses and names genome files that are
 * shipped (public/genomes/index.json), with files that decode and a steered slot's walker present.
 */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { SHIPPED_SETS } from '../../src/ui/library/default-set.js';
import { parseControllerSet, setEntries } from '../../src/evolve/drive/controller-set.js';
import { validateGenomeFile } from '../../src/evolve/files/genome-file.js';

const index = JSON.stringify(JSON.parse(readFileSync('public/genomes/index.json', 'utf8')));

describe('the shipped controller sets', () => {
  for (const { label, file } of SHIPPED_SETS) {
    it(`${label} (${file}) loads`, () => {
      const set = parseControllerSet(readFileSync(`public/genomes/${file}`, 'utf8'));
      const entries = setEntries(set);
      expect(entries.length).toBeGreaterThan(0);
      for (const { path } of entries) {
        expect(index).toContain(JSON.stringify(path));
        expect(() => validateGenomeFile(JSON.parse(readFileSync(`public/genomes/${path}`, 'utf8')))).not.toThrow();
      }
      for (const s of set.steering) expect(set.controllers[s.controller]).toBeDefined();
    });
  }
});
