/**
 * Packs a scene graph into one buffer in the layout of `layout.ts`: what the tracer reads per ray,
 * and what crosses to workers (a transferable or shared buffer; no classes, no closures). The
 * items are read straight from the scene's columns, with nothing allocated per item. After an edit,
 * `repackScene` (`repack.ts`) copies the previous buffer and rewrites only what the edit changed.
 */

import type { IntegratorName, SamplingStrategy, Scene, SceneItems, SizedScene } from '../../scene-lang/index.ts';
import { MAX_TREE_RAYS, SAMPLING_STRATEGIES, bufferSize } from '../../scene-lang/index.ts';
import { srgbToLinear } from '../colour-space.ts';
import {
  HEADER_FIELDS,
  Header,
  ITEM_STRIDE,
  IntegratorTag,
  ItemField,
  LATTICE_BYTES,
  LIGHT_STRIDE,
  LightField,
  MESH_STRIDE,
  NODE_STRIDE,
  PAIR_STRIDE,
  SamplingTag,
  ShapeTag,
  TEXTURE_STRIDE,
} from '../layout.ts';
import { buildHierarchy } from './item-bounds.ts';
import { TAG_OF_SHAPE_INDEX, limitAxes, uniformScale } from './item-shape.ts';
import { meshOfItem, planMeshes, writeMeshes, type MeshPlan } from './meshes.ts';
import { align16, align8, sceneViews, type PackedScene, type SceneViews } from './packed-scene.ts';
import { pairUnbounded, writePairs, type Pairs } from './pairs.ts';
import { LATTICE_HASH } from './perlin.ts';
import { samplingFacts } from './sampling-facts.ts';
import type { BvhLayout } from './scene-bvh.ts';
import { planTextures, textureHasHoles, writeTextures, type TexturePlan } from './textures.ts';

const TAG_OF_SAMPLING: Record<SamplingStrategy, SamplingTag> = {
  corner: SamplingTag.Corner,
  middle: SamplingTag.Middle,
  grid: SamplingTag.Grid,
  random: SamplingTag.Random,
  jittered: SamplingTag.Jittered,
  adaptive: SamplingTag.Adaptive,
};

const TAG_OF_INTEGRATOR: Record<IntegratorName, IntegratorTag> = {
  whitted: IntegratorTag.Whitted,
  path: IntegratorTag.Path,
};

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

/** The default allocator: a new ArrayBuffer of the scene's length. */
export const newBuffer: SceneAllocator = (byteLength) => ({ buffer: new ArrayBuffer(byteLength), byteOffset: 0 });

/** Writes column-major 4×4 affine matrix `m` of `matrices` (16 numbers each) as row-major 3×4 at `out[at]`. */
function writeAffineRows(out: Float64Array, at: number, matrices: Float64Array, m: number): void {
  // Written out: V8 does not unroll the loops of this, the records' most written numbers.
  const from = m * 16;
  out[at] = matrices[from];
  out[at + 1] = matrices[from + 4];
  out[at + 2] = matrices[from + 8];
  out[at + 3] = matrices[from + 12];
  out[at + 4] = matrices[from + 1];
  out[at + 5] = matrices[from + 5];
  out[at + 6] = matrices[from + 9];
  out[at + 7] = matrices[from + 13];
  out[at + 8] = matrices[from + 2];
  out[at + 9] = matrices[from + 6];
  out[at + 10] = matrices[from + 10];
  out[at + 11] = matrices[from + 14];
}

/**
 * Copies `count` (3 or 6, a record's runs) numbers of `from` at `start` to `out` at `at`, written
 * out as the matrices are: a loop of a record's few numbers costs more than its stores.
 */
function writeNumbers(out: Float64Array, at: number, from: Float64Array, start: number, count: 3 | 6): void {
  out[at] = from[start];
  out[at + 1] = from[start + 1];
  out[at + 2] = from[start + 2];
  if (count === 3) return;
  out[at + 3] = from[start + 3];
  out[at + 4] = from[start + 4];
  out[at + 5] = from[start + 5];
}

/** Everything decided before a byte is written: the hierarchy, textures, pairs and where each section goes. */
export interface PackPlan {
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
export const LAYOUT_FIELDS = [
  Header.LightCount, Header.ItemCount, Header.NodeCount, Header.LeafItemCount, Header.UnboundedCount, Header.TextureCount,
  Header.TexelBytes, Header.LightsAt, Header.ItemsAt, Header.NodesAt, Header.LeavesAt, Header.UnboundedAt, Header.TexturesAt,
  Header.LatticeAt, Header.TexelsAt, Header.ByteLength, Header.PairCount, Header.UnpairedCount, Header.PairsAt, Header.UnpairedAt,
  Header.MeshCount, Header.MeshesAt, Header.MeshDataAt, Header.MeshDataBytes,
] as const;

/** Plans the packing of `scene` over hierarchy `bvh`: which items have texture holes, the pairs, the layout. */
export function planPack(scene: Scene, bvh: BvhLayout, textures: TexturePlan, meshes: MeshPlan): PackPlan {
  const variantHasHoles = textures.variants.map(textureHasHoles);
  const holes = new Uint8Array(scene.items.count);
  for (let i = 0; i < holes.length; i++) if (textures.variantOf[i] >= 0 && variantHasHoles[textures.variantOf[i]]) holes[i] = 1;
  const pairs = pairUnbounded(scene.items, bvh.unbounded, holes);
  return { bvh, textures, meshes, holes, pairs, layout: planLayout(scene, bvh, textures, pairs, meshes) };
}

/** Packs `scene` into a buffer from `options.allocate` (by default a new one), as `layout.ts` lays it out. */
export function packScene(scene: Scene, options: PackOptions = {}): PackedScene {
  const { allocate = newBuffer, hierarchy = true } = options;
  const meshes = planMeshes(scene);
  const plan = planPack(scene, buildHierarchy(scene.items, meshes, hierarchy), planTextures(scene), meshes);
  return writeScene(scene, plan, allocate);
}

/** Writes every section of `scene` as `plan` lays it out, into a buffer from `allocate`. */
export function writeScene(scene: Scene, plan: PackPlan, allocate: SceneAllocator): PackedScene {
  const byteLength = plan.layout[Header.ByteLength];
  const { buffer, byteOffset } = allocate(byteLength);
  const packed = { buffer, byteOffset, byteLength };
  const views = writeHeader(packed, scene, plan.layout);

  writeLights(views.lights, scene);
  writeHierarchy(views, plan.bvh);
  views.lattice.set(LATTICE_HASH);
  writeMeshes(views, plan.meshes);
  writeTextures(views, plan.textures);

  for (let i = 0; i < scene.items.count; i++) writeItem(views.items, scene.items, i, plan, scene.integrator);
  writePairs(views, plan.pairs);
  return packed;
}

/**
 * Writes every light's record (every field of it, so that a record rewritten in a copied buffer
 * keeps nothing of the old one). The path integrator's fields are written for integrator path
 * only: a Whitted scene's stay 0.
 */
export function writeLights(lights: Float64Array, scene: Scene): void {
  const path = scene.integrator === 'path';
  scene.lights.forEach((light, i) => {
    const at = i * LIGHT_STRIDE;
    lights.set(light.position, at + LightField.Position);
    lights.set(light.color, at + LightField.Color);
    lights[at + LightField.Size] = light.size;
    lights[at + LightField.Samples] = light.samples;
    // A light has no intensity key: its colour is its whole share (as LightField.Color is).
    for (let k = 0; k < 3; k++) lights[at + LightField.RadiantIntensity + k] = path ? srgbToLinear(light.color[k]) * light.power : 0;
  });
}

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
    // A Whitted scene's sizing names no integrator, as a scene graph's need not (`BufferSizing`).
    ...(header[Header.Integrator] === IntegratorTag.Path ? { integrator: 'path' as const } : {}),
  };
}

/** Writes the header of `scene` with the counts and offsets of `layout`; returns the views of the sections. */
export function writeHeader(packed: PackedScene, scene: Scene, layout: Float64Array): SceneViews {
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
  writePathHeader(header, scene);
  header.set(scene.eye.position, Header.EyePosition);
  const rotation = scene.eye.worldFromCamera;
  for (let row = 0; row < 3; row++) {
    for (let col = 0; col < 3; col++) header[Header.EyeRotation + row * 3 + col] = rotation[col * 4 + row];
  }
  header[Header.Seed] = scene.seed;
  header[Header.RayTreeLimit] = MAX_TREE_RAYS;
  header[Header.Sampling] = TAG_OF_SAMPLING[scene.sampling];
  header[Header.SamplingThreshold] = scene.samplingThreshold;
  const sampling = samplingFacts(TAG_OF_SAMPLING[scene.sampling], scene.supersample, scene.randomRays, TAG_OF_INTEGRATOR[scene.integrator]);
  header[Header.SamplingGrid] = sampling.grid;
  header[Header.PassSampling] = sampling.passTag;
  header[Header.RaysPerSample] = sampling.raysPerSample;
  header[Header.BufferScale] = sampling.bufferScale;
  header[Header.Refines] = sampling.refines ? 1 : 0;
  return sceneViews(packed);
}

/**
 * The header's fields of the path integrator: for integrator path its settings, with the sky's
 * colour decoded to linear radiance; for a Whitted scene all 0 (`Header.Integrator` is then
 * `IntegratorTag.Whitted`), so that its header is the one it always had but for these zeros.
 */
function writePathHeader(header: Float64Array, scene: Scene): void {
  const path = scene.integrator === 'path';
  header[Header.Integrator] = TAG_OF_INTEGRATOR[scene.integrator];
  header[Header.SamplesPerPixel] = path ? scene.samplesPerPixel : 0;
  header[Header.PathBounces] = path ? scene.pathBounces : 0;
  for (let k = 0; k < 3; k++) header[Header.Sky + k] = path ? srgbToLinear(scene.sky[k]) * scene.skyPower : 0;
  header[Header.ExposureScale] = path ? 2 ** scene.exposure : 0;
  header[Header.LensRadius] = path ? scene.eye.lensRadius : 0;
  header[Header.FocusDistance] = path ? scene.eye.focusDistance : 0;
}

function writeHierarchy(views: SceneViews, bvh: BvhLayout): void {
  views.nodes.set(bvh.nodes);
  views.leaves.set(bvh.leaves);
  views.unbounded.set(bvh.unbounded);
}

/** Writes the record of item i, every field of it (so that a record rewritten in a copied buffer keeps nothing of the old one). */
export function writeItem(records: Float64Array, items: SceneItems, i: number, plan: PackPlan, integrator: IntegratorName): void {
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
  writeNumbers(records, at + ItemField.Limits, items.limits, i * 6, 6);
  records[at + ItemField.TextureHasHoles] = holes ? 1 : 0;
  const scale = shape === ShapeTag.Sphere && axes === 0 && !holes ? uniformScale(items.worldFromObject, i) : 0;
  const m = items.worldFromObject;
  records[at + ItemField.WorldSphere] = scale > 0 ? 1 : 0;
  records[at + ItemField.WorldCentre] = scale > 0 ? m[i * 16 + 12] : 0;
  records[at + ItemField.WorldCentre + 1] = scale > 0 ? m[i * 16 + 13] : 0;
  records[at + ItemField.WorldCentre + 2] = scale > 0 ? m[i * 16 + 14] : 0;
  records[at + ItemField.WorldRadiusSquared] = scale > 0 ? (radius * scale) ** 2 : 0;
  writeAffineRows(records, at + ItemField.WorldFromObject, m, i);
  writeNumbers(records, at + ItemField.Color, items.color, i * 3, 3);
  writeNumbers(records, at + ItemField.Color2, items.color2, i * 3, 3);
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
  writePathItem(records, at, items, i, integrator === 'path');
}

/**
 * The path integrator's fields of item i's record at `at`: its emitted radiance, GGX α and
 * linear albedos for integrator path (`path`), else 0.
 */
function writePathItem(records: Float64Array, at: number, items: SceneItems, i: number, path: boolean): void {
  const intensity = items.intensity[i];
  const power = items.emissionPower[i];
  for (let k = 0; k < 3; k++) {
    records[at + ItemField.Emission + k] = path ? srgbToLinear(items.emission[i * 3 + k]) * power : 0;
    // An albedo above 1 would reflect more light than reaches the surface.
    records[at + ItemField.Albedo + k] = path ? Math.min(1, srgbToLinear(items.color[i * 3 + k]) * intensity) : 0;
    records[at + ItemField.Albedo2 + k] = path ? Math.min(1, srgbToLinear(items.color2[i * 3 + k]) * intensity) : 0;
  }
  const roughness = items.roughness[i];
  records[at + ItemField.Roughness] = path ? roughness * roughness : 0;
}
