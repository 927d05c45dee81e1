/**
 * Packs a scene graph into one buffer in the layout of `layout.ts`: what the tracer reads per ray,
 * and what crosses to workers (a transferable or shared buffer; no classes, no closures). The
 * items are read straight from the scene's columns, with nothing allocated per item. After an edit,
 * `repackScene` copies the previous buffer and rewrites only what the edit changed.
 */

import type { SamplingStrategy, Scene, SceneItems, ShapeType, SizedScene, Texture, TriangleMesh } from '../scene-lang/index.ts';
import { MAX_TREE_RAYS, SAMPLING_STRATEGIES, SHAPE_TYPES, bufferSize } from '../scene-lang/index.ts';
import { buildBvh, type BvhLayout } from './bvh.ts';
import {
  HEADER_FIELDS,
  Header,
  ITEM_STRIDE,
  ItemField,
  LATTICE_BYTES,
  LIGHT_STRIDE,
  LightField,
  MESH_STRIDE,
  MeshField,
  NODE_STRIDE,
  PAIR_STRIDE,
  PairField,
  PairKind,
  SamplingTag,
  ShapeTag,
  TEXTURE_STRIDE,
  TextureField,
} from './layout.ts';
import { meshHierarchy, type MeshHierarchy } from './mesh-bvh.ts';
import { sceneViews, type PackedScene } from './packed-scene.ts';
import { LATTICE_HASH } from './perlin.ts';
import { samplingFacts } from './sampling.ts';

const TAG_OF_SHAPE: Record<ShapeType, ShapeTag> = {
  plane: ShapeTag.Plane,
  sphere: ShapeTag.Sphere,
  cylinder: ShapeTag.Cylinder,
  cone: ShapeTag.Cone,
  portal: ShapeTag.Portal,
  mesh: ShapeTag.Mesh,
};
const TAG_OF_SAMPLING: Record<SamplingStrategy, SamplingTag> = {
  corner: SamplingTag.Corner,
  middle: SamplingTag.Middle,
  grid: SamplingTag.Grid,
  random: SamplingTag.Random,
  jittered: SamplingTag.Jittered,
  adaptive: SamplingTag.Adaptive,
};
/** The tag of each shape by its index in `SHAPE_TYPES`, as the scene's items hold it. */
const TAG_OF_SHAPE_INDEX = Uint8Array.from(SHAPE_TYPES, (name) => TAG_OF_SHAPE[name]);

/** Gives the buffer and the (8-aligned) offset to write a scene of `byteLength` bytes at. */
export type SceneAllocator = (byteLength: number) => { buffer: ArrayBuffer | SharedArrayBuffer; byteOffset: number };

export interface PackOptions {
  /** Where to write the scene: by default a new ArrayBuffer of its length. */
  readonly allocate?: SceneAllocator;
  /**
   * False lists every item as unbounded, so each ray tests them all in drawn order: the plain
   * loop that tests hold the hierarchy against. Default true.
   */
  readonly hierarchy?: boolean;
}

const newBuffer: SceneAllocator = (byteLength) => ({ buffer: new ArrayBuffer(byteLength), byteOffset: 0 });

/** Rounds a byte count up to the 8-byte boundary every section starts on. */
const align8 = (bytes: number) => Math.ceil(bytes / 8) * 8;
/** The pairs start on a 16-byte boundary too, where the kernel's vector loads are aligned. */
const align16 = (bytes: number) => Math.ceil(bytes / 16) * 16;

/** Writes column-major 4×4 affine matrix `m` of `matrices` (16 numbers each) as row-major 3×4 at `out[at]`. */
function writeAffineRows(out: Float64Array, at: number, matrices: Float64Array, m: number): void {
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 4; col++) out[at + row * 4 + col] = matrices[m * 16 + col * 4 + row];
  }
}

/**
 * The scale of affine matrix `m` of `matrices` when it only rotates, translates and scales
 * uniformly (its columns orthogonal and of one length), or 0 for any other.
 */
function uniformScale(matrices: Float64Array, m: number): number {
  const at = m * 16;
  const length = Math.sqrt(columnDot(matrices, at, 0, 0));
  const tolerance = 1e-12 * length * length;
  const same =
    Math.abs(columnDot(matrices, at, 1, 1) - length * length) <= tolerance &&
    Math.abs(columnDot(matrices, at, 2, 2) - length * length) <= tolerance;
  const orthogonal =
    Math.abs(columnDot(matrices, at, 0, 1)) <= tolerance &&
    Math.abs(columnDot(matrices, at, 1, 2)) <= tolerance &&
    Math.abs(columnDot(matrices, at, 0, 2)) <= tolerance;
  return same && orthogonal ? length : 0;
}

/** The dot product of columns a and b of the column-major 4×4 matrix at `matrices[at]` (their xyz parts). */
function columnDot(matrices: Float64Array, at: number, a: number, b: number): number {
  return matrices[at + a * 4] * matrices[at + b * 4] + matrices[at + a * 4 + 1] * matrices[at + b * 4 + 1] + matrices[at + a * 4 + 2] * matrices[at + b * 4 + 2];
}

/** Bits 0, 1, 2 set where item i's limits cut the x, y, z axis (min < max). */
function limitAxes(items: SceneItems, i: number): number {
  const limits = items.limits;
  let axes = 0;
  for (let axis = 0; axis < 3; axis++) if (limits[i * 6 + axis * 2] < limits[i * 6 + axis * 2 + 1]) axes |= 1 << axis;
  return axes;
}

/** Scratch for `worldBox`: the object box, [min, max] per axis. */
const objectBox = new Float64Array(6);

/**
 * Writes the world box of item i (min xyz, max xyz) into `out` and returns true, or returns false
 * when the item is unbounded: its object box's eight corners go through worldFromObject.
 */
function worldBox(items: SceneItems, i: number, meshes: MeshPlan, out: Float64Array): boolean {
  const r = items.radius[i];
  const shape = TAG_OF_SHAPE_INDEX[items.shape[i]];
  const box = objectBox;
  if (shape === ShapeTag.Mesh) return meshWorldBox(items, i, meshes, out);
  // The shape's own extent per axis, Infinity where it has none.
  const flat = shape === ShapeTag.Plane || shape === ShapeTag.Portal;
  const round = shape === ShapeTag.Sphere || shape === ShapeTag.Cylinder;
  const reachX = round ? r : shape === ShapeTag.Portal ? r : Infinity;
  const reachY = round ? r : shape === ShapeTag.Portal ? r / Math.SQRT2 : Infinity;
  const reachZ = shape === ShapeTag.Sphere ? r : flat ? 0 : Infinity;
  box[0] = -reachX; box[1] = reachX;
  box[2] = -reachY; box[3] = reachY;
  box[4] = -reachZ; box[5] = reachZ;
  // Limits cut the extent; for a cone, cut z bounds its radius too (√k·|z|).
  const limits = items.limits;
  for (let axis = 0; axis < 3; axis++) {
    const min = limits[i * 6 + axis * 2], max = limits[i * 6 + axis * 2 + 1];
    if (!(min < max)) continue;
    if (min > box[axis * 2]) box[axis * 2] = min;
    if (max < box[axis * 2 + 1]) box[axis * 2 + 1] = max;
  }
  if (shape === ShapeTag.Cone && Number.isFinite(box[4]) && Number.isFinite(box[5])) {
    const reach = Math.sqrt(Math.max(0, r)) * Math.max(Math.abs(box[4]), Math.abs(box[5]));
    box[0] = Math.max(box[0], -reach);
    box[1] = Math.min(box[1], reach);
    box[2] = Math.max(box[2], -reach);
    box[3] = Math.min(box[3], reach);
  }
  for (let k = 0; k < 6; k++) if (!Number.isFinite(box[k])) return false;
  transformBox(items, i, out);
  return true;
}

/**
 * The world box of mesh item i: its mesh's object box, cut by its limits, through worldFromObject.
 * An item whose mesh index names no mesh draws nothing: a point at its origin.
 */
function meshWorldBox(items: SceneItems, i: number, meshes: MeshPlan, out: Float64Array): boolean {
  const box = objectBox;
  const mesh = meshOfItem(items, i, meshes);
  const bounds = mesh >= 0 ? meshes.hierarchies[mesh].bounds : null;
  for (let axis = 0; axis < 3; axis++) {
    let min = bounds ? bounds[axis] : 0;
    let max = bounds ? bounds[axis + 3] : 0;
    const limitMin = items.limits[i * 6 + axis * 2], limitMax = items.limits[i * 6 + axis * 2 + 1];
    if (limitMin < limitMax) {
      if (limitMin > min) min = limitMin;
      if (limitMax < max) max = limitMax;
      // Limits that miss the mesh leave nothing: an empty box still needs a place.
      if (max < min) max = min;
    }
    box[axis * 2] = min;
    box[axis * 2 + 1] = max;
  }
  transformBox(items, i, out);
  return true;
}

/** Item i's mesh (an index into the scene's meshes), or −1 when it names none. */
function meshOfItem(items: SceneItems, i: number, meshes: MeshPlan): number {
  const mesh = items.mesh[i];
  return TAG_OF_SHAPE_INDEX[items.shape[i]] === ShapeTag.Mesh && mesh >= 0 && mesh < meshes.hierarchies.length ? mesh : -1;
}

/** The world box (into `out`) of the object box in `objectBox` of item i: its eight corners through worldFromObject, widened by a hair. */
function transformBox(items: SceneItems, i: number, out: Float64Array): void {
  const box = objectBox;
  const m = items.worldFromObject;
  const at = i * 16;
  for (let axis = 0; axis < 3; axis++) {
    out[axis] = Infinity;
    out[axis + 3] = -Infinity;
  }
  for (let corner = 0; corner < 8; corner++) {
    const x = box[corner & 1 ? 1 : 0];
    const y = box[corner & 2 ? 3 : 2];
    const z = box[corner & 4 ? 5 : 4];
    for (let row = 0; row < 3; row++) {
      const v = m[at + row] * x + m[at + 4 + row] * y + m[at + 8 + row] * z + m[at + 12 + row];
      if (v < out[row]) out[row] = v;
      if (v > out[row + 3]) out[row + 3] = v;
    }
  }
  // Widen by a hair so that hits exactly on a box face (a flat portal, say) are never culled.
  for (let axis = 0; axis < 3; axis++) {
    const pad = 1e-7 * Math.max(1, Math.abs(out[axis]), Math.abs(out[axis + 3]));
    out[axis] -= pad;
    out[axis + 3] += pad;
  }
}

/** The hierarchy of the scene's items, or (`hierarchy` false) every item listed as unbounded. */
function buildHierarchy(items: SceneItems, meshes: MeshPlan, hierarchy: boolean): BvhLayout {
  const bvh = buildBvh(items.count, hierarchy ? (i, out) => worldBox(items, i, meshes, out) : () => false);
  // A hierarchy of one leaf (a few bounded items) saves less than its box test costs every ray:
  // its items join the unbounded ones, where the kernel pairs them. Which list holds an item
  // changes no hit, only the order of the tests.
  return bvh.nodes.length === NODE_STRIDE ? buildBvh(items.count, () => false) : bvh;
}

/**
 * A texture as the tracer sees it for one item: the item's colour key, when it has one, is baked
 * in as alpha 0, so items sharing an image but not a key get copies of their own.
 */
interface TextureVariant {
  readonly image: Texture;
  /** The key as 0xRRGGBB, or -1 for none. */
  readonly colourKey: number;
}

interface TexturePlan {
  /** One variant per (image, colour key) pair actually used, in order of first use. */
  readonly variants: readonly TextureVariant[];
  /** Each item's variant, or -1. */
  readonly variantOf: Int32Array;
  readonly texelCount: number;
}

/** The texture variants the scene's items use, and each item's. */
function planTextures(scene: Scene): TexturePlan {
  const items = scene.items;
  const variants: TextureVariant[] = [];
  const variantOf = new Int32Array(items.count).fill(-1);
  for (let i = 0; i < items.count; i++) {
    if (items.texture[i] < 0) continue;
    const image = scene.textures[items.texture[i]].image;
    const key = items.hasColourKey[i] ? (items.colourKey[i * 3] << 16) | (items.colourKey[i * 3 + 1] << 8) | items.colourKey[i * 3 + 2] : -1;
    let found = 0;
    while (found < variants.length && !(variants[found].image === image && variants[found].colourKey === key)) found++;
    if (found === variants.length) variants.push({ image, colourKey: key });
    variantOf[i] = found;
  }
  let texelCount = 0;
  for (const v of variants) texelCount += v.image.width * v.image.height;
  return { variants, variantOf, texelCount };
}

/** Whether a texture variant has a texel of alpha 0, its colour key counted as alpha 0. */
function textureHasHoles({ image, colourKey }: TextureVariant): boolean {
  const rgba = image.rgba;
  const [r, g, b] = [(colourKey >> 16) & 255, (colourKey >> 8) & 255, colourKey & 255];
  for (let t = 0; t < image.width * image.height * 4; t += 4) {
    if (rgba[t + 3] === 0) return true;
    if (colourKey >= 0 && rgba[t] === r && rgba[t + 1] === g && rgba[t + 2] === b) return true;
  }
  return false;
}

/**
 * The scene's meshes as packed: each one's hierarchy (built once per `TriangleMesh`, see
 * `meshHierarchy`), whether its normals and texture coordinates are packed, and where each of its
 * parts lies in the mesh data section.
 */
interface MeshPlan {
  readonly meshes: readonly TriangleMesh[];
  readonly hierarchies: readonly MeshHierarchy[];
  /** Per mesh: 1 when some item draws it smooth (its normals are packed). */
  readonly withNormals: Uint8Array;
  /** Per mesh: 1 when it has texture coordinates and some item's texture or checkerboard reads them. */
  readonly withUvs: Uint8Array;
  /** Per mesh, `MESH_STRIDE` numbers: its record. */
  readonly records: Float64Array;
  readonly dataBytes: number;
}

function planMeshes(scene: Scene): MeshPlan {
  const meshes = scene.meshes.map((entry) => entry.mesh);
  const hierarchies = meshes.map(meshHierarchy);
  const withNormals = new Uint8Array(meshes.length);
  const withUvs = new Uint8Array(meshes.length);
  const items = scene.items;
  for (let i = 0; i < items.count; i++) {
    const mesh = TAG_OF_SHAPE_INDEX[items.shape[i]] === ShapeTag.Mesh ? items.mesh[i] : -1;
    if (!(mesh >= 0 && mesh < meshes.length)) continue;
    if (items.smooth[i]) withNormals[mesh] = 1;
    if (meshes[mesh].uvs && (items.texture[i] >= 0 || items.checkerSize[i] > 0)) withUvs[mesh] = 1;
  }
  const records = new Float64Array(meshes.length * MESH_STRIDE);
  let at = 0;
  meshes.forEach((mesh, k) => {
    const hierarchy = hierarchies[k];
    const vertexCount = mesh.positions.length / 3;
    const r = k * MESH_STRIDE;
    records[r + MeshField.NodeCount] = hierarchy.nodeCount;
    records[r + MeshField.NodesAt] = at;
    at += hierarchy.nodeCount * NODE_STRIDE * 8;
    records[r + MeshField.VertexCount] = vertexCount;
    records[r + MeshField.VerticesAt] = at;
    at += vertexCount * 3 * 8;
    records[r + MeshField.NormalsAt] = withNormals[k] ? at : -1;
    if (withNormals[k]) at += vertexCount * 3 * 8;
    records[r + MeshField.UvsAt] = withUvs[k] ? at : -1;
    if (withUvs[k]) at += vertexCount * 2 * 8;
    records[r + MeshField.TriangleCount] = hierarchy.triangles.length / 3;
    records[r + MeshField.TrianglesAt] = at;
    at = align8(at + hierarchy.triangles.length * 4);
    for (let axis = 0; axis < 6; axis++) records[r + MeshField.Min + axis] = hierarchy.bounds[axis];
  });
  return { meshes, hierarchies, withNormals, withUvs, records, dataBytes: at };
}

/** Writes the mesh records and data of `plan`. */
function writeMeshes(views: ReturnType<typeof sceneViews>, plan: MeshPlan): void {
  views.meshes.set(plan.records);
  const data = views.meshData;
  const numbers = new Float64Array(data.buffer, data.byteOffset, data.byteLength >> 3);
  const words = new Int32Array(data.buffer, data.byteOffset, data.byteLength >> 2);
  plan.meshes.forEach((mesh, k) => {
    const r = k * MESH_STRIDE;
    const records = plan.records;
    numbers.set(plan.hierarchies[k].nodes, records[r + MeshField.NodesAt] / 8);
    const vertexCount = records[r + MeshField.VertexCount];
    numbers.set(mesh.positions.subarray(0, vertexCount * 3), records[r + MeshField.VerticesAt] / 8);
    if (plan.withNormals[k]) numbers.set(mesh.normals.subarray(0, vertexCount * 3), records[r + MeshField.NormalsAt] / 8);
    if (plan.withUvs[k]) numbers.set(mesh.uvs!.subarray(0, vertexCount * 2), records[r + MeshField.UvsAt] / 8);
    words.set(plan.hierarchies[k].triangles, records[r + MeshField.TrianglesAt] / 4);
  });
}

/** Whether two mesh plans pack the same bytes: the same mesh objects, with the same parts. */
function sameMeshes(a: MeshPlan, b: MeshPlan): boolean {
  return (
    a.meshes.length === b.meshes.length &&
    a.meshes.every((mesh, k) => mesh === b.meshes[k] && a.withNormals[k] === b.withNormals[k] && a.withUvs[k] === b.withUvs[k])
  );
}

/** Everything decided before a byte is written: the hierarchy, textures, pairs and where each section goes. */
interface PackPlan {
  readonly bvh: BvhLayout;
  readonly textures: TexturePlan;
  readonly meshes: MeshPlan;
  /** Per item: 1 when its texture variant has holes. */
  readonly holes: Uint8Array;
  readonly pairs: Pairs;
  readonly layout: Float64Array;
}

/** The section offsets and counts of the header, as `Header` fields in a scratch header. */
function planLayout(scene: Scene, bvh: BvhLayout, textures: TexturePlan, pairs: Pairs, meshes: MeshPlan): Float64Array {
  const h = new Float64Array(HEADER_FIELDS);
  const lightsAt = HEADER_FIELDS * 8;
  const itemsAt = lightsAt + scene.lights.length * LIGHT_STRIDE * 8;
  const nodesAt = itemsAt + scene.items.count * ITEM_STRIDE * 8;
  const leavesAt = nodesAt + bvh.nodes.length * 8;
  const unboundedAt = align8(leavesAt + bvh.leaves.length * 4);
  const pairsAt = align16(unboundedAt + bvh.unbounded.length * 4);
  const unpairedAt = pairsAt + pairs.count * PAIR_STRIDE * 8;
  const texturesAt = align8(unpairedAt + pairs.unpaired.length * 4);
  const latticeAt = texturesAt + textures.variants.length * TEXTURE_STRIDE * 8;
  const texelsAt = latticeAt + LATTICE_BYTES;
  const meshesAt = align16(texelsAt + textures.texelCount * 4);
  const meshDataAt = meshesAt + meshes.meshes.length * MESH_STRIDE * 8;
  h[Header.LightCount] = scene.lights.length;
  h[Header.ItemCount] = scene.items.count;
  h[Header.NodeCount] = bvh.nodes.length / NODE_STRIDE;
  h[Header.LeafItemCount] = bvh.leaves.length;
  h[Header.UnboundedCount] = bvh.unbounded.length;
  h[Header.TextureCount] = textures.variants.length;
  h[Header.TexelBytes] = textures.texelCount * 4;
  h[Header.LightsAt] = lightsAt;
  h[Header.ItemsAt] = itemsAt;
  h[Header.NodesAt] = nodesAt;
  h[Header.LeavesAt] = leavesAt;
  h[Header.UnboundedAt] = unboundedAt;
  h[Header.TexturesAt] = texturesAt;
  h[Header.LatticeAt] = latticeAt;
  h[Header.TexelsAt] = texelsAt;
  h[Header.MeshCount] = meshes.meshes.length;
  h[Header.MeshesAt] = meshesAt;
  h[Header.MeshDataAt] = meshDataAt;
  h[Header.MeshDataBytes] = meshes.dataBytes;
  h[Header.ByteLength] = meshDataAt + meshes.dataBytes;
  h[Header.PairCount] = pairs.count;
  h[Header.UnpairedCount] = pairs.unpaired.length;
  h[Header.PairsAt] = pairsAt;
  h[Header.UnpairedAt] = unpairedAt;
  return h;
}

/** The header fields `planLayout` decides: counts and offsets, which a repack must find unchanged. */
const LAYOUT_FIELDS = [
  Header.LightCount, Header.ItemCount, Header.NodeCount, Header.LeafItemCount, Header.UnboundedCount, Header.TextureCount,
  Header.TexelBytes, Header.LightsAt, Header.ItemsAt, Header.NodesAt, Header.LeavesAt, Header.UnboundedAt, Header.TexturesAt,
  Header.LatticeAt, Header.TexelsAt, Header.ByteLength, Header.PairCount, Header.UnpairedCount, Header.PairsAt, Header.UnpairedAt,
  Header.MeshCount, Header.MeshesAt, Header.MeshDataAt, Header.MeshDataBytes,
] as const;

function planPack(scene: Scene, bvh: BvhLayout, textures: TexturePlan, meshes: MeshPlan): PackPlan {
  const variantHasHoles = textures.variants.map(textureHasHoles);
  const holes = new Uint8Array(scene.items.count);
  for (let i = 0; i < holes.length; i++) if (textures.variantOf[i] >= 0 && variantHasHoles[textures.variantOf[i]]) holes[i] = 1;
  const pairs = pairUnbounded(scene.items, bvh.unbounded, holes);
  return { bvh, textures, meshes, holes, pairs, layout: planLayout(scene, bvh, textures, pairs, meshes) };
}

export function packScene(scene: Scene, options: PackOptions = {}): PackedScene {
  const { allocate = newBuffer, hierarchy = true } = options;
  const meshes = planMeshes(scene);
  const plan = planPack(scene, buildHierarchy(scene.items, meshes, hierarchy), planTextures(scene), meshes);
  return writeScene(scene, plan, allocate);
}

/** Writes every section of `scene` as `plan` lays it out, into a buffer from `allocate`. */
function writeScene(scene: Scene, plan: PackPlan, allocate: SceneAllocator): PackedScene {
  const byteLength = plan.layout[Header.ByteLength];
  const { buffer, byteOffset } = allocate(byteLength);
  const packed = { buffer, byteOffset, byteLength };
  const views = writeHeader(packed, scene, plan.layout);

  writeLights(views.lights, scene);
  writeHierarchy(views, plan.bvh);
  views.lattice.set(LATTICE_HASH);
  writeMeshes(views, plan.meshes);

  const texels = views.texels;
  const textureRecords = views.textures;
  let firstTexel = 0;
  plan.textures.variants.forEach(({ image, colourKey }, i) => {
    const count = image.width * image.height;
    texels.set(image.rgba.subarray(0, count * 4), firstTexel * 4);
    if (colourKey >= 0) {
      const [r, g, b] = [(colourKey >> 16) & 255, (colourKey >> 8) & 255, colourKey & 255];
      for (let t = firstTexel * 4; t < (firstTexel + count) * 4; t += 4) {
        if (texels[t] === r && texels[t + 1] === g && texels[t + 2] === b) texels[t + 3] = 0;
      }
    }
    textureRecords[i * TEXTURE_STRIDE + TextureField.FirstTexel] = firstTexel;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Width] = image.width;
    textureRecords[i * TEXTURE_STRIDE + TextureField.Height] = image.height;
    firstTexel += count;
  });

  for (let i = 0; i < scene.items.count; i++) writeItem(views.items, scene.items, i, plan);
  writePairs(views, plan.pairs);
  return packed;
}

/** Writes every light's record. */
function writeLights(lights: Float64Array, scene: Scene): void {
  scene.lights.forEach((light, i) => {
    lights.set(light.position, i * LIGHT_STRIDE + LightField.Position);
    lights.set(light.color, i * LIGHT_STRIDE + LightField.Color);
    lights[i * LIGHT_STRIDE + LightField.Size] = light.size;
    lights[i * LIGHT_STRIDE + LightField.Samples] = light.samples;
  });
}

/** Writes the header of `scene` with the counts and offsets of `layout`; returns the views of the sections. */
/**
 * What `writeHeader` wrote of the settings that sizing a scene reads (see `resizeScene`), for a host
 * that holds only the packing: the page's Export… previews sizes and limits with them.
 */
export function sizedSceneOf(packed: PackedScene): SizedScene {
  const header = new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);
  const tag = header[Header.Sampling];
  return {
    width: header[Header.Width],
    height: header[Header.Height],
    distscreen: header[Header.Distscreen],
    supersample: header[Header.Supersample],
    sampling: SAMPLING_STRATEGIES.find((strategy) => TAG_OF_SAMPLING[strategy] === tag) ?? 'corner',
  };
}

function writeHeader(packed: PackedScene, scene: Scene, layout: Float64Array): ReturnType<typeof sceneViews> {
  const header = new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);
  const size = bufferSize(scene);
  for (const field of LAYOUT_FIELDS) header[field] = layout[field];
  header[Header.Width] = scene.width;
  header[Header.Height] = scene.height;
  header[Header.BufferWidth] = size.width;
  header[Header.BufferHeight] = size.height;
  header[Header.Supersample] = scene.supersample;
  header[Header.RandomRays] = scene.randomRays;
  header[Header.Distscreen] = scene.distscreen;
  header[Header.MaxBounces] = scene.maxBounces;
  header.set(scene.ambient, Header.Ambient);
  header.set(scene.eye.position, Header.EyePosition);
  const rotation = scene.eye.worldFromCamera;
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 3; col++) header[Header.EyeRotation + row * 3 + col] = rotation[col * 4 + row];
  }
  header[Header.Seed] = scene.seed;
  header[Header.RayTreeLimit] = MAX_TREE_RAYS;
  header[Header.Sampling] = TAG_OF_SAMPLING[scene.sampling];
  header[Header.SamplingThreshold] = scene.samplingThreshold;
  const sampling = samplingFacts(TAG_OF_SAMPLING[scene.sampling], scene.supersample, scene.randomRays);
  header[Header.SamplingGrid] = sampling.grid;
  header[Header.PassSampling] = sampling.passTag;
  header[Header.RaysPerSample] = sampling.raysPerSample;
  header[Header.BufferScale] = sampling.bufferScale;
  header[Header.Refines] = sampling.refines ? 1 : 0;
  return sceneViews(packed);
}

function writeHierarchy(views: ReturnType<typeof sceneViews>, bvh: BvhLayout): void {
  views.nodes.set(bvh.nodes);
  views.leaves.set(bvh.leaves);
  views.unbounded.set(bvh.unbounded);
}

/** Writes the record of item i, every field of it (so that a record rewritten in a copied buffer keeps nothing of the old one). */
function writeItem(records: Float64Array, items: SceneItems, i: number, plan: PackPlan): void {
  const at = i * ITEM_STRIDE;
  const shape = TAG_OF_SHAPE_INDEX[items.shape[i]];
  const axes = limitAxes(items, i);
  const holes = plan.holes[i] === 1;
  const radius = items.radius[i];
  records[at + ItemField.Shape] = shape;
  writeAffineRows(records, at + ItemField.ObjectFromWorld, items.objectFromWorld, i);
  records[at + ItemField.RadiusSquared] = radius * radius;
  records[at + ItemField.Radius] = radius;
  records[at + ItemField.LimitAxes] = axes;
  for (let k = 0; k < 6; k++) records[at + ItemField.Limits + k] = items.limits[i * 6 + k];
  records[at + ItemField.TextureHasHoles] = holes ? 1 : 0;
  const scale = shape === ShapeTag.Sphere && axes === 0 && !holes ? uniformScale(items.worldFromObject, i) : 0;
  const m = items.worldFromObject;
  records[at + ItemField.WorldSphere] = scale > 0 ? 1 : 0;
  records[at + ItemField.WorldCentre] = scale > 0 ? m[i * 16 + 12] : 0;
  records[at + ItemField.WorldCentre + 1] = scale > 0 ? m[i * 16 + 13] : 0;
  records[at + ItemField.WorldCentre + 2] = scale > 0 ? m[i * 16 + 14] : 0;
  records[at + ItemField.WorldRadiusSquared] = scale > 0 ? (radius * scale) ** 2 : 0;
  writeAffineRows(records, at + ItemField.WorldFromObject, m, i);
  for (let k = 0; k < 3; k++) {
    records[at + ItemField.Color + k] = items.color[i * 3 + k];
    records[at + ItemField.Color2 + k] = items.color2[i * 3 + k];
  }
  records[at + ItemField.Reflect] = items.reflect[i];
  records[at + ItemField.Opacity] = items.opacity[i];
  records[at + ItemField.Brightness] = items.brightness[i];
  records[at + ItemField.Intensity] = items.intensity[i];
  records[at + ItemField.CheckerSize] = items.checkerSize[i];
  records[at + ItemField.Texture] = plan.textures.variantOf[i];
  records[at + ItemField.TextureRepeat] = items.textureRepeat[i];
  records[at + ItemField.TextureScale] = items.textureScale[i];
  records[at + ItemField.NoiseMode] = items.noiseMode[i];
  records[at + ItemField.NoiseFrequency] = items.noiseFrequency[i];
  records[at + ItemField.NoiseOctaves] = items.noiseOctaves[i];
  records[at + ItemField.NoisePersistence] = items.noisePersistence[i];
  records[at + ItemField.PortalPartner] = items.portalPartner[i];
  // A portal's rays go out of its partner unbent (the compiler warns of the key there).
  records[at + ItemField.RefractIndex] = shape === ShapeTag.Portal ? 0 : items.refractIndex[i];
  records[at + ItemField.Mesh] = meshOfItem(items, i, plan.meshes);
  records[at + ItemField.Smooth] = items.smooth[i];
}

/** Writes the pairs (copies of their items' records, which must be written first) and the unpaired list. */
function writePairs(views: ReturnType<typeof sceneViews>, pairs: Pairs): void {
  const records = views.items;
  const out = views.pairs;
  for (let p = 0; p < pairs.count; p++) {
    const kind = pairs.kind[p];
    const at = p * PAIR_STRIDE;
    const radiusSquared = kind === PairKind.WorldSphere ? ItemField.WorldRadiusSquared : ItemField.RadiusSquared;
    for (let lane = 0; lane < 2; lane++) {
      const item = pairs.items[p * 2 + lane];
      const record = item * ITEM_STRIDE;
      out[at + PairField.Kind * 2 + lane] = kind;
      out[at + PairField.Item * 2 + lane] = item;
      for (let k = 0; k < 12; k++) out[at + (PairField.ObjectFromWorld + k) * 2 + lane] = records[record + ItemField.ObjectFromWorld + k];
      out[at + PairField.RadiusSquared * 2 + lane] = records[record + radiusSquared];
      for (let k = 0; k < 3; k++) out[at + (PairField.WorldCentre + k) * 2 + lane] = records[record + ItemField.WorldCentre + k];
    }
  }
  views.unpaired.set(pairs.unpaired);
}

/** Pairs of unbounded items of one kind: `kind[p]`, and the items at `items[2p]`, `items[2p + 1]`. */
interface Pairs {
  readonly count: number;
  readonly kind: Uint8Array;
  readonly items: Int32Array;
  readonly unpaired: Int32Array;
}

/**
 * Splits the unbounded items into pairs of one kind, which the kernel tests two at a time, and
 * the rest (other shapes, items with limits or texture holes, a kind's odd one out), in drawn
 * order. A nearest hit is the nearest root with ties to the first drawn, and an any-hit query a
 * yes or no, whatever order the items are tested in: so items may be regrouped freely.
 */
function pairUnbounded(items: SceneItems, unbounded: Int32Array, holes: Uint8Array): Pairs {
  const byKind = new Map<PairKind, number[]>();
  const unpaired: number[] = [];
  for (const i of unbounded) {
    const shape = TAG_OF_SHAPE_INDEX[items.shape[i]];
    let kind: PairKind | null = null;
    // Refracting see-through items are tested one by one: the shadow-ray search passes them over (`letsShadowsThrough`).
    const shadowClear = items.refractIndex[i] > 0 && items.opacity[i] < 1;
    if (limitAxes(items, i) === 0 && !holes[i] && !shadowClear) {
      if (shape === ShapeTag.Plane) kind = PairKind.Plane;
      else if (shape === ShapeTag.Cylinder) kind = PairKind.Cylinder;
      else if (shape === ShapeTag.Sphere && uniformScale(items.worldFromObject, i) > 0) kind = PairKind.WorldSphere;
    }
    if (kind === null) unpaired.push(i);
    else if (byKind.has(kind)) byKind.get(kind)!.push(i);
    else byKind.set(kind, [i]);
  }
  let count = 0;
  for (const members of byKind.values()) count += members.length >> 1;
  const kinds = new Uint8Array(count);
  const pairItems = new Int32Array(count * 2);
  let p = 0;
  for (const [kind, members] of byKind) {
    for (let k = 0; k + 1 < members.length; k += 2, p++) {
      kinds[p] = kind;
      pairItems[p * 2] = members[k];
      pairItems[p * 2 + 1] = members[k + 1];
    }
    if (members.length % 2 === 1) unpaired.push(members[members.length - 1]);
  }
  return { count, kind: kinds, items: pairItems, unpaired: Int32Array.from(unpaired).sort() };
}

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
 * with the same colour keys, and no item's world box may have moved (its shape, radius, limits and
 * transform are the same), it copies the previous buffer, hierarchy and all, and rewrites the
 * header, the lights, the records of the items that differ and the pairs. Else it packs afresh:
 * once the hierarchy is built again, writing every record costs no more than comparing and copying
 * them. `previous.packed` must be what `packScene` (or this) made of `previous.scene` with the same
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
  if (markChangedBoxes(before.items, items, changed) && hierarchy) return afresh();
  markChangedRecords(before.items, items, changed);
  markChangedWords(earlierTextures.variantOf, textures.variantOf, 1, changed);

  const plan = planPack(scene, { nodes: earlier.nodes, leaves: earlier.leaves, unbounded: earlier.unbounded }, textures, meshes);
  if (LAYOUT_FIELDS.some((field) => plan.layout[field] !== earlier.header[field])) {
    return { ...writeScene(scene, plan, allocate), rewrittenItems: null };
  }
  const byteLength = plan.layout[Header.ByteLength];
  const { buffer, byteOffset } = allocate(byteLength);
  new Uint8Array(buffer, byteOffset, byteLength).set(new Uint8Array(previous.packed.buffer, previous.packed.byteOffset, byteLength));
  const packed = { buffer, byteOffset, byteLength };
  const views = writeHeader(packed, scene, plan.layout);
  writeLights(views.lights, scene);
  let rewrittenItems = 0;
  for (let i = 0; i < items.count; i++) {
    if (!changed[i]) continue;
    writeItem(views.items, items, i, plan);
    rewrittenItems++;
  }
  writePairs(views, plan.pairs);
  return { ...packed, rewrittenItems };
}

/** Whether two revisions use the same texture variants in the same order (so their texels are the same bytes). */
function sameVariants(a: TexturePlan, b: TexturePlan): boolean {
  return (
    a.variants.length === b.variants.length &&
    a.variants.every((variant, i) => variant.image === b.variants[i].image && variant.colourKey === b.variants[i].colourKey)
  );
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
  for (const name of ['reflect', 'opacity', 'brightness', 'intensity', 'checkerSize', 'textureScale', 'refractIndex'] as const) numbers(name, 1);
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
