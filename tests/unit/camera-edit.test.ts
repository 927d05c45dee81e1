/** The gestures' pure parts: the eye's maths (in the compiler's convention) and rewriting `.rt` text from its parse. */

import { describe, expect, it } from 'vitest';
import { compile, parse } from '../../src/scene-lang/index.ts';
import { placement } from '../../src/scene-lang/placement.ts';
import { axis, depthOf, dolly, eulerDegrees, moveFacing, orbit, pan, rotationOf, type Camera, type Vec3 } from '../../src/app/camera-math.ts';
import { applyEdits, cameraOf, eyeEdits, formatNumber, setKey, type TextEdit } from '../../src/app/scene-text-edit.ts';

/** A seeded generator, so a failure repeats. */
function random(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (Math.imul(s ^ (s >>> 15), 0x2c1b3c6d) + 0x9e3779b9) >>> 0;
    return s / 2 ** 32;
  };
}

/** The eye the compiler makes of `text`: position and world-from-camera rotation (row-major 3×3). */
function compiledEye(text: string): { position: number[]; rotation: number[] } {
  const result = compile(parse(text).ast, text);
  expect(result.diagnostics.filter((d) => d.severity === 'error')).toEqual([]);
  const m = result.scene!.eye.worldFromCamera;
  // gl-matrix is column-major: element (row r, column c) is m[4c + r].
  const rotation: number[] = [];
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) rotation.push(m[4 * c + r]);
  return { position: [...result.scene!.eye.position], rotation };
}

const SCENE = `# a test scene\nglobal\n{\n  width 64\n  height 48\n}\n\neye\n{\n  coords  -450 0 230   # where it stands\n  rot     0 24 0\n}\n\nitem\n{\n  type sphere\n  radius 50\n}\n`;

describe('rotationOf / eulerDegrees', () => {
  it('is the compiler’s Rx·Ry·Rz, and eulerDegrees inverts it', () => {
    const next = random(1);
    for (let i = 0; i < 200; i++) {
      const rot: Vec3 = [next() * 360 - 180, next() * 178 - 89, next() * 360 - 180];
      const m = rotationOf(rot);
      const gl = placement(new Float64Array(16), [0, 0, 0], rot);
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) expect(m[3 * r + c]).toBeCloseTo(gl[4 * c + r], 12);
      const back = eulerDegrees(m);
      for (let k = 0; k < 3; k++) expect(back[k]).toBeCloseTo(rot[k], 9);
    }
  });

  it('finds a rot that builds the matrix at gimbal lock too', () => {
    const m = rotationOf([30, 90, 10]);
    const back = rotationOf(eulerDegrees(m));
    for (let k = 0; k < 9; k++) expect(back[k]).toBeCloseTo(m[k], 9);
  });

  it('has the documented convention: rot 0 24 0 looks down, rot 0 0 -12 looks right', () => {
    expect(axis(rotationOf([0, 24, 0]), 0)[2]).toBeLessThan(0);
    expect(axis(rotationOf([0, 0, -12]), 0)[1]).toBeLessThan(0);
  });
});

describe('orbit, pan, dolly, moveFacing', () => {
  const camera: Camera = { position: [-450, 0, 230], rotDegrees: [0, 24, 0] };
  const pivot: Vec3 = [0, 0, 30];

  it('orbit keeps the distance to the pivot and the pivot’s place in the view', () => {
    const moved = orbit(camera, pivot, 40, -10);
    const distance = (c: Camera) => Math.hypot(...c.position.map((v, i) => v - pivot[i]));
    expect(distance(moved)).toBeCloseTo(distance(camera), 9);
    // The pivot's direction in camera space is unchanged.
    const inCamera = (c: Camera) => {
      const m = rotationOf(c.rotDegrees);
      const d = pivot.map((v, i) => v - c.position[i]);
      return [0, 1, 2].map((k) => axis(m, k as 0 | 1 | 2).reduce((s, a, i) => s + a * d[i], 0));
    };
    const before = inCamera(camera), after = inCamera(moved);
    for (let k = 0; k < 3; k++) expect(after[k]).toBeCloseTo(before[k], 9);
    // A yaw keeps the horizon level: the left axis stays horizontal for an unrolled camera.
    expect(axis(rotationOf(orbit(camera, pivot, 70, 0).rotDegrees), 1)[2]).toBeCloseTo(0, 12);
  });

  it('positive pitch raises the eye', () => {
    expect(orbit(camera, pivot, 0, 10).position[2]).toBeGreaterThan(camera.position[2]);
  });

  it('pan moves the eye left/up by depth/distscreen per pixel; dolly along the line of sight', () => {
    const panned = pan(camera, 10, 0, 500, 1000);
    expect(Math.hypot(...panned.position.map((v, i) => v - camera.position[i]))).toBeCloseTo(5, 9);
    expect(panned.position[1]).toBeGreaterThan(0);
    const nearer = dolly(camera, 500, 0.5);
    expect(depthOf(nearer, camera.position.map((v, i) => v + axis(rotationOf(camera.rotDegrees), 0)[i] * 500) as unknown as Vec3)).toBeCloseTo(250, 9);
  });

  it('moveFacing moves a point opposite to the eye’s pan, in the plane facing the eye', () => {
    const moved = moveFacing(camera, pivot, 10, 0, 1000);
    expect(moved[1]).toBeLessThan(0);
    expect(depthOf(camera, moved)).toBeCloseTo(depthOf(camera, pivot), 9);
  });
});

describe('formatNumber', () => {
  it('rounds and writes briefly', () => {
    expect(formatNumber(1.23456, 2)).toBe('1.23');
    expect(formatNumber(2.5, 2)).toBe('2.5');
    expect(formatNumber(-0.001, 2)).toBe('0');
    expect(formatNumber(1e-9, 2)).toBe('0');
    expect(formatNumber(-450, 2)).toBe('-450');
    expect(formatNumber(12.999, 2)).toBe('13');
  });
});

describe('eyeEdits', () => {
  const camera: Camera = { position: [-123.456, 7.891, 50], rotDegrees: [1.234, 12.5, -30] };

  it('replaces only the value tokens: the comment, spacing and every other byte stay', () => {
    const edited = applyEdits(SCENE, eyeEdits(SCENE, parse(SCENE).ast, camera));
    expect(edited).toBe(SCENE.replace('-450 0 230', '-123.46 7.89 50').replace('0 24 0', '1.23 12.5 -30'));
  });

  it('writes where the key takes effect: the last entry of the last eye block that has it', () => {
    const text = 'eye\n{\n  coords 1 2 3\n  rot 0 0 0\n  rot 5 5 5\n}\neye\n{\n  coords 9 9 9\n}\n';
    const edited = applyEdits(text, eyeEdits(text, parse(text).ast, camera));
    expect(edited).toBe('eye\n{\n  coords 1 2 3\n  rot 0 0 0\n  rot 1.23 12.5 -30\n}\neye\n{\n  coords -123.46 7.89 50\n}\n');
  });

  it('adds missing keys to the eye block, and an eye block to a scene without one', () => {
    const empty = 'eye\n{\n}\nitem { type sphere }\n';
    expect(applyEdits(empty, eyeEdits(empty, parse(empty).ast, camera))).toBe(
      'eye\n{\n  coords  -123.46 7.89 50\n  rot     1.23 12.5 -30\n}\nitem { type sphere }\n',
    );
    const none = 'item { type sphere }';
    expect(applyEdits(none, eyeEdits(none, parse(none).ast, camera))).toBe(
      'item { type sphere }\n\neye\n{\n  coords  -123.46 7.89 50\n  rot     1.23 12.5 -30\n}\n',
    );
    const oneLine = 'eye { coords 1 2 3 }\nitem { type sphere }\n';
    const edited = applyEdits(oneLine, eyeEdits(oneLine, parse(oneLine).ast, camera));
    expect(cameraOf(parse(edited).ast)).toEqual({ position: [-123.46, 7.89, 50], rotDegrees: [1.23, 12.5, -30] });
  });

  it('mends an entry with bad values', () => {
    const text = 'eye\n{\n  coords 1 x\n}\n';
    const edit: TextEdit = setKey(text, parse(text).ast.blocks[0], 'coords', '4 5 6');
    expect(applyEdits(text, [edit])).toBe('eye\n{\n  coords 4 5 6\n}\n');
  });

  it('round trip: for random cameras the rewritten text compiles to the same eye within rounding', () => {
    const next = random(7);
    for (let i = 0; i < 300; i++) {
      const wanted: Camera = {
        position: [next() * 2000 - 1000, next() * 2000 - 1000, next() * 2000 - 1000],
        rotDegrees: [next() * 360 - 180, next() * 170 - 85, next() * 360 - 180],
      };
      // A gesture's camera: an orbit of the wanted one, so the rot is what eulerDegrees writes.
      const camera = orbit(wanted, [0, 0, 0], next() * 90 - 45, next() * 40 - 20);
      const start = i % 3 === 0 ? 'item { type sphere }\n' : SCENE;
      const text = applyEdits(start, eyeEdits(start, parse(start).ast, camera));
      const eye = compiledEye(text);
      for (let k = 0; k < 3; k++) expect(Math.abs(eye.position[k] - camera.position[k])).toBeLessThanOrEqual(0.005 + 1e-9);
      const exact = rotationOf(camera.rotDegrees);
      // 0.005° per angle, three angles: each matrix element within 3·0.005° in radians.
      for (let k = 0; k < 9; k++) expect(Math.abs(eye.rotation[k] - exact[k])).toBeLessThanOrEqual((3 * 0.005 * Math.PI) / 180 + 1e-12);
      // The rest of the text is untouched: removing the eye edits' effect gives the start back.
      if (start === SCENE) expect(text.replace(/coords  \S+ \S+ \S+/, 'coords  -450 0 230').replace(/rot     \S+ \S+ \S+/, 'rot     0 24 0')).toBe(SCENE);
    }
  });
});
