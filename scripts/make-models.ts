/**
 * Writes the project's models into public/models/ (git-ignored: they are made, not kept):
 *
 *   bunny.obj       the Stanford bunny from the npm package `bunny` (public domain, 3 674 triangles), no normals
 *                   (the reader computes them, angle-weighted)
 *   icosphere.obj   a unit sphere, the icosahedron subdivided 6 times (81 920 triangles), exact normals
 *   torus-knot.obj  a (2, 3) torus knot of radius 1 and tube 0.3 (49 152 triangles), exact normals
 *   icosphere-1.obj a unit sphere subdivided once (80 triangles): facets big enough to see flat against smooth
 *   hills.obj       a height field 1 wide (a 96×96 grid, 18 432 triangles) with texture coordinates (vt)
 *
 *   npx tsx scripts/make-models.ts [--force]
 *
 * Run by `npm run dev`, `npm run build` and `npm run test:unit`; like the kernel's build it does
 * nothing when every model is newer than this script, the generators and the bunny package.
 * Deterministic: the same sources write the same bytes.
 */

import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { TriangleMesh } from '../src/scene-lang/index.ts';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const outDir = join(root, 'public', 'models');
const require = createRequire(import.meta.url);
const bunnyModule = require.resolve('bunny');

/** The bunny package's mesh: `positions` as [x, y, z] arrays (y up) and `cells` as 0-based triangles. */
function bunny(): TriangleMesh {
  const { positions, cells } = require('bunny') as { positions: number[][]; cells: number[][] };
  return {
    positions: Float64Array.from(positions.flat()),
    triangles: Uint32Array.from(cells.flat()),
    // Not written (`normals: false` below): the reader computes them.
    normals: new Float64Array(positions.length * 3),
    uvs: null,
  };
}

const MODELS: readonly { file: string; comment: string; make: () => TriangleMesh | Promise<TriangleMesh>; normals: boolean }[] = [
  {
    file: 'bunny.obj',
    comment: 'The Stanford bunny (Stanford Computer Graphics Laboratory), from the npm package bunny; public domain.\nY is up. Written by scripts/make-models.ts.',
    make: bunny,
    normals: false,
  },
  {
    file: 'icosphere.obj',
    comment: 'A unit sphere: an icosahedron subdivided 6 times, 81920 triangles. Written by scripts/make-models.ts.',
    make: async () => (await import('../src/meshes/generate.ts')).icosphere(6, 1),
    normals: true,
  },
  {
    file: 'icosphere-1.obj',
    comment: 'A unit sphere: an icosahedron subdivided once, 80 triangles. Written by scripts/make-models.ts.',
    make: async () => (await import('../src/meshes/generate.ts')).icosphere(1, 1),
    normals: true,
  },
  {
    file: 'hills.obj',
    comment: 'A height field 1 wide and at most 0.06 high: terrain(96), 18432 triangles, with normals and texture coordinates. Written by scripts/make-models.ts.',
    make: async () => (await import('../src/meshes/generate.ts')).terrain(96, { size: 1, height: 0.06 }),
    normals: true,
  },
  {
    file: 'torus-knot.obj',
    comment: 'A (2, 3) torus knot about z, radius 1, tube 0.3. Written by scripts/make-models.ts.',
    make: async () => (await import('../src/meshes/generate.ts')).torusKnot({ p: 2, q: 3, radius: 1, tube: 0.3, tubularSegments: 512, radialSegments: 48 }),
    normals: true,
  },
];

const mtime = (file: string) => {
  try {
    return statSync(file).mtimeMs;
  } catch {
    return -Infinity;
  }
};

const sources = [
  fileURLToPath(import.meta.url),
  join(root, 'src/meshes/generate.ts'),
  join(root, 'src/meshes/write-obj.ts'),
  bunnyModule,
];
const newestSource = Math.max(...sources.map(mtime));
const force = process.argv.includes('--force');
mkdirSync(outDir, { recursive: true });
for (const model of MODELS) {
  const file = join(outDir, model.file);
  if (!force && mtime(file) > newestSource) continue;
  const mesh = await model.make();
  // Imported only when a model is out of date: the usual run checks dates and stops.
  const { writeObj } = await import('../src/meshes/write-obj.ts');
  writeFileSync(file, writeObj(mesh, { comment: model.comment, normals: model.normals }));
  console.log(`wrote ${relative(root, file)} (${mesh.triangles.length / 3} triangles)`);
}
