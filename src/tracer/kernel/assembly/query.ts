/**
 * The state of the ray query under way, which the hit tests (`shapes.ts`, `meshes.ts`, `pairs.ts`)
 * read and the searches (`search.ts`) and the integrator set: the world ray, the limit a root must
 * fall short of, whether any hit will do, and the best hit so far (its item, its mesh triangle and
 * weights, then the kept hit's unit normal). Globals, so that nothing is passed or allocated per
 * candidate.
 */

// The world ray under test: origin, unit direction.
export let rayOX: f64 = 0;
export let rayOY: f64 = 0;
export let rayOZ: f64 = 0;
export let rayDX: f64 = 0;
export let rayDY: f64 = 0;
export let rayDZ: f64 = 0;

/** Sets the world ray under test. */
// @ts-ignore: decorator
@inline export function setRay(ox: f64, oy: f64, oz: f64, dx: f64, dy: f64, dz: f64): void {
  rayOX = ox; rayOY = oy; rayOZ = oz;
  rayDX = dx; rayDY = dy; rayDZ = dz;
}

/** A root must lie before this distance (the nearest hit so far, or the light)… */
export let limitT: f64 = 0;
/**
 * …or exactly at it for an item drawn before `limitItem` (its address; 0 for none), so ties
 * between coincident surfaces go to the first drawn whatever the order of the tests.
 */
export let limitItem: usize = 0;

/** Whether distance t counts for item `at`: ahead of the origin and before the limit. */
// @ts-ignore: decorator
@inline export function counts(t: f64, at: usize): bool {
  return t > 0 && (t < limitT || (t == limitT && at < limitItem));
}

/**
 * The distance of the root the last hit test (`intersect`, `intersectMesh`) answered true for.
 * A global rather than the tests' return value: the \`js\` engine (wasm2js's JavaScript) would box
 * a double returned from a function V8 does not inline, a heap number per hit.
 */
export let rootT: f64 = 0;

/** Whether the hit tests answer an any-hit query (a shadow ray): a mesh stops at its first triangle. */
export let anyHit: bool = false;

// The triangle and barycentric weights of the nearest mesh hit so far: a nearest-hit query keeps
// every candidate `intersect` answers (it answers only those that count), so `intersectMesh`
// writes them here itself; an any-hit query leaves them.
export let keptTriangle: i32 = 0;
export let keptW0: f64 = 0;
export let keptW1: f64 = 0;
export let keptW2: f64 = 0;

// The unit world normal of the kept hit (`worldNormal`, `meshWorldNormal`).
export let normalX: f64 = 0;
export let normalY: f64 = 0;
export let normalZ: f64 = 0;

/**
 * Writes (wx, wy, wz) made unit into `normalX…`. With no direction to be had (a zero, or a cone
 * of k = 1e308 whose tan(k²) is NaN) the normal is zero, as at a point where it vanishes, rather
 * than NaN in every colour it touches.
 */
// @ts-ignore: decorator
@inline export function setUnitNormal(wx: f64, wy: f64, wz: f64): void {
  const length = Math.sqrt(wx * wx + wy * wy + wz * wz);
  if (length > 0 && length < Infinity) {
    wx /= length; wy /= length; wz /= length;
  } else {
    wx = 0; wy = 0; wz = 0;
  }
  normalX = wx;
  normalY = wy;
  normalZ = wz;
}
