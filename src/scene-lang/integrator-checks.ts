/**
 * The warnings of the light transport (`global.integrator`): a key that only `integrator path`
 * reads, given in a Whitted scene; and in a path traced scene, each 2012 feature it ignores or
 * reads otherwise, saying which. One warning per entry, at the entry the compiler reads (the last
 * valid one of its block), as the other warnings of meaning are.
 */

import { ParsedBlock, keyIdOf, lastEntry, type Block, type SceneAst } from './ast.ts';
import type { DiagnosticSink } from './diagnostics.ts';
import { KEYS, type BlockName, type IntegratorName } from './keys.ts';

/** The keys only `integrator path` reads, by block. */
export const PATH_ONLY_KEYS: Readonly<Partial<Record<BlockName, readonly string[]>>> = {
  global: ['spp', 'bounces', 'sky', 'sky_power', 'exposure'],
  eye: ['aperture', 'focus'],
  light: ['power'],
  item: ['emit', 'emit_power', 'roughness'],
};

/** What `integrator path` makes of the 2012 keys it does not read as the Whitted tracer does. */
const PATH_READINGS: Readonly<Partial<Record<BlockName, Readonly<Record<string, string>>>>> = {
  global: {
    l_color: 'is ignored with integrator path, which has no flat ambient light: give the scene a sky (and sky_power) instead',
    l_intensity: 'is ignored with integrator path, which has no flat ambient light: give the scene a sky (and sky_power) instead',
    max_reflect: 'is ignored with integrator path: bounces sets the most scattering events on a path',
    highdef: 'is ignored with integrator path: each pixel is one sample of the image, and spp sets how many rays it averages',
    sampling: 'is ignored with integrator path: the tracer spreads each pixel\'s spp samples over its square',
    sampling_threshold: 'is ignored with integrator path: every pixel gets spp samples',
  },
  item: {
    brightness: 'is ignored with integrator path: a surface gives back only the light it receives (give it emit to make it glow)',
    tex: 'is read as the albedo with integrator path: its texels are decoded from sRGB to linear and scaled by intensity',
    checkerboard: 'is read as the albedo with integrator path: its two colours are decoded from sRGB to linear and scaled by intensity',
  },
};

/** The keys of an item block that `warnOfPathReadings` reads besides its `PATH_READINGS`. */
const ITEM_PATH_CHECKS = ['pnoise', 'intensity', 'type', 'emit_power'];

/**
 * Per integrator and block, a flag by key id for each key whose entry may be warned of: a parsed
 * block with none of them is passed over in one look at its key ids, without a search per key.
 */
const WATCHED: Readonly<Record<IntegratorName, ReadonlyMap<BlockName, Uint8Array>>> = {
  whitted: watchedKeys((block) => PATH_ONLY_KEYS[block] ?? []),
  path: watchedKeys((block) => [...Object.keys(PATH_READINGS[block] ?? {}), ...(block === 'item' ? ITEM_PATH_CHECKS : [])]),
};

function watchedKeys(keysOf: (block: BlockName) => readonly string[]): Map<BlockName, Uint8Array> {
  const watched = new Map<BlockName, Uint8Array>();
  for (const block of ['global', 'eye', 'light', 'item'] as const) {
    const flags = new Uint8Array(KEYS.length);
    for (const key of keysOf(block)) flags[keyIdOf(block, key)] = 1;
    watched.set(block, flags);
  }
  return watched;
}

/** Whether `block` has an entry (valid or not) of a key `watched` flags; a block not parsed may. */
function mayWarn(block: Block, watched: Uint8Array): boolean {
  if (!(block instanceof ParsedBlock)) return true;
  const { keyId } = block.columns;
  for (let row = block.firstEntry; row < block.firstEntry + block.entryCount; row++) {
    const id = keyId[row];
    if (id >= 0 && watched[id] === 1) return true;
  }
  return false;
}

/** Warns of the keys the scene's integrator does not read as written (see the file's comment). */
export function warnOfIntegratorKeys(ast: SceneAst, integrator: IntegratorName, sink: DiagnosticSink): void {
  const watchedOf = WATCHED[integrator];
  for (const block of ast.blocks) {
    const watched = watchedOf.get(block.name);
    if (!watched || !mayWarn(block, watched)) continue;
    if (integrator === 'whitted') warnOfPathOnlyKeys(block, sink);
    else warnOfPathReadings(block, sink);
  }
}

function warnOfPathOnlyKeys(block: Block, sink: DiagnosticSink): void {
  for (const key of PATH_ONLY_KEYS[block.name] ?? []) {
    const entry = lastEntry(block, key);
    if (entry) sink.warning(entry.span.from, entry.span.to, `${key} is read only with integrator path; this scene is traced with integrator whitted`);
  }
}

function warnOfPathReadings(block: Block, sink: DiagnosticSink): void {
  const readings = PATH_READINGS[block.name];
  if (readings) {
    for (const key in readings) {
      const entry = lastEntry(block, key);
      if (entry) sink.warning(entry.span.from, entry.span.to, `${key} ${readings[key]}`);
    }
  }
  if (block.name !== 'item') return;
  const noise = lastEntry(block, 'pnoise');
  if (noise && noise.numbers[0] !== 0) {
    sink.warning(noise.span.from, noise.span.to, 'pnoise is read as the albedo with integrator path: the colours it blends are decoded from sRGB to linear and scaled by intensity');
  }
  const intensity = lastEntry(block, 'intensity');
  if (intensity && intensity.numbers[0] > 100) {
    sink.warning(
      intensity.span.from,
      intensity.span.to,
      `intensity above 100 scales the albedo with integrator path, and each channel is clamped to 1: a surface cannot give back more light than it receives`,
    );
  }
  const type = lastEntry(block, 'type');
  if (type && type.text === 'portal') {
    sink.warning(type.span.from, type.span.to, 'with integrator path a portal is a plain ellipse of its own material: it does not pass rays to its partner, and its rim is ignored');
  }
  const power = lastEntry(block, 'emit_power');
  if (power && !lastEntry(block, 'emit')) {
    sink.warning(power.span.from, power.span.to, 'emit_power has no effect without emit: give the item the colour it emits');
  }
}
