/**
 * The import graph of the project's sources and the cycles in it, for the test that keeps data
 * flowing one way (`tests/unit/import-cycles.test.ts`). Import specifiers are read with
 * TypeScript's own pre-processor (`ts.preProcessFile`: static, `export … from`, side-effect and
 * dynamic imports; comments and strings are not mistaken for imports), which also reads the
 * AssemblyScript kernel, whose imports have no extension.
 */

import { readFileSync, readdirSync } from 'node:fs';
import { join, posix, relative, sep } from 'node:path';
import ts from 'typescript';

/** Module → the modules it imports (paths relative to the root, `/`-separated, each once). */
export type ImportGraph = ReadonlyMap<string, readonly string[]>;

/** An import that names a relative path no source file answers. */
export interface UnresolvedImport {
  readonly file: string;
  readonly specifier: string;
}

/** Every `.ts` file under `folder` (relative to `root`), with its text, by `/`-separated path. */
export function readSources(root: string, folder: string): Map<string, string> {
  const sources = new Map<string, string>();
  const walk = (dir: string): void => {
    for (const entry of readdirSync(dir, { withFileTypes: true })) {
      const path = join(dir, entry.name);
      if (entry.isDirectory()) walk(path);
      else if (entry.isFile() && entry.name.endsWith('.ts')) sources.set(relative(root, path).split(sep).join('/'), readFileSync(path, 'utf8'));
    }
  };
  walk(join(root, folder));
  return sources;
}

/** A file name with an extension other than `.ts`: not a module (a stylesheet, an image). */
const NOT_A_MODULE = /\.(?!ts$)[A-Za-z0-9]+$/;

/**
 * The graph of relative imports among `sources` (path → text). A specifier resolves to the file
 * it names, else that name plus `.ts` (AssemblyScript's extensionless imports), else its
 * `index.ts`. Bare specifiers (packages, `node:` modules) and files that are not modules (a
 * stylesheet, `?url` imports: a name with an extension other than `.ts`) are not edges; a
 * relative one that resolves to none of `sources` is listed in `unresolved`.
 */
export function importGraph(sources: ReadonlyMap<string, string>): { graph: ImportGraph; unresolved: UnresolvedImport[] } {
  const graph = new Map<string, string[]>();
  const unresolved: UnresolvedImport[] = [];
  for (const [file, text] of sources) {
    const targets = new Set<string>();
    for (const { fileName: specifier } of ts.preProcessFile(text, true, true).importedFiles) {
      if (!specifier.startsWith('./') && !specifier.startsWith('../')) continue;
      if (specifier.includes('?') || NOT_A_MODULE.test(specifier)) continue;
      const named = posix.normalize(posix.join(posix.dirname(file), specifier));
      const target = [named, `${named}.ts`, posix.join(named, 'index.ts')].find((candidate) => sources.has(candidate));
      if (target === undefined) unresolved.push({ file, specifier });
      else targets.add(target);
    }
    graph.set(file, [...targets].sort());
  }
  return { graph, unresolved };
}

/**
 * One cycle for each knot of the graph (a set of modules that all reach one another, or a module
 * that imports itself): the shortest path from the knot's first module (by name) back to it, as
 * the modules in import order, the first not repeated at the end. Knots come sorted by their
 * first module. A graph without cycles gives none.
 */
export function findCycles(graph: ImportGraph): string[][] {
  return stronglyConnected(graph)
    .filter((knot) => knot.length > 1 || (graph.get(knot[0]) ?? []).includes(knot[0]))
    .map((knot) => shortestCycle(graph, new Set(knot), [...knot].sort()[0]))
    .sort((a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : 0));
}

/** A cycle written `a → b → a`. */
export const formatCycle = (cycle: readonly string[]): string => [...cycle, cycle[0]].join(' → ');

/** The strongly connected components of `graph` (Tarjan's algorithm, iterative so that deep chains cannot overflow the stack). */
function stronglyConnected(graph: ImportGraph): string[][] {
  const index = new Map<string, number>();
  const lowLink = new Map<string, number>();
  const onStack = new Set<string>();
  const stack: string[] = [];
  const components: string[][] = [];
  let counter = 0;
  const edges = (node: string) => graph.get(node) ?? [];
  for (const start of graph.keys()) {
    if (index.has(start)) continue;
    // Each frame: a node and how many of its edges have been followed.
    const frames: { node: string; next: number }[] = [{ node: start, next: 0 }];
    index.set(start, counter);
    lowLink.set(start, counter++);
    stack.push(start);
    onStack.add(start);
    while (frames.length > 0) {
      const frame = frames[frames.length - 1];
      const targets = edges(frame.node);
      if (frame.next < targets.length) {
        const target = targets[frame.next++];
        if (!index.has(target)) {
          index.set(target, counter);
          lowLink.set(target, counter++);
          stack.push(target);
          onStack.add(target);
          frames.push({ node: target, next: 0 });
        } else if (onStack.has(target)) {
          lowLink.set(frame.node, Math.min(lowLink.get(frame.node)!, index.get(target)!));
        }
        continue;
      }
      frames.pop();
      if (frames.length > 0) {
        const parent = frames[frames.length - 1].node;
        lowLink.set(parent, Math.min(lowLink.get(parent)!, lowLink.get(frame.node)!));
      }
      if (lowLink.get(frame.node) === index.get(frame.node)) {
        const component: string[] = [];
        let member: string;
        do {
          member = stack.pop()!;
          onStack.delete(member);
          component.push(member);
        } while (member !== frame.node);
        components.push(component);
      }
    }
  }
  return components;
}

/** The shortest path from `start` back to itself inside `knot` (breadth first), without the repeated `start`. */
function shortestCycle(graph: ImportGraph, knot: ReadonlySet<string>, start: string): string[] {
  const cameFrom = new Map<string, string>();
  const queue = [start];
  for (let head = 0; head < queue.length; head++) {
    const node = queue[head];
    for (const target of graph.get(node) ?? []) {
      if (!knot.has(target)) continue;
      if (target === start) {
        const path = [node];
        while (path[0] !== start) path.unshift(cameFrom.get(path[0])!);
        return path;
      }
      if (!cameFrom.has(target)) {
        cameFrom.set(target, node);
        queue.push(target);
      }
    }
  }
  throw new Error(`${start} is in a knot but no path leads back to it`);
}
