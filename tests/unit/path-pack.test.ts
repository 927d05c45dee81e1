/**
 * The path integrator's keys, from text to packed fields: every `integrator path` setting reaches
 * its layout field as linear values (colours decoded from sRGB, powers and intensities applied,
 * roughness squared, exposure as 2^EV), the buffer is the image, a Live edit's repack carries the
 * fields, and a Whitted scene packs as before with those fields all 0.
 */

import { describe, expect, it } from 'vitest';
import { buildSceneWith, resizedSettings } from '../../src/scene-lang/index.ts';
import { HEADER_FIELDS, Header, ITEM_STRIDE, IntegratorTag, ItemField, LIGHT_STRIDE, LightField } from '../../src/tracer/layout.ts';
import { packScene, sizedSceneOf } from '../../src/tracer/index.ts';
import { sceneViews } from '../../src/tracer/pack/packed-scene.ts';
import { repackScene } from '../../src/tracer/pack/repack.ts';
import { srgbToLinear } from '../../src/tracer/colour-space.ts';
import { buildClean } from '../support/scenes.ts';

/** sRGB 0x80 decoded: the IEC 61966-2-1 curve at 128/255. */
const HALF_BYTE_LINEAR = 0.21586050011389926;
/** sRGB 0xFF decoded is 1; 0x33 (0.2) decoded. */
const BYTE_33_LINEAR = 0.033104766570885055;

const triple = (array: Float64Array, at: number) => [array[at], array[at + 1], array[at + 2]];

const PATH_SCENE = `global {
 width 40
 height 30
 integrator path
 spp 256
 bounces 5
 sky 808080
 sky_power 3
 exposure -1.5
 highdef 2
}
eye {
 coords -100 0 0
 aperture 0.5
 focus 120
}
light {
 coords 0 0 50
 color FF8033
 power 2000
}
item {
 type sphere
 color 808080
 color2 FF0033
 intensity 150
 emit 808080
 emit_power 2
 roughness 30
 reflect 50
}
item {
 type plane
 color 336699
}
`;

describe('integrator path packs its keys as linear values', () => {
  const { packed } = buildClean(PATH_SCENE);
  const views = sceneViews(packed);
  const header = views.header;

  it('writes the header: integrator, spp, bounces, sky radiance, 2^exposure, the thin lens', () => {
    expect(header[Header.Integrator]).toBe(IntegratorTag.Path);
    expect(header[Header.SamplesPerPixel]).toBe(256);
    expect(header[Header.PathBounces]).toBe(5);
    for (const channel of triple(header, Header.Sky)) expect(channel).toBeCloseTo(3 * HALF_BYTE_LINEAR, 14);
    expect(header[Header.ExposureScale]).toBeCloseTo(2 ** -1.5, 15);
    expect(header[Header.LensRadius]).toBe(0.5);
    expect(header[Header.FocusDistance]).toBe(120);
  });

  it('traces one buffer sample per pixel whatever highdef says', () => {
    expect(header[Header.BufferWidth]).toBe(40);
    expect(header[Header.BufferHeight]).toBe(30);
    expect(header[Header.BufferScale]).toBe(1);
    expect(header[Header.RaysPerSample]).toBe(1);
    expect(header[Header.Refines]).toBe(0);
  });

  it('reads back as a path traced scene for sizing, whose export traces the image\'s size whatever highdef it asks', () => {
    const sized = sizedSceneOf(packed);
    expect(sized.integrator).toBe('path');
    const settings = resizedSettings(sized, { size: { scale: 2 }, supersample: 4 });
    expect(settings).toMatchObject({ width: 80, height: 60, supersample: 4 });
    expect(sizedSceneOf(buildClean(PATH_SCENE.replace('integrator path', '')).packed).integrator).toBeUndefined();
  });

  it('writes a light\'s radiant intensity: its decoded colour × power', () => {
    const intensity = triple(views.lights, LightField.RadiantIntensity);
    expect(intensity[0]).toBeCloseTo(2000, 10);
    expect(intensity[1]).toBeCloseTo(2000 * srgbToLinear(0x80 / 255), 10);
    expect(intensity[2]).toBeCloseTo(2000 * BYTE_33_LINEAR, 10);
  });

  it('writes an item\'s emission (emit 808080 × 2 → 2·0.21586…), GGX α = (R/100)², and albedos clamped to 1', () => {
    const sphere = 0;
    const at = sphere * ITEM_STRIDE;
    for (const channel of triple(views.items, at + ItemField.Emission)) expect(channel).toBeCloseTo(2 * HALF_BYTE_LINEAR, 14);
    expect(views.items[at + ItemField.Roughness]).toBeCloseTo(0.09, 15);
    // colour 808080 × intensity 150%.
    for (const channel of triple(views.items, at + ItemField.Albedo)) expect(channel).toBeCloseTo(1.5 * HALF_BYTE_LINEAR, 14);
    // color2 FF0033 × 150%: the red channel is clamped to 1.
    expect(triple(views.items, at + ItemField.Albedo2)).toEqual([1, 0, expect.closeTo(1.5 * BYTE_33_LINEAR, 14)]);
  });

  it('leaves an item without emit dark, with its default color2 (1 − color) decoded', () => {
    const at = 1 * ITEM_STRIDE;
    expect(triple(views.items, at + ItemField.Emission)).toEqual([0, 0, 0]);
    expect(views.items[at + ItemField.Roughness]).toBe(0);
    expect(views.items[at + ItemField.Albedo]).toBeCloseTo(BYTE_33_LINEAR, 14);
    expect(views.items[at + ItemField.Albedo2]).toBeCloseTo(srgbToLinear(1 - 0x33 / 255), 14);
  });

  it('focuses at distscreen when focus is not given', () => {
    const defaults = sceneViews(buildClean('global {\n integrator path\n distscreen 700\n}\nitem {\n type sphere\n}\n').packed).header;
    expect(defaults[Header.FocusDistance]).toBe(700);
    expect(defaults[Header.LensRadius]).toBe(0);
    expect(defaults[Header.SamplesPerPixel]).toBe(64);
    expect(defaults[Header.PathBounces]).toBe(8);
    expect(triple(defaults, Header.Sky)).toEqual([0, 0, 0]);
    expect(defaults[Header.ExposureScale]).toBe(1);
  });
});

describe('a Whitted scene', () => {
  it('leaves every path field 0, even where it gives the path keys', () => {
    const { packed } = buildClean(PATH_SCENE.replace('integrator path', 'integrator whitted'));
    const views = sceneViews(packed);
    for (let field = Header.Integrator; field < HEADER_FIELDS; field++) expect(views.header[field]).toBe(0);
    expect(views.header[Header.BufferWidth]).toBe(80);
    for (let k = LightField.RadiantIntensity; k < LIGHT_STRIDE; k++) expect(views.lights[k]).toBe(0);
    for (let item = 0; item < 2; item++) {
      for (let k = ItemField.Emission; k < ITEM_STRIDE; k++) expect(views.items[item * ITEM_STRIDE + k]).toBe(0);
    }
  });
});

describe('the repack of a Live edit', () => {
  // A flat list: two items make no hierarchy, which a repack would build afresh.
  const flat = { hierarchy: false };
  const pack = (text: string) => {
    const scene = buildSceneWith(text).scene!;
    return { scene, packed: packScene(scene, flat) };
  };
  const bytes = (packed: { buffer: ArrayBufferLike; byteOffset: number; byteLength: number }) =>
    new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength);

  it.each([
    ['emit_power 2', 'emit_power 5'],
    ['roughness 30', 'roughness 80'],
    ['emit 808080', 'emit 00FF00'],
    ['power 2000', 'power 10'],
    ['sky_power 3', 'sky_power 0.5'],
    ['integrator path', 'integrator whitted'],
  ])('carries the path fields: %s → %s gives the bytes of a fresh packing', (from, to) => {
    const previous = pack(PATH_SCENE);
    const next = buildSceneWith(PATH_SCENE.replace(from, to)).scene!;
    const repacked = repackScene(previous, next, flat);
    expect(repacked.rewrittenItems).not.toBeNull();
    expect(bytes(repacked)).toEqual(bytes(packScene(next, flat)));
    expect(bytes(repacked)).not.toEqual(bytes(previous.packed));
  });

  it('and back from whitted to path', () => {
    const whitted = PATH_SCENE.replace('integrator path', 'integrator whitted').replace('highdef 2', 'highdef 1');
    const previous = pack(whitted);
    const next = buildSceneWith(PATH_SCENE.replace('highdef 2', 'highdef 1')).scene!;
    const repacked = repackScene(previous, next, flat);
    expect(repacked.rewrittenItems).toBe(2);
    expect(bytes(repacked)).toEqual(bytes(packScene(next, flat)));
  });
});
