/**
 * The compiled scenes pinned to exact values: every case's scene (every item column's bytes, every
 * scalar, light, texture and mesh) and its diagnostics (severity, offsets, line, column, message),
 * folded into one SHA-256 per case. `tests/unit/compile-digests.test.ts` holds them to
 * `compile-digests.json`; `scripts/compile-digests.ts` writes that file (see its header).
 *
 * The cases: every project scene and every 2012 corpus scene (loaded from their files, textures
 * and meshes too), the fuzzer's regression scenes, the bad-input catalogue's scenes (nothing
 * loaded), 300 fuzz mutations of the project scenes, generated scenes of varied items, groups and
 * portals edited block by block and compiled again with a cache, and the sphere series.
 */

import { createHash, type Hash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { REPO_ROOT, sceneFileNames } from './shared.ts';

/** What the digests read of the tree they are made for (imported from that tree by the script). */
export interface CompileModules {
  buildScene(text: string, scenePath: string, loaders: unknown): Promise<{ scene: unknown; diagnostics: readonly unknown[] }>;
  parse(text: string): { ast: unknown; diagnostics: readonly unknown[] };
  compile(ast: unknown, text: string, options?: unknown): { scene: unknown; diagnostics: readonly unknown[] };
  CompileCache: new () => unknown;
  loadTextures: unknown;
  loadMeshes: unknown;
}

export const COMPILE_DIGESTS_FILE = resolve(import.meta.dirname, 'compile-digests.json');

/** Folds any value a compile returns into `hash`: typed arrays by their bytes, numbers by their 8 bytes (−0 and NaN kept). */
function fold(hash: Hash, value: unknown): void {
  if (value === null || value === undefined) hash.update(`~${value}`);
  else if (typeof value === 'number') hash.update(`n${new Uint8Array(Float64Array.of(value).buffer).join(',')};`);
  else if (typeof value === 'string') {
    // A message about a missing file names its full path: the checkout's place is not the compile's.
    const text = value.replaceAll(REPO_ROOT, '<repo>');
    hash.update(`s${text.length}:${text}`);
  }
  else if (typeof value === 'boolean') hash.update(`b${value}`);
  else if (ArrayBuffer.isView(value)) {
    hash.update(`t${value.constructor.name}${value.byteLength}:`);
    hash.update(new Uint8Array(value.buffer, value.byteOffset, value.byteLength));
  } else if (Array.isArray(value)) {
    hash.update(`[${value.length}`);
    for (const element of value) fold(hash, element);
    hash.update(']');
  } else if (typeof value === 'object') {
    hash.update('{');
    for (const [key, field] of Object.entries(value)) {
      hash.update(`${key}=`);
      fold(hash, field);
    }
    hash.update('}');
  } else throw new Error(`cannot digest a ${typeof value}`);
}

/** The SHA-256 of a list of results (scene and diagnostics each). */
export function digestOf(results: readonly { scene: unknown; diagnostics: readonly unknown[] }[]): string {
  const hash = createHash('sha256');
  for (const { scene, diagnostics } of results) {
    fold(hash, scene);
    fold(hash, diagnostics);
  }
  return hash.digest('hex');
}


/** Each case's digest, by name: `project/…`, `corpus/…` (when the corpus is at `corpusDir`), and the generated ones. */
export async function compileDigests(modules: CompileModules, corpusDir: string | null, helpers: CaseHelpers): Promise<Record<string, string>> {
  const { buildScene, parse, compile, CompileCache, loadTextures, loadMeshes } = modules;
  const loaders = { textures: loadTextures, meshes: loadMeshes };
  const digests: Record<string, string> = {};
  const folders: [string, string][] = [['project', join(REPO_ROOT, 'scenes')], ['regression', join(REPO_ROOT, 'tests/fuzz/regressions')]];
  if (corpusDir) folders.push(['corpus', join(corpusDir, 'scenes')]);
  const projectTexts: string[] = [];
  for (const [prefix, folder] of folders) {
    for (const name of sceneFileNames(folder)) {
      const file = join(folder, name);
      const text = readFileSync(file, 'utf8');
      if (prefix === 'project') projectTexts.push(text);
      const built = await buildScene(text, file, loaders);
      digests[`${prefix}/${name}`] = digestOf([built]);
    }
  }
  const fresh = (text: string) => {
    const parsed = parse(text);
    const compiled = compile(parsed.ast, text);
    return { scene: compiled.scene, diagnostics: [...parsed.diagnostics, ...compiled.diagnostics] };
  };
  digests['bad-inputs'] = digestOf(helpers.badInputScenes.map(fresh));
  for (let from = 0; from < 300; from += 100) {
    const cases = Array.from({ length: 100 }, (_, i) => fresh(helpers.fuzzCase(projectTexts, 19, from + i)));
    digests[`fuzz/${from}-${from + 99}`] = digestOf(cases);
  }
  for (const seed of [1, 2, 3]) {
    const edited = helpers.editedScene(seed, 150);
    const cache = new CompileCache();
    const results = [compile(edited.ast, edited.text, { textures: helpers.textures, cache })];
    for (let step = 0; step < 30; step++) {
      edited.edit();
      results.push(compile(edited.ast, edited.text, { textures: helpers.textures, cache }));
    }
    digests[`edited/${seed}`] = digestOf(results);
  }
  digests['spheres-5000'] = digestOf([fresh(helpers.sphereSeries(5000))]);
  return digests;
}

/** The generators of the cases, from this tree's tests and benchmarks. */
export interface CaseHelpers {
  readonly badInputScenes: readonly string[];
  fuzzCase(seeds: readonly string[], seed: number, index: number): string;
  editedScene(seed: number, count: number): { text: string; ast: unknown; edit(): number };
  readonly textures: ReadonlyMap<string, unknown>;
  sphereSeries(count: number): string;
}
