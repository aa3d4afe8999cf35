/**
 * Readers for MultiNEAT's text formats, as the original saved them (Genome::Save and the
 * original's Substrate.cpp), so the champions can be imported.
 *
 * .genome:
 *   GenomeStart <id>
 *   Neuron <id> <type 1=IN 2=BIAS 3=HIDDEN 4=OUT> <splitY> <actFn enum> <A> <B> <timeConst> <bias>
 *   Link <from> <to> <innovation> <isRecurrent 0/1> <weight>
 *   GenomeEnd
 * .substrate: one `name value` per line; coordinate arrays as [[x,y,z][x,y,z]...].
 *
 * Parsing is strict: every line must be understood, and errors carry the line number.
 * Time constants and biases are dropped: MultiNEAT's Activate() ignores both for a
 * non-leaky network, so they never influenced the champions.
 */
import { MULTINEAT_ACTIVATION_ORDER } from '../genome/activations.js';
import type { ConnectionGene, CppnGenome, NodeGene, NodeKind } from '../genome/genome-types.js';
import { ALL_LINKS, SUBSTRATE_PASSES, layerCoords, type ConnectionFlags, type SubstrateSettings } from '../hyperneat/substrate.js';

export class MultiNeatParseError extends Error {
  constructor(readonly line: number, message: string) {
    super(line > 0 ? `line ${line}: ${message}` : message);
    this.name = 'MultiNeatParseError';
  }
}

export interface MultiNeatGenome {
  id: number;
  genome: CppnGenome;
}

const KINDS: Record<string, NodeKind> = { '1': 'input', '2': 'bias', '3': 'hidden', '4': 'output' };

function num(tok: string, line: number, what: string): number {
  // Number('') is 0 and Number('0x1') is 1: demand a plain decimal literal instead.
  if (!/^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$/.test(tok)) throw new MultiNeatParseError(line, `${what} "${tok}" is not a number`);
  const v = Number(tok);
  if (!Number.isFinite(v)) throw new MultiNeatParseError(line, `${what} "${tok}" is not finite`);
  return v;
}

function int(tok: string, line: number, what: string): number {
  const v = num(tok, line, what);
  if (!Number.isInteger(v)) throw new MultiNeatParseError(line, `${what} "${tok}" is not an integer`);
  return v;
}

/** Parse one MultiNEAT genome (text of a .genome file). */
export function parseMultiNeatGenome(text: string): MultiNeatGenome {
  const lines = text.split(/\r?\n/);
  let id: number | null = null;
  let ended = false;
  const nodes: NodeGene[] = [];
  const connections: ConnectionGene[] = [];
  const ids = new Set<number>();
  lines.forEach((raw, k) => {
    const ln = k + 1;
    const tok = raw.trim().split(/\s+/).filter((t) => t !== '');
    if (tok.length === 0) return;
    if (ended) throw new MultiNeatParseError(ln, `unexpected "${tok[0]}" after GenomeEnd`);
    if (id === null && tok[0] !== 'GenomeStart') throw new MultiNeatParseError(ln, `expected GenomeStart, found "${tok[0]}"`);
    const arity = (n: number): void => {
      if (tok.length !== n) throw new MultiNeatParseError(ln, `${tok[0]} needs ${n - 1} fields, found ${tok.length - 1}`);
    };
    switch (tok[0]) {
      case 'GenomeStart':
        if (id !== null) throw new MultiNeatParseError(ln, 'second GenomeStart');
        arity(2);
        id = int(tok[1], ln, 'genome id');
        break;
      case 'Neuron': {
        arity(9);
        const nid = int(tok[1], ln, 'neuron id');
        if (ids.has(nid)) throw new MultiNeatParseError(ln, `duplicate neuron id ${nid}`);
        const kind = KINDS[tok[2]];
        if (!kind) throw new MultiNeatParseError(ln, `neuron type "${tok[2]}" is not 1 (input), 2 (bias), 3 (hidden) or 4 (output)`);
        const act = int(tok[4], ln, 'activation');
        const actName = MULTINEAT_ACTIVATION_ORDER[act];
        if (actName === undefined) throw new MultiNeatParseError(ln, `activation ${act} is not a MultiNEAT activation (0..13)`);
        num(tok[7], ln, 'time constant');
        num(tok[8], ln, 'bias');
        const isIn = kind === 'input' || kind === 'bias';
        // Inputs are never activated by MultiNEAT, whatever function the file names for them.
        nodes.push({
          id: nid, kind, activation: isIn ? 'linear' : actName,
          slope: isIn ? 1 : num(tok[5], ln, 'A'), shift: isIn ? 0 : num(tok[6], ln, 'B'),
          splitY: num(tok[3], ln, 'splitY'),
        });
        ids.add(nid);
        break;
      }
      case 'Link': {
        arity(6);
        const from = int(tok[1], ln, 'link source');
        const to = int(tok[2], ln, 'link target');
        if (!ids.has(from) || !ids.has(to)) throw new MultiNeatParseError(ln, `link ${from} -> ${to} names a neuron not declared above`);
        if (tok[4] !== '0' && tok[4] !== '1') throw new MultiNeatParseError(ln, `isRecurrent must be 0 or 1, found "${tok[4]}"`);
        connections.push({
          innovation: int(tok[3], ln, 'innovation'), from, to,
          weight: num(tok[5], ln, 'weight'), enabled: true, recurrent: tok[4] === '1',
        });
        break;
      }
      case 'GenomeEnd':
        arity(1);
        ended = true;
        break;
      default:
        throw new MultiNeatParseError(ln, `unknown record "${tok[0]}"`);
    }
  });
  if (id === null) throw new MultiNeatParseError(0, 'no GenomeStart: not a MultiNEAT genome');
  if (!ended) throw new MultiNeatParseError(lines.length, 'missing GenomeEnd (truncated file?)');
  checkGenomeShape(nodes);
  return { id, genome: { nodes, connections } };
}

/** MultiNEAT's BuildPhenotype takes the first inputs then the outputs by position. */
function checkGenomeShape(nodes: NodeGene[]): void {
  const order = { input: 0, bias: 1, output: 2, hidden: 3 } as const;
  for (let i = 1; i < nodes.length; i++) {
    if (order[nodes[i].kind] < order[nodes[i - 1].kind]) {
      throw new MultiNeatParseError(0, `neuron ${nodes[i].id} (${nodes[i].kind}) comes after a ${nodes[i - 1].kind} neuron; expected inputs, bias, outputs, hidden`);
    }
  }
  const count = (k: NodeKind): number => nodes.filter((n) => n.kind === k).length;
  if (count('input') !== 6 || count('bias') !== 1 || count('output') !== 2) {
    throw new MultiNeatParseError(0, `a substrate CPPN has 6 inputs, 1 bias and 2 outputs; found ${count('input')}, ${count('bias')}, ${count('output')}`);
  }
}

const FLAG_KEYS: Record<string, keyof ConnectionFlags> = {
  m_allow_input_hidden_links: 'inputHidden',
  m_allow_input_output_links: 'inputOutput',
  m_allow_hidden_hidden_links: 'hiddenHidden',
  m_allow_hidden_output_links: 'hiddenOutput',
  m_allow_output_hidden_links: 'outputHidden',
  m_allow_output_output_links: 'outputOutput',
  m_allow_looped_hidden_links: 'loopedHidden',
  m_allow_looped_output_links: 'loopedOutput',
};

/** Keys whose only supported value is the original's (features Arachne does not implement). */
const FIXED: Record<string, string> = {
  m_leaky: '0', m_with_distance: '0', m_custom_connectivity: '[]', m_custom_conn_obeys_flags: '0', m_query_weights_only: '0',
};
const IGNORED = new Set(['m_min_time_const', 'm_max_time_const']); // only used by leaky substrates
const COORD_KEYS = { m_input_coords: 'input', m_hidden_coords: 'hidden', m_output_coords: 'output' } as const;

function parseCoords(value: string, ln: number, key: string): number[][] {
  const m = /^\[(\[[^[\]]*\])*\]$/.exec(value);
  if (!m) throw new MultiNeatParseError(ln, `${key} is not a [[x,y,z]...] list`);
  const groups = value.slice(1, -1).match(/\[[^[\]]*\]/g) ?? [];
  return groups.map((g) => g.slice(1, -1).split(',').map((t) => num(t.trim(), ln, `${key} coordinate`)));
}

/**
 * Parse a .substrate file into settings. The coordinates must be the paper's layout (the
 * decoder has that layout built in), so a foreign substrate is rejected, not silently remapped.
 */
export function parseMultiNeatSubstrate(text: string): SubstrateSettings {
  const seen = new Map<string, string>();
  text.split(/\r?\n/).forEach((raw, k) => {
    const ln = k + 1;
    const line = raw.trim();
    if (line === '') return;
    const sp = line.search(/\s/);
    if (sp < 0) throw new MultiNeatParseError(ln, `"${line}" has no value`);
    const key = line.slice(0, sp);
    const value = line.slice(sp).trim();
    if (seen.has(key)) throw new MultiNeatParseError(ln, `duplicate key ${key}`);
    if (key in COORD_KEYS) {
      const layer = COORD_KEYS[key as keyof typeof COORD_KEYS];
      const got = parseCoords(value, ln, key);
      const want = layerCoords(layer);
      if (got.length !== want.length) throw new MultiNeatParseError(ln, `${key} has ${got.length} points, the paper's substrate has ${want.length}`);
      got.forEach((p, i) => {
        if (p.length !== 3 || p.some((v, d) => Math.abs(v - want[i][d]) > 1e-9)) {
          throw new MultiNeatParseError(ln, `${key}[${i}] = [${p.join(',')}] differs from the paper's [${want[i].join(',')}]`);
        }
      });
    } else if (key in FLAG_KEYS || key in FIXED || key === 'm_hidden_nodes_activation' || key === 'm_output_nodes_activation') {
      // checked below
    } else if (key === 'm_max_weight_and_bias') {
      num(value, ln, key);
    } else if (!IGNORED.has(key)) {
      throw new MultiNeatParseError(ln, `unknown substrate key ${key}`);
    }
    if (key in FIXED && value !== FIXED[key]) throw new MultiNeatParseError(ln, `${key} ${value} is not supported (only ${FIXED[key]})`);
    if (key in FLAG_KEYS && value !== '0' && value !== '1') throw new MultiNeatParseError(ln, `${key} must be 0 or 1, found "${value}"`);
    seen.set(key, value);
  });
  const required = [...Object.keys(COORD_KEYS), ...Object.keys(FLAG_KEYS), 'm_hidden_nodes_activation', 'm_output_nodes_activation', 'm_max_weight_and_bias'];
  for (const key of required) if (!seen.has(key)) throw new MultiNeatParseError(0, `missing substrate key ${key}`);
  const activation = (key: string) => {
    const v = Number(seen.get(key));
    const name = Number.isInteger(v) ? MULTINEAT_ACTIVATION_ORDER[v] : undefined;
    if (name === undefined) throw new MultiNeatParseError(0, `${key} ${seen.get(key)} is not a MultiNEAT activation (0..13)`);
    return name;
  };
  const maxWeight = Number(seen.get('m_max_weight_and_bias'));
  if (!(maxWeight > 0)) throw new MultiNeatParseError(0, `m_max_weight_and_bias must be > 0, found ${maxWeight}`);
  const links = { ...ALL_LINKS };
  for (const [key, field] of Object.entries(FLAG_KEYS)) links[field] = seen.get(key) === '1';
  return {
    maxWeight,
    hiddenActivation: activation('m_hidden_nodes_activation'),
    outputActivation: activation('m_output_nodes_activation'),
    links,
    passesPerTick: SUBSTRATE_PASSES,
  };
}
