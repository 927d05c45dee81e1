/**
 * The compiler: syntax tree → scene graph. It fills defaults from the key table, turns degrees and
 * percentages into transforms and fractions, expands groups into instances, pairs portals and
 * attaches loaded textures. Problems of meaning (an unpaired portal, a texture that cannot be
 * used) are diagnostics like any other; only an error stops the scene from being built.
 */

import { mat4 } from 'gl-matrix';
import { ParsedBlock, keyIdOf, lastEntry, type Block, type Entry, type SceneAst, type Span } from './ast.ts';
import { DiagnosticSink, hasErrors, type Diagnostic } from './diagnostics.ts';
import { MAX_RANDOM_RAYS, MAX_TREE_RAYS, keySpec, type BlockName, type ShapeType } from './keys.ts';
import {
  MAX_TEXTURE_SIDE,
  type NoiseMode,
  bufferSize,
  type Light,
  type Rgb,
  type Scene,
  type SceneItem,
  type SceneTexture,
  type Texture,
  type Vec3,
} from './scene.ts';

/** The most samples one render may trace (8192² — about 200 MB of 8-bit RGB samples). */
export const MAX_TRACED_SAMPLES = 8192 * 8192;
/**
 * The most items a scene may draw, group copies included (each costs about 500 bytes in every
 * worker): groups multiply, so a few lines could otherwise ask for billions.
 */
export const MAX_DRAWN_ITEMS = 2_000_000;

/** What a host found when it tried to load a texture: the image, or why there is none. */
export type TextureLoad = Texture | { readonly error: string };

export interface CompileOptions {
  /** Textures by the path written in the scene (see `textureRequests`). Missing paths are reported. */
  readonly textures?: ReadonlyMap<string, TextureLoad>;
}

export interface CompileResult {
  /** The scene, or null when any error was found. */
  readonly scene: Scene | null;
  readonly diagnostics: Diagnostic[];
}

export interface TextureRequest {
  readonly path: string;
  /** Where the path is written (the first time, if several items share it). */
  readonly span: Span;
}

/** The texture paths a scene names, once each, so a host can load them before compiling. */
export function textureRequests(ast: SceneAst): TextureRequest[] {
  const seen = new Map<string, TextureRequest>();
  for (const block of ast.blocks) {
    if (block.name !== 'item') continue;
    const tex = lastEntry(block, 'tex');
    if (tex && !seen.has(tex.text)) seen.set(tex.text, { path: tex.text, span: tex.valueSpans[0] });
  }
  return [...seen.values()];
}

const DEGREES = Math.PI / 180;

/**
 * Reads keys of one block (or of several merged blocks) with the table's defaults. Parsed blocks
 * are read by key id straight from their entry columns; an `Entry` view is made only for `entry`
 * and `numbers`.
 */
class BlockReader {
  /** Where the last `find` found its key: a block of `blocks` and an entry index in it. */
  private foundBlock: ParsedBlock | null = null;
  private foundIndex = -1;

  constructor(
    private readonly blockName: BlockName,
    private readonly blocks: readonly Block[],
  ) {}

  entry(key: string): Entry | undefined {
    for (let i = this.blocks.length - 1; i >= 0; i--) {
      const found = lastEntry(this.blocks[i], key);
      if (found) return found;
    }
    return undefined;
  }

  has(key: string): boolean {
    return this.find(key) ? this.foundIndex >= 0 : this.entry(key) !== undefined;
  }

  numbers(key: string): readonly number[] {
    const found = this.entry(key);
    return found ? found.numbers : defaultNumbers(this.blockName, key);
  }

  number(key: string): number {
    return this.find(key) ? this.foundNumber(key, 0) : this.numbers(key)[0];
  }

  vec3(key: string): Vec3 {
    if (!this.find(key)) {
      const [x, y, z] = this.numbers(key);
      return [x, y, z];
    }
    return [this.foundNumber(key, 0), this.foundNumber(key, 1), this.foundNumber(key, 2)];
  }

  /** A colour key as channels in [0, 1]. */
  colour(key: string): Rgb {
    if (!this.find(key)) {
      const [r, g, b] = this.numbers(key);
      return [r / 255, g / 255, b / 255];
    }
    return [this.foundNumber(key, 0) / 255, this.foundNumber(key, 1) / 255, this.foundNumber(key, 2) / 255];
  }

  /** A percentage key as a fraction. */
  fraction(key: string): number {
    return this.number(key) / 100;
  }

  /** Value `i` of the key the last `find` looked up (its default when no block gives it), read without making an entry. */
  private foundNumber(key: string, i: number): number {
    return this.foundIndex >= 0 ? this.foundBlock!.numberAt(this.foundIndex, i) : defaultNumbers(this.blockName, key)[i];
  }

  /**
   * Looks `key` up by id in the parsed blocks, last block first, into `foundBlock`/`foundIndex`
   * (index −1: no block gives it). False when some block is not a `ParsedBlock`.
   */
  private find(key: string): boolean {
    const keyId = keyIdOf(this.blockName, key);
    this.foundBlock = null;
    this.foundIndex = -1;
    for (let i = this.blocks.length - 1; i >= 0; i--) {
      const block = this.blocks[i];
      if (!(block instanceof ParsedBlock)) return false;
      const index = block.lastValidIndex(keyId);
      if (index >= 0) {
        this.foundBlock = block;
        this.foundIndex = index;
        return true;
      }
    }
    return true;
  }
}

const defaults = new Map<BlockName, Map<string, readonly number[]>>();

/** The table's default of a key, as the numbers it would parse to (read once per key). */
function defaultNumbers(block: BlockName, key: string): readonly number[] {
  let ofBlock = defaults.get(block);
  if (!ofBlock) defaults.set(block, (ofBlock = new Map()));
  let numbers = ofBlock.get(key);
  if (!numbers) {
    const spec = keySpec(block, key);
    const text = spec?.defaultText;
    if (text == null) throw new Error(`key ${block}.${key} has no default`);
    numbers = Object.freeze(spec?.kind === 'colour' ? hexToBytes(text) : text.split(' ').map(Number));
    ofBlock.set(key, numbers);
  }
  return numbers;
}

function hexToBytes(hex: string): number[] {
  const value = parseInt(hex, 16);
  return [(value >> 16) & 255, (value >> 8) & 255, value & 255];
}

/** Matrices handed out of shared blocks: a scene's items would otherwise cost a buffer each. */
const MATRICES_PER_BLOCK = 4096;
let matrixBlock = new Float64Array(0);
let matricesLeft = 0;

/** A zeroed 4×4 matrix (a view of a shared block). */
function newMatrix(): Float64Array {
  if (matricesLeft === 0) {
    matrixBlock = new Float64Array(MATRICES_PER_BLOCK * 16);
    matricesLeft = MATRICES_PER_BLOCK;
  }
  const at = (MATRICES_PER_BLOCK - matricesLeft--) * 16;
  return matrixBlock.subarray(at, at + 16);
}

/** `Translate(coords)·RotX·RotY·RotZ`, the transform of an item, a group or (without translation) the eye. */
function placement(coords: Vec3, rotDegrees: Vec3, scale = 1): Float64Array {
  const m = mat4.identity(newMatrix()) as Float64Array;
  if (scale !== 1) mat4.scale(m, m, [scale, scale, scale]);
  mat4.translate(m, m, coords as [number, number, number]);
  mat4.rotateX(m, m, rotDegrees[0] * DEGREES);
  mat4.rotateY(m, m, rotDegrees[1] * DEGREES);
  mat4.rotateZ(m, m, rotDegrees[2] * DEGREES);
  return m;
}

/** FNV-1a over a string, folded into a running 32-bit hash. */
function hashString(hash: number, text: string): number {
  let h = hash >>> 0;
  for (let i = 0; i < text.length; i++) {
    h ^= text.charCodeAt(i);
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h;
}

/**
 * The seed of a scene's random rays: the hash of `block.key=n,n,…text;` for every valid entry,
 * piece by piece (no string per entry). Only random rays read it, so a scene without them skips
 * the hashing (a large scene's numbers would each be turned into text).
 */
function contentSeed(ast: SceneAst): number {
  let seed = 0x811c9dc5;
  for (const block of ast.blocks) {
    for (const entry of block.entries) {
      if (!entry.valid) continue;
      seed = hashString(hashString(hashString(hashString(seed, block.name), '.'), entry.key), '=');
      entry.numbers.forEach((n, i) => (seed = hashString(i > 0 ? hashString(seed, ',') : seed, String(n))));
      seed = hashString(hashString(seed, entry.text), ';');
    }
  }
  return seed;
}

interface ItemTemplate {
  readonly block: Block;
  readonly reader: BlockReader;
  readonly shape: ShapeType;
  readonly localFromObject: Float64Array;
}

interface DrawnItem {
  readonly template: ItemTemplate;
  readonly worldFromObject: Float64Array;
}

/** Compiles a parsed scene. Never throws on user input. */
export function compile(ast: SceneAst, source: string, options: CompileOptions = {}): CompileResult {
  const sink = new DiagnosticSink(source);
  if (ast.blocks.length === 0 && onlyCommentsAndSpace(source)) {
    // An empty file would render a black 640×480 image: almost surely the wrong file.
    sink.error(0, 0, 'the scene is empty: it has no blocks, so there is nothing to draw (start with item { … })');
    return { scene: null, diagnostics: sink.diagnostics };
  }
  const blocksNamed = (name: BlockName) => ast.blocks.filter((b) => b.name === name);

  // Global settings and the eye: later blocks override keys of earlier ones.
  const global = new BlockReader('global', blocksNamed('global'));
  const eyeReader = new BlockReader('eye', blocksNamed('eye'));
  const width = global.number('width');
  const height = global.number('height');
  const [supersample, randomRays = 0] = global.numbers('highdef');
  checkHighdef(global, supersample, randomRays, width, height, sink);

  const ambientColour = global.colour('l_color');
  const ambientShare = global.fraction('l_intensity');
  const ambient: Rgb = [ambientColour[0] * ambientShare, ambientColour[1] * ambientShare, ambientColour[2] * ambientShare];

  const lights: Light[] = blocksNamed('light').map((block) => {
    const reader = new BlockReader('light', [block]);
    return { position: reader.vec3('coords'), color: reader.colour('color') };
  });

  // Items: ungrouped ones are drawn as they are; grouped ones are templates.
  const ungrouped: ItemTemplate[] = [];
  const templatesByGroup = new Map<number, ItemTemplate[]>();
  for (const block of blocksNamed('item')) {
    const reader = new BlockReader('item', [block]);
    const typeEntry = reader.entry('type');
    if (!typeEntry) continue; // reported by the parser
    const template: ItemTemplate = {
      block,
      reader,
      // The parser accepts only the table's choices for `type`.
      shape: typeEntry.text as ShapeType,
      localFromObject: placement(reader.vec3('coords'), reader.vec3('rot')),
    };
    const groupEntry = reader.entry('group_id');
    if (groupEntry && groupEntry.numbers[0] === 0) {
      sink.warning(groupEntry.span.from, groupEntry.span.to, 'group_id 0 means no group: the item is drawn on its own');
    }
    if (groupEntry && groupEntry.numbers[0] !== 0) {
      const id = groupEntry.numbers[0];
      const list = templatesByGroup.get(id) ?? [];
      list.push(template);
      templatesByGroup.set(id, list);
    } else {
      ungrouped.push(template);
    }
  }

  // Count before building: groups multiply, and a scene over the limit must fail fast.
  const groupBlocks = blocksNamed('group');
  let drawnCount = ungrouped.length;
  let overLimit = false;
  if (drawnCount > MAX_DRAWN_ITEMS) {
    const first = ungrouped[MAX_DRAWN_ITEMS].block.nameSpan;
    sink.error(first.from, first.to, `the scene draws more than ${MAX_DRAWN_ITEMS} items, the limit; this is item ${MAX_DRAWN_ITEMS + 1}`);
    overLimit = true;
  }
  for (const block of groupBlocks) {
    const idEntry = lastEntry(block, 'id');
    if (overLimit || !idEntry) continue;
    drawnCount += templatesByGroup.get(idEntry.numbers[0])?.length ?? 0;
    if (drawnCount > MAX_DRAWN_ITEMS) {
      sink.error(
        idEntry.span.from,
        idEntry.span.to,
        `this group would bring the scene to more than ${MAX_DRAWN_ITEMS} drawn items (group copies included), the limit`,
      );
      overLimit = true;
    }
  }
  if (overLimit) return { scene: null, diagnostics: [...sink.diagnostics].sort((a, b) => a.from - b.from) };

  const drawn: DrawnItem[] = ungrouped.map((template) => ({ template, worldFromObject: template.localFromObject }));
  const groupIds = new Set<number>();
  for (const block of groupBlocks) {
    const reader = new BlockReader('group', [block]);
    const idEntry = reader.entry('id');
    if (!idEntry) continue;
    const id = idEntry.numbers[0];
    groupIds.add(id);
    const templates = templatesByGroup.get(id);
    if (!templates) {
      sink.warning(idEntry.span.from, idEntry.span.to, `group id ${id} draws nothing: no item has group_id ${id}`);
      continue;
    }
    const worldFromGroup = placement(reader.vec3('coords'), reader.vec3('rot'), reader.number('size_mul'));
    for (const template of templates) {
      const worldFromObject = mat4.multiply(newMatrix(), worldFromGroup, template.localFromObject) as Float64Array;
      drawn.push({ template, worldFromObject });
    }
  }
  for (const [id, templates] of templatesByGroup) {
    if (groupIds.has(id)) continue;
    for (const template of templates) {
      const entry = template.reader.entry('group_id')!;
      sink.warning(entry.span.from, entry.span.to, `group_id ${id} names no group, so this item is not drawn`);
    }
  }

  const textures = attachTextures(drawn, options.textures, sink);
  const partners = pairPortals(drawn, sink);
  const items: SceneItem[] = drawn.map((item, index) =>
    buildItem(item, textures.indexOf.get(item.template) ?? -1, partners[index]),
  );
  warnOfDeepRayTrees(global, drawn, items, sink);

  const seed = randomRays > 0 ? contentSeed(ast) : 0;

  const diagnostics = [...sink.diagnostics].sort((a, b) => a.from - b.from);
  if (hasErrors(diagnostics)) return { scene: null, diagnostics };
  const scene: Scene = {
    width,
    height,
    supersample,
    randomRays,
    distscreen: global.number('distscreen'),
    maxBounces: global.number('max_reflect'),
    ambient,
    eye: { position: eyeReader.vec3('coords'), worldFromCamera: placement([0, 0, 0], eyeReader.vec3('rot')) },
    lights,
    items,
    textures: textures.list,
    seed,
  };
  return { scene, diagnostics };
}

/** True when the text holds nothing but white space and comments. */
function onlyCommentsAndSpace(source: string): boolean {
  for (let i = 0; i < source.length; i++) {
    const code = source.charCodeAt(i);
    if (code === 35 /* # */) {
      while (i < source.length && source.charCodeAt(i) !== 10) i++;
    } else if (!(code === 32 || code === 9 || code === 10 || code === 13 || code === 11 || code === 12)) {
      return false;
    }
  }
  return true;
}

/**
 * A ray that meets an item that both reflects and lets light through (partly opaque, textured,
 * or a portal) splits in two, so with such items a camera ray's tree may double at every bounce.
 * Past `MAX_TREE_RAYS` the tracer stops splitting; say so where the depth allows it.
 */
function warnOfDeepRayTrees(global: BlockReader, drawn: readonly DrawnItem[], items: readonly SceneItem[], sink: DiagnosticSink): void {
  const bounces = global.number('max_reflect');
  // A tree split at every one of its levels holds 2^(bounces + 1) − 2 secondary rays.
  if (2 ** (bounces + 1) - 2 <= MAX_TREE_RAYS) return;
  const splitting = items.findIndex(
    (item) => item.reflect > 0 && (item.opacity < 1 || item.texture >= 0 || item.shape === 'portal'),
  );
  if (splitting < 0) return;
  const itemSpan = drawn[splitting].template.block.nameSpan;
  const at = global.entry('max_reflect')?.span ?? itemSpan;
  sink.warning(
    at.from,
    at.to,
    `with max_reflect ${bounces}, rays that meet items which both reflect and let light through (the item at line ${sink.lineOf(itemSpan.from)}) ` +
      `can split into up to 2^${bounces} rays per pixel; the tracer stops each pixel's tree at ${MAX_TREE_RAYS} rays, so the deepest reflections there are left out`,
  );
}

function checkHighdef(
  global: BlockReader,
  supersample: number,
  randomRays: number,
  width: number,
  height: number,
  sink: DiagnosticSink,
): void {
  const entry = global.entry('highdef');
  const span = entry?.span ?? { from: 0, to: 0 };
  const at = (i: number) => entry?.valueSpans[i] ?? span;
  if (!(supersample > 0)) {
    sink.error(at(0).from, at(0).to, `highdef u must be greater than 0, got ${supersample}`);
    return;
  }
  // Pixels and samples must line up exactly: u is a whole number, or 1/u is.
  const whole = supersample >= 1 ? supersample : 1 / supersample;
  if (Math.abs(whole - Math.round(whole)) > 1e-9) {
    sink.error(
      at(0).from,
      at(0).to,
      supersample >= 1
        ? `highdef u above 1 must be a whole number (2, 3, …) so samples fill pixels evenly, got ${supersample}`
        : `highdef u below 1 must be 1/k (0.5, 0.25, …) so each sample fills whole pixels, got ${supersample}`,
    );
    return;
  }
  if (!Number.isInteger(randomRays) || randomRays < 0 || randomRays > MAX_RANDOM_RAYS) {
    sink.error(at(1).from, at(1).to, `highdef n (random rays per sample) must be a whole number from 0 to ${MAX_RANDOM_RAYS}, got ${randomRays}`);
  }
  const buffer = bufferSize({ width, height, supersample });
  if (buffer.width * buffer.height > MAX_TRACED_SAMPLES) {
    sink.error(
      at(0).from,
      at(0).to,
      `the image is traced at ${buffer.width}×${buffer.height} samples (width·u × height·u), more than the limit of ${MAX_TRACED_SAMPLES} (8192×8192)`,
    );
  }
}

interface AttachedTextures {
  readonly list: SceneTexture[];
  readonly indexOf: Map<ItemTemplate, number>;
}

function attachTextures(
  drawn: readonly DrawnItem[],
  loads: ReadonlyMap<string, TextureLoad> | undefined,
  sink: DiagnosticSink,
): AttachedTextures {
  const list: SceneTexture[] = [];
  const byPath = new Map<string, number>();
  const indexOf = new Map<ItemTemplate, number>();
  const reported = new Set<Entry>();
  for (const { template } of drawn) {
    const entry = template.reader.entry('tex');
    if (!entry || indexOf.has(template)) continue;
    const path = entry.text;
    let index = byPath.get(path);
    if (index === undefined) {
      const load = loads?.get(path);
      const problem =
        load === undefined
          ? 'it was not loaded'
          : 'error' in load
            ? load.error
            : load.width > MAX_TEXTURE_SIDE || load.height > MAX_TEXTURE_SIDE
              ? `it is ${load.width}×${load.height} texels, larger than the limit of ${MAX_TEXTURE_SIDE} on a side`
              : load.width < 1 || load.height < 1
                ? 'it has no texels'
                : null;
      if (problem !== null || load === undefined || 'error' in load) {
        if (!reported.has(entry)) {
          reported.add(entry);
          sink.warning(entry.valueSpans[0].from, entry.valueSpans[0].to, `tex: cannot use "${path}": ${problem}; the item keeps its colour`);
        }
        continue;
      }
      index = list.length;
      list.push({ path, image: load });
      byPath.set(path, index);
    }
    indexOf.set(template, index);
  }
  for (const { template } of drawn) {
    const reader = template.reader;
    const cut = reader.entry('tex_cut');
    const key = reader.entry('tex_color_cut');
    if (cut && cut.numbers[0] === 1 && !key && !reported.has(cut)) {
      reported.add(cut);
      sink.warning(cut.span.from, cut.span.to, 'tex_cut 1 needs tex_color_cut RRGGBB to say which colour to cut; it has no effect');
    }
    if ((cut || key) && !reader.has('tex') && !reported.has((cut ?? key)!)) {
      const entry = (cut ?? key)!;
      reported.add(entry);
      sink.warning(entry.span.from, entry.span.to, `${entry.key} has no effect on an item without tex`);
    }
  }
  return { list, indexOf };
}

/** Pairs drawn portals by `portal_id`; returns each drawn item's partner index (or -1). */
function pairPortals(drawn: readonly DrawnItem[], sink: DiagnosticSink): number[] {
  const partners = drawn.map(() => -1);
  const byId = new Map<number, number[]>();
  drawn.forEach(({ template }, index) => {
    const entry = template.reader.entry('portal_id');
    if (template.shape !== 'portal') {
      if (entry) sink.warning(entry.span.from, entry.span.to, `portal_id has no effect on a ${template.reader.entry('type')!.text}`);
      return;
    }
    if (!entry) {
      const typeEntry = template.reader.entry('type')!;
      sink.error(typeEntry.span.from, typeEntry.span.to, 'portal has no portal_id; give it and its partner the same portal_id');
      return;
    }
    const list = byId.get(entry.numbers[0]) ?? [];
    list.push(index);
    byId.set(entry.numbers[0], list);
  });
  const reported = new Set<Entry>();
  for (const [id, members] of byId) {
    if (members.length === 2) {
      partners[members[0]] = members[1];
      partners[members[1]] = members[0];
      continue;
    }
    for (const index of members) {
      const entry = drawn[index].template.reader.entry('portal_id')!;
      if (reported.has(entry)) continue;
      reported.add(entry);
      sink.error(
        entry.span.from,
        entry.span.to,
        members.length === 1
          ? `unpaired portal: no other portal has portal_id ${id}`
          : `portal_id ${id} is drawn ${members.length} times; portals pair up two by two`,
      );
    }
  }
  return partners;
}

function buildItem(drawnItem: DrawnItem, texture: number, portalPartner: number): SceneItem {
  const { reader, shape } = drawnItem.template;
  const worldFromObject = drawnItem.worldFromObject;
  const objectFromWorld = newMatrix();
  // Scale is never 0 (size_mul > 0) and rotations are orthonormal, so the inverse exists.
  mat4.invert(objectFromWorld, worldFromObject);
  const color = reader.colour('color');
  const color2: Rgb = reader.has('color2') ? reader.colour('color2') : [1 - color[0], 1 - color[1], 1 - color[2]];
  const cutsColour = reader.has('tex_cut') && reader.number('tex_cut') === 1 && reader.has('tex_color_cut');
  return {
    shape,
    worldFromObject,
    objectFromWorld,
    radius: reader.number('radius'),
    color,
    color2,
    reflect: reader.fraction('reflect'),
    opacity: reader.fraction('opacity'),
    brightness: reader.fraction('brightness'),
    intensity: reader.fraction('intensity'),
    limits: reader.numbers('limits'),
    checkerSize: reader.has('checkerboard') ? reader.number('checkerboard') : 0,
    texture,
    textureRepeat: reader.number('tex_rep') === 1,
    textureScale: reader.number('tex_coef'),
    colourKey: cutsColour ? (reader.numbers('tex_color_cut') as unknown as Rgb) : null,
    noise: {
      mode: reader.number('pnoise') as NoiseMode,
      frequency: reader.number('pnoise_freq'),
      octaves: reader.number('pnoise_octave'),
      persistence: reader.number('pnoise_pers'),
    },
    portalPartner,
  };
}
