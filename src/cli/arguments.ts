/**
 * The command line of rt-render: its commands and a table of options, from which both the
 * parser and the usage text are made, so an option is added in one place (a row of `OPTIONS`).
 */

import { defaultWorkerCount } from '../node/node-pool.ts';
import { parseShard, type Shard } from '../node/shards.ts';
import { TRACE_ENGINES, defaultEngine, engineAvailable, isTraceEngine, type TraceEngine } from '../tracer/kernel/engine.ts';
import { MAX_IMAGE_SIDE, MAX_SAMPLES_PER_PIXEL, type ImageSize } from '../scene-lang/index.ts';

/** `render` (the default: no command word), `check` against goldens, `merge` shard parts. */
export type Command = 'render' | 'check' | 'merge';
const COMMANDS: readonly Command[] = ['render', 'check', 'merge'];

/** A parsed command line: the command, its inputs and every option's value. */
export interface Options {
  readonly command: Command;
  /** Scenes (files, folders, globs) for render and check; part files for merge. */
  readonly inputs: string[];
  output?: string;
  outDir?: string;
  workers: number;
  /** The kernel's build the workers trace with. */
  engine: TraceEngine;
  readonly textureFolders: string[];
  /** `--scale K` or `--width N`: render each scene at this size, its framing kept (see `resizeScene`). */
  size?: ImageSize;
  /** `--spp N`: a path traced scene accumulates N samples per pixel instead of its `spp`. */
  spp?: number;
  quiet: boolean;
  progress: boolean;
  shard?: Shard;
  golden?: string;
  threshold: number;
  maxDiffPixels?: number;
  maxDiffRatio?: number;
  update: boolean;
  report?: string;
  junit?: string;
  help: boolean;
}

interface OptionSpec {
  /** Short and long spellings, as typed. */
  readonly names: readonly string[];
  /** The value's placeholder in the usage; absent for a flag. */
  readonly value?: string;
  readonly commands: readonly Command[];
  /** Its line in the usage, or one per command where it means something else in each. */
  readonly help: string | Readonly<Partial<Record<Command, string>>>;
  /** Stores the value (a flag gets ''), or returns why it is not one. */
  readonly apply: (options: Options, value: string) => string | void;
}

const RENDERING: readonly Command[] = ['render', 'check'];
const ALL = COMMANDS;

/** A number from `low` to `high` (whole when `whole`), or why not. */
function numberIn(name: string, text: string, low: number, high: number, whole: boolean): number | string {
  const value = text.trim() === '' ? NaN : Number(text);
  if (!Number.isFinite(value) || value < low || value > high || (whole && !Number.isInteger(value))) {
    return `${name} expects a ${whole ? 'whole ' : ''}number from ${low} to ${high}, got ${JSON.stringify(text)}`;
  }
  return value;
}

/** Every option, for every command it belongs to. */
export const OPTIONS: readonly OptionSpec[] = [
  {
    names: ['-o', '--output'],
    value: 'FILE',
    commands: ['render', 'merge'],
    help: { render: 'where to write the PNG (one scene), or the part file with --shard', merge: 'where to write the merged PNG (required)' },
    apply: (o, v) => void (o.output = v),
  },
  {
    names: ['--out-dir'],
    value: 'DIR',
    commands: ['render'],
    help: 'render every scene to DIR/NAME.png (made if missing)',
    apply: (o, v) => void (o.outDir = v),
  },
  {
    names: ['--golden'],
    value: 'DIR',
    commands: ['check'],
    help: 'compare each scene with DIR/NAME.png (required)',
    apply: (o, v) => void (o.golden = v),
  },
  {
    names: ['--threshold'],
    value: 'T',
    commands: ['check'],
    help: 'a pixel differs when a channel differs by more than T, 0 to 255 (default 0)',
    apply: (o, v) => {
      const value = numberIn('--threshold', v, 0, 255, false);
      if (typeof value === 'string') return value;
      o.threshold = value;
    },
  },
  {
    names: ['--max-diff-pixels'],
    value: 'N',
    commands: ['check'],
    help: 'how many pixels may differ (default 0)',
    apply: (o, v) => {
      const value = numberIn('--max-diff-pixels', v, 0, Number.MAX_SAFE_INTEGER, true);
      if (typeof value === 'string') return value;
      o.maxDiffPixels = value;
    },
  },
  {
    names: ['--max-diff-ratio'],
    value: 'R',
    commands: ['check'],
    help: 'or what share of the pixels may differ, 0 to 1',
    apply: (o, v) => {
      const value = numberIn('--max-diff-ratio', v, 0, 1, false);
      if (typeof value === 'string') return value;
      o.maxDiffRatio = value;
    },
  },
  {
    names: ['-u', '--update'],
    commands: ['check'],
    help: 'write the goldens that are missing or fail, instead of failing',
    apply: (o) => void (o.update = true),
  },
  {
    names: ['--report'],
    value: 'DIR',
    commands: ['check'],
    help: 'write actual, expected and diff PNGs of each failure and an index.html to DIR',
    apply: (o, v) => void (o.report = v),
  },
  {
    names: ['--junit'],
    value: 'FILE',
    commands: ['check'],
    help: 'write JUnit XML (one test case per scene) to FILE',
    apply: (o, v) => void (o.junit = v),
  },
  {
    names: ['--shard'],
    value: 'I/N',
    commands: ['render'],
    help: 'trace only shard I of N of the frame\'s tiles, into the part file -o names',
    apply: (o, v) => {
      const shard = parseShard(v);
      if (typeof shard === 'string') return shard;
      o.shard = shard;
    },
  },
  {
    names: ['-w', '--workers'],
    value: 'N',
    commands: RENDERING,
    help: `worker threads (default: one per core, here ${defaultWorkerCount()})`,
    apply: (o, v) => {
      const value = numberIn('--workers', v, 1, 256, true);
      if (typeof value === 'string') return value;
      o.workers = value;
    },
  },
  {
    names: ['-e', '--engine'],
    value: 'NAME',
    commands: RENDERING,
    help: `${TRACE_ENGINES.join(', ')}: the kernel's build the workers trace with, all giving the same bytes (default: the fastest this host runs, here ${defaultEngine()})`,
    apply: (o, v) => {
      if (!isTraceEngine(v)) return `--engine expects one of ${TRACE_ENGINES.join(', ')}, got ${JSON.stringify(v)}`;
      if (!engineAvailable(v)) return `--engine ${v} cannot run here (this host's WebAssembly lacks what it needs); the fastest it runs is ${defaultEngine()}`;
      o.engine = v;
    },
  },
  {
    names: ['--scale'],
    value: 'K',
    commands: RENDERING,
    help: 'render at K times the scene\'s width and height (2 for twice as wide), distscreen scaled too so the framing stays',
    apply: (o, v) => {
      const value = numberIn('--scale', v, 0, MAX_IMAGE_SIDE, false);
      if (typeof value === 'string' || value === 0) return `--scale expects a number above 0 and at most ${MAX_IMAGE_SIDE}, got ${JSON.stringify(v)}`;
      if (o.size) return 'give --scale or --width, not both';
      o.size = { scale: value };
    },
  },
  {
    names: ['--width'],
    value: 'N',
    commands: RENDERING,
    help: `render N pixels wide (1 to ${MAX_IMAGE_SIDE}), the height following the scene's aspect and distscreen scaled so the framing stays`,
    apply: (o, v) => {
      const value = numberIn('--width', v, 1, MAX_IMAGE_SIDE, true);
      if (typeof value === 'string') return value;
      if (o.size) return 'give --scale or --width, not both';
      o.size = { width: value };
    },
  },
  {
    names: ['--spp'],
    value: 'N',
    commands: RENDERING,
    help: `samples per pixel a path traced scene (integrator path) accumulates, 1 to ${MAX_SAMPLES_PER_PIXEL}, instead of its spp`,
    apply: (o, v) => {
      const value = numberIn('--spp', v, 1, MAX_SAMPLES_PER_PIXEL, true);
      if (typeof value === 'string') return value;
      o.spp = value;
    },
  },
  {
    names: ['-t', '--textures'],
    value: 'DIR',
    commands: RENDERING,
    help: 'also read textures and meshes from inside DIR (may be given more than once)',
    apply: (o, v) => void o.textureFolders.push(v),
  },
  {
    names: ['-q', '--quiet'],
    commands: ALL,
    help: 'print diagnostics and failures only: no summary lines, no progress',
    apply: (o) => void (o.quiet = true),
  },
  {
    names: ['--progress'],
    commands: RENDERING,
    help: 'show the progress line even when stderr is not a terminal',
    apply: (o) => void (o.progress = true),
  },
  { names: ['-h', '--help'], commands: ALL, help: 'show this help', apply: (o) => void (o.help = true) },
];

const SYNOPSIS: Record<Command, string> = {
  render: `usage: rt-render SCENE.rt -o OUT.png [--workers N] [--textures DIR]… [--engine NAME]
       rt-render SCENE… --out-dir DIR [options]
       rt-render SCENE.rt --shard I/N -o PART.bin [options]
       rt-render check SCENE… --golden DIR [options]      (rt-render check --help)
       rt-render merge PART… -o OUT.png                    (rt-render merge --help)
       (in the rt-studio repository: npm run render -- SCENE.rt -o OUT.png …)

Renders scenes to width × height PNGs on one pool of worker threads. A SCENE may be a file, a
folder (every .rt file in it) or a quoted glob ("scenes/**/*.rt"). Texture and mesh paths resolve
relative to the scene file, and are read only from inside the scene's folder or a folder named
with --textures. Exit status: 0 all written, 1 a scene had errors (every scene is still tried),
2 bad arguments.`,
  check: `usage: rt-render check SCENE… --golden DIR [--threshold T] [--max-diff-pixels N | --max-diff-ratio R]
                        [--update] [--report DIR] [--junit FILE] [options]

Renders each scene and compares it with DIR/NAME.png, its golden image. Exit status: 0 every
scene passes, 1 any fails (or has errors), 2 bad arguments.`,
  merge: `usage: rt-render merge PART… -o OUT.png

Assembles the part files of rt-render --shard I/N, in any order, into the PNG a whole render
writes, byte for byte. A missing, repeated or mismatched part is an error that names it.`,
};

/** The usage text of a command, options from the table. */
export function usage(command: Command): string {
  const rows = OPTIONS.filter((spec) => spec.commands.includes(command)).map((spec) => [
    `${spec.names.join(', ')}${spec.value ? ` ${spec.value}` : ''}`,
    typeof spec.help === 'string' ? spec.help : (spec.help[command] ?? ''),
  ]);
  const width = Math.max(...rows.map(([left]) => left.length));
  return `${SYNOPSIS[command]}\n\n${rows.map(([left, help]) => `  ${left.padEnd(width)}  ${help}`).join('\n')}`;
}

const byName = new Map<string, OptionSpec>(OPTIONS.flatMap((spec) => spec.names.map((name) => [name, spec] as const)));

/**
 * The options of a command line, or a message for a bad one (its usage follows it). Values may
 * be given as `--name value` or `--name=value`; after `--` every argument is an input.
 */
export function parseArguments(argv: readonly string[]): Options | { readonly error: string; readonly command: Command } {
  const first = argv[0];
  const command: Command = first === 'check' || first === 'merge' ? first : 'render';
  const options: Options = { command, inputs: [], workers: defaultWorkerCount(), engine: defaultEngine(), textureFolders: [], quiet: false, progress: false, threshold: 0, update: false, help: false };
  const fail = (error: string) => ({ error, command });
  let onlyInputs = false;
  for (let i = command === 'render' && first !== 'render' ? 0 : 1; i < argv.length; i++) {
    const arg = argv[i];
    if (onlyInputs || arg === '-' || !arg.startsWith('-')) {
      options.inputs.push(arg);
      continue;
    }
    if (arg === '--') {
      onlyInputs = true;
      continue;
    }
    const equals = arg.startsWith('--') ? arg.indexOf('=') : -1;
    const name = equals > 0 ? arg.slice(0, equals) : arg;
    const spec = byName.get(name);
    if (!spec) return fail(`unknown option ${name}`);
    if (!spec.commands.includes(command)) {
      const owners = spec.commands.map((c) => (c === 'render' ? 'rt-render' : `rt-render ${c}`)).join(' and ');
      return fail(`${name} is an option of ${owners}, not of ${command === 'render' ? 'rt-render' : `rt-render ${command}`}`);
    }
    let value = '';
    if (spec.value) {
      const next = equals > 0 ? arg.slice(equals + 1) : argv[++i];
      if (next === undefined || (equals < 0 && next.startsWith('-') && next !== '-' && !/^-\d/.test(next))) return fail(`${name} expects ${spec.value}`);
      value = next;
    } else if (equals > 0) return fail(`${name} takes no value`);
    const problem = spec.apply(options, value);
    if (problem) return fail(problem);
  }
  if (options.help) return options;
  return checkCombination(options) ?? options;
}

/** What is wrong with a set of options as a whole, or null. */
function checkCombination(o: Options): { readonly error: string; readonly command: Command } | null {
  const fail = (error: string) => ({ error, command: o.command });
  if (o.command === 'merge') {
    if (o.inputs.length === 0) return fail('no part files given');
    if (!o.output) return fail('no output given: add -o OUT.png');
    return null;
  }
  if (o.inputs.length === 0) return fail('no scene given');
  if (o.command === 'check') {
    if (!o.golden) return fail('no golden folder given: add --golden DIR');
    if (o.maxDiffPixels !== undefined && o.maxDiffRatio !== undefined) return fail('give --max-diff-pixels or --max-diff-ratio, not both');
    return null;
  }
  if (o.output && o.outDir) return fail('give -o FILE (one scene) or --out-dir DIR, not both');
  if (!o.output && !o.outDir) return fail(o.shard ? 'no output given: add -o PART.bin' : 'no output given: add -o OUT.png (one scene) or --out-dir DIR');
  if (o.shard && o.outDir) return fail('--shard renders one scene\'s share into one part file: use -o PART.bin, not --out-dir');
  return null;
}
