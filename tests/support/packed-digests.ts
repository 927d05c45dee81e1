/**
 * The packed buffers of varied scenes, pinned to exact bytes: every file of `scenes/` and of the
 * 2012 corpus, and the bench's grid of 10 000 spheres, each packed with its hierarchy and as the
 * flat list (`hierarchy: false`). The packing is the kernel's whole input, so a packer that keeps
 * these digests keeps every image. `tests/support/packed-digests.json` holds them; how it was made,
 * and how to make it again on purpose: the header of `scripts/packed-digests.ts`.
 */

import { createHash } from 'node:crypto';
import { readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { sphereSeriesScene } from '../../bench/sphere-series.ts';
import { loadMeshes } from '../../src/meshes/node-meshes.ts';
import { buildScene, type Scene } from '../../src/scene-lang/index.ts';
import { loadTextures } from '../../src/textures/node-textures.ts';
import type { PackOptions, PackedScene } from '../../src/tracer/index.ts';
import { CORPUS_DIR, REPO_ROOT, corpusPresent, sceneFileNames } from './shared.ts';

export const PACKED_DIGESTS_FILE = join(REPO_ROOT, 'tests/support/packed-digests.json');

/** The grid of the sphere series the digests pin: big enough for a deep hierarchy, quick to compile. */
const SPHERE_GRID = 10_000;

/** The digest of one scene's packing, with its hierarchy and without. */
export interface PackedDigest {
  readonly byteLength: number;
  readonly hierarchy: string;
  readonly flat: string;
}

type Pack = (scene: Scene, options?: PackOptions) => PackedScene;

/** The `.rt` files of `folder`, by name with `prefix`, as their paths. */
function sceneFiles(folder: string, prefix: string): [string, string][] {
  return sceneFileNames(folder).map((name) => [`${prefix}${name.slice(0, -3)}`, join(folder, name)]);
}

/** The scene of `text`, read as the file at `path` with its textures and meshes; throws on errors. */
async function sceneOf(text: string, path: string): Promise<Scene> {
  const built = await buildScene(text, path, { textures: loadTextures, meshes: loadMeshes });
  if (!built.scene) throw new Error(`${path} has errors: ${built.diagnostics.map((d) => `${d.line}:${d.column} ${d.message}`).join('; ')}`);
  return built.scene;
}

/** The cases by name: `scenes/NAME`, `corpus/NAME` (when the corpus is at hand) and `spheres-10000`. */
export async function packedCases(): Promise<Map<string, () => Promise<Scene>>> {
  const files = [
    ...sceneFiles(join(REPO_ROOT, 'scenes'), 'scenes/'),
    ...(corpusPresent ? sceneFiles(join(CORPUS_DIR, 'scenes'), 'corpus/') : []),
  ];
  const cases = new Map<string, () => Promise<Scene>>(files.map(([name, path]) => [name, async () => sceneOf(await readFile(path, 'utf8'), path)]));
  cases.set(`spheres-${SPHERE_GRID}`, () => sceneOf(sphereSeriesScene(SPHERE_GRID), join(REPO_ROOT, 'bench/spheres.rt')));
  return cases;
}

const sha256 = (packed: PackedScene) => createHash('sha256').update(new Uint8Array(packed.buffer, packed.byteOffset, packed.byteLength)).digest('hex');

/** The digests of `scene` packed by `pack`, with its hierarchy and as the flat list. */
export function packedDigest(pack: Pack, scene: Scene): PackedDigest {
  const packed = pack(scene);
  return { byteLength: packed.byteLength, hierarchy: sha256(packed), flat: sha256(pack(scene, { hierarchy: false })) };
}
