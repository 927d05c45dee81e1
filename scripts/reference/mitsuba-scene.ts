/**
 * `npx tsx scripts/reference/mitsuba-scene.ts SCENE.rt OUT.xml`: writes the Mitsuba 3 scene that
 * matches a path-traced `.rt` scene, for measurement against a reference renderer (the converged
 * image of `tests/data/reference/`, `npm run bench -- --path --mitsuba`). The scene goes through
 * the project's own compiler, so geometry, camera and materials come from the one source; this
 * file only says how each meaning is written in Mitsuba's terms. What has no exact counterpart
 * here (cut spheres, cylinders, cones, portals, textures, patterns, straight-through transparency) is refused with
 * the item's line, never approximated.
 */

import { writeFile } from 'node:fs/promises';
import { basename, dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { formatDiagnostic, itemShape, LineIndex, parse, type Scene, type TriangleMesh } from '../../src/scene-lang/index.ts';
import { loadSceneFile } from '../../src/node/load-scene.ts';
import type { PackedScene } from '../../src/tracer/index.ts';
import { pathFacts, type ItemPathFacts } from './path-facts.ts';

/** Mitsuba counts the camera segment as a bounce: `max_depth` 1 shows only emitters, as `bounces 0` does. */
export const mitsubaMaxDepth = (bounces: number) => bounces + 1;

/** What the Mitsuba file is made for: its defaults, which the render script may override. */
export interface MitsubaOptions {
  /** Samples per pixel written as the `$spp` parameter's default; by default the scene's `spp`. */
  readonly spp?: number;
}

/** A scene that cannot be written exactly in Mitsuba's terms; the message names the item's line. */
export class NotConvertible extends Error {}

const number = (value: number) => {
  if (!Number.isFinite(value)) throw new NotConvertible(`a value is not finite (${value})`);
  // Seventeen significant digits: the double itself, so both renderers see the same geometry.
  return Object.is(value, -0) ? '0' : String(value);
};
const triple = (values: ArrayLike<number>, at = 0) => `${number(values[at])} ${number(values[at + 1])} ${number(values[at + 2])}`;
const isBlack = (rgb: readonly number[]) => rgb[0] === 0 && rgb[1] === 0 && rgb[2] === 0;

/**
 * A row-major 4×4 `matrix` element from a column-major one (gl-matrix's layout, the scene
 * graph's), optionally followed by `then` (column-major too): `worldFromObject · then`.
 */
function matrixElement(columnMajor: ArrayLike<number>, then?: readonly number[]): string {
  const product = new Array<number>(16);
  for (let row = 0; row < 4; row++) {
    for (let column = 0; column < 4; column++) {
      let sum = 0;
      for (let k = 0; k < 4; k++) sum += columnMajor[k * 4 + row] * (then ? then[column * 4 + k] : k === column ? 1 : 0);
      product[row * 4 + column] = sum;
    }
  }
  return `<matrix value="${product.map(number).join(' ')}"/>`;
}

/**
 * Mitsuba's `rectangle` is [−1, 1]² in its z = 0 plane, facing +z: the plane item's own z = 0
 * facing its +z (the outward side an emitter emits towards), cut to its x and y limits. So
 * the item's transform after a translation to the limits' centre and a scale by their halves.
 */
function rectangleFromObject(limits: ArrayLike<number>, at: number): number[] {
  const [xmin, xmax, ymin, ymax] = [limits[at], limits[at + 1], limits[at + 2], limits[at + 3]];
  const halfX = (xmax - xmin) / 2;
  const halfY = (ymax - ymin) / 2;
  return [halfX, 0, 0, 0, 0, halfY, 0, 0, 0, 0, 1, 0, (xmin + xmax) / 2, (ymin + ymax) / 2, 0, 1];
}

/**
 * The item's surface, with the shares the path integrator gives its keys: `reflect` r of an
 * untinted mirror (Mitsuba's `conductor` with material `none` reflects everything; with roughness,
 * a GGX one); of the rest, the transmitted share 1 − opacity is a smooth dielectric of
 * `refract_index`; the remainder is diffuse with the linear albedo. Both sides of a surface
 * scatter alike, as the project's do (Mitsuba's diffuse and conductors are one-sided unless
 * wrapped in `twosided`); only emission is one-sided.
 */
function bsdfElement(facts: ItemPathFacts, opacity: number, refractIndex: number): string {
  const diffuse = `<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="${triple(facts.albedo)}"/></bsdf></bsdf>`;
  const mirror =
    facts.roughnessAlpha > 0
      ? `<bsdf type="twosided"><bsdf type="roughconductor"><string name="material" value="none"/><string name="distribution" value="ggx"/><float name="alpha" value="${number(facts.roughnessAlpha)}"/><boolean name="sample_visible" value="true"/></bsdf></bsdf>`
      : '<bsdf type="twosided"><bsdf type="conductor"><string name="material" value="none"/></bsdf></bsdf>';
  const glass = `<bsdf type="dielectric"><float name="int_ior" value="${number(refractIndex)}"/><float name="ext_ior" value="1"/></bsdf>`;
  // `blendbsdf` is (1 − weight)·first + weight·second.
  const blend = (weight: number, first: string, second: string) =>
    weight >= 1 ? second : weight <= 0 ? first : `<bsdf type="blendbsdf"><float name="weight" value="${number(weight)}"/>${first}${second}</bsdf>`;
  return blend(facts.reflect, blend(1 - opacity, diffuse, glass), mirror);
}

/** Why item i cannot be written exactly in Mitsuba's terms, or null. */
function unconvertible(scene: Scene, i: number): string | null {
  const items = scene.items;
  if (items.texture[i] >= 0) return 'a texture';
  if (items.checkerSize[i] > 0) return 'a checkerboard';
  if (items.noiseMode[i] !== 0) return 'Perlin noise';
  if (items.brightness[i] !== 0) return 'brightness';
  if (items.opacity[i] < 1 && !(items.refractIndex[i] > 0)) return 'straight-through transparency (opacity without refract_index)';
  return null;
}

/**
 * A binary little-endian PLY of a mesh item's triangles in its object space: positions, and the
 * vertex normals when it is smooth (flat items are rendered with Mitsuba's face normals).
 */
function plyOf(mesh: TriangleMesh, smooth: boolean): Uint8Array {
  const vertices = mesh.positions.length / 3;
  const triangles = mesh.triangles.length / 3;
  const header =
    `ply\nformat binary_little_endian 1.0\nelement vertex ${vertices}\nproperty float x\nproperty float y\nproperty float z\n` +
    (smooth ? 'property float nx\nproperty float ny\nproperty float nz\n' : '') +
    `element face ${triangles}\nproperty list uchar int vertex_indices\nend_header\n`;
  const head = new TextEncoder().encode(header);
  const perVertex = (smooth ? 6 : 3) * 4;
  const bytes = new Uint8Array(head.length + vertices * perVertex + triangles * 13);
  bytes.set(head);
  const view = new DataView(bytes.buffer);
  let at = head.length;
  for (let v = 0; v < vertices; v++) {
    for (let k = 0; k < 3; k++, at += 4) view.setFloat32(at, mesh.positions[v * 3 + k], true);
    if (smooth) for (let k = 0; k < 3; k++, at += 4) view.setFloat32(at, mesh.normals[v * 3 + k], true);
  }
  for (let t = 0; t < triangles; t++) {
    view.setUint8(at++, 3);
    for (let k = 0; k < 3; k++, at += 4) view.setInt32(at, mesh.triangles[t * 3 + k], true);
  }
  return bytes;
}

/** A Mitsuba scene: its XML, and the files it names beside it (the meshes' PLYs). */
export interface MitsubaScene {
  readonly xml: string;
  readonly files: ReadonlyMap<string, Uint8Array>;
}

/**
 * The Mitsuba 3 scene (XML format 3.0.0) of a compiled path traced scene (`scene`, packed as
 * `packed`, from the text `source`): geometry and camera from the scene graph, what the keys mean
 * to the path integrator from the packed numbers the kernel reads. The files it names are called
 * `filePrefix` and a suffix.
 */
export function mitsubaScene(scene: Scene, packed: PackedScene, source: string, options: MitsubaOptions, filePrefix: string): MitsubaScene {
  const files = new Map<string, Uint8Array>();
  const blocks = parse(source).ast.blocks;
  const lines = new LineIndex(source);
  const where = (i: number) => `line ${lines.locate(blocks[scene.items.sourceBlock[i]].nameSpan.from).line}`;
  const facts = pathFacts(packed);
  if (!facts) throw new NotConvertible('the scene is not path traced (it has no `integrator path`)');

  const out: string[] = [];
  out.push('<?xml version="1.0" encoding="utf-8"?>');
  out.push('<!-- Written by scripts/reference/mitsuba-scene.ts from the project\'s compiled scene; do not edit. -->');
  out.push('<scene version="3.0.0">');
  out.push(`  <default name="spp" value="${options.spp ?? facts.samplesPerPixel}"/>`);
  out.push(`  <integrator type="path"><integer name="max_depth" value="${mitsubaMaxDepth(facts.bounces)}"/></integrator>`);

  // The 2012 camera: the sample at screen position (x, y) looks along (distscreen, W/2 − x, H/2 − y)
  // in camera space (+x forward, +y the image's left, +z up), so the horizontal field of view is
  // 2·atan(width / 2 / distscreen) with square pixels, and a pixel is the box [x, x+1) × [y, y+1).
  const fovX = (2 * Math.atan(scene.width / 2 / scene.distscreen) * 180) / Math.PI;
  const w = scene.eye.worldFromCamera;
  const [ex, ey, ez] = scene.eye.position;
  const lens = facts.lensRadius > 0
    ? `<float name="aperture_radius" value="${number(facts.lensRadius)}"/><float name="focus_distance" value="${number(facts.focusDistance)}"/>`
    : '';
  out.push(`  <sensor type="${facts.lensRadius > 0 ? 'thinlens' : 'perspective'}">`);
  out.push(`    <string name="fov_axis" value="x"/><float name="fov" value="${number(fovX)}"/>`);
  out.push(`    <float name="near_clip" value="0.01"/><float name="far_clip" value="1e7"/>${lens}`);
  out.push(
    `    <transform name="to_world"><lookat origin="${number(ex)}, ${number(ey)}, ${number(ez)}" target="${number(ex + w[0])}, ${number(ey + w[1])}, ${number(ez + w[2])}" up="${number(w[8])}, ${number(w[9])}, ${number(w[10])}"/></transform>`,
  );
  out.push('    <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>');
  out.push(
    `    <film type="hdrfilm"><integer name="width" value="${scene.width}"/><integer name="height" value="${scene.height}"/><string name="pixel_format" value="rgb"/><string name="component_format" value="float32"/><rfilter type="box"/></film>`,
  );
  out.push('  </sensor>');
  if (!isBlack(facts.sky)) out.push(`  <emitter type="constant"><rgb name="radiance" value="${triple(facts.sky)}"/></emitter>`);

  scene.lights.forEach((light, k) => {
    if (facts.lights[k].size > 0) throw new NotConvertible(`light ${k + 1}: a disc light (size) is not converted, only point lights are`);
    out.push(`  <emitter type="point"><point name="position" value="${triple(light.position)}"/><rgb name="intensity" value="${triple(facts.lights[k].intensity)}"/></emitter>`);
  });
  const items = scene.items;
  for (let i = 0; i < items.count; i++) {
    const item = facts.items[i];
    const shape = itemShape(items, i);
    const refused = unconvertible(scene, i);
    if (refused) throw new NotConvertible(`${where(i)}: ${refused} has no exact Mitsuba counterpart here`);
    const bsdf = bsdfElement(item, items.opacity[i], items.refractIndex[i]);
    const emitter = isBlack(item.emission) ? '' : `<emitter type="area"><rgb name="radiance" value="${triple(item.emission)}"/></emitter>`;
    const limits = items.limits;
    const l = i * 6;
    if (shape === 'plane') {
      if (!(limits[l] < limits[l + 1] && limits[l + 2] < limits[l + 3])) throw new NotConvertible(`${where(i)}: a plane must be cut to a rectangle (limits on x and y)`);
      out.push(`  <shape type="rectangle"><transform name="to_world">${matrixElement(items.worldFromObject.subarray(i * 16, i * 16 + 16), rectangleFromObject(limits, l))}</transform>${bsdf}${emitter}</shape>`);
    } else if (shape === 'sphere') {
      for (let axis = 0; axis < 3; axis++) {
        if (limits[l + axis * 2] < limits[l + axis * 2 + 1]) throw new NotConvertible(`${where(i)}: a sphere cut by limits is not converted`);
      }
      const m = items.worldFromObject.subarray(i * 16, i * 16 + 16);
      // A group's size_mul scales uniformly: the length of the first column is the scale.
      const scale = Math.hypot(m[0], m[1], m[2]);
      out.push(`  <shape type="sphere"><point name="center" value="${triple(m, 12)}"/><float name="radius" value="${number(items.radius[i] * scale)}"/>${bsdf}${emitter}</shape>`);
    } else if (shape === 'mesh') {
      const meshIndex = items.mesh[i];
      const smooth = items.smooth[i] === 1;
      const name = `${filePrefix}-mesh${meshIndex}${smooth ? '-smooth' : ''}.ply`;
      if (!files.has(name)) files.set(name, plyOf(scene.meshes[meshIndex].mesh, smooth));
      const faceNormals = smooth ? '' : '<boolean name="face_normals" value="true"/>';
      out.push(`  <shape type="ply"><string name="filename" value="${name}"/>${faceNormals}<transform name="to_world">${matrixElement(items.worldFromObject.subarray(i * 16, i * 16 + 16))}</transform>${bsdf}${emitter}</shape>`);
    } else {
      throw new NotConvertible(`${where(i)}: a ${shape} is not converted (planes cut to rectangles, spheres and meshes are)`);
    }
  }
  out.push('</scene>');
  return { xml: `${out.join('\n')}\n`, files };
}

async function main(args: readonly string[]): Promise<number> {
  const [input, output] = args;
  if (!input || !output) {
    process.stderr.write('usage: npx tsx scripts/reference/mitsuba-scene.ts SCENE.rt OUT.xml\n');
    return 2;
  }
  const loaded = await loadSceneFile(input);
  for (const d of loaded.diagnostics) if (d.severity === 'error') process.stderr.write(`${formatDiagnostic(input, d)}\n`);
  if (!loaded.scene || !loaded.packed) return 1;
  try {
    const prefix = basename(output).replace(/\.xml$/, '');
    const converted = mitsubaScene(loaded.scene, loaded.packed, loaded.source, {}, prefix);
    await writeFile(output, converted.xml);
    for (const [name, bytes] of converted.files) await writeFile(join(dirname(output), name), bytes);
  } catch (error) {
    if (!(error instanceof NotConvertible)) throw error;
    process.stderr.write(`${input}: ${error.message}\n`);
    return 1;
  }
  return 0;
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) process.exitCode = await main(process.argv.slice(2));
