/**
 * Vertex normals where a file gives none: the mean of the normals of the faces around a position,
 * each weighted by the angle its corner makes there (Thürmer and Wüthrich, 1998). Unlike weighting
 * by area or not at all, the result does not change when a face is split into several, so it
 * depends on the surface, not on how it was triangulated.
 */

import type { TriangleMesh } from '../scene-lang/index.ts';

/**
 * Fills every vertex normal of `mesh` whose x is NaN with the angle-weighted mean of the unit
 * normals of the faces that share its position. `positionOfVertex` gives each vertex's position
 * number (vertices that differ only in vt or vn share one), of `positionCount`. Degenerate faces
 * (no area) have no normal and add nothing; a vertex with no face around it that has one gets +z.
 */
export function computeMissingNormals(mesh: TriangleMesh, positionOfVertex: Int32Array, positionCount: number): void {
  const { positions: p, triangles, normals } = mesh;
  const sum = new Float64Array(3 * positionCount);
  for (let t = 0; t < triangles.length; t += 3) {
    const a = triangles[t], b = triangles[t + 1], c = triangles[t + 2];
    const abx = p[3 * b] - p[3 * a], aby = p[3 * b + 1] - p[3 * a + 1], abz = p[3 * b + 2] - p[3 * a + 2];
    const acx = p[3 * c] - p[3 * a], acy = p[3 * c + 1] - p[3 * a + 1], acz = p[3 * c + 2] - p[3 * a + 2];
    const bcx = p[3 * c] - p[3 * b], bcy = p[3 * c + 1] - p[3 * b + 1], bcz = p[3 * c + 2] - p[3 * b + 2];
    const nx = aby * acz - abz * acy, ny = abz * acx - abx * acz, nz = abx * acy - aby * acx;
    // |ab × ac| is twice the area; each corner's angle is atan2(|u × w|, u · w) of its two edges,
    // and |u × w| is the same twice-area at every corner.
    const twiceArea = Math.sqrt(nx * nx + ny * ny + nz * nz);
    if (!(twiceArea > 0)) continue;
    const angleA = Math.atan2(twiceArea, abx * acx + aby * acy + abz * acz);
    const angleB = Math.atan2(twiceArea, -(abx * bcx + aby * bcy + abz * bcz));
    const angleC = Math.atan2(twiceArea, acx * bcx + acy * bcy + acz * bcz);
    const ux = nx / twiceArea, uy = ny / twiceArea, uz = nz / twiceArea;
    const pa = 3 * positionOfVertex[a], pb = 3 * positionOfVertex[b], pc = 3 * positionOfVertex[c];
    sum[pa] += angleA * ux; sum[pa + 1] += angleA * uy; sum[pa + 2] += angleA * uz;
    sum[pb] += angleB * ux; sum[pb + 1] += angleB * uy; sum[pb + 2] += angleB * uz;
    sum[pc] += angleC * ux; sum[pc + 1] += angleC * uy; sum[pc + 2] += angleC * uz;
  }
  for (let v = 0; v < positionOfVertex.length; v++) {
    if (!Number.isNaN(normals[3 * v])) continue;
    const s = 3 * positionOfVertex[v];
    const length = Math.sqrt(sum[s] * sum[s] + sum[s + 1] * sum[s + 1] + sum[s + 2] * sum[s + 2]);
    if (length > 0) {
      normals[3 * v] = sum[s] / length;
      normals[3 * v + 1] = sum[s + 1] / length;
      normals[3 * v + 2] = sum[s + 2] / length;
    } else {
      normals[3 * v] = 0;
      normals[3 * v + 1] = 0;
      normals[3 * v + 2] = 1;
    }
  }
}
