/**
 * The Wavefront OBJ reader: one pass over the file's text, line by line, with no string made per
 * line or number (numbers go through the scene parser's exact reader, `scanDecimalPrefix`). It reads
 * `v`, `vt`, `vn` and `f` (triangles and polygons, fan-triangulated; `v`, `v/vt`, `v//vn` and
 * `v/vt/vn` corners; negative indices counting back from the last element), skips comments, and
 * accepts and ignores the grouping and material statements. Problems are data with the OBJ line
 * and column, for the compiler to report on the scene's `mesh` entry.
 *
 * A bad line is skipped and the rest of the file loads: one stray value in a million-triangle scan
 * should cost a face, not the model (the scene parser recovers at the next line the same way). A
 * bad `v`, `vt` or `vn` line still takes its number, so the elements after it keep theirs; a face
 * that uses it is skipped with a message naming the line. Only the limits reject the whole file.
 */

import { MAX_MESH_TRIANGLES, type MeshLoad, type MeshProblem, type TriangleMesh } from '../scene-lang/index.ts';
import { decimalRead as importedDecimalRead, scanDecimalPrefix as importedScanDecimalPrefix } from '../scene-lang/read-number.ts';
import { computeMissingNormals } from './vertex-normals.ts';

/**
 * The largest OBJ file read, in bytes (checked by the hosts before reading, and here on the text).
 * A file of 4 M triangles with texture coordinates and normals is about 250 MB; the text of a
 * bigger one would also come near the longest string a JavaScript engine makes.
 */
export const MAX_MESH_FILE_BYTES = 256 * 1024 * 1024;
/** Problems listed in full per file; the rest are counted (a broken exporter repeats one mistake a million times). */
export const MAX_LISTED_MESH_PROBLEMS = 20;

// Bound once: some module loaders (tsx's, which the benchmarks run under) read an import through a
// getter at every use, and these two are used for every number of a file.
const scanDecimalPrefix = importedScanDecimalPrefix;
const decimalRead = importedDecimalRead;

/** Statements that are read and ignored: the item's keys give the material, and one item is one mesh. */
const IGNORED = new Set(['o', 'g', 's', 'usemtl', 'mtllib']);
/** Statements of the format that draw something other than faces, which this reader does not. */
const UNSUPPORTED = new Set([
  'l', 'p', 'vp', 'curv', 'curv2', 'surf', 'cstype', 'deg', 'bmat', 'step', 'parm', 'trim', 'hole', 'scrv', 'sp', 'end',
  'con', 'mg', 'bevel', 'c_interp', 'd_interp', 'lod', 'maplib', 'usemap', 'shadow_obj', 'trace_obj', 'ctech', 'stech',
]);

/** A typed array that grows by doubling, for a file whose counts are not known before it is read. */
class Growing<T extends Float64Array | Int32Array | Uint32Array | Uint8Array> {
  length = 0;
  constructor(
    public array: T,
    private readonly make: (length: number) => T,
  ) {}

  /** Makes room for `count` more entries. */
  reserve(count: number): void {
    if (this.length + count <= this.array.length) return;
    const grown = this.make(Math.max(this.array.length * 2, this.length + count, 16));
    grown.set(this.array.subarray(0, this.length) as never);
    this.array = grown;
  }

  /** The entries as an array of exactly `length` (a copy only when the capacity is larger). */
  trimmed(): T {
    return (this.array.length === this.length ? this.array : this.array.slice(0, this.length)) as T;
  }
}

const f64 = () => new Growing(new Float64Array(0), (n) => new Float64Array(n));
const i32 = () => new Growing(new Int32Array(0), (n) => new Int32Array(n));

const isSpace = (code: number) => code === 32 || code === 9 || code === 13 || code === 11 || code === 12;

/** Where `readIndex` stopped. */
let indexEnd = 0;
/** Marks "no digits" from `readIndex`: no index in a file is this small. */
const NOT_AN_INDEX = -(2 ** 53);

/** The signed whole number at text[from, to), stopping at `/` or the end, into the return value and `indexEnd`. */
function readIndex(text: string, from: number, to: number): number {
  let i = from;
  let negative = false;
  const first = text.charCodeAt(i);
  if (i < to && (first === 45 || first === 43)) {
    negative = first === 45;
    i++;
  }
  let value = 0;
  let digits = 0;
  for (; i < to; i++) {
    const digit = text.charCodeAt(i) - 48;
    if (digit < 0 || digit > 9) break;
    // Past 15 digits no index can be in range; keep the value large rather than lose precision.
    if (digits < 15) value = value * 10 + digit;
    digits++;
  }
  indexEnd = i;
  return digits === 0 ? NOT_AN_INDEX : negative ? -value : value;
}

/** What `parseObj` found: the mesh (null when the file has no faces or is past a limit) and its problems. */
export type ObjParse = Extract<MeshLoad, { readonly mesh: unknown }>;

/** Reads an OBJ file's text into a mesh: one vertex per distinct (v, vt, vn) triple its faces use. */
export function parseObj(text: string): ObjParse {
  const problems: MeshProblem[] = [];
  let unlisted = 0;
  /** A bad line: listed up to MAX_LISTED_MESH_PROBLEMS, then only counted. */
  const problem = (line: number, column: number, message: string) => {
    if (problems.length < MAX_LISTED_MESH_PROBLEMS) problems.push({ line, column, message });
    else unlisted++;
  };
  /** What is said of the whole file (a limit, the notes said once): always listed, however many bad lines came first. */
  const fileProblem = (line: number, column: number, message: string) => void problems.push({ line, column, message });
  if (text.length > MAX_MESH_FILE_BYTES) {
    fileProblem(0, 0, `the file is ${text.length} characters long, more than the limit of ${MAX_MESH_FILE_BYTES}; it was not read`);
    return { mesh: null, problems, unlisted };
  }

  // The file's elements, by their number (from 0); a bad line's element is kept, marked bad.
  const filePositions = f64();
  const fileUvs = f64();
  const fileNormals = f64();
  /** The line of each bad element (per kind), by element number, or 0. */
  const badPositionLine = i32();
  const badUvLine = i32();
  const badNormalLine = i32();
  // Vertices: distinct (v, vt, vn) triples, found through a chain per position.
  const vertexPosition = i32();
  const vertexUv = i32();
  const vertexNormal = i32();
  const nextVertexOfPosition = i32();
  const firstVertexOfPosition = i32();
  const triangles = new Growing(new Uint32Array(0), (n) => new Uint32Array(n));
  // The current face's vertices.
  const face = i32();
  const ignoredSeen = new Map<string, number>();
  const unsupportedSeen = new Map<string, number>();
  let overLimit = false;

  /** Appends element number `count` (of 3 or 2 numbers) as bad: zeros, and the line that failed. */
  const markBad = (values: Growing<Float64Array>, bad: Growing<Int32Array>, size: number, line: number) => {
    values.reserve(size);
    values.length += size;
    for (let k = 1; k <= size; k++) values.array[values.length - k] = 0;
    bad.reserve(1);
    bad.array[bad.length++] = line;
  };
  const markGood = (bad: Growing<Int32Array>) => {
    bad.reserve(1);
    bad.array[bad.length++] = 0;
  };

  const vertexOf = (position: number, uv: number, normal: number): number => {
    for (let v = firstVertexOfPosition.array[position]; v >= 0; v = nextVertexOfPosition.array[v]) {
      if (vertexUv.array[v] === uv && vertexNormal.array[v] === normal) return v;
    }
    const v = vertexPosition.length;
    vertexPosition.reserve(1);
    vertexUv.reserve(1);
    vertexNormal.reserve(1);
    nextVertexOfPosition.reserve(1);
    vertexPosition.array[v] = position;
    vertexUv.array[v] = uv;
    vertexNormal.array[v] = normal;
    nextVertexOfPosition.array[v] = firstVertexOfPosition.array[position];
    firstVertexOfPosition.array[position] = v;
    vertexPosition.length = vertexUv.length = vertexNormal.length = nextVertexOfPosition.length = v + 1;
    return v;
  };

  /** Element number of index `raw` as written (1-based, or negative from the last of `count`), or −1 when it names none. */
  const elementOf = (raw: number, count: number): number => {
    // raw 0 lands on `count`, out of range like any other index that names nothing.
    const index = raw > 0 ? raw - 1 : count + raw;
    return index >= 0 && index < count ? index : -1;
  };
  /** Why index `raw` names none of `count` elements of `kind`. */
  const unnamed = (raw: number, count: number, kind: string): string =>
    raw === 0
      ? `${kind} index 0 names nothing: OBJ counts from 1 (or back from −1)`
      : `${kind} index ${raw} is out of range: ${count === 0 ? `no ${kind} line comes before it` : `the ${count} ${kind} line${count === 1 ? '' : 's'} before it are numbered 1 to ${count} (or −1 to −${count})`}`;

  /** Reads the numbers of a `v`, `vt` or `vn` line into `values`, or reports the line; false when it is bad. */
  const readNumbers = (
    start: number, end: number, lineNumber: number, lineStart: number, keyword: string,
    least: number, most: number, used: number, values: Growing<Float64Array>,
  ): boolean => {
    values.reserve(used);
    let count = 0;
    let i = start;
    for (;;) {
      while (i < end && isSpace(text.charCodeAt(i))) i++;
      if (i >= end || text.charCodeAt(i) === 35 /* # */) break;
      const from = i;
      // The number must end where its token does: at a space or the end of the line.
      i = scanDecimalPrefix(text, from, end);
      if (i < 0 || (i < end && !isSpace(text.charCodeAt(i))) || !Number.isFinite(decimalRead[0])) {
        i = from;
        while (i < end && !isSpace(text.charCodeAt(i))) i++;
        problem(lineNumber, from - lineStart + 1, `${keyword} expects numbers, got "${text.slice(from, Math.min(i, from + 40))}"; the line is skipped`);
        return false;
      }
      if (count < used) values.array[values.length + count] = decimalRead[0];
      count++;
    }
    if (count < least || count > most) {
      const expected = least === most ? `${least}` : most - least === 1 ? `${least} or ${most}` : `${least} to ${most}`;
      problem(lineNumber, start - lineStart + 1, `${keyword} expects ${expected} numbers, got ${count}; the line is skipped`);
      return false;
    }
    for (let k = count; k < used; k++) values.array[values.length + k] = 0;
    values.length += used;
    return true;
  };

  let lineNumber = 0;
  let lineStart = 0;
  const length = text.length;
  while (lineStart < length && !overLimit) {
    lineNumber++;
    let lineEnd = text.indexOf('\n', lineStart);
    if (lineEnd < 0) lineEnd = length;
    let i = lineStart;
    while (i < lineEnd && isSpace(text.charCodeAt(i))) i++;
    const keywordStart = i;
    while (i < lineEnd && !isSpace(text.charCodeAt(i))) i++;
    const keywordEnd = i;
    const next = lineEnd + 1;
    const c0 = text.charCodeAt(keywordStart);
    const keywordLength = keywordEnd - keywordStart;
    if (keywordLength === 0 || c0 === 35 /* # */) {
      lineStart = next;
      continue;
    }
    const c1 = keywordLength > 1 ? text.charCodeAt(keywordStart + 1) : 0;
    if (c0 === 118 /* v */ && keywordLength === 1) {
      // x y z, and w (ignored) or r g b (vertex colours, ignored).
      if (readNumbers(i, lineEnd, lineNumber, lineStart, 'v', 3, 7, 3, filePositions)) markGood(badPositionLine);
      else markBad(filePositions, badPositionLine, 3, lineNumber);
      firstVertexOfPosition.reserve(1);
      firstVertexOfPosition.array[firstVertexOfPosition.length++] = -1;
    } else if (c0 === 118 && keywordLength === 2 && c1 === 116 /* t */) {
      if (readNumbers(i, lineEnd, lineNumber, lineStart, 'vt', 1, 3, 2, fileUvs)) markGood(badUvLine);
      else markBad(fileUvs, badUvLine, 2, lineNumber);
    } else if (c0 === 118 && keywordLength === 2 && c1 === 110 /* n */) {
      if (readNumbers(i, lineEnd, lineNumber, lineStart, 'vn', 3, 3, 3, fileNormals)) markGood(badNormalLine);
      else markBad(fileNormals, badNormalLine, 3, lineNumber);
    } else if (c0 === 102 /* f */ && keywordLength === 1) {
      face.length = 0;
      let bad = false;
      const positionCount = filePositions.length / 3, uvCount = fileUvs.length / 2, normalCount = fileNormals.length / 3;
      for (;;) {
        while (i < lineEnd && isSpace(text.charCodeAt(i))) i++;
        if (i >= lineEnd || text.charCodeAt(i) === 35) break;
        const from = i;
        const column = from - lineStart + 1;
        // v, v/vt, v//vn or v/vt/vn, read in one pass; the corner must end at a space or the line's end.
        const rawPosition = readIndex(text, from, lineEnd);
        let rawUv = NOT_AN_INDEX, rawNormal = NOT_AN_INDEX;
        let at = indexEnd;
        let wellFormed = rawPosition !== NOT_AN_INDEX;
        if (wellFormed && at < lineEnd && text.charCodeAt(at) === 47 /* / */) {
          if (text.charCodeAt(at + 1) === 47) {
            rawNormal = readIndex(text, at + 2, lineEnd);
            wellFormed = rawNormal !== NOT_AN_INDEX;
          } else {
            rawUv = readIndex(text, at + 1, lineEnd);
            wellFormed = rawUv !== NOT_AN_INDEX;
            if (wellFormed && indexEnd < lineEnd && text.charCodeAt(indexEnd) === 47) {
              rawNormal = readIndex(text, indexEnd + 1, lineEnd);
              wellFormed = rawNormal !== NOT_AN_INDEX;
            }
          }
          at = indexEnd;
        }
        i = at;
        if (!wellFormed || (i < lineEnd && !isSpace(text.charCodeAt(i)))) {
          while (i < lineEnd && !isSpace(text.charCodeAt(i))) i++;
          problem(lineNumber, column, `"${text.slice(from, Math.min(i, from + 40))}" is not a face corner (v, v/vt, v//vn or v/vt/vn, in whole numbers); the face is skipped`);
          bad = true;
          break;
        }
        const p = elementOf(rawPosition, positionCount);
        const t = rawUv === NOT_AN_INDEX ? -1 : elementOf(rawUv, uvCount);
        const n = rawNormal === NOT_AN_INDEX ? -1 : elementOf(rawNormal, normalCount);
        if (p < 0 || (t < 0 && rawUv !== NOT_AN_INDEX) || (n < 0 && rawNormal !== NOT_AN_INDEX)) {
          const why = p < 0 ? unnamed(rawPosition, positionCount, 'v') : t < 0 && rawUv !== NOT_AN_INDEX ? unnamed(rawUv, uvCount, 'vt') : unnamed(rawNormal, normalCount, 'vn');
          problem(lineNumber, column, `${why}; the face is skipped`);
          bad = true;
          break;
        }
        const badPosition = badPositionLine.array[p], badUv = t >= 0 ? badUvLine.array[t] : 0, badNormal = n >= 0 ? badNormalLine.array[n] : 0;
        if (badPosition || badUv || badNormal) {
          const [kind, badLine] = badPosition ? ['v', badPosition] : badUv ? ['vt', badUv] : ['vn', badNormal];
          problem(lineNumber, column, `this corner uses the ${kind} of line ${badLine}, which could not be read; the face is skipped`);
          bad = true;
          break;
        }
        face.reserve(1);
        face.array[face.length++] = vertexOf(p, t, n);
      }
      if (bad) {
        lineStart = next;
        continue;
      }
      if (face.length < 3) {
        problem(lineNumber, keywordStart - lineStart + 1, `a face needs at least 3 corners, this one has ${face.length}; it is skipped`);
        lineStart = next;
        continue;
      }
      const added = face.length - 2;
      if (triangles.length / 3 + added > MAX_MESH_TRIANGLES) {
        fileProblem(lineNumber, keywordStart - lineStart + 1, `the mesh has more than ${MAX_MESH_TRIANGLES} triangles by this face, the limit; the file is not used`);
        overLimit = true;
        break;
      }
      // A fan from the first corner: exact for convex polygons, which is what exporters write.
      triangles.reserve(3 * added);
      const out = triangles.array;
      let k = triangles.length;
      const first = face.array[0];
      for (let c = 1; c + 1 < face.length; c++) {
        out[k++] = first;
        out[k++] = face.array[c];
        out[k++] = face.array[c + 1];
      }
      triangles.length = k;
    } else {
      const keyword = text.slice(keywordStart, keywordEnd);
      const seen = IGNORED.has(keyword) ? ignoredSeen : UNSUPPORTED.has(keyword) ? unsupportedSeen : null;
      if (seen) {
        if (!seen.has(keyword)) seen.set(keyword, lineNumber);
      } else {
        problem(lineNumber, keywordStart - lineStart + 1, `unknown statement "${keyword.slice(0, 40)}"; the line is skipped`);
      }
    }
    lineStart = next;
  }

  const firstLine = (seen: Map<string, number>) => Math.min(...seen.values());
  const names = (seen: Map<string, number>) => [...seen.keys()].join(', ');
  if (ignoredSeen.size > 0) {
    fileProblem(firstLine(ignoredSeen), 1, `${names(ignoredSeen)} ${ignoredSeen.size === 1 ? 'is' : 'are'} read and ignored: the item's keys give the material, and the whole file is one mesh (said once, at the first)`);
  }
  if (unsupportedSeen.size > 0) {
    fileProblem(firstLine(unsupportedSeen), 1, `${names(unsupportedSeen)} ${unsupportedSeen.size === 1 ? 'is' : 'are'} not drawn: only faces (f) are (said once, at the first)`);
  }
  problems.sort((a, b) => a.line - b.line || a.column - b.column);
  if (overLimit) return { mesh: null, problems, unlisted };
  if (triangles.length === 0) {
    fileProblem(0, 0, 'the file has no faces (f lines), so there is nothing to draw');
    return { mesh: null, problems, unlisted };
  }
  return { mesh: buildMesh(), problems, unlisted };

  function buildMesh(): TriangleMesh {
    const vertexCount = vertexPosition.length;
    const positions = new Float64Array(3 * vertexCount);
    const normals = new Float64Array(3 * vertexCount);
    let hasUvs = false;
    let missingNormals = false;
    const fp = filePositions.array, fn = fileNormals.array;
    for (let v = 0; v < vertexCount; v++) {
      const p = vertexPosition.array[v];
      positions[3 * v] = fp[3 * p];
      positions[3 * v + 1] = fp[3 * p + 1];
      positions[3 * v + 2] = fp[3 * p + 2];
      if (vertexUv.array[v] >= 0) hasUvs = true;
      const n = vertexNormal.array[v];
      const length = n >= 0 ? Math.sqrt(fn[3 * n] * fn[3 * n] + fn[3 * n + 1] * fn[3 * n + 1] + fn[3 * n + 2] * fn[3 * n + 2]) : 0;
      if (length > 0) {
        normals[3 * v] = fn[3 * n] / length;
        normals[3 * v + 1] = fn[3 * n + 1] / length;
        normals[3 * v + 2] = fn[3 * n + 2] / length;
      } else {
        // No vn, or a zero one: computed below. NaN marks it for `computeMissingNormals`.
        normals[3 * v] = NaN;
        missingNormals = true;
      }
    }
    let uvs: Float64Array | null = null;
    if (hasUvs) {
      uvs = new Float64Array(2 * vertexCount);
      const fu = fileUvs.array;
      for (let v = 0; v < vertexCount; v++) {
        const t = vertexUv.array[v];
        if (t < 0) continue; // a corner without vt among corners with: (0, 0)
        uvs[2 * v] = fu[2 * t];
        uvs[2 * v + 1] = fu[2 * t + 1];
      }
    }
    const mesh: TriangleMesh = { positions, triangles: triangles.trimmed(), normals, uvs };
    if (missingNormals) computeMissingNormals(mesh, vertexPosition.trimmed(), filePositions.length / 3);
    return mesh;
  }
}

/**
 * An OBJ file's bytes as a mesh load, in either host. OBJ is ASCII in practice; other bytes can
 * only be in comments and names, which UTF-8 decoding (lenient) keeps out of the way.
 */
export function readObjFile(bytes: Uint8Array): ObjParse {
  return parseObj(new TextDecoder().decode(bytes));
}
