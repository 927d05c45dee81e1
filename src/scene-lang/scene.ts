/**
 * The scene graph: what a `.rt` file means, with every default filled in, angles turned to
 * transforms and percentages to fractions. It is the compiler's output and the packer's input;
 * it knows nothing of text positions beyond what diagnostics need, and nothing of rays.
 */

import type { ShapeType } from './keys.ts';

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

export interface SceneTexture {
  /** The path as written in the scene (the key textures are loaded by). */
  readonly path: string;
  readonly image: Texture;
}

export interface SceneItem {
  /** The shape, by its name in the language (`type sphere`). */
  readonly shape: ShapeType;
  /** Object space → world space (column-major 4×4, as gl-matrix lays it out). */
  readonly worldFromObject: Float64Array;
  /** World space → object space: the inverse of `worldFromObject`. */
  readonly objectFromWorld: Float64Array;
  readonly radius: number;
  readonly color: Rgb;
  readonly color2: Rgb;
  /** Fractions in [0, 1] (brightness and intensity may exceed it). */
  readonly reflect: number;
  readonly opacity: number;
  readonly brightness: number;
  readonly intensity: number;
  /** `xmin xmax ymin ymax zmin zmax` in object space; an axis with min ≥ max is not cut. */
  readonly limits: readonly number[];
  /** Checker square size, or 0 for none. */
  readonly checkerSize: number;
  /** Index into `Scene.textures`, or -1 for none. */
  readonly texture: number;
  readonly textureRepeat: boolean;
  readonly textureScale: number;
  /** Texel colour made transparent (`tex_cut` with `tex_color_cut`), as 0–255 bytes, or null. */
  readonly colourKey: Rgb | null;
  readonly noise: {
    readonly mode: NoiseMode;
    readonly frequency: number;
    readonly octaves: number;
    readonly persistence: number;
  };
  /** Index in `Scene.items` of the paired portal, or -1. */
  readonly portalPartner: number;
}

export interface Light {
  readonly position: Vec3;
  readonly color: Rgb;
}

export interface Scene {
  /** Size of the shown image, in pixels. */
  readonly width: number;
  readonly height: number;
  /** `highdef u`: samples per pixel along each axis (u > 1), or pixels per sample inverted (u < 1). */
  readonly supersample: number;
  /** `highdef … n`: extra random rays per traced sample. */
  readonly randomRays: number;
  readonly distscreen: number;
  readonly maxBounces: number;
  /** `l_color × l_intensity`. */
  readonly ambient: Rgb;
  readonly eye: {
    readonly position: Vec3;
    /** Camera space → world space, rotation only. */
    readonly worldFromCamera: Float64Array;
  };
  readonly lights: readonly Light[];
  /** Every drawn item: ungrouped items, then one copy per group instance. */
  readonly items: readonly SceneItem[];
  readonly textures: readonly SceneTexture[];
  /**
   * Seeds the random rays; derived from the scene's content so renders are reproducible (0 for a
   * scene without random rays, which nothing else reads it for).
   */
  readonly seed: number;
}

/** The traced buffer's size: `width·u × height·u` samples. */
export function bufferSize(scene: Pick<Scene, 'width' | 'height' | 'supersample'>): { width: number; height: number } {
  return {
    width: Math.max(1, Math.round(scene.width * scene.supersample)),
    height: Math.max(1, Math.round(scene.height * scene.supersample)),
  };
}
