/**
 * Rendering at another size with the same framing (`resizeScene`, which the page's Export… and
 * the CLI's --scale/--width share): the keys in pixels, the sizes, the limits, and the picture
 * itself, a 2× render box-filtered down by 2 against the 1× render with highdef 2.
 */

import { describe, expect, it } from 'vitest';
import { KEYS, MAX_IMAGE_SIDE, MAX_TRACED_SAMPLES, largestWidth, resizeScene, resizedSettings, type Scene } from '../../src/scene-lang/index.ts';
import { packScene } from '../../src/tracer/index.ts';
import { renderWithWorkers } from '../../src/node/render-file.ts';
import { boxDownsample, compareImages } from '../../src/node/image-compare.ts';
import { buildClean } from '../support/scenes.ts';

const SCENE = `global {
 width 96
 height 72
 distscreen 120
 max_reflect 3
 l_color FFFFFF
 l_intensity 20
}
eye {
 coords -20 0 4
}
light {
 coords -10 10 20
}
item {
 type plane
 coords 0 0 -2
 checkerboard 3
 color 2060C0
}
item {
 type sphere
 coords 0 -3 0
 radius 2
 color E0322C
}
item {
 type sphere
 coords 4 4 1
 radius 3
 reflect 50
}
`;

const sceneOf = (text: string) => buildClean(text).scene;

describe('which keys are in pixels', () => {
  it('are exactly width, height and distscreen, as the language table says', () => {
    // A new key measured in pixels must be scaled by resizeScene too: this fails until it is.
    const inPixels = KEYS.filter((spec) => /in pixels/.test(spec.doc)).map((spec) => `${spec.block}.${spec.key}`);
    expect(inPixels).toEqual(['global.width', 'global.height', 'global.distscreen']);
  });
});

describe('resizeScene', () => {
  const scene = sceneOf(SCENE);

  it('scales width, height and distscreen by the factor and leaves every other setting', () => {
    const resized = resizeScene(scene, { size: { scale: 2 } }) as Scene;
    expect([resized.width, resized.height, resized.distscreen]).toEqual([192, 144, 240]);
    const { width, height, distscreen, ...rest } = resized;
    const { width: w0, height: h0, distscreen: d0, ...restBefore } = scene;
    expect(rest).toEqual(restBefore);
    expect(resized.items).toBe(scene.items);
  });

  it('takes a width and lets the height follow the aspect, distscreen following the width exactly', () => {
    expect(resizedSettings(scene, { size: { width: 200 } })).toEqual({ width: 200, height: 150, distscreen: 250, supersample: 1 });
    // 72·(130/96) = 97.5 rounds to 98; distscreen is 120·130/96.
    expect(resizedSettings(scene, { size: { width: 130 } })).toEqual({ width: 130, height: 98, distscreen: (120 * 130) / 96, supersample: 1 });
    expect(resizedSettings(scene, { size: { scale: 4 } })).toEqual({ width: 384, height: 288, distscreen: 480, supersample: 1 });
    expect(resizedSettings(scene, { size: { scale: 0.5 } })).toEqual({ width: 48, height: 36, distscreen: 60, supersample: 1 });
  });

  it('takes another highdef u when asked, and keeps the scene\'s otherwise', () => {
    expect(resizedSettings(scene, { size: { scale: 1 }, supersample: 4 })).toMatchObject({ width: 96, supersample: 4 });
    const drafted = sceneOf(SCENE.replace(' max_reflect 3', ' max_reflect 3\n highdef 0.5'));
    expect(resizedSettings(drafted, { size: { scale: 2 } })).toMatchObject({ width: 192, supersample: 0.5 });
  });

  it('refuses sizes past the language\'s limits with a message that gives the largest width', () => {
    const wide = sceneOf(SCENE.replace('width 96', 'width 4000').replace('height 72', 'height 1000'));
    expect(resizedSettings(wide, { size: { scale: 3 } })).toEqual({
      error: `3× of the 4000×1000 image is 12000×3000 pixels; width and height must be from 1 to ${MAX_IMAGE_SIDE} (here: a width of at most 8192)`,
    });
    expect(resizedSettings(scene, { size: { width: MAX_IMAGE_SIDE + 1 } })).toMatchObject({ error: expect.stringContaining('width and height must be from 1 to 8192') });
    // A tall image passes the limit on its height first.
    const tall = sceneOf(SCENE.replace('width 96', 'width 100').replace('height 72', 'height 400'));
    expect(resizedSettings(tall, { size: { width: 2100 } })).toEqual({
      error: 'width 2100 of the 100×400 image is 2100×8400 pixels; width and height must be from 1 to 8192 (here: a width of at most 2048)',
    });
    // Traced samples: 8192×6144 with highdef 2 traces 16384×12288 samples.
    expect(resizedSettings(scene, { size: { width: 8192 }, supersample: 2 })).toEqual({
      error: `width 8192 of the 96×72 image with highdef 2 traces 16384×12288 samples, more than the limit of ${MAX_TRACED_SAMPLES} (8192×8192) (here: a width of at most 4729, or a lower highdef)`,
    });
    expect(resizedSettings(scene, { size: { scale: 0 } })).toEqual({ error: 'the scale must be a number above 0, got 0' });
    expect(resizedSettings(scene, { size: { width: 10.5 } })).toEqual({ error: 'the width must be a whole number of pixels from 1 to 8192, got 10.5' });
    expect(resizedSettings(scene, { size: { scale: 0.001 } })).toMatchObject({ error: expect.stringContaining('is 0×0 pixels') });
    expect(resizedSettings(scene, { size: { scale: 1 }, supersample: 9 })).toEqual({ error: 'highdef u for an export must be a whole number from 1 to 8, got 9' });
  });

  it('says the largest width exactly: it passes and one more pixel does not', () => {
    const cases: [string, number][] = [
      [SCENE, 1],
      [SCENE, 2],
      [SCENE, 4],
      [SCENE.replace('width 96', 'width 100').replace('height 72', 'height 400'), 1],
      [SCENE.replace(' max_reflect 3', ' max_reflect 3\n sampling jittered'), 4],
      [SCENE.replace(' max_reflect 3', ' max_reflect 3\n highdef 0.5'), 1],
    ];
    for (const [text, supersample] of cases) {
      const scene = sceneOf(text);
      const largest = largestWidth(scene, scene.sampling === 'corner' && supersample !== 1 ? supersample : scene.supersample);
      const u = scene.sampling === 'corner' && supersample !== 1 ? supersample : undefined;
      expect(resizedSettings(scene, { size: { width: largest }, supersample: u }), `${largest}`).not.toHaveProperty('error');
      if (largest < MAX_IMAGE_SIDE) expect(resizedSettings(scene, { size: { width: largest + 1 }, supersample: u })).toHaveProperty('error');
    }
  });
});

describe('the framing', () => {
  it('a 2× render box-filtered down by 2 is the 1× render with highdef 2, byte for byte', async () => {
    const scene = sceneOf(SCENE);
    const twice = resizeScene(scene, { size: { scale: 2 } }) as Scene;
    const supersampled = sceneOf(SCENE.replace(' max_reflect 3', ' max_reflect 3\n highdef 2'));
    const [big, fine] = await Promise.all([renderWithWorkers(packScene(twice), 1), renderWithWorkers(packScene(supersampled), 1)]);
    expect([big.image.width, big.image.height]).toEqual([192, 144]);
    const down = boxDownsample(big.image, 2);
    // The corner sampling puts highdef 2's rays at the corners of half pixels: sample (x, y) of
    // its buffer goes along (distscreen, (96 − x)/2, (72 − y)/2), the direction of pixel (x, y) of
    // the 2× image, (2·distscreen, 96 − x, 72 − y). So the samples are the same bytes, and the
    // mean of each 2×2 rounds alike (half up, in both): the images are equal, not just close.
    expect(compareImages(down, fine.image, 0, 3).differing).toBe(0);
    // The check can fail: doubling width and height alone (distscreen kept) zooms out, and its
    // box-filtered image is far from the scene's.
    const zoomedOut = sceneOf(SCENE.replace('width 96', 'width 192').replace('height 72', 'height 144'));
    const wrong = boxDownsample((await renderWithWorkers(packScene(zoomedOut), 1)).image, 2);
    expect(compareImages(wrong, fine.image, 1, 3).differing / (96 * 72)).toBeGreaterThan(0.2);
  });

  it('is the render of the text with width, height and distscreen written scaled', async () => {
    const resized = resizeScene(sceneOf(SCENE), { size: { scale: 2 } }) as Scene;
    const written = sceneOf(SCENE.replace('width 96', 'width 192').replace('height 72', 'height 144').replace('distscreen 120', 'distscreen 240'));
    const [a, b] = await Promise.all([renderWithWorkers(packScene(resized), 1), renderWithWorkers(packScene(written), 1)]);
    expect(Buffer.from(a.image.data).equals(Buffer.from(b.image.data))).toBe(true);
  });
});
