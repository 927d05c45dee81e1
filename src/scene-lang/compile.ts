/**
 * The compiler: syntax tree → scene graph. It fills defaults from the key table, turns degrees and
 * percentages into transforms and fractions, expands groups into instances, pairs portals and
 * attaches loaded textures. Problems of meaning (an unpaired portal, a texture that cannot be
 * used) are diagnostics like any other; only an error stops the scene from being built.
 *
 * Its parts, each in a file of its own: `block-reader.ts` reads a block's keys with the table's
 * defaults, `item-keys.ts` turns an item block into a row of the item columns, `placement.ts`
 * makes the transforms, `item-templates.ts` gathers the item blocks (and `CompileCache` keeps them
 * for the next compile), `asset-loads.ts` names the files to load and attaches what was loaded, and
 * `compile-checks.ts` holds the checks that change nothing in the scene.
 */

import { mat4 } from 'gl-matrix';
import type { Block, Entry, SceneAst } from './ast.ts';
import { DiagnosticSink, hasErrors, type Diagnostic } from './diagnostics.ts';
import { SHAPE_TYPES, type BlockName, type IntegratorName, type SamplingStrategy } from './keys.ts';
import { resizeSceneItems, type Light, type Rgb, type Scene, type SceneItems } from './scene-graph.ts';
import { BlockReader } from './block-reader.ts';
import { copyMatrix, invertInto, placement } from './placement.ts';
import { Mentions, PORTAL, copyItemKeys } from './item-keys.ts';
import { MAX_DRAWN_ITEMS, gatherTemplates, type CompileCache, type ItemTemplates } from './item-templates.ts';
import { attachMeshes, attachTextures, type MeshLoad, type TextureLoad } from './asset-loads.ts';
import { checkHighdef, checkSampling, warnOfDeepRayTrees, warnOfIdleRefraction } from './compile-checks.ts';
import { warnOfIntegratorKeys } from './integrator-checks.ts';

/** What a host gives `compile` besides the tree: the files it loaded, and a cache. */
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

/** What `compile` returns: the scene (null on any error) and every diagnostic, in text order. */
export interface CompileResult {
  /** The scene, or null when any error was found. */
  readonly scene: Scene | null;
  readonly diagnostics: Diagnostic[];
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

/** The strategies whose rays are placed at random, and so need the scene's seed. */
const RANDOM_STRATEGIES: ReadonlySet<SamplingStrategy> = new Set(['random', 'jittered', 'adaptive']);

/** Compiles a parsed scene. Never throws on user input. */
export function compile(ast: SceneAst, source: string, options: CompileOptions = {}): CompileResult {
  const sink = new DiagnosticSink(source);
  if (ast.blocks.length === 0 && onlyCommentsAndSpace(source)) {
    // An empty file would render a black 640×480 image: almost surely the wrong file.
    sink.error(0, 0, 'the scene is empty: it has no blocks, so there is nothing to draw (start with item { … })');
    return { scene: null, diagnostics: sink.diagnostics };
  }
  // Each kind's blocks in text order, in one pass (the item blocks are gathered by gatherTemplates).
  const byName: Record<Exclude<BlockName, 'item'>, Block[]> = { global: [], eye: [], light: [], group: [] };
  const groupBlocks: number[] = [];
  for (let index = 0; index < ast.blocks.length; index++) {
    const block = ast.blocks[index];
    if (block.name === 'item') continue;
    byName[block.name].push(block);
    if (block.name === 'group') groupBlocks.push(index);
  }
  const blocksNamed = (name: Exclude<BlockName, 'item'>) => byName[name];

  // Global settings and the eye: later blocks override keys of earlier ones.
  const global = new BlockReader('global', blocksNamed('global'));
  const eyeReader = new BlockReader('eye', blocksNamed('eye'));
  const width = global.number('width');
  const height = global.number('height');
  const [supersample, randomRays = 0] = global.numbers('highdef');
  const sampling = global.word('sampling') as SamplingStrategy;
  const integrator = global.word('integrator') as IntegratorName;
  checkHighdef(global, supersample, randomRays, sampling, integrator, width, height, sink);
  // A path traced scene ignores the sampling keys, and warnOfIntegratorKeys says so, once per key.
  if (integrator === 'whitted') checkSampling(global, supersample, randomRays, sampling, sink);
  warnOfIntegratorKeys(ast, integrator, sink);

  const ambientColour = global.colour('l_color');
  const ambientShare = global.fraction('l_intensity');
  const ambient: Rgb = [ambientColour[0] * ambientShare, ambientColour[1] * ambientShare, ambientColour[2] * ambientShare];

  const lights: Light[] = blocksNamed('light').map((block) => readLight(new BlockReader('light', [block]), sink));
  const distscreen = global.number('distscreen');

  // Items: ungrouped ones are drawn as they are; grouped ones are templates.
  const cache = options.cache;
  const gathered = gatherTemplates(ast, cache, sink);
  const { templates, templatesByGroup, ungroupedCount } = gathered;
  const readerOf = (t: number) => new BlockReader('item', [templates.blocks[t]]);

  // Count before building: groups multiply, and a scene over the limit must fail fast.
  const groupReaders = byName.group.map((block) => new BlockReader('group', [block]));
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
  if (textures.list.length === 0) items.texture.fill(-1);
  else for (let row = 0; row < drawnCount; row++) items.texture[row] = textures.indexOf[templateOfRow[row]];
  const meshes = attachMeshes(items, templates, templateOfRow, readerOf, options.meshes, sink);
  pairPortals(items, templates, templateOfRow, readerOf, sink);
  warnOfIdleRefraction(items, templates, templateOfRow, readerOf, sink);
  // max_reflect does not bound a path (bounces does).
  if (integrator === 'whitted') warnOfDeepRayTrees(global, ast, items, sink);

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
    distscreen,
    maxBounces: global.number('max_reflect'),
    integrator,
    samplesPerPixel: global.number('spp'),
    pathBounces: global.number('bounces'),
    sky: global.colour('sky'),
    skyPower: global.number('sky_power'),
    exposure: global.number('exposure'),
    ambient,
    eye: {
      position: eyeReader.vec3('coords'),
      worldFromCamera: placement(new Float64Array(16), [0, 0, 0], eyeReader.vec3('rot')),
      lensRadius: eyeReader.number('aperture'),
      focusDistance: eyeReader.has('focus') ? eyeReader.number('focus') : distscreen,
    },
    lights,
    items,
    textures: textures.list,
    meshes,
    seed,
  };
  return { scene, diagnostics };
}

/** Scratch matrices of a group copy's transforms, written and copied out for every copy. */
const localFromObject = new Float64Array(16);
const worldFromObject = new Float64Array(16);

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
  return { position: reader.vec3('coords'), color: reader.colour('color'), size, samples: size > 0 ? samples : 1, power: reader.number('power') };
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

/** Pairs drawn portals by `portal_id` into `items.portalPartner` (-1 for none). */
function pairPortals(
  items: SceneItems,
  templates: ItemTemplates,
  templateOfRow: Int32Array,
  readerOf: (template: number) => BlockReader,
  sink: DiagnosticSink,
): void {
  items.portalPartner.fill(-1);
  if (!(templates.mentioned & Mentions.PortalId) && !items.shape.includes(PORTAL)) return;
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
