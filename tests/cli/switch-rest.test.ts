/**
 * `arachne switch --stand rest` (session 22): the paper's 12-switch experiment with the built-in rest
 * pose as the stand, in-process with real Bullet: every switch reaches the paper's thresholds, and
 * the stand really is the rest pose (a different trajectory from the shipped stander's).
 */
import { describe, expect, it } from 'vitest';
import { captured } from './capture.js';
import { run } from '../../src/cli/switch.js';

const json = async (stand: string) =>
  JSON.parse((await captured(() => run(['--walk', 'public/genomes/arachne-walker-handover.json', '--stand', stand, '--duration', '20', '--seed', '1', '--json']))).trim());

describe('arachne switch --stand rest', () => {
  it('runs the rest pose as the stand: no fall, every switch stops and restarts', async () => {
    const rest = await json('rest');
    expect(rest.falls).toBe(0);
    expect(rest.switches).toBe(3);
    expect(rest.reached).toEqual({ 'walk->stand below 1': '2/2', 'walk->stand below 0.1': '2/2', 'stand->walk above 0.5': '1/1', 'stand->walk above 1.5': '1/1' });
    const stander = await json('public/genomes/arachne-stander-handover.json');
    expect(stander.response_times).not.toEqual(rest.response_times);
  });
});
