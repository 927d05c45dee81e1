/**
 * Syntax tree → `.rt` text in one canonical layout: a block per paragraph, one entry per line,
 * values as the parser read them. Entries the parser rejected (bad values, unknown keys) are
 * left out, so parsing the printed text gives the same blocks and valid entries, and printing
 * that again gives the same text.
 */

import type { Entry, SceneAst } from './ast.ts';

/** A number as text that reads back as the same double (−0 included). */
function printNumber(value: number): string {
  return Object.is(value, -0) ? '-0' : String(value);
}

function printValues(entry: Entry): string {
  const spec = entry.spec!;
  if (spec.kind === 'path' || spec.kind === 'choice') return entry.text;
  if (spec.kind === 'colour') {
    const hex: string[] = [];
    for (let i = 0; i < entry.numbers.length; i += 3) {
      const [r, g, b] = entry.numbers.slice(i, i + 3);
      hex.push(((r << 16) | (g << 8) | b).toString(16).toUpperCase().padStart(6, '0'));
    }
    return hex.join(' ');
  }
  return entry.numbers.map(printNumber).join(' ');
}

export function printScene(ast: SceneAst): string {
  return ast.blocks
    .map((block) => {
      const entries = block.entries.filter((entry) => entry.valid && entry.spec).map((entry) => `  ${entry.key} ${printValues(entry)}\n`);
      return `${block.name} {\n${entries.join('')}}\n`;
    })
    .join('\n');
}
