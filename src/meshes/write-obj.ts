/**
 * A mesh written as Wavefront OBJ text, for the scripts that make the project's models and the
 * benchmark's terrain: `v`, then `vt` and `vn` when given, then one `f v/vt/vn` per triangle, each
 * element numbered as the mesh's vertex is, so reading the file back gives the same mesh.
 */

import type { TriangleMesh } from '../scene-lang/index.ts';

export interface ObjWriteOptions {
  /** A comment for the top of the file (each line prefixed with `# `). */
  readonly comment?: string;
  /** Write the normals as `vn` (default true); without, a reader computes its own. */
  readonly normals?: boolean;
  /** Write the texture coordinates as `vt` when the mesh has them (default true). */
  readonly uvs?: boolean;
  /** Significant digits of every number (default: as many as round-trip the double). */
  readonly digits?: number;
}

/** The OBJ text of `mesh`, built in pieces so a million triangles need no quadratic string work. */
export function writeObj(mesh: TriangleMesh, options: ObjWriteOptions = {}): string {
  const { comment, normals: withNormals = true, uvs: withUvs = true, digits } = options;
  const number = digits === undefined ? (x: number) => String(x) : (x: number) => String(Number(x.toPrecision(digits)));
  const lines: string[] = [];
  if (comment) for (const line of comment.split('\n')) lines.push(`# ${line}`);
  const { positions, normals, triangles } = mesh;
  const uvs = withUvs ? mesh.uvs : null;
  for (let i = 0; i < positions.length; i += 3) lines.push(`v ${number(positions[i])} ${number(positions[i + 1])} ${number(positions[i + 2])}`);
  if (uvs) for (let i = 0; i < uvs.length; i += 2) lines.push(`vt ${number(uvs[i])} ${number(uvs[i + 1])}`);
  if (withNormals) for (let i = 0; i < normals.length; i += 3) lines.push(`vn ${number(normals[i])} ${number(normals[i + 1])} ${number(normals[i + 2])}`);
  const corner = uvs && withNormals ? (v: number) => `${v}/${v}/${v}` : uvs ? (v: number) => `${v}/${v}` : withNormals ? (v: number) => `${v}//${v}` : (v: number) => `${v}`;
  for (let t = 0; t < triangles.length; t += 3) {
    lines.push(`f ${corner(triangles[t] + 1)} ${corner(triangles[t + 1] + 1)} ${corner(triangles[t + 2] + 1)}`);
  }
  lines.push('');
  return lines.join('\n');
}
