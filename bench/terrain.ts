/**
 * The benchmark's million-triangle mesh: `terrain(707)` (999 698 triangles) from the generator the
 * models use, written as OBJ into dist/bench-scenes/models/, where the benchmarks serve generated
 * scenes (a build is the page's static site), with a scene that draws it. Written once and kept
 * while the generator and writer are older than the file.
 */

import { mkdirSync, statSync, writeFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { terrain } from '../src/meshes/generate.ts';
import { writeObj, type ObjWriteOptions } from '../src/meshes/write-obj.ts';
import type { TriangleMesh } from '../src/scene-lang/index.ts';

export const TERRAIN_SIDE = 707;
/** Its extent and relief, in scene units: what `terrainScene`'s camera frames. */
const TERRAIN_SHAPE = { size: 400, height: 30 };

/** The benchmark's terrain, `side` vertices along each edge (`TERRAIN_SIDE` for the million triangles). */
export function terrainMesh(side = TERRAIN_SIDE): TriangleMesh {
  return terrain(side, TERRAIN_SHAPE);
}
const root = resolve(import.meta.dirname, '..');
export const BENCH_MODELS = join(root, 'dist', 'bench-scenes', 'models');

const mtime = (file: string) => {
  try {
    return statSync(file).mtimeMs;
  } catch {
    return -Infinity;
  }
};

/**
 * The path of the terrain's OBJ file (`name`, written with `options`), made if it is missing or
 * older than its sources.
 */
export function terrainObj(name = 'terrain.obj', options: ObjWriteOptions = {}): string {
  const file = join(BENCH_MODELS, name);
  const sources = ['src/meshes/generate.ts', 'src/meshes/write-obj.ts', 'bench/terrain.ts'].map((f) => mtime(join(root, f)));
  if (mtime(file) > Math.max(...sources)) return file;
  mkdirSync(BENCH_MODELS, { recursive: true });
  // 9 significant digits, as an exporter of 32-bit floats writes them (enough to round-trip one);
  // the full 17 of a double would send every number down the reader's slow path, as no real file does.
  const mesh = terrainMesh();
  writeFileSync(file, writeObj(mesh, { comment: `terrain(${TERRAIN_SIDE}): bench/terrain.ts`, digits: 9, ...options }));
  return file;
}

/** A scene (beside the models folder) that draws the terrain from above and ahead. */
export function terrainScene(objName = 'terrain.obj'): string {
  return `# The benchmark's terrain: ${2 * TERRAIN_SIDE ** 2} triangles (bench/terrain.ts)
global {
  width 640
  height 480
  distscreen 600
}
eye {
  coords -330 0 160
  rot 0 25 0
}
light {
  coords -200 300 400
}
item {
  type mesh
  mesh models/${objName}
  smooth 1
  color 8FB070
}
`;
}
