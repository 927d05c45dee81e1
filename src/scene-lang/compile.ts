/**
 * The compiler: syntax tree → scene graph. It fills defaults from the key table, turns degrees and
 * percentages into transforms and fractions, expands groups into instances, pairs portals and
 * attaches loaded textures. Problems of meaning (an unpaired portal, a texture that cannot be
 * used) are diagnostics like any other; only an error stops the scene from being built.
 */

import { mat4 } from 'gl-matrix';
import { ParsedBlock, keyIdOf, lastEntry, type Block, type Entry, type SceneAst, type Span } from './ast.ts';
import { DiagnosticSink, hasErrors, type Diagnostic } from './diagnostics.ts';
import { colourByte, readColour } from './read-number.ts';
import { MAX_RANDOM_RAYS, MAX_SAMPLING_GRID, MAX_TREE_RAYS, SHAPE_TYPES, keySpec, type BlockName, type SamplingStrategy } from './keys.ts';
import {
  MAX_TEXTURE_SIDE,
  bufferSize,
  samplingGridSide,
  copySceneItemRows,
  MAX_MESH_TRIANGLES,
  newSceneItems,
  resizeSceneItems,
  type Light,
  type Rgb,
  type Scene,
  type SceneItems,
  type SceneMesh,
  type SceneTexture,
  type Texture,
  type TriangleMesh,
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

/** A problem in a mesh file: where in the file (line 0 for the file as a whole) and what. */
export interface MeshProblem {
  readonly line: number;
  readonly column: number;
  readonly message: string;
}

/**
 * What a host found when it tried to load a mesh: the file's mesh (null when it has no faces or
 * is past a limit) with the problems of its lines, `unlisted` more of them only counted; or why
 * the file could not be read at all.
 */
export type MeshLoad =
  | { readonly mesh: TriangleMesh | null; readonly problems: readonly MeshProblem[]; readonly unlisted: number }
  | { readonly error: string };

export interface CompileOptions {
  /** Textures by the path written in the scene (see `textureRequests`). Missing paths are reported. */
  readonly textures?: ReadonlyMap<string, TextureLoad>;
  /**
   * Meshes by the path written in the scene (see `meshRequests`). The compiler puts each mesh
   * object in the scene as it is, so a host that keeps its loads keeps the scene's meshes the
   * same objects from one build to the next (the tracer keeps a mesh's hierarchy by identity).
   */
  readonly meshes?: ReadonlyMap<string, MeshLoad>;
  /** Keeps each item block's work for the next compile of the same document (see `CompileCache`). */
  readonly cache?: CompileCache;
}

export interface CompileResult {
  /** The scene, or null when any error was found. */
  readonly scene: Scene | null;
  readonly diagnostics: Diagnostic[];
}

/** A file a scene names, for its host to load before compiling. */
export interface AssetRequest {
  readonly path: string;
  /** Where the path is written (the first time, if several items share it). */
  readonly span: Span;
}
export type TextureRequest = AssetRequest;
export type MeshRequest = AssetRequest;

/** The paths that item key `key` names in a scene, once each. */
function assetRequests(ast: SceneAst, key: 'tex' | 'mesh'): AssetRequest[] {
  const seen = new Map<string, AssetRequest>();
  for (const block of ast.blocks) {
    if (block.name !== 'item') continue;
    const entry = lastEntry(block, key);
    if (entry && !seen.has(entry.text)) seen.set(entry.text, { path: entry.text, span: entry.valueSpans[0] });
  }
  return [...seen.values()];
}

/** The texture paths a scene names, once each, so a host can load them before compiling. */
export function textureRequests(ast: SceneAst): TextureRequest[] {
  return assetRequests(ast, 'tex');
}

/** The mesh paths a scene names, once each, so a host can load them before compiling. */
export function meshRequests(ast: SceneAst): MeshRequest[] {
  return assetRequests(ast, 'mesh');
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

  /** A `choice` key's word (the parser accepts only the table's words), or the table's default. */
  word(key: string): string {
    return this.entry(key)?.text ?? keySpec(this.blockName, key)!.defaultText!;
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
    numbers = Object.freeze(spec?.kind === 'colour' ? colourChannels(readColour(text, 0, text.length)) : text.split(' ').map(Number));
    ofBlock.set(key, numbers);
  }
  return numbers;
}


/** A colour's three bytes, as the parser reads them (`colourByte`). */
const colourChannels = (rgb: number) => [colourByte(rgb, 0), colourByte(rgb, 1), colourByte(rgb, 2)];

/** `Translate(coords)·RotX·RotY·RotZ` into `out`: the transform of an item, a group or (without translation) the eye. */
function placement(out: Float64Array, coords: Vec3, rotDegrees: Vec3, scale = 1): Float64Array {
  const m = mat4.identity(out) as Float64Array;
  if (scale !== 1) mat4.scale(m, m, [scale, scale, scale]);
  mat4.translate(m, m, coords as [number, number, number]);
  mat4.rotateX(m, m, rotDegrees[0] * DEGREES);
  mat4.rotateY(m, m, rotDegrees[1] * DEGREES);
  mat4.rotateZ(m, m, rotDegrees[2] * DEGREES);
  return m;
}

/** The rotation `itemPlacement` made last, and the upper three rows of its matrix. */
const lastRotation = { degrees: [NaN, NaN, NaN] as number[], rows: new Float64Array(16) };

/**
 * An item's `Translate(coords)·RotX·RotY·RotZ·Scale(scale)`: `placement(out, coords, rotDegrees)`
 * (the same numbers) cheaper for items turned as the one before (most are not turned at all):
 * translation from the identity writes only the last column, and the rotations only the others,
 * so the rotated rows are kept. The item's `scale` comes last, about its own origin; at 1 it is
 * not applied at all, so an unscaled item's matrix is the same bits as before the key existed.
 */
function itemPlacement(out: Float64Array, coords: Vec3, rotDegrees: Vec3, scale: number): Float64Array {
  const last = lastRotation;
  if (!(Object.is(rotDegrees[0], last.degrees[0]) && Object.is(rotDegrees[1], last.degrees[1]) && Object.is(rotDegrees[2], last.degrees[2]))) {
    placement(last.rows, [0, 0, 0], rotDegrees);
    last.degrees = [rotDegrees[0], rotDegrees[1], rotDegrees[2]];
  }
  mat4.translate(out, mat4.identity(out), coords as [number, number, number]);
  for (let k = 0; k < 12; k++) out[k] = last.rows[k];
  if (scale !== 1) mat4.scale(out, out, [scale, scale, scale]);
  return out;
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

const PORTAL = SHAPE_TYPES.indexOf('portal');
const MESH = SHAPE_TYPES.indexOf('mesh');
const SHAPE_INDEX = new Map<string, number>(SHAPE_TYPES.map((name, index) => [name, index]));

/** Keys an item block gives whose entries later checks need (bits of `ItemTemplates.mentions`). */
const enum Mentions {
  GroupId = 1,
  Texture = 2,
  TextureCut = 4,
  TextureColourCut = 8,
  PortalId = 16,
  RefractIndex = 32,
  MeshPath = 64,
  Smooth = 128,
}

/**
 * The item blocks of one compile that have a type, in text order. What each block's keys give is
 * in a row: of the drawn items for an ungrouped item (its one copy), else of the grouped
 * templates, whose `worldFromObject` holds the item's local transform. The arrays hold room for
 * every block; `count` of them are used.
 */
interface ItemTemplates {
  readonly count: number;
  readonly blocks: readonly Block[];
  /** Index of the block in `ast.blocks`. */
  readonly blockIndex: Int32Array;
  /** `group_id`, or 0 without one (0 draws the item on its own). */
  readonly groupId: Float64Array;
  readonly portalId: Float64Array;
  readonly mentions: Uint8Array;
  readonly row: Int32Array;
}

/** A compile's templates with the rows they point into. */
interface CompiledItems {
  readonly templates: ItemTemplates;
  readonly items: SceneItems;
  readonly grouped: SceneItems;
}

/**
 * What a compile keeps for the next compile of the same document: each item block's template
 * (shape, transforms and every value read from its keys), found again by the `Block` object, which
 * the parser keeps for a block an edit did not touch. So after an edit of one block only that
 * block is read again. It holds the latest compile's work only: its items (which its scene holds
 * too) and its tree's item blocks. A block object must not change once parsed.
 */
export class CompileCache {
  private last: CompiledItems | null = null;
  /** The last compile's templates by block, built the first time a block is not where it was. */
  private byBlock: Map<Block, number> | null = null;
  private reusedByLast = 0;

  /** How many item blocks the latest compile took from the cache rather than read. */
  get reused(): number {
    return this.reusedByLast;
  }

  /** The last compile's templates and rows (for `compile`). */
  get previous(): CompiledItems | null {
    return this.last;
  }

  /** The index of `block` among the last compile's templates, or -1; `hint` is where it is likely. */
  find(block: Block, hint: number): number {
    const last = this.last;
    if (!last) return -1;
    const { blocks, count } = last.templates;
    if (hint < count && blocks[hint] === block) return hint;
    if (!this.byBlock) {
      this.byBlock = new Map();
      for (let t = 0; t < count; t++) this.byBlock.set(blocks[t], t);
    }
    return this.byBlock.get(block) ?? -1;
  }

  /** Keeps `compiled`, of which `reused` templates came from here, in place of the last compile's work (for `compile`). */
  remember(compiled: CompiledItems, reused: number): void {
    this.last = compiled;
    this.byBlock = null;
    this.reusedByLast = reused;
  }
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
  const sampling = global.word('sampling') as SamplingStrategy;
  checkHighdef(global, supersample, randomRays, sampling, width, height, sink);
  checkSampling(global, supersample, randomRays, sampling, sink);

  const ambientColour = global.colour('l_color');
  const ambientShare = global.fraction('l_intensity');
  const ambient: Rgb = [ambientColour[0] * ambientShare, ambientColour[1] * ambientShare, ambientColour[2] * ambientShare];

  const lights: Light[] = blocksNamed('light').map((block) => readLight(new BlockReader('light', [block]), sink));

  // Items: ungrouped ones are drawn as they are; grouped ones are templates.
  const cache = options.cache;
  const gathered = gatherTemplates(ast, cache, sink);
  const { templates, templatesByGroup, ungroupedCount } = gathered;
  const readerOf = (t: number) => new BlockReader('item', [templates.blocks[t]]);

  // Count before building: groups multiply, and a scene over the limit must fail fast.
  const groupBlocks: number[] = [];
  ast.blocks.forEach((block, index) => block.name === 'group' && groupBlocks.push(index));
  const groupReaders = groupBlocks.map((index) => new BlockReader('group', [ast.blocks[index]]));
  let drawnCount = ungroupedCount;
  let overLimit = false;
  if (drawnCount > MAX_DRAWN_ITEMS) {
    // The first ungrouped item past the limit.
    let t = -1;
    for (let ungrouped = 0; ungrouped <= MAX_DRAWN_ITEMS; ) if (templates.groupId[++t] === 0) ungrouped++;
    const first = templates.blocks[t].nameSpan;
    sink.error(first.from, first.to, `the scene draws more than ${MAX_DRAWN_ITEMS} items, the limit; this is item ${MAX_DRAWN_ITEMS + 1}`);
    overLimit = true;
  }
  for (const reader of groupReaders) {
    const idEntry = reader.entry('id');
    if (overLimit || !idEntry) continue;
    drawnCount += templatesByGroup.get(reader.number('id'))?.length ?? 0;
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

  // The ungrouped items' rows are their drawn copies; the groups' copies follow them.
  const { grouped } = gathered;
  const items = drawnCount === gathered.ungrouped.count ? gathered.ungrouped : resizeSceneItems(gathered.ungrouped, drawnCount);
  const templateOfRow = new Int32Array(drawnCount);
  for (let t = 0; t < templates.count; t++) {
    if (templates.groupId[t] !== 0) continue;
    const row = templates.row[t];
    items.sourceBlock[row] = templates.blockIndex[t];
    items.groupBlock[row] = -1;
    templateOfRow[row] = t;
  }

  // One copy of each template per group drawing it.
  let nextRow = ungroupedCount;
  const groupIds = new Set<number>();
  groupReaders.forEach((reader, g) => {
    const idEntry = reader.entry('id');
    if (!idEntry) return;
    const id = reader.number('id');
    groupIds.add(id);
    const members = templatesByGroup.get(id);
    if (!members) {
      sink.warning(idEntry.span.from, idEntry.span.to, `group id ${id} draws nothing: no item has group_id ${id}`);
      return;
    }
    const worldFromGroup = placement(new Float64Array(16), reader.vec3('coords'), reader.vec3('rot'), reader.number('size_mul'));
    for (const t of members) {
      const row = nextRow++;
      const templateRow = templates.row[t];
      copyItemKeys(grouped, templateRow, items, row);
      copyMatrix(grouped.worldFromObject, templateRow, localFromObject, 0);
      mat4.multiply(worldFromObject, worldFromGroup, localFromObject);
      copyMatrix(worldFromObject, 0, items.worldFromObject, row);
      invertInto(items.objectFromWorld, row, worldFromObject);
      items.sourceBlock[row] = templates.blockIndex[t];
      items.groupBlock[row] = groupBlocks[g];
      templateOfRow[row] = t;
    }
  });
  for (const [id, members] of templatesByGroup) {
    if (groupIds.has(id)) continue;
    for (const t of members) {
      const entry = readerOf(t).entry('group_id')!;
      sink.warning(entry.span.from, entry.span.to, `group_id ${id} names no group, so this item is not drawn`);
    }
  }
  cache?.remember({ templates, items, grouped }, gathered.reused);

  const textures = attachTextures(templates, templateOfRow, readerOf, options.textures, sink);
  for (let row = 0; row < drawnCount; row++) items.texture[row] = textures.indexOf[templateOfRow[row]];
  const meshes = attachMeshes(items, templates, templateOfRow, readerOf, options.meshes, sink);
  pairPortals(items, templates, templateOfRow, readerOf, sink);
  warnOfIdleRefraction(items, templates, templateOfRow, readerOf, sink);
  warnOfDeepRayTrees(global, ast, items, sink);

  // Random rays, random sample placement and the sample points on soft lights read the seed;
  // other scenes skip its hashing.
  const seed =
    randomRays > 0 || RANDOM_STRATEGIES.has(sampling) || lights.some((light) => light.size > 0) ? contentSeed(ast) : 0;

  const diagnostics = [...sink.diagnostics].sort((a, b) => a.from - b.from);
  if (hasErrors(diagnostics)) return { scene: null, diagnostics };
  const scene: Scene = {
    width,
    height,
    supersample,
    randomRays,
    sampling,
    samplingThreshold: global.number('sampling_threshold'),
    distscreen: global.number('distscreen'),
    maxBounces: global.number('max_reflect'),
    ambient,
    eye: { position: eyeReader.vec3('coords'), worldFromCamera: placement(new Float64Array(16), [0, 0, 0], eyeReader.vec3('rot')) },
    lights,
    items,
    textures: textures.list,
    meshes,
    seed,
  };
  return { scene, diagnostics };
}

/** Scratch matrices of the item transforms, written and copied out for every item. */
const localFromObject = new Float64Array(16);
const worldFromObject = new Float64Array(16);
const inverse = new Float64Array(16);

/** Copies 4×4 matrix `from` of `source` to matrix `to` of `target` (16 numbers each). */
function copyMatrix(source: Float64Array, from: number, target: Float64Array, to: number): void {
  for (let k = 0; k < 16; k++) target[to * 16 + k] = source[from * 16 + k];
}

/** Writes the inverse of `m` as matrix `row` of `target`. */
function invertInto(target: Float64Array, row: number, m: Float64Array): void {
  // Scale is never 0 (size_mul > 0) and rotations are orthonormal, so the inverse exists; were it
  // ever not to, the item keeps a zero matrix rather than its neighbour's.
  if (mat4.invert(inverse, m) === null) inverse.fill(0);
  copyMatrix(inverse, 0, target, row);
}

interface GatheredTemplates {
  readonly templates: ItemTemplates;
  /** The ungrouped items' rows, in text order (room for as many as the scene may draw). */
  readonly ungrouped: SceneItems;
  /** The grouped templates' rows (`worldFromObject` holding the local transform). */
  readonly grouped: SceneItems;
  /** Templates by group id, ids in the order they first appear. */
  readonly templatesByGroup: Map<number, number[]>;
  readonly ungroupedCount: number;
  /** How many templates were copied from the cache. */
  readonly reused: number;
}

/**
 * Reads every item block into its template and row, or copies both from the cache where the
 * block is unchanged. Warns of `group_id 0`.
 */
function gatherTemplates(ast: SceneAst, cache: CompileCache | undefined, sink: DiagnosticSink): GatheredTemplates {
  let capacity = 0;
  for (const block of ast.blocks) if (block.name === 'item') capacity++;
  const blocks: Block[] = [];
  const blockIndex = new Int32Array(capacity);
  const groupId = new Float64Array(capacity);
  const portalId = new Float64Array(capacity);
  const mentions = new Uint8Array(capacity);
  const row = new Int32Array(capacity);
  // Past the limit the scene fails, so no room is made for more.
  const ungrouped = newSceneItems(Math.min(capacity, MAX_DRAWN_ITEMS));
  let grouped = newSceneItems(0);
  const previous = cache?.previous;
  const templatesByGroup = new Map<number, number[]>();
  let ungroupedCount = 0;
  let groupedCount = 0;
  let hint = 0;
  let reused = 0;
  /** Rows [from, from + count) of the last compile's items, to be copied to rows [to, to + count). */
  let run = { from: 0, to: 0, count: 0 };
  for (let index = 0; index < ast.blocks.length; index++) {
    const block = ast.blocks[index];
    if (block.name !== 'item') continue;
    const t = blocks.length;
    const found = cache ? cache.find(block, hint) : -1;
    let reader: BlockReader | null = null;
    if (found >= 0) {
      hint = found + 1;
      reused++;
      groupId[t] = previous!.templates.groupId[found];
      portalId[t] = previous!.templates.portalId[found];
      mentions[t] = previous!.templates.mentions[found];
    } else {
      reader = new BlockReader('item', [block]);
      if (!reader.has('type')) continue; // reported by the parser
      const hasGroupId = reader.has('group_id');
      const hasPortalId = reader.has('portal_id');
      groupId[t] = hasGroupId ? reader.number('group_id') : 0;
      portalId[t] = hasPortalId ? reader.number('portal_id') : 0;
      mentions[t] =
        (hasGroupId ? Mentions.GroupId : 0) |
        (reader.has('tex') ? Mentions.Texture : 0) |
        (reader.has('tex_cut') ? Mentions.TextureCut : 0) |
        (reader.has('tex_color_cut') ? Mentions.TextureColourCut : 0) |
        (hasPortalId ? Mentions.PortalId : 0) |
        (reader.has('refract_index') ? Mentions.RefractIndex : 0) |
        (reader.has('mesh') ? Mentions.MeshPath : 0) |
        (reader.has('smooth') ? Mentions.Smooth : 0);
    }
    blocks.push(block);
    blockIndex[t] = index;
    const id = groupId[t];
    if (id === 0 && mentions[t] & Mentions.GroupId) {
      const entry = (reader ?? new BlockReader('item', [block])).entry('group_id')!;
      sink.warning(entry.span.from, entry.span.to, 'group_id 0 means no group: the item is drawn on its own');
    }
    let target: SceneItems;
    if (id !== 0) {
      row[t] = groupedCount++;
      if (groupedCount > grouped.count) grouped = resizeSceneItems(grouped, Math.max(16, grouped.count * 2));
      target = grouped;
      const members = templatesByGroup.get(id);
      if (members) members.push(t);
      else templatesByGroup.set(id, [t]);
    } else {
      row[t] = ungroupedCount++;
      if (row[t] >= ungrouped.count) continue;
      target = ungrouped;
    }
    const ownCopy = id === 0;
    if (found >= 0 && ownCopy) {
      // Unchanged ungrouped items come in runs of rows, copied column by column at once.
      const sourceRow = previous!.templates.row[found];
      if (run.count > 0 && sourceRow === run.from + run.count && row[t] === run.to + run.count) {
        run.count++;
      } else {
        copySceneItemRows(previous!.items, run.from, ungrouped, run.to, run.count);
        run = { from: sourceRow, to: row[t], count: 1 };
      }
    } else if (found >= 0) {
      const source = previous!.grouped;
      const sourceRow = previous!.templates.row[found];
      copyItemKeys(source, sourceRow, target, row[t]);
      copyMatrix(source.worldFromObject, sourceRow, target.worldFromObject, row[t]);
    } else {
      // The parser accepts only the table's choices for `type`.
      const absent = keyless();
      readItemKeys(reader!, SHAPE_INDEX.get(reader!.entry('type')!.text)!, mentions[t], absent.row, target, row[t]);
      const coords = reader!.has('coords') ? reader!.vec3('coords') : absent.coords;
      const rot = reader!.has('rot') ? reader!.vec3('rot') : absent.rot;
      itemPlacement(localFromObject, coords, rot, reader!.has('scale') ? reader!.number('scale') : 1);
      copyMatrix(localFromObject, 0, target.worldFromObject, row[t]);
      if (ownCopy) invertInto(target.objectFromWorld, row[t], localFromObject);
    }
  }
  copySceneItemRows(previous?.items ?? ungrouped, run.from, ungrouped, run.to, run.count);
  const templates: ItemTemplates = { count: blocks.length, blocks, blockIndex, groupId, portalId, mentions, row };
  const ungroupedRows = ungroupedCount === ungrouped.count ? ungrouped : resizeSceneItems(ungrouped, Math.min(ungroupedCount, MAX_DRAWN_ITEMS));
  return { templates, ungrouped: ungroupedRows, grouped, templatesByGroup, ungroupedCount, reused };
}

/**
 * What an item block without keys (but its type) gives, read once through the key table: an
 * absent key is copied from here, which is cheaper than asking the table for it again.
 */
let keylessItem: { readonly row: SceneItems; readonly coords: Vec3; readonly rot: Vec3 } | null = null;

function keyless(): NonNullable<typeof keylessItem> {
  if (!keylessItem) {
    const reader = new BlockReader('item', []);
    const row = newSceneItems(1);
    readItemKeys(reader, 0, 0, null, row, 0);
    keylessItem = { row, coords: reader.vec3('coords'), rot: reader.vec3('rot') };
  }
  return keylessItem;
}

/** Whether the block gives `key`, or the table's default is to be read (no `absent` row). */
function given(reader: BlockReader, absent: SceneItems | null, key: string): boolean {
  return absent === null || reader.has(key);
}

/**
 * Writes what an item's keys give (all but its transforms, texture, partner and origin) as row
 * `row` of `target`; keys the block does not give are copied from row 0 of `absent` (or, when it
 * is null, read from the table's defaults).
 */
function readItemKeys(reader: BlockReader, shape: number, mentions: number, absent: SceneItems | null, target: SceneItems, row: number): void {
  target.shape[row] = shape;
  target.radius[row] = given(reader, absent, 'radius') ? reader.number('radius') : absent!.radius[0];
  const color = given(reader, absent, 'color') ? reader.colour('color') : absent!.color;
  const color2: ArrayLike<number> = reader.has('color2') ? reader.colour('color2') : [1 - color[0], 1 - color[1], 1 - color[2]];
  const cutsColour = mentions & Mentions.TextureCut && reader.number('tex_cut') === 1 && mentions & Mentions.TextureColourCut;
  const colourKey = cutsColour ? reader.numbers('tex_color_cut') : null;
  for (let k = 0; k < 3; k++) {
    target.color[row * 3 + k] = color[k];
    target.color2[row * 3 + k] = color2[k];
    target.colourKey[row * 3 + k] = colourKey ? colourKey[k] : 0;
  }
  target.hasColourKey[row] = colourKey ? 1 : 0;
  target.reflect[row] = given(reader, absent, 'reflect') ? reader.fraction('reflect') : absent!.reflect[0];
  target.opacity[row] = given(reader, absent, 'opacity') ? reader.fraction('opacity') : absent!.opacity[0];
  target.brightness[row] = given(reader, absent, 'brightness') ? reader.fraction('brightness') : absent!.brightness[0];
  target.intensity[row] = given(reader, absent, 'intensity') ? reader.fraction('intensity') : absent!.intensity[0];
  target.refractIndex[row] = mentions & Mentions.RefractIndex ? reader.number('refract_index') : 0;
  const limits = given(reader, absent, 'limits') ? reader.numbers('limits') : absent!.limits;
  for (let k = 0; k < 6; k++) target.limits[row * 6 + k] = limits[k];
  target.checkerSize[row] = reader.has('checkerboard') ? reader.number('checkerboard') : 0;
  target.textureRepeat[row] = given(reader, absent, 'tex_rep') ? (reader.number('tex_rep') === 1 ? 1 : 0) : absent!.textureRepeat[0];
  target.textureScale[row] = given(reader, absent, 'tex_coef') ? reader.number('tex_coef') : absent!.textureScale[0];
  target.noiseMode[row] = given(reader, absent, 'pnoise') ? reader.number('pnoise') : absent!.noiseMode[0];
  target.noiseFrequency[row] = given(reader, absent, 'pnoise_freq') ? reader.number('pnoise_freq') : absent!.noiseFrequency[0];
  target.noiseOctaves[row] = given(reader, absent, 'pnoise_octave') ? reader.number('pnoise_octave') : absent!.noiseOctaves[0];
  target.noisePersistence[row] = given(reader, absent, 'pnoise_pers') ? reader.number('pnoise_pers') : absent!.noisePersistence[0];
  // Only a mesh has vertex normals to interpolate (on another shape the key is warned of and has no effect).
  target.smooth[row] = shape === MESH && (given(reader, absent, 'smooth') ? reader.number('smooth') === 1 : absent!.smooth[0] === 1) ? 1 : 0;
}

/** Copies what `readItemKeys` writes from row `from` of `source` to row `to` of `target`. */
function copyItemKeys(source: SceneItems, from: number, target: SceneItems, to: number): void {
  target.shape[to] = source.shape[from];
  target.radius[to] = source.radius[from];
  for (let k = 0; k < 3; k++) {
    target.color[to * 3 + k] = source.color[from * 3 + k];
    target.color2[to * 3 + k] = source.color2[from * 3 + k];
    target.colourKey[to * 3 + k] = source.colourKey[from * 3 + k];
  }
  target.hasColourKey[to] = source.hasColourKey[from];
  target.reflect[to] = source.reflect[from];
  target.opacity[to] = source.opacity[from];
  target.brightness[to] = source.brightness[from];
  target.intensity[to] = source.intensity[from];
  target.refractIndex[to] = source.refractIndex[from];
  for (let k = 0; k < 6; k++) target.limits[to * 6 + k] = source.limits[from * 6 + k];
  target.checkerSize[to] = source.checkerSize[from];
  target.textureRepeat[to] = source.textureRepeat[from];
  target.textureScale[to] = source.textureScale[from];
  target.noiseMode[to] = source.noiseMode[from];
  target.noiseFrequency[to] = source.noiseFrequency[from];
  target.noiseOctaves[to] = source.noiseOctaves[from];
  target.noisePersistence[to] = source.noisePersistence[from];
  target.smooth[to] = source.smooth[from];
}

/** A light block's keys; warns of `samples` on a point light, where every sample is the same ray. */
function readLight(reader: BlockReader, sink: DiagnosticSink): Light {
  const size = reader.number('size');
  const samples = reader.number('samples');
  const samplesEntry = reader.entry('samples');
  if (size === 0 && samples > 1 && samplesEntry) {
    sink.warning(
      samplesEntry.span.from,
      samplesEntry.span.to,
      `samples ${samples} has no effect on a point light: every shadow ray would go to the same point; give the light a size (its diameter) for soft shadows`,
    );
  }
  return { position: reader.vec3('coords'), color: reader.colour('color'), size, samples: size > 0 ? samples : 1 };
}

/**
 * Warns where `refract_index` cannot bend anything: on an opaque item (opacity 100 and no
 * texture, whose texels might let light through) and on a portal, whose rays go out of its partner.
 * Each template once, where it is first drawn.
 */
function warnOfIdleRefraction(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  sink: DiagnosticSink,
): void {
  const seen = new Uint8Array(templates.count);
  for (let row = 0; row < items.count; row++) {
    const t = templateOfRow[row];
    if (!(templates.mentions[t] & Mentions.RefractIndex) || seen[t]) continue;
    seen[t] = 1;
    const why =
      items.shape[row] === PORTAL
        ? 'a portal: rays through it go out of its partner, unbent'
        : items.opacity[row] >= 1 && items.texture[row] < 0
          ? 'an opaque item (opacity 100): no light goes through it to bend; give it an opacity below 100'
          : null;
    if (why === null) continue;
    const entry = readerOf(t).entry('refract_index')!;
    sink.warning(entry.span.from, entry.span.to, `refract_index has no effect on ${why}`);
  }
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
function warnOfDeepRayTrees(global: BlockReader, ast: SceneAst, items: SceneItems, sink: DiagnosticSink): void {
  const bounces = global.number('max_reflect');
  // A tree split at every one of its levels holds 2^(bounces + 1) − 2 secondary rays.
  if (2 ** (bounces + 1) - 2 <= MAX_TREE_RAYS) return;
  let splitting = 0;
  // A refracting item splits what it lets through into a bent ray and a Fresnel reflection.
  const splits = (i: number) =>
    (items.reflect[i] > 0 || items.refractIndex[i] > 0) && (items.opacity[i] < 1 || items.texture[i] >= 0 || items.shape[i] === PORTAL);
  while (splitting < items.count && !splits(splitting)) splitting++;
  if (splitting === items.count) return;
  const itemSpan = ast.blocks[items.sourceBlock[splitting]].nameSpan;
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
  sampling: SamplingStrategy,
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
  const buffer = bufferSize({ width, height, supersample, sampling });
  if (buffer.width * buffer.height > MAX_TRACED_SAMPLES) {
    sink.error(
      at(0).from,
      at(0).to,
      `the image is traced at ${buffer.width}×${buffer.height} samples (width·u × height·u), more than the limit of ${MAX_TRACED_SAMPLES} (8192×8192)`,
    );
  }
}

/** The strategies whose rays are placed at random, and so need the scene's seed. */
const RANDOM_STRATEGIES: ReadonlySet<SamplingStrategy> = new Set(['random', 'jittered', 'adaptive']);

/**
 * Checks what `sampling` makes of `highdef` (u and n are valid numbers by now, or already
 * reported): k×k rays per pixel are capped, n and u are said to have no effect where they have
 * none, and so is a threshold without adaptive sampling.
 */
function checkSampling(global: BlockReader, supersample: number, randomRays: number, sampling: SamplingStrategy, sink: DiagnosticSink): void {
  const samplingEntry = global.entry('sampling');
  const highdef = global.entry('highdef');
  const threshold = global.entry('sampling_threshold');
  if (threshold && sampling !== 'adaptive') {
    sink.warning(threshold.span.from, threshold.span.to, `sampling_threshold has no effect with sampling ${sampling}: only sampling adaptive refines pixels`);
  }
  if (sampling === 'corner' || !(supersample > 0)) return;
  const k = samplingGridSide(supersample);
  if (highdef && randomRays > 0) {
    const at = highdef.valueSpans[1];
    sink.warning(at.from, at.to, `highdef n (random rays per sample) has no effect with sampling ${sampling}: it applies to sampling corner only`);
  }
  if (sampling !== 'middle' && k > MAX_SAMPLING_GRID) {
    const at = highdef!.valueSpans[0];
    sink.error(
      at.from,
      at.to,
      `with sampling ${sampling}, highdef u is k for k×k rays per pixel and may be at most ${MAX_SAMPLING_GRID} (${MAX_SAMPLING_GRID ** 2} rays), got ${supersample}`,
    );
  }
  if (sampling === 'middle' && highdef && supersample > 1) {
    const at = highdef.valueSpans[0];
    sink.warning(at.from, at.to, `highdef u above 1 has no effect with sampling middle: it traces one ray through each pixel's centre`);
  }
  if (sampling === 'adaptive' && k < 2 && samplingEntry) {
    sink.warning(
      samplingEntry.valueSpans[0].from,
      samplingEntry.valueSpans[0].to,
      `sampling adaptive refines pixels with k×k jittered rays for highdef k; with highdef ${supersample} nothing is refined (give highdef 2 or more)`,
    );
  }
}

interface AttachedTextures {
  readonly list: SceneTexture[];
  /** Per template, its index in `list`, or -1. */
  readonly indexOf: Int32Array;
}

/** Gives each textured template its texture, in drawn order; warns of textures that cannot be used and of cut keys without effect. */
function attachTextures(
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  loads: ReadonlyMap<string, TextureLoad> | undefined,
  sink: DiagnosticSink,
): AttachedTextures {
  const list: SceneTexture[] = [];
  const byPath = new Map<string, number>();
  const indexOf = new Int32Array(templates.count).fill(-1);
  const reported = new Set<Entry>();
  // Each template is looked at once, where it is first drawn: its later copies would repeat it.
  const seen = new Uint8Array(templates.count);
  for (const t of templateOfRow) {
    if (!(templates.mentions[t] & Mentions.Texture) || seen[t]) continue;
    seen[t] = 1;
    const entry = readerOf(t).entry('tex')!;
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
    indexOf[t] = index;
  }
  seen.fill(0);
  for (const t of templateOfRow) {
    if (!(templates.mentions[t] & (Mentions.TextureCut | Mentions.TextureColourCut)) || seen[t]) continue;
    seen[t] = 1;
    const reader = readerOf(t);
    const cut = reader.entry('tex_cut');
    const key = reader.entry('tex_color_cut');
    if (cut && reader.number('tex_cut') === 1 && !key && !reported.has(cut)) {
      reported.add(cut);
      sink.warning(cut.span.from, cut.span.to, 'tex_cut 1 needs tex_color_cut RRGGBB to say which colour to cut; it has no effect');
    }
    if ((cut || key) && !(templates.mentions[t] & Mentions.Texture) && !reported.has((cut ?? key)!)) {
      const entry = (cut ?? key)!;
      reported.add(entry);
      sink.warning(entry.span.from, entry.span.to, `${entry.key} has no effect on an item without tex`);
    }
  }
  return { list, indexOf };
}

/**
 * Gives each mesh item its mesh in `items.mesh` (−1 where it has none: such an item draws
 * nothing) and returns the scene's meshes, each once, in drawn order. A mesh item without `mesh`
 * is an error; a file's problems are warnings on the `mesh` entry that first loads it, with the
 * file's own line and column; `mesh` and `smooth` on another shape, and `radius` on a mesh, are
 * warnings (no effect).
 */
function attachMeshes(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  loads: ReadonlyMap<string, MeshLoad> | undefined,
  sink: DiagnosticSink,
): SceneMesh[] {
  const list: SceneMesh[] = [];
  const byPath = new Map<string, number>();
  /** Triangles of the meshes listed so far, each mesh once: held to MAX_MESH_TRIANGLES for the scene. */
  let sceneTriangles = 0;
  const indexOf = new Int32Array(templates.count).fill(-1);
  // Each template is looked at once, where it is first drawn; its later copies take its index.
  const seen = new Uint8Array(templates.count);
  for (let row = 0; row < items.count; row++) {
    const t = templateOfRow[row];
    if (seen[t]) {
      items.mesh[row] = indexOf[t];
      continue;
    }
    seen[t] = 1;
    items.mesh[row] = -1;
    if (items.shape[row] !== MESH) {
      if (templates.mentions[t] & (Mentions.MeshPath | Mentions.Smooth)) {
        const reader = readerOf(t);
        for (const key of ['mesh', 'smooth']) {
          const entry = reader.entry(key);
          if (entry) sink.warning(entry.span.from, entry.span.to, `${key} has no effect on a ${SHAPE_TYPES[items.shape[row]]}; it is for type mesh`);
        }
      }
      continue;
    }
    const reader = readerOf(t);
    const radius = reader.entry('radius');
    if (radius) sink.warning(radius.span.from, radius.span.to, 'radius has no effect on a mesh, which is drawn in its file\'s units; use scale to size it');
    const entry = reader.entry('mesh');
    if (!entry) {
      const typeEntry = reader.entry('type')!;
      sink.error(typeEntry.span.from, typeEntry.span.to, 'a mesh item needs mesh PATH: the Wavefront OBJ file of its triangles');
      continue;
    }
    const path = entry.text;
    const at = entry.valueSpans[0];
    let index = byPath.get(path);
    if (index === undefined) {
      const load = loads?.get(path);
      if (load === undefined || 'error' in load) {
        sink.warning(at.from, at.to, `mesh: cannot use "${path}": ${load?.error ?? 'it was not loaded'}; the item is not drawn`);
        byPath.set(path, -1);
        continue;
      }
      // Said once, on the entry that loads the file: the file's own line and column, then what.
      load.problems.forEach((problem, i) => {
        const place = problem.line > 0 ? `${path}:${problem.line}:${problem.column}` : path;
        // A file without a mesh ends with the problem that decided it.
        const last = !load.mesh && i === load.problems.length - 1;
        sink.warning(at.from, at.to, `mesh: ${place}: ${problem.message}${last ? '; the item is not drawn' : ''}`);
      });
      if (load.unlisted > 0) {
        sink.warning(at.from, at.to, `mesh: ${path}: ${load.unlisted} more problem${load.unlisted === 1 ? '' : 's'} like these are not listed`);
      }
      index = -1;
      if (load.mesh) {
        const triangles = load.mesh.triangles.length / 3;
        if (sceneTriangles + triangles > MAX_MESH_TRIANGLES) {
          sink.error(at.from, at.to,
            `mesh: with "${path}" (${triangles} triangles) the scene's meshes would hold ${sceneTriangles + triangles} triangles, ` +
              `more than the limit of ${MAX_MESH_TRIANGLES} for one scene (every worker holds them all); draw fewer or smaller meshes`);
        } else {
          sceneTriangles += triangles;
          index = list.push({ path, mesh: load.mesh }) - 1;
        }
      }
      byPath.set(path, index);
    }
    indexOf[t] = index;
    items.mesh[row] = index;
  }
  return list;
}

/** Pairs drawn portals by `portal_id` into `items.portalPartner` (-1 for none). */
function pairPortals(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  sink: DiagnosticSink,
): void {
  items.portalPartner.fill(-1);
  const byId = new Map<number, number[]>();
  for (let row = 0; row < items.count; row++) {
    const t = templateOfRow[row];
    const hasPortalId = (templates.mentions[t] & Mentions.PortalId) !== 0;
    if (items.shape[row] !== PORTAL) {
      if (hasPortalId) {
        const entry = readerOf(t).entry('portal_id')!;
        sink.warning(entry.span.from, entry.span.to, `portal_id has no effect on a ${SHAPE_TYPES[items.shape[row]]}`);
      }
      continue;
    }
    if (!hasPortalId) {
      const typeEntry = readerOf(t).entry('type')!;
      sink.error(typeEntry.span.from, typeEntry.span.to, 'portal has no portal_id; give it and its partner the same portal_id');
      continue;
    }
    const id = templates.portalId[t];
    const members = byId.get(id);
    if (members) members.push(row);
    else byId.set(id, [row]);
  }
  const reported = new Set<Entry>();
  for (const [id, members] of byId) {
    if (members.length === 2) {
      items.portalPartner[members[0]] = members[1];
      items.portalPartner[members[1]] = members[0];
      continue;
    }
    for (const row of members) {
      const entry = readerOf(templateOfRow[row]).entry('portal_id')!;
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
}
