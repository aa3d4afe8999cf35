/** The drive mode's pure parts: response times at the paper's thresholds, and share-link encoding. */
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { ResponseMeter, thresholdsFor } from '../../src/evolve/episode/response-times.js';
import { decodeShare, encodeShare, sharePayload, ShareLinkError } from '../../src/ui/library/share.js';
import { parseGenomeFile, serializeGenomeFile } from '../../src/evolve/files/genome-file.js';

describe('ResponseMeter', () => {
  it('uses the paper thresholds: to stand < 1 and < 0.1, from stand > 0.5 and > 1.5', () => {
    expect(thresholdsFor('walk', 'stand')).toEqual([{ below: 1 }, { below: 0.1 }]);
    expect(thresholdsFor('turn_left', 'stand')).toEqual([{ below: 1 }, { below: 0.1 }]);
    expect(thresholdsFor('stand', 'walk')).toEqual([{ above: 0.5 }, { above: 1.5 }]);
    expect(thresholdsFor('rest', 'turn_right')).toEqual([{ above: 0.5 }, { above: 1.5 }]);
    expect(thresholdsFor('walk', 'turn_left')).toEqual([]);
  });

  it('measures from the switch to the first tick past each threshold, on sim time', () => {
    const m = new ResponseMeter();
    m.switched(1, 'walk');
    const speeds = [0.2, 0.4, 0.6, 1.0, 1.6, 1.8];
    speeds.forEach((v, i) => m.sample(1 + (i + 1) / 60, v));
    m.switched(2, 'stand');
    [1.2, 0.9, 0.5, 0.09, 0.05].forEach((v, i) => m.sample(2 + (i + 1) / 60, v));
    const [walk, stand] = m.records;
    expect(walk.from).toBe('rest');
    expect(walk.thresholds.map((t) => t.after)).toEqual([3 / 60, 5 / 60].map((x) => expect.closeTo(x, 12)));
    expect(stand.thresholds.map((t) => t.after)).toEqual([2 / 60, 4 / 60].map((x) => expect.closeTo(x, 12)));
  });

  it('leaves a threshold not reached before the next switch as null, and ignores samples before a switch', () => {
    const m = new ResponseMeter();
    m.switched(0, 'stand');
    m.sample(-1, 0);
    m.switched(0, 'stand'); // same controller: no new record
    m.sample(0.5, 0.5);
    m.switched(1, 'walk');
    expect(m.records.length).toBe(2);
    expect(m.records[0].thresholds.map((t) => t.after)).toEqual([0.5, null]);
  });
});

describe('share links', () => {
  const text = readFileSync(new URL('../../public/genomes/original-stander.json', import.meta.url), 'utf8');
  const file = parseGenomeFile(text);

  it('round-trips a genome file exactly', () => {
    const payload = encodeShare(file);
    expect(payload).toMatch(/^[A-Za-z0-9_-]+$/);
    expect(serializeGenomeFile(decodeShare(payload))).toBe(serializeGenomeFile(file));
    expect(sharePayload(`#genome=${payload}`)).toBe(payload);
    expect(sharePayload('#other=1')).toBeNull();
  });

  it('refuses damaged and oversized payloads with a readable error', () => {
    expect(() => decodeShare('a+b/c')).toThrow(ShareLinkError);
    expect(() => decodeShare('AAAA')).toThrow(/does not decompress|genome file/);
  });
});
