/**
 * A packed scene as hosts hold it (one buffer, see `layout.ts`), and the accessors they read it
 * through: nothing outside the tracer reads the layout's offsets.
 */

import { MAX_SAMPLES_PER_PIXEL } from '../../scene-lang/keys.ts';
import { samplingSetup } from './sampling-facts.ts';
import {
  HEADER_FIELDS,
  Header,
  ITEM_STRIDE,
  IntegratorTag,
  ItemField,
  LATTICE_BYTES,
  LIGHT_STRIDE,
  MESH_STRIDE,
  LightField,
  NODE_STRIDE,
  PAIR_STRIDE,
  ShapeTag,
  TEXTURE_STRIDE,
} from '../layout.ts';

/** The scene: `byteLength` bytes at `byteOffset` of `buffer`, in the layout of `layout.ts`. */
export interface PackedScene {
  readonly buffer: ArrayBuffer | SharedArrayBuffer;
  readonly byteOffset: number;
  readonly byteLength: number;
}

/** Rounds a byte count up to the 8-byte boundary every section starts on. */
export const align8 = (bytes: number) => Math.ceil(bytes / 8) * 8;
/** Rounds a byte count up to a 16-byte boundary: the pairs and meshes start on one, where the kernel's vector loads are aligned. */
export const align16 = (bytes: number) => Math.ceil(bytes / 16) * 16;

const header = (packed: PackedScene) => new Float64Array(packed.buffer, packed.byteOffset, HEADER_FIELDS);

/** The shown image's size, in pixels. */
export function imageSize(packed: PackedScene): { width: number; height: number } {
  const h = header(packed);
  return { width: h[Header.Width], height: h[Header.Height] };
}

/** `distscreen`: the distance from the eye to the screen plane, in image pixels (the camera gestures scale by it). */
export function distscreenOf(packed: PackedScene): number {
  return header(packed)[Header.Distscreen];
}

/** The traced buffer's size, in samples (`width·u × height·u`). */
export function sampleBufferSize(packed: PackedScene): { width: number; height: number } {
  const h = header(packed);
  return { width: h[Header.BufferWidth], height: h[Header.BufferHeight] };
}

/**
 * Buffer samples per pixel along each axis (u > 1), or pixels per sample inverted (u < 1): `highdef
 * u` for the corner strategy and for drafts, else 1 (one sample per pixel, the mean of its rays).
 */
export function supersampling(packed: PackedScene): number {
  return samplingSetup(header(packed)).bufferScale;
}

/** Whether the scene's pass plan ends with the adaptive refine pass (`REFINE_PASS`). */
export function refinesEdges(packed: PackedScene): boolean {
  return samplingSetup(header(packed)).refines;
}

/**
 * What a sample of the refine pass may cost at most, in samples of the passes before it (one
 * centre ray each): its centre ray again, its share of the tile's border, and k² jittered rays.
 */
export function refineSampleWeight(packed: PackedScene): number {
  const grid = samplingSetup(header(packed)).grid;
  return 2 + grid * grid;
}

/**
 * The share of pixels the render estimate assumes the adaptive pass refines: at the default
 * threshold `welcome` at `highdef 4` refines 30% of its pixels, and `sampling`, made of edges
 * and far checkers, 47% (`npm run bench -- --sampling`).
 */
export const ESTIMATED_REFINED_SHARE = 0.3;

/** Whether the scene is path traced (`integrator path`): its plan accumulates samples (`planPathTiles`). */
export function isPathTraced(packed: PackedScene): boolean {
  return header(packed)[Header.Integrator] === IntegratorTag.Path;
}

/** A path traced scene's samples per pixel (`spp`). */
export function samplesPerPixel(packed: PackedScene): number {
  return header(packed)[Header.SamplesPerPixel];
}

/**
 * Makes a path traced scene accumulate `spp` samples per pixel instead (the CLI's `--spp`): the
 * header is rewritten in place, before any worker holds the scene, so the plan, the estimate, the
 * kernel and a shard's scene digest all see it.
 */
export function setSamplesPerPixel(packed: PackedScene, spp: number): void {
  if (!Number.isInteger(spp) || spp < 1 || spp > MAX_SAMPLES_PER_PIXEL) throw new Error(`samples per pixel must be a whole number from 1 to ${MAX_SAMPLES_PER_PIXEL}, got ${spp}`);
  header(packed)[Header.SamplesPerPixel] = spp;
}

/** What a path traced scene's mean radiance is scaled by before it is encoded: 2^`exposure`. */
export function exposureScale(packed: PackedScene): number {
  return header(packed)[Header.ExposureScale];
}

/** How many items the scene draws, group copies included. */
export function drawnItemCount(packed: PackedScene): number {
  return header(packed)[Header.ItemCount];
}

/** What a render's cost grows with, for telling its time before it starts. */
export interface RenderCostFacts {
  /** Samples the render traces (width·u × height·u; path traced, pixels × `spp`). */
  readonly samples: number;
  /** Path traced only: the most scattering events on a path (`bounces`); null for the Whitted model. */
  readonly pathBounces: number | null;
  /**
   * Camera rays per sample, all passes together: 1 + n (corner), 1 (middle), k² (grid, random,
   * jittered); adaptive: 1, plus the refine pass's centre rays again (a tile and its border, about
   * 1) and k² for the `ESTIMATED_REFINED_SHARE` of pixels it refines.
   */
  readonly cameraRaysPerSample: number;
  readonly lights: number;
  /** Shadow rays per hit towards all lights: 1 per point light, `samples` per disc light. */
  readonly shadowRaysPerHit: number;
  readonly maxBounces: number;
  /** Whether any item reflects or lets light through (so rays go on after their first hit). */
  readonly bounces: boolean;
  /** Whether any item refracts: its hits send a bent ray and a Fresnel reflection, two rays for one. */
  readonly refracts: boolean;
}

export function renderCostFacts(packed: PackedScene): RenderCostFacts {
  const h = header(packed);
  const items = new Float64Array(packed.buffer, packed.byteOffset + h[Header.ItemsAt], h[Header.ItemCount] * ITEM_STRIDE);
  let bounces = false;
  let refracts = false;
  for (let at = 0; at < items.length && !refracts; at += ITEM_STRIDE) {
    const through = items[at + ItemField.Opacity] < 1;
    bounces ||= items[at + ItemField.Reflect] > 0 || through || items[at + ItemField.Shape] === ShapeTag.Portal;
    refracts = through && items[at + ItemField.RefractIndex] > 0;
  }
  const lights = new Float64Array(packed.buffer, packed.byteOffset + h[Header.LightsAt], h[Header.LightCount] * LIGHT_STRIDE);
  let shadowRaysPerHit = 0;
  for (let at = 0; at < lights.length; at += LIGHT_STRIDE) shadowRaysPerHit += lights[at + LightField.Size] > 0 ? lights[at + LightField.Samples] : 1;
  const pathTraced = h[Header.Integrator] === IntegratorTag.Path;
  return {
    samples: h[Header.BufferWidth] * h[Header.BufferHeight] * (pathTraced ? h[Header.SamplesPerPixel] : 1),
    pathBounces: pathTraced ? h[Header.PathBounces] : null,
    cameraRaysPerSample: pathTraced ? 1 : cameraRaysPerSample(h),
    lights: h[Header.LightCount],
    shadowRaysPerHit,
    maxBounces: h[Header.MaxBounces],
    bounces,
    refracts,
  };
}

function cameraRaysPerSample(h: Float64Array): number {
  const sampling = samplingSetup(h);
  if (!sampling.refines) return sampling.raysPerSample;
  return sampling.raysPerSample + 1 + ESTIMATED_REFINED_SHARE * sampling.grid * sampling.grid;
}

/** Typed views of every section, for the tracer's own reading. */
export interface SceneViews {
  readonly header: Float64Array;
  readonly lights: Float64Array;
  readonly items: Float64Array;
  readonly nodes: Float64Array;
  readonly leaves: Int32Array;
  readonly unbounded: Int32Array;
  readonly pairs: Float64Array;
  readonly unpaired: Int32Array;
  readonly textures: Float64Array;
  readonly lattice: Uint8Array;
  readonly texels: Uint8Array;
  readonly meshes: Float64Array;
  /** The mesh data section, which the mesh records' offsets count into. */
  readonly meshData: Uint8Array;
}

export function sceneViews(packed: PackedScene): SceneViews {
  const { buffer, byteOffset } = packed;
  const h = header(packed);
  const f64 = (at: Header, count: number) => new Float64Array(buffer, byteOffset + h[at], count);
  const i32 = (at: Header, count: number) => new Int32Array(buffer, byteOffset + h[at], count);
  return {
    header: h,
    lights: f64(Header.LightsAt, h[Header.LightCount] * LIGHT_STRIDE),
    items: f64(Header.ItemsAt, h[Header.ItemCount] * ITEM_STRIDE),
    nodes: f64(Header.NodesAt, h[Header.NodeCount] * NODE_STRIDE),
    leaves: i32(Header.LeavesAt, h[Header.LeafItemCount]),
    unbounded: i32(Header.UnboundedAt, h[Header.UnboundedCount]),
    pairs: f64(Header.PairsAt, h[Header.PairCount] * PAIR_STRIDE),
    unpaired: i32(Header.UnpairedAt, h[Header.UnpairedCount]),
    textures: f64(Header.TexturesAt, h[Header.TextureCount] * TEXTURE_STRIDE),
    lattice: new Uint8Array(buffer, byteOffset + h[Header.LatticeAt], LATTICE_BYTES),
    texels: new Uint8Array(buffer, byteOffset + h[Header.TexelsAt], h[Header.TexelBytes]),
    meshes: f64(Header.MeshesAt, h[Header.MeshCount] * MESH_STRIDE),
    meshData: new Uint8Array(buffer, byteOffset + h[Header.MeshDataAt], h[Header.MeshDataBytes]),
  };
}
