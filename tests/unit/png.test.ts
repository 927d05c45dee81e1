/**
 * Our PNG writer gives pngjs's bytes exactly (the CLI's PNGs did not change when it replaced
 * pngjs's writer), for renders and for images made to try every filter and every edge.
 */

import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import { PNG } from 'pngjs';
import { describe, expect, it } from 'vitest';
import { PngEncoder } from '../../src/node/png-encoder.ts';
import { decodePng, encodePng, type RgbaImage } from '../../src/node/png.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';
import { REPO_ROOT } from '../support/shared.ts';

function pngjsBytes(image: RgbaImage): Buffer {
  const png = new PNG({ width: image.width, height: image.height });
  png.data = Buffer.from(image.data);
  return PNG.sync.write(png, { colorType: 6 });
}

describe('encodePng', () => {
  it('writes the bytes pngjs writes for the goldens\' images', () => {
    const folder = join(REPO_ROOT, 'tests/golden');
    const files = readdirSync(folder).filter((f) => f.endsWith('.png'));
    expect(files.length).toBeGreaterThan(10);
    for (const file of files) {
      const image = decodePng(readFileSync(join(folder, file)));
      expect(encodePng(image).equals(pngjsBytes(image)), file).toBe(true);
    }
  });

  it('writes the bytes pngjs writes for noise, gradients, flat colours and one-pixel images', () => {
    const random = seededRandom(21);
    const images: RgbaImage[] = [];
    for (const [width, height] of [[1, 1], [1, 7], [9, 1], [17, 13], [64, 3]]) {
      const size = width * height * 4;
      images.push({ width, height, data: Uint8Array.from({ length: size }, () => Math.floor(random() * 256)) });
      images.push({ width, height, data: Uint8Array.from({ length: size }, (_, i) => (i * 7 + (i >> 6)) & 255) });
      images.push({ width, height, data: new Uint8Array(size).fill(200) });
      images.push({ width, height, data: Uint8Array.from({ length: size }, (_, i) => (i % 4 === 3 ? 255 : Math.floor(i / (width * 4)) * 20) & 255) });
    }
    for (const image of images) expect(encodePng(image).equals(pngjsBytes(image)), `${image.width}×${image.height}`).toBe(true);
  });

  it('writes the same bytes on its own thread (PngEncoder), several images at once', async () => {
    const encoder = new PngEncoder();
    try {
      const names = ['welcome', 'draft', 'noise'];
      const images = names.map((name) => decodePng(readFileSync(join(REPO_ROOT, `tests/golden/${name}.png`))));
      const expected = images.map((image) => encodePng(image));
      // The pixels move to the worker, so each job gets a copy.
      const encoded = await Promise.all(images.map((image) => encoder.encode({ ...image, data: image.data.slice() })));
      encoded.forEach((png, i) => expect(Buffer.from(png).equals(expected[i]), names[i]).toBe(true));
    } finally {
      encoder.close();
    }
  });
});
