import { describe, expect, it } from 'vitest';
import { findCycles, formatCycle, importGraph, readSources, type ImportGraph } from '../support/import-graph.ts';
import { REPO_ROOT } from '../support/shared.ts';

const graphOf = (edges: Record<string, string[]>): ImportGraph => new Map(Object.entries(edges));

describe('the cycle finder', () => {
  it('names one cycle per knot, each from its first module, shortest, and none in a graph without cycles', () => {
    const graph = graphOf({
      a: ['b'],
      b: ['c', 'x'],
      c: ['a', 'b'],
      d: ['e'],
      e: ['d'],
      f: ['f'],
      g: ['h', 'a'],
      h: [],
      x: [],
    });
    expect(findCycles(graph)).toEqual([['a', 'b', 'c'], ['d', 'e'], ['f']]);
    expect(formatCycle(['d', 'e'])).toBe('d → e → d');
    expect(findCycles(graphOf({ a: ['b', 'c'], b: ['c'], c: [], d: ['a'] }))).toEqual([]);
  });

  it('finds a cycle through a long chain (no recursion to overflow)', () => {
    const edges: Record<string, string[]> = {};
    const names = Array.from({ length: 20_000 }, (_, i) => `m${String(i).padStart(5, '0')}`);
    names.forEach((name, i) => (edges[name] = [names[(i + 1) % names.length]]));
    const cycles = findCycles(graphOf(edges));
    expect(cycles).toHaveLength(1);
    expect(cycles[0]).toEqual(names);
  });

  it('reads static, re-exported, side-effect, dynamic and extensionless imports, and no comment, string or non-module file', () => {
    const sources = new Map([
      ['src/a.ts', "import type { B } from './b.ts';\nexport * from './c/index.ts';\n// import './d.ts'\nconst s = \"import './d.ts'\";\nimport 'node:fs';"],
      ['src/b.ts', "export { a } from './a.ts';\nconst c = await import('./c/index.ts');"],
      ['src/c/index.ts', "import { e } from '../e';\nimport './missing.ts';\nimport './look.css';\nimport kernel from './k.wasm?url';"],
      ['src/d.ts', ''],
      ['src/e.ts', "import { c } from './c';"],
    ]);
    const { graph, unresolved } = importGraph(sources);
    expect(Object.fromEntries(graph)).toEqual({
      'src/a.ts': ['src/b.ts', 'src/c/index.ts'],
      'src/b.ts': ['src/a.ts', 'src/c/index.ts'],
      'src/c/index.ts': ['src/e.ts'],
      'src/d.ts': [],
      'src/e.ts': ['src/c/index.ts'],
    });
    expect(unresolved).toEqual([{ file: 'src/c/index.ts', specifier: './missing.ts' }]);
    expect(findCycles(graph).map(formatCycle)).toEqual(['src/a.ts → src/b.ts → src/a.ts', 'src/c/index.ts → src/e.ts → src/c/index.ts']);
  });
});

describe('the sources under src/', () => {
  const sources = readSources(REPO_ROOT, 'src');
  const { graph, unresolved } = importGraph(sources);

  it('are read, AssemblyScript kernel included, and every relative import resolves', () => {
    expect(sources.size).toBeGreaterThan(50);
    expect([...sources.keys()].some((file) => file.includes('/assembly/'))).toBe(true);
    expect(unresolved).toEqual([]);
  });

  it('import one another without cycles', () => {
    const cycles = findCycles(graph).map(formatCycle);
    expect(cycles, `import cycles:\n${cycles.join('\n')}`).toEqual([]);
  });
});
