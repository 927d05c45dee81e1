/** The scene-size limit in the parser, which the page relies on (the CLI also checks a file's size before reading it). */

import { describe, expect, it } from 'vitest';
import { MAX_SCENE_LENGTH, parse } from '../../src/scene-lang/index.ts';
import { located } from '../support/scenes.ts';

describe('the scene-size limit', () => {
  it('refuses a text one character over the limit with one error at 1:1, reading none of it', () => {
    const text = `item {\n type sphere\n}\n${' '.repeat(MAX_SCENE_LENGTH - 21)}`;
    expect(text.length).toBe(MAX_SCENE_LENGTH + 1);
    const { ast, diagnostics } = parse(text);
    expect(ast.blocks).toEqual([]);
    expect(located(diagnostics)).toEqual([
      `error 1:1-1 the scene is ${MAX_SCENE_LENGTH + 1} characters long, more than the limit of ${MAX_SCENE_LENGTH}; nothing of it was read`,
    ]);
  });

  it('reads a text at the limit', () => {
    const text = 'item {\n type sphere\n}\n';
    expect(parse(text + ' '.repeat(MAX_SCENE_LENGTH - text.length)).ast.blocks).toHaveLength(1);
  });
});
