/**
 * Surface evaluation at an object-space point: the texel a texture shows there (whose alpha the
 * hit test asks alone, for holed textures), then the full colour after texture, checkerboard and
 * Perlin noise, for the kept hit only.
 *
 * Trigonometry comes from the host's `Math` (imported), so the kernel rounds exactly as every
 * host does; everything else is plain IEEE arithmetic.
 */

import { CHECKER_IMAGE_SIDE, ItemField, MeshField, NoiseTag, ShapeTag, TextureField, TRIANGLE_BYTES, UV_BYTES } from '../../layout';
import * as query from './query';
import { MESH_BYTES, TEXTURE_BYTES, f64At, lattice, meshData, meshes, srgbDecoded, textures, texels, toInt32 } from './bound-scene';

// @ts-ignore: decorator
@external('host', 'acos') declare function hostAcos(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'sin') declare function hostSin(x: f64): f64;
// @ts-ignore: decorator
@external('host', 'cos') declare function hostCos(x: f64): f64;


// @ts-ignore: decorator
@inline function clampUnit(x: f64): f64 {
  return x < -1 ? -1 : x > 1 ? 1 : x;
}

/** `a mod m` in [0, m), for negative `a` too. */
// @ts-ignore: decorator
@inline function floorMod(a: f64, m: f64): f64 {
  return a - m * Math.floor(a / m);
}

// The object-space point the surface is read at (`setSurfacePoint`). Globals rather than
// arguments, as every input and result here: the \`js\` engine (wasm2js's JavaScript) would box each
// double passed to a function V8 does not inline, heap numbers per ray.
let surfaceX: f64 = 0;
let surfaceY: f64 = 0;
let surfaceZ: f64 = 0;

/** Sets the object-space point that `textureShowsHole` and `surfaceColour` read the surface at. */
// @ts-ignore: decorator
@inline export function setSurfacePoint(x: f64, y: f64, z: f64): void {
  surfaceX = x;
  surfaceY = y;
  surfaceZ = z;
}

/**
 * Sets the surface that `surfaceColour` and `textureShowsHole` read to the ray query's kept hit:
 * its object-space point (x, y, z) and, on a mesh, its triangle and barycentric weights.
 */
// @ts-ignore: decorator
@inline export function setSurfaceAtKeptHit(x: f64, y: f64, z: f64): void {
  surfaceTriangle = query.keptTriangle;
  surfaceW0 = query.keptW0;
  surfaceW1 = query.keptW1;
  surfaceW2 = query.keptW2;
  setSurfacePoint(x, y, z);
}

// Spherical coordinates of the last `sphericalFractions`, as fractions of an image.
let uFraction: f64 = 0;
let vFraction: f64 = 0;

/** The surface point's spherical coordinates (shared by sphere, cylinder and cone) into `u/vFraction`. */
function sphericalFractions(): void {
  const x = surfaceX, y = surfaceY, z = surfaceZ;
  const length = Math.sqrt(x * x + y * y + z * z);
  const qx = length > 0 ? x / length : 0;
  const qy = length > 0 ? y / length : 0;
  const qz = length > 0 ? z / length : 1;
  const phi = hostAcos(clampUnit(qz));
  const sinPhi = hostSin(phi);
  const theta = sinPhi > 0 ? hostAcos(clampUnit(qy / sinPhi)) / (2 * Math.PI) : 0;
  uFraction = qx > 0 ? 1 - theta : theta;
  vFraction = phi / Math.PI;
}

// The mesh triangle (packed index) and barycentric weights a mesh item's surface is read at.
export let surfaceTriangle: i32 = 0;
export let surfaceW0: f64 = 0;
export let surfaceW1: f64 = 0;
export let surfaceW2: f64 = 0;

/**
 * Mesh item `at`'s texture fractions at `surfaceTriangle` into `u/vFraction`, from its vertices'
 * texture coordinates blended by the surface weights; false when its mesh has none packed (then
 * it maps as a sphere does).
 */
function meshTextureFractions(at: usize): bool {
  const record = meshes + <usize>f64At(at, ItemField.Mesh) * MESH_BYTES;
  const uvsAt = f64At(record, MeshField.UvsAt);
  if (uvsAt < 0) return false;
  const uvs = meshData + <usize>uvsAt;
  const corners = meshData + <usize>f64At(record, MeshField.TrianglesAt) + (<usize>surfaceTriangle * TRIANGLE_BYTES);
  const a = uvs + <usize>load<i32>(corners) * UV_BYTES;
  const b = uvs + <usize>load<i32>(corners, 4) * UV_BYTES;
  const c = uvs + <usize>load<i32>(corners, 8) * UV_BYTES;
  uFraction = surfaceW0 * load<f64>(a) + surfaceW1 * load<f64>(b) + surfaceW2 * load<f64>(c);
  // OBJ's v runs up the image, the texel rows down it.
  vFraction = 1 - (surfaceW0 * load<f64>(a, 8) + surfaceW1 * load<f64>(b, 8) + surfaceW2 * load<f64>(c, 8));
  return true;
}

/** The texture fractions of item `at` at the surface point into `u/vFraction`, for a shape that is not flat. */
function roundFractions(at: usize, shape: i32): void {
  if (shape != ShapeTag.Mesh || !meshTextureFractions(at)) sphericalFractions();
}

/**
 * The address of the texel item `at`'s texture shows at the surface point, or 0 when the point
 * falls outside a texture that does not repeat. `sphericalFractions` must have run for round shapes.
 */
function texelAddress(at: usize, flat: bool): usize {
  const x = surfaceX, y = surfaceY;
  const info = textures + <usize>f64At(at, ItemField.Texture) * TEXTURE_BYTES;
  const width = f64At(info, TextureField.Width);
  const height = f64At(info, TextureField.Height);
  const u = flat ? width / 2 - y : width * uFraction;
  const v = flat ? height / 2 - x : height * vFraction;
  const scale = f64At(at, ItemField.TextureScale);
  // The coefficient skips texels rather than resampling.
  let tx = Math.floor(Math.floor(u) * scale);
  let ty = Math.floor(Math.floor(v) * scale);
  if (f64At(at, ItemField.TextureRepeat) != 0) {
    tx = floorMod(tx, width);
    ty = floorMod(ty, height);
  }
  // Also false for a NaN coordinate, which a repeat leaves NaN.
  if (!(tx >= 0 && tx < width && ty >= 0 && ty < height)) return 0;
  return texels + (<usize>(f64At(info, TextureField.FirstTexel) + ty * width + tx) << 2);
}

/** Whether item `at`'s texture shows a hole (a texel of alpha 0) at the surface point: what a holed texture's hit test asks. */
export function textureShowsHole(at: usize, shape: i32): bool {
  const flat = shape == ShapeTag.Plane || shape == ShapeTag.Portal;
  if (!flat) roundFractions(at, shape);
  const texel = texelAddress(at, flat);
  return texel != 0 && load<u8>(texel, 3) == 0;
}

// The result of the last `surfaceColour`.
export let surfaceR: f64 = 0;
export let surfaceG: f64 = 0;
export let surfaceB: f64 = 0;
export let surfaceAlpha: f64 = 1;

/**
 * The colour of item `at` at the surface point, after texture, checkerboard and noise, into
 * `surfaceR/G/B`, and the texel's alpha into `surfaceAlpha`: the Whitted integrator's, in the
 * scene's sRGB-encoded colours.
 */
export function surfaceColour(at: usize, shape: i32): void {
  surfaceOf(at, shape, ItemField.Color, ItemField.Color2, false);
}

/**
 * The path integrator's diffuse albedo of item `at` at the surface point into `surfaceR/G/B`,
 * linear: `surfaceColour`'s lookups over the linear albedos (`ItemField.Albedo`, `Albedo2`), a
 * texel decoded from sRGB (`srgbDecoded`) and scaled by the item's intensity share, each channel
 * at most 1 as the packer makes the albedos; the texel's alpha into `surfaceAlpha`.
 */
export function surfaceAlbedo(at: usize, shape: i32): void {
  surfaceOf(at, shape, ItemField.Albedo, ItemField.Albedo2, true);
}

/**
 * The surface of item `at` at the surface point from its colours at fields `first` and `second`,
 * texels decoded when `linear`: inlined into each of the two above with constant arguments, so
 * that each compiles to its own code, the Whitted one as before.
 */
// @ts-ignore: decorator
@inline function surfaceOf(at: usize, shape: i32, first: i32, second: i32, linear: bool): void {
  const x = surfaceX, y = surfaceY, z = surfaceZ;
  let r = f64At(at, first);
  let g = f64At(at, first + 1);
  let b = f64At(at, first + 2);
  let alpha: f64 = 1;
  const hasTexture = f64At(at, ItemField.Texture) >= 0;
  const checker = f64At(at, ItemField.CheckerSize);
  if (hasTexture || checker > 0) {
    const flat = shape == ShapeTag.Plane || shape == ShapeTag.Portal;
    if (flat) {
      uFraction = 0;
      vFraction = 0;
    } else {
      roundFractions(at, shape);
    }
    if (hasTexture) {
      const texel = texelAddress(at, flat);
      if (texel != 0) {
        if (linear) {
          const share = f64At(at, ItemField.Intensity);
          r = min<f64>(1, srgbDecoded(load<u8>(texel)) * share);
          g = min<f64>(1, srgbDecoded(load<u8>(texel, 1)) * share);
          b = min<f64>(1, srgbDecoded(load<u8>(texel, 2)) * share);
        } else {
          r = <f64>load<u8>(texel) / 255;
          g = <f64>load<u8>(texel, 1) / 255;
          b = <f64>load<u8>(texel, 2) / 255;
        }
        alpha = <f64>load<u8>(texel, 3) / 255;
      }
    }
    if (checker > 0) {
      const u = flat ? <f64>CHECKER_IMAGE_SIDE / 2 - y : <f64>CHECKER_IMAGE_SIDE * uFraction;
      const v = flat ? <f64>CHECKER_IMAGE_SIDE / 2 - x : <f64>CHECKER_IMAGE_SIDE * vFraction;
      if ((floorMod(u / checker, 1) > 0.5) == (floorMod(v / checker, 1) > 0.5)) {
        r = f64At(at, second);
        g = f64At(at, second + 1);
        b = f64At(at, second + 2);
      } else {
        r = f64At(at, first);
        g = f64At(at, first + 1);
        b = f64At(at, first + 2);
      }
    }
  }
  const noiseMode = <i32>f64At(at, ItemField.NoiseMode);
  if (noiseMode != NoiseTag.None) {
    const octaves = f64At(at, ItemField.NoiseOctaves);
    const persistence = f64At(at, ItemField.NoisePersistence);
    let frequency = f64At(at, ItemField.NoiseFrequency);
    let weight: f64 = 1;
    let n: f64 = 0;
    for (let i: f64 = 0; i < octaves; i++) {
      n += weight * noise3(frequency * x, frequency * y, frequency * z);
      weight *= persistence;
      frequency *= 2;
    }
    if (noiseMode == NoiseTag.Rings) n = 20 * n - Math.floor(20 * n);
    else if (noiseMode == NoiseTag.Cosine) n = hostCos(n);
    const share = (clampUnit(n) + 1) / 2;
    r += (f64At(at, second) - r) * share;
    g += (f64At(at, second + 1) - g) * share;
    b += (f64At(at, second + 2) - b) * share;
  }
  surfaceR = r;
  surfaceG = g;
  surfaceB = b;
  surfaceAlpha = alpha;
}

// @ts-ignore: decorator
@inline function fade(t: f64): f64 {
  return t * t * t * (t * (t * 6 - 15) + 10);
}

// @ts-ignore: decorator
@inline function lerp(t: f64, a: f64, b: f64): f64 {
  return a + t * (b - a);
}

/** Dot product of the offset (x, y, z) with one of 12 gradient directions picked by the hash. */
// @ts-ignore: decorator
@inline function gradient(hash: i32, x: f64, y: f64, z: f64): f64 {
  const h = hash & 15;
  const u = h < 8 ? x : y;
  const v = h < 4 ? y : h == 12 || h == 14 ? x : z;
  return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}

// @ts-ignore: decorator
@inline function p(i: i32): i32 {
  return <i32>load<u8>(lattice + <usize>i);
}

/**
 * Ken Perlin's improved noise at (x, y, z), over the lattice the packer writes (`src/tracer/pack/perlin.ts`).
 * Inlined: called per octave, its arguments and result would be boxed by the `js` engine otherwise.
 */
// @ts-ignore: decorator
@inline export function noise3(x: f64, y: f64, z: f64): f64 {
  // Past the doubles' range (a far hit at a high octave) the lattice has no cell: call it 0.
  if (!(isFinite(x) && isFinite(y) && isFinite(z))) return 0;
  const fx = Math.floor(x);
  const fy = Math.floor(y);
  const fz = Math.floor(z);
  // The unit cube that holds the point, and the point's place in it.
  const X = toInt32(fx) & 255;
  const Y = toInt32(fy) & 255;
  const Z = toInt32(fz) & 255;
  x -= fx;
  y -= fy;
  z -= fz;
  const u = fade(x);
  const v = fade(y);
  const w = fade(z);
  // Hash the cube's eight corners.
  const A = p(X) + Y;
  const AA = p(A) + Z;
  const AB = p(A + 1) + Z;
  const B = p(X + 1) + Y;
  const BA = p(B) + Z;
  const BB = p(B + 1) + Z;
  return lerp(
    w,
    lerp(v, lerp(u, gradient(p(AA), x, y, z), gradient(p(BA), x - 1, y, z)), lerp(u, gradient(p(AB), x, y - 1, z), gradient(p(BB), x - 1, y - 1, z))),
    lerp(
      v,
      lerp(u, gradient(p(AA + 1), x, y, z - 1), gradient(p(BA + 1), x - 1, y, z - 1)),
      lerp(u, gradient(p(AB + 1), x, y - 1, z - 1), gradient(p(BB + 1), x - 1, y - 1, z - 1)),
    ),
  );
}
