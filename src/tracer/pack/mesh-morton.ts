/**
 * A mesh's triangles as the mesh hierarchy's build (`mesh-bvh.ts`) starts from them: their f32
 * boxes, and their Morton order: each triangle's code (its box's centre on a grid of 2^10 cells
 * an axis, the three axes' bits interleaved), a radix sort by it, and the cuts of the sorted codes
 * where their highest differing bit changes (Karras, 2012), which give the clusters and the
 * splits inside them; and the clusters' boxes.
 */

/** Bits of a Morton code per axis (three axes in an unsigned 30-bit code). */
const MORTON_BITS = 10;

/** The 10 bits of k spread to every third bit (bit i to bit 3i), for interleaving three axes. */
function spreadBits(k: number): number {
  k = (k | (k << 16)) & 0x030000ff;
  k = (k | (k << 8)) & 0x0300f00f;
  k = (k | (k << 4)) & 0x030c30c3;
  return (k | (k << 2)) & 0x09249249;
}

/** `spreadBits` of every cell, 0 to 2^`MORTON_BITS` − 1, looked up as the codes are made. */
const SPREAD = Uint32Array.from({ length: 1 << MORTON_BITS }, (_, k) => spreadBits(k));

/** Bits of a radix-sort digit: two passes over a 30-bit code (the sort is written for two digits). */
const RADIX_BITS = 15;

/**
 * Writes each triangle's box, rounded to the nearest f32; writes the mesh's f64 box into `bounds`
 * and returns its largest coordinate's magnitude.
 */
export function triangleBoxes(positions: Float64Array, source: Uint32Array, count: number, boxes: Float32Array, bounds: Float64Array): number {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let i = 0; i < count; i++) {
    const a = source[i * 3] * 3, b = source[i * 3 + 1] * 3, c = source[i * 3 + 2] * 3;
    const ax = positions[a], ay = positions[a + 1], az = positions[a + 2];
    const bx = positions[b], by = positions[b + 1], bz = positions[b + 2];
    const cx = positions[c], cy = positions[c + 1], cz = positions[c + 2];
    const minX = ax < bx ? (ax < cx ? ax : cx) : bx < cx ? bx : cx;
    const minY = ay < by ? (ay < cy ? ay : cy) : by < cy ? by : cy;
    const minZ = az < bz ? (az < cz ? az : cz) : bz < cz ? bz : cz;
    const maxX = ax > bx ? (ax > cx ? ax : cx) : bx > cx ? bx : cx;
    const maxY = ay > by ? (ay > cy ? ay : cy) : by > cy ? by : cy;
    const maxZ = az > bz ? (az > cz ? az : cz) : bz > cz ? bz : cz;
    const o = i * 6;
    boxes[o] = minX; boxes[o + 1] = minY; boxes[o + 2] = minZ;
    boxes[o + 3] = maxX; boxes[o + 4] = maxY; boxes[o + 5] = maxZ;
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
  }
  bounds[0] = x0; bounds[1] = y0; bounds[2] = z0; bounds[3] = x1; bounds[4] = y1; bounds[5] = z1;
  let largest = 0;
  for (let k = 0; k < 6; k++) if (Math.abs(bounds[k]) > largest) largest = Math.abs(bounds[k]);
  return count > 0 ? largest : 0;
}

/**
 * Gives each triangle the Morton code of its box's centre (the two triangles of a quad share it, so
 * they stay together), in the cube on the low corner of `bounds` (the triangles' unpadded box)
 * whose side is its largest (a flat mesh's codes so halve it across its breadth first), and
 * writes the triangles sorted by code (stably, by a least-significant-digit radix sort, every
 * digit's histogram taken with the codes) into `sorted`; returns the sorted codes. `pairs` (at
 * least 2 numbers a triangle, free while the sort runs) holds the first pass's code-and-triangle
 * pairs.
 */
export function sortByMortonCode(boxes: Float32Array, count: number, bounds: Float64Array, sorted: Int32Array, pairs: Int32Array): Uint32Array {
  const cells = 1 << MORTON_BITS;
  const side = Math.max(bounds[3] - bounds[0], bounds[4] - bounds[1], bounds[5] - bounds[2]);
  // Cells per unit of a doubled centre; 0 when the boxes do not spread (or not finitely).
  const scale = side > 0 && side < Infinity ? cells / (2 * side) : 0;
  const lowX = 2 * bounds[0], lowY = 2 * bounds[1], lowZ = 2 * bounds[2];
  const digits = 1 << RADIX_BITS, mask = digits - 1;
  // Each digit's histogram: the low digit's, then the high one's.
  const starts = new Int32Array(2 * digits);
  const codes = new Uint32Array(count);
  for (let i = 0; i < count; i++) {
    const o = i * 6;
    const code = (SPREAD[cell(boxes[o] + boxes[o + 3], lowX, scale, cells)] << 2) |
      (SPREAD[cell(boxes[o + 1] + boxes[o + 4], lowY, scale, cells)] << 1) |
      SPREAD[cell(boxes[o + 2] + boxes[o + 5], lowZ, scale, cells)];
    codes[i] = code;
    starts[code & mask]++;
    starts[digits + (code >>> RADIX_BITS)]++;
  }
  toStarts(starts, 0, digits);
  toStarts(starts, digits, 2 * digits);
  // By the low digit, into pairs of code and triangle, so that a placement writes one place.
  for (let i = 0; i < count; i++) {
    const code = codes[i];
    const at = starts[code & mask]++ * 2;
    pairs[at] = code;
    pairs[at + 1] = i;
  }
  // By the high digit (the sort is stable), into the codes and `sorted`.
  for (let i = 0; i < 2 * count; i += 2) {
    const code = pairs[i];
    const at = starts[digits + (code >>> RADIX_BITS)]++;
    codes[at] = code;
    sorted[at] = pairs[i + 1];
  }
  return codes;
}

/** Turns the counts at `starts[from..to)` into where each digit's run starts. */
function toStarts(starts: Int32Array, from: number, to: number): void {
  let sum = 0;
  for (let d = from; d < to; d++) {
    const n = starts[d];
    starts[d] = sum;
    sum += n;
  }
}

/** The cell, 0 to `cells` − 1, of a doubled centre c on an axis from `low` at `scale` cells per unit. */
function cell(c: number, low: number, scale: number, cells: number): number {
  const k = ((c - low) * scale) | 0;
  return k < 0 ? 0 : k >= cells ? cells - 1 : k;
}


/** The first position in [from, to) whose code has the highest bit that `codes[from]` and `codes[to - 1]` differ in (sorted codes, differing ends). */
function codeMiddle(codes: Uint32Array, from: number, to: number): number {
  const bit = 1 << (31 - Math.clz32(codes[from] ^ codes[to - 1]));
  let low = from + 1, high = to - 1;
  while (low < high) {
    const mid = (low + high) >> 1;
    if ((codes[mid] & bit) !== 0) high = mid;
    else low = mid + 1;
  }
  return low;
}

/** Where the sorted codes at [from, to) split: their highest differing bit's change, or the middle when they are equal. */
export function codeSplit(codes: Uint32Array, from: number, to: number): number {
  return codes[from] !== codes[to - 1] ? codeMiddle(codes, from, to) : (from + to) >> 1;
}

/**
 * Cuts the `count` sorted codes into clusters, in order: a range is halved where its highest
 * differing bit changes until it holds at most `size` triangles or one code.
 */
export function cutClusters(codes: Uint32Array, count: number, size: number): { clusterFrom: Int32Array; clusterTo: Int32Array } {
  let from = new Int32Array(Math.max(16, ((count / size) | 0) * 4));
  let to = new Int32Array(from.length);
  let clusterCount = 0;
  // Ranges still to cut, the next one on top (the later half pushed first, so clusters come in order).
  const stack = new Int32Array(2 * 64);
  let top = 0;
  stack[top++] = 0;
  stack[top++] = count;
  while (top > 0) {
    const end = stack[--top], start = stack[--top];
    if (end - start > size && codes[start] !== codes[end - 1]) {
      const middle = codeMiddle(codes, start, end);
      stack[top++] = middle;
      stack[top++] = end;
      stack[top++] = start;
      stack[top++] = middle;
      continue;
    }
    if (clusterCount === from.length) {
      const grownFrom = new Int32Array(from.length * 2), grownTo = new Int32Array(from.length * 2);
      grownFrom.set(from);
      grownTo.set(to);
      from = grownFrom;
      to = grownTo;
    }
    from[clusterCount] = start;
    to[clusterCount] = end;
    clusterCount++;
  }
  return { clusterFrom: from.slice(0, clusterCount), clusterTo: to.slice(0, clusterCount) };
}

/**
 * Writes each cluster's box (of its triangles' boxes, `boxes` in the mesh's order, taken in code
 * order, `sorted`) into `clusterBoxes`, and the boxes of its halves at its code split
 * (`codeSplit`) into `halfBoxes` (6 + 6 each).
 */
export function clusterBoxesOf(
  boxes: Float32Array, sorted: Int32Array, codes: Uint32Array, clusterFrom: Int32Array, clusterTo: Int32Array, clusterBoxes: Float32Array, halfBoxes: Float32Array,
): void {
  for (let c = 0; c < clusterFrom.length; c++) {
    const from = clusterFrom[c], to = clusterTo[c];
    const middle = to - from > 1 ? codeSplit(codes, from, to) : to;
    scanBox(boxes, sorted, from, middle, halfBoxes, c * 12);
    scanBox(boxes, sorted, middle, to, halfBoxes, c * 12 + 6);
    const h = c * 12, o = c * 6;
    // As one scan of the cluster would (the first of equals kept, so a zero keeps its sign).
    for (let k = 0; k < 3; k++) {
      const low = halfBoxes[h + k], secondLow = halfBoxes[h + 6 + k], high = halfBoxes[h + 3 + k], secondHigh = halfBoxes[h + 9 + k];
      clusterBoxes[o + k] = secondLow < low ? secondLow : low;
      clusterBoxes[o + 3 + k] = secondHigh > high ? secondHigh : high;
    }
  }
}

/** Writes the box of the triangles at positions [from, to) in code order (`sorted`, into `boxes`) into `out[at..at + 6)`. */
export function scanBox(boxes: Float32Array, sorted: Int32Array, from: number, to: number, out: Float32Array | Float64Array, at: number): void {
  let x0 = Infinity, y0 = Infinity, z0 = Infinity, x1 = -Infinity, y1 = -Infinity, z1 = -Infinity;
  for (let i = from; i < to; i++) {
    const o = sorted[i] * 6;
    const minX = boxes[o], minY = boxes[o + 1], minZ = boxes[o + 2], maxX = boxes[o + 3], maxY = boxes[o + 4], maxZ = boxes[o + 5];
    if (minX < x0) x0 = minX;
    if (minY < y0) y0 = minY;
    if (minZ < z0) z0 = minZ;
    if (maxX > x1) x1 = maxX;
    if (maxY > y1) y1 = maxY;
    if (maxZ > z1) z1 = maxZ;
  }
  out[at] = x0; out[at + 1] = y0; out[at + 2] = z0; out[at + 3] = x1; out[at + 4] = y1; out[at + 5] = z1;
}
