/**
 * Ken Perlin's improved noise (2002): gradient noise on the integer lattice with a quintic fade,
 * using the reference permutation of 0…255. Returns values in about [−1, 1].
 */

// The reference permutation from Perlin's "Improving Noise" (SIGGRAPH 2002).
const PERMUTATION = [
  151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99, 37, 240,
  21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177, 33, 88,
  237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83,
  111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216,
  80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186,
  3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58,
  17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9,
  129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193,
  238, 210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157,
  184, 84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128,
  195, 78, 66, 215, 61, 156, 180,
];

/** The permutation written twice, so `p[p[x] + y]` never needs a wrap. Exported for its test. */
export const LATTICE_HASH = new Uint8Array(512);
for (let i = 0; i < 512; i++) LATTICE_HASH[i] = PERMUTATION[i & 255];

const fade = (t: number) => t * t * t * (t * (t * 6 - 15) + 10);
const lerp = (t: number, a: number, b: number) => a + t * (b - a);

/** Dot product of the offset (x, y, z) with one of 12 gradient directions picked by the hash. */
function gradient(hash: number, x: number, y: number, z: number): number {
  const h = hash & 15;
  const u = h < 8 ? x : y;
  const v = h < 4 ? y : h === 12 || h === 14 ? x : z;
  return ((h & 1) === 0 ? u : -u) + ((h & 2) === 0 ? v : -v);
}

/** Improved Perlin noise at (x, y, z). Zero on every lattice point. */
export function improvedNoise(x: number, y: number, z: number): number {
  const point = new Float64Array([x, y, z, 0]);
  noise3(point);
  return point[3];
}

/**
 * The same noise for per-ray code: reads the point from `point[0..2]` and writes the value to
 * `point[3]`, so no number is boxed crossing the call.
 */
export function noise3(point: Float64Array): void {
  const p = LATTICE_HASH;
  let x = point[0];
  let y = point[1];
  let z = point[2];
  // Past the doubles' range (a far hit at a high octave) the lattice has no cell: call it 0.
  if (!(Number.isFinite(x) && Number.isFinite(y) && Number.isFinite(z))) {
    point[3] = 0;
    return;
  }
  const fx = Math.floor(x);
  const fy = Math.floor(y);
  const fz = Math.floor(z);
  // The unit cube that holds the point, and the point's place in it.
  const X = fx & 255;
  const Y = fy & 255;
  const Z = fz & 255;
  x -= fx;
  y -= fy;
  z -= fz;
  const u = fade(x);
  const v = fade(y);
  const w = fade(z);
  // Hash the cube's eight corners.
  const A = p[X] + Y;
  const AA = p[A] + Z;
  const AB = p[A + 1] + Z;
  const B = p[X + 1] + Y;
  const BA = p[B] + Z;
  const BB = p[B + 1] + Z;
  point[3] = lerp(
    w,
    lerp(v, lerp(u, gradient(p[AA], x, y, z), gradient(p[BA], x - 1, y, z)), lerp(u, gradient(p[AB], x, y - 1, z), gradient(p[BB], x - 1, y - 1, z))),
    lerp(
      v,
      lerp(u, gradient(p[AA + 1], x, y, z - 1), gradient(p[BA + 1], x - 1, y, z - 1)),
      lerp(u, gradient(p[AB + 1], x, y - 1, z - 1), gradient(p[BB + 1], x - 1, y - 1, z - 1)),
    ),
  );
}
