/**
 * `npm run bench -- --povray [--quick] [--runs N] [--workers N] [--corpus]`: times POV-Ray 3.7
 * against our tracer on the sphere series, with the same ray trees on both sides: the same camera
 * rays, one shadow ray per hit and light, the same bounce limit. The scene is compiled by our own
 * pipeline and written out as POV-Ray SDL from the compiled `Scene`, so both renderers see the
 * same numbers. POV-Ray's figure is its own "Trace Time" (start-up, parse and bounding left out);
 * ours is the warm second render's `msTotal` from bench/measure.ts. Each side is run `--runs`
 * times (3 by default), interleaved so that a change of load hits both, and the median is kept.
 * `--corpus` adds the reflective corpus scenes origin.rt and cylinders_3-spheres_reflect.rt; the
 * cone of origin.rt is only approximated (its normal), and the table says so.
 */

import { execFile } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg, tmpdir } from 'node:os';
import { delimiter, join, resolve } from 'node:path';
import { promisify } from 'node:util';
import { buildSceneWith, sceneItemList, type Rgb, type Scene, type SceneItem, type Vec3 } from '../src/scene-lang/index.ts';
import { decodePng } from '../src/node/png.ts';
import { SPHERE_SERIES, sphereSeriesScene } from './sphere-series.ts';

const run = promisify(execFile);
const root = resolve(import.meta.dirname, '..');

/** POV-Ray's perspective camera, as the four vectors of its `camera` block. */
export interface PovCamera {
  readonly location: Vec3;
  readonly direction: Vec3;
  readonly right: Vec3;
  readonly up: Vec3;
}

/** A scene feature the SDL writer cannot reproduce faithfully: the scene is skipped, with this reason. */
export class UnsupportedScene extends Error {}

/**
 * The camera whose ray for image pixel (i, j) is our camera ray through buffer corner (i, j).
 *
 * POV-Ray 3.7's perspective ray for pixel (i, j) of a W×H image is
 * `direction + ((i + ½)/W − ½)·right + ((H − ½ − j)/H − ½)·up`: it aims at pixel centres. Ours is
 * `R·(distscreen, W/2 − i, H/2 − j)`, through corners, with R the eye's rotation, whose columns are
 * the world's forward (f), image-left (l) and image-up (u) directions. Taking right = −W·l and
 * up = H·u leaves POV-Ray half a pixel right and half a pixel down of our ray; adding ½·l + ½·u to
 * direction takes it back. The vectors are given in our own (right-handed, z-up) world
 * coordinates: POV-Ray's left-handedness only enters through `look_at`, `angle` and `sky`, which
 * are not used, so no axis needs swapping and the picture is not mirrored (right is −l, the
 * image's right in our world).
 */
export function povCamera(scene: Scene): PovCamera {
  if (scene.supersample !== 1 || scene.randomRays !== 0) {
    throw new UnsupportedScene('highdef other than 1 0 (POV-Ray would trace a different sample grid)');
  }
  if (scene.sampling !== 'corner') {
    throw new UnsupportedScene(`sampling ${scene.sampling} (POV-Ray's rays would go elsewhere in the pixel)`);
  }
  const m = scene.eye.worldFromCamera;
  // gl-matrix is column-major: column k is the world image of camera axis k.
  const f: Vec3 = [m[0], m[1], m[2]];
  const l: Vec3 = [m[4], m[5], m[6]];
  const u: Vec3 = [m[8], m[9], m[10]];
  const w = scene.width;
  const h = scene.height;
  const d = scene.distscreen;
  return {
    location: scene.eye.position,
    direction: [d * f[0] + 0.5 * (l[0] + u[0]), d * f[1] + 0.5 * (l[1] + u[1]), d * f[2] + 0.5 * (l[2] + u[2])],
    right: [-w * l[0], -w * l[1], -w * l[2]],
    up: [h * u[0], h * u[1], h * u[2]],
  };
}

/** Numbers in SDL: enough digits that the camera and transforms survive the round trip. */
const num = (x: number) => {
  const text = Number.isInteger(x) ? String(x) : x.toPrecision(17).replace(/0+$/, '').replace(/\.$/, '');
  return text === '-0' ? '0' : text;
};
const vec = (v: readonly number[]) => `<${v.map(num).join(', ')}>`;
const rgb = (c: Rgb) => `rgb ${vec(c)}`;

/** The 12 numbers of POV-Ray's `matrix` for a gl-matrix transform (POV-Ray multiplies row vectors, so it is our matrix's columns, row by row). */
function povMatrix(m: Float64Array): string {
  return `matrix ${vec([m[0], m[1], m[2], m[4], m[5], m[6], m[8], m[9], m[10], m[12], m[13], m[14]])}`;
}

/**
 * The `matrix` (POV-Ray's 12 numbers) of the checker pattern for our `checkerboard size` on a
 * plane, from pattern space to object space: x = 250 − s·Y, y = 250 − s·X, z = Z with s = size/2
 * (see `surface`).
 */
export function checkerWarp(size: number): number[] {
  const s = size / 2;
  return [0, -s, 0, -s, 0, 0, 0, 0, 1, 250, 250, 0];
}

/**
 * The finish and pigment that make POV-Ray's shading ours. Ours is
 * `local = Σ intensity·C·lightColour·|N·L| + C·ambient`, then `mix(local, reflected, reflect)`.
 * POV-Ray adds `ambient·C·ambient_light + diffuse·C·lightColour·|N·L|^brilliance + reflection·R`
 * (its |N·L| needs `double_illuminate`, which is on every object: it also makes POV-Ray cast the
 * shadow ray of a light behind the surface, as we do, rather than skip it). So diffuse and ambient
 * carry the (1 − reflect) of our mix. Transparency (`opacity` o < 1) is POV-Ray's `transmit` t:
 * it lets t of the ray through and scales the surface's own light by (1 − t), while ours lets
 * (1 − reflect)(1 − o) through and keeps (1 − reflect)·o of the surface; t and an extra factor k
 * on diffuse and ambient match both.
 */
function surface(item: SceneItem, index: number, scene: Scene): string {
  // Brightness is added to the colour under the lights only, not in the ambient term; with no
  // ambient light, adding it to the pigment is the same thing (POV-Ray's colours may exceed 1).
  if (item.brightness !== 0 && scene.ambient.some((c) => c !== 0)) {
    throw new UnsupportedScene(`item ${index}: brightness with ambient light (POV-Ray would add it to the ambient term too)`);
  }
  const bright = (c: Rgb): Rgb => [c[0] + item.brightness, c[1] + item.brightness, c[2] + item.brightness];
  const reflect = item.reflect;
  const transmit = (1 - reflect) * (1 - item.opacity);
  const k = transmit < 1 ? ((1 - reflect) * item.opacity) / (1 - transmit) : 0;
  const filter = transmit > 0 ? ` transmit ${num(transmit)}` : '';
  let pigment = `pigment { ${rgb(bright(item.color))}${filter} }`;
  if (item.checkerSize > 0) {
    if (item.shape !== 'plane') throw new UnsupportedScene(`item ${index}: a checkerboard on a ${item.shape} (spherical mapping)`);
    // Ours: the object-space point maps to (u, v) = (250 − y, 250 − x), and takes color2 when
    // frac(u/size) > ½ and frac(v/size) > ½ agree, i.e. when ⌊u/s⌋ + ⌊v/s⌋ is even, s = size/2.
    // POV-Ray's checker takes its first colour when ⌊X⌋ + ⌊Y⌋ + ⌊Z⌋ is even, at the pattern
    // point (X, Y, Z) = (u/s, v/s, z). Its pattern transform maps pattern space to object space:
    // x = 250 − s·Y, y = 250 − s·X, z = Z.
    pigment = `pigment { checker ${rgb(bright(item.color2))}${filter}, ${rgb(bright(item.color))}${filter} matrix ${vec(checkerWarp(item.checkerSize))} }`;
  }
  const finish = [
    `ambient ${num(k)}`,
    `diffuse ${num(k * item.intensity)}`,
    'brilliance 1',
    'specular 0',
    'phong 0',
    reflect > 0 ? `reflection { ${num(reflect)} }` : '',
  ]
    .filter(Boolean)
    .join(' ');
  return `texture { ${pigment} finish { ${finish} } }`;
}

/** One item as SDL, in our world coordinates; what is only approximated goes to `approximations`. */
function itemSdl(item: SceneItem, index: number, scene: Scene, approximations: string[]): string {
  const limited = [0, 2, 4].some((a) => item.limits[a] < item.limits[a + 1]);
  if (limited) throw new UnsupportedScene(`item ${index}: limits (a cut ${item.shape})`);
  if (item.texture >= 0) throw new UnsupportedScene(`item ${index}: a texture image`);
  if (item.noise.mode !== 0) throw new UnsupportedScene(`item ${index}: Perlin noise`);
  const m = item.worldFromObject;
  let placement = ` ${povMatrix(m)}`;
  // The shape's SDL up to its modifiers, for its radius shrunk by `shrink` (the shadow twin's).
  let shape: (shrink: number) => string;
  switch (item.shape) {
    case 'sphere': {
      // A plain colour does not turn with the sphere, so a rigid (or uniformly scaled) sphere is
      // written at its world centre: a transformed POV-Ray sphere becomes a slower ellipsoid.
      const scale = Math.hypot(m[0], m[1], m[2]);
      const rigid = [0, 4, 8].every((c) => Math.abs(Math.hypot(m[c], m[c + 1], m[c + 2]) - scale) < 1e-12 * scale);
      if (rigid) placement = '';
      shape = (shrink) =>
        rigid ? `sphere { ${vec([m[12], m[13], m[14]])}, ${num(item.radius * scale * shrink)}` : `sphere { <0, 0, 0>, ${num(item.radius * shrink)}`;
      break;
    }
    case 'plane':
      shape = () => 'plane { z, 0';
      break;
    case 'cylinder':
      // Ours is infinite along object z: x² + y² = r², POV-Ray's quadric, which is unbounded too.
      shape = (shrink) => `quadric { <1, 1, 0>, <0, 0, 0>, <0, 0, 0>, ${num(-((item.radius * shrink) ** 2))}`;
      break;
    case 'cone':
      // The surface x² + y² = k·z² is ours exactly, but POV-Ray shades it with its true normal
      // (x, y, −k·z), ours with (x, y, −z·tan(k²)) as the 2012 renders show: its shading differs,
      // and so do the bounces off it.
      approximations.push(`item ${index}: the cone's normal is POV-Ray's true one, not our (x, y, −z·tan(k²))`);
      shape = () => `quadric { <1, 1, ${num(-item.radius)}>, <0, 0, 0>, <0, 0, 0>, 0`;
      break;
    default:
      throw new UnsupportedScene(`item ${index}: a ${item.shape}`);
  }
  const transparent = item.opacity < 1;
  // POV-Ray does not count a ray that passes straight through a surface as a trace level; we
  // count it as a bounce. A refracting interior of index 1 + 1e-6 (which bends rays by less than
  // a millionth) makes POV-Ray count it.
  const interior = transparent ? ' interior { ior 1.000001 }' : '';
  const object = `${shape(1)} double_illuminate ${surface(item, index, scene)}${interior}${placement} }`;
  if (!transparent) return object;
  // POV-Ray lets a shadow ray through a transmitting surface (dimmed); ours stops at any hit. An
  // opaque twin just inside the shape, seen by shadow rays only (no_image, no_reflection), stops
  // them as ours stop. Only a closed shape has an inside for it.
  if (item.shape === 'plane' || item.shape === 'cone') {
    approximations.push(`item ${index}: POV-Ray's shadow rays pass through this transparent ${item.shape}; ours stop at it`);
    return object;
  }
  return `${object}\n${shape(1 - 1e-4)} no_image no_reflection pigment { rgb 0 }${placement} }`;
}

/** The SDL text of a compiled scene; throws `UnsupportedScene` for what it cannot reproduce. */
export function sceneToPov(scene: Scene, title = 'scene'): string {
  return writePov(scene, title).sdl;
}

/** The SDL text, and what in it only approximates our scene (nothing, for the sphere series). */
export function writePov(scene: Scene, title = 'scene'): { sdl: string; approximations: string[] } {
  const approximations: string[] = [];
  if (scene.lights.length === 0) throw new UnsupportedScene('no lights (our unlit scenes show flat colours)');
  const camera = povCamera(scene);
  const lines = [
    `// ${title}: written by bench/povray.ts from the compiled .rt scene, in its own coordinates (z up)`,
    '#version 3.7;',
    // POV-Ray counts the camera ray as trace level 1; our max_reflect counts bounces after it.
    // adc_bailout 0 keeps POV-Ray from cutting off faint rays, which we never do.
    `global_settings { assumed_gamma 1 max_trace_level ${Math.min(256, scene.maxBounces + 1)} adc_bailout 0 ambient_light ${rgb(scene.ambient)} }`,
    'background { rgb 0 }',
    `camera { perspective location ${vec(camera.location)} direction ${vec(camera.direction)} right ${vec(camera.right)} up ${vec(camera.up)} }`,
    ...scene.lights.map((light) => `light_source { ${vec(light.position)} ${rgb(light.color)} }`),
    ...sceneItemList(scene.items).map((item, index) => itemSdl(item, index, scene, approximations)),
  ];
  return { sdl: `${lines.join('\n')}\n`, approximations };
}

/** What POV-Ray's render statistics (on stderr) tell. */
export interface PovStats {
  readonly traceMs: number;
  readonly parseMs: number;
  readonly boundingMs: number;
  readonly rays: number;
  readonly shadowTests: number;
  readonly reflectedRays: number;
  readonly transmittedRays: number;
  /** Our transparent items refract in POV-Ray's SDL (see `itemSdl`): their rays count here. */
  readonly refractedRays: number;
  readonly maxLevel: string;
}

/** Reads POV-Ray's statistics; times are its own, in milliseconds. */
export function parsePovStats(stderr: string): PovStats {
  const seconds = (label: string) => {
    const match = new RegExp(`${label}:\\s+\\d+ hours\\s+\\d+ minutes\\s+\\d+ seconds \\(([\\d.]+) seconds\\)`).exec(stderr);
    return match ? Math.round(Number(match[1]) * 1000) : NaN;
  };
  const count = (pattern: RegExp) => {
    const match = pattern.exec(stderr);
    return match ? Number(match[1]) : 0;
  };
  return {
    traceMs: seconds('Trace Time'),
    parseMs: seconds('Parse Time'),
    boundingMs: seconds('Bounding Time'),
    rays: count(/^Rays:\s+(\d+)/m),
    shadowTests: count(/^Shadow Ray Tests:\s+(\d+)/m),
    reflectedRays: count(/^Reflected Rays:\s+(\d+)/m),
    transmittedRays: count(/^Transmitted Rays:\s+(\d+)/m),
    refractedRays: count(/^Refracted Rays:\s+(\d+)/m),
    maxLevel: /Max Level:\s+(\S+)/.exec(stderr)?.[1] ?? '',
  };
}

/** Whether `povray` is an executable on the PATH. */
function povrayOnPath(): boolean {
  return (process.env.PATH ?? '').split(delimiter).some((dir) => dir && existsSync(join(dir, 'povray')));
}

const median = (values: number[]) => {
  const sorted = [...values].sort((a, b) => a - b);
  const middle = sorted.length >> 1;
  return sorted.length % 2 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
};

/** Share of pixels whose channels all lie within `tolerance`/255 of the other image's, and the largest difference. */
function agreement(a: Uint8Array, b: Uint8Array, tolerance: number): { share: number; beyond: number; maxDifference: number } {
  let within = 0;
  let maxDifference = 0;
  const pixels = a.length / 4;
  for (let i = 0; i < a.length; i += 4) {
    const d = Math.max(Math.abs(a[i] - b[i]), Math.abs(a[i + 1] - b[i + 1]), Math.abs(a[i + 2] - b[i + 2]));
    if (d <= tolerance) within++;
    if (d > maxDifference) maxDifference = d;
  }
  return { share: within / pixels, beyond: pixels - within, maxDifference };
}

interface Case {
  readonly name: string;
  readonly rtFile: string;
  readonly scene: Scene;
  readonly spheres?: number;
}

/** The bench: see the file's comment. `args` are bench/run.ts's arguments. */
export async function runPovrayBench(args: readonly string[]): Promise<void> {
  if (!povrayOnPath()) {
    console.log('povray is not on the PATH: the POV-Ray comparison is skipped (on Debian: apt-get install povray)');
    return;
  }
  const option = (name: string, fallback: number) => {
    const at = args.indexOf(name);
    return at >= 0 ? Number(args[at + 1]) : fallback;
  };
  // Two by default, as many as this machine has cores: both renderers get the same threads.
  const threads = option('--workers', Math.min(2, availableParallelism()));
  const runs = option('--runs', 3);
  const quick = args.includes('--quick');
  const scratch = mkdtempSync(join(tmpdir(), 'rt-povray-'));
  const cases: Case[] = [];
  const build = (name: string, text: string, rtFile: string, spheres?: number) => {
    const built = buildSceneWith(text);
    if (!built.scene) throw new Error(`${name}: the scene does not build`);
    cases.push({ name, rtFile, scene: built.scene, spheres });
  };
  // The million-sphere scene is left out to keep the bench short: POV-Ray parses 100 000 spheres
  // in about 0.75 s, so a million would add some 8 s of parsing to each of its runs.
  for (const count of SPHERE_SERIES.filter((n) => n <= (quick ? 1000 : 100000))) {
    const rtFile = join(scratch, `spheres-${count}.rt`);
    writeFileSync(rtFile, sphereSeriesScene(count));
    build(`spheres-${count}`, readFileSync(rtFile, 'utf8'), rtFile, count);
  }
  const corpus = process.env.RT_CONFORMANCE_DIR ?? resolve(root, '../shared/conformance');
  if (args.includes('--corpus')) {
    for (const name of ['origin', 'cylinders_3-spheres_reflect']) {
      const rtFile = join(corpus, 'scenes', `${name}.rt`);
      if (existsSync(rtFile)) build(name, readFileSync(rtFile, 'utf8'), rtFile);
      else console.error(`(no ${rtFile}: left out)`);
    }
  }

  const load = loadavg();
  console.log(
    `POV-Ray ${(await povrayVersion()) ?? '?'} against the CLI engine, ${threads} thread${threads === 1 ? '' : 's'} each, median of ${runs}, ` +
      `${cpus()[0]?.model ?? 'unknown CPU'}, load ${load.map((x) => x.toFixed(2)).join(' ')} at the start`,
  );
  console.log('(POV-Ray: its Trace Time, no start-up, parse or bounding; ours: the warm second render\'s msTotal)');
  const pad = (text: string | number, width: number) => String(text).padStart(width);
  console.log(
    `${'scene'.padEnd(30)}${pad('POV-Ray ms', 11)}${pad('ours ms', 9)}${pad('ratio', 7)}${pad('min ×', 8)}${pad('shadow POV', 12)}${pad('shadow ours', 12)}${pad('refl POV', 10)}${pad('refl ours', 10)}${pad('≤8/255', 9)}`,
  );
  const results = [];
  for (const c of cases) {
    let sdl: string;
    let approximations: string[];
    try {
      ({ sdl, approximations } = writePov(c.scene, c.name));
    } catch (error) {
      if (!(error instanceof UnsupportedScene)) throw error;
      console.log(`${c.name.padEnd(30)} skipped: ${error.message}`);
      results.push({ scene: c.name, skipped: error.message });
      continue;
    }
    // The machine is shared: what its load was while this scene ran goes with the figures.
    const loadBefore = loadavg()[0];
    const povFile = join(scratch, `${c.name}.pov`);
    writeFileSync(povFile, sdl);
    const povPng = join(scratch, `${c.name}-povray.png`);
    const ourPng = join(scratch, `${c.name}-ours.png`);
    const pov: PovStats[] = [];
    const ours: { msTotal: number; msLoad: number; rays: { camera: number; shadow: number; reflected: number; transmitted: number } }[] = [];
    for (let i = 0; i < runs; i++) {
      pov.push(await renderPovray(povFile, povPng, c.scene, threads));
      ours.push(await measureOurs(c.rtFile, threads));
    }
    // Our image, for the comparison (measure.ts keeps none).
    await run(join(root, 'node_modules/.bin/tsx'), [join(root, 'src/cli/render.ts'), c.rtFile, '-o', ourPng, '--workers', String(threads), '-q'], {
      cwd: root,
      maxBuffer: 1 << 24,
    });
    const match = agreement(decodePng(readFileSync(povPng)).data, decodePng(readFileSync(ourPng)).data, 8);
    const povMs = median(pov.map((s) => s.traceMs));
    const ourMs = median(ours.map((s) => s.msTotal));
    // On a shared machine the fastest run is the one least disturbed: kept beside the median.
    const povMinMs = Math.min(...pov.map((s) => s.traceMs));
    const ourMinMs = Math.min(...ours.map((s) => s.msTotal));
    const last = pov[pov.length - 1];
    const rays = ours[ours.length - 1].rays;
    results.push({
      scene: c.name,
      spheres: c.spheres,
      povrayTraceMs: povMs,
      oursMs: ourMs,
      ratio: +(povMs / ourMs).toFixed(2),
      povrayMinMs: povMinMs,
      oursMinMs: ourMinMs,
      ratioOfMinima: +(povMinMs / ourMinMs).toFixed(2),
      load1min: { before: loadBefore, after: loadavg()[0] },
      povrayRuns: pov.map((s) => s.traceMs),
      oursRuns: ours.map((s) => s.msTotal),
      povrayParseMs: last.parseMs,
      povrayBoundingMs: last.boundingMs,
      // What the left-out start of each side costs: POV-Ray's parse and bounding, our parse, compile and pack.
      oursLoadMs: ours[ours.length - 1].msLoad,
      povrayRays: { total: last.rays, shadowTests: last.shadowTests, reflected: last.reflectedRays, transmitted: last.transmittedRays + last.refractedRays, maxLevel: last.maxLevel },
      oursRays: rays,
      approximations,
      pixelsWithin8: +match.share.toFixed(6),
      pixelsBeyond8: match.beyond,
      maxChannelDifference: match.maxDifference,
      images: { povray: povPng, ours: ourPng, sdl: povFile },
    });
    console.log(
      `${c.name.padEnd(30)}${pad(povMs, 11)}${pad(ourMs, 9)}${pad((povMs / ourMs).toFixed(2), 7)}${pad((povMinMs / ourMinMs).toFixed(2), 8)}${pad(last.shadowTests, 12)}${pad(rays.shadow, 12)}` +
        `${pad(last.reflectedRays, 10)}${pad(rays.reflected, 10)}${pad(`${(100 * match.share).toFixed(3)}%`, 9)}`,
    );
    for (const note of approximations) console.log(`${''.padEnd(30)}(approximated: ${note})`);
  }
  console.log("(ratio: POV-Ray's median over ours, above 1 where we are faster; min ×: the same for each side's fastest run. Shadow rays are one per traced hit and light on both sides;");
  console.log(" POV-Ray's reflected count also holds the rays it refuses at max_trace_level, which we never start.)");
  console.log(`(images and SDL in ${scratch})`);
  console.log(JSON.stringify({ engine: 'povray-comparison', threads, runs, cpu: cpus()[0]?.model, node: process.version, loadAtStart: load, loadAtEnd: loadavg(), scenes: results }, null, 1));
}

async function povrayVersion(): Promise<string | undefined> {
  try {
    const { stdout, stderr } = await run('povray', ['--version']);
    return /POV-Ray\s+(\S+)/.exec(stdout + stderr)?.[1];
  } catch (error) {
    // `povray --version` exits non-zero on some builds but still prints its version.
    const { stdout = '', stderr = '' } = error as { stdout?: string; stderr?: string };
    return /POV-Ray\s+(\S+)/.exec(stdout + stderr)?.[1];
  }
}

/** One POV-Ray render: no antialiasing, no display, linear 8-bit PNG output. */
async function renderPovray(povFile: string, png: string, scene: Scene, threads: number): Promise<PovStats> {
  const { stderr } = await run(
    'povray',
    [`+I${povFile}`, `+O${png}`, '+FN8', `+W${scene.width}`, `+H${scene.height}`, '-A', '-D', '-P', '+V', `+WT${threads}`, 'File_Gamma=1.0'],
    { maxBuffer: 1 << 26 },
  );
  const stats = parsePovStats(stderr);
  if (!Number.isFinite(stats.traceMs)) throw new Error(`${povFile}: no Trace Time in POV-Ray's output`);
  return stats;
}

/** One run of bench/measure.ts in its own process, as bench/run.ts does. */
async function measureOurs(rtFile: string, threads: number) {
  const { stdout } = await run(join(root, 'node_modules/.bin/tsx'), [join(root, 'bench/measure.ts'), rtFile, String(threads)], {
    cwd: root,
    maxBuffer: 1 << 20,
  });
  return JSON.parse(stdout.trim().split('\n').pop()!) as {
    msTotal: number;
    msLoad: number;
    rays: { camera: number; shadow: number; reflected: number; transmitted: number };
  };
}
