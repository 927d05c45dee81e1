/**
 * Packing a scene's next revision by copying the previous packing and rewriting only what the
 * edit changed, and the marking of the items it changed.
 */

import type { Scene, SceneItems } from '../../scene-lang/index.ts';
import { Header } from '../layout.ts';
import { refitHierarchy } from './item-bounds.ts';
import { planMeshes, sameMeshes } from './meshes.ts';
import { LAYOUT_FIELDS, newBuffer, packScene, planPack, writeHeader, writeItem, writeLights, writeScene, type PackOptions } from './pack.ts';
import { sceneViews, type PackedScene } from './packed-scene.ts';
import { planTextures, sameVariants } from './textures.ts';
import { writePairs } from './pairs.ts';

/** A scene and its packing (as `packScene` or `repackScene` made it), kept to pack the scene's next revision by copying. */
export interface PackedRevision {
  readonly scene: Scene;
  readonly packed: PackedScene;
}

/** A packed scene, and how many item records `repackScene` rewrote in the previous one's copy (null: it packed afresh). */
export interface RepackedScene extends PackedScene {
  readonly rewrittenItems: number | null;
}

/**
 * Packs `scene`, byte for byte as `packScene(scene, options)` would, from the packing of an
 * earlier revision of it. When the two have as many items and lights, use the same texture images
 * with the same colour keys, and the hierarchy stands (no item's world box may have moved: its
 * shape, radius, limits and transform are the same; or the items that may have moved leave every
 * split of the hierarchy as a build would make it, `refitHierarchy`), it copies the previous
 * buffer, hierarchy and all, and rewrites the header, the lights, the refitted nodes, the records
 * of the items that differ and the pairs. Else it packs afresh: once the hierarchy is built again,
 * writing every record costs no more than comparing and copying them. `previous.packed` must be what `packScene` (or this) made of `previous.scene` with the same
 * `hierarchy` option; it is only read. `allocate` must give new memory.
 */
export function repackScene(previous: PackedRevision, scene: Scene, options: PackOptions = {}): RepackedScene {
  const { allocate = newBuffer, hierarchy = true } = options;
  const before = previous.scene;
  const items = scene.items;
  const textures = planTextures(scene);
  const earlierTextures = planTextures(before);
  const meshes = planMeshes(scene);
  const afresh = (): RepackedScene => ({ ...packScene(scene, options), rewrittenItems: null });
  if (
    items.count !== before.items.count ||
    scene.lights.length !== before.lights.length ||
    !sameVariants(textures, earlierTextures) ||
    !sameMeshes(meshes, planMeshes(before))
  ) {
    return afresh();
  }
  // A flat list (no nodes) depends on no box; a hierarchy stays while no box moved.
  const earlier = sceneViews(previous.packed);
  const hadNodes = earlier.header[Header.NodeCount] > 0;
  if (hierarchy !== hadNodes) return afresh();
  const changed = new Uint8Array(items.count);
  markChangedBoxes(before.items, items, changed);
  const kept = { nodes: earlier.nodes, leaves: earlier.leaves, unbounded: earlier.unbounded };
  // Boxes that moved keep the hierarchy when a build would split it the same way, refitted.
  const bvh = hierarchy ? refitHierarchy(kept, before.items, items, meshes, changed) : kept;
  if (!bvh) return afresh();
  markChangedRecords(before.items, items, changed);
  // Every record holds the path integrator's fields for integrator path only.
  if (scene.integrator !== before.integrator) changed.fill(1);
  markChangedWords(earlierTextures.variantOf, textures.variantOf, 1, changed);

  const plan = planPack(scene, bvh, textures, meshes);
  if (LAYOUT_FIELDS.some((field) => plan.layout[field] !== earlier.header[field])) {
    return { ...writeScene(scene, plan, allocate), rewrittenItems: null };
  }
  const byteLength = plan.layout[Header.ByteLength];
  const { buffer, byteOffset } = allocate(byteLength);
  new Uint8Array(buffer, byteOffset, byteLength).set(new Uint8Array(previous.packed.buffer, previous.packed.byteOffset, byteLength));
  const packed = { buffer, byteOffset, byteLength };
  const views = writeHeader(packed, scene, plan.layout);
  writeLights(views.lights, scene);
  if (bvh !== kept) views.nodes.set(bvh.nodes);
  let rewrittenItems = 0;
  for (let i = 0; i < items.count; i++) {
    if (!changed[i]) continue;
    writeItem(views.items, items, i, plan, scene.integrator);
    rewrittenItems++;
  }
  writePairs(views, plan.pairs);
  return { ...packed, rewrittenItems };
}

/**
 * Marks in `changed` the items whose world box may differ: whose columns the box (and the record)
 * is made of differ bit for bit. Returns whether any did.
 */
function markChangedBoxes(before: SceneItems, after: SceneItems, changed: Uint8Array): boolean {
  // Every comparison runs: each marks its own items.
  const moved = [
    markChangedBytes(before.shape, after.shape, changed),
    markChangedNumbers(before.radius, after.radius, 1, changed),
    markChangedNumbers(before.limits, after.limits, 6, changed),
    markChangedNumbers(before.worldFromObject, after.worldFromObject, 16, changed),
    markChangedWords(before.mesh, after.mesh, 1, changed),
  ];
  return moved.some(Boolean);
}

/**
 * Marks in `changed` the items whose other columns a record is made of differ bit for bit (so −0
 * differs from 0). The texture and colour key reach the record as the texture variant, compared
 * apart; the items' origins reach no record.
 */
function markChangedRecords(before: SceneItems, after: SceneItems, changed: Uint8Array): void {
  const numbers = (name: FloatColumn, width: number) => markChangedNumbers(before[name], after[name], width, changed);
  const bytes = (name: ByteColumn) => markChangedBytes(before[name], after[name], changed);
  numbers('objectFromWorld', 16);
  numbers('color', 3);
  numbers('color2', 3);
  numbers('emission', 3);
  for (const name of ['reflect', 'opacity', 'brightness', 'intensity', 'checkerSize', 'textureScale', 'refractIndex', 'emissionPower', 'roughness'] as const) numbers(name, 1);
  for (const name of ['noiseFrequency', 'noisePersistence'] as const) numbers(name, 1);
  for (const name of ['textureRepeat', 'noiseMode', 'noiseOctaves', 'smooth'] as const) bytes(name);
  markChangedWords(before.portalPartner, after.portalPartner, 1, changed);
}

type FloatColumn = { [K in keyof SceneItems]: SceneItems[K] extends Float64Array ? K : never }[keyof SceneItems];
type ByteColumn = { [K in keyof SceneItems]: SceneItems[K] extends Uint8Array ? K : never }[keyof SceneItems];

/**
 * Marks item ⌊k / width⌋ in `changed` for every number k where `a` and `b` differ in their bits:
 * as numbers, or as zeros of different signs (a NaN counts as changed, which rewrites it).
 */
function markChangedNumbers(a: Float64Array, b: Float64Array, width: number, changed: Uint8Array): boolean {
  let any = false;
  for (let k = 0; k < a.length; k++) {
    const x = a[k], y = b[k];
    if (x !== y || (x === 0 && 1 / x !== 1 / y)) {
      changed[(k / width) | 0] = 1;
      any = true;
    }
  }
  return any;
}

/** Marks item ⌊w / width⌋ in `changed` for every whole number w where `a` and `b` differ; returns whether any did. */
function markChangedWords(a: Int32Array, b: Int32Array, width: number, changed: Uint8Array): boolean {
  let any = false;
  for (let w = 0; w < a.length; w++) {
    if (a[w] !== b[w]) {
      changed[(w / width) | 0] = 1;
      any = true;
    }
  }
  return any;
}

/** Marks item i in `changed` where byte i of `a` and `b` differ; returns whether any did. */
function markChangedBytes(a: Uint8Array, b: Uint8Array, changed: Uint8Array): boolean {
  let any = false;
  for (let i = 0; i < a.length; i++) {
    if (a[i] !== b[i]) {
      changed[i] = 1;
      any = true;
    }
  }
  return any;
}
