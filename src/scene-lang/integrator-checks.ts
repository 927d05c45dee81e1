/**
 * The warnings of the light transport (`global.integrator`): a key that only `integrator path`
 * reads, given in a Whitted scene; and in a path traced scene, each 2012 feature it ignores or
 * reads otherwise, saying which. One warning per entry, at the entry the compiler reads (the last
 * valid one of its block), as the other warnings of meaning are.
 */

import { lastEntry, type Block, type SceneAst } from './ast.ts';
import type { DiagnosticSink } from './diagnostics.ts';
import type { BlockName, IntegratorName } from './keys.ts';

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

/** Warns of the keys the scene's integrator does not read as written (see the file's comment). */
export function warnOfIntegratorKeys(ast: SceneAst, integrator: IntegratorName, sink: DiagnosticSink): void {
  for (const block of ast.blocks) {
    if (block.name === 'group') continue;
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
    sink.warning(type.span.from, type.span.to, 'a portal\'s rim is ignored with integrator path');
  }
  const power = lastEntry(block, 'emit_power');
  if (power && !lastEntry(block, 'emit')) {
    sink.warning(power.span.from, power.span.to, 'emit_power has no effect without emit: give the item the colour it emits');
  }
}
