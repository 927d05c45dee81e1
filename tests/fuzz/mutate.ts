/**
 * Seeded mutations of scene text. Every case is a pure function of (seed, case index), so a
 * case found in a long run can be regenerated anywhere from its two numbers.
 */

import { BLOCKS, KEYS } from '../../src/scene-lang/index.ts';

/** A small seeded generator (mulberry32): uniform 32-bit steps, reproducible on every host. */
export class Random {
  private state: number;

  constructor(seed: number) {
    this.state = seed >>> 0;
  }

  /** A uniform integer in [0, 2³²). */
  next(): number {
    this.state = (this.state + 0x6d2b79f5) >>> 0;
    let t = this.state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return (t ^ (t >>> 14)) >>> 0;
  }

  /** A uniform integer in [0, n). */
  below(n: number): number {
    return n <= 0 ? 0 : this.next() % n;
  }

  pick<T>(list: readonly T[]): T {
    return list[this.below(list.length)];
  }

  chance(p: number): boolean {
    return this.next() / 4294967296 < p;
  }
}

/** The generator of case `index` in a run seeded `seed`. */
export function caseRandom(seed: number, index: number): Random {
  let h = (seed ^ 0x9e3779b9) >>> 0;
  h = Math.imul(h ^ index, 0x85ebca6b) >>> 0;
  h = Math.imul(h ^ (h >>> 13), 0xc2b2ae35) >>> 0;
  return new Random(h ^ (h >>> 16));
}

/** Numbers at and past the edges of what a double, a parser and a limit can hold. */
export const EXTREME_NUMBERS: readonly string[] = [
  '0', '-0', '1e308', '-1e308', '1e-320', 'NaN', 'Infinity', '-Infinity', '1e309',
  '9'.repeat(400), `0.${'0'.repeat(398)}1`, `-${'7'.repeat(400)}`,
  '-1', '1e-9', '0.5', '2', '3', '8192', '8193', '65', '101', '25', '1e6', '4294967296', '0x10', '1_000', '.', '-', '+.e5',
];

const NUMBER_TOKEN = /[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?/g;
const KEY_NAMES = [...new Set(KEYS.map((k) => k.key))];
const BLOCK_NAMES = BLOCKS.map((b) => b.name);
/** Every word a `choice` key takes (the shapes, the sampling strategies), from the key table. */
const CHOICE_WORDS = [...new Set(KEYS.flatMap((k) => k.choices ?? []))];
const WORDS = [...KEY_NAMES, ...BLOCK_NAMES, ...CHOICE_WORDS, '{', '}', '#', 'FFFFFF', '000000', 'tex.png', 'missing.png', 'model.obj'];

type Mutation = (text: string, random: Random, others: readonly string[]) => string;

const lines = (text: string) => text.split('\n');

const MUTATIONS: readonly Mutation[] = [
  function deleteLine(text, random) {
    const all = lines(text);
    all.splice(random.below(all.length), 1 + (random.chance(0.2) ? random.below(4) : 0));
    return all.join('\n');
  },
  function duplicateLine(text, random) {
    const all = lines(text);
    const at = random.below(all.length);
    const copies = random.chance(0.1) ? 1 + random.below(40) : 1;
    all.splice(at, 0, ...Array<string>(copies).fill(all[at] ?? ''));
    return all.join('\n');
  },
  function swapNumber(text, random) {
    const matches = [...text.matchAll(NUMBER_TOKEN)];
    if (matches.length === 0) return text;
    const match = random.pick(matches);
    const at = match.index ?? 0;
    return text.slice(0, at) + random.pick(EXTREME_NUMBERS) + text.slice(at + match[0].length);
  },
  function randomBytes(text, random) {
    const at = random.below(text.length + 1);
    let junk = '';
    const count = 1 + random.below(random.chance(0.1) ? 200 : 8);
    for (let i = 0; i < count; i++) {
      // Mostly bytes 0–255 (as a Latin-1 decoder would give them), sometimes lone surrogates and other code units.
      junk += String.fromCharCode(random.chance(0.9) ? random.below(256) : random.below(0x10000));
    }
    return text.slice(0, at) + junk + text.slice(at);
  },
  function mixLineEnds(text, random) {
    return text.replace(/\r?\n/g, (end) => (random.chance(0.5) ? random.pick(['\r', '\r\n', '\n', '\n\r', '\r\r\n']) : end));
  },
  function truncate(text, random) {
    return text.slice(0, random.below(text.length + 1));
  },
  function crossSplice(text, random, others) {
    const other = random.pick(others) ?? '';
    const a = lines(text);
    const b = lines(other);
    if (random.chance(0.5)) return [...a.slice(0, random.below(a.length + 1)), ...b.slice(random.below(b.length + 1))].join('\n');
    // Mid-line too: a splice can cut a token or a brace in two.
    return text.slice(0, random.below(text.length + 1)) + other.slice(random.below(other.length + 1));
  },
  function insertKey(text, random) {
    const all = lines(text);
    const values = Array.from({ length: random.below(7) }, () =>
      random.chance(0.5) ? random.pick(EXTREME_NUMBERS) : random.chance(0.5) ? String(random.below(100) - 20) : random.pick(WORDS),
    );
    all.splice(random.below(all.length + 1), 0, ` ${random.pick(KEY_NAMES)} ${values.join(' ')}`);
    return all.join('\n');
  },
  function replaceWord(text, random) {
    const words = [...text.matchAll(/[A-Za-z_]+/g)];
    if (words.length === 0) return text;
    const word = random.pick(words);
    const at = word.index ?? 0;
    return text.slice(0, at) + random.pick(WORDS) + text.slice(at + word[0].length);
  },
  function insertBraces(text, random) {
    const at = random.below(text.length + 1);
    return text.slice(0, at) + random.pick(['{', '}', '}\n', '{\n', 'item {', 'group {', '}}', '{{', '\n}\n']) + text.slice(at);
  },
];

/** Case `index` of a run seeded `seed`: one to four mutations of one of the seeds. */
export function makeCase(seeds: readonly string[], seed: number, index: number): string {
  const random = caseRandom(seed, index);
  let text = random.pick(seeds);
  const rounds = 1 + random.below(4);
  for (let i = 0; i < rounds; i++) text = random.pick(MUTATIONS)(text, random, seeds);
  return text;
}
