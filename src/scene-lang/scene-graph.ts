/**
 * The scene graph: what a `.rt` file means, with every default filled in, angles turned to
 * transforms and percentages to fractions. It is the compiler's output and the packer's input;
 * it knows nothing of text positions beyond what diagnostics need, and nothing of rays.
 */

import { SHAPE_TYPES, type IntegratorName, type SamplingStrategy, type ShapeType } from './keys.ts';

/** Perlin post-functions, by the numbers of the `pnoise` key: 0 none, 1 plain, 2 rings, 3 cosine. */
export type NoiseMode = 0 | 1 | 2 | 3;

/** An RGB colour with channels in [0, 1] (brightness may push shaded colours above). */
export type Rgb = readonly [number, number, number];
export type Vec3 = readonly [number, number, number];

/** A decoded image: `width × height` texels, RGBA, 8 bits each, rows top to bottom. */
export interface Texture {
  readonly width: number;
  readonly height: number;
  readonly rgba: Uint8Array | Uint8ClampedArray;
}

/** The largest texture side accepted, in texels. */
export const MAX_TEXTURE_SIDE = 8192;

/**
 * The most triangles one mesh may have, and all the meshes of a scene together (each mesh counted
 * once, however many items draw it). Each costs the tracer its three indices and a share of the
 * hierarchy and vertices (about 100 bytes with normals), in every worker when memory is not shared,
 * so 4 M is about 400 MB: the benchmark's million-triangle terrain four times over.
 */
export const MAX_MESH_TRIANGLES = 4 * 1024 * 1024;

/**
 * A triangle mesh, as read from a Wavefront OBJ file. A vertex is one distinct (position, texture
 * coordinate, normal) triple of the file's faces, so every per-vertex array has one entry per
 * vertex and a triangle is three vertex indices.
 */
export interface TriangleMesh {
  /** xyz per vertex (3 each), in the model's own units: object space before the item's `scale`. */
  readonly positions: Float64Array;
  /** Three vertex indices per triangle, in the file's winding order. */
  readonly triangles: Uint32Array;
  /**
   * A unit normal per vertex (3 each): the file's `vn` where a face gives one, elsewhere the
   * angle-weighted mean of the normals of the faces that share the vertex's position. `smooth 1`
   * interpolates them; flat shading reads the face's own normal and ignores them.
   */
  readonly normals: Float64Array;
  /** Texture coordinates per vertex (2 each) from `vt`, or null when no face gives them. */
  readonly uvs: Float64Array | null;
}

export interface SceneMesh {
  /** The path as written in the scene (the key meshes are loaded by). */
  readonly path: string;
  readonly mesh: TriangleMesh;
}

export interface SceneTexture {
  /** The path as written in the scene (the key textures are loaded by). */
  readonly path: string;
  readonly image: Texture;
}

/**
 * Every drawn item, column by column: item i's fields are at i (or at i·k for a field of k
 * numbers) of each array. A large scene is a few dozen arrays rather than an object and a handful
 * of arrays per item, so building it, packing it and keeping it cost little beyond the numbers.
 * Read one item as an object with `sceneItem` (for tests and rare readers).
 */
export interface SceneItems {
  readonly count: number;
  /** The shape, as an index into `SHAPE_TYPES` (the language's names). */
  readonly shape: Uint8Array;
  /** Object space → world space (16 per item: column-major 4×4, as gl-matrix lays it out). */
  readonly worldFromObject: Float64Array;
  /** World space → object space: the inverse of `worldFromObject` (16 per item). */
  readonly objectFromWorld: Float64Array;
  readonly radius: Float64Array;
  /** RGB in [0, 1] (3 per item); color2 is the checkerboard's and the noise's second colour. */
  readonly color: Float64Array;
  readonly color2: Float64Array;
  /** Fractions in [0, 1] (brightness and intensity may exceed it). */
  readonly reflect: Float64Array;
  readonly opacity: Float64Array;
  readonly brightness: Float64Array;
  readonly intensity: Float64Array;
  /** `refract_index`, or 0 for none (light through the item goes straight on). */
  readonly refractIndex: Float64Array;
  /** `emit`: RGB in [0, 1] as written, sRGB-encoded (3 per item); zeros for an item that gives no `emit`. */
  readonly emission: Float64Array;
  /** `emit_power` for an item that gives `emit`, else 0. */
  readonly emissionPower: Float64Array;
  /** `roughness` as a fraction in [0, 1] (the packer squares it into GGX's α). */
  readonly roughness: Float64Array;
  /** `xmin xmax ymin ymax zmin zmax` in object space (6 per item); an axis with min ≥ max is not cut. */
  readonly limits: Float64Array;
  /** Checker square size, or 0 for none. */
  readonly checkerSize: Float64Array;
  /** Index into `Scene.textures`, or -1 for none. */
  readonly texture: Int32Array;
  /** 1 when the texture repeats. */
  readonly textureRepeat: Uint8Array;
  readonly textureScale: Float64Array;
  /** 1 when texels of `colourKey` are made transparent (`tex_cut` with `tex_color_cut`). */
  readonly hasColourKey: Uint8Array;
  /** That texel colour as 0–255 bytes (3 per item; zeros without a key). */
  readonly colourKey: Uint8Array;
  /** A `NoiseMode`, then the noise's base frequency, octave count and persistence. */
  readonly noiseMode: Uint8Array;
  readonly noiseFrequency: Float64Array;
  readonly noiseOctaves: Uint8Array;
  readonly noisePersistence: Float64Array;
  /** Index of the paired portal, or -1. */
  readonly portalPartner: Int32Array;
  /** Index into `Scene.meshes` for a mesh item, or -1. */
  readonly mesh: Int32Array;
  /** 1 when a mesh item interpolates its vertex normals (`smooth 1`). */
  readonly smooth: Uint8Array;
  /** Index in `SceneAst.blocks` of the item block this item was drawn from. */
  readonly sourceBlock: Int32Array;
  /** Index in `SceneAst.blocks` of the group block that drew this copy, or -1 for an ungrouped item. */
  readonly groupBlock: Int32Array;
}

/**
 * Bytes per item of each column, in the order they lie in one buffer: widest elements first, so
 * that every column stays aligned (numbers 8 bytes each, indices 4, bytes 1).
 */
const COLUMN_BYTES: Record<Exclude<keyof SceneItems, 'count'>, number> = {
  worldFromObject: 128, objectFromWorld: 128, radius: 8, color: 24, color2: 24, reflect: 8, opacity: 8, brightness: 8,
  intensity: 8, refractIndex: 8, emission: 24, emissionPower: 8, roughness: 8, limits: 48, checkerSize: 8, textureScale: 8, noiseFrequency: 8, noisePersistence: 8,
  texture: 4, portalPartner: 4, mesh: 4, sourceBlock: 4, groupBlock: 4,
  shape: 1, textureRepeat: 1, hasColourKey: 1, colourKey: 3, noiseMode: 1, noiseOctaves: 1, smooth: 1,
};

/** A column's element type, by its name (the widths are `COLUMN_BYTES`). */
type ColumnName = keyof typeof COLUMN_BYTES;
export type ItemColumn = SceneItems[ColumnName];

/**
 * Zeroed columns for `count` items, all in one buffer: one large allocation rather than two dozen,
 * which spares a large scene's heap a full collection per column.
 */
export function newSceneItems(count: number): SceneItems {
  let bytes = 0;
  for (const size of Object.values(COLUMN_BYTES)) bytes += size * count;
  const buffer = new ArrayBuffer(bytes);
  let at = 0;
  const take = (name: ColumnName) => {
    const from = at;
    at += COLUMN_BYTES[name] * count;
    return from;
  };
  return sceneItemsOf(count, {
    f64: (name) => new Float64Array(buffer, take(name), (COLUMN_BYTES[name] / 8) * count),
    i32: (name) => new Int32Array(buffer, take(name), count),
    u8: (name) => new Uint8Array(buffer, take(name), COLUMN_BYTES[name] * count),
  });
}

/** Where `sceneItemsOf` takes each column from, by its element type. */
export interface ColumnSource {
  f64(name: ColumnName): Float64Array;
  i32(name: ColumnName): Int32Array;
  u8(name: ColumnName): Uint8Array;
}

/**
 * Item columns for `count` items, each taken from `source` in the table's order: written out
 * once, here, so that every scene's columns have one shape (an object of one hidden class).
 */
export function sceneItemsOf(count: number, source: ColumnSource): SceneItems {
  const { f64, i32, u8 } = source;
  return {
    count,
    worldFromObject: f64('worldFromObject'),
    objectFromWorld: f64('objectFromWorld'),
    radius: f64('radius'),
    color: f64('color'),
    color2: f64('color2'),
    reflect: f64('reflect'),
    opacity: f64('opacity'),
    brightness: f64('brightness'),
    intensity: f64('intensity'),
    refractIndex: f64('refractIndex'),
    emission: f64('emission'),
    emissionPower: f64('emissionPower'),
    roughness: f64('roughness'),
    limits: f64('limits'),
    checkerSize: f64('checkerSize'),
    textureScale: f64('textureScale'),
    noiseFrequency: f64('noiseFrequency'),
    noisePersistence: f64('noisePersistence'),
    texture: i32('texture'),
    portalPartner: i32('portalPartner'),
    mesh: i32('mesh'),
    sourceBlock: i32('sourceBlock'),
    groupBlock: i32('groupBlock'),
    shape: u8('shape'),
    textureRepeat: u8('textureRepeat'),
    hasColourKey: u8('hasColourKey'),
    colourKey: u8('colourKey'),
    noiseMode: u8('noiseMode'),
    noiseOctaves: u8('noiseOctaves'),
    smooth: u8('smooth'),
  };
}

/** Columns for `count` items holding the first items of `items` (as many as fit), the rest zeroed. */
export function resizeSceneItems(items: SceneItems, count: number): SceneItems {
  const resized = newSceneItems(count);
  const kept = Math.min(count, items.count);
  if (kept === 0) return resized;
  for (const [name, column] of Object.entries(resized) as [keyof SceneItems, SceneItems[keyof SceneItems]][]) {
    if (typeof column === 'number') continue;
    const width = column.length / count;
    column.set((items[name] as typeof column).subarray(0, kept * width));
  }
  return resized;
}

/** Copies items [from, from + count) of `source`, every column, to items [to, to + count) of `target`. */
export function copySceneItemRows(source: SceneItems, from: number, target: SceneItems, to: number, count: number): void {
  if (count === 0) return;
  for (const [name, column] of Object.entries(target) as [keyof SceneItems, SceneItems[keyof SceneItems]][]) {
    if (typeof column === 'number') continue;
    const width = column.length / target.count;
    column.set((source[name] as typeof column).subarray(from * width, (from + count) * width), to * width);
  }
}

/** The shape of item i, by its name in the language. */
export function itemShape(items: SceneItems, i: number): ShapeType {
  return SHAPE_TYPES[items.shape[i]];
}

/** One drawn item as a plain object: a copy of its columns (matrices are views of them). */
export interface SceneItem {
  readonly shape: ShapeType;
  readonly worldFromObject: Float64Array;
  readonly objectFromWorld: Float64Array;
  readonly radius: number;
  readonly color: Rgb;
  readonly color2: Rgb;
  readonly reflect: number;
  readonly opacity: number;
  readonly brightness: number;
  readonly intensity: number;
  /** 0 for none. */
  readonly refractIndex: number;
  /** Encoded as written; zeros (and power 0) for none. */
  readonly emission: Rgb;
  readonly emissionPower: number;
  readonly roughness: number;
  readonly limits: readonly number[];
  readonly checkerSize: number;
  readonly texture: number;
  readonly textureRepeat: boolean;
  readonly textureScale: number;
  readonly colourKey: Rgb | null;
  readonly noise: {
    readonly mode: NoiseMode;
    readonly frequency: number;
    readonly octaves: number;
    readonly persistence: number;
  };
  readonly portalPartner: number;
  readonly mesh: number;
  readonly smooth: boolean;
  readonly sourceBlock: number;
  readonly groupBlock: number;
}

/** Item i of `items` as an object; allocates, so it is for tests and rare readers, not for loops over a scene. */
export function sceneItem(items: SceneItems, i: number): SceneItem {
  if (!(i >= 0 && i < items.count)) throw new RangeError(`item ${i} is not among the ${items.count} drawn items`);
  const triple = (column: Float64Array | Uint8Array): Rgb => [column[i * 3], column[i * 3 + 1], column[i * 3 + 2]];
  return {
    shape: itemShape(items, i),
    worldFromObject: items.worldFromObject.subarray(i * 16, i * 16 + 16),
    objectFromWorld: items.objectFromWorld.subarray(i * 16, i * 16 + 16),
    radius: items.radius[i],
    color: triple(items.color),
    color2: triple(items.color2),
    reflect: items.reflect[i],
    opacity: items.opacity[i],
    brightness: items.brightness[i],
    intensity: items.intensity[i],
    refractIndex: items.refractIndex[i],
    emission: triple(items.emission),
    emissionPower: items.emissionPower[i],
    roughness: items.roughness[i],
    limits: Array.from(items.limits.subarray(i * 6, i * 6 + 6)),
    checkerSize: items.checkerSize[i],
    texture: items.texture[i],
    textureRepeat: items.textureRepeat[i] === 1,
    textureScale: items.textureScale[i],
    colourKey: items.hasColourKey[i] === 1 ? triple(items.colourKey) : null,
    noise: {
      mode: items.noiseMode[i] as NoiseMode,
      frequency: items.noiseFrequency[i],
      octaves: items.noiseOctaves[i],
      persistence: items.noisePersistence[i],
    },
    portalPartner: items.portalPartner[i],
    mesh: items.mesh[i],
    smooth: items.smooth[i] === 1,
    sourceBlock: items.sourceBlock[i],
    groupBlock: items.groupBlock[i],
  };
}

/** Every item as an object (see `sceneItem`). */
export function sceneItemList(items: SceneItems): SceneItem[] {
  return Array.from({ length: items.count }, (_, i) => sceneItem(items, i));
}

export interface Light {
  readonly position: Vec3;
  readonly color: Rgb;
  /** Diameter of the disc the light is (facing the point it lights); 0 for a point light. */
  readonly size: number;
  /** Shadow rays per hit towards the disc; 1 for a point light. */
  readonly samples: number;
  /** `power`: with integrator path, the radiant intensity is the decoded colour times this. */
  readonly power: number;
}

export interface Scene {
  /** Size of the shown image, in pixels. */
  readonly width: number;
  readonly height: number;
  /** `highdef u`: samples per pixel along each axis (u > 1), or pixels per sample inverted (u < 1). */
  readonly supersample: number;
  /** `highdef … n`: extra random rays per traced sample (the `corner` strategy only). */
  readonly randomRays: number;
  /** `sampling`: where each pixel's camera rays go (see `SamplingTag` in the tracer's layout). */
  readonly sampling: SamplingStrategy;
  /** `sampling_threshold`: 8-bit steps past which `adaptive` refines a pixel. */
  readonly samplingThreshold: number;
  readonly distscreen: number;
  readonly maxBounces: number;
  /** `integrator`: the light transport. The fields below it up to `ambient` are read only by `path`. */
  readonly integrator: IntegratorName;
  /** `spp`: samples per pixel to accumulate. */
  readonly samplesPerPixel: number;
  /** `bounces`: the most scattering events on a path. */
  readonly pathBounces: number;
  /** `sky`: RGB in [0, 1] as written, sRGB-encoded; and `sky_power`. */
  readonly sky: Rgb;
  readonly skyPower: number;
  /** `exposure`, in stops. */
  readonly exposure: number;
  /** `l_color × l_intensity`. */
  readonly ambient: Rgb;
  readonly eye: {
    readonly position: Vec3;
    /** Camera space → world space, rotation only. */
    readonly worldFromCamera: Float64Array;
    /** `aperture`: the thin lens's radius, in scene units (0: a pinhole). */
    readonly lensRadius: number;
    /** `focus`: the distance along the view axis in focus (by default `distscreen`). */
    readonly focusDistance: number;
  };
  readonly lights: readonly Light[];
  /** Every drawn item: ungrouped items in text order, then one copy per group instance. */
  readonly items: SceneItems;
  readonly textures: readonly SceneTexture[];
  /** The triangle meshes that mesh items draw, each once however many items draw it. */
  readonly meshes: readonly SceneMesh[];
  /**
   * Seeds the random rays and the soft lights' sample patterns; derived from the scene's content so
   * renders are reproducible (0 for a scene with neither — no `highdef n`, no random, jittered or
   * adaptive sampling and no light with a size — which nothing else reads it for).
   */
  readonly seed: number;
}

/** What the traced buffer's size depends on; a scene that names no integrator is `whitted`'s. */
export type BufferSizing = Pick<Scene, 'width' | 'height' | 'supersample' | 'sampling'> & { readonly integrator?: IntegratorName };

/**
 * The traced buffer's size: `width·u × height·u` samples for the `corner` strategy and for drafts
 * (u < 1); otherwise one sample per pixel, `width × height`, each the mean of its k×k rays. A path
 * traced scene is always one sample per pixel: the tracer spreads its `spp` samples over the pixel.
 */
export function bufferSize(scene: BufferSizing): { width: number; height: number } {
  const scale = bufferScale(scene.supersample, scene.sampling, scene.integrator);
  return {
    width: Math.max(1, Math.round(scene.width * scale)),
    height: Math.max(1, Math.round(scene.height * scale)),
  };
}

/**
 * Buffer samples per pixel along each axis: `highdef u` for the `corner` strategy and for drafts
 * (u < 1, where a buffer cell stands for the pixel), else 1; always 1 for integrator path.
 */
export function bufferScale(supersample: number, sampling: SamplingStrategy, integrator: IntegratorName = 'whitted'): number {
  if (integrator === 'path') return 1;
  return sampling === 'corner' || supersample < 1 ? supersample : 1;
}

/**
 * k, the side of the k×k rays a strategy other than `corner` traces per sample: the whole number
 * nearest `highdef u`, at least 1 (so 1 for drafts). `middle` ignores it.
 */
export function samplingGridSide(supersample: number): number {
  return Math.max(1, Math.round(supersample));
}
