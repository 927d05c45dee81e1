import { mat4, vec4 } from 'gl-matrix';
import { describe, expect, it } from 'vitest';
import {
  CompileCache,
  SceneDocument,
  compile,
  parse,
  sceneItem,
  sceneItemList,
  type CompileResult,
  type SceneAst,
  type SceneItem,
} from '../../src/scene-lang/index.ts';
import { EditedScene } from '../support/edited-scenes.ts';
import { seededRandom } from '../../scripts/support/seeded-random.ts';
import { build, buildClean, located } from '../support/scenes.ts';

/** Applies a column-major 4×4 matrix to a point. */
function transformPoint(m: Float64Array, p: [number, number, number]): number[] {
  const out = vec4.transformMat4(vec4.create(), [p[0], p[1], p[2], 1], m as unknown as mat4);
  return [out[0], out[1], out[2]].map((v) => Math.round(v * 1e6) / 1e6 + 0);
}

const item = (body: string) => `item {\n${body}\n}\n`;

describe('compile', () => {
  it('fills every default from the key table', () => {
    const { scene } = buildClean(item('type sphere'));
    expect(scene.width).toBe(640);
    expect(scene.height).toBe(480);
    expect(scene.distscreen).toBe(1000);
    expect(scene.supersample).toBe(1);
    expect(scene.randomRays).toBe(0);
    expect(scene.maxBounces).toBe(10);
    expect(scene.ambient).toEqual([0, 0, 0]);
    expect(scene.eye.position).toEqual([0, 0, 0]);
    const [sphere] = sceneItemList(scene.items);
    expect(sphere.shape).toBe('sphere');
    expect(sphere.radius).toBe(2);
    expect(sphere.color).toEqual([1, 1, 1]);
    expect(sphere.color2).toEqual([0, 0, 0]);
    expect([sphere.reflect, sphere.opacity, sphere.brightness, sphere.intensity]).toEqual([0, 1, 0, 1]);
    expect(sphere.limits).toEqual([0, 0, 0, 0, 0, 0]);
    expect(sphere.checkerSize).toBe(0);
    expect(sphere.texture).toBe(-1);
    expect(sphere.noise).toEqual({ mode: 0, frequency: 1, octaves: 1, persistence: 1 });
    expect(sphere.portalPartner).toBe(-1);
  });

  it('turns percentages into fractions and colours into channels', () => {
    const { scene } = buildClean(
      'global {\n l_color 336699\n l_intensity 50\n}\n' + item('type plane\n color FF8000\n reflect 20\n opacity 70\n brightness 150\n intensity 40'),
    );
    expect(scene.ambient.map((c) => +c.toFixed(6))).toEqual([0.1, 0.2, 0.3]);
    const [plane] = sceneItemList(scene.items);
    expect(plane.color).toEqual([1, 128 / 255, 0]);
    expect(plane.color2).toEqual([0, 127 / 255, 1]);
    expect([plane.reflect, plane.opacity, plane.brightness, plane.intensity]).toEqual([0.2, 0.7, 1.5, 0.4]);
  });

  it('builds T = Translate·RotX·RotY·RotZ from degrees, and its inverse', () => {
    const { scene } = buildClean(item('type sphere\n coords 10 20 30\n rot 90 0 0'));
    const [sphere] = sceneItemList(scene.items);
    // RotX(90°) takes +y to +z; then the translation.
    expect(transformPoint(sphere.worldFromObject, [0, 1, 0])).toEqual([10, 20, 31]);
    expect(transformPoint(sphere.objectFromWorld, [10, 20, 31])).toEqual([0, 1, 0]);
    const product = mat4.multiply(mat4.create(), sphere.worldFromObject as unknown as mat4, sphere.objectFromWorld as unknown as mat4);
    expect(Array.from(product, (v) => Math.round(v * 1e9) / 1e9 + 0)).toEqual(Array.from(mat4.create()));
  });

  it('applies rotations z first, then y, then x', () => {
    const { scene } = buildClean(item('type sphere\n rot 90 90 0'));
    // RotY(90°) takes +x to −z; RotX(90°) then takes −z to +y.
    expect(transformPoint(sceneItem(scene.items, 0).worldFromObject, [1, 0, 0])).toEqual([0, 1, 0]);
  });

  it('draws one copy of a group\'s templates per group block, and none of an unused template', () => {
    const text =
      item('type sphere\n coords 1 0 0\n group_id 7') +
      item('type plane') +
      'group {\n id 7\n coords 0 10 0\n}\ngroup {\n id 7\n coords 0 20 0\n rot 0 0 90\n size_mul 2\n}\n';
    const { scene } = buildClean(text);
    expect(sceneItemList(scene.items).map((i) => i.shape)).toEqual(['plane', 'sphere', 'sphere']);
    const centre = (i: SceneItem) => transformPoint(i.worldFromObject, [0, 0, 0]);
    expect(centre(sceneItem(scene.items, 1))).toEqual([1, 10, 0]);
    // T = Scale(2)·Translate(0 20 0)·RotZ(90°)·Translate(1 0 0): the item's offset turns to +y, all doubled.
    expect(centre(sceneItem(scene.items, 2))).toEqual([0, 42, 0]);
  });

  it('warns about a group_id that names no group, and a group that draws nothing', () => {
    const { scene, diagnostics } = build(item('type sphere\n group_id 3') + 'group {\n id 4\n}\n');
    expect(scene?.items.count).toBe(0);
    expect(located(diagnostics)).toEqual([
      'warning 3:2-12 group_id 3 names no group, so this item is not drawn',
      'warning 6:2-6 group id 4 draws nothing: no item has group_id 4',
    ]);
  });

  it('pairs portals by portal_id', () => {
    const { scene } = buildClean(item('type portal\n portal_id 5') + item('type sphere') + item('type portal\n portal_id 5'));
    expect(sceneItemList(scene.items).map((i) => i.portalPartner)).toEqual([2, -1, 0]);
  });

  it('reports an unpaired portal, a portal without an id, and an id used three times', () => {
    expect(located(build(item('type portal\n portal_id 1')).diagnostics)).toEqual([
      'error 3:2-13 unpaired portal: no other portal has portal_id 1',
    ]);
    expect(located(build(item('type portal')).diagnostics)).toEqual([
      'error 2:1-12 portal has no portal_id; give it and its partner the same portal_id',
    ]);
    const triple = build(item('type portal\n portal_id 2').repeat(3));
    expect(triple.scene).toBeNull();
    expect(located(triple.diagnostics)[0]).toBe('error 3:2-13 portal_id 2 is drawn 3 times; portals pair up two by two');
  });

  it('attaches a loaded texture, and keeps the colour with a warning when one cannot be loaded', () => {
    const image = { width: 2, height: 1, rgba: new Uint8Array([255, 0, 0, 255, 0, 0, 255, 0]) };
    const loaded = buildClean(item('type plane\n tex a.png'), new Map([['a.png', image]]));
    expect(loaded.scene.textures).toEqual([{ path: 'a.png', image }]);
    expect(sceneItem(loaded.scene.items, 0).texture).toBe(0);

    const missing = build(item('type plane\n color 00FF00\n tex b.png'), new Map([['b.png', { error: 'no file at /x/b.png' }]]));
    expect(located(missing.diagnostics)).toEqual(['warning 4:6-11 tex: cannot use "b.png": no file at /x/b.png; the item keeps its colour']);
    expect(missing.scene && sceneItem(missing.scene.items, 0).texture).toBe(-1);
    expect(missing.scene && sceneItem(missing.scene.items, 0).color).toEqual([0, 1, 0]);
  });

  it('refuses a texture larger than the limit', () => {
    const huge = { width: 9000, height: 1, rgba: new Uint8Array(9000 * 4) };
    const { diagnostics } = build(item('type plane\n tex big.png'), new Map([['big.png', huge]]));
    expect(located(diagnostics)).toEqual([
      'warning 3:6-13 tex: cannot use "big.png": it is 9000×1 texels, larger than the limit of 8192 on a side; the item keeps its colour',
    ]);
  });

  it('checks highdef and the traced image size', () => {
    expect(located(build('global {\n highdef 1.5\n}').diagnostics)).toEqual([
      'error 2:10-13 highdef u above 1 must be a whole number (2, 3, …) so samples fill pixels evenly, got 1.5',
    ]);
    expect(located(build('global {\n highdef 0.3\n}').diagnostics)).toEqual([
      'error 2:10-13 highdef u below 1 must be 1/k (0.5, 0.25, …) so each sample fills whole pixels, got 0.3',
    ]);
    expect(located(build('global {\n highdef 0\n}').diagnostics)).toEqual(['error 2:10-11 highdef u must be greater than 0, got 0']);
    expect(located(build('global {\n highdef 1 -2\n}').diagnostics)).toEqual([
      'error 2:12-14 highdef n (random rays per sample) must be a whole number from 0 to 64, got -2',
    ]);
    expect(located(build('global {\n width 8192\n height 8192\n highdef 2\n}').diagnostics)).toEqual([
      'error 4:10-11 the image is traced at 16384×16384 samples (width·u × height·u), more than the limit of 67108864 (8192×8192)',
    ]);
  });

  it('lets a later global or eye block override keys of an earlier one', () => {
    const { scene } = buildClean('global {\n width 100\n height 50\n}\nglobal {\n width 200\n}\neye {\n coords 1 2 3\n}\neye {\n rot 0 0 0\n}');
    expect([scene.width, scene.height]).toEqual([200, 50]);
    expect(scene.eye.position).toEqual([1, 2, 3]);
  });

  it('warns that tex_cut needs tex_color_cut', () => {
    const image = { width: 1, height: 1, rgba: new Uint8Array([0, 0, 0, 255]) };
    expect(located(build(item('type plane\n tex a.png\n tex_cut 1'), new Map([['a.png', image]])).diagnostics)).toEqual([
      'warning 4:2-11 tex_cut 1 needs tex_color_cut RRGGBB to say which colour to cut; it has no effect',
    ]);
  });

  it('seeds random rays from the scene content', () => {
    const randomRays = 'global {\n highdef 1 2\n}\n';
    const a = buildClean(randomRays + item('type sphere\n radius 3'));
    const b = buildClean('# a comment changes nothing\n' + randomRays + item('type sphere\n radius 3'));
    const c = buildClean(randomRays + item('type sphere\n radius 4'));
    expect(a.scene.seed).toBe(b.scene.seed);
    expect(a.scene.seed).not.toBe(c.scene.seed);
  });

  it('reads sampling and sampling_threshold, corner and 16 by default', () => {
    const plain = buildClean(item('type sphere')).scene;
    expect([plain.sampling, plain.samplingThreshold]).toEqual(['corner', 16]);
    const adaptive = buildClean('global {\n highdef 2\n sampling adaptive\n sampling_threshold 8.5\n}\n' + item('type sphere')).scene;
    expect([adaptive.sampling, adaptive.samplingThreshold]).toEqual(['adaptive', 8.5]);
  });

  it('seeds random, jittered and adaptive sampling, and no other strategy without random rays', () => {
    const seedOf = (sampling: string) => buildClean(`global {\n highdef 2\n sampling ${sampling}\n}\n` + item('type sphere')).scene.seed;
    for (const sampling of ['random', 'jittered', 'adaptive']) expect(seedOf(sampling), sampling).not.toBe(0);
    for (const sampling of ['corner', 'middle', 'grid']) expect(seedOf(sampling), sampling).toBe(0);
  });

  it('refuses a sampling word it does not know and a threshold out of range', () => {
    expect(located(build('global {\n sampling fancy\n}\n' + item('type sphere')).diagnostics)).toEqual([
      expect.stringMatching(/^error 2:11-16 .*sampling.*corner, middle, grid, random, jittered, adaptive/),
    ]);
    expect(located(build('global {\n highdef 2\n sampling adaptive\n sampling_threshold 300\n}\n' + item('type sphere')).diagnostics)).toEqual([
      expect.stringMatching(/^error 4:21-24 .*sampling_threshold.*255/),
    ]);
    expect(located(build('global {\n highdef 2\n sampling adaptive\n sampling_threshold -1\n}\n' + item('type sphere')).diagnostics)).toEqual([
      expect.stringMatching(/^error 4:21-23 .*sampling_threshold/),
    ]);
  });

  it('caps k×k rays per pixel, and says where highdef and sampling_threshold have no effect', () => {
    const diagnostics = (global: string) => located(build(`global {\n${global}\n}\n` + item('type sphere')).diagnostics);
    expect(diagnostics(' highdef 9\n sampling grid')).toEqual([
      'error 2:10-11 with sampling grid, highdef u is k for k×k rays per pixel and may be at most 8 (64 rays), got 9',
    ]);
    expect(diagnostics(' highdef 2 4\n sampling jittered')).toEqual([
      'warning 2:12-13 highdef n (random rays per sample) has no effect with sampling jittered: it applies to sampling corner only',
    ]);
    expect(diagnostics(' highdef 3\n sampling middle')).toEqual([
      "warning 2:10-11 highdef u above 1 has no effect with sampling middle: it traces one ray through each pixel's centre",
    ]);
    expect(diagnostics(' sampling adaptive')).toEqual([
      'warning 2:11-19 sampling adaptive refines pixels with k×k jittered rays for highdef k; with highdef 1 nothing is refined (give highdef 2 or more)',
    ]);
    expect(diagnostics(' highdef 2\n sampling_threshold 4')).toEqual([
      'warning 3:2-22 sampling_threshold has no effect with sampling corner: only sampling adaptive refines pixels',
    ]);
    // The corner strategy keeps highdef as it was: u up to the traced-size limit, n random rays.
    expect(diagnostics(' highdef 9 4')).toEqual([]);
    expect(diagnostics(' highdef 4\n sampling adaptive\n sampling_threshold 30')).toEqual([]);
  });

  it('gives a scene without random rays no seed, which nothing else reads', () => {
    expect(buildClean(item('type sphere\n radius 3')).scene.seed).toBe(0);
  });
});

describe('the drawn-item limit', () => {
  it('stops a group that would draw more items than the limit, at its id', async () => {
    const { MAX_DRAWN_ITEMS } = await import('../../src/scene-lang/index.ts');
    // 1000 templates drawn by 2001 groups: just over two million copies.
    const templates = 'item {\n type sphere\n group_id 1\n}\n'.repeat(1000);
    const groups = 'group {\n id 1\n}\n'.repeat(Math.floor(MAX_DRAWN_ITEMS / 1000) + 1);
    const { scene, diagnostics } = build(templates + groups);
    expect(scene).toBeNull();
    const errors = diagnostics.filter((d) => d.severity === 'error');
    expect(errors).toHaveLength(1);
    expect(errors[0].message).toBe(`this group would bring the scene to more than ${MAX_DRAWN_ITEMS} drawn items (group copies included), the limit`);
    expect(errors[0].line).toBe(4000 + 3 * (Math.floor(MAX_DRAWN_ITEMS / 1000)) + 2);
  });
});

describe('the remaining compiler warnings', () => {
  it('says group_id 0 means no group, and draws the item on its own', () => {
    const { scene, diagnostics } = build(item('type sphere\n group_id 0'));
    expect(located(diagnostics)).toEqual(['warning 3:2-12 group_id 0 means no group: the item is drawn on its own']);
    expect(scene?.items.count).toBe(1);
  });

  it('says portal_id has no effect on other shapes', () => {
    expect(located(build(item('type sphere\n portal_id 4')).diagnostics)).toEqual(['warning 3:2-13 portal_id has no effect on a sphere']);
  });

  it('says texture keys have no effect without tex', () => {
    expect(located(build(item('type plane\n tex_color_cut 00FF00')).diagnostics)).toEqual([
      'warning 3:2-22 tex_color_cut has no effect on an item without tex',
    ]);
  });

  it('reports a texture the host did not load, and one with no texels', () => {
    expect(located(build(item('type plane\n tex a.png')).diagnostics)).toEqual([
      'warning 3:6-11 tex: cannot use "a.png": it was not loaded; the item keeps its colour',
    ]);
    const empty = new Map([['e.png', { width: 0, height: 0, rgba: new Uint8Array(0) }]]);
    expect(located(build(item('type plane\n tex e.png'), empty).diagnostics)).toEqual([
      'warning 3:6-11 tex: cannot use "e.png": it has no texels; the item keeps its colour',
    ]);
  });
});

/** A compile's result with every item column as its bytes, so that equal means the same bits (−0, NaN). */
function exactly(result: CompileResult) {
  const { scene, diagnostics } = result;
  if (!scene) return { scene, diagnostics };
  const columns = Object.entries(scene.items).map(([name, column]) =>
    typeof column === 'number' ? [name, column] : [name, Array.from(new Uint8Array(column.buffer, column.byteOffset, column.byteLength))],
  );
  return { scene: { ...scene, items: Object.fromEntries(columns) }, diagnostics };
}

/** A 2×1 texture whose first texel is the generated scenes' colour key (red). */
const TEXTURES = new Map([['a.png', { width: 2, height: 1, rgba: new Uint8Array([255, 0, 0, 255, 0, 90, 200, 255]) }]]);

describe('compiling again with a cache', () => {
  it('gives exactly the scene and diagnostics of a fresh compile, edit after edit', () => {
    const edited = new EditedScene(seededRandom(7), 60);
    const cache = new CompileCache();
    compile(edited.ast, edited.text, { textures: TEXTURES, cache });
    let scenes = 0;
    for (let step = 0; step < 60; step++) {
      edited.edit();
      const cached = compile(edited.ast, edited.text, { textures: TEXTURES, cache });
      // Every item block but the edited one is taken from the cache.
      expect(cache.reused).toBe(60 - 1);
      const fresh = compile(parse(edited.text).ast, edited.text, { textures: TEXTURES });
      expect(exactly(cached)).toEqual(exactly(fresh));
      if (cached.scene) scenes++;
    }
    // The edits are of scenes that build, mostly, and of their warnings.
    expect(scenes).toBeGreaterThan(40);
  });

  it('leaves every earlier scene as it was, sharing only the columns an edit left alone', () => {
    const random = seededRandom(9);
    const colour = () => Math.floor(random() * 0x1000000).toString(16).padStart(6, '0');
    const items = Array.from({ length: 40 }, (_, i) => item(`type sphere\n coords ${i} 0 0\n color ${colour()}`));
    const document = new SceneDocument(items.join(''), 'edited.rt');
    const cache = new CompileCache();
    const earlier: { result: CompileResult; bytes: ReturnType<typeof exactly> }[] = [];
    let shared = 0;
    for (let step = 0; step < 20; step++) {
      const result = compile(document.parse().ast, document.text, { cache });
      const last = earlier.at(-1)?.result.scene;
      if (last && result.scene!.items.radius === last.items.radius && result.scene!.items.color !== last.items.color) shared++;
      earlier.push({ result, bytes: exactly(result) });
      // A new colour for one item, and now and then the next item moved as well.
      const at = (i: number, key: string) => document.text.indexOf(key, document.text.indexOf(`coords ${i} `)) + key.length;
      const changes = [{ from: at(step, 'color '), to: at(step, 'color ') + 6, insert: colour() }];
      const y = at(step + 1, `coords ${step + 1} `);
      if (step % 3 === 2) changes.push({ from: y, to: y + 1, insert: '5' });
      document.edit(changes);
    }
    for (const { result, bytes } of earlier) expect(exactly(result)).toEqual(bytes);
    // Each edit keeps the radius column and copies the colour column it changes.
    expect(shared).toBe(19);
  });

  it('gives exactly a fresh compile when warmed on another tree that shares some of its blocks', () => {
    const edited = new EditedScene(seededRandom(8), 40);
    const { text, ast } = edited;
    const cache = new CompileCache();
    // Warm on the blocks in reverse order, with every third block read from a parse of its own.
    const other = parse(text).ast;
    const warm: SceneAst = { blocks: ast.blocks.map((block, i) => (i % 3 === 0 ? other.blocks[i] : block)).reverse() };
    compile(warm, text, { textures: TEXTURES, cache });
    const cached = compile(ast, text, { textures: TEXTURES, cache });
    expect(exactly(cached)).toEqual(exactly(compile(parse(text).ast, text, { textures: TEXTURES })));
    // The blocks the warm tree shared were taken from the cache, wherever they had moved to.
    expect(cache.reused).toBe(ast.blocks.filter((block, i) => block.name === 'item' && i % 3 !== 0).length);
    expect(cached.scene?.items.count).toBeGreaterThan(30);
  });

  it('maps each drawn item back to its item block and the group block that drew it', () => {
    const text = [
      item('type sphere'),
      item('type plane\n group_id 5'),
      'group {\n id 5\n}\n',
      item('type cone'),
      'group {\n id 5\n coords 1 0 0\n}\n',
    ].join('');
    const { scene } = buildClean(text);
    expect(Array.from(scene.items.sourceBlock)).toEqual([0, 3, 1, 1]);
    expect(Array.from(scene.items.groupBlock)).toEqual([-1, -1, 2, 4]);
  });
});
