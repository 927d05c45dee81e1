/**
 * The diagnostics of the path integrator's keys, each with its line and column: the bounds of
 * every new key, a path-only key in a Whitted scene, and in a path traced scene each 2012 feature
 * it ignores or reads otherwise, one warning per entry.
 */

import { describe, expect, it } from 'vitest';
import { buildSceneWith } from '../../src/scene-lang/index.ts';
import { MAX_EXPOSURE, MAX_PATH_BOUNCES, MAX_POWER, MAX_SAMPLES_PER_PIXEL, keySpec } from '../../src/scene-lang/keys.ts';
import { PATH_ONLY_KEYS } from '../../src/scene-lang/integrator-checks.ts';
import { located } from '../support/scenes.ts';

const SPHERE = 'item {\n type sphere\n}\n';
const diagnose = (text: string) => located(buildSceneWith(text).diagnostics);

describe('the bounds of the path keys', () => {
  it.each([
    ['global', 'spp 0', `spp must be between 1 and ${MAX_SAMPLES_PER_PIXEL}, got 0`, 6, 7],
    ['global', 'spp 65537', `spp must be between 1 and ${MAX_SAMPLES_PER_PIXEL}, got 65537`, 6, 11],
    ['global', 'spp 2.5', 'spp expects 1 whole number, got "2.5"', 6, 9],
    ['global', 'bounces -1', `bounces must be between 0 and ${MAX_PATH_BOUNCES}, got -1`, 10, 12],
    ['global', 'bounces 65', `bounces must be between 0 and ${MAX_PATH_BOUNCES}, got 65`, 10, 12],
    ['global', 'sky_power -1', `sky_power must be between 0 and ${MAX_POWER}, got -1`, 12, 14],
    ['global', 'sky_power 2e9', `sky_power must be between 0 and ${MAX_POWER}, got 2e9`, 12, 15],
    ['global', 'exposure 21', `exposure must be between -${MAX_EXPOSURE} and ${MAX_EXPOSURE}, got 21`, 11, 13],
    ['global', 'exposure -21', `exposure must be between -${MAX_EXPOSURE} and ${MAX_EXPOSURE}, got -21`, 11, 14],
    ['global', 'sky 12345', 'sky expects a colour RRGGBB (six hex digits), got "12345"', 6, 11],
    ['eye', 'aperture -0.5', 'aperture must be at least 0, got -0.5', 11, 15],
    ['eye', 'focus 0', 'focus must be at least 1e-9, got 0', 8, 9],
    ['light', 'power -3', `power must be between 0 and ${MAX_POWER}, got -3`, 8, 10],
    ['item', 'emit_power -1', `emit_power must be between 0 and ${MAX_POWER}, got -1`, 13, 15],
    ['item', 'roughness 101', 'roughness must be between 0 and 100, got 101', 12, 15],
    ['item', 'roughness -1', 'roughness must be between 0 and 100, got -1', 12, 14],
    ['item', 'emit 00GG00', 'emit expects a colour RRGGBB (six hex digits), got "00GG00"', 7, 13],
  ])('%s %s is an error at its value', (block, entry, message, from, to) => {
    const body = block === 'item' ? ` type sphere\n ${entry}` : ` ${entry}`;
    const line = block === 'item' ? 3 : 2;
    const text = `global {\n integrator path\n}\n${block} {\n${body}\n}\n${block === 'item' ? '' : SPHERE}`;
    const errors = diagnose(text.replace('global {\n integrator path\n}\n', block === 'global' ? '' : 'global {\n integrator path\n}\n'));
    const at = block === 'global' ? line : line + 3;
    expect(errors.filter((d) => d.startsWith('error'))).toEqual([`error ${at}:${from}-${to} ${message}`]);
  });

  it('accepts each bound itself', () => {
    const text =
      `global {\n integrator path\n spp ${MAX_SAMPLES_PER_PIXEL}\n bounces 0\n sky_power ${MAX_POWER}\n exposure -${MAX_EXPOSURE}\n}\n` +
      'eye {\n aperture 0\n focus 1e-9\n}\nlight {\n power 0\n}\nitem {\n type sphere\n emit FFFFFF\n emit_power 0\n roughness 100\n}\n';
    expect(diagnose(text)).toEqual([]);
  });

  it('the table gives every path key a checked range', () => {
    for (const [block, keys] of Object.entries(PATH_ONLY_KEYS)) {
      for (const key of keys!) {
        const spec = keySpec(block as 'global', key)!;
        if (spec.kind === 'colour') continue;
        expect(spec.min, `${block}.${key}`).toBeDefined();
      }
    }
  });
});

describe('a path-only key in a Whitted scene', () => {
  it('warns once for each, at the entry, that it is read only with integrator path', () => {
    const text =
      'global {\n spp 16\n bounces 3\n sky 808080\n sky_power 2\n exposure 1\n}\n' +
      'eye {\n aperture 1\n focus 300\n}\nlight {\n power 5\n}\nitem {\n type sphere\n emit FF0000\n emit_power 4\n roughness 20\n}\n';
    const why = 'is read only with integrator path; this scene is traced with integrator whitted';
    expect(diagnose(text)).toEqual([
      `warning 2:2-8 spp ${why}`,
      `warning 3:2-11 bounces ${why}`,
      `warning 4:2-12 sky ${why}`,
      `warning 5:2-13 sky_power ${why}`,
      `warning 6:2-12 exposure ${why}`,
      `warning 9:2-12 aperture ${why}`,
      `warning 10:2-11 focus ${why}`,
      `warning 13:2-9 power ${why}`,
      `warning 17:2-13 emit ${why}`,
      `warning 18:2-14 emit_power ${why}`,
      `warning 19:2-14 roughness ${why}`,
    ]);
  });

  it('also with integrator whitted written out, and not at all with integrator path', () => {
    expect(diagnose(`global {\n integrator whitted\n spp 16\n}\n${SPHERE}`)).toEqual([
      'warning 3:2-8 spp is read only with integrator path; this scene is traced with integrator whitted',
    ]);
    expect(diagnose(`global {\n integrator path\n spp 16\n}\n${SPHERE}`)).toEqual([]);
  });

  it('warns at the entry the compiler reads, once, when a key is given twice', () => {
    expect(diagnose('global {\n spp 16\n spp 32\n}\n' + SPHERE)).toEqual([
      'warning 2:2-5 spp is given again on line 3; the last one counts',
      'warning 3:2-8 spp is read only with integrator path; this scene is traced with integrator whitted',
    ]);
  });
});

describe('2012 features in a path traced scene', () => {
  const PATH = 'global {\n integrator path\n';

  it('says the ambient light, max_reflect and the sampling keys are ignored, once each, and which key to use', () => {
    const text = `${PATH} l_color FFFFFF\n l_intensity 20\n max_reflect 5\n highdef 2 4\n sampling adaptive\n sampling_threshold 4\n}\n${SPHERE}`;
    expect(diagnose(text)).toEqual([
      'warning 3:2-16 l_color is ignored with integrator path, which has no flat ambient light: give the scene a sky (and sky_power) instead',
      'warning 4:2-16 l_intensity is ignored with integrator path, which has no flat ambient light: give the scene a sky (and sky_power) instead',
      'warning 5:2-15 max_reflect is ignored with integrator path: bounces sets the most scattering events on a path',
      'warning 6:2-13 highdef is ignored with integrator path: each pixel is one sample of the image, and spp sets how many rays it averages',
      "warning 7:2-19 sampling is ignored with integrator path: the tracer spreads each pixel's spp samples over its square",
      'warning 8:2-22 sampling_threshold is ignored with integrator path: every pixel gets spp samples',
    ]);
  });

  it('says brightness is ignored, checkerboards and noise are albedo, intensity above 100 is clamped, portals lose their rims', () => {
    const text =
      `${PATH}}\n` +
      'item {\n type sphere\n brightness 30\n intensity 150\n checkerboard 4\n pnoise 2\n}\n' +
      'item {\n type portal\n portal_id 1\n}\nitem {\n type portal\n portal_id 1\n coords 0 50 0\n intensity 100\n pnoise 0\n}\n';
    expect(diagnose(text)).toEqual([
      'warning 6:2-15 brightness is ignored with integrator path: a surface gives back only the light it receives (give it emit to make it glow)',
      'warning 7:2-15 intensity above 100 scales the albedo with integrator path, and each channel is clamped to 1: a surface cannot give back more light than it receives',
      'warning 8:2-16 checkerboard is read as the albedo with integrator path: its two colours are decoded from sRGB to linear and scaled by intensity',
      'warning 9:2-10 pnoise is read as the albedo with integrator path: the colours it blends are decoded from sRGB to linear and scaled by intensity',
      "warning 12:2-13 a portal's rim is ignored with integrator path",
      "warning 16:2-13 a portal's rim is ignored with integrator path",
    ]);
  });

  it('says a texture is albedo decoded from sRGB', () => {
    const { diagnostics } = buildSceneWith(`${PATH}}\nitem {\n type plane\n tex wood.png\n}\n`);
    expect(located(diagnostics)).toContain(
      'warning 6:2-14 tex is read as the albedo with integrator path: its texels are decoded from sRGB to linear and scaled by intensity',
    );
  });

  it('says emit_power without emit has no effect, and nothing of a plain path scene', () => {
    expect(diagnose(`${PATH}}\nitem {\n type sphere\n emit_power 3\n}\n`)).toEqual([
      'warning 6:2-14 emit_power has no effect without emit: give the item the colour it emits',
    ]);
    expect(diagnose(`${PATH} spp 4\n sky FFFFFF\n}\nitem {\n type sphere\n emit FFFFFF\n emit_power 3\n roughness 10\n}\n`)).toEqual([]);
  });
});
