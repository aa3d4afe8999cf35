/**
 * The controllers the lead-in tests drive: fixtures/lead-walker.json (the walk seed-1 champion as
 * committed in ac3937c, training/walk-s1 generation 19: it walks about 6 units before falling at
 * 2.7 s) and the original's stander, with a phenome builder.
 */
import { readFileSync } from 'node:fs';
import { parseGenomeFile, type GenomeFile } from '../../../src/evolve/files/genome-file.js';
import { buildPhenome } from '../../../src/evolve/hyperneat/controller.js';
import type { Phenome } from '../../../src/evolve/episode/episode.js';

export const readGenome = (p: string): GenomeFile => parseGenomeFile(readFileSync(p, 'utf8'));
export const walker = readGenome('tests/evolve/fixtures/lead-walker.json');
export const stander = readGenome('public/genomes/original-stander.json');
export const phenomeOf = (f: GenomeFile): Phenome => buildPhenome({ genome: f.cppn.genome, substrate: f.substrate, oscillator: f.controller.oscillator });
