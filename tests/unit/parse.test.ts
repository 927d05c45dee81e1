import { describe, expect, it } from 'vitest';
import { parse } from '../../src/scene-lang/index.ts';
import { located } from '../support/scenes.ts';

const messages = (text: string) => located(parse(text).diagnostics);

describe('parse', () => {
  it('reads blocks, keys and typed values with their source ranges', () => {
    const text = 'item\n{\n  type sphere\n  coords 1 -2.5 .3e1\n  color FFa000\n}\n';
    const { ast, diagnostics } = parse(text);
    expect(diagnostics).toEqual([]);
    expect(ast.blocks).toHaveLength(1);
    const [block] = ast.blocks;
    expect(block.name).toBe('item');
    expect(text.slice(block.span.from, block.span.to)).toBe(text.slice(0, -1));
    const [type, coords, color] = block.entries;
    expect(type.text).toBe('sphere');
    expect(coords.numbers).toEqual([1, -2.5, 3]);
    expect(text.slice(coords.keySpan.from, coords.keySpan.to)).toBe('coords');
    expect(text.slice(coords.span.from, coords.span.to)).toBe('coords 1 -2.5 .3e1');
    expect(color.numbers).toEqual([255, 160, 0]);
  });

  it('accepts CRLF line endings, tabs, comments and a brace on the name line', () => {
    const text = '# scene\r\nglobal {\t# the brace may sit here\r\n  width\t\t320 # trailing comment\r\n}\r\neye\r\n\r\n{\r\n coords 1 2 3\r\n}';
    const { ast, diagnostics } = parse(text);
    expect(diagnostics).toEqual([]);
    expect(ast.blocks.map((b) => b.name)).toEqual(['global', 'eye']);
    expect(ast.blocks[0].entries[0].numbers).toEqual([320]);
    expect(ast.blocks[1].entries[0].numbers).toEqual([1, 2, 3]);
  });

  it('reads a path as the rest of the line, spaces included', () => {
    const { ast } = parse('item {\n type plane\n tex  tex/my earth.png  # a comment\n}');
    expect(ast.blocks[0].entries[1].text).toBe('tex/my earth.png');
  });

  it('reports a bad number at its column, naming the key and what it expects', () => {
    expect(messages('item {\n  type sphere\n  radius abc\n}')).toEqual([
      'error 3:10-13 radius expects 1 number, got "abc"',
    ]);
  });

  it('reports a wrong number of values', () => {
    expect(messages('eye {\n coords 1 2\n}')).toEqual(['error 2:9-12 coords expects 3 numbers, got 2 values: "1 2"']);
    expect(messages('eye {\n rot\n}')).toEqual(['error 2:2-5 rot expects 3 numbers (degrees), got nothing']);
  });

  it('reports a malformed colour', () => {
    expect(messages('light {\n color FF00\n}')).toEqual(['error 2:8-12 color expects a colour RRGGBB (six hex digits), got "FF00"']);
  });

  it('reports values outside their range, flags that are not 0 or 1, and fractional whole numbers', () => {
    expect(messages('global {\n width 0\n max_reflect 1000\n}')).toEqual([
      'error 2:8-9 width must be between 1 and 8192, got 0',
      'error 3:14-18 max_reflect must be between 0 and 100, got 1000',
    ]);
    expect(messages('item {\n type plane\n tex_rep 2\n pnoise_octave 1.5\n}')).toEqual([
      'error 3:10-11 tex_rep expects 0 or 1, got "2"',
      'error 4:16-19 pnoise_octave expects 1 whole number, got "1.5"',
    ]);
  });

  it('rejects a negative radius', () => {
    expect(messages('item {\n type sphere\n radius -3\n}')).toEqual(['error 3:9-11 radius must be at least 0, got -3']);
  });

  it('reports an unknown type with the choices', () => {
    expect(messages('item {\n type blob\n}')).toEqual([
      'error 2:7-11 type expects one of plane, sphere, cylinder, cone, portal, mesh, got "blob"',
    ]);
  });

  it('warns about unknown keys, which have no effect, and still reads the rest', () => {
    const { ast, diagnostics } = parse('item {\n type plane\n bump 1\n Color FF0000\n}');
    expect(located(diagnostics)).toEqual([
      'warning 3:2-6 unknown key "bump" in item has no effect and is ignored',
      'warning 4:2-7 unknown key "Color" in item: keys are lower case (did you mean "color"?); it has no effect',
    ]);
    expect(ast.blocks[0].entries[0].text).toBe('plane');
  });

  it('reports an unknown block and skips its keys', () => {
    expect(messages('camera {\n fov 90\n}\nitem {\n type plane\n}')).toEqual([
      'error 1:1-7 unknown block "camera"; expected one of global, eye, light, item, group',
    ]);
  });

  it('reports a block name without a brace once, and reads its keys anyway', () => {
    const { ast, diagnostics } = parse('light\n coords 1 2 3\n}\n');
    expect(located(diagnostics)).toEqual(['error 1:1-6 expected "{" after block name "light"']);
    expect(ast.blocks[0].entries[0].numbers).toEqual([1, 2, 3]);
    expect(messages('light')).toEqual(['error 1:1-6 expected "{" after block name "light"']);
  });

  it('reports words outside any block once per line', () => {
    expect(messages('hello world 3\nitem {\n type plane\n}')).toEqual([
      'error 1:1-14 expected a block name (global, eye, light, item, group), got "hello"',
    ]);
  });

  it('reports a block that is never closed, and one closed by the start of the next', () => {
    expect(messages('item {\n type plane\n')).toEqual(['error 1:1-5 block "item" is never closed; add "}" at its end']);
    const { ast, diagnostics } = parse('item {\n type plane\nlight {\n coords 1 2 3\n}');
    expect(located(diagnostics)).toEqual(['error 1:1-5 block "item" is not closed before the next block at line 3; add "}"']);
    expect(ast.blocks.map((b) => b.name)).toEqual(['item', 'light']);
  });

  it('reports stray braces', () => {
    expect(messages('}\n{\n width 3\n}')).toEqual([
      'error 1:1-2 unmatched "}": no block is open here',
      'error 2:1-2 "{" without a block name; expected one of global, eye, light, item, group before it',
    ]);
    expect(messages('item {\n type plane {\n}')).toEqual(['error 2:13-14 unexpected "{" inside item block; is a "}" missing above?']);
  });

  it('requires type in an item and id in a group', () => {
    expect(messages('item {\n color FF0000\n}\ngroup {\n}')).toEqual([
      'error 1:1-5 item has no type; expected type one of plane, sphere, cylinder, cone, portal, mesh',
      'error 4:1-6 group has no id; expected id 1 whole number',
    ]);
  });

  it('takes the last value of a key given twice, with a warning on the line it overrides', () => {
    const { ast, diagnostics } = parse('item {\n type plane\n rot 1 2 3\n rot 4 5 6\n}');
    expect(located(diagnostics)).toEqual(['warning 3:2-5 rot is given again on line 4; the last one counts']);
    const rots = ast.blocks[0].entries.filter((e) => e.key === 'rot');
    expect(rots.map((e) => e.numbers)).toEqual([[1, 2, 3], [4, 5, 6]]);
  });

  it('keeps reading after an error', () => {
    const { ast, diagnostics } = parse('item {\n type sphere\n radius x\n color 00FF00\n}\nlight {\n coords 1 2 3\n}');
    expect(diagnostics).toHaveLength(1);
    expect(ast.blocks).toHaveLength(2);
    expect(ast.blocks[0].entries.find((e) => e.key === 'color')?.numbers).toEqual([0, 255, 0]);
  });

  it('never throws and always locates its diagnostics inside the text, on any input', () => {
    // A seeded generator of nasty inputs: fragments of the language, braces, junk and line endings.
    const pieces = ['item', 'global', 'eye', '{', '}', 'type', 'sphere', 'radius', '-', '1e999', '.5', '#', 'FF00GG',
      'coords', '1', '2', '3', '\n', '\r\n', ' ', '\t', 'tex', 'a b', 'é', '\u0000', 'limits', 'highdef', '}{'];
    let state = 12345;
    const next = () => {
      state = (Math.imul(state, 1103515245) + 12345) >>> 0;
      return state;
    };
    for (let round = 0; round < 400; round++) {
      let text = '';
      const length = next() % 80;
      for (let i = 0; i < length; i++) text += pieces[next() % pieces.length] + (next() % 3 === 0 ? ' ' : '');
      const { diagnostics } = parse(text);
      for (const d of diagnostics) {
        expect(d.from).toBeGreaterThanOrEqual(0);
        expect(d.to).toBeLessThanOrEqual(text.length);
        expect(d.line).toBeGreaterThanOrEqual(1);
        expect(d.message.length).toBeGreaterThan(0);
      }
    }
  });
});

describe('parse, numbers out of reach', () => {
  it('reports a number too large to be one', () => {
    expect(located(parse('eye {\n coords 1e400 0 0\n}').diagnostics)).toEqual(['error 2:9-14 coords: "1e400" is too large to be a number']);
  });

  it('reports a tex with no path', () => {
    expect(located(parse('item {\n type plane\n tex\n}').diagnostics)).toEqual(['error 3:2-5 tex expects a file path, got nothing']);
  });
});
