/**
 * The eye's maths for gestures, in the scene language's own convention (docs/scene-format.md §3):
 * the eye looks along +x, +y is the image's left, z is up, and `rot a b c` (degrees) is the
 * rotation `Rx(a)·Ry(b)·Rz(c)` taking camera directions to world directions, exactly as
 * `placement` builds it for the compiler. Orbit, pan and dolly work on a position and a rotation
 * matrix; `eulerDegrees` turns the matrix back into the `rot` that builds it. Pure: no page here.
 */

/** A 3-vector. */
export type Vec3 = readonly [number, number, number];

/** A 3×3 rotation, row-major: `m[3·row + column]`. Its columns are the camera's forward (+x), left (+y) and up (+z) in world space. */
export type Mat3 = readonly number[];

/** An eye: where it is, and how it is turned (`rot` of the `eye` block, in degrees). */
export interface Camera {
  readonly position: Vec3;
  readonly rotDegrees: Vec3;
}

const RADIANS = Math.PI / 180;

/** `Rx(a)·Ry(b)·Rz(c)` of `rot` in degrees (the compiler's `placement` without translation). */
export function rotationOf(rotDegrees: Vec3): Mat3 {
  const [a, b, c] = rotDegrees.map((d) => d * RADIANS);
  const ca = Math.cos(a), sa = Math.sin(a), cb = Math.cos(b), sb = Math.sin(b), cc = Math.cos(c), sc = Math.sin(c);
  return [
    cb * cc, -cb * sc, sb,
    ca * sc + sa * sb * cc, ca * cc - sa * sb * sc, -sa * cb,
    sa * sc - ca * sb * cc, sa * cc + ca * sb * sc, ca * cb,
  ];
}

/**
 * The `rot` (degrees, each in (−180, 180]) whose `rotationOf` is `m`: `b = asin(m02)`,
 * `a = atan2(−m12, m22)`, `c = atan2(−m01, m00)`. At `b = ±90°` only `a ± c` is fixed; `c` is then 0.
 */
export function eulerDegrees(m: Mat3): Vec3 {
  const sb = Math.max(-1, Math.min(1, m[2]));
  const b = Math.asin(sb);
  let a: number, c: number;
  if (Math.abs(sb) < 1 - 1e-12) {
    a = Math.atan2(-m[5], m[8]);
    c = Math.atan2(-m[1], m[0]);
  } else {
    // Gimbal lock: with c = 0, row 1 is [sa·sb, ca, −sa·cb] and row 2 [−ca·sb, sa, ca·cb].
    a = Math.atan2(m[7], m[4]);
    c = 0;
  }
  return [a / RADIANS, b / RADIANS, c / RADIANS];
}

/** Column `i` of `m`: 0 forward, 1 left, 2 up. */
export function axis(m: Mat3, i: 0 | 1 | 2): Vec3 {
  return [m[i], m[3 + i], m[6 + i]];
}

/** `a·b` of two 3×3 matrices. */
export function multiply(a: Mat3, b: Mat3): Mat3 {
  const out: number[] = [];
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out.push(a[3 * r] * b[c] + a[3 * r + 1] * b[3 + c] + a[3 * r + 2] * b[6 + c]);
  return out;
}

/** `m·v`. */
export function apply(m: Mat3, v: Vec3): Vec3 {
  return [m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2], m[6] * v[0] + m[7] * v[1] + m[8] * v[2]];
}

/** The rotation by `degrees` about the unit axis `u` (right-handed; Rodrigues' formula). */
export function rotationAbout(u: Vec3, degrees: number): Mat3 {
  const t = degrees * RADIANS, c = Math.cos(t), s = Math.sin(t), k = 1 - c;
  const [x, y, z] = u;
  return [
    c + x * x * k, x * y * k - z * s, x * z * k + y * s,
    y * x * k + z * s, c + y * y * k, y * z * k - x * s,
    z * x * k - y * s, z * y * k + x * s, c + z * z * k,
  ];
}

const add = (a: Vec3, b: Vec3, scale = 1): Vec3 => [a[0] + b[0] * scale, a[1] + b[1] * scale, a[2] + b[2] * scale];
const subtract = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

/**
 * Orbits the eye about `pivot`: `yawDegrees` about the world's up axis (z), then `pitchDegrees`
 * about the eye's left axis (positive raises the eye and tilts it down). The eye keeps the same
 * point of the pivot in view, and its roll about the line of sight is kept.
 */
export function orbit(camera: Camera, pivot: Vec3, yawDegrees: number, pitchDegrees: number): Camera {
  const rotation = rotationOf(camera.rotDegrees);
  const yaw = rotationAbout([0, 0, 1], yawDegrees);
  const yawed = multiply(yaw, rotation);
  const turn = multiply(rotationAbout(axis(yawed, 1), pitchDegrees), yaw);
  return {
    position: add(pivot, apply(turn, subtract(camera.position, pivot))),
    rotDegrees: eulerDegrees(multiply(turn, rotation)),
  };
}

/**
 * Pans the eye so that a point at `depth` along its line of sight follows the pointer: `dx`, `dy`
 * image pixels (right, down). One image pixel at depth D is D/distscreen world units.
 */
export function pan(camera: Camera, dx: number, dy: number, depth: number, distscreen: number): Camera {
  const rotation = rotationOf(camera.rotDegrees);
  const unit = depth / distscreen;
  const moved = add(add(camera.position, axis(rotation, 1), dx * unit), axis(rotation, 2), dy * unit);
  return { position: moved, rotDegrees: camera.rotDegrees };
}

/**
 * Dollies the eye along its line of sight towards a point `depth` ahead, so that the distance to
 * it is multiplied by `factor` (below 1 nearer, above 1 farther).
 */
export function dolly(camera: Camera, depth: number, factor: number): Camera {
  const forward = axis(rotationOf(camera.rotDegrees), 0);
  return { position: add(camera.position, forward, depth * (1 - factor)), rotDegrees: camera.rotDegrees };
}

/** How far `point` lies ahead of the eye along its line of sight (negative behind it). */
export function depthOf(camera: Camera, point: Vec3): number {
  return dot(subtract(point, camera.position), axis(rotationOf(camera.rotDegrees), 0));
}

/**
 * Moves a point in the plane facing the eye through `point`, by `dx`, `dy` image pixels (right,
 * down): what Alt-drag does to an item's `coords`.
 */
export function moveFacing(camera: Camera, point: Vec3, dx: number, dy: number, distscreen: number): Vec3 {
  const rotation = rotationOf(camera.rotDegrees);
  const unit = Math.max(depthOf(camera, point), 1e-6) / distscreen;
  return add(add(point, axis(rotation, 1), -dx * unit), axis(rotation, 2), -dy * unit);
}
