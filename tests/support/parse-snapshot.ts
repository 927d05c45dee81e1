/**
 * What the parse tests compare: a parse as plain data (`snapshot`), and generated scene texts made
 * of well-formed lines and the mistakes the parser recovers from (`sceneText`).
 */

import fc from 'fast-check';
import type { ParseResult } from '../../src/scene-lang/index.ts';

/** Everything a parse says, as plain data: blocks, each entry's fields and spans, diagnostics. */
export function snapshot(result: ParseResult) {
  const numbers = (list: readonly number[]) => list.map((n) => (Object.is(n, -0) ? '-0' : n));
  return {
    blocks: result.ast.blocks.map((block) => ({
      name: block.name,
      nameSpan: { ...block.nameSpan },
      span: { ...block.span },
      entries: block.entries.map((entry) => ({
        key: entry.key,
        keySpan: { ...entry.keySpan },
        span: { ...entry.span },
        valueSpans: entry.valueSpans.map((span) => ({ ...span })),
        spec: entry.spec?.key,
        valid: entry.valid,
        numbers: numbers(entry.numbers),
        text: entry.text,
      })),
    })),
    diagnostics: result.diagnostics.map((d) => ({ ...d })),
  };
}

/** Lines scenes are made of: well-formed ones, and the mistakes the parser recovers from. */
export const LINES = [
  'item {', 'eye {', 'global {', 'light {', 'group {', 'blob {', '}', '{', '  }  # closed', '',
  '  type sphere', '  type cube', '  type plane', '  radius 3', '  radius -1', '  radius 1e400', '  radius +.5e1',
  '  coords 1 2', '  coords 1 -2.5 3', '  coords -0 0.1 5.', '  rot 10 20 30', '  color FF00aa', '  color 12345',
  '  color2 000000 ffffff', '  tex tex/my earth.png  ', '  tex', '  Radius 2', '  group_id 1', '  group_id', '  id 2',
  '  size_mul 2', '  width 640', '  width 10.5', '  highdef 2 4', '  max_reflect 3', '  reflect 120', '  tex_rep 2',
  '# a comment', 'item { type sphere radius 3 }', 'item', 'light { coords 1 2 3 }', 'eye { rot 1 2 3', '} item {',
  'radius 2', '  portal_id 4', '  pnoise 2  # rings',
];

export const sceneText = fc
  .tuple(fc.array(fc.constantFrom(...LINES), { maxLength: 40 }), fc.boolean(), fc.boolean())
  .map(([lines, crlf, finalNewline]) => lines.join(crlf ? '\r\n' : '\n') + (finalNewline ? '\n' : ''));

