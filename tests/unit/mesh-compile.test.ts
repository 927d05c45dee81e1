import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { truncate } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { icosphere } from '../../src/meshes/generate.ts';
import { MAX_MESH_FILE_BYTES, parseObj, readObjFile } from '../../src/meshes/obj.ts';
import { writeObj } from '../../src/meshes/write-obj.ts';
import { loadSceneText } from '../../src/node/load-scene.ts';
import { CompileCache, MAX_MESH_TRIANGLES, SceneDocument, buildSceneWith, compile, parse, sceneItem, type MeshLoad } from '../../src/scene-lang/index.ts';
import { located } from '../support/scenes.ts';

const TRIANGLE_OBJ = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n';
const loads = (entries: Record<string, string>) => new Map<string, MeshLoad>(Object.entries(entries).map(([path, text]) => [path, parseObj(text)]));
const meshItem = (body = '') => `item {\n type mesh\n mesh tri.obj\n${body}}\n`;

describe('compiling mesh items', () => {
  it('gives a mesh item its mesh and draws the mesh object it was handed', () => {
    const meshes = loads({ 'tri.obj': TRIANGLE_OBJ });
    const built = buildSceneWith(meshItem(' smooth 1\n'), undefined, meshes);
    expect(built.diagnostics).toEqual([]);
    const scene = built.scene!;
    expect(scene.meshes.length).toBe(1);
    expect(scene.meshes[0].path).toBe('tri.obj');
    expect(scene.meshes[0].mesh).toBe((meshes.get('tri.obj') as { mesh: unknown }).mesh);
    expect(sceneItem(scene.items, 0)).toMatchObject({ shape: 'mesh', mesh: 0, smooth: true });
  });

  it('leaves other shapes without a mesh, flat by default', () => {
    const built = buildSceneWith('item {\n type sphere\n}\n' + meshItem(), undefined, loads({ 'tri.obj': TRIANGLE_OBJ }));
    expect(sceneItem(built.scene!.items, 0)).toMatchObject({ mesh: -1, smooth: false });
    expect(sceneItem(built.scene!.items, 1)).toMatchObject({ mesh: 0, smooth: false });
  });

  it('holds all a scene\'s meshes together to the triangle limit, counting a mesh once however often it is drawn', () => {
    // Two meshes of 3/5 of the limit each (their triangles all one degenerate corner: only the count matters here).
    const big = (): MeshLoad => {
      const count = Math.ceil((MAX_MESH_TRIANGLES * 3) / 5);
      return { mesh: { positions: new Float64Array(3), triangles: new Uint32Array(count * 3), normals: new Float64Array(3), uvs: null }, problems: [], unlisted: 0 };
    };
    const meshes = new Map([['a.obj', big()], ['b.obj', big()]]);
    const item = (path: string) => `item {\n type mesh\n mesh ${path}\n}\n`;
    expect(buildSceneWith(item('a.obj') + item('a.obj'), undefined, meshes).diagnostics).toEqual([]);
    const over = buildSceneWith(item('a.obj') + item('b.obj'), undefined, meshes);
    expect(over.scene).toBeNull();
    expect(located(over.diagnostics)).toEqual([
      `error 7:7-12 mesh: with "b.obj" (${Math.ceil((MAX_MESH_TRIANGLES * 3) / 5)} triangles) the scene's meshes would hold ${2 * Math.ceil((MAX_MESH_TRIANGLES * 3) / 5)} triangles, ` +
        `more than the limit of ${MAX_MESH_TRIANGLES} for one scene (every worker holds them all); draw fewer or smaller meshes`,
    ]);
  });

  it('is an error for a mesh item without mesh', () => {
    const built = buildSceneWith('item {\n type mesh\n}\n');
    expect(built.scene).toBeNull();
    expect(located(built.diagnostics)).toEqual(['error 2:2-11 a mesh item needs mesh PATH: the Wavefront OBJ file of its triangles']);
  });

  it('warns of mesh and smooth on another shape, and of radius on a mesh', () => {
    const text = 'item {\n type sphere\n mesh tri.obj\n smooth 1\n}\n' + meshItem(' radius 3\n');
    const built = buildSceneWith(text, undefined, loads({ 'tri.obj': TRIANGLE_OBJ }));
    expect(located(built.diagnostics)).toEqual([
      'warning 3:2-14 mesh has no effect on a sphere; it is for type mesh',
      'warning 4:2-10 smooth has no effect on a sphere; it is for type mesh',
      "warning 9:2-10 radius has no effect on a mesh, which is drawn in its file's units; use scale to size it",
    ]);
    expect(built.scene).not.toBeNull();
    expect(sceneItem(built.scene!.items, 0)).toMatchObject({ shape: 'sphere', mesh: -1, smooth: false });
  });

  it('reports a bad OBJ line on the scene’s mesh entry, naming the file’s line and column', () => {
    const text = 'global {\n width 8\n}\nitem {\n type mesh\n mesh tri.obj\n}\n';
    const built = buildSceneWith(text, undefined, loads({ 'tri.obj': TRIANGLE_OBJ + 'f 1 2 9\nv 1 x 0\n' }));
    expect(located(built.diagnostics)).toEqual([
      'warning 6:7-14 mesh: tri.obj:5:7: v index 9 is out of range: the 3 v lines before it are numbered 1 to 3 (or −1 to −3); the face is skipped',
      'warning 6:7-14 mesh: tri.obj:6:5: v expects numbers, got "x"; the line is skipped',
    ]);
    // The rest of the file is drawn.
    expect(built.scene!.meshes[0].mesh.triangles.length).toBe(3);
  });

  it('does not draw a mesh whose file cannot be used, and says why', () => {
    const missing = buildSceneWith(meshItem(), undefined, new Map([['tri.obj', { error: 'no file at /x/tri.obj' }]]));
    expect(located(missing.diagnostics)).toEqual(['warning 3:7-14 mesh: cannot use "tri.obj": no file at /x/tri.obj; the item is not drawn']);
    expect(missing.scene!.meshes).toEqual([]);
    expect(sceneItem(missing.scene!.items, 0).mesh).toBe(-1);
    const empty = buildSceneWith(meshItem(), undefined, loads({ 'tri.obj': 'v 0 0 0\n' }));
    expect(located(empty.diagnostics)).toEqual(['warning 3:7-14 mesh: tri.obj: the file has no faces (f lines), so there is nothing to draw; the item is not drawn']);
    expect(sceneItem(empty.scene!.items, 0).mesh).toBe(-1);
    const notLoaded = buildSceneWith(meshItem());
    expect(located(notLoaded.diagnostics)).toEqual(['warning 3:7-14 mesh: cannot use "tri.obj": it was not loaded; the item is not drawn']);
  });

  it('says a file’s problems once, however many items draw it', () => {
    const built = buildSceneWith(meshItem() + meshItem(), undefined, loads({ 'tri.obj': TRIANGLE_OBJ + 'bogus\n' }));
    expect(located(built.diagnostics)).toEqual(['warning 3:7-14 mesh: tri.obj:5:1: unknown statement "bogus"; the line is skipped']);
    expect(built.scene!.meshes.length).toBe(1);
    expect([sceneItem(built.scene!.items, 0).mesh, sceneItem(built.scene!.items, 1).mesh]).toEqual([0, 0]);
  });

  it('instances a mesh through groups: every copy draws the one mesh', () => {
    const text =
      'item {\n type mesh\n mesh tri.obj\n group_id 1\n smooth 1\n}\n' +
      'item {\n type mesh\n mesh other.obj\n}\n' +
      'group {\n id 1\n coords 10 0 0\n}\ngroup {\n id 1\n coords -10 0 0\n size_mul 2\n}\n';
    const built = buildSceneWith(text, undefined, loads({ 'tri.obj': TRIANGLE_OBJ, 'other.obj': TRIANGLE_OBJ }));
    expect(built.diagnostics).toEqual([]);
    const { items, meshes } = built.scene!;
    expect(meshes.map((m) => m.path)).toEqual(['other.obj', 'tri.obj']);
    expect(items.count).toBe(3);
    expect(Array.from(items.mesh)).toEqual([0, 1, 1]);
    expect(Array.from(items.smooth)).toEqual([0, 1, 1]);
  });

  it('keeps each mesh the same object across rebuilds of an edited document', async () => {
    const meshes = loads({ 'tri.obj': TRIANGLE_OBJ });
    const loaders = { meshes: async () => meshes };
    const document = new SceneDocument(meshItem(' color FF0000\n'), 'scene.rt');
    const first = await document.build(loaders);
    const colourAt = document.text.indexOf('FF0000');
    document.edit([{ from: colourAt, to: colourAt + 6, insert: '00FF00' }]);
    const second = await document.build(loaders);
    expect(second.scene!.items.color[1]).toBe(1);
    expect(second.scene!.meshes[0].mesh).toBe(first.scene!.meshes[0].mesh);
  });
});

describe('the scale key', () => {
  it('scales an item about its own origin, before rot and coords', () => {
    const built = buildSceneWith('item {\n type sphere\n coords 1 2 3\n rot 0 0 90\n scale 2\n}\n');
    const m = built.scene!.items.worldFromObject.subarray(0, 16);
    // Object x → world 2·y (turned 90° about z, doubled), then moved by coords.
    expect(Array.from(m.subarray(0, 3)).map((x) => Math.round(x * 1e12) / 1e12 + 0)).toEqual([0, 2, 0]);
    expect(Array.from(m.subarray(8, 11))).toEqual([0, 0, 2]);
    expect(Array.from(m.subarray(12, 15))).toEqual([1, 2, 3]);
  });

  it('at 1 gives the same bits as no scale key at all', () => {
    const text = (scale: string) => `item {\n type cone\n coords 0.1 -7.3 2.9\n rot 13 -27.5 101\n${scale}}\n`;
    const plain = buildSceneWith(text('')).scene!.items;
    const one = buildSceneWith(text(' scale 1\n')).scene!.items;
    expect(Array.from(one.worldFromObject)).toEqual(Array.from(plain.worldFromObject));
    expect(Array.from(one.objectFromWorld)).toEqual(Array.from(plain.objectFromWorld));
  });

  it('multiplies with a group’s size_mul, and must be above 0', () => {
    const grouped = buildSceneWith('item {\n type sphere\n group_id 1\n scale 3\n}\ngroup {\n id 1\n size_mul 2\n}\n').scene!.items;
    expect(grouped.worldFromObject[0]).toBe(6);
    expect(grouped.objectFromWorld[0]).toBeCloseTo(1 / 6, 15);
    const zero = buildSceneWith('item {\n type sphere\n scale 0\n}\n');
    expect(zero.scene).toBeNull();
    expect(located(zero.diagnostics)[0]).toMatch(/^error 3:8-9 scale must be/);
  });

  it('survives the compile cache: an edit of another block keeps the scaled rows', () => {
    const text = 'item {\n type sphere\n scale 2\n}\nitem {\n type plane\n color FF0000\n}\n';
    const cache = new CompileCache();
    compile(parse(text).ast, text, { cache });
    const edited = text.replace('FF0000', '00FF00');
    const cached = compile(parse(edited).ast, edited, { cache });
    expect(cached.scene!.items.worldFromObject[0]).toBe(2);
  });
});

describe('loading meshes in Node', () => {
  const root = mkdtempSync(join(tmpdir(), 'rt-meshes-'));
  mkdirSync(join(root, 'scenes', 'models'), { recursive: true });
  mkdirSync(join(root, 'elsewhere'), { recursive: true });
  writeFileSync(join(root, 'scenes', 'models', 'ball.obj'), writeObj(icosphere(1, 1)));
  writeFileSync(join(root, 'elsewhere', 'ball.obj'), writeObj(icosphere(1, 1)));
  const scene = join(root, 'scenes', 'scene.rt');

  it('resolves a mesh path against the scene file’s folder', async () => {
    const loaded = await loadSceneText(meshItem().replace('tri.obj', 'models/ball.obj'), scene, [join(root, 'scenes')]);
    expect(loaded.diagnostics).toEqual([]);
    expect(loaded.scene!.meshes[0].mesh.triangles.length).toBe(3 * 80);
  });

  it('reads meshes only from the folders textures may come from', async () => {
    const text = meshItem().replace('tri.obj', '../elsewhere/ball.obj');
    const refused = await loadSceneText(text, scene, [join(root, 'scenes')]);
    expect(located(refused.diagnostics)[0]).toMatch(
      /^warning 3:7-28 mesh: cannot use "\.\.\/elsewhere\/ball\.obj": it resolves to \S+ball\.obj, outside the folders meshes are read from/,
    );
    const allowed = await loadSceneText(text, scene, [join(root, 'scenes'), join(root, 'elsewhere')]);
    expect(allowed.diagnostics).toEqual([]);
  });

  it(`refuses a file over ${MAX_MESH_FILE_BYTES} bytes before reading it`, async () => {
    const huge = join(root, 'scenes', 'huge.obj');
    writeFileSync(huge, '');
    await truncate(huge, MAX_MESH_FILE_BYTES + 1); // sparse: costs no disk
    const loaded = await loadSceneText(meshItem().replace('tri.obj', 'huge.obj'), scene);
    expect(located(loaded.diagnostics)).toEqual([
      `warning 3:7-15 mesh: cannot use "huge.obj": the file is ${MAX_MESH_FILE_BYTES + 1} bytes, more than the limit of ${MAX_MESH_FILE_BYTES}; the item is not drawn`,
    ]);
  });
});

describe('loading meshes in a browser', () => {
  it('fetches a mesh once per URL and hands out the same mesh object, but fetches a failed one again', async () => {
    const { loadBrowserMeshes } = await import('../../src/meshes/browser-meshes.ts');
    const fetched: string[] = [];
    let answer = 404;
    const stubs = {
      self: { location: { href: 'http://site.test/index.html', origin: 'http://site.test' } },
      fetch: async (url: string) => {
        fetched.push(url);
        return new Response(answer === 200 ? TRIANGLE_OBJ : 'gone', { status: answer, headers: { 'content-type': 'text/plain' } });
      },
    };
    const saved = { self: (globalThis as Record<string, unknown>).self, fetch: globalThis.fetch };
    Object.assign(globalThis, stubs);
    try {
      const requests = [{ path: '../public/models/tri.obj' }];
      const failed = await loadBrowserMeshes(requests, 'scenes/a.rt', '/');
      expect(failed.get('../public/models/tri.obj')).toEqual({ error: 'no file at http://site.test/models/tri.obj (HTTP 404)' });
      answer = 200;
      const first = await loadBrowserMeshes(requests, 'scenes/a.rt', '/');
      const second = await loadBrowserMeshes([{ path: '../public/models/tri.obj' }], 'scenes/b.rt', '/');
      expect(fetched).toEqual(['http://site.test/models/tri.obj', 'http://site.test/models/tri.obj']);
      const mesh = (load: MeshLoad | undefined) => (load as { mesh: unknown }).mesh;
      expect(mesh(first.get('../public/models/tri.obj'))).not.toBeNull();
      expect(mesh(second.get('../public/models/tri.obj'))).toBe(mesh(first.get('../public/models/tri.obj')));
      // The folder rule is the textures' one.
      const outside = await loadBrowserMeshes([{ path: 'tri.obj' }], 'scenes/a.rt', '/');
      expect(outside.get('tri.obj')).toEqual({ error: 'it resolves to scenes/tri.obj, outside public/, the only folder the site serves' });
    } finally {
      Object.assign(globalThis, saved);
    }
  });
});

describe('the project’s models (public/models, made by npm run build:models)', () => {
  const models = join(import.meta.dirname, '../../public/models');
  const read = (name: string) => readObjFile(readFileSync(join(models, name)));

  it('reads the bunny whole: 3 674 triangles, no problems, unit normals computed', () => {
    const bunny = read('bunny.obj');
    expect(bunny.problems).toEqual([]);
    expect(bunny.mesh!.triangles.length / 3).toBe(3674);
    const n = bunny.mesh!.normals;
    for (let v = 0; v < n.length; v += 3) expect(Math.abs(Math.hypot(n[v], n[v + 1], n[v + 2]) - 1)).toBeLessThan(1e-12);
  });

  it('reads the icosphere as written: on the unit sphere, each normal its position', () => {
    const sphere = read('icosphere.obj');
    expect(sphere.problems).toEqual([]);
    const { positions: p, normals: n, triangles } = sphere.mesh!;
    expect(triangles.length / 3).toBe(81920);
    for (let v = 0; v < p.length; v += 3) {
      expect(Math.abs(Math.hypot(p[v], p[v + 1], p[v + 2]) - 1)).toBeLessThan(1e-15 * 4);
      for (let c = 0; c < 3; c++) expect(Math.abs(n[v + c] - p[v + c])).toBeLessThan(1e-15 * 4);
    }
  });

  it('reads the other models with no problems', () => {
    for (const name of ['icosphere-1.obj', 'torus-knot.obj']) expect(read(name).problems, name).toEqual([]);
  });
});
