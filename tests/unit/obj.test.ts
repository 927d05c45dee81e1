import { describe, expect, it } from 'vitest';
import { terrain } from '../../src/meshes/generate.ts';
import { MAX_LISTED_MESH_PROBLEMS, parseObj, type ObjParse } from '../../src/meshes/obj.ts';
import { writeObj } from '../../src/meshes/write-obj.ts';
import { MAX_MESH_TRIANGLES, type TriangleMesh } from '../../src/scene-lang/index.ts';

const lines = (...text: string[]) => text.join('\n') + '\n';
const SQUARE = lines('v 0 0 0', 'v 1 0 0', 'v 1 1 0', 'v 0 1 0');

/** The mesh of a file that must have one. */
function meshOf(text: string): TriangleMesh {
  const parsed = parseObj(text);
  expect(parsed.mesh, JSON.stringify(parsed.problems)).not.toBeNull();
  return parsed.mesh!;
}

/** Each triangle as its corners' positions, for comparisons that do not depend on vertex numbering. */
function trianglePositions(mesh: TriangleMesh): number[][] {
  const out: number[][] = [];
  for (let t = 0; t < mesh.triangles.length; t += 3) {
    const corners: number[] = [];
    for (let k = 0; k < 3; k++) corners.push(...mesh.positions.subarray(3 * mesh.triangles[t + k], 3 * mesh.triangles[t + k] + 3));
    out.push(corners);
  }
  return out;
}

const problemsOf = (parsed: ObjParse) => parsed.problems.map((p) => `${p.line}:${p.column} ${p.message}`);

describe('OBJ: what is read', () => {
  it('reads triangles with their positions, in the file’s winding', () => {
    const mesh = meshOf(lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'f 1 2 3'));
    expect(Array.from(mesh.triangles)).toEqual([0, 1, 2]);
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    expect(mesh.uvs).toBeNull();
  });

  it('fan-triangulates polygons from their first corner', () => {
    const text = lines('v 0 0 0', 'v 1 0 0', 'v 2 1 0', 'v 1 2 0', 'v 0 1 0', 'f 1 2 3 4 5');
    expect(trianglePositions(meshOf(text))).toEqual([
      [0, 0, 0, 1, 0, 0, 2, 1, 0],
      [0, 0, 0, 2, 1, 0, 1, 2, 0],
      [0, 0, 0, 1, 2, 0, 0, 1, 0],
    ]);
  });

  it('counts negative indices back from the last element read so far', () => {
    const absolute = meshOf(SQUARE + lines('vt 0 0', 'vt 1 0', 'vt 1 1', 'vn 0 0 1', 'f 1/1/1 2/2/1 3/3/1'));
    const relative = meshOf(SQUARE + lines('vt 0 0', 'vt 1 0', 'vt 1 1', 'vn 0 0 1', 'f -4/-3/-1 -3/-2/-1 -2/-1/-1'));
    expect(relative).toEqual(absolute);
    // Relative to where the face is, not to the end of the file.
    expect(trianglePositions(meshOf(lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'f -3 -2 -1', 'v 5 5 5')))).toEqual([[0, 0, 0, 1, 0, 0, 0, 1, 0]]);
  });

  it('reads v, v/vt, v//vn and v/vt/vn corners, one vertex per distinct triple', () => {
    const text = SQUARE + lines('vt 0 0', 'vt 1 0', 'vt 1 1', 'vt 0 1', 'vn 0 0 2', 'vn 0 0 -1',
      'f 1/1/1 2/2/1 3/3/1', // v/vt/vn
      'f 1/1/1 3/3/1 4/4/1', // shares two of the vertices above
      'f 1//2 2//2 3//2', //    the same positions with another normal: new vertices
      'f 1/4 2/1 3/2'); //      v/vt
    const mesh = meshOf(text);
    expect(mesh.positions.length / 3).toBe(4 + 3 + 3);
    expect(Array.from(mesh.triangles.subarray(0, 6))).toEqual([0, 1, 2, 0, 2, 3]);
    // vn is normalised.
    expect(Array.from(mesh.normals.subarray(0, 3))).toEqual([0, 0, 1]);
    expect(Array.from(mesh.normals.subarray(12, 15))).toEqual([0, 0, -1]);
    expect(Array.from(mesh.uvs!.subarray(0, 8))).toEqual([0, 0, 1, 0, 1, 1, 0, 1]);
    // A corner without vt among corners with one has (0, 0).
    expect(Array.from(mesh.uvs!.subarray(8, 10))).toEqual([0, 0]);
    expect(Array.from(mesh.uvs!.subarray(14, 20))).toEqual([0, 1, 0, 0, 1, 0]);
    // Plain v corners.
    expect(meshOf(SQUARE + 'f 1 2 3\n').positions.length).toBe(9);
  });

  it('takes x y z of v lines with w or vertex colours, and u [v [w]] of vt lines', () => {
    const mesh = meshOf(lines('v 0 0 0 1', 'v 1 0 0 0.5 0.5 0.5', 'v 0 1 0 1 0 0 1', 'vt 0.25', 'vt 0.5 0.75 0', 'vt 1 1', 'f 1/1 2/2 3/3'));
    expect(Array.from(mesh.positions)).toEqual([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    expect(Array.from(mesh.uvs!)).toEqual([0.25, 0, 0.5, 0.75, 1, 1]);
  });

  it('skips comments, blank lines, tabs, CRLF line ends and a last line without one', () => {
    const text = '# a model\r\n\r\n  v\t0 0 0 # origin\r\nv 1 0 0\r\n\tv 0 1 0\r\n# the face\r\nf 1 2 3 # one';
    const parsed = parseObj(text);
    expect(parsed.problems).toEqual([]);
    expect(trianglePositions(parsed.mesh!)).toEqual([[0, 0, 0, 1, 0, 0, 0, 1, 0]]);
  });

  it('reads numbers exactly as the scene language does', () => {
    const mesh = meshOf(lines('v 0.1 -2.5e-3 +7', 'v 1e300 .5 3.', 'v 123456789.123456789 0 0', 'f 1 2 3'));
    expect(Array.from(mesh.positions)).toEqual([0.1, -2.5e-3, 7, 1e300, 0.5, 3, 123456789.123456789, 0, 0]);
  });

  it('accepts o, g, s, usemtl and mtllib and says once that it ignores them', () => {
    const parsed = parseObj(lines('mtllib a.mtl', 'o thing', 'v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'g part', 'usemtl red', 's 1', 'f 1 2 3', 'g other', 's off'));
    expect(parsed.mesh!.triangles.length).toBe(3);
    expect(problemsOf(parsed)).toEqual([
      "1:1 mtllib, o, g, usemtl, s are read and ignored: the item's keys give the material, and the whole file is one mesh (said once, at the first)",
    ]);
  });

  it('warns once per file of statements that draw something other than faces', () => {
    const parsed = parseObj(SQUARE + lines('f 1 2 3', 'l 1 2', 'p 3', 'l 2 3', 'curv 0 1 1 2'));
    expect(problemsOf(parsed)).toEqual(['6:1 l, p, curv are not drawn: only faces (f) are (said once, at the first)']);
    expect(parsed.mesh!.triangles.length).toBe(3);
  });

  it('writes and reads back the same mesh', () => {
    const mesh = terrain(12, { size: 10, height: 2 });
    // The reader numbers vertices as faces first use them, so compare corner by corner.
    const corners = (m: TriangleMesh) =>
      Array.from(m.triangles, (v) => [...m.positions.subarray(3 * v, 3 * v + 3), ...m.normals.subarray(3 * v, 3 * v + 3), ...m.uvs!.subarray(2 * v, 2 * v + 2)]);
    const read = meshOf(writeObj(mesh));
    expect(read.positions.length).toBe(mesh.positions.length);
    // Positions and uvs exactly; normals to rounding (the reader normalises what it reads).
    const readCorners = corners(read), exactCorners = corners(mesh);
    for (let c = 0; c < exactCorners.length; c++) {
      for (const k of [0, 1, 2, 6, 7]) expect(readCorners[c][k]).toBe(exactCorners[c][k]);
      for (let k = 3; k < 6; k++) expect(Math.abs(readCorners[c][k] - exactCorners[c][k])).toBeLessThan(1e-15);
    }
    // Without vn the reader computes normals, and they are close to the height field's.
    // (On a grid fine enough for the shortest wave: 200 cells across against 12.5 cycles.)
    const fine = terrain(200, { size: 10, height: 0.5 });
    const computed = corners(meshOf(writeObj(fine, { normals: false })));
    const exact = corners(fine);
    for (let c = 0; c < exact.length; c++) {
      expect(computed[c].slice(0, 3)).toEqual(exact[c].slice(0, 3));
      for (let k = 3; k < 6; k++) expect(Math.abs(computed[c][k] - exact[c][k])).toBeLessThan(0.05);
    }
  });
});

describe('OBJ: normals where the file gives none', () => {
  it('weights each face around a position by its corner’s angle there', () => {
    // At the origin: one triangle in z = 0 with a right angle there, and the quarter of x = 0
    // beside it split into two triangles of 45° each. By angle the two planes weigh the same:
    // (1, 0, 1)/√2. Counting faces would give (2, 0, 1)/√5, weighting by area yet another.
    const text = lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'v 0 0 1', 'v 0 1 1',
      'f 1 2 3', //   in z = 0, normal +z
      'f 1 3 5', //   in x = 0, normal +x, 45° at the origin
      'f 1 5 4'); //  in x = 0, normal +x, 45° at the origin
    const mesh = meshOf(text);
    const origin = Array.from(mesh.normals.subarray(0, 3));
    expect(origin[0]).toBeCloseTo(Math.SQRT1_2, 15);
    expect(origin[1]).toBeCloseTo(0, 15);
    expect(origin[2]).toBeCloseTo(Math.SQRT1_2, 15);
    // A position in only one plane has that plane's normal.
    expect(Array.from(mesh.normals.subarray(3, 6))).toEqual([0, 0, 1]);
    expect(Array.from(mesh.normals.subarray(9, 12))).toEqual([1, 0, 0]);
  });

  it('shares the computed normal between vertices at one position with different vt', () => {
    const text = lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'v 0 0 1', 'vt 0 0', 'vt 1 1', 'f 1/1 2/1 3/1', 'f 1/2 4/2 2/2');
    const mesh = meshOf(text);
    expect(mesh.positions.length / 3).toBe(6);
    // Both copies of position 1 (vertices 0 and 3) have the mean of +z and +y.
    expect(Array.from(mesh.normals.subarray(0, 3))).toEqual(Array.from(mesh.normals.subarray(9, 12)));
    expect(mesh.normals[0]).toBe(0);
    expect(mesh.normals[1]).toBeCloseTo(Math.SQRT1_2, 15);
    expect(mesh.normals[2]).toBeCloseTo(Math.SQRT1_2, 15);
  });

  it('computes the normal where a vn is zero, and gives +z where no face has area', () => {
    const mesh = meshOf(lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', 'v 2 0 0', 'vn 0 0 0', 'f 1//1 2//1 3//1', 'f 1 2 4'));
    expect(Array.from(mesh.normals.subarray(0, 3))).toEqual([0, 0, 1]);
    // Vertex 4 (the fourth vertex, from the degenerate face) has no face with area.
    expect(Array.from(mesh.normals.subarray(15, 18))).toEqual([0, 0, 1]);
  });
});

describe('OBJ: every bad line, with its line and column', () => {
  const cases: [string, string, string][] = [
    ['a word for a number', SQUARE + 'v 1 two 3\n', '5:5 v expects numbers, got "two"; the line is skipped'],
    ['infinity', 'v 1 1e999 3\n', '1:5 v expects numbers, got "1e999"; the line is skipped'],
    ['too few numbers', 'v 1 2\n', '1:2 v expects 3 to 7 numbers, got 2; the line is skipped'],
    ['a vn of two numbers', 'vn 0 1\n', '1:3 vn expects 3 numbers, got 2; the line is skipped'],
    ['a vt of four', 'vt 0 1 2 3\n', '1:3 vt expects 1 to 3 numbers, got 4; the line is skipped'],
    ['a bad vt number', 'vt 0 x\n', '1:6 vt expects numbers, got "x"; the line is skipped'],
    ['an index past the end', SQUARE + 'f 1 2 7\n', '5:7 v index 7 is out of range: the 4 v lines before it are numbered 1 to 4 (or −1 to −4); the face is skipped'],
    ['a negative index past the start', SQUARE + 'f 1 2 -5\n', '5:7 v index -5 is out of range: the 4 v lines before it are numbered 1 to 4 (or −1 to −4); the face is skipped'],
    ['index 0', SQUARE + 'f 0 1 2\n', '5:3 v index 0 names nothing: OBJ counts from 1 (or back from −1); the face is skipped'],
    ['a vt index with no vt', SQUARE + 'f 1/1 2/1 3/1\n', '5:3 vt index 1 is out of range: no vt line comes before it; the face is skipped'],
    ['a vn index out of range', SQUARE + 'vn 0 0 1\nf 1//1 2//2 3//1\n', '6:8 vn index 2 is out of range: the 1 vn line before it are numbered 1 to 1 (or −1 to −1); the face is skipped'],
    ['a malformed corner', SQUARE + 'f 1 2/ 3\n', '5:5 "2/" is not a face corner (v, v/vt, v//vn or v/vt/vn, in whole numbers); the face is skipped'],
    ['a corner with a fraction', SQUARE + 'f 1 2.5 3\n', '5:5 "2.5" is not a face corner (v, v/vt, v//vn or v/vt/vn, in whole numbers); the face is skipped'],
    ['a corner of four parts', SQUARE + 'f 1 2/1/1/1 3\n', '5:5 "2/1/1/1" is not a face corner (v, v/vt, v//vn or v/vt/vn, in whole numbers); the face is skipped'],
    ['a face of two corners', SQUARE + 'f 1 2\n', '5:1 a face needs at least 3 corners, this one has 2; it is skipped'],
    ['a face of none', SQUARE + 'f\n', '5:1 a face needs at least 3 corners, this one has 0; it is skipped'],
    ['a face using a bad v', 'v 0 0 0\nv 1 0 x\nv 0 1 0\nf 1 2 3\n', '4:5 this corner uses the v of line 2, which could not be read; the face is skipped'],
    ['an unknown statement', SQUARE + 'vx 1 2 3\n', '5:1 unknown statement "vx"; the line is skipped'],
  ];
  it.each(cases)('%s', (_, text, expected) => {
    const parsed = parseObj(text + SQUARE + 'f -3 -2 -1\n');
    expect(problemsOf(parsed)).toContain(expected);
    // The bad line is skipped and the rest of the file still loads.
    expect(parsed.mesh).not.toBeNull();
    expect(parsed.mesh!.triangles.length).toBeGreaterThanOrEqual(3);
  });

  it('keeps the numbering of the elements after a bad one', () => {
    const parsed = parseObj(lines('v 0 0 0', 'v bad 0 0', 'v 1 0 0', 'v 0 1 0', 'f 1 3 4'));
    expect(trianglePositions(parsed.mesh!)).toEqual([[0, 0, 0, 1, 0, 0, 0, 1, 0]]);
  });

  it('lists the first problems of a file and counts the rest', () => {
    const parsed = parseObj(SQUARE + 'f 1 2 3\n' + 'f 1 2\n'.repeat(MAX_LISTED_MESH_PROBLEMS + 5));
    expect(parsed.problems.length).toBe(MAX_LISTED_MESH_PROBLEMS);
    expect(parsed.unlisted).toBe(5);
  });

  it('always lists what it says of the whole file, however many bad lines came before', () => {
    const parsed = parseObj(SQUARE + 'f 1 2\n'.repeat(MAX_LISTED_MESH_PROBLEMS + 5) + 'g body\nf 1 2 3\n');
    expect(parsed.unlisted).toBe(5);
    expect(parsed.problems.some((p) => p.message.startsWith('g is read and ignored'))).toBe(true);
  });

  it('has no mesh, and says why, when no face could be read', () => {
    expect(problemsOf(parseObj(SQUARE))).toEqual(['0:0 the file has no faces (f lines), so there is nothing to draw']);
    const parsed = parseObj(SQUARE + 'f 1 2 9\n');
    expect(parsed.mesh).toBeNull();
    expect(problemsOf(parsed).at(-1)).toBe('0:0 the file has no faces (f lines), so there is nothing to draw');
  });

  it(`rejects the file at the face that takes it past ${MAX_MESH_TRIANGLES} triangles`, () => {
    // One polygon of MAX + 2 corners is MAX triangles: at the limit. The next face passes it.
    const corners = ' 1 2 3'.repeat(Math.ceil((MAX_MESH_TRIANGLES + 2) / 3)).slice(0, 2 * (MAX_MESH_TRIANGLES + 2));
    const atLimit = parseObj(lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', `f${corners}`));
    expect(atLimit.problems).toEqual([]);
    expect(atLimit.mesh!.triangles.length).toBe(3 * MAX_MESH_TRIANGLES);
    const past = parseObj(lines('v 0 0 0', 'v 1 0 0', 'v 0 1 0', `f${corners}`, 'f 1 2 3', 'f 1 2 x'));
    expect(past.mesh).toBeNull();
    expect(problemsOf(past)).toEqual([`5:1 the mesh has more than ${MAX_MESH_TRIANGLES} triangles by this face, the limit; the file is not used`]);
  });
});
